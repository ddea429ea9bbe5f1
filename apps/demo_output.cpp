#include "apps/demo_output.h"

#include "apps/mesh_file.h"
#include "common/error.h"
#include "core2d/dynamic_cycle.h"
#include "io/vtu.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

namespace evomesh::app {

int settle_rounds(const Args& args) {
  const long k = args.get_int("settle", DynamicCycleOptions<core2d::TriMesh>{}.settle_rounds);
  if (k < 0 || k > 10) throw UsageError("--settle must be between 0 and 10");
  return static_cast<int>(k);
}

MotionScheme motion_scheme(const Args& args) {
  const std::string s = args.get("scheme", "jacobi");
  if (s == "jacobi") return MotionScheme::Jacobi;
  if (s == "laplace") return MotionScheme::Laplace;
  if (s == "elastic") return MotionScheme::Elastic;
  throw UsageError("unknown --scheme '" + s + "' (available: jacobi, laplace, elastic)");
}

JacobiSolver jacobi_solver(const Args& args) {
  const std::string s = args.get("jacobi-solver", "auto");
  if (s == "auto") return JacobiSolver::Auto;
  if (s == "sweeps") return JacobiSolver::Sweeps;
  if (s == "multigrid") return JacobiSolver::Multigrid;
  throw UsageError("unknown --jacobi-solver '" + s + "' (available: auto, sweeps, multigrid)");
}

Json cycle_record_json(const CycleRecord& r, const MeshInfo& info) {
  Json j = info.to_json();
  j["cycle"] = r.cycle;
  Json c = Json::object();
  c["collapses"] = r.collapses;
  c["swaps"] = r.swaps;
  c["insertions"] = r.insertions;
  c["boundary_splits"] = r.boundary_splits;
  c["substeps"] = r.substeps;
  c["rounds"] = r.rounds;
  c["settle_rounds"] = r.settle_rounds;
  c["refused"] = r.refused;
  j["counts"] = c;
  j["sigma_min"] = r.sigma_min;
  Json st = Json::object();
  for (int s = 0; s < kCycleStages; ++s) st[to_string(static_cast<CycleStage>(s))] = r.stage_seconds[static_cast<std::size_t>(s)];
  j["stage_seconds"] = st;
  j["adaptation_share"] = r.adaptation_share();
  return j;
}

FrameMode frame_mode(const Args& args, long cycles) {
  if (!args.has("frames")) return cycles <= kStageFramesUpTo ? FrameMode::Stage : FrameMode::Cycle;
  const std::string f = args.get("frames");
  if (f == "none") return FrameMode::None;
  if (f == "cycle") return FrameMode::Cycle;
  if (f == "stage") return FrameMode::Stage;
  throw UsageError("unknown --frames '" + f + "' (available: none, cycle, stage)");
}

long back_and_forth(const Args& args) {
  const long k = args.get_int("back-and-forth", 0);
  if (k < 0 || k > kMaxCycles) throw UsageError("--back-and-forth must be between 0 (never) and " + std::to_string(kMaxCycles) + " cycles");
  return k;
}

long report_every(const Args& args) {
  const long k = args.get_int("report-every", 1);
  if (k < 1 || k > kMaxCycles) throw UsageError("--report-every must be between 1 and " + std::to_string(kMaxCycles));
  return k;
}

std::vector<OptionSpec> endurance_option_specs() {
  return {{"frames", true, "none|cycle|stage  dynamic demos: a frame after every stage (stage, the default up to 20 cycles), one frame and SVG per cycle (cycle, the default above), or none (only report.json)"},
          {"angle", true, "D  rotating-ellipse: degrees the ellipse turns per cycle (default 15)"},
          {"shift", true, "D  sphere-in-box: how far the sphere moves along x per cycle (default 0.5, a diameter; its travel is 2.5)"},
          {"back-and-forth", true, "K  dynamic demos: the motion reverses every K cycles (default 0: never)"},
          {"report-every", true, "K  dynamic demos: the report's cycles list every K-th cycle (default 1; the drift summary covers every cycle)"},
          {"report", true, "FILE  dynamic demos: the report there (default DIR/report.json; with --frames none only when given)"}};
}

int cycle_direction(long cycle, long k) { return k > 0 && ((cycle - 1) / k) % 2 == 1 ? -1 : 1; }

long net_cycles(long cycles, long k) {
  if (k <= 0) return cycles;
  const long legs = cycles / k, rest = cycles % k;
  return legs % 2 == 1 ? k - rest : rest;
}

namespace {

// Rodrigues: v turned by `angle` about the unit axis `k`.
Point3 rotated(const Point3& v, const Point3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return add(add(times(c, v), times(s, cross(k, v))), times(dot(k, v) * (1.0 - c), k));
}

}  // namespace

BoundaryMotion reversed(const BoundaryMotion& motion) {
  BoundaryMotion back = motion;
  for (auto& [tag, m] : back.tags) {
    switch (m.kind) {
      case TagMotionKind::Fixed: break;
      case TagMotionKind::Rigid:  // x -> R (x - c) + c + t undone by y -> R^-1 (y - c) + c - R^-1 t
        m.translation = times(-1.0, rotated(m.translation, m.axis, -m.angle));
        m.angle = -m.angle;
        break;
      case TagMotionKind::Field:
      case TagMotionKind::Callback: m.scale = -m.scale; break;
    }
  }
  return back;
}

namespace {

// VmRSS and VmHWM of /proc/self/status, in kB (0 when not readable).
void resident_set(long& rss_kb, long& peak_kb) {
  rss_kb = peak_kb = 0;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, 6, "VmRSS:") == 0) rss_kb = std::atol(line.c_str() + 6);
    if (line.compare(0, 6, "VmHWM:") == 0) peak_kb = std::atol(line.c_str() + 6);
  }
}

// The median of edge length / rho and the share of edges within [0.7, 1.4].
void size_fidelity(std::vector<double>& ratios, CycleDrift& d) {
  ratios.erase(std::remove(ratios.begin(), ratios.end(), 0.0), ratios.end());  // edges without rho
  if (ratios.empty()) {  // no rho yet (a mesh read without one, before the cycle computes it)
    d.size_ratio_median = d.size_ratio_share = -1.0;
    return;
  }
  const std::size_t within = static_cast<std::size_t>(std::count_if(ratios.begin(), ratios.end(), [](double r) { return r >= 0.7 && r <= 1.4; }));
  d.size_ratio_share = static_cast<double>(within) / static_cast<double>(ratios.size());
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  d.size_ratio_median = ratios[ratios.size() / 2];
}

template <class Mesh>
double edge_ratio(const Mesh& mesh, int a, int b) {
  const double rho = 0.5 * (mesh.rho(a) + mesh.rho(b));
  return rho > 0 ? std::sqrt(squared_distance(mesh.position(a), mesh.position(b))) / rho : 0.0;
}

CycleDrift drift_from_info(const MeshInfo& info, long cycle) {
  CycleDrift d;
  d.cycle = cycle;
  d.elements = info.elements;
  d.min_angle_deg = info.smallest_angle_deg();
  d.max_angle_deg = info.largest_angle_deg();
  d.valid = info.valid;
  resident_set(d.rss_kb, d.peak_rss_kb);
  return d;
}

}  // namespace

CycleDrift measure_drift(const core2d::TriMesh& mesh, const MeshInfo& info, const DriftProbe& probe, long cycle) {
  CycleDrift d = drift_from_info(info, cycle);
  std::vector<double> ratios;
  ratios.reserve(mesh.n_edges());
  for (core2d::EdgeHandle e : mesh.edges()) {
    const core2d::HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    ratios.push_back(edge_ratio(mesh, mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx()));
  }
  size_fidelity(ratios, d);
  if (probe.tag < 0) return d;
  // The body's boundary halfedges (those without a face) all run the same way round it.
  double twice_area = 0.0;
  for (core2d::HalfedgeHandle h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || mesh.tag(mesh.edge_handle(h)) != probe.tag) continue;
    const Point3 a = mesh.position(mesh.from_vertex_handle(h).idx()), b = mesh.position(mesh.to_vertex_handle(h).idx());
    twice_area += a[0] * b[1] - a[1] * b[0];
    if (probe.distance) d.boundary_distance = std::max(d.boundary_distance, probe.distance(a, cycle));
  }
  d.body_measure = 0.5 * std::fabs(twice_area);
  return d;
}

CycleDrift measure_drift(const core3d::TetMesh& mesh, const MeshInfo& info, const DriftProbe& probe, long cycle) {
  CycleDrift d = drift_from_info(info, cycle);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(7 * mesh.n_tets());
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const std::array<int, 4>& v = mesh.tet(t);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edges.emplace_back(std::min(v[at(i)], v[at(j)]), std::max(v[at(i)], v[at(j)]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> ratios;
  ratios.reserve(edges.size());
  for (const auto& [a, b] : edges) ratios.push_back(edge_ratio(mesh, a, b));
  size_fidelity(ratios, d);
  if (probe.tag < 0) return d;
  double six_volume = 0.0;
  std::set<int> seen;
  for (const core3d::BoundaryFace& f : mesh.boundary_faces()) {
    if (f.tag != probe.tag) continue;
    const Point3 &a = mesh.position(f.v[0]), &b = mesh.position(f.v[1]), &c = mesh.position(f.v[2]);
    six_volume += dot(a, cross(b, c));
    if (probe.distance)
      for (int v : f.v)
        if (seen.insert(v).second) d.boundary_distance = std::max(d.boundary_distance, probe.distance(mesh.position(v), cycle));
  }
  d.body_measure = std::fabs(six_volume) / 6.0;
  return d;
}

Json cycle_drift_json(const CycleDrift& d, int dim) {
  Json j = Json::object();
  j["cycle"] = d.cycle;
  j["elements"] = d.elements;
  j[dim == 3 ? "min_dihedral_deg" : "min_angle_deg"] = d.min_angle_deg;
  j[dim == 3 ? "max_dihedral_deg" : "max_angle_deg"] = d.max_angle_deg;
  j["valid"] = d.valid;
  j["sigma_min"] = d.sigma_min;
  j["substeps"] = d.substeps;
  j["adaptation_share"] = d.adaptation_share;
  add_drift_json(j, d);
  return j;
}

void add_drift_json(Json& j, const CycleDrift& d) {
  j["body_measure"] = d.body_measure;
  j["boundary_distance"] = d.boundary_distance;
  j["size_ratio_median"] = d.size_ratio_median;
  j["size_ratio_share"] = d.size_ratio_share;
  j["rss_kb"] = d.rss_kb;
  j["peak_rss_kb"] = d.peak_rss_kb;
}

void DriftSummary::add(const CycleDrift& d) {
  if (cycles_++ == 0) {
    first_ = d;
    elements_min_ = elements_max_ = d.elements;
    min_angle_ = d.min_angle_deg;
    max_angle_ = d.max_angle_deg;
    measure_min_ = measure_max_ = d.body_measure;
    share_min_ = d.size_ratio_share;
    median_min_ = median_max_ = d.size_ratio_median;
  }
  last_ = d;
  elements_min_ = std::min(elements_min_, d.elements);
  elements_max_ = std::max(elements_max_, d.elements);
  min_angle_ = std::min(min_angle_, d.min_angle_deg);
  max_angle_ = std::max(max_angle_, d.max_angle_deg);
  measure_min_ = std::min(measure_min_, d.body_measure);
  measure_max_ = std::max(measure_max_, d.body_measure);
  distance_max_ = std::max(distance_max_, d.boundary_distance);
  share_min_ = std::min(share_min_, d.size_ratio_share);
  share_sum_ += d.size_ratio_share;
  median_min_ = std::min(median_min_, d.size_ratio_median);
  median_max_ = std::max(median_max_, d.size_ratio_median);
  valid_ = valid_ && d.valid;
  // A leak grows the resident set; allocation and release (the elastic scheme's factorisation, each
  // cycle) make it fluctuate: the largest value after the early window is compared with the
  // largest within it.
  if (cycles_ <= window_) rss_early_max_ = std::max(rss_early_max_, d.rss_kb);
  else rss_late_max_ = std::max(rss_late_max_, d.rss_kb);
}

Json DriftSummary::to_json() const {
  Json j = Json::object();
  j["cycles"] = cycles_;
  Json initial = Json::object();  // the mesh before the first cycle (as meshed or read)
  initial["elements"] = initial_.elements;
  initial[dim_ == 3 ? "min_dihedral_deg" : "min_angle_deg"] = initial_.min_angle_deg;
  initial[dim_ == 3 ? "max_dihedral_deg" : "max_angle_deg"] = initial_.max_angle_deg;
  add_drift_json(initial, initial_);
  j["initial"] = initial;
  if (cycles_ == 0) return j;
  const auto relative = [](double a, double reference) { return reference != 0 ? a / reference - 1.0 : 0.0; };
  j["elements_first"] = first_.elements;
  j["elements_last"] = last_.elements;
  j["elements_min"] = elements_min_;
  j["elements_max"] = elements_max_;
  j["elements_change"] = std::max(-relative(static_cast<double>(elements_min_), static_cast<double>(first_.elements)),
                                  relative(static_cast<double>(elements_max_), static_cast<double>(first_.elements)));
  const std::string angle = dim_ == 3 ? "dihedral" : "angle";
  j["min_" + angle + "_first"] = first_.min_angle_deg;
  j["min_" + angle + "_last"] = last_.min_angle_deg;
  j["min_" + angle + "_lowest"] = min_angle_;
  j["min_" + angle + "_drop"] = first_.min_angle_deg - min_angle_;
  j["max_" + angle + "_first"] = first_.max_angle_deg;
  j["max_" + angle + "_highest"] = max_angle_;
  j["body_measure_first"] = first_.body_measure;
  j["body_measure_last"] = last_.body_measure;
  j["body_measure_drift"] = std::max(-relative(measure_min_, first_.body_measure), relative(measure_max_, first_.body_measure));
  if (exact_measure_ > 0) {
    j["body_measure_exact"] = exact_measure_;
    j["body_measure_error_first"] = relative(first_.body_measure, exact_measure_);
    j["body_measure_error_last"] = relative(last_.body_measure, exact_measure_);
  }
  j["boundary_distance_first"] = first_.boundary_distance;
  j["boundary_distance_max"] = distance_max_;
  j["size_ratio_share_first"] = first_.size_ratio_share;
  j["size_ratio_share_lowest"] = share_min_;
  j["size_ratio_share_mean"] = share_sum_ / static_cast<double>(cycles_);
  j["size_ratio_median_min"] = median_min_;
  j["size_ratio_median_max"] = median_max_;
  j["rss_window_cycles"] = std::min(window_, cycles_);
  j["rss_window_max_kb"] = rss_early_max_;
  j["rss_after_max_kb"] = rss_late_max_;
  j["rss_growth"] = cycles_ > window_ ? relative(static_cast<double>(rss_late_max_), static_cast<double>(rss_early_max_)) : 0.0;
  j["peak_rss_kb"] = last_.peak_rss_kb;
  j["valid"] = valid_;
  return j;
}

FrameWriter::FrameWriter(OutputFiles& outputs, std::string directory, std::string name)
    : directory_(std::move(directory)), staged_(outputs.stage_folder(directory_)), name_(std::move(name)) {}

void FrameWriter::write_frame(const core2d::TriMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 2;
  any.tri = mesh;
  write_mesh(path(file), mesh_data_with_quality(any), WriteOptions{});
  frames_.emplace_back(time, file);
}

void FrameWriter::write_frame(const core3d::TetMesh& mesh, double time) {
  char file[32];
  std::snprintf(file, sizeof file, "frame_%04zu.vtu", frames_.size());
  AnyMesh any;
  any.dim = 3;
  any.tet = mesh;
  write_mesh(path(file), mesh_data_with_quality(any), WriteOptions{});
  frames_.emplace_back(time, file);
}

void FrameWriter::write_series() const { write_pvd(path(name_ + ".pvd"), frames_); }

}  // namespace evomesh::app
