#include "physics/schaefer_turek.h"

#include "common/error.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/enrichment.h"
#include "core2d/planar_domain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::physics {

using core2d::TriMesh;
using core2d::VertexHandle;

namespace {

// The near-wake box of SchaeferTurekMeshOptions::wake_size.
constexpr double kWakeX0 = 0.1, kWakeX1 = 1.0, kWakeY0 = 0.1, kWakeY1 = 0.31;
// How fast the wake size may grow away from the box (per unit distance, as a fraction of the distance).
constexpr double kWakeGrowth = 0.3;

double distance_to_wake(const Point3& x) {
  const double dx = std::max({kWakeX0 - x[0], 0.0, x[0] - kWakeX1});
  const double dy = std::max({kWakeY0 - x[1], 0.0, x[1] - kWakeY1});
  return std::hypot(dx, dy);
}

}  // namespace

TriMesh make_schaefer_turek_mesh(const SchaeferTurekMeshOptions& options) {
  EVOMESH_ASSERT(options.size > 0.0 && options.cylinder_size > 0.0);
  core2d::MesherOptions mesher(options.size);
  mesher.tag_size[kBodyTag] = options.cylinder_size;
  mesher.rho_from_boundary = options.graded;
  TriMesh mesh = core2d::mesh_domain(core2d::builtin_domain("cylinder-channel"), mesher);
  if (options.wake_size > 0.0) {
    for (VertexHandle v : mesh.vertices()) {
      const double wake = options.wake_size + kWakeGrowth * distance_to_wake(mesh.position(v.idx()));
      mesh.set_rho(v, std::min(mesh.rho(v), wake));
    }
    core2d::Enricher(mesh, mesher.enrichment).run();
  }
  return mesh;
}

Point3 schaefer_turek_inflow(const Point3& x, double max_inflow) {
  const double y = x[1];
  return {4.0 * max_inflow * y * (kChannelHeight - y) / (kChannelHeight * kChannelHeight), 0.0, 0.0};
}

NavierStokesOptions schaefer_turek_options(double max_inflow) {
  NavierStokesOptions options;
  options.viscosity = 1e-3;
  options.boundary[kInflowTag] =
      FlowBoundaryCondition::prescribed([max_inflow](const Point3& x, double) { return schaefer_turek_inflow(x, max_inflow); });
  options.boundary[kWallTag] = FlowBoundaryCondition::no_slip();
  options.boundary[kBodyTag] = FlowBoundaryCondition::no_slip();
  options.boundary[kOutflowTag] = FlowBoundaryCondition::do_nothing();
  return options;
}

SchaeferTurekMeasures measure_schaefer_turek(const NavierStokes& solver, double max_inflow) {
  SchaeferTurekMeasures out;
  const FlowForce f = solver.force(kBodyTag);
  const double mean = 2.0 * max_inflow / 3.0;
  const double scale = 2.0 / (mean * mean * kCylinderDiameter);
  out.drag = f.x;
  out.lift = f.y;
  out.drag_coefficient = scale * f.x;
  out.lift_coefficient = scale * f.y;
  out.pressure_difference = solver.pressure_at({0.15, 0.2, 0.0}) - solver.pressure_at({0.25, 0.2, 0.0});
  return out;
}

namespace {

// The local maxima of one measure of the series, each refined by the parabola through it and its
// two neighbours: (time, value).
template <class Get>
std::vector<std::pair<double, double>> refined_maxima(const std::vector<SheddingSample>& samples, Get get) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
    const double a = get(samples[k - 1]), b = get(samples[k]), c = get(samples[k + 1]);
    if (!(b > a && b >= c)) continue;
    // The parabola b + beta s + gamma s^2 through the three samples (s = t - t_k).
    const double h0 = samples[k].time - samples[k - 1].time, h1 = samples[k + 1].time - samples[k].time;
    const double gamma = ((a - b) / h0 + (c - b) / h1) / (h0 + h1);
    const double beta = (c - b) / h1 - gamma * h1;
    const double shift = gamma < 0.0 ? std::clamp(-beta / (2.0 * gamma), -h0, h1) : 0.0;
    out.emplace_back(samples[k].time + shift, b + beta * shift + gamma * shift * shift);
  }
  return out;
}

}  // namespace

SheddingMeasures measure_shedding(const std::vector<SheddingSample>& samples, double max_inflow, int periods) {
  SheddingMeasures out;
  EVOMESH_ASSERT(periods >= 1);
  // The lift's maxima, one per oscillation: the series is cut at its upward crossings of the mean
  // (with a hysteresis of a quarter of the amplitude, so that the small jumps an adaptation puts in
  // the forces make no crossing), and the largest local maximum of each piece is the period's.
  std::vector<std::pair<double, double>> lift;
  if (samples.size() >= 3) {
    double low = samples.front().lift_coefficient, high = low, sum = 0.0;
    for (const SheddingSample& s : samples) {
      low = std::min(low, s.lift_coefficient);
      high = std::max(high, s.lift_coefficient);
      sum += s.lift_coefficient;
    }
    const double mean = sum / static_cast<double>(samples.size()), band = 0.25 * 0.5 * (high - low);
    const std::vector<std::pair<double, double>> maxima =
        refined_maxima(samples, [](const SheddingSample& s) { return s.lift_coefficient; });
    std::vector<double> crossings;  // the times of the upward crossings
    bool below = false;
    for (std::size_t k = 1; k < samples.size(); ++k) {
      if (samples[k - 1].lift_coefficient < mean - band) below = true;
      if (below && samples[k].lift_coefficient >= mean + band) {
        crossings.push_back(samples[k].time);
        below = false;
      }
    }
    for (std::size_t c = 0; c + 1 < crossings.size(); ++c) {
      std::pair<double, double> best{0.0, -std::numeric_limits<double>::infinity()};
      for (const auto& m : maxima)
        if (m.first >= crossings[c] && m.first < crossings[c + 1] && m.second > best.second) best = m;
      if (std::isfinite(best.second)) lift.push_back(best);
    }
    // The oscillation after the last crossing, when its maximum has been passed (the lift back
    // below the mean since).
    if (!crossings.empty()) {
      std::pair<double, double> best{0.0, -std::numeric_limits<double>::infinity()};
      for (const auto& m : maxima)
        if (m.first >= crossings.back() && m.second > best.second) best = m;
      if (std::isfinite(best.second) && samples.back().lift_coefficient < mean && samples.back().time > best.first) lift.push_back(best);
    }
  }
  if (static_cast<int>(lift.size()) < periods + 1) return out;
  out.periodic = true;
  const std::size_t last = lift.size() - 1;
  out.period = (lift[last].first - lift[last - at(periods)].first) / periods;
  const double mean = 2.0 * max_inflow / 3.0;
  out.strouhal = kCylinderDiameter / (out.period * mean);
  const double start = lift[last - 1].first, end = lift[last].first;
  out.max_lift_coefficient = lift[last].second;
  out.drift = std::abs(lift[last].second - lift[last - 1].second) / lift[last - 1].second;
  // The drag's maxima (two per lift period) within the last period, and its samples there.
  for (const auto& m : refined_maxima(samples, [](const SheddingSample& s) { return s.drag_coefficient; }))
    if (m.first >= start && m.first <= end) out.max_drag_coefficient = std::max(out.max_drag_coefficient, m.second);
  for (const SheddingSample& s : samples)
    if (s.time >= start && s.time <= end) out.max_drag_coefficient = std::max(out.max_drag_coefficient, s.drag_coefficient);
  // Delta p half a period after the last period's start, linearly interpolated.
  const double target = start + 0.5 * (end - start);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].time < target) continue;
    const double t0 = samples[k - 1].time, t1 = samples[k].time;
    const double w = t1 > t0 ? (target - t0) / (t1 - t0) : 0.0;
    out.pressure_difference = (1 - w) * samples[k - 1].pressure_difference + w * samples[k].pressure_difference;
    break;
  }
  return out;
}

}  // namespace evomesh::physics
