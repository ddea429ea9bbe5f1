#include "common/operation_log.h"

namespace evomesh {

const char* to_string(OperationKind kind) {
  switch (kind) {
    case OperationKind::Swap: return "swap";
    case OperationKind::Insertion: return "insertion";
    case OperationKind::BoundarySplit: return "boundary-split";
    case OperationKind::Collapse: return "collapse";
    case OperationKind::MoveSubstep: return "move-substep";
    case OperationKind::Smooth: return "smooth";
  }
  return "?";
}

const char* to_string(Refusal refusal) {
  switch (refusal) {
    case Refusal::None: return "none";
    case Refusal::Boundary: return "boundary";
    case Refusal::NotConvex: return "not convex";
    case Refusal::AlreadyDelaunay: return "already Delaunay";
    case Refusal::Topology: return "topology (link condition)";
    case Refusal::Inversion: return "would invert an element";
    case Refusal::Quality: return "quality below the bound";
    case Refusal::OutsideDomain: return "outside the domain";
    case Refusal::Encroachment: return "encroaches a boundary edge";
    case Refusal::NoCavity: return "no visible cavity";
    case Refusal::TooSmall: return "below the size guard";
    case Refusal::Stale: return "stale";
    case Refusal::Exhausted: return "limit reached";
  }
  return "?";
}

void OperationCounter::on_operation(const OperationEvent& event) {
  const auto k = static_cast<std::size_t>(event.kind);
  if (event.applied()) ++applied_[k];
  else ++refused_[k];
}

}  // namespace evomesh
