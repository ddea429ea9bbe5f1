#include "core2d/static_adaptation.h"

#include "common/static_adaptation_impl.h"

namespace evomesh {
template class StaticAdaptation<core2d::TriMesh>;
}  // namespace evomesh
