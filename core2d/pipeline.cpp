#include "core2d/pipeline.h"

#include "common/pipeline_impl.h"

namespace evomesh {
template class Pipeline<core2d::TriMesh>;
}  // namespace evomesh
