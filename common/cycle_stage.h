// The vocabulary of the dynamic adaptation cycle (paper section 5) shared by 2D and 3D: the six
// stages, named the same everywhere (reports, frames, viewer), and what one cycle did.
#pragma once

#include <array>
#include <cstddef>

namespace evomesh {

enum class CycleStage { Move, Coarsen, Swap, Boundary, Rho, Enrich };
constexpr int kCycleStages = 6;
const char* to_string(CycleStage stage);

/// What an enrichment stage did, counted the same way in both dimensions (3D: with the sliver
/// removal that ends it: its swaps, its insertions and its refusals).
struct EnrichmentCounts {
  std::size_t insertions = 0, boundary_splits = 0, swaps = 0, refused = 0;
  bool exhausted = false;  // the pass ended at its work bound with elements still to refine (2D)
};

/// What one cycle did (the per-cycle entry of the report).
struct CycleRecord {
  int cycle = 0;
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0, substeps = 0, refused = 0;
  int rounds = 0;          // rounds of the six stages this cycle needed (1 when the move went all the way)
  int settle_rounds = 0;   // rounds of the five stages after the move with nothing moved (settle_rounds)
  double sigma_min = 1.0;  // the smallest sigma_min of the move, against the stage start
  std::array<double, kCycleStages> stage_seconds{};
  bool move_failed = false;
  /// (coarsen + swap + boundary + rho + enrich) / all: the paper's share of the cycle that adaptation takes.
  double adaptation_share() const;
};

}  // namespace evomesh
