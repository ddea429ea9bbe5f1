#include "viewer/drivers.h"

#include <algorithm>

namespace evomesh::viewer {

template <class Mesh>
DynamicCycleOptions<Mesh> dynamic_cycle_options(DynamicCycleOptions<Mesh> options, const Parameters& params) {
  options.motion.scheme = params.scheme;
  options.motion.jacobi.relaxation = params.jacobi_eps;
  options.motion.elastic.poisson_ratio = params.elastic_nu;
  options.coarsen_sigma = params.coarsen_sigma;
  options.coarsen_angle_deg = Mesh::dim == 3 ? params.coarsen_dihedral_deg : params.coarsen_angle_deg;
  return options;
}

// --- the dynamic cycle --------------------------------------------------------------------------

template <class Mesh>
DynamicCycleDriver<Mesh>::DynamicCycleDriver(App& app, Mesh& mesh, const BoundaryMotion& motion, int n_cycles,
                                             const DynamicCycleOptions<Mesh>& demo_options, OperationObserver* observer)
    : app_(app), mesh_(mesh), motion_(motion), n_cycles_(n_cycles), demo_options_(demo_options), observer_(observer),
      scheme_(app.params.scheme) {}

template <class Mesh>
std::size_t DynamicCycleDriver<Mesh>::KeyHash::operator()(const Key& k) const {
  std::size_t h = 1469598103934665603ull;
  for (std::int64_t x : k) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ull;
  return h;
}

template <class Mesh>
typename DynamicCycleDriver<Mesh>::Key DynamicCycleDriver<Mesh>::key(int e) const {
  Key k{};
  const auto vertices = mesh_.element_vertices(e);
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = mesh_.id(vertices[i]);
  std::sort(k.begin(), k.end());
  return k;
}

template <class Mesh>
StepStatus DynamicCycleDriver<Mesh>::step() {
  ++version_;
  while (!failed_ && cycle_ < n_cycles_) {
    if (!current_) {
      // One cycle of the core's driver: the same mesh as one DynamicCycle of n_cycles (what it
      // carries from one cycle to the next is the mesh's rho: rho_continues after the first), with
      // the panel read at each cycle's start.
      DynamicCycleOptions<Mesh> o = dynamic_cycle_options(demo_options_, app_.params);
      o.rho_continues = cycle_ > 0;
      o.input_reference = input_reference_;  // Input: the first cycle's reference grading
      scheme_ = o.motion.scheme;
      current_ = std::make_unique<DynamicCycle<Mesh>>(mesh_, motion_, 1, o, observer_, this);
    }
    // The mover is dropped within the call that ends the move: keep its sigma_min before each step
    // (only sub-steps change it, and they are far dearer than this copy).
    if (const auto* m = current_->mover()) move_sigma_ = m->sigma_min();
    const StepStatus s = current_->step();
    if (s != StepStatus::Done) return s;
    input_reference_ = current_->input_reference();
    records_.insert(records_.end(), current_->records().begin(), current_->records().end());
    records_.back().cycle = cycle_ + 1;
    if (current_->failed()) {
      failed_ = true;
      break;
    }
    current_.reset();
    if (++cycle_ < n_cycles_) return StepStatus::Applied;  // between two cycles (no attempt)
  }
  return StepStatus::Done;
}

template <class Mesh>
std::string DynamicCycleDriver<Mesh>::stage_name() const {
  if (failed_) return "failed";
  if (cycle_ >= n_cycles_) return "done";
  return current_ ? to_string(current_->stage()) : to_string(CycleStage::Move);
}

template <class Mesh>
void DynamicCycleDriver<Mesh>::on_stage_end(int, CycleStage stage, const Mesh& mesh) {
  ++stages_ended_;
  if (stage == CycleStage::Move) {
    // the connectivity is still the move's: slot e of move_sigma_ is element e
    kept_sigma_.clear();
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()) && e < static_cast<int>(move_sigma_.size()); ++e)
      if (mesh.is_element_live(e)) kept_sigma_[key(e)] = move_sigma_[static_cast<std::size_t>(e)];
    slot_version_ = -1;
  }
  if (stage == CycleStage::Enrich) {
    // a further round of the same cycle replaces the entry of its previous round
    if (!app_.per_cycle.empty() && app_.per_cycle.back().cycle == cycle_ + 1) app_.per_cycle.pop_back();
    app_.record_cycle_stat(mesh, cycle_ + 1);
  }
}

template <class Mesh>
const std::vector<double>* DynamicCycleDriver<Mesh>::sigma_min() const {
  if (current_ && current_->mover()) return &current_->mover()->sigma_min();
  if (kept_sigma_.empty()) return nullptr;
  if (slot_version_ != version_) {
    slot_sigma_.assign(mesh_.n_element_slots(), 1.0);
    for (int e = 0; e < static_cast<int>(mesh_.n_element_slots()); ++e) {
      if (!mesh_.is_element_live(e)) continue;
      const auto it = kept_sigma_.find(key(e));
      if (it != kept_sigma_.end()) slot_sigma_[static_cast<std::size_t>(e)] = it->second;
    }
    slot_version_ = version_;
  }
  return &slot_sigma_;
}

// --- static adaptation --------------------------------------------------------------------------

namespace {

constexpr long kAdaptationStages = 4;  // estimate, coarsen, swap, enrich

// Stages ended so far in a StaticAdaptation: when it is done, pass() is the number of passes and
// stage() Estimate.
template <class Mesh>
long stages_ended_in(const StaticAdaptation<Mesh>& adaptation) {
  return adaptation.pass() * kAdaptationStages + static_cast<long>(adaptation.stage());
}

}  // namespace

template <class Mesh>
StaticAdaptationDriver<Mesh>::StaticAdaptationDriver(App& app, Mesh& mesh, int n_steps, Factory adaptation,
                                                     std::function<void(int)> after_step)
    : app_(app), mesh_(mesh), n_steps_(n_steps), adaptation_(std::move(adaptation)), after_step_(std::move(after_step)) {}

template <class Mesh>
StepStatus StaticAdaptationDriver<Mesh>::step() {
  if (step_ >= n_steps_) return StepStatus::Done;
  if (!current_) current_ = std::make_unique<StaticAdaptation<Mesh>>(adaptation_(step_));
  const StepStatus s = current_->step();
  if (s != StepStatus::Done) return s;
  stages_before_ += stages_ended_in(*current_);
  current_.reset();
  if (after_step_) after_step_(step_);
  ++step_;
  app_.record_cycle_stat(mesh_, step_);
  return step_ < n_steps_ ? StepStatus::Applied : StepStatus::Done;  // between two time steps (no attempt)
}

template <class Mesh>
std::string StaticAdaptationDriver<Mesh>::stage_name() const {
  if (step_ >= n_steps_) return "done";
  return to_string(current_ ? current_->stage() : AdaptationStage::Estimate);
}

template <class Mesh>
long StaticAdaptationDriver<Mesh>::stages_ended() const {
  return stages_before_ + (current_ ? stages_ended_in(*current_) : 0);
}

// --- the static pipelines -----------------------------------------------------------------------

template <class Mesh>
PipelineDriver<Mesh>::PipelineDriver(App& app, Mesh& mesh, const PipelineOptions<Mesh>& options, OperationObserver* observer)
    : app_(app), mesh_(mesh), pipeline_(mesh, options, observer) {}

template <class Mesh>
StepStatus PipelineDriver<Mesh>::step() {
  if (pipeline_.done()) return StepStatus::Done;
  const StepStatus s = pipeline_.step();
  if (s == StepStatus::Done) app_.record_cycle_stat(mesh_, 1);
  return s;
}

template <class Mesh>
std::string PipelineDriver<Mesh>::stage_name() const {
  return pipeline_.done() ? "done" : to_string(pipeline_.stage());
}

template DynamicCycleOptions<core2d::TriMesh> dynamic_cycle_options(DynamicCycleOptions<core2d::TriMesh>, const Parameters&);
template DynamicCycleOptions<core3d::TetMesh> dynamic_cycle_options(DynamicCycleOptions<core3d::TetMesh>, const Parameters&);
template class DynamicCycleDriver<core2d::TriMesh>;
template class DynamicCycleDriver<core3d::TetMesh>;
template class StaticAdaptationDriver<core2d::TriMesh>;
template class StaticAdaptationDriver<core3d::TetMesh>;
template class PipelineDriver<core2d::TriMesh>;
template class PipelineDriver<core3d::TetMesh>;

}  // namespace evomesh::viewer
