// The dynamic demos (paper sections 5-8): disk-in-duct (figures 7-11: the disk moved one diameter to
// the right per cycle) and rotating-ellipse (an ellipse turned 15 degrees per cycle inside a box, or
// --angle D, back and forth with --back-and-forth K), and the run of the dynamic cycle that they, the
// 3D demo and the `move` command share (run_dynamic_cycles): one DynamicCycle per cycle, the mesh
// measured after each (apps/demo_output.h: CycleDrift) for endurance runs of many thousand cycles.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/pipeline_report.h"
#include "apps/progress.h"
#include "apps/mesh_file.h"
#include "apps/report.h"
#include "common/error.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "core2d/svg_figure.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_info.h"
#include "demos/demos.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <iostream>
#include <map>

#include <unistd.h>

namespace evomesh::app {

namespace {

// --frames stage: a frame after every stage; --verbose: each stage's seconds and element count.
template <class Mesh>
class StageListener : public CycleListener<Mesh> {
public:
  /// `frames` may be null: no stage frames.
  explicit StageListener(FrameWriter* frames) : frames_(frames) {}
  void on_stage_end(int, CycleStage stage, const Mesh& mesh) override {
    if (verbose) {  // over the progress line when it is a terminal
      const auto now = std::chrono::steady_clock::now();
      std::fprintf(stderr, "%s  cycle %ld %-9s %8.3f s  %zu %s\n", isatty(2) == 1 ? "\r\033[K" : "", cycle, to_string(stage),
                   std::chrono::duration<double>(now - last_).count(), mesh.n_elements(), Mesh::dim == 3 ? "tetrahedra" : "triangles");
      last_ = now;
    }
    if (frames_) frames_->write_frame(mesh, static_cast<double>(cycle - 1) + (static_cast<double>(stage) + 1.0) / kCycleStages);
  }

  long cycle = 1;        // the run's cycle now (1-based)
  bool verbose = false;  // --verbose

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  FrameWriter* frames_;
};

const char* to_string(FrameMode mode) { return mode == FrameMode::None ? "none" : mode == FrameMode::Cycle ? "cycle" : "stage"; }

void write_cycle_svg(const FrameWriter& frames, const core2d::TriMesh& mesh, const std::string& name, long cycle, const MeshInfo& info) {
  core2d::SvgOptions svg;
  svg.width_px = 1400;
  char title[160];
  std::snprintf(title, sizeof title, "%s after cycle %ld: %zu triangles, angles %.1f to %.1f degrees", name.c_str(), cycle, info.elements,
                info.min_angle_deg, info.max_angle_deg);
  svg.title = title;
  char file[32];
  std::snprintf(file, sizeof file, "cycle_%02ld.svg", cycle);
  core2d::write_svg(frames.path(file), mesh, svg);
}
void write_cycle_svg(const FrameWriter&, const core3d::TetMesh&, const std::string&, long, const MeshInfo&) {}

template <class Mesh>
void run_dynamic(Mesh& mesh, const BoundaryMotion& motion, long cycles, const DynamicCycleOptions<Mesh>& options, const DynamicRun& run,
                 const Args& args, OutputFiles& outputs) {
  constexpr bool planar = Mesh::dim == 2;
  const FrameMode mode = frame_mode(args, cycles);
  const long every = report_every(args), reverse_every = back_and_forth(args);
  const bool full_records = cycles <= kFullCycleRecordsUpTo;
  std::unique_ptr<FrameWriter> frames = run.out.empty() || mode == FrameMode::None ? nullptr : std::make_unique<FrameWriter>(outputs, run.out, run.name);
  std::string report_path = run.report_path;
  if (report_path.empty() && !run.out.empty()) report_path = frames ? frames->path("report.json") : outputs.stage_folder(run.out) + "/report.json";
  if (frames) frames->write_frame(mesh, 0.0);
  StageListener<Mesh> listener(mode == FrameMode::Stage ? frames.get() : nullptr);
  listener.verbose = args.verbose() && !args.quiet();

  Report report;
  report.root()["demo"] = run.name;
  report.root()["scheme"] = to_string(options.motion.scheme);
  if (planar) {
    Json motion_options = Json::object();
    motion_options["jacobi_eps"] = options.motion.jacobi.relaxation;
    motion_options["jacobi_max_sweeps"] = options.motion.jacobi.max_sweeps;
    motion_options["jacobi_solver"] = to_string(options.motion.jacobi.solver);
    motion_options["jacobi_tolerance"] = options.motion.jacobi.tolerance;
    motion_options["sigma_min_limit"] = options.motion.sigma_min_limit;
    motion_options["max_halvings"] = options.motion.max_halvings;
    report.root()["motion"] = motion_options;
  }
  for (const auto& [key, value] : run.extra.members()) report.root()[key] = value;
  report.root()["frames"] = to_string(mode);
  report.root()["back_and_forth"] = reverse_every;
  report.root()["report_every"] = every;
  const MeshInfo initial = mesh_info_of(mesh);
  report.set_initial(initial);

  const BoundaryMotion backward = reversed(motion);
  DriftSummary summary(Mesh::dim, run.probe.exact_measure, cycles);
  summary.set_initial(measure_drift(mesh, initial, run.probe, 0));
  // The reported cycles' figures, allocated and touched before the run: the resident set measured
  // after each cycle is the run's, not the report's growing (10,000 cycles: 1.4 MB).
  std::vector<CycleDrift> rows(static_cast<std::size_t>(cycles / every + 3));
  std::size_t n_rows = 0;
  Json per_cycle = Json::array();  // up to kFullCycleRecordsUpTo cycles: the whole INFO of each
  double share_sum = 0;
  long completed = 0;
  bool failed = false;
  {
    Progress progress(args, run.name);  // the rows print after the run: a long one shows its progress
    DynamicCycleOptions<Mesh> cycle_options = options;
    for (long c = 1; c <= cycles && !failed; ++c) {
      // One cycle at a time: from the second on, the mesh's rho is the carried reference
      // (rho_continues), so a run of N one-cycle drivers is the N-cycle driver.
      cycle_options.rho_continues = options.rho_continues || c > 1;
      listener.cycle = c;
      DynamicCycle<Mesh> cycle(mesh, cycle_direction(c, reverse_every) > 0 ? motion : backward, 1, cycle_options, progress.observer(), &listener);
      cycle.run();
      cycle_options.input_reference = cycle.input_reference();  // Input: the first cycle's reference
      failed = cycle.failed();
      CycleRecord record = cycle.records().empty() ? CycleRecord{} : cycle.records().back();
      record.cycle = static_cast<int>(c);
      const MeshInfo info = mesh_info_of(mesh);
      if (!info.valid) throw InternalError(run.name + ": invalid mesh after cycle " + std::to_string(c) + ": " + info.problems.front());
      CycleDrift drift = measure_drift(mesh, info, run.probe, c);
      drift.sigma_min = record.sigma_min;
      drift.substeps = record.substeps;
      drift.collapses = record.collapses;
      drift.insertions = record.insertions;
      drift.boundary_splits = record.boundary_splits;
      drift.move_failed = record.move_failed;
      drift.adaptation_share = record.adaptation_share();
      if (!failed) {
        share_sum += record.adaptation_share();
        ++completed;
        summary.add(drift);
      }
      if (reported_cycle(c, every, cycles) || failed) {
        rows[n_rows++] = drift;
        if (full_records) {
          Json entry = cycle_record_json(record, info);
          add_drift_json(entry, drift);
          per_cycle.push_back(entry);
        }
      }
      if (frames && !failed) {
        if (mode == FrameMode::Cycle) frames->write_frame(mesh, static_cast<double>(c));
        write_cycle_svg(*frames, mesh, run.name, c, info);
      }
    }
  }
  rows.resize(n_rows);
  if (!args.quiet()) {
    std::printf("%5s %9s %8s %8s %9s %9s %10s %9s %9s %9s\n", "cycle", planar ? "triangles" : "tetrahedra", planar ? "min ang" : "min dih",
                planar ? "max ang" : "max dih", "sigma_min", "substeps", "collapses", "inserts", "bsplits", "adapt %");
    for (const CycleDrift& d : rows)
      std::printf("%5ld %9zu %8.2f %8.2f %9.3f %9zu %10zu %9zu %9zu %8.1f%%%s\n", d.cycle, d.elements, d.min_angle_deg, d.max_angle_deg, d.sigma_min,
                  d.substeps, d.collapses, d.insertions, d.boundary_splits, 100.0 * d.adaptation_share, d.move_failed ? "  MOVE FAILED" : "");
  }
  if (!full_records)
    for (const CycleDrift& d : rows) per_cycle.push_back(cycle_drift_json(d, Mesh::dim));
  if (frames) frames->write_series();
  report.root()["cycles"] = per_cycle;
  report.root()["drift"] = summary.to_json();
  report.root()["adaptation_share"] = completed > 0 ? share_sum / static_cast<double>(completed) : 0.0;
  report.root()["ok"] = !failed;
  if (failed) report.root()["why"] = "the movement stage exhausted its halvings (sigma_min < limit or inversion): the mesh is the last valid state";
  report.set_final(mesh_info_of(mesh));
  if constexpr (!planar)
    for (const auto& [tag, shape] : mesh.surfaces())
      if (shape.kind == core3d::SurfaceKind::Sphere) report.root()["sphere_center_x"] = shape.point[0];
  report.write(outputs, report_path);
  if (!args.quiet() && frames)
    std::cout << "wrote " << frames->n_frames() << " frames, " << run.name << (planar ? ".pvd, cycle_XX.svg and " : ".pvd and ") << "report.json to " << run.out << "\n";
  if (failed) throw Incomplete("the movement stage failed in cycle " + std::to_string(rows.empty() ? 0 : rows.back().cycle) + " (sigma_min below its limit or an inversion after every halving); nothing was written");
}

// The dynamic demo's --out, --report and --frames: the frames folder declared (none with --frames
// none unless --out names it), the report declared.
DynamicRun demo_run(const Args& args, const std::string& name, long cycles, OutputFiles& outputs) {
  DynamicRun run;
  run.name = name;
  if (frame_mode(args, cycles) != FrameMode::None || args.has("out")) {
    run.out = args.get("out", "out/" + name);
    outputs.folder(run.out, "--out");
  }
  run.report_path = args.get("report");
  outputs.output(run.report_path, "--report");
  return run;
}

long demo_cycles(const Args& args, const std::string& name, long fallback, long lowest) {
  const long cycles = args.get_int("cycles", fallback);
  if (cycles < lowest || cycles > kMaxCycles)
    throw UsageError("demo " + name + ": --cycles must be between " + std::to_string(lowest) + " and " + std::to_string(kMaxCycles));
  return cycles;
}

}  // namespace

double ellipse_distance(double a, double b, double x, double y) {
  // The closest point (x0, y0) = (a^2 x / (t + a^2), b^2 y / (t + b^2)) for the root t of
  // (a x / (t + a^2))^2 + (b y / (t + b^2))^2 = 1 (D. Eberly, "Distance from a point to an ellipse"),
  // found by bisection in the first quadrant.
  x = std::fabs(x);
  y = std::fabs(y);
  if (y > 0) {
    if (x > 0) {
      const double z0 = x / a, z1 = y / b, g = z0 * z0 + z1 * z1 - 1.0, r0 = (a / b) * (a / b);
      if (g == 0) return 0.0;
      const double n0 = r0 * z0;
      double s0 = z1 - 1.0, s1 = g < 0 ? 0.0 : std::hypot(n0, z1) - 1.0, s = 0;
      for (int i = 0; i < 200; ++i) {
        s = 0.5 * (s0 + s1);
        if (s == s0 || s == s1) break;
        const double q0 = n0 / (s + r0), q1 = z1 / (s + 1.0), f = q0 * q0 + q1 * q1 - 1.0;
        if (f > 0) s0 = s;
        else if (f < 0) s1 = s;
        else break;
      }
      const double x0 = r0 * x / (s + r0), y0 = y / (s + 1.0);
      return std::hypot(x - x0, y - y0);
    }
    return std::fabs(y - b);
  }
  if (x < (a * a - b * b) / a) {
    const double xde = a * x / (a * a - b * b), x0 = a * xde, y0 = b * std::sqrt(std::max(0.0, 1.0 - xde * xde));
    return std::hypot(x0 - x, y0);
  }
  return std::fabs(x - a);
}

void run_dynamic_cycles(core2d::TriMesh& mesh, const BoundaryMotion& motion, long cycles, const DynamicCycleOptions<core2d::TriMesh>& options,
                        const DynamicRun& run, const Args& args, OutputFiles& outputs) {
  run_dynamic(mesh, motion, cycles, options, run, args, outputs);
}

void run_dynamic_cycles(core3d::TetMesh& mesh, const BoundaryMotion& motion, long cycles, const DynamicCycleOptions<core3d::TetMesh>& options,
                        const DynamicRun& run, const Args& args, OutputFiles& outputs) {
  run_dynamic(mesh, motion, cycles, options, run, args, outputs);
}

void run_cycles(core2d::TriMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core2d::TriMesh>& options,
                const std::string& name, const std::string& out, std::string report_path, const Args& args, OutputFiles& outputs) {
  DynamicRun run;
  run.name = name;
  run.out = out;
  run.report_path = std::move(report_path);
  run_dynamic(mesh, motion, cycles, options, run, args, outputs);
}

void run_cycles_3d(core3d::TetMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core3d::TetMesh>& options,
                   const std::string& name, const std::string& out, std::string report_path, const Args& args, Json extra, OutputFiles& outputs) {
  DynamicRun run;
  run.name = name;
  run.out = out;
  run.report_path = std::move(report_path);
  run.extra = std::move(extra);
  run_dynamic(mesh, motion, cycles, options, run, args, outputs);
}

DynamicCycleOptions<core2d::TriMesh> cycle_options(const Args& args, DynamicCycleOptions<core2d::TriMesh> options) {
  options.motion.scheme = motion_scheme(args);
  options.motion.jacobi.solver = jacobi_solver(args);
  options.enrichment.method = placement_method(args);
  options.settle_rounds = settle_rounds(args);
  return options;
}

int run_disk_in_duct_demo(const Args& args) {
  const long cycles = demo_cycles(args, "disk-in-duct", 7, 0);
  if (args.has("angle")) throw UsageError("demo disk-in-duct: --angle is rotating-ellipse's");
  demos::DynamicDemo<core2d::TriMesh> demo = demos::disk_in_duct();  // paper figures 7-11 (demos/demos.h)
  OutputFiles outputs;
  DynamicRun run = demo_run(args, "disk-in-duct", cycles, outputs);
  // The disk's exact shape: the circle of radius 0.25 about (1, 1), moved 0.5 along x per net cycle.
  const long reverse_every = back_and_forth(args);
  run.probe.tag = 4;
  run.probe.exact_measure = M_PI * 0.25 * 0.25;
  run.probe.distance = [reverse_every](const Point3& p, long cycle) {
    return std::fabs(std::hypot(p[0] - 1.0 - 0.5 * static_cast<double>(net_cycles(cycle, reverse_every)), p[1] - 1.0) - 0.25);
  };
  run_dynamic_cycles(demo.mesh, demo.motion, cycles, cycle_options(args, demo.options), run, args, outputs);
  outputs.commit();
  return 0;
}

int run_rotating_ellipse_demo(const Args& args) {
  const long cycles = demo_cycles(args, "rotating-ellipse", 6, 1);
  const double degrees = args.get_double("angle", 15.0);
  if (!(std::fabs(degrees) <= 360.0) || degrees == 0.0) throw UsageError("demo rotating-ellipse: --angle must be between -360 and 360 degrees, not 0");
  demos::DynamicDemo<core2d::TriMesh> demo = demos::rotating_ellipse(static_cast<int>(cycles), degrees);  // demos/demos.h
  OutputFiles outputs;
  DynamicRun run = demo_run(args, "rotating-ellipse", cycles, outputs);
  // The ellipse's exact shape: semi-axes 0.6 and 0.2 about the origin, turned D degrees per net cycle.
  const long reverse_every = back_and_forth(args);
  const double radians = degrees * M_PI / 180.0;
  run.probe.tag = 4;
  run.probe.exact_measure = M_PI * 0.6 * 0.2;
  run.probe.distance = [reverse_every, radians](const Point3& p, long cycle) {
    const double theta = radians * static_cast<double>(net_cycles(cycle, reverse_every)), c = std::cos(theta), s = std::sin(theta);
    return ellipse_distance(0.6, 0.2, c * p[0] + s * p[1], -s * p[0] + c * p[1]);
  };
  run.extra["angle_per_cycle_deg"] = degrees;
  run_dynamic_cycles(demo.mesh, demo.motion, cycles, cycle_options(args, demo.options), run, args, outputs);
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
