// The 3D dynamic demo (paper sections 5-8 in three dimensions): the sphere of `sphere-in-box` moved
// --shift D along x per cycle (default 0.5, one diameter), 5 cycles by default (from x = 0.75 to 3.25
// in the box of length 4: at most 2.5 / D cycles one way), or back and forth (--back-and-forth K, K D
// <= 2.5) for as many cycles as asked, with the six
// stages of core3d/dynamic_cycle.h run by run_dynamic_cycles (apps/demo_dynamic.cpp) and the report
// schema of the 2D demos (dihedral angles instead of triangle angles).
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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <unistd.h>

namespace evomesh::app {

int run_sphere_in_box_demo(const Args& args) {
  const long reverse_every = back_and_forth(args);
  const double shift = args.get_double("shift", 0.5);
  if (!(shift > 0.0) || !(shift <= 2.5)) throw UsageError("demo sphere-in-box: --shift must be above 0 and at most 2.5 (the sphere's travel, x = 0.75 to 3.25)");
  // One way the sphere reaches x = 3.25 after 2.5 / D cycles; back and forth every K <= 2.5 / D cycles it stays in the box.
  const long leg = static_cast<long>(std::floor(2.5 / shift + 1e-9));
  const std::string legs = std::to_string(leg);
  const long cycles = args.get_int("cycles", std::min(5L, leg));
  if (reverse_every == 0 && (cycles < 0 || cycles > leg))
    throw UsageError("demo sphere-in-box: --cycles must be between 0 and " + legs + " (the sphere reaches x = 3.25), or up to " + std::to_string(kMaxCycles) +
                     " with --back-and-forth K (K at most " + legs + ")");
  if (reverse_every > leg) throw UsageError("demo sphere-in-box: --back-and-forth must be at most " + legs + " (the sphere reaches x = 3.25)");
  if (cycles < 0 || cycles > kMaxCycles) throw UsageError("demo sphere-in-box: --cycles must be between 0 and " + std::to_string(kMaxCycles));
  if (args.has("angle")) throw UsageError("demo sphere-in-box: --angle is rotating-ellipse's");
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
  demo.options.motion.jacobi.solver = jacobi_solver(args);
  demo.motion.set(4, TagMotion::translation_by(shift, 0.0, 0.0));
  OutputFiles outputs;
  DynamicRun run;
  run.name = "sphere-in-box";
  if (frame_mode(args, cycles) != FrameMode::None || args.has("out")) {
    run.out = args.get("out", "out/sphere-in-box");
    outputs.folder(run.out, "--out");
  }
  run.report_path = args.get("report");
  outputs.output(run.report_path, "--report");
  run.extra["size"] = h;
  run.extra["sphere_size"] = 0.4 * h;
  run.extra["sphere_shift_per_cycle"] = shift;
  // The sphere's exact shape: radius 0.25 about (0.75, 0.5, 0.5), moved `shift` along x per net cycle.
  run.probe.tag = 4;
  run.probe.exact_measure = 4.0 / 3.0 * M_PI * 0.25 * 0.25 * 0.25;
  run.probe.distance = [reverse_every, shift](const Point3& p, long cycle) {
    const double x = 0.75 + shift * static_cast<double>(net_cycles(cycle, reverse_every));
    return std::fabs(norm(sub(p, {x, 0.5, 0.5})) - 0.25);
  };
  run_dynamic_cycles(demo.mesh, demo.motion, cycles, demo.options, run, args, outputs);
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
