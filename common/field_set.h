// Named per-vertex user fields and the rule by which each one travels through mesh operators.
//
// STYLE rule 9: every field declares how it travels, and every operator applies that rule before it
// reports its event. The rules (paper sections 5 and 6 need the first and the last):
//   Interpolate     a new vertex gets the linear interpolation of the element that held it
//                   (insertion, boundary split); survivors keep their values.
//   KeepSurvivor    a new vertex gets the value of the nearest old vertex of its element; a collapse
//                   keeps the survivor's value (what every rule does on collapse).
//   Recompute       the value is stale after any change and is recomputed by its owner (rho from the
//                   boundary, an analytic error estimator); operators give new vertices 0 and mark
//                   the field stale.
//   MoveWithVertex  a vertex keeps its value when it moves (a solution attached to material points);
//                   new vertices interpolate.
// Swaps change no vertex, so no rule applies.
#pragma once

#include <string>

namespace evomesh {

enum class TransferRule { Interpolate, KeepSurvivor, Recompute, MoveWithVertex };

inline const char* to_string(TransferRule rule) {
  switch (rule) {
    case TransferRule::Interpolate: return "interpolate";
    case TransferRule::KeepSurvivor: return "keep-survivor";
    case TransferRule::Recompute: return "recompute";
    case TransferRule::MoveWithVertex: return "move-with-vertex";
  }
  return "?";
}

/// Description of one user field, independent of where its values are stored.
struct FieldInfo {
  std::string name;
  int components = 1;  // 1 (scalar), 2 or 3 (vector; 2D vectors are stored with 3 components, z = 0)
  TransferRule rule = TransferRule::Interpolate;
};

}  // namespace evomesh
