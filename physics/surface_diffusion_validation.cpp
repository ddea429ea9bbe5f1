#include "physics/surface_diffusion_validation.h"

#include "common/error.h"
#include "physics/elasticity.h"
#include "physics/slab_mesh.h"

#include <cmath>

namespace evomesh::physics {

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

double fitted_rate(const std::vector<double>& time, const std::vector<double>& amplitude) {
  EVOMESH_ASSERT(time.size() == amplitude.size() && time.size() >= 2);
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

double fitted_critical_wavenumber(const std::vector<double>& k, const std::vector<double>& rate, double mobility) {
  EVOMESH_ASSERT(k.size() == rate.size() && k.size() >= 2);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double y = rate[i] / (mobility * k[i] * k[i] * k[i]);
    sx += k[i];
    sy += y;
    sxx += k[i] * k[i];
    sxy += k[i] * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), intercept = (sy - slope * sx) / n;
  return -intercept / slope;
}

namespace {

// The surface y = 1 + A cos(k x) on [0, L], n segments, spaced by `stretch` (MullinsDecayOptions).
std::vector<Point3> cosine_chain(double L, double k, double A, int n, double stretch) {
  std::vector<Point3> chain(at(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double x = i == n ? L : L * (t + stretch * std::sin(2 * M_PI * t) / (2 * M_PI));
    chain[at(i)] = {x, 1.0 + A * std::cos(k * x), 0.0};
  }
  return chain;
}

}  // namespace

MullinsDecay mullins_decay(double k, const MullinsDecayOptions& options) {
  EVOMESH_ASSERT(k > 0 && options.vertices >= 2 && options.steps >= 1);
  const double B = options.diffusion.mobility, gamma = options.diffusion.surface_energy;
  const double L = M_PI, A = 0.01 / k;
  std::vector<Point3> chain = cosine_chain(L, k, A, options.vertices, options.stretch);
  const double T = 0.5 / (B * gamma * std::pow(k, 4)), dt = T / options.steps;
  const std::vector<double> no_stress(chain.size(), 0.0);
  std::vector<double> time{0.0}, amplitude{cosine_amplitude(chain, k)};
  double area = 0.0;
  for (int s = 0; s < options.steps; ++s) {
    const SurfaceDiffusionStep step = surface_diffusion_step(chain, no_stress, dt, options.diffusion);
    for (std::size_t i = 0; i < chain.size(); ++i) chain[i] = add(chain[i], step.displacement[i]);
    area += step.area_change;
    time.push_back((s + 1) * dt);
    amplitude.push_back(cosine_amplitude(chain, k));
  }
  MullinsDecay run;
  run.rate = fitted_rate(time, amplitude);
  run.analytic = linear_growth_rate(k, options.diffusion, 1.0, 0.0, 0.0);
  run.area_drift = std::abs(area) / (A * L);
  return run;
}

double AtgOptions::stress() const {
  return std::sqrt(k_c * young * diffusion.surface_energy / (2.0 * (1.0 - poisson * poisson)));
}

double atg_rate(double k, const AtgOptions& setup) {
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
  // The rate's first-order error (a + b) / 2 (surface_diffusion.h) at 0.1%.
  const double w0 = (1.0 - setup.poisson * setup.poisson) * sigma * sigma / (2.0 * setup.young);
  const double B = setup.diffusion.mobility, gamma = setup.diffusion.surface_energy;
  const double dt = 0.002 / (B * 4.0 * w0 * k * k * k + B * gamma * k * k * k * k);
  core2d::TriMesh mesh = make_slab_mesh(slab);
  std::vector<double> time, amplitude;
  for (int s = 0; s <= setup.steps; ++s) {
    const auto chain = boundary_chain(mesh, SlabTop);
    std::vector<Point3> top = chain_points(mesh, chain);
    time.push_back(s * dt);
    amplitude.push_back(cosine_amplitude(top, k));
    if (s == setup.steps) break;
    const ElasticSolution solution = solve_elasticity(mesh, elastic);
    EVOMESH_ASSERT_MSG(solution.status == ElasticityStatus::Solved, "the rollers hold the slab");
    const SurfaceDiffusionStep step = surface_diffusion_step(top, chain_values(solution.vertex_energy_density, chain), dt, setup.diffusion);
    for (std::size_t i = 0; i < top.size(); ++i) top[i] = add(top[i], step.displacement[i]);
    mesh = make_slab_mesh(slab, top);
  }
  return fitted_rate(time, amplitude);
}

SurfaceDiffusionValidationOptions SurfaceDiffusionValidationOptions::full() {
  SurfaceDiffusionValidationOptions o;
  o.atg.nx = 64;
  o.atg.ny = 48;
  o.atg.steps = 6;
  o.atg_ratios = {0.25, 0.5, 0.75, 0.9, 1.1, 1.25, 1.5, 2.0};
  o.mullins_k = {1.0, 2.0, 3.0, 4.0};
  o.mullins_vertices = 256;
  o.mullins_steps = 800;
  return o;
}

SurfaceDiffusionValidationOptions SurfaceDiffusionValidationOptions::quick() { return SurfaceDiffusionValidationOptions{}; }

SurfaceDiffusionValidation validate_surface_diffusion(const SurfaceDiffusionValidationOptions& options) {
  const AtgOptions& atg = options.atg;
  SurfaceDiffusionValidation v;
  v.mobility = atg.diffusion.mobility;
  v.surface_energy = atg.diffusion.surface_energy;
  v.young = atg.young;
  v.poisson = atg.poisson;
  v.stress = atg.stress();
  MullinsDecayOptions mullins;
  mullins.diffusion = atg.diffusion;
  mullins.vertices = options.mullins_vertices;
  mullins.steps = options.mullins_steps;
  for (double k : options.mullins_k) {
    const MullinsDecay run = mullins_decay(k, mullins);
    v.mullins.push_back({k, run.rate, run.analytic});
  }
  std::vector<double> ks, rates;
  for (double r : options.atg_ratios) {
    const double k = r * atg.k_c;
    const double measured = atg_rate(k, atg);
    v.atg.push_back({k, measured, linear_growth_rate(k, atg.diffusion, atg.young, atg.poisson, v.stress)});
    ks.push_back(k);
    rates.push_back(measured);
  }
  v.k_c_measured = fitted_critical_wavenumber(ks, rates, atg.diffusion.mobility);
  v.k_c_analytic = critical_wavenumber(atg.diffusion, atg.young, atg.poisson, v.stress);
  return v;
}

Json to_json(const SurfaceDiffusionValidation& v) {
  Json root = Json::object();
  Json params = Json::object();
  params["B"] = v.mobility;
  params["gamma"] = v.surface_energy;
  params["E"] = v.young;
  params["nu"] = v.poisson;
  params["sigma"] = v.stress;
  root["params"] = params;
  auto rows = [](const std::vector<RateRow>& list) {
    Json out = Json::array();
    for (const RateRow& r : list) {
      Json row = Json::object();
      row["k"] = r.k;
      row["measured"] = r.measured;
      row["analytic"] = r.analytic;
      out.push_back(row);
    }
    return out;
  };
  root["mullins"] = rows(v.mullins);
  root["atg"] = rows(v.atg);
  Json k_c = Json::object();
  k_c["measured"] = v.k_c_measured;
  k_c["analytic"] = v.k_c_analytic;
  root["k_c"] = k_c;
  return root;
}

}  // namespace evomesh::physics
