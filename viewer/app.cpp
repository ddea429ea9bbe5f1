#include "viewer/app.h"

#include "core2d/coarsening.h"
#include "common/element_quality.h"
#include "io/mesh_io.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/enrichment.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "core2d/planar_domain.h"
#include "core2d/static_adaptation.h"
#include "core3d/mesh_info.h"
#include "viewer/model3d.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace evomesh::viewer {

using core2d::TriMesh;

Rgb colormap(double t) {
  if (!(t == t)) return {0.6f, 0.6f, 0.6f};
  // viridis, 9 stops
  static const float stops[9][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                    {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                    {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(t));
  const float f = static_cast<float>(t - i);
  Rgb c;
  c.r = stops[i][0] + f * (stops[i + 1][0] - stops[i][0]);
  c.g = stops[i][1] + f * (stops[i + 1][1] - stops[i][1]);
  c.b = stops[i][2] + f * (stops[i + 1][2] - stops[i][2]);
  return c;
}

const char* to_string(ColorBy c) {
  switch (c) {
    case ColorBy::MinAngle: return "minimum angle";
    case ColorBy::Shape: return "shape measure";
    case ColorBy::SigmaMin: return "sigma_min of the last move";
    case ColorBy::Rho: return "rho";
    case ColorBy::Field: return "user field";
  }
  return "?";
}

const char* to_string(ColorBy c, int dim) {
  if (dim == 3 && c == ColorBy::MinAngle) return "minimum dihedral angle";
  return to_string(c);
}

Rgb tag_color(int tag) {
  static const Rgb palette[8] = {{0.80f, 0.80f, 0.72f}, {0.55f, 0.70f, 0.95f}, {0.60f, 0.85f, 0.55f}, {0.95f, 0.85f, 0.55f},
                                 {0.95f, 0.60f, 0.45f}, {0.65f, 0.85f, 0.85f}, {0.80f, 0.65f, 0.90f}, {0.85f, 0.75f, 0.60f}};
  const int i = ((tag % 8) + 8) % 8;
  return palette[i];
}

const char* paper_section(OperationKind kind) {
  switch (kind) {
    case OperationKind::Swap: return "section 2";
    case OperationKind::Collapse: return "section 2";
    case OperationKind::Insertion: return "section 3";
    case OperationKind::BoundarySplit: return "section 7";
    case OperationKind::MoveSubstep: return "sections 6, 8";
    case OperationKind::Smooth: return "3D extension";
  }
  return "";
}

std::string RecordedEvent::describe() const {
  std::string s = to_string(kind);
  s += applied() ? " applied" : std::string(" refused: ") + to_string(refusal);
  s += " (";
  s += paper_section(kind);
  s += ")";
  return s;
}

void EventHistory::on_operation(const OperationEvent& e) {
  RecordedEvent r;
  r.index = ++total_;
  r.cycle = current_cycle;
  r.kind = e.kind;
  r.refusal = e.refusal;
  r.stage = e.stage ? e.stage : "";
  r.vertices = e.vertices;
  r.point = e.point;
  r.radius = e.radius;
  r.cavity_stride = e.cavity_stride;
  if (e.cavity && e.n_cavity > 0) r.cavity.assign(e.cavity, e.cavity + e.n_cavity * static_cast<std::size_t>(e.cavity_stride));
  const auto k = static_cast<std::size_t>(e.kind);
  if (k < applied_.size()) (e.applied() ? applied_ : refused_)[k]++;
  events_.push_back(std::move(r));
  while (events_.size() > capacity_) events_.pop_front();
}

std::size_t EventHistory::n_refused() const {
  std::size_t n = 0;
  for (std::size_t r : refused_) n += r;
  return n;
}

const std::vector<std::string>& demo_names() {
  static const std::vector<std::string> names = {"disk-in-duct", "rotating-ellipse", "cylinder-channel", "box3d", "sphere-in-box"};
  return names;
}

namespace {

// --- the dynamic cycle --------------------------------------------------------------------------

class DynamicDriver : public Driver, public CycleListener<core2d::TriMesh> {
public:
  DynamicDriver(App& app, TriMesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions<core2d::TriMesh>& o,
                OperationObserver* obs)
      : app_(app), n_cycles_(n_cycles), cycle_(mesh, motion, n_cycles, o, obs, this) {}
  StepStatus step() override {
    // Keep sigma_min of the move after the stage (the mover is dropped then), until coarsening compacts.
    if (const auto* m = cycle_.mover()) last_sigma_ = m->sigma_min();
    return cycle_.step();
  }
  std::string stage_name() const override { return cycle_.cycle() >= n_cycles_ ? "done" : to_string(cycle_.stage()); }
  int cycle() const override { return cycle_.cycle(); }
  int n_cycles() const override { return n_cycles_; }
  long stages_ended() const override { return stages_ended_; }
  const std::vector<double>* sigma_min() const override {
    if (const auto* m = cycle_.mover()) last_sigma_ = m->sigma_min();
    return last_sigma_.empty() ? nullptr : &last_sigma_;
  }
  bool failed() const override { return cycle_.failed(); }
  void on_stage_end(int cycle, CycleStage stage, const TriMesh& mesh) override {
    ++stages_ended_;
    if (stage == CycleStage::Coarsen) last_sigma_.clear();  // compacted: face indices changed
    if (stage == CycleStage::Enrich) app_.record_cycle_stat(mesh, cycle);
  }

private:
  App& app_;
  int n_cycles_;
  DynamicCycle<core2d::TriMesh> cycle_;
  long stages_ended_ = 0;
  mutable std::vector<double> last_sigma_;
};

// --- a sequence of named stages, repeated n_cycles times (static adaptation, file stepping) ---------

struct Stage {
  std::string name;
  std::function<void()> begin;              // builds the stage's stepper
  std::function<StepStatus()> step;         // one attempt, Done when over
  std::function<void()> end;                // drops the stepper (then the mesh is compacted)
};

class StagedDriver : public Driver {
public:
  StagedDriver(App& app, TriMesh& mesh, int n_cycles) : app_(app), mesh_(mesh), n_cycles_(n_cycles) {}
  std::vector<Stage> stages;
  std::function<void(int)> begin_cycle;  // before the first stage of cycle k (0-based)
  StepStatus step() override {
    while (cycle_ < n_cycles_) {
      if (!started_) {
        if (stage_ == 0 && begin_cycle) begin_cycle(cycle_);
        stages[stage_].begin();
        started_ = true;
      }
      const StepStatus s = stages[stage_].step();
      if (s != StepStatus::Done) return s;
      stages[stage_].end();
      mesh_.compact();
      started_ = false;
      ++stages_ended_;
      if (++stage_ == stages.size()) {
        stage_ = 0;
        ++cycle_;
        app_.record_cycle_stat(mesh_, cycle_);
      }
    }
    return StepStatus::Done;
  }
  std::string stage_name() const override { return cycle_ >= n_cycles_ ? "done" : stages[stage_].name; }
  int cycle() const override { return cycle_; }
  int n_cycles() const override { return n_cycles_; }
  long stages_ended() const override { return stages_ended_; }

private:
  App& app_;
  TriMesh& mesh_;
  int n_cycles_;
  int cycle_ = 0;
  std::size_t stage_ = 0;
  bool started_ = false;
  long stages_ended_ = 0;
};

// Coarsen / swap / enrich stages driving the core's resumable drivers.
struct Steppers {
  std::unique_ptr<Coarsener<core2d::TriMesh>> coarsener;
  std::unique_ptr<core2d::DelaunaySwapper> swapper;
  std::unique_ptr<core2d::Enricher> enricher;
};

Stage coarsen_stage(TriMesh& mesh, Steppers& s, OperationObserver* obs) {
  return {"coarsen", [&mesh, &s, obs] { s.coarsener = std::make_unique<Coarsener<core2d::TriMesh>>(mesh, CoarseningOptions<core2d::TriMesh>{}, obs, "coarsen"); },
          [&s] { return s.coarsener->step(); }, [&s] { s.coarsener.reset(); }};
}
Stage swap_stage(TriMesh& mesh, Steppers& s, OperationObserver* obs) {
  return {"swap", [&mesh, &s, obs] { s.swapper = std::make_unique<core2d::DelaunaySwapper>(mesh, obs, "swap"); },
          [&s] { return s.swapper->step(); }, [&s] { s.swapper.reset(); }};
}
Stage enrich_stage(TriMesh& mesh, Steppers& s, OperationObserver* obs) {
  return {"enrich", [&mesh, &s, obs] { s.enricher = std::make_unique<core2d::Enricher>(mesh, core2d::EnrichmentOptions{}, obs, "enrich"); },
          [&s] { return s.enricher->step(); }, [&s] { s.enricher.reset(); }};
}

// Owns the steppers together with the staged driver.
class OwningStagedDriver : public StagedDriver {
public:
  using StagedDriver::StagedDriver;
  Steppers steppers;
  std::function<double(const core2d::Vec3&, int)> error;  // cylinder-channel: E at a point, time step
  bool rho_done = false;
};

// The cylinder-channel demo (paper section 4, figures 2-6): two Gaussian vortices advected
// downstream; per time step rho from eqs 1-4, then coarsen, swap, enrich (one pass).
constexpr double kChannelBase = 0.02, kChannelCore = 0.03;
constexpr int kChannelSteps = 20;

double channel_vorticity(const core2d::Vec3& p, int step) {
  const double speed = 1.4 / (kChannelSteps - 1);
  const core2d::Vec3 a(0.40 + speed * step, 0.25, 0.0), b(0.25 + speed * step, 0.15, 0.0);
  return std::exp(-(p - a).sqrnorm() / (kChannelCore * kChannelCore)) + std::exp(-(p - b).sqrnorm() / (kChannelCore * kChannelCore));
}

}  // namespace

bool App::load_demo(const std::string& name) {
  if (std::find(demo_names().begin(), demo_names().end(), name) == demo_names().end()) {
    std::string list;
    for (const std::string& n : demo_names()) list += (list.empty() ? "" : ", ") + n;
    error = "unknown demo '" + name + "' (available: " + list + ")";
    return false;
  }
  demo = name;
  file.clear();
  return restart();
}

bool App::load_file(const std::string& path) {
  demo.clear();
  file = path;
  return restart();
}

bool App::restart() {
  error.clear();
  driver.reset();
  mesh.reset();
  mesh3d.reset();
  id2vertex3d_.clear();
  vertices_mapped3d_ = 0;
  history = std::make_unique<EventHistory>();
  per_cycle.clear();
  done = false;
  running = false;
  steps = 0;
  ++mesh_version;
  try {
    DynamicCycleOptions<core2d::TriMesh> o;
    o.motion.scheme = params.scheme;
    o.motion.jacobi.relaxation = params.jacobi_eps;
    o.motion.elastic.poisson_ratio = params.elastic_nu;
    o.coarsen_sigma = params.coarsen_sigma;
    o.coarsen_angle_deg = params.coarsen_angle_deg;
    if (demo == "disk-in-duct" || demo == "rotating-ellipse") {
      const bool duct = demo == "disk-in-duct";
      core2d::MesherOptions m(0.2, 0.2);
      m.tag_size = {{4, duct ? 0.05 : 0.04}};
      m.rho_from_boundary = true;
      mesh = std::make_unique<TriMesh>(core2d::mesh_domain(core2d::builtin_domain(demo), m));
      BoundaryMotion motion;
      const int n = duct ? 7 : 6;
      if (duct) motion.set(4, TagMotion::translation_by(0.5, 0.0));
      else motion.set(4, TagMotion::rotation_by(M_PI / 2.0 / n, {0, 0, 0}));
      driver = std::make_unique<DynamicDriver>(*this, *mesh, motion, n, o, history.get());
    } else if (demo == "cylinder-channel") {
      mesh = std::make_unique<TriMesh>(
          core2d::mesh_domain(core2d::builtin_domain(demo), core2d::MesherOptions{kChannelBase, 0, true, {}}));
      const int field = mesh->add_field(FieldInfo{"vorticity", 1, TransferRule::Recompute});
      for (core2d::VertexHandle v : mesh->vertices()) mesh->field(v, field)[0] = channel_vorticity(mesh->point(v), 0);
      auto d = std::make_unique<OwningStagedDriver>(*this, *mesh, kChannelSteps);
      TriMesh& mref = *mesh;
      OwningStagedDriver* dp = d.get();
      d->begin_cycle = [dp](int) { dp->rho_done = false; };
      d->stages.push_back({"rho",
                           [] {},
                           [dp, &mref, field]() {
                             if (dp->rho_done) return StepStatus::Done;
                             dp->rho_done = true;
                             const int step = dp->cycle();
                             std::vector<double> e(mref.n_vertices(), 0.0);
                             for (core2d::VertexHandle v : mref.vertices()) {
                               e[static_cast<std::size_t>(v.idx())] = channel_vorticity(mref.point(v), step);
                               mref.field(v, field)[0] = e[static_cast<std::size_t>(v.idx())];
                             }
                             const ErrorStatistics st = error_statistics(mref, e);
                             const AdaptationParameters par;
                             for (core2d::VertexHandle v : mref.vertices())
                               mref.set_rho(v, adapted_density(kChannelBase, e[static_cast<std::size_t>(v.idx())], st, par));
                             mref.set_has_rho(true);
                             return StepStatus::Applied;
                           },
                           [] {}});
      d->stages.push_back(coarsen_stage(mref, d->steppers, history.get()));
      d->stages.push_back(swap_stage(mref, d->steppers, history.get()));
      d->stages.push_back(enrich_stage(mref, d->steppers, history.get()));
      driver = std::move(d);
    } else if (demo == "box3d") {
      mesh3d = std::make_unique<core3d::TetMesh>(make_box3d(params));
      driver = std::make_unique<Enrichment3DDriver>(*this, *mesh3d, enrichment_options_3d(params), history.get());
    } else if (demo == "sphere-in-box") {
      if (!(params.sphere_h >= 0.1 && params.sphere_h <= 1.0)) throw std::invalid_argument("sphere-in-box: H must be in [0.1, 1]");
      if (params.sphere_cycles < 1 || params.sphere_cycles > 5) throw std::invalid_argument("sphere-in-box: 1 to 5 cycles (the sphere reaches x = 3.25)");
      mesh3d = std::make_unique<core3d::TetMesh>(make_sphere_in_box(params));
      BoundaryMotion motion;
      motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));  // one diameter per cycle
      driver = std::make_unique<DynamicCycle3DDriver>(*this, *mesh3d, motion, params.sphere_cycles, params.sphere_h,
                                                      sphere_in_box_tag_size(params), history.get());
    } else if (!file.empty()) {
      std::vector<std::string> warnings;
      MeshData data = read_mesh(file, warnings);
      data.source = file;
      if (data.dim == 3) {
        mesh3d = std::make_unique<core3d::TetMesh>(core3d::TetMesh::from_data(data, warnings));
        prepare_file_rho_3d(*mesh3d, params);
        driver = std::make_unique<Enrichment3DDriver>(*this, *mesh3d, enrichment_options_3d(params), history.get());
      } else {
        mesh = std::make_unique<TriMesh>(TriMesh::from_data(data, warnings));
        const bool had_rho = mesh->has_rho();
        auto d = std::make_unique<OwningStagedDriver>(*this, *mesh, 1);
        TriMesh& mref = *mesh;
        OwningStagedDriver* dp = d.get();
        const double scale = params.file_rho_scale;
        d->stages.push_back(swap_stage(mref, d->steppers, history.get()));
        d->stages.push_back({"rho", [dp] { dp->rho_done = false; },
                             [dp, &mref, had_rho, scale]() {
                               if (dp->rho_done) return StepStatus::Done;
                               dp->rho_done = true;
                               if (!had_rho) {
                                 compute_boundary_density(mref);
                                 for (core2d::VertexHandle v : mref.vertices()) mref.set_rho(v, scale * mref.rho(v));
                               }
                               return StepStatus::Applied;
                             },
                             [] {}});
        d->stages.push_back(enrich_stage(mref, d->steppers, history.get()));
        driver = std::move(d);
      }
    } else {
      error = "nothing to show: give a demo name or a mesh file";
      return false;
    }
  } catch (const std::exception& e) {
    error = e.what();
    driver.reset();
    mesh.reset();
    mesh3d.reset();
    return false;
  }
  refresh_info();
  if (mesh3d) record_cycle_stat(*mesh3d, 0);
  else record_cycle_stat(*mesh, 0);
  return true;
}

void App::record_cycle_stat(const TriMesh& m, int cycle) {
  const MeshInfo i = core2d::mesh_info(m);
  per_cycle.push_back(CycleStat{cycle, i.min_angle_deg, i.max_angle_deg, i.elements});
}

void App::record_cycle_stat(const core3d::TetMesh& m, int cycle) {
  const MeshInfo i = core3d::mesh_info(m);
  per_cycle.push_back(CycleStat{cycle, i.min_dihedral_deg, i.max_dihedral_deg, i.elements});
}

void App::refresh_info() {
  const double inf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lo{{inf, inf, inf}}, hi{{-inf, -inf, -inf}};
  auto grow = [&](double x, double y, double z) {
    const double p[3] = {x, y, z};
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  };
  if (mesh) {
    info = core2d::mesh_info(*mesh);
    for (core2d::VertexHandle v : mesh->vertices()) grow(mesh->point(v)[0], mesh->point(v)[1], 0.0);
  } else if (mesh3d) {
    info = core3d::mesh_info(*mesh3d);
    for (const core3d::Point3& p : mesh3d->points()) grow(p[0], p[1], p[2]);
  }
  if (lo[0] <= hi[0]) {
    bbox_lo = lo;
    bbox_hi = hi;
  }
}

StepStatus App::raw_step() {
  if (!driver || done) return StepStatus::Done;
  history->current_cycle = driver->cycle() + 1;
  const long before = history->total();
  StepStatus s = StepStatus::Done;
  try {
    s = driver->step();
  } catch (const std::exception& e) {
    error = std::string("the driver stopped: ") + e.what();
    s = StepStatus::Done;
  }
  ++steps;
  ++mesh_version;
  if (s == StepStatus::Done) {
    done = true;
    running = false;
  }
  if (history->total() != before) resolve_last_event();
  return s;
}

namespace {

// The tetrahedra holding vertex v (a walk over the neighbours from its seed tetrahedron).
void tets_around_vertex(const core3d::TetMesh& m, int v, std::vector<int>& star) {
  star.clear();
  const int seed = m.vertex_tet(v);
  if (seed < 0 || m.is_deleted(seed)) return;
  star.push_back(seed);
  for (std::size_t i = 0; i < star.size(); ++i) {
    const std::array<int, 4>& tv = m.tet(star[i]);
    for (int k = 0; k < 4; ++k) {
      if (tv[static_cast<std::size_t>(k)] == v) continue;  // the face opposite v does not hold v
      const int n = m.neighbours(star[i])[static_cast<std::size_t>(k)];
      if (!core3d::is_tet(n) || std::find(star.begin(), star.end(), n) != star.end()) continue;
      star.push_back(n);
    }
  }
}

}  // namespace

void App::resolve_last_event_3d() {
  RecordedEvent& e = history->events().back();
  for (; vertices_mapped3d_ < mesh3d->n_vertices(); ++vertices_mapped3d_) {
    const int v = static_cast<int>(vertices_mapped3d_);
    id2vertex3d_[mesh3d->id(v)] = v;
  }
  auto find = [this](std::int64_t id) {
    const auto it = id2vertex3d_.find(id);
    return it == id2vertex3d_.end() ? -1 : it->second;
  };
  for (std::size_t k = 0; k < 4; ++k) {
    const int v = e.vertices[k] >= 0 ? find(e.vertices[k]) : -1;
    e.vertex_found[k] = v >= 0;
    if (v >= 0) e.vertex_xyz[k] = mesh3d->point(v);
  }
  if (e.cavity_stride == 4)
    for (std::size_t t = 0; t + 3 < e.cavity.size(); t += 4) {
      const int a = find(e.cavity[t]), b = find(e.cavity[t + 1]), c = find(e.cavity[t + 2]), d = find(e.cavity[t + 3]);
      if (a < 0 || b < 0 || c < 0 || d < 0) continue;
      for (int v : {a, b, c, d}) e.cavity_xyz.push_back(mesh3d->point(v));
    }
  if (e.cavity_xyz.empty()) {
    if (e.kind == OperationKind::BoundarySplit && e.applied() && e.vertex_found[2]) {
      // the split's tetrahedra: those around the new vertex
      std::vector<int> star;
      tets_around_vertex(*mesh3d, find(e.vertices[2]), star);
      for (int t : star)
        for (int v : mesh3d->tet(t)) e.cavity_xyz.push_back(mesh3d->point(v));
    } else if (e.vertex_found[0] && e.vertex_found[1] && e.vertex_found[2] && e.vertex_found[3]) {
      // a refused attempt on a tetrahedron (the enricher names its four corners)
      for (const auto& p : e.vertex_xyz) e.cavity_xyz.push_back(p);
    }
  }
  e.resolved = true;
}

void App::resolve_last_event() {
  if (history->events().empty()) return;
  if (mesh3d) {
    resolve_last_event_3d();
    return;
  }
  if (!mesh) return;
  RecordedEvent& e = history->events().back();
  std::unordered_map<std::int64_t, std::array<double, 2>> want;
  for (std::int64_t id : e.vertices)
    if (id >= 0) want[id] = {0, 0};
  for (std::int64_t id : e.cavity)
    if (id >= 0) want[id] = {0, 0};
  std::unordered_map<std::int64_t, bool> found;
  // Deleted vertices still hold their point and id until compaction: a collapse's removed vertex too.
  for (std::size_t i = 0; i < mesh->n_vertices(); ++i) {
    const core2d::VertexHandle v(static_cast<int>(i));
    auto it = want.find(mesh->id(v));
    if (it == want.end()) continue;
    if (found[it->first] && mesh->status(v).deleted()) continue;  // prefer a live vertex
    it->second = {mesh->point(v)[0], mesh->point(v)[1]};
    found[it->first] = true;
  }
  for (int k = 0; k < 4; ++k) {
    const std::int64_t id = e.vertices[static_cast<std::size_t>(k)];
    if (id >= 0 && found[id]) {
      e.vertex_xy[static_cast<std::size_t>(k)] = want[id];
      e.vertex_found[static_cast<std::size_t>(k)] = true;
    }
  }
  for (std::size_t t = 0; t + 2 < e.cavity.size(); t += 3) {
    if (!found[e.cavity[t]] || !found[e.cavity[t + 1]] || !found[e.cavity[t + 2]]) continue;
    for (int j = 0; j < 3; ++j) e.cavity_xy.push_back(want[e.cavity[t + static_cast<std::size_t>(j)]]);
  }
  if (e.kind == OperationKind::Collapse && e.cavity_xy.empty()) {
    // The collapse's triangles: those around the edge's live ends (after an applied collapse, the
    // ring of the surviving vertex).
    std::vector<int> seen;
    for (std::size_t i = 0; i < mesh->n_vertices(); ++i) {
      const core2d::VertexHandle v(static_cast<int>(i));
      if (mesh->status(v).deleted() || (mesh->id(v) != e.vertices[0] && mesh->id(v) != e.vertices[1])) continue;
      for (core2d::FaceHandle f : mesh->vf_range(v)) {
        if (std::find(seen.begin(), seen.end(), f.idx()) != seen.end()) continue;
        seen.push_back(f.idx());
        for (core2d::VertexHandle u : mesh->fv_range(f)) e.cavity_xy.push_back({mesh->point(u)[0], mesh->point(u)[1]});
      }
    }
  }
  e.resolved = true;
}

StepStatus App::step_op() {
  StepStatus s = raw_step();
  while (skip_refused && s == StepStatus::Refused) s = raw_step();
  refresh_info();
  return s;
}

long App::step_stage() {
  if (!driver) return 0;
  const long ended = driver->stages_ended();
  long n = 0;
  while (!done && driver->stages_ended() == ended) {
    raw_step();
    ++n;
  }
  refresh_info();
  return n;
}

long App::step_cycle() {
  if (!driver) return 0;
  const int c = driver->cycle();
  long n = 0;
  while (!done && driver->cycle() == c) {
    raw_step();
    ++n;
  }
  refresh_info();
  return n;
}

void App::run_word(const ScriptWord& w) {
  for (int i = 0; i < w.count && !done; ++i) {
    switch (w.unit) {
      case StepUnit::Op: step_op(); break;
      case StepUnit::Stage: step_stage(); break;
      case StepUnit::Cycle: step_cycle(); break;
    }
  }
}

void App::frame() {
  if (!running || done) return;
  for (int i = 0; i < std::max(1, ops_per_frame) && !done; ++i) {
    StepStatus s = raw_step();
    while (skip_refused && s == StepStatus::Refused) s = raw_step();
  }
  refresh_info();
}

const RecordedEvent* App::last_event() const {
  if (!history || history->events().empty()) return nullptr;
  return &history->events().back();
}

std::string App::status_line() const {
  if (!driver) return error.empty() ? "nothing loaded" : error;
  char buf[512];
  const RecordedEvent* e = last_event();
  const std::string what = e ? ("#" + std::to_string(e->index) + " " + e->describe() + " [" + e->stage + "]") : "no operation yet";
  std::snprintf(buf, sizeof buf, "%s\ncycle %d/%d, stage %s%s | swaps %zu, collapses %zu, insertions %zu, boundary splits %zu, sub-steps %zu, refused %zu",
                what.c_str(), std::min(driver->cycle() + 1, driver->n_cycles()), driver->n_cycles(), driver->stage_name().c_str(),
                driver->failed() ? " (move FAILED)" : "", history->applied(OperationKind::Swap),
                history->applied(OperationKind::Collapse), history->applied(OperationKind::Insertion),
                history->applied(OperationKind::BoundarySplit), history->applied(OperationKind::MoveSubstep), history->n_refused());
  return buf;
}

std::vector<std::string> App::field_names() const {
  std::vector<std::string> names;
  if (mesh)
    for (int i = 0; i < mesh->n_fields(); ++i) names.push_back(mesh->field_info(i).name);
  if (mesh3d)
    for (int i = 0; i < mesh3d->n_fields(); ++i) names.push_back(mesh3d->field_info(i).name);
  return names;
}

double App::tet_value(int t) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!mesh3d || t < 0 || t >= static_cast<int>(mesh3d->n_tet_slots()) || mesh3d->is_deleted(t)) return nan;
  const core3d::TetMesh& m = *mesh3d;
  const auto p = m.tet_points(t);
  const std::array<int, 4>& tv = m.tet(t);
  switch (color_by) {
    case ColorBy::MinAngle: return tetrahedron_quality(p[0], p[1], p[2], p[3]).min_dihedral_deg;
    case ColorBy::Shape: return tetrahedron_shape(p[0], p[1], p[2], p[3]);
    case ColorBy::SigmaMin: {
      const std::vector<double>* sigma = driver ? driver->sigma_min() : nullptr;
      const auto i = static_cast<std::size_t>(t);
      return (sigma && i < sigma->size()) ? (*sigma)[i] : 1.0;
    }
    case ColorBy::Rho: return 0.25 * (m.rho(tv[0]) + m.rho(tv[1]) + m.rho(tv[2]) + m.rho(tv[3]));
    case ColorBy::Field: {
      if (field_index < 0 || field_index >= m.n_fields()) return nan;
      double s = 0;
      for (int v : tv) s += 0.25 * m.field(v, field_index, 0);
      return s;
    }
  }
  return nan;
}

std::vector<double> App::tet_values(double& lo, double& hi) const {
  std::vector<double> values;
  value_range(lo, hi);
  if (!mesh3d) return values;
  values.resize(mesh3d->n_tet_slots());
  for (int t = 0; t < static_cast<int>(values.size()); ++t) values[static_cast<std::size_t>(t)] = tet_value(t);
  return values;
}

void App::value_range(double& lo, double& hi) const {
  lo = 0;
  hi = 1;
  if (mesh) {
    face_values(lo, hi);
    return;
  }
  if (!mesh3d) return;
  switch (color_by) {
    case ColorBy::MinAngle: hi = 70.5287793655; return;  // the regular tetrahedron's dihedral angle, acos(1/3)
    case ColorBy::Shape:
    case ColorBy::SigmaMin: return;
    case ColorBy::Rho:
    case ColorBy::Field: break;
  }
  // rho and fields: the range of the per-tetrahedron means lies within that of the vertex values
  const core3d::TetMesh& m = *mesh3d;
  const int field = (color_by == ColorBy::Field && field_index >= 0 && field_index < m.n_fields()) ? field_index : -1;
  if (color_by == ColorBy::Field && field < 0) return;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (int v = 0; v < static_cast<int>(m.n_vertices()); ++v) {
    if (m.vertex_tet(v) < 0) continue;
    const double x = field >= 0 ? m.field(v, field, 0) : m.rho(v);
    vmin = std::min(vmin, x);
    vmax = std::max(vmax, x);
  }
  if (vmin <= vmax) {
    lo = vmin;
    hi = vmax > vmin ? vmax : vmin + 1.0;
  }
}

double App::clip_value() const {
  const auto a = static_cast<std::size_t>(std::clamp(view3d.clip_axis, 0, 2));
  return bbox_lo[a] + std::clamp(view3d.clip_fraction, 0.0, 1.0) * (bbox_hi[a] - bbox_lo[a]);
}

std::vector<double> App::face_values(double& lo, double& hi) const {
  std::vector<double> values;
  lo = 0;
  hi = 1;
  if (!mesh) return values;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  values.assign(mesh->n_faces(), nan);
  const std::vector<double>* sigma = (color_by == ColorBy::SigmaMin && driver) ? driver->sigma_min() : nullptr;
  const int field = (color_by == ColorBy::Field && field_index >= 0 && field_index < mesh->n_fields()) ? field_index : -1;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (core2d::FaceHandle f : mesh->faces()) {
    Point3 p[3];
    double rho = 0, fv = 0;
    int k = 0;
    for (core2d::VertexHandle v : mesh->fv_range(f)) {
      const auto& q = mesh->point(v);
      p[k++] = {q[0], q[1], q[2]};
      rho += mesh->rho(v) / 3.0;
      if (field >= 0) fv += mesh->field(v, field)[0] / 3.0;
    }
    double value = nan;
    switch (color_by) {
      case ColorBy::MinAngle: value = triangle_quality(p[0], p[1], p[2]).min_angle_deg; break;
      case ColorBy::Shape: value = triangle_shape(p[0], p[1], p[2]); break;
      case ColorBy::SigmaMin: {
        const auto i = static_cast<std::size_t>(f.idx());
        value = (sigma && i < sigma->size()) ? (*sigma)[i] : 1.0;
        break;
      }
      case ColorBy::Rho: value = rho; break;
      case ColorBy::Field: value = field >= 0 ? fv : nan; break;
    }
    values[static_cast<std::size_t>(f.idx())] = value;
    if (value == value) {
      vmin = std::min(vmin, value);
      vmax = std::max(vmax, value);
    }
  }
  switch (color_by) {
    case ColorBy::MinAngle: lo = 0; hi = 60; break;
    case ColorBy::Shape:
    case ColorBy::SigmaMin: lo = 0; hi = 1; break;
    case ColorBy::Rho:
    case ColorBy::Field:
      if (vmin <= vmax) {
        lo = vmin;
        hi = vmax > vmin ? vmax : vmin + 1.0;
      }
      break;
  }
  return values;
}

}  // namespace evomesh::viewer
