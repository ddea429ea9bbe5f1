// What the generic drivers of common/ reach for a TriMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the planar operators and hooks, one entry per need.
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/mesh_motion.h"
#include "common/simplex_mesh.h"
#include "core2d/boundary_motion.h"
#include "core2d/coarsening.h"
#include "core2d/length_density.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <cstdint>
#include <vector>

namespace evomesh {

template <>
struct MeshTraits<core2d::TriMesh> {
  // --- movement (common/mesh_motion.h) ---
  /// Which boundary vertex takes which motion and slides along which curve (core2d/boundary_motion.h).
  using ResolvedBoundaryMotion = core2d::ResolvedBoundaryMotion;
  /// The exact boundary shapes that follow rigid motions: the mesh's curves.
  using Shapes = std::vector<core2d::BoundaryCurve>;
  static Shapes shapes(const core2d::TriMesh& mesh) { return mesh.curves(); }
  /// The curves of the stage start carried to parameter s (core2d::moved_curve).
  static void move_shapes(core2d::TriMesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s);

  // --- the length density (common/length_density.h) ---
  /// visit(a, b) once for every boundary edge (2D: the boundary edges in edge order; 3D: the edges of
  /// the boundary faces, each once, in increasing vertex order).
  template <class Visit>
  static void for_each_boundary_edge(const core2d::TriMesh& mesh, Visit&& visit) {
    mesh.for_each_boundary_facet([&](const std::array<int, 2>& edge, int) { visit(edge[0], edge[1]); });
  }
  /// The P1 Laplace solve of rho inside, with the rho of `on_boundary` vertices as Dirichlet data.
  static LaplaceReport solve_density_interior(core2d::TriMesh& mesh, const std::vector<std::uint8_t>& on_boundary,
                                              const LaplaceOptions& options) {
    return core2d::solve_density_interior(mesh, on_boundary, options);
  }

  // --- coarsening (common/coarsening.h) ---
  using CoarseningOptions = core2d::CoarseningOptions;
  using EdgeCollapser = core2d::EdgeCollapser;
  static CoarseningMarker<core2d::TriMesh> size_marker(double size_factor) { return core2d::size_marker(size_factor); }
  /// A queued triangle is the same when its vertices are, in the same cyclic order (OpenMesh may
  /// start a face at another halfedge after a collapse nearby).
  static bool same_element(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    for (int s = 0; s < 3; ++s)
      if (a[0] == b[s] && a[1] == b[(s + 1) % 3] && a[2] == b[(s + 2) % 3]) return true;
    return false;
  }
};

// The drivers are compiled once each for TriMesh (core2d/mesh_motion.cpp, core2d/coarsening.cpp).
extern template class MeshMover<core2d::TriMesh>;
extern template class Coarsener<core2d::TriMesh>;

}  // namespace evomesh
