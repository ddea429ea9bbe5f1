// The dynamic adaptation cycle in 3D (paper sections 5-8): move, coarsen, swap, boundary, rho,
// enrich, repeated for any homotopic deformation of the domain; the counterpart of
// core2d/dynamic_cycle.h, with the same stages, names, record and report schema
// (common/cycle_stage.h). Every intermediate state is a valid mesh: each is obtained from the
// previous one by a movement sub-step, an edge collapse, a swap, a split or a point insertion.
//
// The stages of one cycle:
//   move      the boundary takes its displacement for this cycle; the interior follows by the chosen
//             scheme (Jacobi eqs 10-11, Laplace eq 5, elasticity eqs 6-9) under the deformation
//             monitor of section 8 (core3d/mesh_motion.h): sub-steps, halving, never an inverted mesh;
//   coarsen   edge collapse (core3d/edge_collapse.h) of the tetrahedra chosen by the combined rule of
//             section 8: marked when the move compressed it (sigma_min of its 3x3 deformation matrix
//             against the stage start below coarsen_sigma), when its minimum dihedral angle fell below
//             coarsen_dihedral_deg, or when it is smaller than rho (longest edge < size_factor rho);
//             the priority is the largest of the three ratios;
//   swap      sliver removal by swaps only (core3d/sliver_removal.h without point insertion: edge
//             removal, 3-2, 2-3, 2-2 on flat boundary faces), the 3D counterpart of the Delaunay swaps;
//   boundary  boundary enrichment (section 7, core3d/boundary_enrichment.h): a boundary face whose
//             longest edge exceeds twice its shortest, or is too long for rho, has its longest edge
//             bisected at the Hermite midpoint of eqs 12-13 (or on the tag's exact surface);
//   rho       the length density from the boundary (means, or per-tag spacings, then Laplace) or the
//             user's rho, carried;
//   enrich    circumcenter insertion to rho, then sliver removal (core3d/enrichment.h).
// A move that cannot go all the way keeps what it reached; the cycle adapts and moves the rest in a
// further round of the six stages (at most max_rounds per cycle). A move that makes no progress at
// all fails the cycle (failed(): the mesh is the last valid state).
//
// The driver is resumable: step() makes exactly one elementary attempt, crossing into the next stage
// when one is finished; the rho stage is one attempt. A listener hears the end of every stage.
#pragma once

#include "common/cycle_stage.h"
#include "common/operation_log.h"
#include "core3d/boundary_enrichment.h"
#include "core3d/coarsening.h"
#include "core3d/enrichment.h"
#include "core3d/mesh_motion.h"
#include "core3d/sliver_removal.h"
#include "core3d/tet_mesh.h"

#include <chrono>
#include <map>
#include <memory>
#include <vector>

namespace evomesh::core3d {

using evomesh::CycleRecord;
using evomesh::CycleStage;
using evomesh::kCycleStages;
using evomesh::to_string;

struct DynamicCycleOptions {
  MeshMotionOptions motion;  // the scheme and the monitor (sigma_min >= 0.1, 10
                                       // halvings, a round stops at sigma_min 0.15)
  double coarsen_sigma = 0.5;          // coarsen where sigma_min of the move fell below this
  double coarsen_dihedral_deg = 10.0;  // ... or the minimum dihedral angle fell below this
  CoarseningOptions coarsening;        // ... or the tetrahedron is smaller than rho (size_factor), and the collapse rules
  SliverRemovalOptions swaps;          // the swap stage (insert_points is forced off)
  BoundaryEnrichmentOptions boundary;  // the boundary stage
  bool rho_from_boundary = true;       // recompute rho from the boundary each cycle (false: keep the user's)
  double size = 0.0;                   // > 0: the rho stage instead gives every boundary vertex the spacing
  std::map<int, double> tag_size;      //   of its tags (tag_size, else size) and solves Laplace inside
                                       //   (section 3 with prescribed boundary values, as the mesher
                                       //   does): rho follows the moving boundary without drifting, where
                                       //   the mean boundary edge lengths shrink with every boundary split
  int max_rounds = 8;                  // rounds of the six stages per cycle when a move stops short
  EnrichmentOptions enrichment;        // the enrich stage (ends with sliver removal)
};

class CycleListener {
public:
  virtual ~CycleListener() = default;
  /// After each stage of each cycle (the mesh may hold deleted elements).
  virtual void on_stage_end(int cycle, CycleStage stage, const TetMesh& mesh) = 0;
};

class DynamicCycle {
public:
  /// `motion` is the boundary displacement of ONE cycle; `n_cycles` cycles are run. rho must be set
  /// when rho_from_boundary is false.
  DynamicCycle(TetMesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions& options = {},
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
  /// The current movement driver during the move stage (nullptr otherwise).
  const MeshMover<TetMesh>* mover() const { return mover_.get(); }

private:
  void begin_stage();
  void end_stage();
  double coarsen_priority(const TetMesh& mesh, int t) const;

  TetMesh& mesh_;
  BoundaryMotion motion_;        // one cycle's motion
  BoundaryMotion round_motion_;  // what the current round still has to move
  int n_cycles_;
  DynamicCycleOptions options_;
  OperationObserver* observer_;
  CycleListener* listener_;
  int cycle_ = 0;
  CycleStage stage_ = CycleStage::Move;
  bool stage_started_ = false;
  bool failed_ = false;
  bool finished_ = false;
  bool partial_ = false;
  bool rho_done_ = false;
  std::unique_ptr<MeshMover<TetMesh>> mover_;
  std::unique_ptr<Coarsener<TetMesh>> coarsener_;
  std::unique_ptr<SliverRemover> swapper_;
  std::unique_ptr<BoundaryEnricher> boundary_;
  std::unique_ptr<Enricher> enricher_;
  std::vector<double> sigma_min_;          // by tetrahedron slot, from the last move
  std::vector<std::array<int, 4>> moved_;  // by slot: the tetrahedron the move judged (a changed slot is not judged by sigma)
  std::vector<CycleRecord> records_;
  std::chrono::steady_clock::time_point stage_clock_;
};

}  // namespace evomesh::core3d
