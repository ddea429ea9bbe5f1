// Named per-vertex user fields and the rule by which each one travels through mesh operators.
//
// STYLE rule 9: every field declares how it travels, and every operator applies that rule before it
// reports its event. The rules (paper sections 5 and 6 need the first and the last):
//   Interpolate     a new vertex gets the linear interpolation of the element that held it
//                   (insertion, boundary split); a collapse survivor that moves (to the edge's
//                   midpoint) gets the interpolation along the edge at its new place.
//   KeepSurvivor    a new vertex gets the value of the nearest old vertex of its element; a collapse
//                   survivor keeps its value wherever it goes.
//   Recompute       the value is its owner's to recompute after the operation (rho from the
//                   boundary, an analytic error estimator): operators give new vertices 0 and leave
//                   a collapse survivor's value as it was. Nothing marks the field: the owner knows
//                   when it ran an operator.
//   MoveWithVertex  a vertex keeps its value when it moves (a solution attached to material points):
//                   a collapse survivor keeps its value; new vertices interpolate.
// rho travels as an Interpolate field. Swaps change no vertex, so no rule applies.
#pragma once

#include "common/point.h"

#include <algorithm>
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

/// The attributes of a collapse's survivor (both dimensions' edge collapse): when it moves to
/// `place` (the midpoint of the edge), rho and every Interpolate field take the linear interpolation
/// along the edge at the projection of `place` (exact for a linear field); every other rule keeps the
/// survivor's value (see above). Nothing changes when `place` is the survivor's own position.
template <class Mesh>
void transfer_on_collapse(Mesh& mesh, int removed, int survivor, const Point3& place) {
  const Point3 x0 = mesh.position(removed), x1 = mesh.position(survivor);
  if (place == x1) return;
  const Point3 d = sub(x1, x0);
  const double length2 = dot(d, d);
  const double w1 = length2 > 0 ? std::clamp(dot(sub(place, x0), d) / length2, 0.0, 1.0) : 0.5, w0 = 1.0 - w1;
  mesh.set_rho(survivor, w0 * mesh.rho(removed) + w1 * mesh.rho(survivor));
  for (int f = 0; f < mesh.n_fields(); ++f) {
    if (mesh.field_info(f).rule != TransferRule::Interpolate) continue;
    for (int c = 0; c < 3; ++c) mesh.field(survivor, f, c) = w0 * mesh.field(removed, f, c) + w1 * mesh.field(survivor, f, c);
  }
}

/// What a message about a missing field lists: " (fields: a (1), b (3))", or " (the mesh has no
/// vertex fields)"; each name with its number of components.
template <class Mesh>
std::string field_list(const Mesh& mesh) {
  if (mesh.n_fields() == 0) return mesh.has_rho() ? " (the mesh has no vertex fields but rho)" : " (the mesh has no vertex fields)";
  std::string list;
  for (int i = 0; i < mesh.n_fields(); ++i)
    list += (i ? ", " : "") + mesh.field_info(i).name + " (" + std::to_string(mesh.field_info(i).components) + ")";
  return " (fields: " + list + (mesh.has_rho() ? ", and rho" : "") + ")";
}

}  // namespace evomesh
