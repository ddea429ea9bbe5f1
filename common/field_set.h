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

#include "common/error.h"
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
  bool internal = false;  // the library's own (the dynamic cycle's reference positions,
                          // common/reference_grading.h): it travels by its rule like any field but
                          // is never written to a file, listed by info or shown to Python
  bool boundary_map = false;  // an Interpolate field that is a map of the constrained vertices (the
                          // reference positions): a split of a constrained edge takes the
                          // similarity that carries the edge's two ends to their values, applied
                          // to the split point (exact when the edge moved rigidly, wherever the
                          // point lies off the chord), not the linear extension of the triangle
                          // beside the edge, whose third vertex the map does not hold exactly
                          // (2D; in 3D the linear extension)
};

/// How an element (cell) field travels through an operator that replaces a patch of elements (a
/// cavity, a collapse star, a swap ring, a split shell, a smoothed star) by new ones covering the
/// same region (common/element_transfer.h does it, once for both dimensions):
///   Conserve        first order: each new element takes the mean of the old values over its exact
///                   overlap with the old elements (polygon clipping in 2D, tetrahedron clipping in
///                   3D), so the patch's integral (value times measure) is kept; where the patch's
///                   measure changes (a boundary point lands on a curved boundary) the integral is
///                   kept and the density adjusts.
///   ConserveLinear  second order: the same with a limited linear reconstruction in each old element
///                   (least squares over the elements around its corners, Barth-Jespersen limited to
///                   their [min, max]): a linear field is reproduced exactly away from limiting, and
///                   no value leaves the old [min, max].
///   Inject          the value of the old element that holds the new element's centroid (a label, a
///                   state variable: nothing is averaged).
///   Recompute       the owner recomputes it after the operation: new elements get 0.
/// Through a movement stage an element keeps its integral for Conserve and ConserveLinear (its
/// content moves with it, its density changes with its measure), so a conserved total is exact
/// through whole cycles; Inject and Recompute keep their values.
enum class ElementRule { Conserve, ConserveLinear, Inject, Recompute };

inline const char* to_string(ElementRule rule) {
  switch (rule) {
    case ElementRule::Conserve: return "conserve";
    case ElementRule::ConserveLinear: return "conserve-linear";
    case ElementRule::Inject: return "inject";
    case ElementRule::Recompute: return "recompute";
  }
  return "?";
}

/// The vertex rule spelled `name` (the command's and the reports' spelling); false when none is.
inline bool parse_rule(const std::string& name, TransferRule& rule) {
  for (TransferRule r : {TransferRule::Interpolate, TransferRule::KeepSurvivor, TransferRule::Recompute, TransferRule::MoveWithVertex})
    if (name == to_string(r)) { rule = r; return true; }
  return false;
}
/// The element rule spelled `name`; false when none is.
inline bool parse_rule(const std::string& name, ElementRule& rule) {
  for (ElementRule r : {ElementRule::Conserve, ElementRule::ConserveLinear, ElementRule::Inject, ElementRule::Recompute})
    if (name == to_string(r)) { rule = r; return true; }
  return false;
}

/// Description of one element field (values per element, 1 to 3 components, stored with 3).
struct ElementFieldInfo {
  std::string name;
  int components = 1;
  ElementRule rule = ElementRule::Conserve;
};

/// A rule carried as an int (io/mesh_data.h's PointField::rule, CellField::rule): -1, the default,
/// is Interpolate for a vertex field and Conserve for an element field.
/// Any other value is a bug (only the library sets one).
inline TransferRule transfer_rule_or_default(int rule) {
  EVOMESH_ASSERT(rule >= -1 && rule <= static_cast<int>(TransferRule::MoveWithVertex));
  return rule < 0 ? TransferRule::Interpolate : static_cast<TransferRule>(rule);
}
inline ElementRule element_rule_or_default(int rule) {
  EVOMESH_ASSERT(rule >= -1 && rule <= static_cast<int>(ElementRule::Recompute));
  return rule < 0 ? ElementRule::Conserve : static_cast<ElementRule>(rule);
}

/// Whether an element field's total (value times measure) is kept by its rule.
inline bool is_conserved(ElementRule rule) { return rule == ElementRule::Conserve || rule == ElementRule::ConserveLinear; }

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
  std::string list;
  for (int i = 0; i < mesh.n_fields(); ++i)
    if (!mesh.field_info(i).internal)
      list += (list.empty() ? "" : ", ") + mesh.field_info(i).name + " (" + std::to_string(mesh.field_info(i).components) + ")";
  if (list.empty()) return mesh.has_rho() ? " (the mesh has no vertex fields but rho)" : " (the mesh has no vertex fields)";
  return " (fields: " + list + (mesh.has_rho() ? ", and rho" : "") + ")";
}

/// The same for element fields: " (element fields: d (1))", or "" when there are none.
template <class Mesh>
std::string element_field_list(const Mesh& mesh) {
  if (mesh.n_element_fields() == 0) return "";
  std::string list;
  for (int i = 0; i < mesh.n_element_fields(); ++i)
    list += (i ? ", " : "") + mesh.element_field_info(i).name + " (" + std::to_string(mesh.element_field_info(i).components) + ")";
  return " (element fields: " + list + ")";
}

}  // namespace evomesh
