// What the generic drivers of common/ reach for a TetMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the tetrahedral operators and hooks, one entry per need.
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/mesh_motion.h"
#include "common/simplex_mesh.h"
#include "core3d/boundary_motion.h"
#include "core3d/coarsening.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <map>

namespace evomesh {

template <>
struct MeshTraits<core3d::TetMesh> {
  // --- movement (common/mesh_motion.h) ---
  /// Which boundary vertex takes which motion and slides along which wall (core3d/boundary_motion.h).
  using ResolvedBoundaryMotion = core3d::ResolvedBoundaryMotion;
  /// The exact boundary shapes that follow rigid motions: the mesh's surfaces, by tag.
  using Shapes = std::map<int, core3d::SurfaceShape>;
  static Shapes shapes(const core3d::TetMesh& mesh) { return mesh.surfaces(); }
  /// The surfaces of the stage start carried to parameter s (core3d::moved_surface).
  static void move_shapes(core3d::TetMesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s);

  // --- the length density (common/length_density.h) ---
  /// visit(a, b) once for every boundary edge (2D: the boundary edges in edge order; 3D: the edges of
  /// the boundary faces, each once, in increasing vertex order).
  template <class Visit>
  static void for_each_boundary_edge(const core3d::TetMesh& mesh, Visit&& visit) {
    core3d::for_each_boundary_edge(mesh, visit);
  }
  /// The P1 Laplace solve of rho inside, with the rho of `on_boundary` vertices as Dirichlet data.
  static LaplaceReport solve_density_interior(core3d::TetMesh& mesh, const std::vector<std::uint8_t>& on_boundary,
                                              const LaplaceOptions& options) {
    return core3d::solve_density_interior(mesh, on_boundary, options);
  }

  // --- coarsening (common/coarsening.h) ---
  using CoarseningOptions = core3d::CoarseningOptions;
  using EdgeCollapser = core3d::EdgeCollapser;
  static CoarseningMarker<core3d::TetMesh> size_marker(double size_factor) { return core3d::size_marker(size_factor); }
  /// A queued tetrahedron is the same when its slot holds the same four vertices in the same order.
  static bool same_element(const std::array<int, 4>& a, const std::array<int, 4>& b) { return a == b; }
};

// The drivers are compiled once each for TetMesh (core3d/mesh_motion.cpp, core3d/coarsening.cpp).
extern template class MeshMover<core3d::TetMesh>;
extern template class Coarsener<core3d::TetMesh>;

}  // namespace evomesh
