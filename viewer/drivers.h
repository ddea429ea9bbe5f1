// The viewer's Drivers (app.h): one per kind of core driver, written once for both meshes, each a
// thin adapter that steps the core's own driver and places it (stage, cycle) for the App. None of
// them holds an algorithm (STYLE rules 15 and 17): what they step is what the command runs.
//
//   DynamicCycleDriver<Mesh>      common/dynamic_cycle.h (disk-in-duct, rotating-ellipse,
//                                 sphere-in-box): one DynamicCycle per cycle, built when the cycle
//                                 starts with the demo's options and the panel on top at that moment
//                                 (dynamic_cycle_options), so the panel applies from the next cycle;
//   StaticAdaptationDriver<Mesh>  common/static_adaptation.h (cylinder-channel): per time step (a
//                                 viewer cycle) the StaticAdaptation the source makes, then the
//                                 source's bookkeeping after the step (the vorticity recorded);
//   PipelineDriver<Mesh>          common/pipeline.h (a file's refine, coarsen, swap; box3d): one
//                                 Pipeline, one cycle;
//   (ViewDriver, app.h: a file as it is, the action "view": nothing to step.)
//
// Every step() is one elementary attempt of the core driver, except the call that ends a cycle of
// the dynamic and static drivers: it stops there (Applied, no event), so that "cycle" leaves the
// App between two cycles, where the next one is built by the next call. A core driver crosses into
// its next stage within the call that finds a stage over, so stages_ended() counts what ended
// during the calls so far.
#pragma once

#include "common/cycle_stage.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/pipeline.h"
#include "core2d/static_adaptation.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/pipeline.h"
#include "core3d/static_adaptation.h"
#include "viewer/app.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

namespace evomesh::viewer {

/// The options of a dynamic demo with the parameter panel on top: the scheme, Jacobi eps, Poisson's
/// ratio, coarsen_sigma, and the coarsening angle (2D: coarsen_angle_deg, the smallest angle; 3D:
/// coarsen_dihedral_deg, the smallest dihedral angle).
template <class Mesh>
DynamicCycleOptions<Mesh> dynamic_cycle_options(DynamicCycleOptions<Mesh> demo_options, const Parameters& params);

/// The dynamic cycle (paper sections 5-8: move, coarsen, swap, boundary, rho, enrich) stepped one
/// attempt at a time, `n_cycles` cycles of the demo's motion. A move that stops short is finished in
/// further rounds of the six stages within the same cycle (the core's). The per-cycle statistics
/// are recorded after the enrich stage of the cycle's last round.
///
/// sigma_min(): while the move stage runs, the mover's (by element slot); after it, the value of
/// the move kept for every element that still has the same vertices (stable ids, so that it
/// survives compaction), 1 for an element made since (the move did not deform it), until the next
/// move.
template <class Mesh>
class DynamicCycleDriver : public Driver, public CycleListener<Mesh> {
public:
  DynamicCycleDriver(App& app, Mesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions<Mesh>& demo_options,
                     OperationObserver* observer);
  StepStatus step() override;
  std::string stage_name() const override;
  int cycle() const override { return cycle_; }
  int n_cycles() const override { return n_cycles_; }
  long stages_ended() const override { return stages_ended_; }
  const std::vector<double>* sigma_min() const override;
  bool failed() const override { return failed_; }
  void on_stage_end(int cycle, CycleStage stage, const Mesh& mesh) override;

  /// The cycle being stepped (null between cycles and when done).
  const DynamicCycle<Mesh>* current() const { return current_.get(); }
  /// The records of the cycles finished so far (one per cycle, common/cycle_stage.h).
  const std::vector<CycleRecord>& records() const { return records_; }
  /// The scheme the current (or last) cycle moves with.
  MotionScheme scheme() const { return scheme_; }

private:
  using Key = std::array<std::int64_t, Mesh::dim + 1>;  // an element's vertices by sorted stable id
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  Key key(int e) const;

  App& app_;
  Mesh& mesh_;
  BoundaryMotion motion_;
  int n_cycles_;
  DynamicCycleOptions<Mesh> demo_options_;
  OperationObserver* observer_;
  std::unique_ptr<DynamicCycle<Mesh>> current_;
  std::shared_ptr<const ReferenceGrading<Mesh>> input_reference_;  // from the first cycle (Input rho)
  std::vector<CycleRecord> records_;
  MotionScheme scheme_ = MotionScheme::Jacobi;
  int cycle_ = 0;
  bool failed_ = false;
  long stages_ended_ = 0;
  long version_ = 0;                      // step() calls: the mesh may have changed
  std::vector<double> move_sigma_;        // by slot, copied from the mover before each of its steps
  std::unordered_map<Key, double, KeyHash> kept_sigma_;  // after the move, by sorted ids
  mutable std::vector<double> slot_sigma_;  // kept_sigma_ by slot, rebuilt when the mesh changed
  mutable long slot_version_ = -1;
};

/// Static adaptation (paper section 4: estimate, coarsen, swap, enrich, in passes) over `n_steps`
/// time steps, one viewer cycle each: at the start of step k the driver makes `adaptation(k)` (the
/// source's StaticAdaptation of that step), steps it to its end, then calls `after_step(k)`.
template <class Mesh>
class StaticAdaptationDriver : public Driver {
public:
  using Factory = std::function<StaticAdaptation<Mesh>(int step)>;
  StaticAdaptationDriver(App& app, Mesh& mesh, int n_steps, Factory adaptation, std::function<void(int step)> after_step);
  StepStatus step() override;
  std::string stage_name() const override;
  int cycle() const override { return step_; }
  int n_cycles() const override { return n_steps_; }
  long stages_ended() const override;
  /// The adaptation of the current time step (null between steps and when done).
  const StaticAdaptation<Mesh>* current() const { return current_.get(); }

private:
  App& app_;
  Mesh& mesh_;
  int n_steps_;
  Factory adaptation_;
  std::function<void(int)> after_step_;
  std::unique_ptr<StaticAdaptation<Mesh>> current_;
  int step_ = 0;
  long stages_before_ = 0;  // stages of the time steps finished
};

/// A static pipeline (common/pipeline.h: its stages in order, the mesh compacted at the end) stepped
/// one attempt at a time, as one cycle; its statistics recorded when it is done.
template <class Mesh>
class PipelineDriver : public Driver {
public:
  PipelineDriver(App& app, Mesh& mesh, const PipelineOptions<Mesh>& options, OperationObserver* observer);
  StepStatus step() override;
  std::string stage_name() const override;
  int cycle() const override { return pipeline_.done() ? 1 : 0; }
  int n_cycles() const override { return 1; }
  long stages_ended() const override { return static_cast<long>(pipeline_.records().size()); }
  const Pipeline<Mesh>& pipeline() const { return pipeline_; }

private:
  App& app_;
  Mesh& mesh_;
  Pipeline<Mesh> pipeline_;
};

}  // namespace evomesh::viewer
