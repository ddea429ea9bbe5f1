// demo crack-nucleation: the paper's section 9 (figures 14-15) driven by its physics
// (physics/crack_nucleation.h): a bar under lateral tension with a small smooth depression in its
// upper surface; each time step solves the plane-strain elasticity, moves the top by one Mullins
// surface diffusion step through the dynamic cycle (the side walls sliding) and adapts the mesh to
// the strain energy (eqs 1-4 with E = w). The command parses its options, runs the driver, and writes
// the frames, the .pvd, SVGs and report.json.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/progress.h"
#include "apps/report.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/svg_figure.h"
#include "physics/crack_nucleation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>

namespace evomesh::app {

namespace {

// The triangles whose centroids lie in the square of half side `half` about `center`, as a mesh of
// their own (for a close-up figure of the tip); the window's cut edges are left untagged.
core2d::TriMesh window(const core2d::TriMesh& mesh, const Point3& center, double half) {
  const MeshData all = mesh.to_data();
  MeshData part;
  part.dim = 2;
  part.tag_names = all.tag_names;
  std::vector<int> old2new(all.points.size(), -1);
  std::set<std::pair<int, int>> edges;
  for (std::size_t t = 0; t + 2 < all.elements.size(); t += 3) {
    Point3 c{0, 0, 0};
    for (int k = 0; k < 3; ++k) c = add(c, times(1.0 / 3.0, all.points[at(all.elements[t + at(k)])]));
    if (std::abs(c[0] - center[0]) > half || std::abs(c[1] - center[1]) > half) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = all.elements[t + at(k)], w = all.elements[t + at((k + 1) % 3)];
      edges.insert({std::min(v, w), std::max(v, w)});
      if (old2new[at(v)] < 0) {
        old2new[at(v)] = static_cast<int>(part.points.size());
        part.points.push_back(all.points[at(v)]);
      }
      part.elements.push_back(old2new[at(v)]);
    }
    part.element_tags.push_back(0);
  }
  for (std::size_t f = 0; f + 1 < all.facets.size(); f += 2) {
    const int a = all.facets[f], b = all.facets[f + 1];
    if (!edges.count({std::min(a, b), std::max(a, b)})) continue;
    part.facets.push_back(old2new[at(a)]);
    part.facets.push_back(old2new[at(b)]);
    part.facet_tags.push_back(all.facet_tags[f / 2]);
  }
  std::vector<std::string> warnings;  // the cut edges are untagged: expected
  return core2d::TriMesh::from_data(part, warnings);
}

void write_figures(const FrameWriter& frames, const core2d::TriMesh& mesh, const physics::CrackState& s, int step) {
  const MeshInfo info = core2d::mesh_info(mesh);
  core2d::SvgOptions svg;
  svg.width_px = 1400;
  char title[192];
  std::snprintf(title, sizeof title, "crack-nucleation, step %d, t = %.2f: depth %.3f, tip radius %.3g, %zu triangles, angles %.1f to %.1f", step,
                s.time, s.depth, s.tip_radius, info.elements, info.min_angle_deg, info.max_angle_deg);
  svg.title = title;
  char file[40];
  std::snprintf(file, sizeof file, "step_%04d.svg", step);
  core2d::write_svg(frames.path(file), mesh, svg);
  // the tip at close range: a square of twice the initial width about it
  const double half = std::max(2.0 * s.depth, 1.0);
  core2d::TriMesh close;
  try {
    close = window(mesh, s.tip, half);
  } catch (const InputError&) {
    return;  // the window's cut left a vertex that is not manifold: no close-up this time
  }
  svg.width_px = 900;
  std::snprintf(title, sizeof title, "crack-nucleation, step %d, t = %.2f: the tip (%.2f, %.2f), %.1f x %.1f window", step, s.time, s.tip[0],
                s.tip[1], 2 * half, 2 * half);
  svg.title = title;
  std::snprintf(file, sizeof file, "tip_%04d.svg", step);
  core2d::write_svg(frames.path(file), close, svg);
}

Json state_json(const physics::CrackState& s, const MeshInfo& info) {
  Json j = Json::object();
  j["time"] = s.time;
  j["depth"] = s.depth;
  j["tip_curvature"] = s.tip_curvature;
  j["elements"] = s.elements;
  j["tip_density_ratio"] = s.tip_density_ratio;
  if (std::isfinite(s.tip_radius)) j["tip_radius"] = s.tip_radius;
  j["tip_edge"] = s.tip_edge;
  j["tip_x"] = s.tip[0];
  j["tip_y"] = s.tip[1];
  j["level"] = s.level;
  j["tip_energy_density"] = s.tip_energy_density;
  j["max_energy_density"] = s.max_energy_density;
  j["near_density"] = s.near_density;
  j["far_density"] = s.far_density;
  j["surface_vertices"] = s.surface_vertices;
  j["vertices"] = info.vertices;
  j["min_angle_deg"] = info.min_angle_deg;
  j["max_angle_deg"] = info.max_angle_deg;
  j["valid"] = info.valid;
  return j;
}

Json parameters_json(const physics::CrackNucleationOptions& o) {
  Json p = Json::object();
  p["E"] = o.young;
  p["nu"] = o.poisson;
  p["gamma"] = o.diffusion.surface_energy;
  p["B"] = o.diffusion.mobility;
  p["sigma"] = o.stress;
  p["strain"] = o.strain();
  p["k_c"] = o.critical_wavenumber();
  p["depth"] = o.depth;
  p["width"] = o.width;
  p["width_k_c"] = o.width * o.critical_wavenumber();
  p["length"] = o.length;
  p["height"] = o.height;
  p["far_size"] = o.far_size;
  p["surface_size"] = o.surface_size;
  p["curvature_size"] = o.curvature_size;
  p["min_size"] = o.min_size;
  p["gradation"] = o.gradation;
  p["lambda"] = o.energy.lambda;
  p["mu"] = o.energy.mu;
  p["alpha"] = o.energy.alpha;
  p["max_time_step"] = o.max_time_step;
  p["max_step_ratio"] = o.max_step_ratio;
  p["end_time"] = o.end_time;
  p["max_steps"] = o.max_steps;
  p["tip_resolution"] = o.tip_resolution;
  return p;
}

}  // namespace

int run_crack_nucleation_demo(const Args& args) {
  physics::CrackNucleationOptions options;
  options.max_steps = static_cast<int>(args.get_int("steps", options.max_steps));
  if (options.max_steps < 0 || options.max_steps > 100000) throw UsageError("demo crack-nucleation: --steps must be between 0 and 100000");
  options.end_time = args.get_double("time", options.end_time);
  if (!(options.end_time >= 0)) throw UsageError("demo crack-nucleation: --time must not be negative");
  const double resolution = args.get_double("resolution", 1.0);
  if (!(resolution >= 0.25 && resolution <= 8)) throw UsageError("demo crack-nucleation: --resolution must be between 0.25 and 8");
  options.far_size /= resolution;
  options.surface_size /= resolution;
  options.curvature_size /= resolution;
  options.min_size /= resolution;
  options.max_time_step = args.get_double("dt", options.max_time_step);
  if (!(options.max_time_step > 0)) throw UsageError("demo crack-nucleation: --dt must be positive");
  options.max_step_ratio = args.get_double("step-ratio", options.max_step_ratio);
  if (!(options.max_step_ratio > 0 && options.max_step_ratio <= 1)) throw UsageError("demo crack-nucleation: --step-ratio must be in (0, 1]");
  options.cycle = cycle_options(args, options.cycle);
  // Frames: one whenever the time has advanced by --frame-time or the depth has grown by 5% since the
  // last one (the groove's last stage takes many short steps), and the final state; an SVG pair
  // (the bar, the tip) every --svg-every frames.
  const double frame_time = args.get_double("frame-time", 0.5);
  if (!(frame_time >= 0)) throw UsageError("demo crack-nucleation: --frame-time must not be negative");
  const long every = args.get_int("svg-every", 5);
  if (every < 1) throw UsageError("demo crack-nucleation: --svg-every must be at least 1");
  const std::string out = args.get("out", "out/crack-nucleation");
  const auto start = std::chrono::steady_clock::now();

  OutputFiles outputs;
  outputs.folder(out, "--out");
  FrameWriter frames(outputs, out, "crack-nucleation");
  Progress progress(args, "crack-nucleation");
  physics::CrackNucleation run(options, progress.observer());
  Report report;
  report.root()["demo"] = "crack-nucleation";
  report.root()["parameters"] = parameters_json(options);
  report.root()["scheme"] = to_string(options.cycle.motion.scheme);
  report.set_initial(core2d::mesh_info(run.mesh()));
  frames.write_frame(run.mesh(), 0.0);
  write_figures(frames, run.mesh(), run.state(), 0);
  double frame_at = 0.0, frame_depth = run.state().depth;
  Json steps = Json::array();
  steps.push_back(state_json(run.state(), core2d::mesh_info(run.mesh())));
  if (!args.quiet())
    std::printf("%5s %8s %8s %8s %10s %9s %9s %8s %8s %8s %7s\n", "step", "time", "dt", "depth", "tip kappa", "tip r/h", "triangles", "min ang",
                "max ang", "near/far", "s");
  auto row = [&](int step, double dt, const physics::CrackState& s, const MeshInfo& info, double seconds) {
    if (args.quiet()) return;
    std::printf("%5d %8.3f %8.4f %8.4f %10.3f %9.2f %9zu %8.2f %8.2f %8.2f %7.2f\n", step, s.time, dt, s.depth, s.tip_curvature,
                s.tip_radius / s.tip_edge, s.elements, info.min_angle_deg, info.max_angle_deg, s.tip_density_ratio, seconds);
    std::fflush(stdout);
  };
  row(0, 0.0, run.state(), core2d::mesh_info(run.mesh()), seconds_since(start));
  double share_sum = 0.0;
  while (run.step() != StepStatus::Done) {
    const physics::CrackStepRecord& r = run.records().back();
    const MeshInfo info = core2d::mesh_info(run.mesh());
    if (!info.valid) throw InternalError("demo crack-nucleation: invalid mesh after step " + std::to_string(r.step) + ": " + info.problems.front());
    const bool frame = r.state.time >= frame_at + frame_time || r.state.depth >= 1.05 * frame_depth || run.done();
    if (frame) {
      frames.write_frame(run.mesh(), r.state.time);
      frame_at = r.state.time;
      frame_depth = r.state.depth;
      if ((frames.n_frames() - 1) % static_cast<std::size_t>(every) == 0 || run.done()) write_figures(frames, run.mesh(), r.state, r.step);
    }
    Json j = state_json(r.state, info);
    j["step"] = r.step;
    j["time_step"] = r.time_step;
    j["step_ratio"] = r.step_ratio;
    j["area_change"] = r.area_change;
    Json c = Json::object();
    c["collapses"] = r.cycle.collapses;
    c["swaps"] = r.cycle.swaps;
    c["insertions"] = r.cycle.insertions;
    c["boundary_splits"] = r.cycle.boundary_splits;
    c["substeps"] = r.cycle.substeps;
    c["refused"] = r.cycle.refused;
    j["counts"] = c;
    j["sigma_min"] = r.cycle.sigma_min;
    Json st = Json::object();
    st["solve"] = r.solve_seconds;
    st["surface"] = r.surface_seconds;
    for (int s = 0; s < kCycleStages; ++s) st[to_string(static_cast<CycleStage>(s))] = r.cycle.stage_seconds[static_cast<std::size_t>(s)];
    j["stage_seconds"] = st;
    j["adaptation_share"] = r.cycle.adaptation_share();
    share_sum += r.cycle.adaptation_share();
    steps.push_back(j);
    if (frame || args.verbose()) row(r.step, r.time_step, r.state, info, seconds_since(start));  // a row per frame (--verbose: per step)
  }
  progress.finish();
  frames.write_series();
  const physics::CrackState& first = run.initial();
  const physics::CrackState& last = run.state();
  report.root()["steps"] = steps;
  report.root()["stop"] = to_string(run.stop());
  report.root()["depth_growth"] = first.depth > 0 ? last.depth / first.depth : 0.0;
  report.root()["adaptation_share"] = run.records().empty() ? 0.0 : share_sum / static_cast<double>(run.records().size());
  report.root()["seconds"] = seconds_since(start);
  report.root()["ok"] = run.stop() != physics::CrackStop::MoveFailed;
  if (run.stop() == physics::CrackStop::MoveFailed)
    report.root()["why"] = "the movement stage exhausted its halvings (sigma_min < limit or inversion): the mesh is the last valid state";
  report.set_final(core2d::mesh_info(run.mesh()));
  report.write(outputs, frames.path("report.json"));
  if (!args.quiet()) {
    std::printf("stopped at t = %.3f after %zu steps (%s): depth %.4f -> %.4f (x%.2f), tip radius %.4g, %zu triangles, tip density %.1fx the far "
                "field, %.1f s\n",
                last.time, run.records().size(), to_string(run.stop()), first.depth, last.depth, first.depth > 0 ? last.depth / first.depth : 0.0,
                last.tip_radius, last.elements, last.tip_density_ratio, seconds_since(start));
    std::cout << "wrote " << frames.n_frames() << " frames, crack-nucleation.pvd, step_XXXX.svg, tip_XXXX.svg and report.json to " << out << "\n";
  }
  if (run.stop() == physics::CrackStop::MoveFailed)
    throw Incomplete("the movement stage failed in step " + std::to_string(run.records().size()) + " (sigma_min below its limit or an inversion after every halving); nothing was written");
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
