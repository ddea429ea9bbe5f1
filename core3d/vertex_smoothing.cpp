#include "core3d/vertex_smoothing.h"
#include "core3d/check.h"

#include "common/element_quality.h"
#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/boundary_surface.h"
#include "core3d/point_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {


constexpr double kRadiansToDegrees = 57.295779513082320876798154814105;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// 6V / l_max^3 at most this (0.707 for the regular tetrahedron): flat in doubles, its barycentric
// coordinates mostly rounding.
constexpr double kFlatVolume = 1e-10;

Point3 scaled(const Point3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Point3 moved(const Point3& p, const Point3& d, double h) { return {p[0] + h * d[0], p[1] + h * d[1], p[2] + h * d[2]}; }

// The cosines of the smallest and the largest dihedral angle of tetrahedron (p[0], p[1], p[2], p[3]);
// false when a face has zero area. The interior dihedral at edge (i j) is 180 - the angle between the
// normals of the two faces holding it, the faces opposite the other two corners k, l: cos = -n_k . n_l
// (unit normals, all outward or all inward).
bool dihedral_cosines(const Point3* const p[4], double* cos_smallest, double* cos_largest) {
  Point3 normal[4];
  for (int m = 0; m < 4; ++m) {
    const Point3& x0 = *p[kFaceVertices[m][0]];
    normal[m] = cross(sub(*p[kFaceVertices[m][1]], x0), sub(*p[kFaceVertices[m][2]], x0));
    const double length = norm(normal[m]);
    if (!(length > 0)) return false;
    normal[m] = scaled(normal[m], 1.0 / length);
  }
  double cos_min_angle = -1.0, cos_max_angle = 1.0;
  for (int m = 0; m < 4; ++m)  // every pair of faces meets at one edge
    for (int n = m + 1; n < 4; ++n) {
      const double cosine = -dot(normal[m], normal[n]);
      cos_min_angle = std::max(cos_min_angle, cosine);
      cos_max_angle = std::min(cos_max_angle, cosine);
    }
  *cos_smallest = cos_min_angle;
  *cos_largest = cos_max_angle;
  return true;
}

double score_of_cosines(double cos_smallest, double cos_largest) {
  const double smallest = std::acos(std::min(1.0, std::max(-1.0, cos_smallest))) * kRadiansToDegrees;
  const double largest = std::acos(std::min(1.0, std::max(-1.0, cos_largest))) * kRadiansToDegrees;
  return std::min(smallest, 0.5 * (180.0 - largest));
}

// worst_score skips a tetrahedron by its cosines only when they clear the worst score's by this much:
// far above the rounding of cos and acos (1e-16), so a skipped one could not have lowered the
// minimum and the result is that of scoring every tetrahedron.
constexpr double kCosineMargin = 1e-12;

}  // namespace

double dihedral_score(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3* const p[4] = {&a, &b, &c, &d};
  double cos_smallest = 0, cos_largest = 0;
  if (!dihedral_cosines(p, &cos_smallest, &cos_largest)) return 0.0;
  return score_of_cosines(cos_smallest, cos_largest);
}

VertexSmoother::VertexSmoother(const SmoothingOptions& options) : options_(options) {
  EVOMESH_ASSERT(options.max_iterations >= 0 && options.initial_step > 0 && options.final_step > 0 && options.min_improvement >= 0);
}

bool VertexSmoother::collect_star(const TetMesh& mesh, int v) {
  star_.clear();
  star_local_.clear();
  link_.clear();
  boundary_link_.clear();
  boundary_faces_.clear();
  const int seed = mesh.vertex_tet(v);
  EVOMESH_ASSERT_MSG(seed >= 0 && !mesh.is_deleted(seed), "smoothing a vertex that belongs to no tetrahedron");
  star_.push_back(seed);
  int tag = 0;
  tags_agree_ = true;
  for (std::size_t k = 0; k < star_.size(); ++k) {
    const int s = star_[k];
    const auto& sv = mesh.tet(s);
    int local = -1;
    for (int i = 0; i < 4; ++i)
      if (sv[at(i)] == v) local = i;
    EVOMESH_ASSERT(local >= 0);
    star_local_.push_back(local);
    for (int i = 0; i < 4; ++i) {
      if (i == local) continue;
      const int x = sv[at(i)];
      if (std::find(link_.begin(), link_.end(), x) == link_.end()) link_.push_back(x);
      const int n = mesh.neighbours(s)[at(i)];  // face i holds v
      if (is_tet(n)) {
        if (std::find(star_.begin(), star_.end(), n) == star_.end()) {
          if (star_.size() >= options_.max_star) return false;
          star_.push_back(n);
        }
        continue;
      }
      const BoundaryFace& bf = mesh.boundary_face(boundary_face_of(n));
      if (bf.twin >= 0) {  // an interface: the star goes on on the other side
        const int u = mesh.boundary_face(bf.twin).tet;
        if (std::find(star_.begin(), star_.end(), u) == star_.end()) {
          if (star_.size() >= options_.max_star) return false;
          star_.push_back(u);
        }
      }
      boundary_faces_.push_back(bf.v);
      if (boundary_link_.empty()) {
        tag = bf.tag;
        plane_[0] = mesh.point(v);
        int q = 1;
        for (int y : bf.v)
          if (y != v) plane_[q++] = mesh.point(y);
      } else if (bf.tag != tag) {
        tags_agree_ = false;
      }
      for (int y : bf.v)
        if (y != v && std::find(boundary_link_.begin(), boundary_link_.end(), y) == boundary_link_.end()) boundary_link_.push_back(y);
    }
  }
  boundary_tag_ = tag;
  return true;
}

bool VertexSmoother::classify_boundary(const TetMesh& mesh, int v) {
  fixed_axis_ = -1;
  curved_ = false;
  if (boundary_link_.empty()) return true;
  if (!options_.move_boundary || !tags_agree_) return false;
  const Point3& p = mesh.point(v);
  const SurfaceShape shape = mesh.surface(boundary_tag_);
  if (shape.kind == SurfaceKind::Sphere || shape.kind == SurfaceKind::Cylinder) {
    // On a curved exact shape: positions are projected onto it; each boundary face at v must keep
    // the side it sees the reference point on (the centre, or the axis point nearest v), exactly.
    if (!options_.move_curved_boundary || !(std::abs(surface_distance(shape, p)) <= 1e-9 * shape.radius)) return false;
    surface_ = shape;
    Point3 normal = sub(p, shape.point);
    reference_ = shape.point;
    if (shape.kind == SurfaceKind::Cylinder) {
      const double along = dot(normal, shape.axis);
      reference_ = moved(shape.point, shape.axis, along);
      normal = sub(p, reference_);
    }
    const double length = norm(normal);
    if (!(length > 0)) return false;
    normal = scaled(normal, 1.0 / length);
    // Any unit vector orthogonal to the normal, then the third of the frame.
    const int least = std::abs(normal[0]) <= std::abs(normal[1]) ? (std::abs(normal[0]) <= std::abs(normal[2]) ? 0 : 2) : (std::abs(normal[1]) <= std::abs(normal[2]) ? 1 : 2);
    Point3 e{0, 0, 0};
    e[at(least)] = 1;
    const Point3 u = cross(normal, e);
    plane_u_ = scaled(u, 1.0 / norm(u));
    plane_w_ = cross(normal, plane_u_);
    face_sides_.clear();
    for (const auto& f : boundary_faces_) {
      const Orientation o = orient3d(mesh.point(f[0]), mesh.point(f[1]), mesh.point(f[2]), reference_);
      if (o == Orientation::Zero) return false;
      face_sides_.push_back(o);
    }
    curved_ = true;
    return true;
  }
  for (int y : boundary_link_) {
    if (orient3d(plane_[0], plane_[1], plane_[2], mesh.point(y)) != Orientation::Zero) return false;
  }
  for (int axis = 0; axis < 3 && fixed_axis_ < 0; ++axis) {
    bool same = true;
    for (int y : boundary_link_) same = same && mesh.point(y)[at(axis)] == p[at(axis)];
    if (same) fixed_axis_ = axis;
  }
  const Point3 u = sub(plane_[1], plane_[0]);
  const Point3 w = cross(cross(u, sub(plane_[2], plane_[0])), u);
  plane_u_ = scaled(u, 1.0 / norm(u));
  plane_w_ = scaled(w, 1.0 / norm(w));
  return true;
}

Point3 VertexSmoother::in_plane(const Point3& p) const {
  if (result_.on_boundary && curved_) return snap_tiny(project_to_surface(surface_, p));
  Point3 q = snap_tiny(p);
  if (result_.on_boundary && fixed_axis_ >= 0) q[at(fixed_axis_)] = plane_[0][at(fixed_axis_)];
  return q;
}

double VertexSmoother::worst_score(const TetMesh& mesh, const Point3& p, double bound) const {
  // The minimum of dihedral_score over the star, but the two acos of a tetrahedron (most of a
  // search's time) only for the tetrahedra that may lower the minimum so far: a score is at least
  // `worst` when the smallest dihedral is above worst and the largest below 180 - 2 worst, which the
  // cosines tell (cos_smallest < cos(worst), cos_largest > cos(180 - 2 worst)), with kCosineMargin.
  double worst = kInfinity;
  double cos_low = -kInfinity, cos_high = kInfinity;  // nothing is skipped until a score is known
  for (std::size_t k = 0; k < star_.size(); ++k) {
    auto x = mesh.tet_points(star_[k]);
    x[at(star_local_[k])] = p;
    const Point3* const corners[4] = {&x[0], &x[1], &x[2], &x[3]};
    double cos_smallest = 0, cos_largest = 0;
    double score = 0.0;
    if (dihedral_cosines(corners, &cos_smallest, &cos_largest)) {
      if (cos_smallest < cos_low && cos_largest > cos_high) continue;  // its score is above worst
      score = score_of_cosines(cos_smallest, cos_largest);
    }
    if (score < worst) {
      worst = score;
      cos_low = std::cos(worst / kRadiansToDegrees) - kCosineMargin;
      cos_high = std::cos((180.0 - 2.0 * worst) / kRadiansToDegrees) + kCosineMargin;
    }
    if (worst <= bound) return worst;
  }
  return worst;
}

bool VertexSmoother::admissible(const TetMesh& mesh, const Point3& p) const {
  if (result_.on_boundary && !curved_ && fixed_axis_ < 0 && orient3d(plane_[0], plane_[1], plane_[2], p) != Orientation::Zero) return false;
  for (std::size_t k = 0; k < star_.size(); ++k) {
    auto x = mesh.tet_points(star_[k]);
    x[at(star_local_[k])] = p;
    if (orient3d(x[0], x[1], x[2], x[3]) != Orientation::Positive || !usable_tetrahedron(x[0], x[1], x[2], x[3])) return false;
  }
  if (result_.on_boundary && curved_)
    for (std::size_t k = 0; k < boundary_faces_.size(); ++k) {
      Point3 y[3];
      for (int i = 0; i < 3; ++i) y[i] = boundary_faces_[k][at(i)] == result_.vertex ? p : mesh.point(boundary_faces_[k][at(i)]);
      if (orient3d(y[0], y[1], y[2], reference_) != face_sides_[k]) return false;
    }
  return true;
}

const VertexSmoothing& VertexSmoother::find_position(const TetMesh& mesh, int v) {
  EVOMESH_ASSERT(v >= 0 && at(v) < mesh.n_vertices());
  result_ = VertexSmoothing{};
  result_.vertex = v;
  const Point3 start = mesh.point(v);
  result_.point = start;
  if (mesh.is_kept(v)) {  // (core3d/tet_mesh.h)
    result_.refusal = Refusal::Boundary;
    return result_;
  }
  if (!collect_star(mesh, v)) {
    result_.refusal = Refusal::Topology;
    return result_;
  }
  result_.n_star = static_cast<int>(star_.size());
  result_.on_boundary = !boundary_link_.empty();
  if (!classify_boundary(mesh, v)) {
    result_.refusal = Refusal::Boundary;
    return result_;
  }
  double shortest = kInfinity;
  Point3 centroid{0, 0, 0};
  const std::vector<int>& ring = result_.on_boundary ? boundary_link_ : link_;
  for (int y : link_) shortest = std::min(shortest, norm(sub(mesh.point(y), start)));
  for (int y : ring)
    for (int c = 0; c < 3; ++c) centroid[at(c)] += mesh.point(y)[at(c)] / static_cast<double>(ring.size());

  const double old_quality = worst_score(mesh, start, -kInfinity);
  result_.old_quality = old_quality;
  const bool by_size = options_.objective == SmoothingObjective::Size;
  EVOMESH_ASSERT_MSG(!by_size || mesh.has_rho(), "size smoothing needs rho");
  // Size: the cost of v at q (its rho kept: smooth() re-samples it at the new place), and its
  // longest edge over rho.
  auto size_cost = [&](const Point3& q, double* longest) {
    double cost = 0;
    *longest = 0;
    for (int y : link_) {
      const double r = norm(sub(mesh.point(y), q)) / (0.5 * (mesh.rho(v) + mesh.rho(y)));
      const double l = std::log(r);
      cost += l * l;
      *longest = std::max(*longest, r);
    }
    return cost;
  };
  const double floor = std::min(old_quality, options_.size_quality_floor);
  double start_longest = 0;
  double best = by_size ? size_cost(start, &start_longest) : old_quality;
  const double longest_bound = std::max(options_.size_max_ratio, start_longest);
  result_.old_size_cost = by_size ? best : 0.0;
  double best_quality = old_quality;
  Point3 best_point = start;
  auto consider = [&](const Point3& raw) {
    const Point3 q = in_plane(raw);
    if (q == best_point) return false;
    if (by_size) {
      double longest = 0;
      const double cost = size_cost(q, &longest);
      if (!(cost < best) || longest > longest_bound) return false;
      // (the bound just below the floor: a tetrahedron at the floor exactly does not end the scan)
      const double score = worst_score(mesh, q, std::nextafter(floor, -kInfinity));
      if (score < floor || !admissible(mesh, q)) return false;
      best = cost;
      best_quality = score;
    } else {
      const double score = worst_score(mesh, q, best);
      if (!(score > best) || !admissible(mesh, q)) return false;
      best = best_quality = score;
    }
    best_point = q;
    return true;
  };
  if (by_size) {
    // The spring position first, every edge pulled towards its rho, from the best position so far,
    // while it improves (at most size_spring_steps times).
    for (int k = 0; k < options_.size_spring_steps; ++k) {
      const Point3 from = best_point;
      Point3 spring = from;
      for (int y : link_) {
        const Point3 d = sub(mesh.point(y), from);
        const double length = norm(d);
        const double target = 0.5 * (mesh.rho(v) + mesh.rho(y));
        if (length > 0) spring = moved(spring, d, (1.0 - target / length) / static_cast<double>(link_.size()));
      }
      if (!consider(spring)) break;
    }
  } else {
    consider(centroid);
  }

  // The poll directions: in space the 6 axes and the 8 cube diagonals; in a plane 8 directions.
  Point3 directions[14];
  int n_directions = 0;
  if (!result_.on_boundary) {
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {1.0, -1.0}) {
        Point3 d{0, 0, 0};
        d[at(axis)] = sign;
        directions[n_directions++] = d;
      }
    const double s = 1.0 / std::sqrt(3.0);
    for (double x : {s, -s})
      for (double y : {s, -s})
        for (double z : {s, -s}) directions[n_directions++] = {x, y, z};
  } else {
    Point3 u = plane_u_, w = plane_w_;
    if (fixed_axis_ >= 0) {
      u = {0, 0, 0};
      w = {0, 0, 0};
      u[at((fixed_axis_ + 1) % 3)] = 1;
      w[at((fixed_axis_ + 2) % 3)] = 1;
    }
    const double s = 1.0 / std::sqrt(2.0);
    for (double a : {1.0, -1.0}) {
      directions[n_directions++] = scaled(u, a);
      directions[n_directions++] = scaled(w, a);
      directions[n_directions++] = {s * (a * u[0] + w[0]), s * (a * u[1] + w[1]), s * (a * u[2] + w[2])};
      directions[n_directions++] = {s * (a * u[0] - w[0]), s * (a * u[1] - w[1]), s * (a * u[2] - w[2])};
    }
  }
  double h = options_.initial_step * shortest;
  const double h_end = options_.final_step * shortest;
  for (int it = 0; it < options_.max_iterations && h >= h_end; ++it) {
    const Point3 center = best_point;
    bool improved = false;
    for (int k = 0; k < n_directions; ++k) improved = consider(moved(center, directions[k], h)) || improved;
    if (!improved) h *= 0.5;
  }
  result_.new_quality = best_quality;
  result_.point = best_point;
  if (by_size) {
    result_.new_size_cost = best;
    if (!(best < (1.0 - options_.size_min_gain) * result_.old_size_cost)) result_.refusal = Refusal::Quality;
  } else if (!(best > old_quality + options_.min_improvement)) {
    result_.refusal = Refusal::Quality;
  }
  return result_;
}

const VertexSmoothing& VertexSmoother::adopt_position(const TetMesh& mesh, const VertexSmoothing& plan) {
  EVOMESH_ASSERT_MSG(plan.refusal == Refusal::None && plan.vertex >= 0 && at(plan.vertex) < mesh.n_vertices(),
                     "adopt_position of a plan that is not a legal position");
  result_ = plan;
  const bool collected = collect_star(mesh, plan.vertex);
  const bool classified = collected && classify_boundary(mesh, plan.vertex);
  EVOMESH_ASSERT_MSG(classified && static_cast<int>(star_.size()) == plan.n_star && !boundary_link_.empty() == plan.on_boundary,
                     "adopt_position: the star changed since the position was found");
  return result_;
}

void VertexSmoother::smooth(TetMesh& mesh, int v) {
  EVOMESH_ASSERT_MSG(result_.vertex == v && result_.refusal == Refusal::None, "smooth of a vertex without a position found");
  for (std::size_t k = 0; k < star_.size(); ++k)
    EVOMESH_ASSERT(!mesh.is_deleted(star_[k]) && mesh.tet(star_[k])[at(star_local_[k])] == v);
  EVOMESH_ASSERT_MSG(admissible(mesh, result_.point), "smooth: the star changed since the position was found");
  const Point3 p = result_.point;
  ElementPatch<TetMesh> patch(mesh);  // the element fields of the star, remapped onto its new shape
  patch.add_old_range(star_);

  // rho and the Interpolate fields: linear in the old tetrahedron holding p (the one where the
  // smallest barycentric coordinate is largest: p lies in the star, so that one is >= 0 up to
  // rounding). A tetrahedron flat in doubles (6V / l_max^3 at most kFlatVolume: positive by the exact
  // orient3d only through the rounding of its coordinates, as four cocircular points of a tilted
  // facet leave) has no meaningful coordinates and is never the holder; when every one is, the
  // vertex keeps its values.
  int holder = -1;
  double holder_min = -kInfinity;
  std::array<double, 4> holder_lambda{};
  for (int s : star_) {
    const auto x = mesh.tet_points(s);
    const double volume = orient3d_value(x[0], x[1], x[2], x[3]);
    double longest = 0;  // squared
    for (const auto& e : tet_edge_vertices) {
      const Point3 d = sub(x[at(e[1])], x[at(e[0])]);
      longest = std::max(longest, dot(d, d));
    }
    if (!(volume > kFlatVolume * longest * std::sqrt(longest))) continue;
    std::array<double, 4> lambda{};
    double least = kInfinity;
    for (int m = 0; m < 4; ++m) {
      auto y = x;
      y[at(m)] = p;
      lambda[at(m)] = orient3d_value(y[0], y[1], y[2], y[3]) / volume;
      least = std::min(least, lambda[at(m)]);
    }
    if (least > holder_min) {
      holder_min = least;
      holder = s;
      holder_lambda = lambda;
    }
  }
  if (holder >= 0) {
    const auto& hv = mesh.tet(holder);
    double rho = 0;
    for (int m = 0; m < 4; ++m) rho += holder_lambda[at(m)] * mesh.rho(hv[at(m)]);
    mesh.set_rho(v, rho);
    for (int f = 0; f < mesh.n_fields(); ++f) {
      if (mesh.field_info(f).rule != TransferRule::Interpolate) continue;
      for (int c = 0; c < mesh.field_info(f).components; ++c) {
        double value = 0;
        for (int m = 0; m < 4; ++m) value += holder_lambda[at(m)] * mesh.field(hv[at(m)], f, c);
        mesh.field(v, f, c) = value;
      }
    }
  }
  mesh.set_point(v, p);
  patch.finish(star_.data(), static_cast<int>(star_.size()));
}

VertexSmoothing can_smooth_vertex(const TetMesh& mesh, int v, const SmoothingOptions& options) {
  VertexSmoother smoother(options);
  return smoother.find_position(mesh, v);
}

VertexSmoothing smooth_vertex(TetMesh& mesh, int v, const SmoothingOptions& options) {
  VertexSmoother smoother(options);
  const VertexSmoothing plan = smoother.find_position(mesh, v);
  EVOMESH_ASSERT_MSG(plan.refusal == Refusal::None, "smooth_vertex of a vertex that cannot be smoothed");
  smoother.smooth(mesh, v);
  return plan;
}

}  // namespace evomesh::core3d
