// The vortex shedding example (paper section 4, figures 1-6): laminar flow past a cylinder with the
// mesh adapted statically to the computed vorticity as the vortices are shed, "with no time lag
// between the adapted mesh and the computed solution". The flow is navier_stokes.h on the
// Schäfer-Turek channel (schaefer_turek.h); the adaptation is the core's (common/static_adaptation.h).
//
// The coupling, every `adapt_every` time steps (and before the first):
//  1. The estimator E at every vertex of the solver's mesh: |omega|, the recovered vorticity
//     (NavierStokes::vertex_vorticity), or, as in Lin's computation that the paper cites, the
//     total pressure loss P0_max - (p + |u|^2 / 2), largest in the wake and the vortex cores.
//  2. rho back to the BASE rho (the initial mesh's graded rho, carried by every operator as the
//     interpolated vertex field kBaseRhoField), then static adaptation: eqs (1)-(4) on E (rho divided
//     by up to 1 + alpha where E > E_bar + lambda sigma, multiplied by up to 1 + alpha where E < E_bar
//     - mu sigma), coarsening, swaps and enrichment to the new rho, `passes` times (the base is held
//     during the call, so passes do not compound: the mesh lies within a factor 1 + alpha of the base
//     everywhere, whatever the number of adaptations).
//  3. Taylor-Hood's one requirement of the mesh: no triangle with its three vertices on the boundary
//     (its pressure would be undetermined at a corner: a spurious mode, a singular saddle matrix).
//     Such a triangle (at the channel's corners, after coarsening) gets its interior edge flipped.
//  4. A new solver on the new mesh (a new symbolic factorisation: the pattern changed), the current
//     state AND the previous one transferred to it (P2 velocity and P1 pressure interpolation,
//     navier_stokes.h transfer()), so that the next step is BDF2 again, with no restart. The
//     interpolated velocity is divergence-free only to the interpolation error. Taylor-Hood's own
//     solution is not pointwise divergence-free either (div u is orthogonal to P1 only): both ratios
//     ||div u||_L2 / ||grad u||_L2, before and after the transfer, are recorded per adaptation (the
//     transfer adds little: on 2D-1 at size 0.08, 0.031 before and 0.028 after adapting to the vorticity,
//     0.031 and 0.041 to the total pressure, which coarsens more). In time stepping both states are
//     then projected onto the discretely divergence-free fields of the new mesh (an L2 projection,
//     NavierStokes::project_divergence_free): without it BDF's (u^{n+1} - u^n) / dt turns the
//     interpolation's divergence into a pressure spike, and the drag of the step after an adaptation
//     jumped by 7% at dt = 0.0025 (3.37 against 3.16 on the 0.08 base).
//
// The cost of an adaptation (steps 1-4 without the solve) is recorded against the cost of a time
// step (`SheddingStep::adapt_seconds`, `step_seconds`).
#pragma once

#include "common/adaptation.h"
#include "common/static_adaptation.h"
#include "core2d/tri_mesh.h"
#include "physics/navier_stokes.h"
#include "physics/schaefer_turek.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace evomesh::physics {

/// The vertex field that carries the base rho through adaptation.
inline constexpr const char* kBaseRhoField = "base_rho";
/// The estimator's vertex field on an adapted mesh (the values of the last adaptation).
inline constexpr const char* kEstimatorField = "estimator";

enum class FlowEstimator {
  Vorticity,      // |omega|, the paper's figures 2-6
  TotalPressure,  // P0_max - P0, P0 = p + |u|^2 / 2 (Lin's estimator)
};
const char* to_string(FlowEstimator estimator);

struct FlowAdaptationOptions {
  FlowEstimator estimator = FlowEstimator::Vorticity;
  AdaptationParameters parameters{0.0, 0.0, 1.0};  // lambda, mu, alpha of eqs (1)-(4): refine above the mean, coarsen below
  int passes = 2;
};

/// The estimator per vertex slot of the solver's mesh and state.
std::vector<double> flow_estimator(const NavierStokes& solver, FlowEstimator estimator);

/// Triangles with all three vertices on the boundary get their interior edge flipped (step 3 of the
/// essay). Returns the number of flips. A triangle whose interior edges cannot be flipped is left.
std::size_t flip_boundary_triangles(core2d::TriMesh& mesh);

/// What one adaptation did.
struct FlowAdaptationRecord {
  AdaptationCounts counts;
  std::size_t vertices_before = 0, vertices_after = 0;
  std::size_t flips = 0;             // step 3
  double divergence_before = 0.0;    // ||div u||_L2 / ||grad u||_L2 of the old mesh's solution
  double divergence = 0.0;           // the same of the velocity transferred to the new mesh
  double divergence_projected = 0.0; // the same after the projection (2D-2; 0 in adapt_steady)
  double seconds = 0.0;              // steps 1-4 (estimate, adapt, new solver, transfer)
  double mesh_seconds = 0.0;         // of them steps 1-3: the estimator and the mesh's adaptation
  double transfer_seconds = 0.0;     // the new solver's numbering and the interpolation of both states
  double projection_seconds = 0.0;   // the projection (with the new pattern's symbolic analysis)
};

/// Adapts the solver's mesh to its state (steps 1-3 of the essay) and returns the new mesh, with
/// kBaseRhoField and the estimator field kEstimatorField.
core2d::TriMesh adapt_to_flow(const NavierStokes& solver, const FlowAdaptationOptions& options, FlowAdaptationRecord* record = nullptr);

/// The initial mesh of the benchmark with its rho copied into kBaseRhoField.
core2d::TriMesh make_shedding_base_mesh(const SchaeferTurekMeshOptions& options);

/// Steady flow (Schäfer-Turek 2D-1) on an adapted mesh: Newton on the base mesh, then `cycles`
/// times: adapt to the solution, transfer it, Newton again from it.
struct SteadyAdaptationResult {
  SchaeferTurekMeasures measures;
  std::size_t vertices = 0;
  int unknowns = 0;
  std::vector<FlowAdaptationRecord> adaptations;
  std::vector<SchaeferTurekMeasures> history;  // per solve: the base mesh, then each adapted mesh
  std::vector<std::size_t> history_vertices;
  double seconds = 0.0;
  bool converged = false;  // the last Newton solve
};
SteadyAdaptationResult adapt_steady(const SchaeferTurekMeshOptions& base, double max_inflow, int cycles,
                                    const FlowAdaptationOptions& options, bool adapt = true);

struct VortexSheddingOptions {
  double max_inflow = 1.5;             // U_m: 1.5 is 2D-2 (Re = 100)
  SchaeferTurekMeshOptions mesh;       // the base mesh and its rho
  double dt = 0.005;                   // the time step
  bool adapt = true;                   // false: the base mesh throughout
  int adapt_every = 10;                // N: the steps between adaptations
  FlowAdaptationOptions adaptation;
  ConvectionTreatment convection = ConvectionTreatment::Extrapolated;
  bool measure_divergence = true;      // FlowAdaptationRecord's divergence ratios (three quadratures)
};

/// One time step's record.
struct SheddingStep {
  int step = 0;                       // 1-based
  double time = 0.0, dt = 0.0;
  SchaeferTurekMeasures measures;
  std::size_t vertices = 0;           // of the mesh the step was computed on
  double step_seconds = 0.0;          // the flow step (assembly, factorisation, solve) and its measures
  double adapt_seconds = 0.0;         // the adaptation before this step (0 when none)
  bool adapted = false;
};

/// The resumable driver: step() makes one time step, adapting first when due.
class VortexShedding {
public:
  explicit VortexShedding(const VortexSheddingOptions& options);
  ~VortexShedding();

  /// One time step of length dt (the options' by default), preceded by an adaptation every
  /// adapt_every steps (and before the first step).
  const SheddingStep& step(double dt = 0.0);
  /// An adaptation now (the next step is BDF2 on the new mesh when a previous state exists).
  const FlowAdaptationRecord& adapt_now();

  const NavierStokes& solver() const { return *solver_; }
  const VortexSheddingOptions& options() const { return options_; }
  const std::vector<SheddingStep>& history() const { return history_; }
  const std::vector<FlowAdaptationRecord>& adaptations() const { return adaptations_; }
  /// The (t, c_D, c_L, Delta p) series from time `from` on, for measure_shedding.
  std::vector<SheddingSample> samples(double from = 0.0) const;
  /// The vertex count averaged over time (each step weighted by its dt) from time `from` on.
  double mean_vertices(double from = 0.0) const;

private:
  VortexSheddingOptions options_;
  std::unique_ptr<NavierStokes> solver_;
  std::vector<SheddingStep> history_;
  std::vector<FlowAdaptationRecord> adaptations_;
  int steps_since_adaptation_ = 0;
};

/// The mesh family of the benchmark by one size H: the channel's sides at H, the cylinder at H / 10,
/// the near wake at H / 2 (SchaeferTurekMeshOptions), graded between them by Laplace (section 3).
/// The unadapted ("uniform") runs refine this family uniformly in H; the adapted runs start from it.
SchaeferTurekMeshOptions shedding_mesh_family(double size);

/// A 2D-2 run: from rest at spinup_dt to spinup_time (the shedding sets in), then at the flow's dt
/// to end_time; the periodic measures over the last `measure_periods` lift periods before end_time,
/// and the vertex count averaged over the same span.
struct SheddingRunOptions {
  VortexSheddingOptions flow;
  double spinup_dt = 0.01;
  double spinup_time = 5.0;  // from rest the lift oscillates from t = 1, its maxima grow by 1.5% a period at t = 4
  double end_time = 8.0;   // after the change of dt the lift maxima settle over some 3 s
  int measure_periods = 2;
};
struct SheddingRunResult {
  SheddingMeasures measures;
  double measure_from = 0.0;       // the start of the measured span (the first lift maximum used)
  double mean_vertices = 0.0;      // time-averaged over the measured span
  std::size_t min_vertices = 0, max_vertices = 0;  // over the measured span
  double seconds = 0.0, step_seconds = 0.0, adapt_seconds = 0.0;  // all, the flow steps, the adaptations
  int steps = 0, adaptations = 0;
};
/// Runs the driver to options.end_time (it must be at rest, time 0), calling on_step after every
/// step when given.
SheddingRunResult run_shedding(VortexShedding& driver, const SheddingRunOptions& options,
                               const std::function<void(const VortexShedding&, const SheddingStep&)>& on_step = {});

}  // namespace evomesh::physics
