// What the generic drivers of common/ reach for a TriMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the planar operators and hooks, one entry per need.
#pragma once

#include "common/boundary_motion.h"
#include "common/simplex_mesh.h"
#include "core2d/boundary_motion.h"
#include "core2d/tri_mesh.h"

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
};

}  // namespace evomesh
