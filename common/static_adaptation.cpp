#include "common/static_adaptation.h"

namespace evomesh {

const char* to_string(AdaptationStage stage) {
  switch (stage) {
    case AdaptationStage::Estimate: return "estimate";
    case AdaptationStage::Coarsen: return "coarsen";
    case AdaptationStage::Swap: return "swap";
    case AdaptationStage::Enrich: return "enrich";
  }
  return "?";
}

}  // namespace evomesh
