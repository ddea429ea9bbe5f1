// The dynamic adaptation cycle (paper section 5): move, coarsen, enrich, repeated for any homotopic
// deformation of the domain. Every intermediate state is a valid mesh: each is obtained from the
// previous one by a movement sub-step, an edge collapse, a swap or a point insertion.
//
// The stages of one cycle, in this order and with these names everywhere (reports, frames, viewer):
//   move      the boundary takes its displacement for this cycle; the interior follows by the chosen
//             scheme (Jacobi eqs 10-11, Laplace eq 5, elasticity eqs 6-9) under the deformation
//             monitor of section 8 (mesh_motion.h): sub-steps, halving, never an inverted mesh;
//   coarsen   edge collapse of the triangles chosen by a combined deformation and quality rule
//             (section 8): a triangle is marked when its deformation since the stage start compressed
//             it (sigma_min < coarsen_sigma), when its minimum angle fell below coarsen_angle_deg, or
//             when it is smaller than rho (longest edge < size_factor rho: the compressed region ahead
//             of a moving body); the priority is the largest of the three ratios;
//   swap      Delaunay swaps (the constrained Delaunay triangulation of the coarsened points);
//   boundary  boundary enrichment (section 7 in 2D): a boundary edge longer than twice the shorter of
//             its neighbours on its curve, or stretched to more than boundary_stretch times its length
//             before the move, is split at its midpoint on the true curve (exact, or Hermite eq 13);
//   rho       the length density from the boundary (means, Laplace) or the user's rho, carried;
//   enrich    CPI (or Voronoi-segment) insertion to rho (enrichment.h).
// A move that cannot go all the way (the monitor's halvings run out after some progress) keeps what
// it reached; the cycle then coarsens, swaps and enriches as usual and moves the rest in a further
// round of the six stages (at most max_rounds per cycle). A move that makes no progress at all fails
// the cycle (failed(): the mesh is the last valid state).
//
// The driver is resumable: step() makes exactly one elementary attempt (a movement sub-step, a
// collapse, a swap, a split, an insertion), crossing into the next stage when one is finished; the
// rho stage is one attempt. A listener hears the end of every stage (to write frames).
#pragma once

#include "core2d/coarsening.h"
#include "common/cycle_stage.h"
#include "common/operation_log.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/enrichment.h"
#include "core2d/mesh_motion.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace evomesh::core2d {

using evomesh::CycleRecord;  // (common/cycle_stage.h)
using evomesh::CycleStage;
using evomesh::kCycleStages;
using evomesh::to_string;

struct DynamicCycleOptions {
  MeshMotionOptions motion = cycle_motion_options();  // the scheme and the monitor (sigma_min >= 0.1, 10
                                     // halvings, a round stops at sigma_min 0.15)
  double coarsen_sigma = 0.5;        // coarsen where sigma_min of the move fell below this
  double coarsen_angle_deg = 20.0;   // ... or the minimum angle fell below this
  CoarseningOptions coarsening;      // ... or the triangle is smaller than rho (size_factor), and the collapse rules
  double boundary_stretch = 1.5;     // split a boundary edge stretched beyond this factor by the move
  bool rho_from_boundary = true;     // recompute rho from the boundary each cycle (false: keep the user's)
  int max_rounds = 8;                // a cycle whose move could not go all the way (the monitor's halvings
                                     // ran out after some progress) adapts and moves the rest again: at
                                     // most this many rounds of the six stages per cycle
  EnrichmentOptions enrichment;      // CPI by default
};

class CycleListener {
public:
  virtual ~CycleListener() = default;
  /// After each stage of each cycle (the mesh may hold deleted elements).
  virtual void on_stage_end(int cycle, CycleStage stage, const TriMesh& mesh) = 0;
};

class DynamicCycle {
public:
  /// `motion` is the boundary displacement of ONE cycle; `n_cycles` cycles are run. rho must be set
  /// when rho_from_boundary is false.
  DynamicCycle(TriMesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions& options = {},
               OperationObserver* observer = nullptr, CycleListener* listener = nullptr);
  ~DynamicCycle();
  /// One elementary attempt; Done when every cycle is over, or the move failed (failed()).
  StepStatus step();
  /// Runs everything; false when a move failed (the mesh is valid, as it was before that sub-step).
  bool run();
  bool failed() const { return failed_; }
  int cycle() const { return cycle_; }
  CycleStage stage() const { return stage_; }
  const std::vector<CycleRecord>& records() const { return records_; }
  /// The current movement driver during the move stage (nullptr otherwise), for sigma_min views.
  const MeshMover<TriMesh>* mover() const { return mover_.get(); }

private:
  void begin_stage();
  void end_stage();
  StepStatus step_boundary();
  double coarsen_priority(const TriMesh& mesh, FaceHandle f) const;

  TriMesh& mesh_;
  BoundaryMotion motion_;          // one cycle's motion
  BoundaryMotion round_motion_;    // what the current round still has to move
  int n_cycles_;
  DynamicCycleOptions options_;
  OperationObserver* observer_;
  CycleListener* listener_;
  int cycle_ = 0;
  CycleStage stage_ = CycleStage::Move;
  bool stage_started_ = false;
  bool failed_ = false;
  bool finished_ = false;
  std::unique_ptr<MeshMover<TriMesh>> mover_;
  std::unique_ptr<Coarsener<TriMesh>> coarsener_;
  std::unique_ptr<DelaunaySwapper> swapper_;
  std::unique_ptr<Enricher> enricher_;
  std::unique_ptr<CavityInserter> inserter_;
  std::vector<double> sigma_min_;                          // by face idx, from the last move
  std::vector<double> area_after_move_;                    // by face idx: faces coarsening changed are not judged by sigma
  bool rho_done_ = false;
  bool partial_ = false;  // the current round's move stopped short: another round follows
  std::unordered_map<std::uint64_t, double> length_before_;  // boundary edge (by vertex ids) -> length before the move
  std::vector<EdgeHandle> boundary_queue_;
  std::vector<CycleRecord> records_;
  std::chrono::steady_clock::time_point stage_clock_;
};

}  // namespace evomesh::core2d
