// Mesh movement of a triangle mesh (paper sections 6 and 8): the names of the generic movement
// (common/mesh_motion.h: the stage and its deformation monitor; common/jacobi_motion.h,
// laplace_motion.h, elastic_motion.h: the schemes; common/motion_topology.h: their connectivity
// and eq 5) for TriMesh. Everything is written once for both dimensions; the triangle rule of which
// boundary vertex moves how is core2d/boundary_motion.h.
#pragma once

#include "common/mesh_motion.h"
#include "core2d/boundary_motion.h"
#include "core2d/mesh_traits.h"
#include "core2d/tri_mesh.h"

namespace evomesh {
extern template class MeshMover<core2d::TriMesh>;  // core2d/mesh_motion.cpp
}  // namespace evomesh
