#include "common/pipeline.h"

namespace evomesh {

const char* to_string(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::Swap: return "swap";
    case PipelineStage::Rho: return "rho";
    case PipelineStage::Coarsen: return "coarsen";
    case PipelineStage::Enrich: return "enrich";
    case PipelineStage::Slivers: return "sliver";
  }
  return "?";
}

}  // namespace evomesh
