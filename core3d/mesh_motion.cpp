// The movement stage, instantiated once for TetMesh (common/mesh_motion_impl.h).
#include "core3d/mesh_motion.h"

#include "common/mesh_motion_impl.h"

namespace evomesh {
template class MeshMover<core3d::TetMesh>;
}  // namespace evomesh
