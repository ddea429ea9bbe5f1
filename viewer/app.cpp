#include "viewer/app.h"

#include "common/element_quality.h"
#include "core2d/mesh_info.h"
#include "core3d/mesh_info.h"
#include "apps/mesh_file.h"
#include "viewer/actions.h"
#include "viewer/runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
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
    case ColorBy::Region: return "region";
    case ColorBy::Tag: return "boundary tag";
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

Rgb category_color(int rank) {
  static const Rgb palette[10] = {{0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
                                  {0.55f, 0.34f, 0.29f}, {0.09f, 0.75f, 0.81f}, {0.58f, 0.40f, 0.74f}, {0.74f, 0.74f, 0.13f},
                                  {0.40f, 0.76f, 0.98f}, {0.99f, 0.75f, 0.44f}};
  return palette[((rank % 10) + 10) % 10];
}

std::string LegendEntry::label() const { return name.empty() ? std::to_string(number) : std::to_string(number) + " " + name; }

const std::vector<std::string>& action_names() {
  static const std::vector<std::string> names = {"view", "swap", "coarsen", "refine", "adapt", "move"};
  return names;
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

std::string RecordedEvent::operation_name(int dim) const {
  const bool sliver_stage = stage == "sliver" || stage == "slivers";
  if (dim == 3) {
    switch (kind) {
      case OperationKind::Swap: return vertices[2] >= 0 ? "sliver removal: 2-3 face swap" : "sliver removal: edge removal";
      case OperationKind::Insertion: return sliver_stage ? "sliver removal: insertion" : "insertion";
      case OperationKind::Smooth: return "sliver removal: smoothing";
      case OperationKind::Collapse: return "edge collapse";
      case OperationKind::BoundarySplit: return "boundary split";
      case OperationKind::MoveSubstep: return "movement sub-step";
    }
  }
  switch (kind) {
    case OperationKind::Swap: return "Delaunay swap";
    case OperationKind::Collapse: return "edge collapse";
    case OperationKind::Insertion: return "insertion";
    case OperationKind::BoundarySplit: return "boundary split";
    case OperationKind::MoveSubstep: return "movement sub-step";
    case OperationKind::Smooth: return "smoothing";
  }
  return to_string(kind);
}

std::string RecordedEvent::describe(int dim) const {
  std::string s = operation_name(dim);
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

bool App::load_demo(const std::string& name) {
  if (std::find(demo_names().begin(), demo_names().end(), name) == demo_names().end()) {
    std::string list;
    for (const std::string& n : demo_names()) list += (list.empty() ? "" : ", ") + n;
    error = "unknown demo '" + name + "' (available: " + list + ")";
    return false;
  }
  demo = name;
  file.clear();
  if (!restart()) return false;
  if (auto_view && demo == "sphere-in-box") {  // the moving body is inside the box: cut through it
    view3d.clip = true;
    view3d.clip_axis = 1;
    view3d.clip_fraction = 0.5;
  }
  return true;
}

bool App::load_file(const std::string& path, const std::string& action_name, const std::vector<std::string>& options) {
  demo.clear();
  file = path;
  action = action_name;
  action_options = options;
  return restart();
}

bool App::restart() {
  error.clear();
  error_status = 0;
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
    build_run(*this);
  } catch (const InputError& e) {
    error = e.what();
    error_status = 1;
  } catch (const std::exception& e) {
    error = e.what();
    error_status = demo.empty() ? 1 : 2;
  }
  if (!error.empty()) {
    driver.reset();
    mesh.reset();
    mesh3d.reset();
    return false;
  }
  refresh_info();
  if (mesh3d) record_cycle_stat(*mesh3d, 0);
  else record_cycle_stat(*mesh, 0);
  if (!demo.empty()) return true;
  done = action == "view";
  return action == "view" || start_action(action, action_options);
}

bool App::start_action(const std::string& name, const std::vector<std::string>& options) {
  if (!mesh && !mesh3d) {
    error = "no mesh is loaded";
    error_status = 1;
    return false;
  }
  std::unique_ptr<Driver> next;
  try {
    if (name == "view") next = std::make_unique<ViewDriver>();
    else next = make_action_driver(*this, name, options);
  } catch (const InputError& e) {
    error = e.what();
    error_status = 1;
    return false;
  } catch (const std::exception& e) {
    error = e.what();
    error_status = 2;
    return false;
  }
  error.clear();
  error_status = 0;
  driver = std::move(next);
  if (demo.empty()) {
    action = name;
    action_options = options;
  }
  id2vertex3d_.clear();
  vertices_mapped3d_ = 0;
  per_cycle.clear();
  done = name == "view";
  running = false;
  steps = 0;
  ++mesh_version;
  refresh_info();
  if (mesh3d) record_cycle_stat(*mesh3d, 0);
  else record_cycle_stat(*mesh, 0);
  if (auto_view && mesh3d && name == "move") {
    // the moving tag's faces: the clipping plane through their middle, normal to y
    const int tag = [&] {
      for (std::size_t i = 0; i + 1 < options.size(); ++i)
        if (options[i] == "--tag")
          for (const int t : facet_tags())
            if (std::to_string(t) == options[i + 1] || tag_name(t) == options[i + 1]) return t;
      return -1;
    }();
    double lo = 1e300, hi = -1e300;
    for (const core3d::BoundaryFace& f : mesh3d->boundary_faces())
      if (f.tag == tag && f.tet >= 0 && !mesh3d->is_deleted(f.tet))
        for (int v : f.v) {
          lo = std::min(lo, mesh3d->point(v)[1]);
          hi = std::max(hi, mesh3d->point(v)[1]);
        }
    const double extent = bbox_hi[1] - bbox_lo[1];
    if (lo <= hi && extent > 0) {
      view3d.clip = true;
      view3d.clip_axis = 1;
      view3d.clip_fraction = std::clamp((0.5 * (lo + hi) - bbox_lo[1]) / extent, 0.0, 1.0);
    }
  }
  return true;
}

bool App::save(const std::string& path) {
  if (!mesh && !mesh3d) {
    error = "nothing to save: no mesh is loaded";
    return false;
  }
  try {
    app::AnyMesh any;
    any.dim = dim();
    if (mesh3d) any.tet = *mesh3d;
    else any.tri = *mesh;
    app::save_mesh(path, any, WriteOptions{});
  } catch (const std::exception& e) {
    error = std::string("cannot save ") + path + ": " + e.what();
    return false;
  }
  return true;
}

std::vector<int> App::regions() const {
  std::set<int> r;
  if (mesh)
    for (core2d::FaceHandle f : mesh->faces()) r.insert(mesh->region(f));
  if (mesh3d)
    for (int t = 0; t < static_cast<int>(mesh3d->n_tet_slots()); ++t)
      if (!mesh3d->is_deleted(t)) r.insert(mesh3d->region(t));
  return {r.begin(), r.end()};
}

std::vector<int> App::facet_tags() const {
  std::set<int> tags;
  if (mesh) mesh->for_each_constrained_facet([&](const auto&, int tag) { tags.insert(tag); });
  if (mesh3d) mesh3d->for_each_constrained_facet([&](const auto&, int tag) { tags.insert(tag); });
  return {tags.begin(), tags.end()};
}

std::string App::tag_name(int number) const {
  const std::map<int, std::string>* names = mesh ? &mesh->tag_names() : mesh3d ? &mesh3d->tag_names() : nullptr;
  if (!names) return "";
  const auto it = names->find(number);
  return it == names->end() ? "" : it->second;
}

std::vector<LegendEntry> App::legend() const {
  std::vector<LegendEntry> entries;
  if (!mesh && !mesh3d) return entries;
  if (color_by == ColorBy::Region || (mesh3d && color_by == ColorBy::Tag)) {
    std::map<int, std::size_t> count;
    if (mesh)
      for (core2d::FaceHandle f : mesh->faces()) ++count[mesh->region(f)];
    if (mesh3d)
      for (int t = 0; t < static_cast<int>(mesh3d->n_tet_slots()); ++t)
        if (!mesh3d->is_deleted(t)) ++count[mesh3d->region(t)];
    int rank = 0;
    for (const auto& [r, n] : count) entries.push_back(LegendEntry{true, r, tag_name(r), category_color(rank++), n});
  }
  const bool tags = color_by == ColorBy::Tag || (mesh3d && view3d.surface_by_tag && color_by != ColorBy::Region);
  if (tags) {
    std::map<int, std::size_t> count;
    if (mesh) mesh->for_each_constrained_facet([&](const auto&, int tag) { ++count[tag]; });
    if (mesh3d) mesh3d->for_each_constrained_facet([&](const auto&, int tag) { ++count[tag]; });
    int rank = 0;
    for (const auto& [t, n] : count) entries.push_back(LegendEntry{false, t, tag_name(t), mesh3d ? tag_color(t) : category_color(rank++), n});
  }
  return entries;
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
  char buf[768];
  const RecordedEvent* e = last_event();
  if (!e && action == "view" && demo.empty()) {
    std::snprintf(buf, sizeof buf, "%s as it is: %zu %s, %zu vertices, %zu regions, %zu tags\n"
                  "view mode: nothing changes until an action is chosen (the panel, or --action swap|coarsen|refine|adapt|move)",
                  file.c_str(), info.elements, dim() == 3 ? "tetrahedra" : "triangles", info.vertices, regions().size(), facet_tags().size());
    return buf;
  }
  // The operation shown and its own stage; the stage the driver goes on with when it differs (a
  // core driver crosses into its next stage within the call that ends one).
  const std::string what = e ? ("#" + std::to_string(e->index) + " " + e->describe(dim()) + " [stage " + e->stage + "]") : "no operation yet";
  const std::string next = driver->stage_name();
  const std::string stage = !e ? "stage " + next : next == e->stage ? "stage " + next : "next: stage " + next;
  std::snprintf(buf, sizeof buf, "%s\n%s%scycle %d/%d, %s%s | swaps %zu, collapses %zu, insertions %zu, boundary splits %zu, sub-steps %zu, refused %zu",
                what.c_str(), demo.empty() ? action.c_str() : "", demo.empty() ? ": " : "", std::min(driver->cycle() + 1, std::max(1, driver->n_cycles())),
                std::max(1, driver->n_cycles()), stage.c_str(),
                driver->failed() ? " (move FAILED)" : "", history->applied(OperationKind::Swap),
                history->applied(OperationKind::Collapse), history->applied(OperationKind::Insertion),
                history->applied(OperationKind::BoundarySplit), history->applied(OperationKind::MoveSubstep), history->n_refused());
  return buf;
}

namespace {

// What a field shows at one vertex or element: its value, or the magnitude of a vector (2D vectors
// are stored with z = 0, so their magnitude is that of their two components).
template <class Get>
double shown_value(int components, Get get) {
  if (components <= 1) return get(0);
  double s = 0;
  for (int c = 0; c < std::min(components, 3); ++c) s += get(c) * get(c);
  return std::sqrt(s);
}

template <class Mesh>
double vertex_field_value(const Mesh& m, int v, const FieldChoice& f) {
  return shown_value(f.components, [&](int c) { return m.field(v, f.index, c); });
}

template <class Mesh>
double element_field_value(const Mesh& m, int e, const FieldChoice& f) {
  return shown_value(f.components, [&](int c) { return m.element_field(e, f.index, c); });
}

// The vertex fields a user sees: all but the library's own (FieldInfo::internal, the cycle's
// reference positions), in the mesh's order.
template <class Mesh>
std::vector<int> shown_vertex_fields(const Mesh& m) {
  std::vector<int> shown;
  for (int i = 0; i < m.n_fields(); ++i)
    if (!m.field_info(i).internal) shown.push_back(i);
  return shown;
}

template <class Mesh>
void append_field_names(const Mesh& m, std::vector<std::string>& names) {
  for (int i : shown_vertex_fields(m)) names.push_back(m.field_info(i).name);
  for (int i = 0; i < m.n_element_fields(); ++i) names.push_back(m.element_field_info(i).name + kElementFieldMark);
}

template <class Mesh>
FieldChoice field_choice(const Mesh& m, int entry) {
  FieldChoice f;
  const std::vector<int> shown = shown_vertex_fields(m);
  const int n_vertex = static_cast<int>(shown.size()), n_element = m.n_element_fields();
  if (entry >= 0 && entry < n_vertex) {
    f.index = shown[static_cast<std::size_t>(entry)];
    f.components = m.field_info(f.index).components;
  } else if (entry >= n_vertex && entry < n_vertex + n_element) {
    f.element = true;
    f.index = entry - n_vertex;
    f.components = m.element_field_info(f.index).components;
  }
  return f;
}

}  // namespace

std::vector<std::string> App::field_names() const {
  std::vector<std::string> names;
  if (mesh) append_field_names(*mesh, names);
  if (mesh3d) append_field_names(*mesh3d, names);
  return names;
}

FieldChoice App::chosen_field() const {
  if (mesh) return field_choice(*mesh, field_index);
  if (mesh3d) return field_choice(*mesh3d, field_index);
  return {};
}

bool App::select_field(const std::string& name) {
  const std::vector<std::string> names = field_names();
  for (const std::string& want : {name, name + kElementFieldMark}) {
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end()) continue;
    field_index = static_cast<int>(it - names.begin());
    return true;
  }
  return false;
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
    case ColorBy::Region:
    case ColorBy::Tag: return m.region(t);
    case ColorBy::Field: {
      const FieldChoice f = chosen_field();
      if (!f.valid()) return nan;
      if (f.element) return element_field_value(m, t, f);
      double s = 0;
      for (int v : tv) s += 0.25 * vertex_field_value(m, v, f);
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
    case ColorBy::SigmaMin:
    case ColorBy::Region:
    case ColorBy::Tag: return;
    case ColorBy::Rho:
    case ColorBy::Field: break;
  }
  // rho and vertex fields: the range of the per-tetrahedron means lies within that of the vertex
  // values; an element field: the range of its values over the live tetrahedra
  const core3d::TetMesh& m = *mesh3d;
  const FieldChoice field = color_by == ColorBy::Field ? chosen_field() : FieldChoice{};
  if (color_by == ColorBy::Field && !field.valid()) return;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  auto grow = [&](double x) {
    vmin = std::min(vmin, x);
    vmax = std::max(vmax, x);
  };
  if (field.valid() && field.element) {
    for (int t = 0; t < static_cast<int>(m.n_tet_slots()); ++t)
      if (!m.is_deleted(t)) grow(element_field_value(m, t, field));
  } else {
    for (int v = 0; v < static_cast<int>(m.n_vertices()); ++v)
      if (m.vertex_tet(v) >= 0) grow(field.valid() ? vertex_field_value(m, v, field) : m.rho(v));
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
  const FieldChoice field = color_by == ColorBy::Field ? chosen_field() : FieldChoice{};
  const bool vertex_field = field.valid() && !field.element;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (core2d::FaceHandle f : mesh->faces()) {
    Point3 p[3];
    double rho = 0, fv = 0;
    int k = 0;
    for (core2d::VertexHandle v : mesh->fv_range(f)) {
      const auto& q = mesh->point(v);
      p[k++] = {q[0], q[1], q[2]};
      rho += mesh->rho(v) / 3.0;
      if (vertex_field) fv += vertex_field_value(*mesh, v.idx(), field) / 3.0;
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
      case ColorBy::Field: value = !field.valid() ? nan : field.element ? element_field_value(*mesh, f.idx(), field) : fv; break;
      case ColorBy::Region:
      case ColorBy::Tag: value = mesh->region(f); break;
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
    case ColorBy::SigmaMin:
    case ColorBy::Region:
    case ColorBy::Tag: lo = 0; hi = 1; break;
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
