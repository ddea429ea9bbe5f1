// demo vortex-shedding: the paper's section 4 (figures 1-6) computed for real: laminar flow past the
// cylinder at Re = 100 (Schäfer-Turek 2D-2) with the mesh adapted to the computed vorticity every N
// time steps (physics/vortex_shedding.h). After the run it goes on to the next maximum of the lift
// and then half a period further, and draws the paper's figures at those two instants: the
// unadapted mesh (figure 1), the adapted mesh about the cylinder (2), the near wake's mesh and
// vorticity (3, 4) and the same half a period later (5, 6). Frames (the mesh with its vorticity and
// velocity), the .pvd, the figures and report.json (the force history, St, the vertex count over
// time and the adaptation's share of each step) go to --out.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/report.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/svg_figure.h"
#include "physics/vortex_shedding.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace evomesh::app {

namespace {

constexpr double kMaxInflow = 1.5;
// The figures' windows: about the cylinder (figures 1-2) and the near wake (3-6).
constexpr std::array<double, 4> kCylinderWindow{0.05, 0.05, 0.55, 0.36};
constexpr std::array<double, 4> kWakeWindow{0.1, 0.02, 1.3, 0.39};
// The vorticity's colour scale (1/s): the shed vortices' cores are some 10-40 at Re = 100, the
// boundary layer far more (clamped).
constexpr double kVorticityScale = 40.0;

// The solver's mesh with its vorticity and velocity as vertex fields (the frames' point data).
core2d::TriMesh flow_frame(const physics::NavierStokes& solver) {
  core2d::TriMesh mesh = solver.mesh();
  const std::vector<double> omega = solver.vertex_vorticity();
  const int w = mesh.add_field(FieldInfo{"vorticity", 1, TransferRule::Recompute});
  const int u = mesh.add_field(FieldInfo{"velocity", 3, TransferRule::Recompute});
  const int p = mesh.add_field(FieldInfo{"pressure", 1, TransferRule::Recompute});
  for (core2d::VertexHandle v : mesh.vertices()) {
    mesh.field(v, w)[0] = omega[at(v.idx())];
    const Point3& x = solver.state().vertex_velocity[at(v.idx())];
    for (int k = 0; k < 3; ++k) mesh.field(v, u)[k] = x[at(k)];
    mesh.field(v, p)[0] = solver.state().vertex_pressure[at(v.idx())];
  }
  return mesh;
}

// The mesh figure (no fill) and the vorticity figure (per face the mean of its vertices) in a window.
void write_figures(const FrameWriter& frames, const physics::NavierStokes& solver, const std::string& name, const std::string& what,
                   const std::array<double, 4>& window, bool vorticity) {
  const core2d::TriMesh& mesh = solver.mesh();
  core2d::SvgOptions svg;
  svg.width_px = 1200;
  svg.window = window;
  svg.colouring = core2d::SvgColouring::None;
  svg.boundary_width_px = 2.5;
  char title[200];
  std::snprintf(title, sizeof title, "%s, t = %.4f: %zu vertices, %zu triangles", what.c_str(), solver.state().time, mesh.n_live_vertices(),
                mesh.n_faces());
  svg.title = title;
  core2d::write_svg(frames.path(name + "_mesh.svg"), mesh, svg);
  if (!vorticity) return;
  const std::vector<double> omega = solver.vertex_vorticity();
  svg.colouring = core2d::SvgColouring::FaceField;
  svg.face_field.assign(mesh.n_faces(), 0.0);
  for (core2d::FaceHandle f : mesh.faces()) {
    double sum = 0;
    for (core2d::VertexHandle v : mesh.fv_range(f)) sum += omega[at(v.idx())] / 3.0;
    svg.face_field[at(f.idx())] = sum;
  }
  svg.field_min = -kVorticityScale;
  svg.field_max = kVorticityScale;
  svg.field_label = "vorticity (1/s)";
  svg.stroke_width_px = 0.0;
  std::snprintf(title, sizeof title, "vorticity, %s, t = %.4f", what.c_str(), solver.state().time);
  svg.title = title;
  core2d::write_svg(frames.path(name + "_vorticity.svg"), mesh, svg);
}

Json step_json(const physics::SheddingStep& s) {
  Json j = Json::object();
  j["step"] = s.step;
  j["t"] = s.time;
  j["dt"] = s.dt;
  j["c_D"] = s.measures.drag_coefficient;
  j["c_L"] = s.measures.lift_coefficient;
  j["delta_p"] = s.measures.pressure_difference;
  j["vertices"] = s.vertices;
  j["step_seconds"] = s.step_seconds;
  j["adapt_seconds"] = s.adapt_seconds;
  j["adaptation_share"] = s.adapt_seconds / std::max(1e-300, s.adapt_seconds + s.step_seconds);
  return j;
}

}  // namespace

int run_vortex_shedding_demo(const Args& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::string out = args.get("out", "out/vortex-shedding");
  physics::SheddingRunOptions run;
  const double size = args.get_double("size", 0.06);
  if (!(size >= 0.01 && size <= 0.2)) throw UsageError("demo vortex-shedding: --size must be between 0.01 and 0.2");
  run.flow.mesh = physics::shedding_mesh_family(size);
  run.flow.dt = args.get_double("dt", 0.0025);
  if (!(run.flow.dt >= 1e-4 && run.flow.dt <= 0.05)) throw UsageError("demo vortex-shedding: --dt must be between 1e-4 and 0.05");
  const long every = args.get_int("adapt-every", 10);
  if (every < 1 || every > 10000) throw UsageError("demo vortex-shedding: --adapt-every must be between 1 and 10000");
  run.flow.adapt_every = static_cast<int>(every);
  run.flow.adaptation.parameters.lambda = args.get_double("lambda", run.flow.adaptation.parameters.lambda);
  run.flow.adaptation.parameters.mu = args.get_double("mu", run.flow.adaptation.parameters.mu);
  run.flow.adaptation.parameters.alpha = args.get_double("alpha", run.flow.adaptation.parameters.alpha);
  if (!(run.flow.adaptation.parameters.alpha > 0)) throw UsageError("demo vortex-shedding: --alpha must be positive");
  const std::string estimator = args.get("estimator", "vorticity");
  if (estimator == "total-pressure") run.flow.adaptation.estimator = physics::FlowEstimator::TotalPressure;
  else if (estimator != "vorticity") throw UsageError("demo vortex-shedding: --estimator must be vorticity or total-pressure, not '" + estimator + "'");
  run.spinup_time = args.get_double("spinup", 5.0);
  run.end_time = args.get_double("time", run.spinup_time + 3.0);
  if (!(run.spinup_time >= 0.0 && run.end_time > run.spinup_time + 0.1 && run.end_time <= 100.0))
    throw UsageError("demo vortex-shedding: --spinup S and --time T need 0 <= S < T - 0.1 and T <= 100");
  const long frame_every = args.get_int("frame-every", 20);
  if (frame_every < 1) throw UsageError("demo vortex-shedding: --frame-every must be at least 1");

  OutputFiles outputs;
  outputs.folder(out, "--out");
  FrameWriter frames(outputs, out, "vortex-shedding");
  physics::VortexShedding driver(run.flow);
  write_figures(frames, driver.solver(), "fig1_unadapted", "the unadapted mesh (figure 1)", kCylinderWindow, false);
  frames.write_frame(flow_frame(driver.solver()), 0.0);
  Json history = Json::array();
  const bool progress = !args.quiet();
  if (progress) std::printf("%8s %9s %9s %9s %9s %8s %9s\n", "t", "vertices", "c_D", "c_L", "delta p", "step s", "adapt s");
  long k = 0;
  auto on_step = [&](const physics::VortexShedding& d, const physics::SheddingStep& s) {
    history.push_back(step_json(s));
    if (++k % frame_every == 0) frames.write_frame(flow_frame(d.solver()), s.time);
    if (progress && k % 50 == 0) {
      std::printf("%8.4f %9zu %9.4f %+9.4f %9.4f %8.3f %9.3f\n", s.time, s.vertices, s.measures.drag_coefficient, s.measures.lift_coefficient,
                  s.measures.pressure_difference, s.step_seconds, s.adapt_seconds);
      std::fflush(stdout);
    }
  };
  const physics::SheddingRunResult result = physics::run_shedding(driver, run, on_step);
  const physics::SheddingMeasures& m = result.measures;

  // The paper's instants: the next lift maximum (t), then half a period later (t + T/2).
  Json snapshots = Json::array();
  if (m.periodic) {
    double last = driver.history().back().measures.lift_coefficient;
    bool rising = false;
    for (int guard = 0; guard < 10000; ++guard) {
      const physics::SheddingStep& s = driver.step();
      on_step(driver, s);
      const double lift = s.measures.lift_coefficient;
      if (lift > last) rising = true;
      else if (rising && lift > 0.0) break;  // one step past the maximum
      last = lift;
    }
    write_figures(frames, driver.solver(), "fig2_adapted", "the mesh adapted to the vorticity (figure 2)", kCylinderWindow, false);
    write_figures(frames, driver.solver(), "fig3_wake_t", "near wake at a lift maximum (figures 3-4)", kWakeWindow, true);
    Json a = Json::object();
    a["t"] = driver.solver().state().time;
    a["figures"] = "fig2_adapted_mesh.svg, fig3_wake_t_mesh.svg, fig3_wake_t_vorticity.svg";
    a["vertices"] = driver.solver().mesh().n_live_vertices();
    snapshots.push_back(a);
    const double half = driver.solver().state().time + 0.5 * m.period;
    while (driver.solver().state().time < half - 0.5 * run.flow.dt) on_step(driver, driver.step());
    write_figures(frames, driver.solver(), "fig5_wake_t_half", "near wake half a period later (figures 5-6)", kWakeWindow, true);
    Json b = Json::object();
    b["t"] = driver.solver().state().time;
    b["figures"] = "fig5_wake_t_half_mesh.svg, fig5_wake_t_half_vorticity.svg";
    b["vertices"] = driver.solver().mesh().n_live_vertices();
    snapshots.push_back(b);
  }
  frames.write_frame(flow_frame(driver.solver()), driver.solver().state().time);
  frames.write_series();

  const MeshInfo info = core2d::mesh_info(driver.solver().mesh());
  if (!info.valid) throw InternalError("demo vortex-shedding: invalid mesh at the end: " + info.problems.front());
  Report report;
  report.root()["demo"] = "vortex-shedding";
  Json setup = Json::object();
  setup["case"] = "Schäfer-Turek 2D-2 (Re = 100)";
  setup["size"] = size;
  setup["dt"] = run.flow.dt;
  setup["spinup"] = run.spinup_time;
  setup["spinup_dt"] = run.spinup_dt;
  setup["end"] = run.end_time;
  setup["adapt_every"] = run.flow.adapt_every;
  setup["estimator"] = physics::to_string(run.flow.adaptation.estimator);
  setup["lambda"] = run.flow.adaptation.parameters.lambda;
  setup["mu"] = run.flow.adaptation.parameters.mu;
  setup["alpha"] = run.flow.adaptation.parameters.alpha;
  report.root()["setup"] = setup;
  Json measures = Json::object();
  measures["periodic"] = m.periodic;
  measures["St"] = m.strouhal;
  measures["period"] = m.period;
  measures["c_D_max"] = m.max_drag_coefficient;
  measures["c_L_max"] = m.max_lift_coefficient;
  measures["delta_p"] = m.pressure_difference;
  measures["vertices"] = result.mean_vertices;
  measures["measured_from"] = result.measure_from;
  report.root()["measures"] = measures;
  double step_seconds = 0, adapt_seconds = 0;
  for (const physics::SheddingStep& s : driver.history()) {
    step_seconds += s.step_seconds;
    adapt_seconds += s.adapt_seconds;
  }
  report.root()["adaptations"] = static_cast<int>(driver.adaptations().size());
  report.root()["step_seconds"] = step_seconds / std::max<std::size_t>(1, driver.history().size());
  report.root()["adapt_seconds"] = adapt_seconds / std::max<std::size_t>(1, driver.adaptations().size());
  report.root()["adaptation_share"] = adapt_seconds / std::max(1e-300, adapt_seconds + step_seconds);
  report.root()["snapshots"] = snapshots;
  report.root()["steps"] = history;
  report.set_final(info);
  report.root()["seconds"] = seconds_since(start);
  report.write(outputs, frames.path("report.json"));
  if (progress) {
    std::printf("St %.4f, c_D,max %.4f, c_L,max %.4f, delta p %.4f over the last periods; %.0f vertices on average; adaptation %.1f%% of the time\n",
                m.strouhal, m.max_drag_coefficient, m.max_lift_coefficient, m.pressure_difference, result.mean_vertices,
                100.0 * adapt_seconds / std::max(1e-300, adapt_seconds + step_seconds));
    std::cout << "wrote " << frames.n_frames() << " frames, vortex-shedding.pvd, fig*.svg and report.json to " << out << " ("
              << static_cast<int>(seconds_since(start)) << " s)\n";
  }
  outputs.commit();
  if (!m.periodic) {
    std::fprintf(stderr, "demo vortex-shedding: the flow did not reach periodic shedding by t = %g (give a longer --time)\n", run.end_time);
    return 3;
  }
  return 0;
}

}  // namespace evomesh::app
