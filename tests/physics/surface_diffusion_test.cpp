// Mullins surface diffusion (physics/surface_diffusion.h): the decay of a cosine surface against
// omega = -B gamma k^4, the conservation of the area, the chain of a mesh's surface, and, coupled to
// the P2 elasticity on a slab, the Asaro-Tiller-Grinfeld growth rates and critical wavenumber.
#include "physics/elasticity.h"
#include "physics/slab_mesh.h"
#include "physics/surface_diffusion.h"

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

// The cosine amplitude (2 / L) int_0^L (y - mean) cos(k x) dx of a chain spanning [0, L] with k L =
// m pi, by the trapezoidal rule on the chain's own x.
double cosine_amplitude(const std::vector<Point3>& chain, double k) {
  double mean = 0.0, sum = 0.0;
  const double L = chain.back()[0] - chain.front()[0];
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) mean += 0.5 * (chain[i + 1][0] - chain[i][0]) * (chain[i][1] + chain[i + 1][1]);
  mean /= L;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    const double dx = chain[i + 1][0] - chain[i][0];
    sum += 0.5 * dx * ((chain[i][1] - mean) * std::cos(k * chain[i][0]) + (chain[i + 1][1] - mean) * std::cos(k * chain[i + 1][0]));
  }
  return 2.0 * sum / L;
}

// The least-squares slope of log(amplitude) over time.
double fitted_rate(const std::vector<double>& time, const std::vector<double>& amplitude) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double y = std::log(std::abs(amplitude[i]));
    st += time[i];
    sy += y;
    stt += time[i] * time[i];
    sty += time[i] * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

// The surface y = 1 + A cos(k x) on [0, L], n segments; `stretch` > 0 spaces them unevenly
// (x = L (t + stretch sin(2 pi t) / (2 pi))), as an adapted mesh would.
std::vector<Point3> cosine_chain(double L, double k, double A, int n, double stretch = 0.0) {
  std::vector<Point3> chain(at(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double x = i == n ? L : L * (t + stretch * std::sin(2 * M_PI * t) / (2 * M_PI));
    chain[at(i)] = {x, 1.0 + A * std::cos(k * x), 0.0};
  }
  return chain;
}

struct DecayRun {
  double rate = 0.0;         // measured growth rate of the amplitude (negative: decay)
  double area_drift = 0.0;   // |sum of the area changes| over the initial amplitude times L
};

// Pure Mullins diffusion (w = 0) of the chain for the time T = 0.5 / (B gamma k^4) in steps of
// dt = T / steps, the rate fitted to the amplitude at every step.
DecayRun mullins_decay(double k, int n, int steps, double stretch = 0.0) {
  SurfaceDiffusionOptions options;
  options.mobility = 0.7;
  options.surface_energy = 1.3;
  const double L = M_PI, A = 0.01 / k;
  std::vector<Point3> chain = cosine_chain(L, k, A, n, stretch);
  const double T = 0.5 / (options.mobility * options.surface_energy * std::pow(k, 4)), dt = T / steps;
  const std::vector<double> no_stress(chain.size(), 0.0);
  std::vector<double> time{0.0}, amplitude{cosine_amplitude(chain, k)};
  DecayRun run;
  double area = 0.0;
  for (int s = 0; s < steps; ++s) {
    const SurfaceDiffusionStep step = surface_diffusion_step(chain, no_stress, dt, options);
    for (std::size_t i = 0; i < chain.size(); ++i) chain[i] = add(chain[i], step.displacement[i]);
    area += step.area_change;
    time.push_back((s + 1) * dt);
    amplitude.push_back(cosine_amplitude(chain, k));
  }
  run.rate = fitted_rate(time, amplitude);
  run.area_drift = std::abs(area) / (A * L);
  return run;
}

}  // namespace

TEST_CASE("Mullins decay of a cosine surface at the rate B gamma k^4 for three wavelengths", "[physics][surface-diffusion]") {
  FloatingPointTrap trap;
  const double B = 0.7, gamma = 1.3;
  for (double k : {1.0, 2.0, 3.0}) {  // k L = m pi on L = pi: mirror-periodic modes 1, 2, 3
    const DecayRun run = mullins_decay(k, 96, 200);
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
  const DecayRun run = mullins_decay(k, 96, 200, 0.3);  // edges from 0.7 to 1.3 times the mean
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

// The instability, coupled: the slab [0, pi / k] x [0, 2 pi / k] with the surface A cos(k x), A k =
// 0.01, stretched by rollers to the far-field stress sigma; each step solves the P2 elasticity on the
// current mesh, takes w at the surface vertices, moves them by one surface diffusion step, and
// rebuilds the slab on the moved surface (the surface moves by less than 1e-3 of A per step: the
// columns of the structured mesh just follow it). The depth 2 pi / k makes the finite thickness
// negligible (the perturbation decays as e^(-k y): e^(-2 pi) = 0.002 at the bottom).
struct AtgSetup {
  double young = 1.0, poisson = 0.3, k_c = 1.0;
  SurfaceDiffusionOptions diffusion;
  int nx = 32, ny = 24, steps = 4;
  double grading = 2.5;
  // sigma such that k_c = 2 (1 - nu^2) sigma^2 / (E gamma)
  double stress() const { return std::sqrt(k_c * young * diffusion.surface_energy / (2.0 * (1.0 - poisson * poisson))); }
};

double atg_rate(const AtgSetup& setup, double k) {
  const double A = 0.01 / k, sigma = setup.stress();
  const double strain = sigma * (1.0 - setup.poisson * setup.poisson) / setup.young;  // far field, sigma_yy = 0
  SlabOptions slab;
  slab.length = M_PI / k;
  slab.height = 2.0 * M_PI / k;
  slab.nx = setup.nx;
  slab.ny = setup.ny;
  slab.grading = setup.grading;
  slab.surface = [&](double x) { return A * std::cos(k * x); };
  ElasticityOptions elastic;
  elastic.young = setup.young;
  elastic.poisson = setup.poisson;
  elastic.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
  elastic.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  elastic.boundary[SlabRight] = ElasticBoundaryCondition::roller(strain * slab.length);
  // dt: the scheme's first-order error in the rate is (a + b) / 2 with a = dt B 4 w0 k^3 and b = dt B
  // gamma k^4 (the two parts of g(k), surface_diffusion.h): 0.1% here.
  const double w0 = (1.0 - setup.poisson * setup.poisson) * sigma * sigma / (2.0 * setup.young);
  const double B = setup.diffusion.mobility, gamma = setup.diffusion.surface_energy;
  const double dt = 0.002 / (B * 4.0 * w0 * k * k * k + B * gamma * k * k * k * k);
  TriMesh mesh = make_slab_mesh(slab);
  std::vector<double> time, amplitude;
  for (int s = 0; s <= setup.steps; ++s) {
    const auto chain = boundary_chain(mesh, SlabTop);
    std::vector<Point3> top = chain_points(mesh, chain);
    time.push_back(s * dt);
    amplitude.push_back(cosine_amplitude(top, k));
    if (s == setup.steps) break;
    const ElasticSolution solution = solve_elasticity(mesh, elastic);
    REQUIRE(solution.status == ElasticityStatus::Solved);
    const SurfaceDiffusionStep step = surface_diffusion_step(top, chain_values(solution.vertex_energy_density, chain), dt, setup.diffusion);
    for (std::size_t i = 0; i < top.size(); ++i) top[i] = add(top[i], step.displacement[i]);
    mesh = make_slab_mesh(slab, top);
  }
  return fitted_rate(time, amplitude);
}

// k_c from measured rates: omega / (B k^3) = 4 w0 - gamma k is linear in k; its least-squares line
// through the measured points crosses zero at the measured k_c.
double fitted_critical_wavenumber(const std::vector<double>& k, const std::vector<double>& rate, double B) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double y = rate[i] / (B * k[i] * k[i] * k[i]);
    sx += k[i];
    sy += y;
    sxx += k[i] * k[i];
    sxy += k[i] * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), intercept = (sy - slope * sx) / n;
  return -intercept / slope;
}

void check_atg(const AtgSetup& setup, const std::vector<double>& ratios, double rate_tolerance, double k_c_tolerance) {
  std::vector<double> ks, rates;
  for (double r : ratios) {
    const double k = r * setup.k_c;
    const double measured = atg_rate(setup, k);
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
  AtgSetup setup;
  setup.diffusion.mobility = 1.0;
  setup.diffusion.surface_energy = 1.0;
  check_atg(setup, {0.5, 0.75, 1.25, 1.5}, 0.05, 0.05);
}

// The fine-size validation behind `./run validate` (hidden: run with the tag [validate]); it prints
// the measured rates as one JSON line in the shape of `evomesh validate surface-diffusion --json`.
TEST_CASE("validate surface diffusion at the fine size", "[.][validate][physics]") {
  FloatingPointTrap trap;
  AtgSetup setup;
  setup.nx = 64;
  setup.ny = 48;
  setup.steps = 6;
  std::string json = "{\"params\": {\"B\": 1, \"gamma\": 1, \"E\": 1, \"nu\": 0.3, \"sigma\": " + std::to_string(setup.stress()) + "}";
  json += ", \"mullins\": [";
  for (double k : {1.0, 2.0, 3.0, 4.0}) {
    const DecayRun run = mullins_decay(k, 256, 800);
    const double analytic = -0.7 * 1.3 * std::pow(k, 4);
    std::printf("Mullins (N 256, 800 steps) k = %.0f: measured %.5f, analytic %.5f (ratio %.5f), area drift %.2e\n", k, run.rate,
                analytic, run.rate / analytic, run.area_drift);
    CHECK(run.rate == Approx(analytic).epsilon(0.02));
    json += std::string(k == 1.0 ? "" : ", ") + "{\"k\": " + std::to_string(k) + ", \"measured\": " + std::to_string(run.rate) +
            ", \"analytic\": " + std::to_string(analytic) + "}";
  }
  json += "], \"atg\": [";
  std::vector<double> ks, rates;
  for (double r : {0.25, 0.5, 0.75, 0.9, 1.1, 1.25, 1.5, 2.0}) {
    const double k = r * setup.k_c;
    const double measured = atg_rate(setup, k);
    const double analytic = linear_growth_rate(k, setup.diffusion, setup.young, setup.poisson, setup.stress());
    std::printf("ATG (%d x %d) k/k_c = %.3f: measured %+.6f, analytic %+.6f (ratio %.4f)\n", setup.nx, setup.ny, r, measured, analytic,
                measured / analytic);
    CHECK(measured == Approx(analytic).epsilon(0.05));
    json += std::string(ks.empty() ? "" : ", ") + "{\"k\": " + std::to_string(k) + ", \"measured\": " + std::to_string(measured) +
            ", \"analytic\": " + std::to_string(analytic) + "}";
    ks.push_back(k);
    rates.push_back(measured);
  }
  const double k_c = fitted_critical_wavenumber(ks, rates, setup.diffusion.mobility);
  const double analytic = critical_wavenumber(setup.diffusion, setup.young, setup.poisson, setup.stress());
  std::printf("ATG k_c: measured %.5f, analytic %.5f (ratio %.5f)\n", k_c, analytic, k_c / analytic);
  CHECK(k_c == Approx(analytic).epsilon(0.05));
  json += "], \"k_c\": {\"measured\": " + std::to_string(k_c) + ", \"analytic\": " + std::to_string(analytic) + "}}";
  std::printf("%s\n", json.c_str());
}
