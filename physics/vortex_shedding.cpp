#include "physics/vortex_shedding.h"

#include "common/error.h"
#include "core2d/edge_flip.h"
#include "core2d/static_adaptation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace evomesh::physics {

using core2d::EdgeHandle;
using core2d::FaceHandle;
using core2d::TriMesh;
using core2d::VertexHandle;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ||div u|| / ||grad u|| of a solver's state.
double divergence_ratio(const NavierStokes& solver) {
  const NavierStokes::Errors norms = solver.errors({}, {}, {});
  return norms.velocity_h1 > 0 ? norms.divergence_l2 / norms.velocity_h1 : 0.0;
}

// A solver on `mesh` (same options as `old`) holding `old`'s state interpolated onto it, not yet
// projected; the divergence ratios before and after in `record` when `measure`.
std::unique_ptr<NavierStokes> transferred(const NavierStokes& old, const TriMesh& mesh, FlowAdaptationRecord& record, bool measure) {
  auto next = std::make_unique<NavierStokes>(mesh, old.options());
  next->set_state(transfer(old, old.state(), next->mesh()));
  if (measure) {
    record.divergence_before = divergence_ratio(old);
    record.divergence = divergence_ratio(*next);
  }
  return next;
}

}  // namespace

const char* to_string(FlowEstimator estimator) {
  switch (estimator) {
    case FlowEstimator::Vorticity: return "vorticity";
    case FlowEstimator::TotalPressure: return "total-pressure";
  }
  return "?";
}

std::vector<double> flow_estimator(const NavierStokes& solver, FlowEstimator estimator) {
  const TriMesh& mesh = solver.mesh();
  if (estimator == FlowEstimator::Vorticity) {
    std::vector<double> e = solver.vertex_vorticity();
    for (double& x : e) x = std::abs(x);
    return e;
  }
  const FlowState& s = solver.state();
  std::vector<double> e(mesh.n_vertices(), 0.0);
  double top = -std::numeric_limits<double>::infinity();
  for (VertexHandle v : mesh.vertices()) {
    const Point3& u = s.vertex_velocity[at(v.idx())];
    e[at(v.idx())] = s.vertex_pressure[at(v.idx())] + 0.5 * (u[0] * u[0] + u[1] * u[1]);
    top = std::max(top, e[at(v.idx())]);
  }
  for (VertexHandle v : mesh.vertices()) e[at(v.idx())] = top - e[at(v.idx())];
  return e;
}

std::size_t flip_boundary_triangles(TriMesh& mesh) {
  std::size_t flips = 0;
  for (FaceHandle f : mesh.faces()) {
    bool all = true;
    for (VertexHandle v : mesh.fv_range(f)) all = all && mesh.is_boundary(v);
    if (!all) continue;
    for (EdgeHandle e : mesh.fe_range(f)) {
      if (mesh.is_constrained(e) || core2d::can_flip_edge(mesh, e) != Refusal::None) continue;
      core2d::flip_edge(mesh, e);
      ++flips;
      break;
    }
  }
  return flips;
}

TriMesh make_shedding_base_mesh(const SchaeferTurekMeshOptions& options) {
  TriMesh mesh = make_schaefer_turek_mesh(options);
  const int base = mesh.add_field(FieldInfo{kBaseRhoField, 1, TransferRule::Interpolate});
  for (VertexHandle v : mesh.vertices()) mesh.field(v, base)[0] = mesh.rho(v);
  return mesh;
}

TriMesh adapt_to_flow(const NavierStokes& solver, const FlowAdaptationOptions& options, FlowAdaptationRecord* record) {
  const auto start = std::chrono::steady_clock::now();
  TriMesh mesh = solver.mesh();
  const int base = mesh.find_field(kBaseRhoField);
  EVOMESH_ASSERT_MSG(base >= 0, "the flow's mesh carries its base rho (make_shedding_base_mesh)");
  int field = mesh.find_field(kEstimatorField);
  if (field < 0) field = mesh.add_field(FieldInfo{kEstimatorField, 1, TransferRule::Interpolate});
  const std::vector<double> e = flow_estimator(solver, options.estimator);
  for (VertexHandle v : mesh.vertices()) {
    mesh.field(v, field)[0] = e[at(v.idx())];
    mesh.set_rho(v, mesh.field(v, base)[0]);
  }
  FlowAdaptationRecord r;
  r.vertices_before = mesh.n_live_vertices();
  StaticAdaptationOptions<TriMesh> o;
  o.parameters = options.parameters;
  o.passes = options.passes;
  r.counts = adapt_to_error(mesh, ErrorSource{kEstimatorField, {}}, o);
  r.flips = flip_boundary_triangles(mesh);
  r.vertices_after = mesh.n_live_vertices();
  r.seconds = r.mesh_seconds = seconds_since(start);
  if (record) *record = r;
  return mesh;
}

SteadyAdaptationResult adapt_steady(const SchaeferTurekMeshOptions& base, double max_inflow, int cycles,
                                    const FlowAdaptationOptions& options, bool adapt) {
  const auto start = std::chrono::steady_clock::now();
  SteadyAdaptationResult out;
  auto solver = std::make_unique<NavierStokes>(make_shedding_base_mesh(base), schaefer_turek_options(max_inflow));
  NewtonReport newton = solver->solve_steady();
  out.history.push_back(measure_schaefer_turek(*solver, max_inflow));
  out.history_vertices.push_back(solver->mesh().n_live_vertices());
  for (int c = 0; adapt && c < cycles; ++c) {
    FlowAdaptationRecord record;
    const auto t0 = std::chrono::steady_clock::now();
    solver = transferred(*solver, adapt_to_flow(*solver, options, &record), record, true);
    record.seconds = seconds_since(t0);
    newton = solver->solve_steady();
    out.adaptations.push_back(record);
    out.history.push_back(measure_schaefer_turek(*solver, max_inflow));
    out.history_vertices.push_back(solver->mesh().n_live_vertices());
  }
  out.measures = out.history.back();
  out.vertices = solver->mesh().n_live_vertices();
  out.unknowns = solver->n_unknowns();
  out.converged = newton.converged;
  out.seconds = seconds_since(start);
  return out;
}

VortexShedding::VortexShedding(const VortexSheddingOptions& options) : options_(options) {
  EVOMESH_ASSERT(options.dt > 0.0 && options.adapt_every >= 1);
  NavierStokesOptions flow = schaefer_turek_options(options.max_inflow);
  flow.time_convection = options.convection;
  solver_ = std::make_unique<NavierStokes>(make_shedding_base_mesh(options.mesh), flow);
}

VortexShedding::~VortexShedding() = default;

const FlowAdaptationRecord& VortexShedding::adapt_now() {
  const auto t0 = std::chrono::steady_clock::now();
  FlowAdaptationRecord record;
  TriMesh mesh = adapt_to_flow(*solver_, options_.adaptation, &record);
  auto t1 = std::chrono::steady_clock::now();
  std::unique_ptr<NavierStokes> next = transferred(*solver_, mesh, record, options_.measure_divergence);
  const FlowState now = next->state();
  const FlowState* before = solver_->previous_state();
  const FlowState previous = before ? transfer(*solver_, *before, next->mesh()) : FlowState{};
  record.transfer_seconds = seconds_since(t1);
  // Step 4's projection: both states discretely divergence-free on the new mesh.
  t1 = std::chrono::steady_clock::now();
  if (before) {
    const auto [p_now, p_previous] = next->project_divergence_free(now, previous);
    next->set_state(p_now, &p_previous, solver_->previous_dt());
  } else {
    next->set_state(next->project_divergence_free(now));
  }
  record.projection_seconds = seconds_since(t1);
  if (options_.measure_divergence) record.divergence_projected = divergence_ratio(*next);
  solver_ = std::move(next);
  record.seconds = seconds_since(t0);
  adaptations_.push_back(record);
  steps_since_adaptation_ = 0;
  return adaptations_.back();
}

const SheddingStep& VortexShedding::step(double dt) {
  if (!(dt > 0.0)) dt = options_.dt;
  SheddingStep s;
  if (options_.adapt && (adaptations_.empty() || steps_since_adaptation_ >= options_.adapt_every)) {
    s.adapt_seconds = adapt_now().seconds;
    s.adapted = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  solver_->step(dt);
  s.measures = measure_schaefer_turek(*solver_, options_.max_inflow);
  s.step_seconds = seconds_since(t0);
  s.step = static_cast<int>(history_.size()) + 1;
  s.time = solver_->state().time;
  s.dt = dt;
  s.vertices = solver_->mesh().n_live_vertices();
  ++steps_since_adaptation_;
  history_.push_back(s);
  return history_.back();
}

std::vector<SheddingSample> VortexShedding::samples(double from) const {
  std::vector<SheddingSample> out;
  for (const SheddingStep& s : history_)
    if (s.time >= from - 1e-12)
      out.push_back({s.time, s.measures.drag_coefficient, s.measures.lift_coefficient, s.measures.pressure_difference});
  return out;
}

double VortexShedding::mean_vertices(double from) const {
  double weight = 0.0, sum = 0.0;
  for (const SheddingStep& s : history_) {
    if (s.time < from - 1e-12) continue;
    weight += s.dt;
    sum += s.dt * static_cast<double>(s.vertices);
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

SchaeferTurekMeshOptions shedding_mesh_family(double size) {
  EVOMESH_ASSERT(size > 0.0);
  SchaeferTurekMeshOptions o;
  o.size = size;
  o.cylinder_size = size / 10.0;
  o.wake_size = size / 2.0;
  return o;
}

SheddingRunResult run_shedding(VortexShedding& driver, const SheddingRunOptions& options,
                               const std::function<void(const VortexShedding&, const SheddingStep&)>& on_step) {
  EVOMESH_ASSERT(options.spinup_dt > 0.0 && options.end_time > options.spinup_time && options.measure_periods >= 1);
  const auto start = std::chrono::steady_clock::now();
  SheddingRunResult out;
  const double dt = driver.options().dt;
  while (driver.solver().state().time < options.end_time - 0.5 * dt) {
    const double t = driver.solver().state().time;
    const double h = t < options.spinup_time - 1e-9 ? std::min(options.spinup_dt, options.spinup_time - t) : dt;
    const SheddingStep& s = driver.step(h);
    out.step_seconds += s.step_seconds;
    out.adapt_seconds += s.adapt_seconds;
    out.adaptations += s.adapted ? 1 : 0;
    ++out.steps;
    if (on_step) on_step(driver, s);
  }
  const std::vector<SheddingSample> samples = driver.samples(options.spinup_time);
  out.measures = measure_shedding(samples, driver.options().max_inflow, options.measure_periods);
  out.measure_from = options.end_time;
  if (out.measures.periodic) out.measure_from = driver.solver().state().time - (options.measure_periods + 1) * out.measures.period;
  out.measure_from = std::max(out.measure_from, options.spinup_time);
  out.mean_vertices = driver.mean_vertices(out.measure_from);
  out.min_vertices = std::numeric_limits<std::size_t>::max();
  for (const SheddingStep& s : driver.history()) {
    if (s.time < out.measure_from) continue;
    out.min_vertices = std::min(out.min_vertices, s.vertices);
    out.max_vertices = std::max(out.max_vertices, s.vertices);
  }
  if (out.max_vertices == 0) out.min_vertices = 0;
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace evomesh::physics
