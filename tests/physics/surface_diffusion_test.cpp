// Mullins surface diffusion (physics/surface_diffusion.h): the decay of a cosine surface against
// omega = -B gamma k^4, the conservation of the area, the chain of a mesh's surface, and, coupled to
// the P2 elasticity on a slab, the Asaro-Tiller-Grinfeld growth rates and critical wavenumber. The
// rate measurements are physics/surface_diffusion_validation.h's, the same that `evomesh validate
// surface-diffusion` runs.
#include "physics/elasticity.h"
#include "physics/slab_mesh.h"
#include "physics/surface_diffusion.h"
#include "physics/surface_diffusion_validation.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::physics;
using evomesh::core2d::TriMesh;
using evomesh_test::FloatingPointTrap;

namespace {

// The surface y = 1 + A cos(k x) on [0, L], n equal segments.
std::vector<Point3> cosine_chain(double L, double k, double A, int n) {
  std::vector<Point3> chain(at(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double x = i == n ? L : L * i / n;
    chain[at(i)] = {x, 1.0 + A * std::cos(k * x), 0.0};
  }
  return chain;
}

// Pure Mullins diffusion at the tests' B = 0.7, gamma = 1.3 (physics/surface_diffusion_validation.h).
MullinsDecay decay(double k, int n, int steps, double stretch = 0.0) {
  MullinsDecayOptions options;
  options.diffusion.mobility = 0.7;
  options.diffusion.surface_energy = 1.3;
  options.vertices = n;
  options.steps = steps;
  options.stretch = stretch;
  return mullins_decay(k, options);
}

}  // namespace

TEST_CASE("Mullins decay of a cosine surface at the rate B gamma k^4 for three wavelengths", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  const double B = 0.7, gamma = 1.3;
  for (double k : {1.0, 2.0, 3.0}) {  // k L = m pi on L = pi: mirror-periodic modes 1, 2, 3
    const MullinsDecay run = decay(k, 96, 200);
    const double analytic = -B * gamma * std::pow(k, 4);
    std::printf("Mullins k = %.0f: measured %.5f, analytic %.5f (ratio %.5f), area drift %.2e of A L\n", k, run.rate, analytic,
                run.rate / analytic, run.area_drift);
    REQUIRE(run.rate == Approx(analytic).epsilon(0.02));
    REQUIRE(run.area_drift < 1e-4);
  }
}

TEST_CASE("Mullins decay on unevenly spaced surface vertices", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  const double k = 2.0;
  const MullinsDecay run = decay(k, 96, 200, 0.3);  // edges from 0.7 to 1.3 times the mean
  const double analytic = -0.7 * 1.3 * std::pow(k, 4);
  std::printf("Mullins k = 2, uneven spacing: measured %.5f, analytic %.5f (ratio %.5f)\n", run.rate, analytic, run.rate / analytic);
  REQUIRE(run.rate == Approx(analytic).epsilon(0.02));
  REQUIRE(run.area_drift < 1e-4);
}

TEST_CASE("a large step stays stable and keeps the area", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  // Fifty steps each 1000 times the explicit limit h^4 / (8 B gamma) on a rough chain: the
  // fourth-order term is implicit, so the grid-scale roughness decays instead of blowing up.
  const int n = 64;
  std::vector<Point3> chain = cosine_chain(M_PI, 1.0, 0.01, n);
  for (int i = 1; i < n; ++i) chain[at(i)][1] += (i % 2 ? 1e-3 : -1e-3);
  const SurfaceDiffusionOptions options;
  const double h = M_PI / n, dt = 1000.0 * std::pow(h, 4) / 8.0;
  const std::vector<double> no_stress(chain.size(), 0.0);
  double area = 0.0, roughness = 0.0;
  for (int s = 0; s < 50; ++s) {
    const SurfaceDiffusionStep step = surface_diffusion_step(chain, no_stress, dt, options);
    for (std::size_t i = 0; i < chain.size(); ++i) chain[i] = add(chain[i], step.displacement[i]);
    area += step.area_change;
  }
  for (int i = 1; i < n; ++i) roughness = std::max(roughness, std::abs(chain[at(i + 1)][1] - 2 * chain[at(i)][1] + chain[at(i - 1)][1]));
  REQUIRE(roughness < 1e-4);  // from 4e-3
  REQUIRE(std::abs(area) < 1e-6);
}

namespace {

struct GrooveRun {
  double depth = 0.0;       // the lowest point of the surface at the end
  double area_change = 0.0; // the summed area changes over the groove's initial area
  double step_ratio = 0.0;  // the largest step ratio of the run
};

// A deep, narrow Gaussian groove y = 1 - 0.3 exp(-(x - 1)^2 / 0.01) on [0, 2] (slopes up to 2.6,
// curvature 60 at the bottom), 200 edges, smoothed by pure Mullins diffusion to T = 2e-5 with steps
// of `factor` times the explicit limit h^4 / (8 B gamma).
GrooveRun groove(double factor) {
  const int n = 200;
  std::vector<Point3> chain(at(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double x = 2.0 * i / n;
    chain[at(i)] = {x, 1.0 - 0.3 * std::exp(-(x - 1) * (x - 1) / 0.01), 0.0};
  }
  const SurfaceDiffusionOptions options;
  const double T = 2e-5, dt = factor * std::pow(2.0 / n, 4) / 8.0;
  const int steps = static_cast<int>(std::ceil(T / dt));
  const std::vector<double> no_stress(chain.size(), 0.0);
  GrooveRun run;
  for (int s = 0; s < steps; ++s) {
    const SurfaceDiffusionStep step = surface_diffusion_step(chain, no_stress, T / steps, options);
    for (std::size_t i = 0; i < chain.size(); ++i) chain[i] = add(chain[i], step.displacement[i]);
    run.area_change += step.area_change;
    run.step_ratio = std::max(run.step_ratio, step.step_ratio);
  }
  run.depth = 1.0;
  for (const Point3& p : chain) run.depth = std::min(run.depth, p[1]);
  run.area_change /= 0.3 * std::sqrt(M_PI * 0.01);
  return run;
}

}  // namespace

TEST_CASE("a deep groove under steps far beyond the explicit limit stays stable", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  const GrooveRun reference = groove(10.0);
  for (double factor : {100.0, 1000.0}) {
    const GrooveRun run = groove(factor);
    std::printf("groove, dt = %.0f x explicit: lowest point %.5f (reference %.5f), area change %.2e of the groove's, "
                "largest step ratio %.2f\n",
                factor, run.depth, reference.depth, run.area_change, run.step_ratio);
    REQUIRE(std::abs(run.depth - reference.depth) < (factor < 500 ? 5e-3 : 2e-2) * (1.0 - reference.depth));
    REQUIRE(std::abs(run.area_change) < (factor < 500 ? 1e-3 : 1e-2));
  }
}

TEST_CASE("the surface chain of a slab, its curvature and its displacement field", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  SlabOptions slab;
  slab.nx = 10;
  slab.ny = 3;
  slab.surface = [](double x) { return 0.01 * std::cos(M_PI * x); };
  TriMesh mesh = make_slab_mesh(slab);
  const auto chain = boundary_chain(mesh, SlabTop);
  REQUIRE(chain.size() == 11);
  for (int i = 0; i <= slab.nx; ++i) REQUIRE(chain[at(i)].idx() == slab_vertex(slab, i, slab.ny));  // x from 0 to L
  REQUIRE(boundary_chain(mesh, 99).empty());
  const std::vector<Point3> points = chain_points(mesh, chain);
  const std::vector<double> kappa = chain_curvature(points, SurfaceDiffusionOptions{});
  // kappa = -h'' / (1 + h'^2)^(3/2): positive on the crest at x = 0, negative in the trough at x = 1.
  REQUIRE(kappa.front() == Approx(0.01 * M_PI * M_PI).epsilon(0.01));
  REQUIRE(kappa.back() == Approx(-0.01 * M_PI * M_PI).epsilon(0.01));
  const std::vector<Point3> d(chain.size(), Point3{0.0, 0.5, 0.0});
  const int field = write_chain_displacement(mesh, chain, d, "surface_motion");
  REQUIRE(mesh.field_info(field).components == 2);
  for (core2d::VertexHandle v : mesh.vertices()) {
    const bool on_top = std::find(chain.begin(), chain.end(), v) != chain.end();
    REQUIRE(mesh.field(v, field)[1] == (on_top ? 0.5 : 0.0));
  }
}

namespace {

// The instability, coupled (physics/surface_diffusion_validation.h: the slab [0, pi / k] x [0, 2 pi /
// k], A k = 0.01, rollers, the elasticity solved and the slab rebuilt on the moved surface at each
// step).
void check_atg(const AtgOptions& setup, const std::vector<double>& ratios, double rate_tolerance, double k_c_tolerance) {
  std::vector<double> ks, rates;
  for (double r : ratios) {
    const double k = r * setup.k_c;
    const double measured = atg_rate(k, setup);
    const double analytic = linear_growth_rate(k, setup.diffusion, setup.young, setup.poisson, setup.stress());
    std::printf("ATG k/k_c = %.3f: measured %+.6f, analytic %+.6f (ratio %.4f)\n", r, measured, analytic, measured / analytic);
    REQUIRE(measured == Approx(analytic).epsilon(rate_tolerance));
    ks.push_back(k);
    rates.push_back(measured);
  }
  const double k_c = fitted_critical_wavenumber(ks, rates, setup.diffusion.mobility);
  const double analytic = critical_wavenumber(setup.diffusion, setup.young, setup.poisson, setup.stress());
  std::printf("ATG k_c: measured %.5f, analytic %.5f (ratio %.5f)\n", k_c, analytic, k_c / analytic);
  REQUIRE(k_c == Approx(analytic).epsilon(k_c_tolerance));
}

}  // namespace

TEST_CASE("Asaro-Tiller-Grinfeld growth and decay rates and k_c from the coupled elasticity", "[physics][surface-diffusion][atg]") {
  FloatingPointTrap trap;
  AtgOptions setup;  // 32 x 24 cells, 4 steps, E = 1, nu = 0.3, B = gamma = 1, k_c = 1
  check_atg(setup, {0.5, 0.75, 1.25, 1.5}, 0.05, 0.05);
}

// The fine-size validation behind `./run validate` (hidden: run with the tag [validate]): the same
// procedure as `evomesh validate surface-diffusion` (SurfaceDiffusionValidationOptions::full()),
// its JSON printed as the last line.
TEST_CASE("validate surface diffusion at the fine size", "[.][validate][physics]") {
  FloatingPointTrap trap;
  const SurfaceDiffusionValidation v = validate_surface_diffusion(SurfaceDiffusionValidationOptions::full());
  for (const RateRow& r : v.mullins) {
    std::printf("Mullins (N 256, 800 steps) k = %.0f: measured %.5f, analytic %.5f (ratio %.5f)\n", r.k, r.measured, r.analytic,
                r.measured / r.analytic);
    CHECK(r.measured == Approx(r.analytic).epsilon(0.02));
  }
  for (const RateRow& r : v.atg) {
    std::printf("ATG (64 x 48) k/k_c = %.3f: measured %+.6f, analytic %+.6f (ratio %.4f)\n", r.k, r.measured, r.analytic, r.measured / r.analytic);
    CHECK(r.measured == Approx(r.analytic).epsilon(0.05));
  }
  std::printf("ATG k_c: measured %.5f, analytic %.5f (ratio %.5f)\n", v.k_c_measured, v.k_c_analytic, v.k_c_measured / v.k_c_analytic);
  CHECK(v.k_c_measured == Approx(v.k_c_analytic).epsilon(0.05));
  std::printf("%s\n", to_json(v).dump(-1).c_str());
}
