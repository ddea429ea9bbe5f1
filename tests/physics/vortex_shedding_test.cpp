// The vortex shedding example (physics/vortex_shedding.h): the flow's estimator driving static
// adaptation (eqs 1-4), the transfer of the flow to the adapted mesh, Schäfer-Turek 2D-1 on a coarse
// adapted mesh, and the first steps of 2D-2 with an adaptation every two steps, every mesh checked.
#include "physics/vortex_shedding.h"

#include "core2d/check.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace evomesh;
using namespace evomesh::physics;
using evomesh::core2d::TriMesh;
using evomesh_test::FloatingPointTrap;

namespace {

// No triangle has its three vertices on the boundary (Taylor-Hood's requirement).
std::size_t boundary_triangles(const TriMesh& mesh) {
  std::size_t n = 0;
  for (core2d::FaceHandle f : mesh.faces()) {
    bool all = true;
    for (core2d::VertexHandle v : mesh.fv_range(f)) all = all && mesh.is_boundary(v);
    n += all ? 1 : 0;
  }
  return n;
}

// The smallest and largest rho / base rho over the live vertices.
std::pair<double, double> rho_over_base(const TriMesh& mesh) {
  const int base = mesh.find_field(kBaseRhoField);
  REQUIRE(base >= 0);
  double lo = 1e300, hi = 0;
  for (core2d::VertexHandle v : mesh.vertices()) {
    const double r = mesh.rho(v) / mesh.field(v, base)[0];
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return {lo, hi};
}

}  // namespace

TEST_CASE("adaptation to the steady flow's vorticity: eqs (1)-(4) within 1 + alpha of the base, a valid mesh, no divergence added by the transfer",
          "[physics][vortex-shedding]") {
  FloatingPointTrap trap;
  NavierStokes solver(make_shedding_base_mesh(shedding_mesh_family(0.08)), schaefer_turek_options(0.3));
  REQUIRE(solver.solve_steady().converged);
  for (FlowEstimator estimator : {FlowEstimator::Vorticity, FlowEstimator::TotalPressure}) {
    CAPTURE(to_string(estimator));
    const std::vector<double> e = flow_estimator(solver, estimator);
    REQUIRE(*std::min_element(e.begin(), e.end()) >= 0.0);
    FlowAdaptationOptions o;
    o.estimator = estimator;
    FlowAdaptationRecord record;
    const TriMesh adapted = adapt_to_flow(solver, o, &record);
    REQUIRE(core2d::check_mesh(adapted).ok());
    REQUIRE(boundary_triangles(adapted) == 0);
    const auto [lo, hi] = rho_over_base(adapted);
    // eq (2): at most 1 + alpha finer (to the few percent of rho that the enrichment adds where it
    // limits the size to the features)
    REQUIRE(lo >= 0.95 / (1.0 + o.parameters.alpha));
    REQUIRE(hi <= 1.0 + o.parameters.alpha + 1e-12);          // eq (4): at most 1 + alpha coarser
    REQUIRE(lo < 0.75);                                       // the boundary layer was refined
    REQUIRE(record.counts.insertions > 0);
    REQUIRE(record.vertices_after == adapted.n_live_vertices());
    // The interpolated flow on the new mesh: divergence-free to the interpolation error.
    NavierStokes next(adapted, schaefer_turek_options(0.3));
    next.set_state(transfer(solver, solver.state(), next.mesh()));
    // (Taylor-Hood's solution itself has div u orthogonal to P1 only: the ratio to compare with.)
    const NavierStokes::Errors norms = next.errors({}, {}, {});
    const NavierStokes::Errors own = solver.errors({}, {}, {});
    std::printf("%s: ||div u|| / ||grad u|| %.4f before the transfer, %.4f after\n", to_string(estimator),
                own.divergence_l2 / own.velocity_h1, norms.divergence_l2 / norms.velocity_h1);
    REQUIRE(norms.divergence_l2 / norms.velocity_h1 < 1.5 * own.divergence_l2 / own.velocity_h1);
  }
  // The vorticity peaks on the cylinder: the adapted mesh is finer there than the base.
  FlowAdaptationRecord record;
  const TriMesh adapted = adapt_to_flow(solver, FlowAdaptationOptions{}, &record);
  std::size_t body_before = 0, body_after = 0;
  for (core2d::EdgeHandle e : solver.mesh().edges()) body_before += solver.mesh().is_boundary(e) && solver.mesh().tag(e) == kBodyTag;
  for (core2d::EdgeHandle e : adapted.edges()) body_after += adapted.is_boundary(e) && adapted.tag(e) == kBodyTag;
  std::printf("adapted to |omega|: %zu -> %zu vertices, cylinder edges %zu -> %zu (%zu insertions, %zu collapses, %zu flips)\n",
              record.vertices_before, record.vertices_after, body_before, body_after, record.counts.insertions, record.counts.collapses,
              record.flips);
  REQUIRE(body_after > body_before);
}

TEST_CASE("Schäfer-Turek 2D-1 on a coarse adapted mesh: c_D within 1% of 5.58", "[physics][vortex-shedding][schaefer-turek]") {
  FloatingPointTrap trap;
  const SteadyAdaptationResult r = adapt_steady(shedding_mesh_family(0.08), 0.3, 2, FlowAdaptationOptions{});
  std::printf("2D-1 adapted from 0.08: %zu vertices: c_D %.5f c_L %.6f Delta p %.5f (%.1f s)\n", r.vertices, r.measures.drag_coefficient,
              r.measures.lift_coefficient, r.measures.pressure_difference, r.seconds);
  REQUIRE(r.converged);
  REQUIRE(r.adaptations.size() == 2);
  REQUIRE(r.vertices > r.history_vertices.front());
  REQUIRE(std::abs(r.measures.drag_coefficient - 5.58) < 0.01 * 5.58);
  REQUIRE(std::abs(r.measures.pressure_difference - 0.1174) < 0.01 * 0.1174);
  for (const FlowAdaptationRecord& a : r.adaptations) REQUIRE(a.divergence < 1.5 * a.divergence_before);
}

TEST_CASE("Schäfer-Turek 2D-2: the first steps with an adaptation every two steps, every state valid", "[physics][vortex-shedding][schaefer-turek]") {
  FloatingPointTrap trap;
  VortexSheddingOptions o;
  o.mesh = shedding_mesh_family(0.08);
  o.dt = 0.01;
  o.adapt_every = 2;
  VortexShedding driver(o);
  for (int k = 0; k < 8; ++k) {
    const SheddingStep& s = driver.step();
    CAPTURE(k, s.time, s.vertices);
    REQUIRE(s.adapted == (k % 2 == 0));
    REQUIRE(core2d::check_mesh(driver.solver().mesh()).ok());
    REQUIRE(boundary_triangles(driver.solver().mesh()) == 0);
    REQUIRE(std::isfinite(s.measures.drag_coefficient));
    REQUIRE(std::isfinite(s.measures.pressure_difference));
    // BDF2 continues across the adaptation: the previous state travelled with the current one.
    if (k > 0) REQUIRE(driver.solver().previous_state() != nullptr);
  }
  REQUIRE(driver.adaptations().size() == 4);
  REQUIRE(driver.history().back().time == Approx(0.08));
  REQUIRE(driver.mean_vertices() > 0.0);
}

TEST_CASE("the L2 projection onto discretely divergence-free fields: the identity on a solution, idempotent after a transfer",
          "[physics][vortex-shedding]") {
  FloatingPointTrap trap;
  NavierStokes solver(make_shedding_base_mesh(shedding_mesh_family(0.08)), schaefer_turek_options(0.3));
  REQUIRE(solver.solve_steady().converged);
  auto largest_difference = [](const FlowState& a, const FlowState& b) {
    double d = 0, u = 0;
    for (std::size_t i = 0; i < a.vertex_velocity.size(); ++i)
      for (int k = 0; k < 2; ++k) {
        d = std::max(d, std::abs(a.vertex_velocity[i][at(k)] - b.vertex_velocity[i][at(k)]));
        u = std::max(u, std::abs(a.vertex_velocity[i][at(k)]));
      }
    for (std::size_t i = 0; i < a.edge_velocity.size(); ++i)
      for (int k = 0; k < 2; ++k) d = std::max(d, std::abs(a.edge_velocity[i][at(k)] - b.edge_velocity[i][at(k)]));
    return d / u;
  };
  const FlowState same = solver.project_divergence_free(solver.state());
  REQUIRE(largest_difference(same, solver.state()) < 1e-9);
  REQUIRE(same.vertex_pressure == solver.state().vertex_pressure);
  const TriMesh adapted = adapt_to_flow(solver, FlowAdaptationOptions{});
  NavierStokes next(adapted, schaefer_turek_options(0.3));
  const FlowState moved = transfer(solver, solver.state(), next.mesh());
  const FlowState once = next.project_divergence_free(moved);
  const double change = largest_difference(once, moved);
  std::printf("projection after the transfer: largest change %.3e of the largest velocity\n", change);
  REQUIRE(change > 1e-6);   // the interpolant was not divergence-free
  REQUIRE(change < 0.05);   // and close to it
  REQUIRE(largest_difference(next.project_divergence_free(once), once) < 1e-9);
}

TEST_CASE("2D-2 at dt 0.0025 with an adaptation every 5 steps: no force spike after an adaptation", "[physics][vortex-shedding][schaefer-turek]") {
  FloatingPointTrap trap;
  VortexSheddingOptions o;
  o.mesh = shedding_mesh_family(0.08);
  o.dt = 0.0025;
  o.adapt_every = 5;
  VortexShedding driver(o);
  for (int k = 0; k < 40; ++k) driver.step();
  const auto& h = driver.history();
  double worst = 0;
  for (std::size_t k = 20; k < h.size(); ++k)  // past the impulsive start
    worst = std::max(worst, std::abs(h[k].measures.drag_coefficient - h[k - 1].measures.drag_coefficient) / h[k - 1].measures.drag_coefficient);
  std::printf("largest relative change of c_D between steps 20-40: %.4f\n", worst);
  REQUIRE(worst < 0.02);  // without the projection the step after an adaptation jumped 7% (t = 3.5, this base)
}

TEST_CASE("a point beside a curved cell is never located in it: delta p after three adaptations to the total pressure", "[physics][vortex-shedding]") {
  FloatingPointTrap trap;
  // The walk to p(0.25, 0.2) starts in the cell of p(0.15, 0.2), across the cylinder; Newton on that
  // curved cell's map wandered into its reference triangle without reaching the point, which was then
  // "located" there: delta p came out 0.0008 after the third adaptation.
  FlowAdaptationOptions o;
  o.estimator = FlowEstimator::TotalPressure;
  const SteadyAdaptationResult r = adapt_steady(shedding_mesh_family(0.04), 0.3, 3, o);
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    CAPTURE(k);
    REQUIRE(std::abs(r.history[k].pressure_difference - 0.1175) < 0.02 * 0.1175);
  }
}
