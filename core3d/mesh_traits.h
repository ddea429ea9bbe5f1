// What the generic drivers of common/ reach for a TetMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the tetrahedral operators and hooks, one entry per need.
#pragma once

#include "common/boundary_motion.h"
#include "common/simplex_mesh.h"
#include "core3d/boundary_motion.h"
#include "core3d/tet_mesh.h"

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
};

}  // namespace evomesh
