// The movement stage, instantiated once for TriMesh (common/mesh_motion_impl.h).
#include "core2d/mesh_motion.h"

#include "common/mesh_motion_impl.h"

namespace evomesh {
template class MeshMover<core2d::TriMesh>;
}  // namespace evomesh
