// The 3D dynamic demo (paper sections 5-8 in three dimensions): the sphere of `sphere-in-box` moved
// one diameter (0.5) along x per cycle, 5 cycles by default (from x = 0.75 to 3.25 in the box of
// length 4), with the six stages of core3d/dynamic_cycle.h and the report schema of the 2D demos
// (dihedral angles instead of triangle angles).
#include "apps/commands.h"
#include "demos/demos.h"
#include "apps/demo_output.h"
#include "apps/progress.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "core3d/mesh_traits.h"
#include "common/error.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_info.h"
#include "core3d/tet_mesher.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <unistd.h>

namespace evomesh::app {

namespace {

// Frames after every stage; the INFO after every cycle (and the check that it is valid).
class FrameListener3 : public CycleListener<core3d::TetMesh> {
public:
  FrameListener3(FrameWriter* frames, std::string name) : frames_(frames), name_(std::move(name)) {}
  void on_stage_end(int cycle, CycleStage stage, const core3d::TetMesh& mesh) override {
    if (verbose) {  // each stage's figures on stderr (over the progress line when it is a terminal)
      const auto now = std::chrono::steady_clock::now();
      std::fprintf(stderr, "%s  cycle %d %-9s %8.3f s  %zu tetrahedra\n", isatty(2) == 1 ? "\r\033[K" : "", cycle, to_string(stage),
                   std::chrono::duration<double>(now - last_).count(), mesh.n_elements());
      last_ = now;
    }
    if (frames_) frames_->write_frame(mesh, cycle - 1 + (static_cast<double>(stage) + 1.0) / kCycleStages);
    if (stage != CycleStage::Enrich) return;
    const MeshInfo info = core3d::mesh_info(mesh);
    if (!info.valid) throw InternalError(name_ + ": invalid mesh after cycle " + std::to_string(cycle) + ": " + info.problems.front());
    infos_[cycle] = info;  // a further round of the same cycle overwrites
  }
  /// The INFO after each cycle's last round, by cycle (1-based).
  const std::map<int, MeshInfo>& infos() const { return infos_; }

  bool verbose = false;  // --verbose: each stage's seconds and element count on stderr

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  FrameWriter* frames_;
  std::string name_;
  std::map<int, MeshInfo> infos_;
};

}  // namespace

void run_cycles_3d(core3d::TetMesh& mesh, const BoundaryMotion& motion, int cycles, const DynamicCycleOptions<core3d::TetMesh>& options,
                   const std::string& name, const std::string& out, std::string report_path, const Args& args, Json extra, OutputFiles& outputs) {
  std::unique_ptr<FrameWriter> frames = out.empty() ? nullptr : std::make_unique<FrameWriter>(outputs, out, name);
  if (frames) {
    frames->write_frame(mesh, 0.0);
    if (report_path.empty()) report_path = frames->path("report.json");
  }
  FrameListener3 listener(frames.get(), name);
  listener.verbose = args.verbose() && !args.quiet();
  Report report;
  report.root()["demo"] = name;
  report.root()["scheme"] = to_string(options.motion.scheme);
  for (const auto& [key, value] : extra.members()) report.root()[key] = value;
  report.set_initial(core3d::mesh_info(mesh));
  Progress progress(args, name);  // the rows print after the run: a long one shows its progress
  DynamicCycle<core3d::TetMesh> cycle(mesh, motion, cycles, options, progress.observer(), &listener);
  if (!args.quiet())
    std::printf("%5s %10s %8s %8s %9s %9s %10s %9s %9s %9s\n", "cycle", "tetrahedra", "min dih", "max dih", "sigma_min", "substeps", "collapses",
                "inserts", "bsplits", "adapt %");
  cycle.run();
  progress.finish();
  Json per_cycle = Json::array();
  double share_sum = 0;
  std::size_t completed = 0;
  for (std::size_t k = 0; k < cycle.records().size(); ++k) {
    const CycleRecord& r = cycle.records()[k];
    if (!r.move_failed) {
      share_sum += r.adaptation_share();
      ++completed;
    }
    const auto found = listener.infos().find(r.cycle);
    const MeshInfo info = found != listener.infos().end() ? found->second : core3d::mesh_info(mesh);
    per_cycle.push_back(cycle_record_json(r, info));
    if (!args.quiet())
      std::printf("%5d %10zu %8.2f %8.2f %9.3f %9zu %10zu %9zu %9zu %8.1f%%%s\n", r.cycle, info.elements, info.min_dihedral_deg, info.max_dihedral_deg,
                  r.sigma_min, r.substeps, r.collapses, r.insertions, r.boundary_splits, 100.0 * r.adaptation_share(), r.move_failed ? "  MOVE FAILED" : "");
  }
  if (frames) frames->write_series();
  report.root()["cycles"] = per_cycle;
  report.root()["adaptation_share"] = completed > 0 ? share_sum / static_cast<double>(completed) : 0.0;
  report.root()["ok"] = !cycle.failed();
  if (cycle.failed()) report.root()["why"] = "the movement stage exhausted its halvings (sigma_min < limit or inversion): the mesh is the last valid state";
  report.set_final(core3d::mesh_info(mesh));
  for (const auto& [tag, shape] : mesh.surfaces())
    if (shape.kind == core3d::SurfaceKind::Sphere) report.root()["sphere_center_x"] = shape.point[0];
  report.write(outputs, report_path);
  if (!args.quiet() && frames) std::cout << "wrote " << frames->n_frames() << " frames, " << name << ".pvd and report.json to " << out << "\n";
  if (cycle.failed()) throw Incomplete("the movement stage failed in cycle " + std::to_string(cycle.records().size()) + " (sigma_min below its limit or an inversion after every halving); nothing was written");
}

int run_sphere_in_box_demo(const Args& args) {
  const long cycles = args.get_int("cycles", 5);
  if (cycles < 0 || cycles > 5) throw UsageError("demo sphere-in-box: --cycles must be between 0 and 5 (the sphere reaches x = 3.25)");
  const double h = args.get_double("size", 0.2);
  if (!(h > 0)) throw UsageError("demo sphere-in-box: --size must be positive");
  require_usable_size(h, "--size");
  // The size guard before the mesh is built: the box [0,4] x [0,1]^2 at H (the sphere's finer 0.4 H
  // covers a small part of it), the constant of estimated_elements (common/length_density.h).
  try {
    require_estimate_within(core3d::kElementsPerDensityUnit3 * 4.0 / (h * h * h), max_elements(args, 3), 3);
  } catch (const RequestError& e) {
    throw_size_refusal(e);
  }
  if (args.get("method", "cpi") != "cpi") throw UsageError("demo sphere-in-box: --method voronoi is planar only");
  demos::DynamicDemo<core3d::TetMesh> demo = demos::sphere_in_box(h);  // demos/demos.h
  demo.options.motion.scheme = motion_scheme(args);
  Json extra = Json::object();
  extra["size"] = h;
  extra["sphere_size"] = 0.4 * h;
  extra["sphere_shift_per_cycle"] = 0.5;
  OutputFiles outputs;
  const std::string out = args.get("out", "out/sphere-in-box");
  outputs.folder(out, "--out");
  run_cycles_3d(demo.mesh, demo.motion, static_cast<int>(cycles), demo.options, "sphere-in-box", out, "", args, extra, outputs);
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
