// move: mesh movement on a user's mesh (paper sections 5-8): a tagged boundary is moved rigidly or
// by a displacement field, the motion split over K cycles, each a dynamic cycle
// (common/dynamic_cycle.h) in either dimension: move, coarsen, swap, boundary, rho, enrich, with
// further rounds when a move stops short. rho is the input's own grading by default, carried with
// the vertices: the file's rho when it has one, else from its edges (apps/size_options.h).
// Exit 3 (no output mesh) when a movement stage exhausts its halvings before its motion is done.
#include "apps/commands.h"
#include "apps/demo_output.h"
#include "apps/distributed_run.h"
#include "apps/mesh_file.h"
#include "apps/pipeline_report.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "common/error.h"
#include "common/field_set.h"
#include "io/vtu.h"
#include "core2d/boundary_curve.h"
#include "core2d/length_density.h"
#include "core3d/boundary_motion.h"
#include "core3d/mesh_info.h"
#include "core3d/mesh_motion.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <utility>

namespace evomesh::app {

namespace {

// --mesh-velocity NAME [--time-step DT]: the cycle's mesh velocity as a vertex field of the output.
template <class Options>
void set_velocity_options(const Args& args, Options& options) {
  if (args.has("time-step") && !args.has("mesh-velocity")) throw UsageError("move: --time-step needs --mesh-velocity NAME");
  options.velocity_field = args.get("mesh-velocity");
  options.time_step = args.get_double("time-step", 1.0);
  if (!(options.time_step > 0) || !std::isfinite(options.time_step)) throw UsageError("move: --time-step must be positive");
}

std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t count) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double x = 0;
    auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size() || !std::isfinite(x))
      throw UsageError("--" + option + ": '" + text + "' is not " + std::to_string(count) + " comma-separated numbers");
    out.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) throw UsageError("--" + option + ": expected " + std::to_string(count) + " numbers, got '" + text + "'");
  return out;
}

// The coordinates evomesh reads and writes lie within [-1e40, 1e40] (io/format_support.h): a motion
// that takes the mesh beyond them, or a rotation whose angle is not a finite number of radians,
// cannot be honoured (exit 2, naming the option) rather than ending in NaN coordinates.
constexpr double kCoordinateLimit = 1e40;
void require_in_range(const std::vector<double>& values, const std::string& option, const std::string& what) {
  for (double x : values)
    if (!(std::fabs(x) <= kCoordinateLimit))
      throw UsageError("--" + option + ": " + what + " beyond the coordinate range [-1e40, 1e40] evomesh reads and writes");
}
double rotation_radians(const Args& args, double cycles) {
  const double degrees = args.get_double("rotate", 0);
  const double radians = degrees * (M_PI / 180.0) / cycles;
  // Beyond 1e9 degrees a double no longer knows the angle to a millionth of a degree (its ulp there
  // is 1.2e-7), and beyond ~1e306 its radians are not finite (the NaN coordinates of issue 27).
  if (!std::isfinite(radians) || !(std::fabs(degrees) <= 1e9))
    throw UsageError("--rotate: " + args.get("rotate") + " degrees is not a rotation evomesh can follow (at most 1e9 degrees: beyond, the angle is not known to a millionth of a degree)");
  return radians;
}
// --displacement FIELD: every displacement within the coordinate range.
template <class Mesh>
void require_displacements_in_range(const Mesh& m, int field, const std::string& name) {
  for (int v = 0; v < static_cast<int>(m.n_vertex_slots()); ++v)
    if (m.is_vertex_live(v))
      for (int c = 0; c < m.field_info(field).components; ++c)
        if (!(std::fabs(m.field(v, field, c)) <= kCoordinateLimit))
          throw UsageError("--displacement " + name + ": the displacement of vertex " + std::to_string(m.id(v)) +
                           " moves it beyond the coordinate range [-1e40, 1e40] evomesh reads and writes");
}

// The tags of --sliding (not the moving one).
std::vector<int> sliding_tags(const Args& args, const std::map<int, std::string>& mesh_tags, int moving) {
  std::vector<int> tags;
  if (!args.has("sliding")) return tags;
  const std::string list = args.get("sliding");
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const int t = resolve_tag(mesh_tags, list.substr(start, comma == std::string::npos ? std::string::npos : comma - start), "--sliding");
    if (t == moving) throw UsageError("move: the moving tag cannot also be sliding");
    tags.push_back(t);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return tags;
}

// --move-only: per cycle the movement stage alone (common/mesh_motion.h: the scheme under the
// deformation monitor, sub-steps, never an inverted mesh), each monitored against the cycle's start:
// the mesh keeps its vertices and elements, so a user can follow them by index.
template <class Mesh>
void move_only(const Args& args, AnyMesh& mesh, Mesh& m, const BoundaryMotion& boundary, int cycles, OutputFiles& outputs) {
  const MeshMotionOptions motion_options = cycle_options(args).motion;
  const long reverse_every = back_and_forth(args);
  const BoundaryMotion backward = reversed(boundary);
  const std::string out = frame_mode(args, cycles) == FrameMode::None ? std::string() : args.get("out");
  std::string report_path = args.get("report");
  std::vector<std::pair<double, std::string>> frames;
  std::string staged;  // the frames' temporary folder inside --out (moved into it at the commit)
  const auto write_frame = [&](double time) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.vtu", frames.size());
    write_mesh(staged + "/" + name, mesh_data_with_quality(mesh), WriteOptions{});
    frames.emplace_back(time, name);
  };
  if (!out.empty()) {
    staged = outputs.stage_folder(out);
    write_frame(0.0);
  }
  if (report_path.empty() && args.has("out")) report_path = (staged.empty() ? outputs.stage_folder(args.get("out")) : staged) + "/report.json";
  Report report;
  report.root()["command"] = "move";
  report.root()["scheme"] = to_string(motion_options.scheme);
  report.set_initial(mesh_info_of(m));
  if (!args.quiet())
    std::printf("%5s %9s %8s %8s %9s %9s %9s %9s\n", "cycle", Mesh::dim == 3 ? "tets" : "triangles", Mesh::dim == 3 ? "min dih" : "min ang", Mesh::dim == 3 ? "max dih" : "max ang", "sigma_min", "reached", "substeps", "refused");
  Json per_cycle = Json::array();
  bool failed = false;
  double last_reached = 0.0;  // the fraction of its motion the last cycle reached
  for (int cycle = 1; cycle <= cycles && !failed; ++cycle) {
    // The movement stage of this cycle, monitored against the cycle's start (common/mesh_motion.h).
    MeshMover<Mesh> mover(m, cycle_direction(cycle, reverse_every) > 0 ? boundary : backward, motion_options);
    mover.run();
    failed = mover.failed();
    last_reached = mover.reached();
    const MeshInfo info = mesh_info_of(m);
    if (!out.empty()) write_frame(cycle - 1 + mover.reached());
    Json j = info.to_json();
    j["cycle"] = cycle;
    Json counts = Json::object();
    counts["substeps"] = mover.n_substeps();
    counts["refused"] = mover.n_attempts() - mover.n_substeps();
    j["counts"] = counts;
    j["sigma_min"] = mover.min_sigma();
    j["reached"] = mover.reached();
    per_cycle.push_back(j);
    if (!args.quiet())
      std::printf("%5d %9zu %8.2f %8.2f %9.3f %9.4f %9zu %9zu%s\n", cycle, info.elements, info.smallest_angle_deg(), info.largest_angle_deg(), mover.min_sigma(),
                  mover.reached(), mover.n_substeps(), mover.n_attempts() - mover.n_substeps(), failed ? "  MOVE FAILED" : "");
  }
  if (!frames.empty()) write_pvd(staged + "/move.pvd", frames);
  report.root()["cycles"] = per_cycle;
  report.root()["ok"] = !failed;
  if (failed)
    report.root()["why"] = "the movement stage exhausted its halvings (sigma_min < limit or inversion): the mesh is the last valid state";
  report.set_final(mesh_info_of(m));
  report.write(outputs, report_path);
  if (!args.quiet() && !out.empty()) std::cout << "wrote " << frames.size() << " frames, move.pvd and report.json to " << out << "\n";
  if (failed) {
    char reached[32];
    std::snprintf(reached, sizeof reached, "%.4g", last_reached);
    throw Incomplete("the movement stage failed in cycle " + std::to_string(per_cycle.size()) + ", having reached " + reached +
                     " of its motion (sigma_min below its limit or an inversion after every halving); nothing was written");
  }
}

// Under mpirun (apps/distributed_run.h): the cycles across the ranks, the gathered mesh in `m`, the
// report written; with --out, a frame per cycle as a .pvtu of one piece per rank (frame 0 the
// distributed input), move.pvd and report.json; --move-only: the movement stages alone, the mesh
// keeping its vertices and elements. What a distributed run does not do yet is refused (exit 2)
// before anything runs.
template <class Mesh>
void move_distributed(const Args& args, Mesh& m, const CycleRequest<Mesh>& request, int cycles, OutputFiles& outputs) {
  require_distributed_dimension(args, Mesh::dim);
  const bool move_only = args.has("move-only");
  const MeshMotionOptions motion_options = move_only ? cycle_options(args).motion : request.options.motion;
  if (args.has("frames") && frame_mode(args, cycles) == FrameMode::Stage)
    throw UsageError("move: under mpirun the frames are one per cycle (--frames cycle or none): a stage's mesh is in pieces between its rounds");
  if (args.get("jacobi-solver", "sweeps") == "multigrid")
    throw UsageError("move: under mpirun the Jacobi scheme is solved by its sweeps (the multigrid solver is serial)");
  DistributedFrames frames;
  std::string report_path = args.get("report");
  if (args.has("out")) {
    const std::string staged = outputs.stage_folder(args.get("out"));
    if (!args.has("frames") || frame_mode(args, cycles) != FrameMode::None) frames = {staged, args.get("out")};
    if (report_path.empty()) report_path = staged + "/report.json";
  }
  Report report;
  report.root()["command"] = "move";
  report.root()["scheme"] = to_string(motion_options.scheme);
  report.set_initial(mesh_info_of(m));
  try {
    if (move_only)
      run_move_only_distributed(m, request.motion, cycles, back_and_forth(args), report_every(args), motion_options, report, frames);
    else
      run_cycles_distributed(m, request.motion, cycles, back_and_forth(args), report_every(args), request.options, report, frames);
  } catch (const RequestError& e) {  // the size guard
    throw_size_refusal(e);
  }
  const MeshInfo info = mesh_info_of(m);
  if (!info.valid) throw InternalError("the gathered mesh is not valid: " + info.problems.front());
  report.set_final(info);
  report.write(outputs, report_path);
  if (!frames.staged.empty()) {
    std::vector<std::pair<double, std::string>> series;
    for (int k = 0; k <= cycles; ++k) series.emplace_back(static_cast<double>(k), DistributedFrames::file_name(k));
    write_pvd(frames.staged + "/move.pvd", series);
  }
  if (!args.quiet()) {
    std::printf("%d cycles on %d ranks: %zu %s, angles %.2f-%.2f\n", cycles, partitions_in_run(), info.elements,
                Mesh::dim == 3 ? "tetrahedra" : "triangles", info.smallest_angle_deg(), info.largest_angle_deg());
    if (args.has("out"))
      std::cout << "wrote " << (frames.staged.empty() ? 0 : cycles + 1) << " frames (.pvtu, one piece per rank), "
                << (frames.staged.empty() ? "" : "move.pvd, ") << "report.json to " << args.get("out") << "\n";
  }
}

}  // namespace

int move_cycles(const Args& args) {
  if (!args.has("tag")) throw UsageError("move: --tag T is required");
  const int kinds = args.has("translate") + args.has("rotate") + args.has("displacement");
  if (kinds != 1) throw UsageError("move: give exactly one of --translate, --rotate, --displacement");
  if (args.has("rotate") != args.has("about")) throw UsageError("move: --rotate and --about go together");
  const long cycles = args.get_int("cycles", 1);
  if (cycles < 1 || cycles > kMaxCycles) throw UsageError("move: --cycles must be between 1 and " + std::to_string(kMaxCycles));
  return static_cast<int>(cycles);
}

CycleRequest<core2d::TriMesh> move_request(const Args& args, core2d::TriMesh& m, int cycles) {
  if (args.has("axis")) throw UsageError("move: --axis is for 3D meshes (a 2D rotation turns about z)");
  const int tag = resolve_tag(facet_tags(m), args.get("tag"), "--tag");
  const double k = static_cast<double>(cycles);
  TagMotion motion;
  if (args.has("translate")) {
    const auto d = numbers("translate", args.get("translate"), 2);
    require_in_range(d, "translate", "a translation of " + args.get("translate") + " moves the mesh");
    motion = TagMotion::translation_by(d[0] / k, d[1] / k);
  } else if (args.has("rotate")) {
    const double radians = rotation_radians(args, k);
    const auto c = numbers("about", args.get("about"), 2);
    require_in_range(c, "about", "the centre " + args.get("about") + " lies");
    motion = TagMotion::rotation_by(radians, {c[0], c[1], 0});
  } else {
    const std::string field = args.get("displacement");
    const int f = m.find_field(field);
    if (f < 0 || m.field_info(f).components < 2)
      throw InputError(args.positional()[0], 0, "no vector vertex field '" + field + "' for --displacement" + field_list(m));
    require_displacements_in_range(m, f, field);
    motion = TagMotion::from_field(field);
    motion.scale = 1.0 / k;
  }
  BoundaryMotion boundary;
  boundary.set(tag, motion);
  // A sliding wall takes the tangential part of the same motion (core2d/boundary_motion.h, rule 2).
  for (int t : sliding_tags(args, facet_tags(m), tag)) boundary.set(t, motion.slide());
  CycleRequest<core2d::TriMesh> request{boundary, {}, cycles};
  if (args.has("move-only")) return request;
  request.options = cycle_options(args);
  request.options.keep_rigid_surfaces = args.has("keep-surfaces");
  set_velocity_options(args, request.options);
  request.options.rho = size_options(args, m);
  request.options.max_elements = max_elements(args, 2, kMoveBytesPerTriangle);  // the size guard, inside the cycle
  set_hausdorff_options(args, request.options.coarsening.collapse);
  return request;
}

namespace {

// The distance of p from the polyline `segments` (pairs of points).
double polyline_distance(const std::vector<std::array<Point3, 2>>& segments, const Point3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : segments) {
    const Point3 ab = sub(b, a);
    const double l2 = dot(ab, ab), t = l2 > 0 ? std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, squared_distance(p, add(a, times(t, ab))));
  }
  return std::sqrt(best);
}

// The moving body's drift probe: its boundary as the input has it, moved rigidly by the net motion
// after each cycle (a pure rotation or a pure translation; other motions: no distance).
DriftProbe move_probe(const core2d::TriMesh& m, const BoundaryMotion& motion, long reverse_every) {
  DriftProbe probe;
  for (const auto& [t, tm] : motion.tags)  // the moving tag (the sliding ones follow it)
    if (!tm.sliding) probe.tag = t;
  if (probe.tag < 0) return probe;
  const TagMotion moving = motion.tags.at(probe.tag);
  auto segments = std::make_shared<std::vector<std::array<Point3, 2>>>();
  for (core2d::HalfedgeHandle h : m.halfedges())
    if (m.is_boundary(h) && m.tag(m.edge_handle(h)) == probe.tag)
      segments->push_back({m.position(m.from_vertex_handle(h).idx()), m.position(m.to_vertex_handle(h).idx())});
  if (moving.kind != TagMotionKind::Rigid) return probe;
  const bool rotation = moving.translation == Point3{0, 0, 0}, translation = moving.angle == 0.0;
  if (!rotation && !translation) return probe;
  probe.distance = [segments, moving, reverse_every, rotation](const Point3& p, long cycle) {
    const double n = static_cast<double>(net_cycles(cycle, reverse_every));
    Point3 back = sub(p, times(n, moving.translation));
    if (rotation) {  // turned back by -n angle about the centre (the plane's z axis)
      const double c = std::cos(-n * moving.angle), s = std::sin(-n * moving.angle);
      const Point3 d = sub(p, moving.center);
      back = {moving.center[0] + c * d[0] - s * d[1], moving.center[1] + s * d[0] + c * d[1], 0.0};
    }
    return polyline_distance(*segments, back);
  };
  return probe;
}

// --back-and-forth K: the motion given is one leg, split over K cycles, reversed every K cycles, for
// --cycles cycles; otherwise split over the cycles.
int motion_divisor(const Args& args, int cycles) {
  const long legs = back_and_forth(args);
  return legs > 0 ? static_cast<int>(legs) : cycles;
}

// --back-and-forth: a body that returns to where it started keeps its input boundary as its shape.
// Each curve of a rigidly moving tag that has no exact shape (a Polyline) takes its input vertices as
// samples (core2d/boundary_curve.h), moved with the body: split points are projected onto them.
// Without samples each generation of Hermite split points is interpolated from the last, and over
// thousands of cycles the body drifts (a NACA 0012 pitched 10,000 times: its area 1.2% smaller, its
// boundary 8.9e-3 off).
void keep_input_shapes(core2d::TriMesh& m, const BoundaryMotion& motion) {
  for (int c = 0; c < static_cast<int>(m.curves().size()); ++c) {
    core2d::BoundaryCurve& curve = m.curves()[static_cast<std::size_t>(c)];
    const TagMotion* tag_motion = motion.find(curve.tag);
    if (curve.kind != core2d::CurveKind::Polyline || !curve.points.empty() || tag_motion == nullptr ||
        tag_motion->kind != TagMotionKind::Rigid || tag_motion->sliding)
      continue;
    std::map<int, int> next;  // the curve's boundary halfedges: from vertex -> to vertex
    std::set<int> targets;
    for (core2d::HalfedgeHandle h : m.halfedges())
      if (m.is_boundary(h) && m.curve(m.edge_handle(h)) == c) {
        next[m.from_vertex_handle(h).idx()] = m.to_vertex_handle(h).idx();
        targets.insert(m.to_vertex_handle(h).idx());
      }
    if (next.empty()) continue;
    int start = next.begin()->first;  // an open chain starts where no edge arrives
    for (const auto& [from, to] : next)
      if (!targets.count(from)) start = from;
    std::vector<core2d::Vec3> points{m.point(core2d::VertexHandle(start))};
    for (int v = start, steps = 0; next.count(v) && steps < static_cast<int>(next.size()); ++steps) {
      v = next[v];
      points.push_back(m.point(core2d::VertexHandle(v)));
      if (v == start) break;
    }
    curve.points = std::move(points);
  }
}

void move_2d(const Args& args, AnyMesh& mesh, int cycles, OutputFiles& outputs) {
  core2d::TriMesh& m = mesh.tri;
  const CycleRequest<core2d::TriMesh> request = move_request(args, m, motion_divisor(args, cycles));
  if (partitions_in_run() > 1) return move_distributed(args, m, request, cycles, outputs);
  if (args.has("move-only")) return move_only(args, mesh, m, request.motion, cycles, outputs);
  if (back_and_forth(args) > 0) keep_input_shapes(m, request.motion);
  DynamicRun run;
  run.name = "move";
  run.out = args.get("out");
  run.report_path = args.get("report");
  run.probe = move_probe(m, request.motion, back_and_forth(args));
  try {
    run_dynamic_cycles(m, request.motion, cycles, request.options, run, args, outputs);
  } catch (const RequestError& e) {  // the size guard (no other request of the cycle is refused)
    throw_size_refusal(e);
  }
}

}  // namespace

CycleRequest<core3d::TetMesh> move_request(const Args& args, core3d::TetMesh& m, int cycles) {
  if (args.get("method", "cpi") != "cpi") throw UsageError("move: --method " + args.get("method") + " is planar only (3D: cpi)");
  const int tag = resolve_tag(facet_tags(m), args.get("tag"), "--tag");
  if (std::none_of(m.boundary_faces().begin(), m.boundary_faces().end(), [&](const core3d::BoundaryFace& f) { return f.tag == tag; }))
    throw UsageError("move: no boundary face is tagged " + std::to_string(tag));
  if (args.has("axis") && !args.has("rotate")) throw UsageError("move: --axis goes with --rotate");
  const double k = static_cast<double>(cycles);
  TagMotion motion;
  if (args.has("translate")) {
    const auto d = numbers("translate", args.get("translate"), 3);
    require_in_range(d, "translate", "a translation of " + args.get("translate") + " moves the mesh");
    motion = TagMotion::translation_by(d[0] / k, d[1] / k, d[2] / k);
  } else if (args.has("rotate")) {
    const double radians = rotation_radians(args, k);
    const auto c = numbers("about", args.get("about"), 3);
    require_in_range(c, "about", "the centre " + args.get("about") + " lies");
    const auto a = args.has("axis") ? numbers("axis", args.get("axis"), 3) : std::vector<double>{0, 0, 1};
    if (a[0] == 0 && a[1] == 0 && a[2] == 0) throw UsageError("move: --axis must not be the zero vector");
    require_in_range(a, "axis", "the axis " + args.get("axis") + " has a component");
    motion = TagMotion::rotation_by(radians, {c[0], c[1], c[2]}, {a[0], a[1], a[2]});
  } else {
    const std::string field = args.get("displacement");
    const int f = m.find_field(field);
    if (f < 0 || m.field_info(f).components < 2 || m.field_info(f).components > 3)
      throw InputError(args.positional()[0], 0, "no vector vertex field '" + field + "' for --displacement" + field_list(m));
    require_displacements_in_range(m, f, field);
    motion = TagMotion::from_field(field);
    motion.scale = 1.0 / k;
  }
  BoundaryMotion boundary;
  boundary.set(tag, motion);
  // A sliding wall takes the tangential part of the same motion (core3d/boundary_motion.h, rule 2).
  for (int t : sliding_tags(args, facet_tags(m), tag)) boundary.set(t, motion.slide());
  CycleRequest<core3d::TetMesh> request{boundary, {}, cycles};
  if (args.has("move-only")) return request;
  request.options.motion = cycle_options(args).motion;
  request.options.settle_rounds = settle_rounds(args);
  request.options.keep_rigid_surfaces = args.has("keep-surfaces");
  set_velocity_options(args, request.options);
  request.options.rho = size_options(args, m);
  request.options.max_elements = max_elements(args, 3, kMoveBytesPerTetrahedron);
  set_hausdorff_options(args, request.options.coarsening.collapse);
  return request;
}

namespace {

void move_3d(const Args& args, AnyMesh& mesh, int cycles, OutputFiles& outputs) {
  core3d::TetMesh& m = mesh.tet;
  const CycleRequest<core3d::TetMesh> request = move_request(args, m, motion_divisor(args, cycles));
  if (partitions_in_run() > 1) return move_distributed(args, m, request, cycles, outputs);
  if (args.has("move-only")) return move_only(args, mesh, m, request.motion, cycles, outputs);
  DynamicRun run;
  run.name = "move";
  run.out = args.get("out");
  run.report_path = args.get("report");
  for (const auto& [tag, motion] : request.motion.tags)
    if (!motion.sliding) run.probe.tag = tag;
  try {
    run_dynamic_cycles(m, request.motion, cycles, request.options, run, args, outputs);
  } catch (const RequestError& e) {  // the size guard
    throw_size_refusal(e);
  }
}

}  // namespace

Command move_command() {
  CommandSpec spec;
  spec.name = "move";
  spec.usage =
      "evomesh move IN OUT --tag T (--translate DX,DY[,DZ] | --rotate DEG --about X,Y[,Z] [--axis AX,AY,AZ] | --displacement FIELD)\n"
      "       [--cycles K] [--back-and-forth K] [--scheme jacobi|laplace|elastic] [--sliding TAGS] [--settle K] [--move-only]\n"
      "       [--out DIR] [--frames none|cycle|stage] [--report FILE] [--report-every K]\n"
      "       [--size H | --size-field NAME | --size-from input|edges|boundary] [--tag-size T=H,...] [--hmin H] [--hmax H] [--hgrad G]\n"
      "       [--hausdorff D] [--hausdorff-ratio R]";
  spec.summary =
      "Moves the boundary tagged T (a number or a name) with the dynamic adaptation cycle (paper sections 5-8):\n"
      "the motion is split evenly over K cycles (default 1), each cycle moving the mesh (the chosen scheme under\n"
      "the deformation monitor: sub-steps, halving, never an inverted mesh), then coarsening, swapping (3D:\n"
      "sliver removal), enriching the boundary and the interior to rho, in triangles or tetrahedra alike.\n"
      "rho is by default the input's own grading, transported with the boundary: the rho the file carries (as\n"
      "evomesh writes it), else the mean length of the edges at each vertex (--size-from edges). --size-from\n"
      "boundary takes the paper's (the boundary's spacing, carried with it, Laplace inside: best when a body\n"
      "travels far), --size H a uniform one; --tag-size, --hmin, --hmax, --hgrad bound it. --move-only runs\n"
      "the movement stages alone (the mesh keeps its vertices and elements, in their order). 3D meshes take\n"
      "three numbers for --translate and --about, and --axis (default 0,0,1) for --rotate. --sliding lists\n"
      "tags whose vertices take the tangential part of the same motion along their walls (the corners, and in\n"
      "3D the lines where a sliding wall meets a fixed one, stay).\n"
      "--out writes frames and a .pvd (and SVGs in 2D): by default a frame after every stage up to 20 cycles, one\n"
      "per cycle above (--frames none|cycle|stage). --back-and-forth K makes the motion one leg of K cycles,\n"
      "reversed every K cycles for --cycles cycles (at most 100000: a pitching or oscillating body); the moving\n"
      "body's curves then keep its input vertices as their shape (2D: split points are projected onto them).\n"
      "A body moved beyond its clearance keeps the grading carried with the vertices; --size-from boundary suits it.\n"
      "The report's cycles carry each cycle's whole INFO up to 100 cycles, compact figures above (elements,\n"
      "angles, validity, the body's area, its distance from its rigidly moved input shape, edge length / rho,\n"
      "resident memory), every K-th with --report-every K; its \"drift\" summary covers every cycle.\n"
      "Exit 3 when a movement stage fails (no output mesh).";
  spec.options = {{"tag", true, "T  the moving boundary (tag number or name)"},
                  {"translate", true, "DX,DY[,DZ]  a translation (over all the cycles)"},
                  {"rotate", true, "DEG  a rotation in degrees, counter-clockwise (right-handed about --axis in 3D), about --about"},
                  {"about", true, "X,Y[,Z]  the centre of the rotation (a point of its axis in 3D)"},
                  {"axis", true, "AX,AY,AZ  3D: the direction of the rotation axis (default 0,0,1)"},
                  {"displacement", true, "FIELD  a vector vertex field of the mesh: each vertex's displacement"},
                  {"cycles", true, "K  cycles to split the motion over (default 1; at most 100000)"},
                  {"back-and-forth", true, "K  the motion is one leg of K cycles, reversed every K cycles (default 0: one way)"},
                  {"frames", true, "none|cycle|stage  with --out: a frame after every stage (default up to 20 cycles), one per cycle (above), or none"},
                  {"report-every", true, "K  the report's cycles list every K-th cycle (default 1)"},
                  {"scheme", true, "jacobi|laplace|elastic  the movement scheme (default jacobi)"},
                  {"jacobi-solver", true, "auto|sweeps|multigrid  the Jacobi scheme's solver: eq (11)'s sweeps, or its fixed point by multigrid CG (default auto: sweeps up to 1e5 interior vertices)"},
                  {"sliding", true, "TAGS  comma-separated tags whose vertices slide along their walls"},
                  {"keep-surfaces", false, "a rigidly moved tag keeps its surface mesh through the adaptation (no collapse, split or swap on it: its area or volume to rounding; in 2D the 30-degree bound may not hold beside it)"},
                  {"method", true, "cpi|voronoi  point placement (2D)"},
                  {"settle", true, "K  settling rounds per cycle: coarsen and enrich again with nothing moved (default 2; the first cycle of a 2D run at least 6)"},
                  {"mesh-velocity", true, "NAME  write each cycle's mesh velocity (displacement / --time-step) as the vertex field NAME (the last cycle's in OUT)"},
                  {"time-step", true, "DT  the time one cycle's motion spans, for --mesh-velocity (default 1)"},
                  {"move-only", false, "movement only, no adaptation: the mesh keeps its vertices and elements (followed by index)"},
                  {"out", true, "DIR  write frames, a .pvd and (2D) SVGs"},
                  {"report", true, "FILE  write the cycle report (JSON)"},
                  {"msh22", false, "write .msh files as Gmsh 2.2"}, {"binary", false, "write binary files: .msh binary, .vtu appended raw zlib-compressed data (the default above 100000 cells)"}, {"ascii", false, "write ASCII files whatever the size"},
                  {"reorient", false, "reverse a consistently inverted input mesh"}, experimental_3d_option_spec()};
  for (const auto& specs : {size_option_specs(), hausdorff_option_specs()}) spec.options.insert(spec.options.end(), specs.begin(), specs.end());
  spec.min_positional = spec.max_positional = 2;
  const auto apply = [](const Args& args, AnyMesh& mesh, OutputFiles& outputs) {
            const int cycles = move_cycles(args);
            drop_element_fields(mesh, args.positional()[0], args.quiet());
            set_field_rules(mesh, args.get("field"), args.positional()[0]);
            if (mesh.dim == 2)
              move_2d(args, mesh, cycles, outputs);
            else
              move_3d(args, mesh, cycles, outputs);
          };
  return {spec, file_command(apply, false), apply};
}

}  // namespace evomesh::app
