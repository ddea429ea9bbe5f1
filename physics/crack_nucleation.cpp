#include "physics/crack_nucleation.h"

#include "common/error.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/planar_domain.h"
#include "core2d/static_adaptation.h"
#include "physics/slab_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace evomesh::physics {

using core2d::TriMesh;
using core2d::VertexHandle;

namespace {

constexpr const char* kSurfaceMotion = "surface_motion";
constexpr const char* kTargetSize = "target_size";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The field `name` with `components` components, added with `rule` when the mesh has none.
int ensure_field(TriMesh& mesh, const std::string& name, int components, TransferRule rule) {
  const int field = mesh.find_field(name);
  return field >= 0 ? field : mesh.add_field(FieldInfo{name, components, rule});
}

}  // namespace

double CrackNucleationOptions::critical_wavenumber() const { return physics::critical_wavenumber(diffusion, young, poisson, stress); }

double CrackNucleationOptions::strain() const { return stress * (1.0 - poisson * poisson) / young; }

TriMesh make_crack_bar(const CrackNucleationOptions& o) {
  EVOMESH_ASSERT(o.length > 0 && o.height > 0 && o.width > 0 && o.depth >= 0 && o.depth < o.height);
  EVOMESH_ASSERT(o.far_size > 0 && o.surface_size > 0);
  using core2d::Vec3;
  auto top = [&](double x) {
    const double s = (x - 0.5 * o.length) / o.width;
    return o.height - o.depth * std::exp(-s * s);
  };
  core2d::PlanarDomain domain;
  domain.name = "crack-bar";
  domain.default_size = o.far_size;
  domain.tag_names = {{SlabLeft, "left"}, {SlabRight, "right"}, {SlabBottom, "bottom"}, {SlabTop, "top"}};
  auto segment = [](int tag, Vec3 a, Vec3 b) {
    core2d::DomainPiece piece;
    piece.tag = tag;
    piece.kind = core2d::CurveKind::Segment;
    piece.a = a;
    piece.b = b;
    return piece;
  };
  core2d::DomainPiece surface;
  surface.tag = SlabTop;
  surface.kind = core2d::CurveKind::Polyline;
  const int samples = std::max(1000, static_cast<int>(std::ceil(40.0 * o.length / std::min(o.width, o.surface_size))));
  for (int i = 0; i <= samples; ++i) {  // right to left: the outer loop runs counter-clockwise
    const double x = i == samples ? 0.0 : o.length * (1.0 - static_cast<double>(i) / samples);
    surface.samples.emplace_back(x, top(x), 0.0);
  }
  domain.loops.push_back({segment(SlabBottom, Vec3(0, 0, 0), Vec3(o.length, 0, 0)),
                          segment(SlabRight, Vec3(o.length, 0, 0), Vec3(o.length, top(o.length), 0)), surface,
                          segment(SlabLeft, Vec3(0, top(0.0), 0), Vec3(0, 0, 0))});
  core2d::MesherOptions mesher(o.far_size, o.far_size);
  mesher.tag_size = {{SlabTop, o.surface_size}};
  mesher.rho_from_boundary = true;  // graded from the fine top to the coarse bulk (section 3)
  return core2d::mesh_domain(domain, mesher);
}

ElasticityOptions crack_elasticity(const CrackNucleationOptions& o) {
  ElasticityOptions e;
  e.young = o.young;
  e.poisson = o.poisson;
  const double pull = 0.5 * o.strain() * o.length;  // each side outwards: the bar stretched by eps L
  e.boundary[SlabLeft] = ElasticBoundaryCondition::roller(pull);
  e.boundary[SlabRight] = ElasticBoundaryCondition::roller(pull);
  e.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  return e;
}

int write_target_size(TriMesh& mesh, const ElasticSolution& solution, const CrackNucleationOptions& o) {
  EVOMESH_ASSERT(solution.vertex_energy_density.size() >= mesh.n_vertex_slots());
  // MoveWithVertex: a vertex's size moves with it (Interpolate would re-sample the field of space at
  // the moved position: a tip vertex moved into the solid would take the bulk's size)
  const int field = ensure_field(mesh, kTargetSize, 1, TransferRule::MoveWithVertex);
  const std::vector<VertexHandle> chain = boundary_chain(mesh, SlabTop);
  EVOMESH_ASSERT_MSG(!chain.empty(), "the top is one open chain");
  const std::vector<Point3> points = chain_points(mesh, chain);
  const std::vector<double> kappa = chain_curvature(points, o.diffusion);
  const std::vector<double>& w = solution.vertex_energy_density;
  // eqs (1)-(4) with E = w: the dual-area statistics of w over the bar
  const ErrorStatistics stats = error_statistics(mesh, w);
  // At the surface: the shape resolved (at most curvature_size radians of turning per edge), then
  // refined by eq (2) where w is high, never coarsened (a surface vertex keeps what its shape needs).
  std::vector<double> surface(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const double shape = std::abs(kappa[i]) > 0.0 ? std::min(o.surface_size, o.curvature_size / std::abs(kappa[i])) : o.surface_size;
    surface[i] = std::min(shape, adapted_density(shape, w[at(chain[i].idx())], stats, o.energy));
  }
  // Everywhere: the bulk's far_size by eqs (1)-(4), and no more than the surface's size grown by
  // (gradation - 1) per unit of EUCLIDEAN distance. The gradation bound of the cycle's rho stage
  // runs along the mesh's edges, whose paths depend on the mesh; taken here in the plane, the sizes
  // depend on the surface and w alone, and a mesh that already fits them is left alone.
  for (VertexHandle v : mesh.vertices()) {
    const Point3 p = mesh.position(v.idx());
    double rho = adapted_density(o.far_size, w[at(v.idx())], stats, o.energy);
    for (std::size_t i = 0; i < chain.size(); ++i) rho = std::min(rho, surface[i] + (o.gradation - 1.0) * norm(sub(p, points[i])));
    mesh.field(v, field)[0] = rho;
  }
  return field;
}

int write_surface_motion(TriMesh& mesh, const std::vector<VertexHandle>& chain, const std::vector<Point3>& displacement,
                         const std::string& name) {
  const int field = write_chain_displacement(mesh, chain, displacement, name);
  const Point3 first = mesh.position(chain.front().idx()), last = mesh.position(chain.back().idx());
  for (core2d::EdgeHandle e : mesh.edges()) {
    const int tag = mesh.tag(e);
    if (!mesh.is_boundary(e) || (tag != SlabLeft && tag != SlabRight)) continue;
    for (int side = 0; side < 2; ++side) {
      const VertexHandle v = mesh.to_vertex_handle(mesh.halfedge_handle(e, side));
      if (v == chain.front() || v == chain.back()) continue;  // a top corner: the chain's own move
      const Point3 p = mesh.position(v.idx());
      // the wall's top corner: the chain end on the same side
      const bool left = std::abs(p[0] - first[0]) <= std::abs(p[0] - last[0]);
      const Point3& corner = left ? first : last;
      const double dy = (left ? displacement.front() : displacement.back())[1];
      mesh.field(v, field) = core2d::Vec3(0.0, dy * p[1] / corner[1], 0.0);
    }
  }
  return field;
}

BoundaryMotion crack_motion(const std::string& name) {
  BoundaryMotion motion;
  motion.set(SlabTop, TagMotion::from_field(name));
  motion.set(SlabLeft, TagMotion::from_field(name).slide());
  motion.set(SlabRight, TagMotion::from_field(name).slide());
  return motion;
}

CrackState measure_crack(const TriMesh& mesh, const CrackNucleationOptions& o, const ElasticSolution* solution) {
  CrackState s;
  const std::vector<VertexHandle> chain = boundary_chain(mesh, SlabTop);
  EVOMESH_ASSERT_MSG(chain.size() >= 3, "the top is one open chain");
  const std::vector<Point3> points = chain_points(mesh, chain);
  const std::vector<double> kappa = chain_curvature(points, o.diffusion);
  s.level = o.height;
  std::size_t tip = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (points[i][1] < points[tip][1]) tip = i;
  s.tip = points[tip];
  s.depth = s.level - s.tip[1];
  s.tip_curvature = kappa[tip];
  s.tip_radius = kappa[tip] != 0.0 ? 1.0 / std::abs(kappa[tip]) : std::numeric_limits<double>::infinity();
  const double before = tip > 0 ? norm(sub(points[tip], points[tip - 1])) : 0.0;
  const double after = tip + 1 < points.size() ? norm(sub(points[tip + 1], points[tip])) : 0.0;
  s.tip_edge = (tip > 0 && tip + 1 < points.size()) ? 0.5 * (before + after) : before + after;
  s.surface_vertices = chain.size();
  if (solution) {
    s.tip_energy_density = solution->vertex_energy_density[at(chain[tip].idx())];
    for (VertexHandle v : mesh.vertices()) s.max_energy_density = std::max(s.max_energy_density, solution->vertex_energy_density[at(v.idx())]);
  }
  std::size_t near = 0, far = 0;
  double near_area = 0.0, far_area = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.n_element_slots()); ++f) {
    if (!mesh.is_element_live(f)) continue;
    ++s.elements;
    Point3 centroid{0, 0, 0};
    for (int v : mesh.element_vertices(f)) centroid = add(centroid, times(1.0 / 3.0, mesh.position(v)));
    const double distance = norm(sub(centroid, s.tip)), area = mesh.element_measure(f);
    if (distance < o.width) {
      ++near;
      near_area += area;
    } else if (distance > o.height) {
      ++far;
      far_area += area;
    }
  }
  s.near_density = near_area > 0 ? static_cast<double>(near) / near_area : 0.0;
  s.far_density = far_area > 0 ? static_cast<double>(far) / far_area : 0.0;
  s.tip_density_ratio = s.far_density > 0 ? s.near_density / s.far_density : 0.0;
  return s;
}

double surface_step_ratio(const std::vector<Point3>& chain, const std::vector<Point3>& displacement) {
  EVOMESH_ASSERT(chain.size() == displacement.size() && chain.size() >= 2);
  double ratio = 0.0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const double before = i > 0 ? norm(sub(chain[i], chain[i - 1])) : std::numeric_limits<double>::infinity();
    const double after = i + 1 < chain.size() ? norm(sub(chain[i + 1], chain[i])) : std::numeric_limits<double>::infinity();
    ratio = std::max(ratio, norm(displacement[i]) / std::min(before, after));
  }
  return ratio;
}

double chain_area_change(const std::vector<Point3>& chain, const std::vector<Point3>& displacement, const SurfaceDiffusionOptions& o) {
  // The solid's area under the chain down to two fixed points one chain length down its end walls
  // (the chain runs with the solid on its right: the polygon is clockwise).
  double span = 0.0;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) span += norm(sub(chain[i + 1], chain[i]));
  const Point3 below_start = sub(chain.front(), times(span, o.start_wall)), below_end = sub(chain.back(), times(span, o.end_wall));
  auto area = [&](const std::vector<Point3>& top) {
    std::vector<Point3> polygon(top);
    polygon.push_back(below_end);
    polygon.push_back(below_start);
    double twice = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point3& a = polygon[i];
      const Point3& b = polygon[(i + 1) % polygon.size()];
      twice += a[0] * b[1] - a[1] * b[0];
    }
    return -0.5 * twice;
  };
  std::vector<Point3> moved(chain);
  for (std::size_t i = 0; i < chain.size(); ++i) moved[i] = add(chain[i], displacement[i]);
  return area(moved) - area(chain);
}

SurfaceMove extrapolated_surface_step(const TriMesh& mesh, const std::vector<VertexHandle>& chain, const SurfaceDiffusionStep& full,
                                      const ElasticSolution& solution, double dt, const CrackNucleationOptions& o,
                                      const ElasticityOptions& elasticity) {
  const std::vector<Point3> points = chain_points(mesh, chain);
  const std::vector<double> w = chain_values(solution.vertex_energy_density, chain);
  const SurfaceDiffusionStep first = surface_diffusion_step(points, w, 0.5 * dt, o.diffusion);
  // The bar at the half step: only the chain's vertices move (by less than max_step_ratio / 2 of
  // their edges), then w there.
  TriMesh half = mesh;
  std::vector<Point3> middle(points.size());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    middle[i] = add(points[i], first.displacement[i]);
    half.set_position(chain[i].idx(), middle[i]);
  }
  SurfaceMove move;
  for (VertexHandle v : chain)
    for (core2d::FaceHandle f : half.vf_range(v))
      if (!(half.element_measure(f.idx()) > 0.0)) {
        move.valid = false;  // the half step would invert a triangle: the caller shortens dt
        return move;
      }
  const ElasticSolution at_half = solve_elasticity(half, elasticity);
  EVOMESH_ASSERT_MSG(at_half.status == ElasticityStatus::Solved, "the rollers hold the bar");
  const SurfaceDiffusionStep second = surface_diffusion_step(middle, chain_values(at_half.vertex_energy_density, chain), 0.5 * dt, o.diffusion);
  move.displacement.resize(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    // 2 (X + d_1 + d_2) - (X + d_full) - X
    const Point3 two_halves = add(first.displacement[i], second.displacement[i]);
    move.displacement[i] = sub(times(2.0, two_halves), full.displacement[i]);
  }
  return move;
}

const char* to_string(CrackStop stop) {
  switch (stop) {
    case CrackStop::Running: return "running";
    case CrackStop::Time: return "end time";
    case CrackStop::TipResolution: return "tip radius below the mesh's resolution";
    case CrackStop::Steps: return "step limit";
    case CrackStop::MoveFailed: return "move failed";
  }
  return "?";
}

CrackNucleation::CrackNucleation(const CrackNucleationOptions& options, OperationObserver* observer, CycleListener<TriMesh>* listener)
    : CrackNucleation(make_crack_bar(options), options, observer, listener) {}

CrackNucleation::CrackNucleation(TriMesh mesh, const CrackNucleationOptions& options, OperationObserver* observer,
                                 CycleListener<TriMesh>* listener)
    : options_(options), observer_(observer), listener_(listener), mesh_(std::move(mesh)), elasticity_(crack_elasticity(options)) {
  EVOMESH_ASSERT(options_.max_time_step > 0 && options_.max_step_ratio > 0 && options_.end_time >= 0);
  // The initial adaptation: the sizes of the initial solution, reached by a cycle with nothing moved.
  solve();
  write_target_size(mesh_, solution_, options_);
  const std::vector<VertexHandle> chain = boundary_chain(mesh_, SlabTop);
  EVOMESH_ASSERT_MSG(!chain.empty(), "the bar's top (tag 4) is one open chain");
  write_surface_motion(mesh_, chain, std::vector<Point3>(chain.size(), Point3{0, 0, 0}), kSurfaceMotion);
  DynamicCycle<TriMesh> cycle(mesh_, crack_motion(kSurfaceMotion), 1, cycle_options(2), observer_, listener_);
  const bool adapted = cycle.run();
  EVOMESH_ASSERT_MSG(adapted, "a cycle with nothing moved cannot fail its move");
  solve();
  record_fields();
  initial_ = state_ = measure_crack(mesh_, options_, &solution_);
  stop_ = stop_rule(0);
}

DynamicCycleOptions<TriMesh> CrackNucleation::cycle_options(int settle_rounds) const {
  DynamicCycleOptions<TriMesh> o = options_.cycle;
  o.rho.source = DensitySource::Field;
  o.rho.field_name = kTargetSize;
  o.rho.hmin = options_.min_size;
  o.rho.hmax = 2.0 * options_.far_size;
  o.rho.hgrad = options_.gradation;
  o.settle_rounds = settle_rounds;
  o.coarsening.collapse.hausdorff = options_.surface_deviation;
  o.coarsening.size_factor = options_.coarsen_size_factor;
  o.max_elements = options_.max_elements;
  return o;
}

void CrackNucleation::solve() {
  const auto start = std::chrono::steady_clock::now();
  solution_ = solve_elasticity(mesh_, elasticity_);
  EVOMESH_ASSERT_MSG(solution_.status == ElasticityStatus::Solved, "the rollers hold the bar");
  last_solve_seconds_ = seconds_since(start);
}

void CrackNucleation::record_fields() {
  const int u = ensure_field(mesh_, "displacement", 2, TransferRule::Recompute);  // written again after every solve
  const int w = ensure_field(mesh_, "energy_density", 1, TransferRule::Recompute);
  for (VertexHandle v : mesh_.vertices()) {
    const Point3& d = solution_.vertex_displacement[at(v.idx())];
    mesh_.field(v, u) = core2d::Vec3(d[0], d[1], 0.0);
    mesh_.field(v, w)[0] = solution_.vertex_energy_density[at(v.idx())];
  }
}

CrackStop CrackNucleation::stop_rule(int steps) const {
  if (state_.time >= options_.end_time * (1.0 - 1e-12)) return CrackStop::Time;
  if (state_.tip_radius < options_.tip_resolution * state_.tip_edge) return CrackStop::TipResolution;
  if (steps >= options_.max_steps) return CrackStop::Steps;
  return CrackStop::Running;
}

StepStatus CrackNucleation::step() {
  if (done()) return StepStatus::Done;
  CrackStepRecord record;
  record.step = static_cast<int>(records_.size()) + 1;

  // 2. The surface step, shortened until its largest move is below max_step_ratio of an edge.
  auto start = std::chrono::steady_clock::now();
  const std::vector<VertexHandle> chain = boundary_chain(mesh_, SlabTop);
  EVOMESH_ASSERT_MSG(!chain.empty(), "the bar's top (tag 4) is one open chain");
  const std::vector<Point3> points = chain_points(mesh_, chain);
  const std::vector<double> w = chain_values(solution_.vertex_energy_density, chain);
  double dt = std::min(options_.max_time_step, options_.end_time - state_.time);
  SurfaceMove move;
  for (;;) {
    // The full step's ratio is cheap: keep it below 0.8 max_step_ratio, so that the extrapolated
    // move (which costs a solve) mostly passes at the first try.
    const SurfaceDiffusionStep full = surface_diffusion_step(points, w, dt, options_.diffusion);
    const double full_limit = options_.extrapolate ? 0.8 * options_.max_step_ratio : options_.max_step_ratio;
    if (full.step_ratio > full_limit && record.reductions < 60) {
      dt *= std::max(0.1, 0.9 * full_limit / full.step_ratio);
      ++record.reductions;
      continue;
    }
    if (!options_.extrapolate) {
      move.displacement = full.displacement;
      break;
    }
    move = extrapolated_surface_step(mesh_, chain, full, solution_, dt, options_, elasticity_);
    const double ratio = move.valid ? surface_step_ratio(points, move.displacement) : 0.0;
    if ((!move.valid || ratio > options_.max_step_ratio) && record.reductions < 60) {
      dt *= move.valid ? std::max(0.1, 0.9 * options_.max_step_ratio / ratio) : 0.5;
      ++record.reductions;
      continue;
    }
    break;
  }
  record.time_step = dt;
  record.step_ratio = surface_step_ratio(points, move.displacement);
  record.area_change = chain_area_change(points, move.displacement, options_.diffusion);
  record.surface_seconds = seconds_since(start);

  // 3-4. The sizes from w, the motion, one dynamic cycle.
  start = std::chrono::steady_clock::now();
  write_target_size(mesh_, solution_, options_);
  write_surface_motion(mesh_, chain, move.displacement, kSurfaceMotion);
  DynamicCycle<TriMesh> cycle(mesh_, crack_motion(kSurfaceMotion), 1, cycle_options(0), observer_, listener_);
  const bool moved = cycle.run();
  if (!cycle.records().empty()) record.cycle = cycle.records().back();
  record.cycle_seconds = seconds_since(start);

  // 5. The solution on the new mesh.
  solve();
  record.solve_seconds = last_solve_seconds_;
  record_fields();
  const double time = moved ? state_.time + dt : state_.time;
  state_ = measure_crack(mesh_, options_, &solution_);
  state_.time = time;
  record.state = state_;
  records_.push_back(record);
  stop_ = moved ? stop_rule(static_cast<int>(records_.size())) : CrackStop::MoveFailed;
  return StepStatus::Applied;
}

void CrackNucleation::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh::physics
