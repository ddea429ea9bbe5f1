#include "core3d/boundary_enrichment.h"

#include "common/element_quality.h"
#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/boundary_surface.h"
#include "core3d/edge_collapse.h"
#include "core3d/edge_split.h"
#include "core3d/point_placement.h"
#include "core3d/vertex_smoothing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Rotations around one edge or one vertex longer than this mean a broken mesh (asserted).
constexpr int kMaxWalk = 100000;
// Sector normals of the two sides of a crease closer than this (sine of the angle): the crease has no
// tangent of its own there (it fades out), the edge is treated as smooth.
constexpr double kMinCreaseSine = 1e-3;


Point3 scale(double s, const Point3& a) { return {s * a[0], s * a[1], s * a[2]}; }
Point3 normalized(const Point3& a) {
  const double n = norm(a);
  return n > 0 ? scale(1.0 / n, a) : Point3{0, 0, 0};
}
double distance(const Point3& a, const Point3& b) { return norm(sub(a, b)); }
Point3 midpoint(const Point3& a, const Point3& b) { return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])}; }

int index_in_face(const BoundaryFace& bf, int v) {
  for (int i = 0; i < 3; ++i)
    if (bf.v[at(i)] == v) return i;
  return -1;
}

// The vertex of tetrahedron tv that is none of u, w, x.
int fourth_vertex(const std::array<int, 4>& tv, int u, int w, int x) {
  for (int v : tv)
    if (v != u && v != w && v != x) return v;
  return -1;
}

int local_of(const std::array<int, 4>& tv, int v) {
  for (int i = 0; i < 4; ++i)
    if (tv[at(i)] == v) return i;
  return -1;
}

// Rotates around edge u-w from tetrahedron t, entered through its face opposite `came` (a vertex of t
// off the edge): leaves through the other face holding the edge, and so on, until a boundary face
// (returned) or t again (-1: an interior edge).
int rotate_to_boundary(const TetMesh& mesh, int t, int u, int w, int came) {
  int current = t;
  for (int step = 0; step < kMaxWalk; ++step) {
    const auto& tv = mesh.tet(current);
    const int exit = fourth_vertex(tv, u, w, came);
    EVOMESH_ASSERT(exit >= 0);
    const int n = mesh.neighbours(current)[at(local_of(tv, exit))];
    EVOMESH_ASSERT_MSG(n != kNoNeighbour, "boundary enrichment: a face is not linked");
    if (!is_tet(n)) return boundary_face_of(n);
    // The face left holds u, w and `came`; in n it is opposite n's vertex off it.
    const int next_came = fourth_vertex(mesh.tet(n), u, w, came);
    current = n;
    came = next_came;
    if (current == t) return -1;
  }
  EVOMESH_ASSERT_MSG(false, "boundary enrichment: no end to the rotation around an edge");
  return -1;
}

Point3 face_cross(const TetMesh& mesh, int f) {
  const BoundaryFace& bf = mesh.boundary_face(f);
  const Point3 &p0 = mesh.point(bf.v[0]), &p1 = mesh.point(bf.v[1]), &p2 = mesh.point(bf.v[2]);
  return cross(sub(p1, p0), sub(p2, p0));
}

// The weighted unit normal of face f at its corner v (the summand of the vertex normal).
Point3 corner_normal(const TetMesh& mesh, int f, int v, NormalWeighting weighting) {
  const BoundaryFace& bf = mesh.boundary_face(f);
  const int i = index_in_face(bf, v);
  const Point3& p = mesh.point(v);
  const Point3 e1 = sub(mesh.point(bf.v[at((i + 1) % 3)]), p), e2 = sub(mesh.point(bf.v[at((i + 2) % 3)]), p);
  const Point3 c = cross(e1, e2);  // outward: the face is (v, next, previous) in its own order
  const double length = norm(c);
  if (!(length > 0)) return {0, 0, 0};
  switch (weighting) {
    case NormalWeighting::Area: return scale(0.5, c);
    case NormalWeighting::Uniform: return scale(1.0 / length, c);
    case NormalWeighting::Angle: return scale(std::atan2(length, dot(e1, e2)) / length, c);
    case NormalWeighting::Max: return scale(1.0 / (dot(e1, e1) * dot(e2, e2)), c);
  }
  return {0, 0, 0};
}

// The normal at x of the sphere (or plane) through x that best fits the points q[0..n): near n0 (a
// unit vector), in the frame (t1, t2, n0) at x each q - x = (a, b, h), and a sphere through x with
// unit normal (n0 + alpha t1 + beta t2) / |.| and radius R holds it when
//     h + alpha a + beta b + kappa (a^2 + b^2 + h^2) / 2 = 0,  kappa = |n0 + alpha t1 + beta t2| / R,
// linear in (alpha, beta, kappa) and exact for a plane (kappa = 0) as for a sphere: least squares.
// False (n0 stays) for fewer than 3 points, a singular fit or a tilt above 30 degrees.
bool fitted_normal(const Point3& x, const Point3* q, int n, const Point3& n0, Point3* out) {
  if (n < 3 || !(norm(n0) > 0)) return false;
  const int least = std::abs(n0[0]) <= std::abs(n0[1]) ? (std::abs(n0[0]) <= std::abs(n0[2]) ? 0 : 2) : (std::abs(n0[1]) <= std::abs(n0[2]) ? 1 : 2);
  Point3 e{0, 0, 0};
  e[at(least)] = 1;
  const Point3 t1 = normalized(cross(n0, e)), t2 = cross(n0, t1);
  double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, r[3] = {0, 0, 0}, scale2 = 0;
  for (int i = 0; i < n; ++i) {
    const Point3 d = sub(q[i], x);
    const double row[3] = {dot(d, t1), dot(d, t2), 0.5 * dot(d, d)}, h = dot(d, n0);
    scale2 = std::max(scale2, dot(d, d));
    for (int j = 0; j < 3; ++j) {
      r[j] -= row[j] * h;
      for (int k = 0; k < 3; ++k) m[j][k] += row[j] * row[k];
    }
  }
  // Cramer's rule on the 3 x 3 normal equations, the kappa row and column divided by the fan's size
  // s (the unknown becomes kappa s, dimensionless) so that every entry is O(s^2) and the determinant
  // test does not depend on units. (Multiplying instead made the test scale as s^4: fans smaller
  // than about 3e-3 never got a fitted normal, found by fuzz_structure on a needle at 1e-14.)
  const double s = std::sqrt(scale2);
  if (!(s > 0)) return false;
  for (int j = 0; j < 3; ++j) {
    m[j][2] /= s;
    m[2][j] /= s;
  }
  r[2] /= s;
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double det = det3(m);
  const double size = std::pow(s, 6);  // each entry is O(s^2) once kappa is scaled
  if (!(std::abs(det) > 1e-10 * size)) return false;
  double solution[2];
  for (int c = 0; c < 2; ++c) {
    double a[3][3];
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) a[j][k] = k == c ? r[j] : m[j][k];
    solution[c] = det3(a) / det;
  }
  if (!(std::hypot(solution[0], solution[1]) <= std::tan(30.0 * kPi / 180.0))) return false;
  *out = normalized(add(n0, add(scale(solution[0], t1), scale(solution[1], t2))));
  return true;
}

// One sector of v's fan: the faces reached from f without crossing a crease.
struct Sector {
  Point3 normal{0, 0, 0};  // unit (0 when every face is degenerate)
  bool flat = true;        // every vertex of every face of it is exactly on the plane of `reference`
};

Sector sector_of(const TetMesh& mesh, int f, int v, const SurfacePointOptions& options, int reference) {
  Sector s;
  const BoundaryFace& ref = mesh.boundary_face(reference);
  const Point3 &r0 = mesh.point(ref.v[0]), &r1 = mesh.point(ref.v[1]), &r2 = mesh.point(ref.v[2]);
  Point3 sum{0, 0, 0};
  constexpr int kMaxFan = 48;  // the fan's vertices for the fit (two per face: inner ones twice)
  Point3 fan[kMaxFan];
  int n_fan = 0;
  auto take = [&](int g) {
    sum = add(sum, corner_normal(mesh, g, v, options.weighting));
    const BoundaryFace& bg = mesh.boundary_face(g);
    for (int k = 1; k <= 2 && n_fan < kMaxFan; ++k) fan[n_fan++] = mesh.point(bg.v[at((index_in_face(bg, v) + k) % 3)]);
    if (s.flat)
      for (int u : bg.v)
        if (orient3d(r0, r1, r2, mesh.point(u)) != Orientation::Zero) s.flat = false;
  };
  take(f);
  // Around v one way (across the edge to the next vertex of each face), then the other way, each until
  // a crease; a full turn without one is the whole fan.
  bool full = false;
  for (int side = 0; side < 2 && !full; ++side) {
    int current = f;
    for (int step = 0;; ++step) {
      EVOMESH_ASSERT_MSG(step < kMaxWalk, "boundary enrichment: no end to the fan of a vertex");
      const BoundaryFace& bf = mesh.boundary_face(current);
      const int i = index_in_face(bf, v);
      const int w = bf.v[at((i + (side == 0 ? 1 : 2)) % 3)];
      const int g = adjacent_boundary_face(mesh, current, v, w);
      if (g == f) {
        full = true;
        break;
      }
      if (is_crease(mesh, current, g, options)) break;
      take(g);
      current = g;
    }
  }
  s.normal = normalized(sum);
  Point3 fitted;
  if (options.fit_normals && !s.flat && fitted_normal(mesh.point(v), fan, n_fan, s.normal, &fitted)) s.normal = fitted;
  return s;
}

// The slope m = tan(alpha) of the tangent t against the chord in Gamma (eq 13's m_i): alpha is the
// angle from e_hat to t counted towards p_hat, m = (t . p_hat) / (t . e_hat) = across / along
// (t's component off Gamma does not enter: t is projected on Gamma). False when steeper than
// max_slope or degenerate. The sense and length of t do not matter (tan is pi-periodic).
bool slope(const Point3& t, const Point3& e_hat, const Point3& p_hat, double max_slope, double* m) {
  const double along = dot(t, e_hat), across = dot(t, p_hat);
  if (!(std::abs(along) > 0) || !(std::abs(across) <= max_slope * std::abs(along))) return false;
  *m = across / along;
  return true;
}

// Shapes: the gradient of the signed distance (a unit vector; false where it is undefined).
bool distance_gradient(const SurfaceShape& s, const Point3& x, Point3* g) {
  switch (s.kind) {
    case SurfaceKind::Plane: *g = s.axis; return true;
    case SurfaceKind::Sphere: *g = normalized(sub(x, s.point)); return norm(*g) > 0;
    case SurfaceKind::Cylinder: {
      const Point3 d = sub(x, s.point);
      *g = normalized(sub(d, scale(dot(d, s.axis), s.axis)));
      return norm(*g) > 0;
    }
    case SurfaceKind::None:
    case SurfaceKind::Faceted: break;
  }
  return false;
}

// The circle of plane (point p, unit normal n) centred at c with radius r: its point nearest `near`.
bool nearest_on_circle(const Point3& p, const Point3& n, const Point3& c, double r, const Point3& near, Point3* out) {
  const Point3 q = sub(near, scale(dot(sub(near, p), n), n));
  const Point3 d = sub(q, c);
  const double length = norm(d);
  if (!(length > 0) || !(r > 0)) return false;
  *out = add(c, scale(r / length, d));
  return true;
}

bool plane_sphere(const SurfaceShape& plane, const SurfaceShape& sphere, const Point3& near, Point3* out) {
  const Point3& n = plane.axis;
  const double d = dot(sub(sphere.point, plane.point), n);  // centre's height above the plane
  const double r2 = sphere.radius * sphere.radius - d * d;
  if (!(r2 > 0)) return false;
  const Point3 centre = sub(sphere.point, scale(d, n));
  return nearest_on_circle(plane.point, n, centre, std::sqrt(r2), near, out);
}

}  // namespace

const char* to_string(NormalWeighting weighting) {
  switch (weighting) {
    case NormalWeighting::Angle: return "angle";
    case NormalWeighting::Area: return "area";
    case NormalWeighting::Uniform: return "uniform";
    case NormalWeighting::Max: return "max";
  }
  return "?";
}

const char* to_string(SplitPlacement placement) {
  switch (placement) {
    case SplitPlacement::Faceted: return "faceted";
    case SplitPlacement::ExactSurface: return "exact surface";
    case SplitPlacement::ShapeIntersection: return "shape intersection";
    case SplitPlacement::Flat: return "flat";
    case SplitPlacement::Hermite: return "hermite";
    case SplitPlacement::HermiteCrease: return "hermite crease";
    case SplitPlacement::ChordSteep: return "chord: tangent too steep";
    case SplitPlacement::PartInversion: return "part way: would invert";
    case SplitPlacement::ChordInversion: return "chord: would invert";
  }
  return "?";
}

Point3 boundary_face_normal(const TetMesh& mesh, int f) { return normalized(face_cross(mesh, f)); }

int adjacent_boundary_face(const TetMesh& mesh, int f, int u, int w) {
  const BoundaryFace& bf = mesh.boundary_face(f);
  EVOMESH_ASSERT(index_in_face(bf, u) >= 0 && index_in_face(bf, w) >= 0 && u != w);
  const int g = rotate_to_boundary(mesh, bf.tet, u, w, mesh.tet(bf.tet)[at(bf.local)]);
  EVOMESH_ASSERT_MSG(g >= 0 && g != f, "boundary enrichment: a boundary edge with one boundary face");
  return g;
}

bool edge_boundary_faces(const TetMesh& mesh, int t, int edge, int* face_a, int* face_b) {
  const auto& tv = mesh.tet(t);
  const int a = tv[at(tet_edge_vertices[edge][0])], b = tv[at(tet_edge_vertices[edge][1])];
  int others[2], n = 0;
  for (int v : tv)
    if (v != a && v != b) others[n++] = v;
  *face_a = rotate_to_boundary(mesh, t, a, b, others[0]);
  *face_b = *face_a < 0 ? -1 : rotate_to_boundary(mesh, t, a, b, others[1]);
  if (*face_a < 0 || *face_b < 0) {
    *face_a = *face_b = -1;
    return false;
  }
  return true;
}

bool is_crease(const TetMesh& mesh, int f, int g, const SurfacePointOptions& options) {
  if (mesh.boundary_face(f).tag != mesh.boundary_face(g).tag) return true;
  const double c = dot(boundary_face_normal(mesh, f), boundary_face_normal(mesh, g));
  return c < std::cos(options.salient_angle_deg * kPi / 180.0);
}

Point3 boundary_vertex_normal(const TetMesh& mesh, int f, int v, const SurfacePointOptions& options) {
  EVOMESH_ASSERT(index_in_face(mesh.boundary_face(f), v) >= 0);
  return sector_of(mesh, f, v, options, f).normal;
}

Point3 hermite_midpoint_from_tangents(const Point3& x0, const Point3& x1, const Point3& t0, const Point3& t1, const Point3& n,
                                      double max_slope, bool* ok) {
  const Point3 mid = midpoint(x0, x1);
  *ok = false;
  const Point3 e = sub(x1, x0);
  const double length = norm(e);
  if (!(length > 0)) return mid;
  const Point3 e_hat = scale(1.0 / length, e);
  // n_gamma: the unit normal n of Gamma, made orthogonal to the chord so that Gamma holds the chord.
  const Point3 n_gamma = normalized(sub(n, scale(dot(n, e_hat), e_hat)));
  if (!(norm(n_gamma) > 0)) return mid;
  const Point3 p_hat = cross(n_gamma, e_hat);  // n x (x1 - x0) / |x1 - x0|, in Gamma
  // m_i = tan(alpha_i), alpha_i the angle between t_i and x1 - x0 in Gamma.
  double m0 = 0, m1 = 0;
  if (!slope(t0, e_hat, p_hat, max_slope, &m0) || !slope(t1, e_hat, p_hat, max_slope, &m1)) return mid;
  *ok = true;
  // eq (13): Q = mid + c,  c = (m0 - m1) / 8 * n x (x1 - x0) = (m0 - m1) / 8 * length * p_hat.
  return add(mid, scale((m0 - m1) / 8.0 * length, p_hat));
}

Point3 hermite_midpoint(const Point3& x0, const Point3& x1, const Point3& n0, const Point3& n1, const Point3& n, double max_slope,
                        bool* ok) {
  // eq (12): t0 = n0 x n / |n0 x n|, t1 = n1 x n / |n1 x n|, the tangents in Gamma perpendicular to
  // the vertex normals; left unnormalized, since m_i does not depend on the length of t_i.
  return hermite_midpoint_from_tangents(x0, x1, cross(n0, n), cross(n1, n), n, max_slope, ok);
}

SplitPoint hermite_edge_point(const TetMesh& mesh, int t, int edge, const SurfacePointOptions& options, int prefer_face) {
  int fa, fb;
  const bool boundary = edge_boundary_faces(mesh, t, edge, &fa, &fb);
  EVOMESH_ASSERT_MSG(boundary, "hermite_edge_point: not a boundary edge");
  const auto& tv = mesh.tet(t);
  const int a = tv[at(tet_edge_vertices[edge][0])], b = tv[at(tet_edge_vertices[edge][1])];
  const Point3 &xa = mesh.point(a), &xb = mesh.point(b);
  const Point3 mid = midpoint(xa, xb);
  const Point3 e = sub(xb, xa);
  const Point3 na = boundary_face_normal(mesh, fa), nb = boundary_face_normal(mesh, fb);

  auto smooth = [&](const Point3& n0, const Point3& n1) {
    // Gamma bisects the dihedral angle: it holds the edge and the mean face normal.
    const Point3 n = normalized(cross(e, add(na, nb)));
    bool ok = false;
    const Point3 q = hermite_midpoint(xa, xb, n0, n1, n, options.max_slope, &ok);
    return ok ? SplitPoint{snap_tiny(q), SplitPlacement::Hermite} : SplitPoint{mid, SplitPlacement::ChordSteep};
  };

  const Sector sa_a = sector_of(mesh, fa, a, options, fa), sa_b = sector_of(mesh, fa, b, options, fa);
  if (!is_crease(mesh, fa, fb, options)) {
    if (sa_a.flat && sa_b.flat) return {mid, SplitPlacement::Flat};
    return smooth(sa_a.normal, sa_b.normal);
  }
  const Sector sb_a = sector_of(mesh, fb, a, options, fb), sb_b = sector_of(mesh, fb, b, options, fb);
  const bool flat_a = sa_a.flat && sa_b.flat, flat_b = sb_a.flat && sb_b.flat;
  if (flat_a && flat_b) return {mid, SplitPlacement::Flat};  // two planes meet in a straight line
  const Point3 tangent_a = cross(sa_a.normal, sb_a.normal), tangent_b = cross(sa_b.normal, sb_b.normal);
  if (norm(tangent_a) < kMinCreaseSine || norm(tangent_b) < kMinCreaseSine)
    return smooth(normalized(add(sa_a.normal, sb_a.normal)), normalized(add(sa_b.normal, sb_b.normal)));
  // Gamma is the plane of one face: the preferred one, else an exactly flat side, else the side whose
  // sector normals stay closest to its face normal.
  bool use_a;
  if (prefer_face == fa || prefer_face == fb) use_a = prefer_face == fa;
  else if (flat_a != flat_b) use_a = flat_a;
  else use_a = std::min(dot(sa_a.normal, na), dot(sa_b.normal, na)) >= std::min(dot(sb_a.normal, nb), dot(sb_b.normal, nb));
  bool ok = false;
  const Point3 q = hermite_midpoint_from_tangents(xa, xb, tangent_a, tangent_b, use_a ? na : nb, options.max_slope, &ok);
  return ok ? SplitPoint{snap_tiny(q), SplitPlacement::HermiteCrease} : SplitPoint{mid, SplitPlacement::ChordSteep};
}

Point3 shape_intersection_point(const SurfaceShape& a, const SurfaceShape& b, const Point3& near, bool* ok) {
  *ok = false;
  for (const SurfaceShape* s : {&a, &b})
    if (s->kind == SurfaceKind::None || s->kind == SurfaceKind::Faceted) return near;
  Point3 out = near;
  if (a.kind == SurfaceKind::Plane && b.kind == SurfaceKind::Plane) {
    // Both ends of the edge are on both planes, so the chord midpoint is too.
    *ok = true;
    return near;
  }
  if (a.kind == SurfaceKind::Plane && b.kind == SurfaceKind::Sphere) {
    *ok = plane_sphere(a, b, near, &out);
    return *ok ? snap_tiny(out) : near;
  }
  if (a.kind == SurfaceKind::Sphere && b.kind == SurfaceKind::Plane) return shape_intersection_point(b, a, near, ok);
  if (a.kind == SurfaceKind::Sphere && b.kind == SurfaceKind::Sphere) {
    // The circle lies in the radical plane: at distance (D^2 + Ra^2 - Rb^2) / 2D from a's centre.
    const Point3 d = sub(b.point, a.point);
    const double distance = norm(d);
    if (!(distance > 0)) return near;
    const Point3 n = scale(1.0 / distance, d);
    const double along = (distance * distance + a.radius * a.radius - b.radius * b.radius) / (2 * distance);
    const SurfaceShape radical = SurfaceShape::plane(add(a.point, scale(along, n)), n);
    *ok = plane_sphere(radical, a, near, &out);
    return *ok ? snap_tiny(out) : near;
  }
  const SurfaceShape* plane = a.kind == SurfaceKind::Plane ? &a : b.kind == SurfaceKind::Plane ? &b : nullptr;
  const SurfaceShape* cylinder = a.kind == SurfaceKind::Cylinder ? &a : b.kind == SurfaceKind::Cylinder ? &b : nullptr;
  if (plane && cylinder && std::abs(std::abs(dot(plane->axis, cylinder->axis)) - 1.0) < 1e-14) {
    // A plane across the axis cuts the cylinder in a circle of its radius.
    const double h = dot(sub(cylinder->point, plane->point), plane->axis);
    *ok = nearest_on_circle(plane->point, plane->axis, sub(cylinder->point, scale(h, plane->axis)), cylinder->radius, near, &out);
    return *ok ? snap_tiny(out) : near;
  }
  // Any other pair: Gauss-Newton on (d_a, d_b) = 0 with the minimum-norm step, from the midpoint.
  double size = norm(near) + a.radius + b.radius;
  for (const SurfaceShape* s : {&a, &b}) size += norm(s->point);
  Point3 x = near;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double fa = surface_distance(a, x), fb = surface_distance(b, x);
    if (std::max(std::abs(fa), std::abs(fb)) <= 1e-15 * size) {
      *ok = true;
      return snap_tiny(x);
    }
    Point3 ga, gb;
    if (!distance_gradient(a, x, &ga) || !distance_gradient(b, x, &gb)) return near;
    const double aa = dot(ga, ga), ab = dot(ga, gb), bb = dot(gb, gb);
    const double det = aa * bb - ab * ab;
    if (!(det > 1e-12)) return near;  // the surfaces are tangent there: no transversal curve
    const double la = (bb * fa - ab * fb) / det, lb = (aa * fb - ab * fa) / det;
    x = sub(x, add(scale(la, ga), scale(lb, gb)));
  }
  const double fa = surface_distance(a, x), fb = surface_distance(b, x);
  *ok = std::max(std::abs(fa), std::abs(fb)) <= 1e-12 * size;
  return *ok ? snap_tiny(x) : near;
}

SplitPoint surface_split_point(const TetMesh& mesh, int t, int edge, const SurfacePointOptions& options) {
  int fa, fb;
  const bool boundary = edge_boundary_faces(mesh, t, edge, &fa, &fb);
  EVOMESH_ASSERT_MSG(boundary, "surface_split_point: not a boundary edge");
  const auto& tv = mesh.tet(t);
  const Point3 mid = midpoint(mesh.point(tv[at(tet_edge_vertices[edge][0])]), mesh.point(tv[at(tet_edge_vertices[edge][1])]));
  const int tag_a = mesh.boundary_face(fa).tag, tag_b = mesh.boundary_face(fb).tag;
  const SurfaceShape shape_a = mesh.surface(tag_a), shape_b = mesh.surface(tag_b);
  // Case 0: the edge lies in a face of a Faceted tag, so the chord midpoint lies on it.
  if (shape_a.kind == SurfaceKind::Faceted || shape_b.kind == SurfaceKind::Faceted) return {mid, SplitPlacement::Faceted};
  const bool known_a = shape_a.kind != SurfaceKind::None, known_b = shape_b.kind != SurfaceKind::None;
  SplitPoint sp;
  bool done = false;
  if (tag_a == tag_b && known_a) {
    sp = {snap_tiny(project_to_surface(shape_a, mid)), SplitPlacement::ExactSurface};
    done = true;
  } else if (tag_a != tag_b && known_a && known_b) {
    bool ok = false;
    const Point3 q = shape_intersection_point(shape_a, shape_b, mid, &ok);
    if (ok) {
      sp = {q, SplitPlacement::ShapeIntersection};
      done = true;
    }
  }
  if (!done) {
    // From the mesh, in the plane of a face whose tag is a Plane where a crease has one.
    int prefer = -1;
    if (shape_a.kind == SurfaceKind::Plane) prefer = fa;
    else if (shape_b.kind == SurfaceKind::Plane) prefer = fb;
    sp = hermite_edge_point(mesh, t, edge, options, prefer);
    if (tag_a != tag_b && known_a != known_b) sp.point = snap_tiny(project_to_surface(known_a ? shape_a : shape_b, sp.point));
  }
  if (sp.point == mid || can_split_edge(mesh, t, edge, &sp.point) == Refusal::None) return sp;
  const Point3 full = sub(sp.point, mid);
  for (double fraction : {0.5, 0.25, 0.125}) {
    const Point3 q = snap_tiny(add(mid, scale(fraction, full)));
    if (can_split_edge(mesh, t, edge, &q) == Refusal::None) return {q, SplitPlacement::PartInversion};
  }
  return {mid, SplitPlacement::ChordInversion};
}

std::size_t snap_to_exact_surfaces(TetMesh& mesh, double floor_deg) {
  // The tag of each boundary vertex: -1 none, -2 more than one.
  std::vector<int> tag(mesh.n_vertices(), -1);
  for (const BoundaryFace& bf : mesh.boundary_faces())
    for (int v : bf.v) {
      int& t = tag[static_cast<std::size_t>(v)];
      t = t == -1 || t == bf.tag ? bf.tag : -2;
    }
  std::size_t moved = 0;
  std::vector<int> star;
  CollapseScratch scratch;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const int t = tag[static_cast<std::size_t>(v)];
    if (t < 0 || mesh.is_kept(v)) continue;
    const SurfaceShape& shape = mesh.surface(t);
    if (shape.kind == SurfaceKind::None || shape.kind == SurfaceKind::Faceted) continue;
    const Point3 x = mesh.point(v);
    const Point3 p = snap_tiny(project_to_surface(shape, x));
    if (norm(sub(p, x)) <= 1e-12 * std::max(1.0, norm(x))) continue;
    vertex_star(mesh, v, star, nullptr, &scratch);
    double before = std::numeric_limits<double>::infinity(), after = before;
    bool positive = true;
    for (int k : star) {
      std::array<Point3, 4> q;
      for (int i = 0; i < 4; ++i) q[static_cast<std::size_t>(i)] = mesh.point(mesh.tet(k)[static_cast<std::size_t>(i)]);
      before = std::min(before, dihedral_score(q[0], q[1], q[2], q[3]));
      for (int i = 0; i < 4; ++i)
        if (mesh.tet(k)[static_cast<std::size_t>(i)] == v) q[static_cast<std::size_t>(i)] = p;
      if (orient3d(q[0], q[1], q[2], q[3]) != Orientation::Positive) {
        positive = false;
        break;
      }
      after = std::min(after, dihedral_score(q[0], q[1], q[2], q[3]));
    }
    if (!positive || after < std::min(before, floor_deg)) continue;
    ElementPatch<TetMesh> patch(mesh);  // the star's element fields (its measure changes: kept)
    patch.add_old_range(star);
    mesh.set_point(v, p);
    patch.finish(star.data(), static_cast<int>(star.size()));
    ++moved;
  }
  return moved;
}

// --- the driver ----------------------------------------------------------------------------------

namespace {

struct FaceEdges {
  double length[3];  // edge i joins v[i] and v[i+1]
  int longest = 0, shortest = 0;
};

FaceEdges face_edges(const TetMesh& mesh, const BoundaryFace& bf) {
  FaceEdges fe;
  for (int i = 0; i < 3; ++i) {
    const Point3 d = sub(mesh.point(bf.v[at((i + 1) % 3)]), mesh.point(bf.v[at(i)]));
    fe.length[i] = norm(d);
    if (fe.length[i] > fe.length[fe.longest]) fe.longest = i;
    if (fe.length[i] < fe.length[fe.shortest]) fe.shortest = i;
  }
  return fe;
}

}  // namespace

bool is_marked_face(const TetMesh& mesh, int f, const BoundaryEnrichmentOptions& options, bool by_ratio) {
  const BoundaryFace& bf = mesh.boundary_face(f);
  const FaceEdges fe = face_edges(mesh, bf);
  const double longest = fe.length[fe.longest];
  if (by_ratio && longest > options.ratio * fe.length[fe.shortest]) return true;
  if (!options.use_rho || !mesh.has_rho()) return false;
  const double rho = 0.5 * (mesh.rho(bf.v[at(fe.longest)]) + mesh.rho(bf.v[at((fe.longest + 1) % 3)]));
  return longest > options.boundary_factor * rho;
}

BoundaryEnricher::BoundaryEnricher(TetMesh& mesh, const BoundaryEnrichmentOptions& options, OperationObserver* observer, const char* stage)
    : mesh_(mesh), options_(options), observer_(observer), stage_(stage) {
  EVOMESH_ASSERT(options.ratio >= 1 && options.boundary_factor > 0 && options.max_passes >= 0);
  if (options.use_rho && mesh.has_rho())
    for (const BoundaryFace& bf : mesh.boundary_faces())
      for (int v : bf.v) EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "boundary enrichment needs rho > 0 at every boundary vertex");
  mark();
}

bool BoundaryEnricher::mark() {
  marked_.clear();
  next_ = 0;
  if (n_passes_ >= options_.max_passes) return false;
  const bool by_ratio = n_passes_ < options_.ratio_passes;
  for (int f = 0; f < static_cast<int>(mesh_.n_boundary_faces()); ++f) {
    if (!is_marked_face(mesh_, f, options_, by_ratio)) continue;
    const BoundaryFace& bf = mesh_.boundary_face(f);
    const TriangleQuality q = triangle_quality(mesh_.point(bf.v[0]), mesh_.point(bf.v[1]), mesh_.point(bf.v[2]));
    marked_.push_back(Marked{std::isfinite(q.radius_ratio) ? q.radius_ratio : std::numeric_limits<double>::max(), f, bf.v});
  }
  if (marked_.empty()) return false;
  // Largest aspect ratio first; ties by face index, so the order is the same on every run.
  std::sort(marked_.begin(), marked_.end(), [](const Marked& x, const Marked& y) { return x.aspect != y.aspect ? x.aspect > y.aspect : x.face < y.face; });
  ++n_passes_;
  return true;
}

int BoundaryEnricher::terminal_face(int f, int* u, int* w) const {
  // Rivara's longest-edge propagation path: from f across its longest edge while the face there has a
  // strictly longer longest edge (the lengths grow, so the walk ends).
  for (int step = 0;; ++step) {
    EVOMESH_ASSERT_MSG(step < kMaxWalk, "boundary enrichment: no end to a longest-edge path");
    const BoundaryFace& bf = mesh_.boundary_face(f);
    const FaceEdges fe = face_edges(mesh_, bf);
    *u = bf.v[at(fe.longest)];
    *w = bf.v[at((fe.longest + 1) % 3)];
    const int g = adjacent_boundary_face(mesh_, f, *u, *w);
    const FaceEdges ge = face_edges(mesh_, mesh_.boundary_face(g));
    if (!(ge.length[ge.longest] > fe.length[fe.longest])) return f;
    f = g;
  }
}

StepStatus BoundaryEnricher::split(int f, int u, int w) {
  const Point3 &pu = mesh_.point(u), &pw = mesh_.point(w);
  OperationEvent event;
  event.kind = OperationKind::BoundarySplit;
  event.stage = stage_;
  event.vertices = {mesh_.id(u), mesh_.id(w), -1, -1};
  event.point = midpoint(pu, pw);
  const bool rho = options_.use_rho && mesh_.has_rho();
  Refusal why = Refusal::None;
  if (rho && distance(pu, pw) < 2.0 * options_.guard_fraction * 0.5 * (mesh_.rho(u) + mesh_.rho(w))) why = Refusal::TooSmall;
  const int t = mesh_.boundary_face(f).tet;
  const int k = local_edge(mesh_, t, u, w);
  EVOMESH_ASSERT(k >= 0);
  SplitPoint sp;
  if (why == Refusal::None) {
    sp = surface_split_point(mesh_, t, k, options_.surface);
    why = can_split_edge(mesh_, t, k, &sp.point);  // only a nearly flat tetrahedron refuses the chord
  }
  if (why != Refusal::None) {
    ++n_refused_;
    if (observer_) {
      event.refusal = why;
      observer_->on_operation(event);
    }
    return StepStatus::Refused;
  }
  const int m = split_edge(mesh_, t, k, &sp.point, &new_tets_);
  ++n_splits_;
  ++placed_[static_cast<std::size_t>(sp.placement)];
  if (observer_) {
    event.vertices[2] = mesh_.id(m);
    event.point = sp.point;
    event.detail = to_string(sp.placement);
    observer_->on_operation(event);
  }
  return StepStatus::Applied;
}

StepStatus BoundaryEnricher::step() {
  while (n_splits_ < options_.max_splits) {
    if (next_ >= marked_.size() && !mark()) return StepStatus::Done;
    const Marked& entry = marked_[next_];
    // A face split by an earlier bisection no longer exists; the next pass sees its halves.
    if (mesh_.boundary_face(entry.face).v != entry.v || !is_marked_face(mesh_, entry.face, options_, n_passes_ <= options_.ratio_passes)) {
      ++next_;
      continue;
    }
    // The face stays current until a bisection splits it: first those along its longest-edge path.
    int u, w;
    const int f = terminal_face(entry.face, &u, &w);
    const StepStatus status = split(f, u, w);
    if (status == StepStatus::Refused) ++next_;  // given up for this pass
    return status;
  }
  return StepStatus::Done;
}

void BoundaryEnricher::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh::core3d
