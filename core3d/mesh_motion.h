// Mesh movement of a tetrahedral mesh (paper sections 6 and 8): the names of the generic movement
// (common/mesh_motion.h: the stage and its deformation monitor; common/jacobi_motion.h,
// laplace_motion.h, elastic_motion.h: the schemes; common/motion_topology.h: their connectivity
// and eq 5) for TetMesh. Everything is written once for both dimensions; the tetrahedral rule of which
// boundary vertex moves how is core3d/boundary_motion.h.
#pragma once

#include "common/mesh_motion.h"
#include "core3d/boundary_motion.h"
#include "core3d/mesh_traits.h"
#include "core3d/tet_mesh.h"

namespace evomesh {
extern template class MeshMover<core3d::TetMesh>;  // core3d/mesh_motion.cpp
}  // namespace evomesh
