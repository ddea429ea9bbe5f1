// demo cylinder-channel: static adaptation following a pair of vortices shed from the cylinder and
// advected downstream (paper section 4, figures 2-6). The error estimator is the analytic vorticity
// magnitude of two Gaussian vortices; at every step the mesh adapts to it (eqs 1-4, then coarsening,
// swaps and enrichment), so the refinement follows the vortices with no lag and the region they
// leave coarsens back to the base size.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/report.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "demos/demos.h"
#include "core2d/svg_figure.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace evomesh::app {

namespace {

constexpr double kBaseSize = demos::CylinderChannel::kBaseSize;
constexpr double kCore = demos::CylinderChannel::kCore;

core2d::Vec3 to_vec3(const Point3& p) { return core2d::Vec3(p[0], p[1], p[2]); }

// Triangles per unit area with centroids within `radius` of `at`.
double element_density(const core2d::TriMesh& mesh, const core2d::Vec3& at, double radius) {
  std::size_t count = 0;
  for (core2d::FaceHandle f : mesh.faces()) {
    core2d::Vec3 c(0, 0, 0);
    for (core2d::VertexHandle v : mesh.fv_range(f)) c += mesh.point(v) / 3.0;
    if ((c - at).norm() < radius) ++count;
  }
  return static_cast<double>(count) / (M_PI * radius * radius);
}

}  // namespace

int run_cylinder_channel_demo(const Args& args) {
  const long steps = args.get_int("steps", 20);
  if (steps < 1 || steps > 1000) throw UsageError("demo cylinder-channel: --steps must be between 1 and 1000");
  const std::string out = args.get("out", "out/cylinder-channel");
  AdaptationParameters parameters;
  parameters.lambda = args.get_double("lambda", 1.0);
  parameters.mu = args.get_double("mu", 1.0);
  parameters.alpha = args.get_double("alpha", 1.0);
  if (!(parameters.alpha > 0)) throw UsageError("demo cylinder-channel: --alpha must be positive");

  // The demo's definition (demos/demos.h): the channel, the vortex pair, two passes per step.
  const demos::CylinderChannel demo(static_cast<int>(steps));
  core2d::TriMesh mesh = demo.initial_mesh();
  const int error_field = mesh.add_field(FieldInfo{"vorticity", 1, TransferRule::Recompute});
  OutputFiles outputs;
  outputs.folder(out, "--out");
  FrameWriter frames(outputs, out, "cylinder-channel");
  Report report;
  report.root()["demo"] = "cylinder-channel";
  report.root()["base_size"] = kBaseSize;
  report.set_initial(core2d::mesh_info(mesh));
  const core2d::Vec3 far_point(0.08, 0.34, 0.0);  // upstream, away from the body and the wake
  const double far_density = element_density(mesh, far_point, 0.05);
  report.root()["base_density"] = far_density;
  Json per_step = Json::array();
  if (!args.quiet()) std::printf("%5s %9s %8s %8s %10s %10s %10s\n", "step", "triangles", "min ang", "max ang", "near A/far", "near B/far", "left/far");
  for (int step = 0; step < steps; ++step) {
    const core2d::Vec3 a = to_vec3(demo.vortex(0, step)), b = to_vec3(demo.vortex(1, step));
    const auto t0 = std::chrono::steady_clock::now();
    const AdaptationCounts counts = demo.adaptation(mesh, step, parameters).run();
    const double seconds = seconds_since(t0);
    demo.record_vorticity(mesh, error_field, step);
    const MeshInfo info = core2d::mesh_info(mesh);
    if (!info.valid) throw InternalError("demo cylinder-channel: invalid mesh at step " + std::to_string(step) + ": " + info.problems.front());
    const double near_a = element_density(mesh, a, kCore), near_b = element_density(mesh, b, kCore);
    // Where the upper vortex was 8 steps ago (vacated once it has moved on), counted over the
    // base's radius: a core radius holds some 17 base triangles, too few to tell 1.4x from noise.
    const core2d::Vec3 left = to_vec3(demo.vortex(0, std::max(0, step - 8)));
    const double left_density = step >= 8 ? element_density(mesh, left, 0.05) : 0.0;
    frames.write_frame(mesh, static_cast<double>(step));
    core2d::SvgOptions svg;
    svg.width_px = 1400;
    char title[96];
    std::snprintf(title, sizeof title, "cylinder-channel, step %d: %zu triangles, min angle %.1f", step, info.elements, info.min_angle_deg);
    svg.title = title;
    char name[32];
    std::snprintf(name, sizeof name, "step_%02d.svg", step);
    core2d::write_svg(frames.path(name), mesh, svg);

    Json j = info.to_json();
    j["step"] = step;
    Json centres = Json::array();
    for (const core2d::Vec3& c : {a, b}) {
      Json cj = Json::object();
      cj["x"] = c[0];
      cj["y"] = c[1];
      cj["density"] = element_density(mesh, c, kCore);
      centres.push_back(cj);
    }
    j["vortices"] = centres;
    j["far_density"] = element_density(mesh, far_point, 0.05);
    if (step >= 8) j["vacated_density"] = left_density;
    Json c = Json::object();
    c["collapses"] = counts.collapses;
    c["swaps"] = counts.swaps;
    c["insertions"] = counts.insertions;
    c["boundary_splits"] = counts.boundary_splits;
    j["counts"] = c;
    Json st = Json::object();
    st["adapt"] = seconds;
    j["stage_seconds"] = st;
    per_step.push_back(j);
    if (!args.quiet())
      std::printf("%5d %9zu %8.2f %8.2f %10.2f %10.2f %10s\n", step, info.elements, info.min_angle_deg, info.max_angle_deg, near_a / far_density,
                  near_b / far_density, step >= 8 ? std::to_string(left_density / far_density).substr(0, 5).c_str() : "-");
  }
  frames.write_series();
  report.root()["steps"] = per_step;
  report.set_final(core2d::mesh_info(mesh));
  report.write(outputs, frames.path("report.json"));
  if (!args.quiet()) std::cout << "wrote " << frames.n_frames() << " frames, cylinder-channel.pvd, step_XX.svg and report.json to " << out << "\n";
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
