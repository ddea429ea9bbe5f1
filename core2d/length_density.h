// The length density function rho of paper section 3 on a triangle mesh: the functions are written
// once for both dimensions (common/length_density.h, whose essay says what rho is, where it comes
// from and how the Laplace problem is posed and clamped); here is the planar assembly they call.
//
// 2D conventions
//  - A boundary vertex is a vertex of a boundary edge; its boundary edges are its two (the mean of
//    their lengths is its rho from the boundary).
//  - K is the cotangent matrix: K_ij = -(cot a_ij + cot b_ij) / 2 for the two angles opposite edge ij
//    (one at the boundary) and K_ii = -sum_j K_ij, assembled around each interior vertex.
//  - Deleted vertices and faces (OpenMesh status) are skipped; a vertex in no live face keeps its rho.
#pragma once

#include "common/length_density.h"
#include "core2d/mesh_traits.h"
#include "core2d/tri_mesh.h"

#include <cstdint>
#include <vector>

namespace evomesh::core2d {

/// The Laplace solve of common/length_density.h on a triangle mesh: every live, non-isolated vertex
/// that is not `on_boundary` is an unknown; the others keep their rho (the Dirichlet data).
LaplaceReport solve_density_interior(TriMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options);

}  // namespace evomesh::core2d

namespace evomesh::core2d {

/// Ruppert's local feature size of the constrained edges of a triangle mesh: the floor of what
/// enrichment may be asked to resolve (core2d/enrichment.h).
///
/// The features are the constrained edges (boundary and interfaces) as they are when the index is
/// built, "the input", and their end vertices. lfs(p) is the radius of the smallest disk centred at
/// p that meets two features that are not incident (J. Ruppert, "A Delaunay refinement algorithm
/// for quality 2-dimensional mesh generation", J. Algorithms 18, 1995, section 2): two distinct
/// vertices, an edge and a vertex not its end, two edges without a common end. Two edges meeting at
/// a vertex are incident, so lfs does not shrink towards the apex of an input angle, however small
/// (Ruppert's analysis fails there, and the cluster rules of the enricher take over); it is small
/// between nearly touching boundaries, across a thin slit and at a notch:
///
///        p on the wall of a slit          at a vertex v of a notch of side s
///     ==========p===========             ____      ____
///               | w   (lfs = w)              |_v__|        lfs(v) = s: the notch's next corner
///     ======================
///
/// Here: at an input vertex v, the distance to the nearest input edge that does not end at v (a
/// neighbour along the boundary counts: its own edge's far end); on an input edge E = (A, B), at a
/// point p, the smallest of max(|pA|, |pB|) (the disk meets A and B), the distance to every input
/// edge without a common end with E, and to the far end of every input edge sharing one end with E.
/// Only features within `cutoff` of the point are looked at (enrichment needs min(rho, lfs)): the
/// answer is min(lfs, cutoff). A uniform grid of cells about the mean input edge long holds the
/// edges, and a query visits the rings of cells around the point until they are farther than its
/// best answer or the cutoff, so a query costs O(1) on a boundary spaced about like rho.
class FeatureSize {
public:
  FeatureSize() = default;
  /// Indexes the mesh's constrained edges now; input edge i is the i-th constrained edge by index.
  explicit FeatureSize(const TriMesh& mesh);
  std::size_t n_input_edges() const { return edges_.size(); }
  /// The input edge that the constrained edge e is (-1 when e was not constrained at construction).
  int input_edge(EdgeHandle e) const;
  /// The input edge i's ends (vertex indices).
  int edge_from(int i) const { return edges_[static_cast<std::size_t>(i)].va; }
  int edge_to(int i) const { return edges_[static_cast<std::size_t>(i)].vb; }
  /// min(lfs, cutoff) at the input vertex v, at p (a vertex of an input edge, and its position).
  double at_vertex(VertexHandle v, const Vec3& p, double cutoff) const;
  /// min(lfs, cutoff) at the point p of input edge i.
  double on_edge(int i, const Vec3& p, double cutoff) const;
  /// min(lfs, cutoff) over the whole input edge i.
  double over_edge(int i, double cutoff) const;

private:
  struct Edge {
    Vec3 a, b;
    int va, vb;
  };
  template <class Visit>
  void visit_near(const Vec3& lo, const Vec3& hi, double* best, Visit visit) const;
  std::vector<Edge> edges_;
  std::vector<int> edge2input_;        // by edge index, -1 for unconstrained edges
  std::vector<int> cell_start_;        // compressed rows: the input edges of each grid cell
  std::vector<int> cell_edges_;
  double x0_ = 0, y0_ = 0, cell_ = 1;  // the grid: origin and cell side
  int nx_ = 0, ny_ = 0;
  mutable std::vector<unsigned> seen_; // per input edge, the stamp of the last query that saw it
  mutable unsigned stamp_ = 0;
};

}  // namespace evomesh::core2d
