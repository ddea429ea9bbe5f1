#include "core3d/static_adaptation.h"

#include "common/static_adaptation_impl.h"

namespace evomesh {
template class StaticAdaptation<core3d::TetMesh>;
}  // namespace evomesh
