// The dynamic demos (paper sections 5-8): disk-in-duct (figures 7-11: the disk moved one diameter to
// the right per cycle) and rotating-ellipse (an ellipse turned 90 degrees in steps inside a box),
// and the `move` command, which runs the same cycle on a user's mesh.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/progress.h"
#include "apps/mesh_file.h"
#include "apps/report.h"
#include "common/error.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "core2d/svg_figure.h"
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

// Frames after every stage, and an SVG per cycle.
class FrameListener : public CycleListener<core2d::TriMesh> {
public:
  /// `frames` may be null: then only the per-cycle INFO is kept.
  FrameListener(FrameWriter* frames, std::string name) : frames_(frames), name_(std::move(name)) {}
  void on_stage_end(int cycle, CycleStage stage, const core2d::TriMesh& mesh) override {
    if (verbose) {  // each stage's figures on stderr (over the progress line when it is a terminal)
      const auto now = std::chrono::steady_clock::now();
      std::fprintf(stderr, "%s  cycle %d %-9s %8.3f s  %zu triangles\n", isatty(2) == 1 ? "\r\033[K" : "", cycle, to_string(stage),
                   std::chrono::duration<double>(now - last_).count(), mesh.n_elements());
      last_ = now;
    }
    if (frames_) frames_->write_frame(mesh, cycle - 1 + (static_cast<double>(stage) + 1.0) / kCycleStages);
    if (stage != CycleStage::Enrich) return;
    const MeshInfo info = core2d::mesh_info(mesh);
    if (!info.valid) throw InternalError(name_ + ": invalid mesh after cycle " + std::to_string(cycle) + ": " + info.problems.front());
    infos_[cycle] = info;  // a further round of the same cycle overwrites
    if (!frames_) return;
    core2d::SvgOptions svg;
    svg.width_px = 1400;
    char title[128];
    std::snprintf(title, sizeof title, "%s after cycle %d: %zu triangles, angles %.1f to %.1f degrees", name_.c_str(), cycle, info.elements,
                  info.min_angle_deg, info.max_angle_deg);
    svg.title = title;
    char file[32];
    std::snprintf(file, sizeof file, "cycle_%02d.svg", cycle);
    core2d::write_svg(frames_->path(file), mesh, svg);
  }

  /// The mesh's INFO after each completed cycle (its last round), by cycle (1-based).
  const std::map<int, MeshInfo>& infos() const { return infos_; }

  bool verbose = false;  // --verbose: each stage's seconds and element count on stderr

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  FrameWriter* frames_;
  std::string name_;
  std::map<int, MeshInfo> infos_;
};

}  // namespace

// Runs the cycle and prints one row per cycle; with `out`, writes frames, the .pvd and the SVGs
// there; writes the report to `report_path` (default OUT/report.json when out is given).
void run_cycles(core2d::TriMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core2d::TriMesh>& options,
                const std::string& name, const std::string& out, std::string report_path, const Args& args, OutputFiles& outputs) {
  std::unique_ptr<FrameWriter> frames = out.empty() ? nullptr : std::make_unique<FrameWriter>(outputs, out, name);
  if (frames) {
    frames->write_frame(mesh, 0.0);
    if (report_path.empty()) report_path = frames->path("report.json");
  }
  FrameListener listener(frames.get(), name);
  listener.verbose = args.verbose() && !args.quiet();
  Report report;
  report.root()["demo"] = name;
  report.root()["scheme"] = to_string(options.motion.scheme);
  Json motion_options = Json::object();
  motion_options["jacobi_eps"] = options.motion.jacobi.relaxation;
  motion_options["jacobi_max_sweeps"] = options.motion.jacobi.max_sweeps;
  motion_options["jacobi_tolerance"] = options.motion.jacobi.tolerance;
  motion_options["sigma_min_limit"] = options.motion.sigma_min_limit;
  motion_options["max_halvings"] = options.motion.max_halvings;
  report.root()["motion"] = motion_options;
  report.set_initial(core2d::mesh_info(mesh));
  Progress progress(args, name);  // the rows print after the run: a long one shows its progress
  DynamicCycle<core2d::TriMesh> cycle(mesh, motion, cycles, options, progress.observer(), &listener);
  if (!args.quiet())
    std::printf("%5s %9s %8s %8s %9s %9s %10s %9s %9s %9s\n", "cycle", "triangles", "min ang", "max ang", "sigma_min", "substeps", "collapses",
                "inserts", "bsplits", "adapt %");
  Json per_cycle = Json::array();
  cycle.run();
  progress.finish();
  double share_sum = 0;
  std::size_t completed = 0;
  for (const CycleRecord& r : cycle.records())
    if (!r.move_failed) {
      share_sum += r.adaptation_share();
      ++completed;
    }
  for (std::size_t k = 0; k < cycle.records().size(); ++k) {
    const CycleRecord& r = cycle.records()[k];
    const auto found = listener.infos().find(r.cycle);
    const MeshInfo info = found != listener.infos().end() ? found->second : core2d::mesh_info(mesh);
    per_cycle.push_back(cycle_record_json(r, info));
    if (!args.quiet())
      std::printf("%5d %9zu %8.2f %8.2f %9.3f %9zu %10zu %9zu %9zu %8.1f%%%s\n", r.cycle, info.elements, info.min_angle_deg, info.max_angle_deg,
                  r.sigma_min, r.substeps, r.collapses, r.insertions, r.boundary_splits, 100.0 * r.adaptation_share(), r.move_failed ? "  MOVE FAILED" : "");
  }
  if (frames) frames->write_series();
  report.root()["cycles"] = per_cycle;
  report.root()["adaptation_share"] = completed > 0 ? share_sum / static_cast<double>(completed) : 0.0;
  report.root()["ok"] = !cycle.failed();
  if (cycle.failed()) report.root()["why"] = "the movement stage exhausted its halvings (sigma_min < limit or inversion): the mesh is the last valid state";
  report.set_final(core2d::mesh_info(mesh));
  report.write(outputs, report_path);
  if (!args.quiet() && frames)
    std::cout << "wrote " << frames->n_frames() << " frames, " << name << ".pvd, cycle_XX.svg and report.json to " << out << "\n";
  if (cycle.failed()) throw Incomplete("the movement stage failed in cycle " + std::to_string(cycle.records().size()) + " (sigma_min below its limit or an inversion after every halving); nothing was written");
}

DynamicCycleOptions<core2d::TriMesh> cycle_options(const Args& args, DynamicCycleOptions<core2d::TriMesh> options) {
  options.motion.scheme = motion_scheme(args);
  options.enrichment.method = placement_method(args);
  options.settle_rounds = settle_rounds(args);
  return options;
}

int run_disk_in_duct_demo(const Args& args) {
  const long cycles = args.get_int("cycles", 7);
  if (cycles < 0 || cycles > 100) throw UsageError("demo disk-in-duct: --cycles must be between 0 and 100");
  demos::DynamicDemo<core2d::TriMesh> demo = demos::disk_in_duct();  // paper figures 7-11 (demos/demos.h)
  OutputFiles outputs;
  const std::string out = args.get("out", "out/disk-in-duct");
  outputs.folder(out, "--out");
  run_cycles(demo.mesh, demo.motion, static_cast<int>(cycles), cycle_options(args, demo.options), "disk-in-duct", out, "", args, outputs);
  outputs.commit();
  return 0;
}

int run_rotating_ellipse_demo(const Args& args) {
  const long cycles = args.get_int("cycles", 6);
  if (cycles < 1 || cycles > 100) throw UsageError("demo rotating-ellipse: --cycles must be between 1 and 100");
  demos::DynamicDemo<core2d::TriMesh> demo = demos::rotating_ellipse(static_cast<int>(cycles));  // demos/demos.h
  OutputFiles outputs;
  const std::string out = args.get("out", "out/rotating-ellipse");
  outputs.folder(out, "--out");
  run_cycles(demo.mesh, demo.motion, static_cast<int>(cycles), cycle_options(args, demo.options), "rotating-ellipse", out, "", args, outputs);
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
