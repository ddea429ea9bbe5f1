// What the generic drivers of common/ reach for a TetMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the tetrahedral operators and hooks, one entry per need.
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/mesh_motion.h"
#include "common/simplex_mesh.h"
#include "core3d/boundary_motion.h"
#include "core3d/coarsening.h"
#include "core3d/tet_mesh.h"

#include <array>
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
