#include "common/cycle_stage.h"

namespace evomesh {

const char* to_string(CycleStage stage) {
  switch (stage) {
    case CycleStage::Move: return "move";
    case CycleStage::Coarsen: return "coarsen";
    case CycleStage::Swap: return "swap";
    case CycleStage::Boundary: return "boundary";
    case CycleStage::Rho: return "rho";
    case CycleStage::Enrich: return "enrich";
  }
  return "?";
}

double CycleRecord::adaptation_share() const {
  double all = 0;
  for (double s : stage_seconds) all += s;
  const double move = stage_seconds[static_cast<std::size_t>(CycleStage::Move)];
  return all > 0 ? (all - move) / all : 0.0;
}

}  // namespace evomesh
