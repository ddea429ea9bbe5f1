// The 3-2 edge swap (paper section 2, ref [3]): three tetrahedra around an interior edge a-b become
// two sharing the triangle of the edge's ring, the reverse of the 2-3 face swap (core3d/face_swap.h).
//
//              a                              a
//             /|\                            / \  .
//            / | \                          /   \  .
//          r0--|--r2      swap_32         r0-----r2     (a b r0 r1) (a b r1 r2) (a b r2 r0)
//            \ | /        ------->          \ r1/       become (r0 r1 r2 a) and (r0 r1 r2 b),
//             \|/   r1 behind                 \ /       oriented positively
//              b                              b
//
// Conventions: an edge is named by a tetrahedron t and its local edge k, with the corners
// tet_edge_vertices[k] of common/element_quality.h ({0,1} {0,2} {0,3} {1,2} {1,3} {2,3}).
// Its ring (edge_ring) lists the tetrahedra around it and the ring vertices r_i in the order of a walk
// across faces, so that tetrahedron i of the ring holds a, b, r_i and r_{i+1} and (a, b, r_i, r_{i+1})
// is positive (a = corner tet_edge_vertices[k][0] of t, b the other end). The 3-2 swap is valid
// exactly when a and b lie strictly on opposite sides of the plane of r0 r1 r2 (exact orient3d): the
// edge then pierces the triangle, and the two new tetrahedra tile the three old ones.
//
// General edge removal (the n-to-(2n-4) swap of ref [3], as in Shewchuk's "Two discrete optimization
// algorithms for the topological improvement of tetrahedral meshes"): the n tetrahedra around an
// interior edge a-b are replaced by the 2(n-2) tetrahedra (a, ri, rj, rk) and (b, ri, rk, rj) over a
// triangulation {(ri, rj, rk), i < j < k} of the ring polygon r0 ... r(n-1). The triangulation is
// the one maximizing the worst quality of the new tetrahedra (dynamic programming over the
// polygon's triangulations, Klincsek's O(n^3)), with quality the mean ratio
// (tetrahedron_quality().shape, a construction used only to rank); every new tetrahedron must then
// be Positive by the exact orient3d, and the removal is done only when it raises the worst quality of
// the ring. For n = 3 the only triangulation is the 3-2 swap; for n = 4 the two triangulations are
// the two diagonals of the ring quadrilateral (the 4-4 swap), both tried, the better kept (the
// boundary counterpart, two flat boundary faces, is the 2-2 swap of core3d/boundary_face_swap.h).
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <vector>

namespace evomesh::core3d {

/// The tetrahedra around edge k of t (starting with t) and the ring vertices (see the header).
/// Returns false, with the part walked so far, when the walk meets a boundary face (a boundary edge).
bool edge_ring(const TetMesh& mesh, int t, int edge, std::vector<int>& ring_tets, std::vector<int>& ring_vertices);

/// Whether edge k of t can be swapped 3-2 (changes nothing): Boundary for a boundary edge, Topology
/// when the edge is not surrounded by exactly three tetrahedra, NotConvex when the edge does not
/// pierce the triangle of its ring. None when it can.
Refusal can_swap_32(const TetMesh& mesh, int t, int edge);

/// Performs the swap (precondition: can_swap_32 == None, asserted) and returns the two new
/// tetrahedra, the one holding a = t's corner tet_edge_vertices[k][0] first. They take t's region;
/// neighbours and boundary faces are relinked, vertex seeds updated.
std::array<int, 2> swap_32(TetMesh& mesh, int t, int edge);

struct EdgeRemovalOptions {
  int max_ring = 7;              // rings of more tetrahedra are refused (Topology): cost grows as n^3
  double min_improvement = 0.0;  // the new worst quality must exceed the old one by more than this
};

/// The outcome of can_remove_edge: None with the qualities, or why not (Boundary: a boundary edge;
/// Topology: a ring larger than options.max_ring; Quality: the best triangulation does not raise the
/// worst quality; Inversion: it does, but one of its tetrahedra is not Positive by the exact orient3d).
struct EdgeRemoval {
  Refusal refusal = Refusal::None;
  int n_ring = 0;            // tetrahedra around the edge
  double old_quality = 0.0;  // worst mean ratio of the ring's tetrahedra
  double new_quality = 0.0;  // worst mean ratio of the best replacement (when one was found)
};

/// Edge removal with its scratch arrays (the ring, the new tetrahedra) kept between calls: once warm,
/// a plan and a removal allocate nothing (the SliverRemover's; can_remove_edge and remove_edge wrap
/// a temporary one).
class EdgeRemover {
public:
  explicit EdgeRemover(const EdgeRemovalOptions& options = {});
  /// The legality check and the best triangulation of edge k of t (changes nothing).
  const EdgeRemoval& plan(const TetMesh& mesh, int t, int edge);
  /// Performs the last plan (precondition: it was None (legal) and the mesh has not changed since;
  /// asserted) and returns the 2 (n - 2) new tetrahedra (valid until the next call). They take t's
  /// region. A plan is performed at most once.
  const std::vector<int>& remove(TetMesh& mesh);
  /// The tetrahedra around the edge of the last plan, and its ring vertices (see edge_ring).
  const std::vector<int>& ring_tets() const { return ring_tets_; }
  const std::vector<int>& ring_vertices() const { return ring_vertices_; }
  const EdgeRemovalOptions& options() const { return options_; }

private:
  EdgeRemovalOptions options_;
  EdgeRemoval result_;
  int t_ = -1, edge_ = -1;
  std::array<int, 4> t_vertices_{};
  std::vector<int> ring_tets_, ring_vertices_, created_;
  std::vector<std::array<int, 4>> new_tets_;
  std::vector<double> best_;  // Klincsek's programme: the best worst quality of each sub-polygon
  std::vector<int> split_;    // and its best apex, n x n by rows
  std::vector<int> stack_;    // the intervals still to triangulate, as (i, j) pairs
};

EdgeRemoval can_remove_edge(const TetMesh& mesh, int t, int edge, const EdgeRemovalOptions& options = {});
/// Removes edge k of t (precondition: can_remove_edge(...).refusal == None with the same options,
/// asserted) and returns the 2 (n - 2) new tetrahedra. They take t's region.
std::vector<int> remove_edge(TetMesh& mesh, int t, int edge, const EdgeRemovalOptions& options = {});

}  // namespace evomesh::core3d
