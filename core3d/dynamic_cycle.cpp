#include "core3d/dynamic_cycle.h"

#include "common/dynamic_cycle_impl.h"

namespace evomesh {
template class DynamicCycle<core3d::TetMesh>;
}  // namespace evomesh
