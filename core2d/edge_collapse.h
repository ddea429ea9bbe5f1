// Edge collapse: the coarsening operation of paper section 2.
//
//          c                                 c
//        /   \                             / | \             the halfedge v0->v1 collapses: v0,
//      /   f0  \                         /   |   \           the edge and its two triangles f0, f1
//   v0 --------- v1        ==>        u      v1'   w         go; every other triangle of v0 now uses
//      \   f1  /                         \   |   /           v1, which moves to `position` (its own
//        \   /                             \ | /             place, or the edge's midpoint)
//          d                                 d
//
// Validity (checked by can_collapse_edge, which changes nothing):
//   - topology: OpenMesh's is_collapse_ok (the link condition: the edge's end vertices share exactly
//     the two opposite vertices, no fold-over of the connectivity);
//   - boundary rules, the same for the boundary and the interfaces (the constrained vertices and
//     edges of tri_mesh.h): an unconstrained vertex may move onto a constrained vertex; a
//     constrained vertex only along its own curve, onto a neighbour on that curve (the collapsed
//     edge is a constrained edge of that curve), and the survivor stays where it is; a corner never
//     moves or goes; an unconstrained edge joining two constrained vertices is never collapsed (it
//     would pinch the domain or a region);
//   - boundary shape: removing a constrained vertex v0 replaces the curve's path u - v0 - v1 by
//     u - v1; the distance of v0 from the new edge u-v1 must not exceed hausdorff (an absolute
//     distance) nor hausdorff_ratio times that edge's length (the check is local: each collapse
//     compares with the curve as it is, so the drivers keep hausdorff a small fraction of the domain,
//     common/coarsening.h);
//   - geometry: every triangle that survives with a moved corner stays positively oriented (exact
//     orient2d);
//   - quality: no changed triangle gets an angle under min_angle_deg, unless the changed triangles
//     already had a smaller angle before and the collapse does not make the worst of them worse.
// OpenMesh's collapse checks topology only: the geometry is evomesh's.
//
// Attributes (STYLE rule 9, common/field_set.h's transfer_on_collapse, shared with 3D): at its own
// place the survivor keeps its rho and fields; at the midpoint rho and the Interpolate fields are
// the mean of the two ends (exact for a linear field), the other rules keep the survivor's value.
// Constrained edges keep their tags and curves (re-attached after OpenMesh merges edges); the
// triangles that survive keep their regions (an unconstrained v0 lies inside one region).
#pragma once

#include "common/operation_log.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace evomesh::core2d {

struct CollapseOptions {
  double min_angle_deg = 20.0;  // no changed triangle gets an angle below this (see above)
  double hausdorff = std::numeric_limits<double>::infinity();  // boundary deviation allowed, a distance
                                // (the Coarsener sets 1e-3 of the domain's diagonal when this is infinite)
  double hausdorff_ratio = 0.1;  // ... and relative to the new boundary edge's length
  bool allow_midpoint = true;   // two interior vertices may meet at the edge's midpoint
};

/// One planned collapse: from(halfedge) goes, to(halfedge) survives at `position`.
struct CollapsePlan {
  HalfedgeHandle halfedge;
  Vec3 position{0, 0, 0};
  double min_angle_after = 0.0;  // the smallest angle of the changed triangles after the collapse
};

/// The legality check for collapsing from(h) into to(h) placed at `position` (changes nothing).
/// On success stores the smallest resulting angle of the changed triangles in *min_angle_after.
Refusal can_collapse_edge(const TriMesh& mesh, HalfedgeHandle h, const Vec3& position, const CollapseOptions& options,
                          double* min_angle_after = nullptr);

/// Chooses how to collapse edge e: both directions and (for two interior vertices) the midpoint,
/// keeping the valid candidate with the best resulting minimum angle. Returns the refusal of the
/// most promising candidate when none is valid.
Refusal plan_collapse(const TriMesh& mesh, EdgeHandle e, const CollapseOptions& options, CollapsePlan* plan);

/// Performs a plan made by plan_collapse or checked by can_collapse_edge (asserted).
/// Returns the survivor.
VertexHandle collapse_edge(TriMesh& mesh, const CollapsePlan& plan);

/// The edge collapse as the coarsening driver (common/coarsening.h) uses it: the three edges of a
/// triangle, local edge k being halfedge k of the face (halfedge_handle(f), then next, then next),
/// planned by plan_collapse and applied by collapse_edge.
class EdgeCollapser {
public:
  using Plan = CollapsePlan;
  static constexpr int kEdgesPerElement = 3;
  template <class CoarseningOptions>
  EdgeCollapser(TriMesh& mesh, const CoarseningOptions& options) : mesh_(mesh), options_(options.collapse) {}
  /// The end vertices of local edge k of face f: (from, to) of its halfedge.
  std::array<int, 2> edge(int f, int k) const;
  void begin_element() {}  // the 3D collapser keeps the element's stars; a planar one needs nothing
  Refusal plan(int f, int k, Plan* plan) const;
  int removed(const Plan& plan) const { return mesh_.from_vertex_handle(plan.halfedge).idx(); }
  int survivor(const Plan& plan) const { return mesh_.to_vertex_handle(plan.halfedge).idx(); }
  Point3 position(const Plan& plan) const { return {plan.position[0], plan.position[1], 0.0}; }
  /// Collapses; `changed` receives the faces around the survivor (to be judged again); a triangle
  /// collapse reports no ring (`ring_ids` is cleared).
  void apply(int f, int k, const Plan& plan, std::vector<int>& changed, std::vector<std::int64_t>* ring_ids);

private:
  HalfedgeHandle halfedge(int f, int k) const;
  TriMesh& mesh_;
  CollapseOptions options_;
};

}  // namespace evomesh::core2d
