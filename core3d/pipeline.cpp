#include "core3d/pipeline.h"

#include "common/pipeline_impl.h"

namespace evomesh {
template class Pipeline<core3d::TetMesh>;
}  // namespace evomesh
