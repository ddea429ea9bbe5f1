// Vertex insertion through the constrained Delaunay cavity (paper section 3, the incremental step
// shared by CPI and Voronoi-segment enrichment, the mesher and the boundary split).
//
// The cavity of a new point p, seeded at the face that holds it:
//   1. Grow: starting from the seed, add each neighbour across an unconstrained edge whose
//      circumcircle holds p strictly (exact incircle). Constrained edges (the boundary and the
//      interfaces, tri_mesh.h) are never crossed, so a cavity lies in one region.
//   2. Shrink until valid: p must see every edge of the cavity's boundary (exact orient2d Positive
//      for the new triangle (u, w, p) of each boundary halfedge u->w), no vertex of the cavity may
//      lie inside it (it would be lost), and the boundary must be one simple loop. A face that breaks
//      this is removed (never the seed), keeping the part connected to the seed. If the seed alone
//      fails, there is no cavity (Refusal::NoCavity) and nothing changes.
//   3. Retriangulate: p is joined to every boundary edge. The cavity's own faces and interior edges
//      are relinked in place as the fan (OpenMesh's low-level connectivity: next, face, vertex and
//      outgoing halfedges set directly) and only the missing ones are appended: a cavity of k faces
//      has k + 2 boundary edges, so the fan reuses its k faces and k - 1 interior edges and adds 2
//      faces and 3 edges (a boundary split: 1 face and 2 edges). Nothing is deleted.
//
//        before: cavity (x) around p          after: the fan from p
//           +-----+-----+                      +-----+-----+
//           | x  /|\  x |                      |\    |    /|
//           |  /  |  \  |                      |  \  |  /  |
//           |/  x | x  \|                      |    \p/    |
//           +-----+-----+                      +-----+-----+
//
// Boundary split mode: when p replaces a boundary edge a-b (the point on the true curve near the
// edge's midpoint), the seed is that edge's face and the edge itself is not part of the cavity's
// boundary: the new boundary edges a-p and p-b inherit its tag and curve, and p lies on the curve.
// Interface split mode: when p replaces an interface edge a-b, the faces on both sides belong to the
// cavity (neither is ever removed by the shrink), the cavity grows on each side up to the
// constraints, and the spokes a-p and p-b inherit the edge's tag and curve.
//
// Regions: each new triangle takes the region of the old triangle that held its cavity-boundary
// edge, so an interface split keeps the two sides' regions.
//
// Attributes of p (STYLE rule 9): rho is interpolated linearly in the seed face (along the edge in
// split mode); each user field follows its rule (Interpolate and MoveWithVertex interpolate in the
// seed face; in split mode an Interpolate field takes the linear extension of the triangle beside
// the edge, since the point on the true curve lies off the chord and a linear field stays exact,
// and a MoveWithVertex field interpolates along the edge; KeepSurvivor takes the nearest vertex's
// value, Recompute gets 0).
//
// The inserter keeps its scratch arrays between calls, so an insertion allocates nothing once warm
// (beyond OpenMesh's own growth of its element arrays, amortized; TriMesh::reserve avoids it). The
// handles of the cavity's faces and interior edges name fan elements afterwards: a caller that keeps
// face handles across insertions must check what they hold (the enricher compares vertices).
#pragma once

#include "common/operation_log.h"
#include "core2d/tri_mesh.h"

#include <cstdint>
#include <vector>

namespace evomesh::core2d {

class CavityInserter {
public:
  explicit CavityInserter(TriMesh& mesh);

  /// The legality check (changes nothing): finds the cavity of p seeded at `seed`, which must hold p
  /// (inside or on its boundary). With `split` (a constrained halfedge of `seed`: on the domain
  /// boundary or on an interface), the cavity replaces that edge. Returns None when a cavity exists.
  Refusal find_cavity(const Vec3& p, FaceHandle seed, HalfedgeHandle split = HalfedgeHandle());

  /// The faces and the boundary loop of the last cavity found (valid until the next call).
  const std::vector<FaceHandle>& cavity() const { return cavity_; }
  const std::vector<HalfedgeHandle>& cavity_boundary() const { return boundary_; }
  /// Whether the last find_cavity had to shrink the Delaunay cavity to make it valid (the fan may
  /// then leave edges that are not locally Delaunay; the caller swaps them).
  bool shrunk() const { return shrunk_; }
  /// The first constrained edge (a halfedge of the cavity's boundary, on the domain boundary or an
  /// interface) whose diametral circle holds p strictly, or an invalid handle. Delaunay refinement
  /// splits it instead of inserting p.
  HalfedgeHandle encroached_boundary_edge(const Vec3& p) const;
  /// The cavity's faces as stable vertex ids, 3 per face (for the operation log).
  const std::vector<std::int64_t>& cavity_ids();

  /// Inserts p into the cavity found by the last successful find_cavity(p, ...) (asserted) and
  /// returns the new vertex. `new_faces()` lists the fan.
  VertexHandle insert(const Vec3& p);
  const std::vector<FaceHandle>& new_faces() const { return new_faces_; }

private:
  bool in_cavity(FaceHandle f) const { return static_cast<std::size_t>(f.idx()) < mark_.size() && mark_[static_cast<std::size_t>(f.idx())]; }
  void set_mark(FaceHandle f, bool on);
  void clear_marks();
  void reconnect_from_seed();
  void collect_boundary();
  bool remove_face(FaceHandle f);
  bool on_perimeter(HalfedgeHandle h) const;
  void retriangulate(VertexHandle v);

  TriMesh& mesh_;
  FaceHandle seed_;
  HalfedgeHandle split_;            // boundary split mode: the boundary edge's interior halfedge
  HalfedgeHandle interface_split_;  // interface split mode: the seed's halfedge on the interface
  FaceHandle partner_;              // interface split mode: the face beyond it
  bool found_ = false;
  bool shrunk_ = false;
  Vec3 point_{0, 0, 0};
  std::vector<FaceHandle> cavity_;
  std::vector<HalfedgeHandle> boundary_;
  std::vector<char> mark_;
  std::vector<FaceHandle> scratch_faces_;
  std::vector<VertexHandle> scratch_vertices_;
  std::vector<int> vertex_count_;
  std::vector<std::int64_t> cavity_ids_;
  std::vector<FaceHandle> new_faces_;
  std::vector<HalfedgeHandle> perimeter_;          // the cavity's perimeter in order (retriangulate)
  std::vector<VertexHandle> perimeter_vertices_;   // perimeter_[i] starts at perimeter_vertices_[i]
  std::vector<int> fan_ids_;                      // new_faces_ by index (the element fields' patch)
  std::vector<int> perimeter_regions_;             // the region of perimeter_[i]'s old triangle
  std::vector<EdgeHandle> spare_edges_;            // the edges relinked as spokes
  std::vector<HalfedgeHandle> spoke_in_;           // spoke_in_[i]: perimeter_vertices_[i] -> p
};

}  // namespace evomesh::core2d
