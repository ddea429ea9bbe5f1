// The overlap of two simplices by clipping: see simplex_overlap.h for the method and its tolerance.
#include "common/simplex_overlap.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace evomesh {
namespace {

// A distance within this fraction of the pair's size is zero: some tens of rounding errors of a
// distance computed from coordinates of that size (the header's "Tolerance and accuracy").
constexpr double kOnPlaneRelativeTolerance = 1e-14;

enum class Side : unsigned char { Inside, On, Outside };
static_assert(static_cast<int>(Side::Inside) == 0 && static_cast<int>(Side::On) == 1 &&
                  static_cast<int>(Side::Outside) == 2,
              "classify_pair computes a Side as 1 + outside - inside");

Side classify(double distance, double tolerance) {
  if (distance > tolerance) return Side::Outside;
  if (distance < -tolerance) return Side::Inside;
  return Side::On;
}

/// The points x with dot(normal, x - origin) <= 0, normal of unit length (so the signed distance
/// is a length, comparable with the tolerance).
struct HalfSpace {
  Point3 origin;
  Point3 normal;
};

double signed_distance(const HalfSpace& h, const Point3& x) { return dot(h.normal, sub(x, h.origin)); }

/// The point where the segment from an Inside point (distance < 0) to an Outside one (> 0) crosses
/// the plane. Always parametrised from the Inside end, so that the point does not depend on which
/// way round an edge is met.
Point3 crossing(const Point3& inside, double inside_distance, const Point3& outside, double outside_distance) {
  const double t = inside_distance / (inside_distance - outside_distance);
  return add(inside, times(t, sub(outside, inside)));
}

/// The box of the points and its On tolerance (the header's PreparedSimplex::low, high, tolerance).
template <int Dim, std::size_t N>
void box_and_tolerance(const std::array<Point3, N>& p, Point3& low, Point3& high, double& tolerance) {
  low = p[0];
  high = p[0];
  for (std::size_t i = 1; i < N; ++i)
    for (int d = 0; d < 3; ++d) {
      low[d] = std::min(low[d], p[i][d]);
      high[d] = std::max(high[d], p[i][d]);
    }
  double extent = 0.0;
  for (int d = 0; d < Dim; ++d) extent = std::max(extent, high[d] - low[d]);
  tolerance = kOnPlaneRelativeTolerance * extent;
}

/// Clamps the rounding of a flat intersection: never a negative measure.
Overlap nonnegative(const Overlap& o) { return o.measure > 0.0 ? o : Overlap{}; }

Overlap shifted_back(const Overlap& local, const Point3& origin) {
  return Overlap{local.measure, add(local.moment, times(local.measure, origin))};
}

enum class ClipResult { Unchanged, Clipped, Empty };

// Face k of a simplex (PreparedSimplex::normal): the vertex its plane is taken through, and the one
// vertex not on it.
template <int Dim>
constexpr int face_origin(int k) {
  return Dim == 3 ? (k == 0 ? 1 : 0) : k;
}
template <int Dim>
constexpr int off_face(int k) {
  return Dim == 3 ? k : (k + 2) % 3;
}

// ---- 2D ------------------------------------------------------------------------------------------

double cross_2d(const Point3& u, const Point3& v) { return u[0] * v[1] - u[1] * v[0]; }

std::array<Point3, 3> flattened(const std::array<Point3, 3>& t) {
  return {Point3{t[0][0], t[0][1], 0.0}, Point3{t[1][0], t[1][1], 0.0}, Point3{t[2][0], t[2][1], 0.0}};
}

/// The integrals of the flat triangle t whose twice signed area is `twice_area`.
Overlap flat_triangle_integrals(const std::array<Point3, 3>& t, double twice_area) {
  Overlap result;
  result.measure = 0.5 * std::fabs(twice_area);
  const double third = result.measure / 3.0;
  result.moment = {third * (t[0][0] + t[1][0] + t[2][0]), third * (t[0][1] + t[1][1] + t[2][1]), 0.0};
  return result;
}

// A triangle clipped by three lines: each clip adds at most one vertex, so 6; room for twice that.
constexpr int kMaxPolygonVertices = 12;

/// source: the corner of the clipped triangle a vertex is (0..2), -1 for a crossing point.
struct Polygon {
  int n_vertices = 0;
  Point3 vertex[kMaxPolygonVertices];
  signed char source[kMaxPolygonVertices];
};

/// Clips `in` by the half-plane into `out`; a corner of the clipped triangle takes its distance and
/// side from the pair's classification (see clip_polyhedron).
ClipResult clip_polygon(const Polygon& in, const HalfSpace& line, const double* source_distance,
                        const Side* source_side, double tolerance, Polygon& out) {
  double distance[kMaxPolygonVertices];
  Side side[kMaxPolygonVertices];
  int n_inside = 0, n_outside = 0;
  for (int i = 0; i < in.n_vertices; ++i) {
    if (in.source[i] >= 0) {
      distance[i] = source_distance[in.source[i]];
      side[i] = source_side[in.source[i]];
    } else {
      distance[i] = signed_distance(line, in.vertex[i]);
      side[i] = classify(distance[i], tolerance);
    }
    n_inside += side[i] == Side::Inside;
    n_outside += side[i] == Side::Outside;
  }
  if (n_outside == 0) return ClipResult::Unchanged;
  if (n_inside == 0) return ClipResult::Empty;

  out.n_vertices = 0;
  auto push = [&out](const Point3& p, signed char source) {
    EVOMESH_ASSERT(out.n_vertices < kMaxPolygonVertices);
    out.vertex[out.n_vertices] = p;
    out.source[out.n_vertices++] = source;
  };
  for (int i = 0; i < in.n_vertices; ++i) {
    const int j = i + 1 == in.n_vertices ? 0 : i + 1;
    if (side[i] != Side::Outside) push(in.vertex[i], in.source[i]);
    if (side[i] == Side::Inside && side[j] == Side::Outside)
      push(crossing(in.vertex[i], distance[i], in.vertex[j], distance[j]), -1);
    else if (side[i] == Side::Outside && side[j] == Side::Inside)
      push(crossing(in.vertex[j], distance[j], in.vertex[i], distance[i]), -1);
  }
  return out.n_vertices >= 3 ? ClipResult::Clipped : ClipResult::Empty;
}

Overlap polygon_integrals(const Polygon& polygon) {
  if (polygon.n_vertices < 3) return {};
  const Point3& origin = polygon.vertex[0];
  double twice_area = 0.0, x_sum = 0.0, y_sum = 0.0;  // the moment relative to origin, times 6
  for (int i = 1; i + 1 < polygon.n_vertices; ++i) {
    const Point3 u = sub(polygon.vertex[i], origin);
    const Point3 v = sub(polygon.vertex[i + 1], origin);
    const double triangle = cross_2d(u, v);
    twice_area += triangle;
    x_sum += triangle * (u[0] + v[0]);
    y_sum += triangle * (u[1] + v[1]);
  }
  Overlap result;
  result.measure = 0.5 * twice_area;
  result.moment = {result.measure * origin[0] + x_sum / 6.0, result.measure * origin[1] + y_sum / 6.0, 0.0};
  return nonnegative(result);
}

// ---- 3D ------------------------------------------------------------------------------------------

double six_signed_volume(const std::array<Point3, 4>& t) {
  return dot(sub(t[1], t[0]), cross(sub(t[2], t[0]), sub(t[3], t[0])));
}

/// The integrals of the tetrahedron t whose six signed volume is `six_volume`.
Overlap tetrahedron_integrals_of(const std::array<Point3, 4>& t, double six_volume) {
  Overlap result;
  result.measure = std::fabs(six_volume) / 6.0;
  const double quarter = result.measure / 4.0;
  for (int d = 0; d < 3; ++d) result.moment[d] = quarter * (t[0][d] + t[1][d] + t[2][d] + t[3][d]);
  return result;
}

/// The faces of a right-handed tetrahedron, face k opposite vertex k, each counter-clockwise seen
/// from outside (its normal (v1 - v0) x (v2 - v0) points out).
constexpr int kTetrahedronFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
static_assert(kTetrahedronFaces[0][0] == face_origin<3>(0) && kTetrahedronFaces[1][0] == face_origin<3>(1) &&
                  kTetrahedronFaces[2][0] == face_origin<3>(2) && kTetrahedronFaces[3][0] == face_origin<3>(3),
              "PreparedSimplex<3>::normal[k] is taken through the face's first vertex");

// A tetrahedron clipped by four planes has at most 8 faces of at most 7 vertices and 12 vertices in
// exact arithmetic; points near a plane can add a few (a vertex kept On a plane plus the crossings
// near it), and a face dropped as degenerate can leave its points in the array. Wide margins, asserted.
constexpr int kMaxPolyhedronVertices = 64;
constexpr int kMaxPolyhedronFaces = 32;
constexpr int kMaxPolyhedronCorners = 192;  // the face cycles' lengths, summed
constexpr int kMaxCrossings = 64;           // edges crossed by one plane
constexpr int kMaxCapEdges = 64;            // cut edges made by one plane
constexpr int kMaxFaceCuts = 16;            // outside runs of one face (1 unless points are near the plane)

/// A closed polyhedral surface: face f is the cycle corner2vertex[face_begin[f] .. face_begin[f + 1]),
/// counter-clockwise seen from outside. Every directed edge of a face appears reversed in another
/// face (the surface is closed), which is what makes the volume independent of the reference point.
/// source: the corner of the clipped tetrahedron a vertex is (0..3), -1 for a crossing point.
struct Polyhedron {
  int n_vertices;
  int n_faces;
  Point3 vertex[kMaxPolyhedronVertices];
  signed char source[kMaxPolyhedronVertices];
  int face_begin[kMaxPolyhedronFaces + 1];
  int corner2vertex[kMaxPolyhedronCorners];
};

void set_tetrahedron(const std::array<Point3, 4>& t, Polyhedron& p) {
  p.n_vertices = 4;
  for (int i = 0; i < 4; ++i) {
    p.vertex[i] = t[i];
    p.source[i] = static_cast<signed char>(i);
  }
  p.n_faces = 4;
  for (int k = 0; k < 4; ++k) {
    p.face_begin[k] = 3 * k;
    for (int c = 0; c < 3; ++c) p.corner2vertex[3 * k + c] = kTetrahedronFaces[k][c];
  }
  p.face_begin[4] = 12;
}

/// Clips `in` by the half-space into `out` (see the header's method, step 3). A vertex of `in` that is
/// a corner of the clipped tetrahedron (source >= 0) takes its distance and side from the pair's
/// classification, source_distance / source_side; the others are measured. `out` means something only
/// when the result is Clipped.
ClipResult clip_polyhedron(const Polyhedron& in, const HalfSpace& plane, const double* source_distance,
                           const Side* source_side, double tolerance, Polyhedron& out) {
  double distance[kMaxPolyhedronVertices];
  Side side[kMaxPolyhedronVertices];
  int n_inside = 0, n_outside = 0;
  for (int v = 0; v < in.n_vertices; ++v) {
    if (in.source[v] >= 0) {
      distance[v] = source_distance[in.source[v]];
      side[v] = source_side[in.source[v]];
    } else {
      distance[v] = signed_distance(plane, in.vertex[v]);
      side[v] = classify(distance[v], tolerance);
    }
    n_inside += side[v] == Side::Inside;
    n_outside += side[v] == Side::Outside;
  }
  if (n_outside == 0) return ClipResult::Unchanged;
  if (n_inside == 0) return ClipResult::Empty;

  // Kept vertices are numbered on first use, so a vertex no face keeps is not carried on (only the
  // points of a face dropped as degenerate can be left unreferenced; they lie on the plane, in the
  // polyhedron's closure, and change nothing).
  int old2new[kMaxPolyhedronVertices];
  std::fill(old2new, old2new + in.n_vertices, -1);
  out.n_vertices = 0;
  auto add_vertex = [&out](const Point3& p, signed char source) {
    EVOMESH_ASSERT(out.n_vertices < kMaxPolyhedronVertices);
    out.vertex[out.n_vertices] = p;
    out.source[out.n_vertices] = source;
    return out.n_vertices++;
  };
  auto kept_vertex = [&](int v) {
    if (old2new[v] < 0) old2new[v] = add_vertex(in.vertex[v], in.source[v]);
    return old2new[v];
  };
  // One crossing point per crossed edge, found again by the edge's other face.
  int crossing_inside[kMaxCrossings], crossing_outside[kMaxCrossings], crossing2vertex[kMaxCrossings];
  int n_crossings = 0;
  auto crossing_vertex = [&](int inside, int outside) {
    for (int c = 0; c < n_crossings; ++c)
      if (crossing_inside[c] == inside && crossing_outside[c] == outside) return crossing2vertex[c];
    EVOMESH_ASSERT(n_crossings < kMaxCrossings);
    crossing_inside[n_crossings] = inside;
    crossing_outside[n_crossings] = outside;
    crossing2vertex[n_crossings] =
        add_vertex(crossing(in.vertex[inside], distance[inside], in.vertex[outside], distance[outside]), -1);
    return crossing2vertex[n_crossings++];
  };
  int cap_from[kMaxCapEdges], cap_to[kMaxCapEdges];
  int n_cap_edges = 0;

  out.n_faces = 0;
  out.face_begin[0] = 0;
  int n_corners = 0;
  auto push_corner = [&](int v) {
    EVOMESH_ASSERT(n_corners < kMaxPolyhedronCorners);
    out.corner2vertex[n_corners++] = v;
  };
  auto commit_face = [&](int first_corner) {
    if (n_corners - first_corner < 3) {
      // A face reduced to a point or to an edge and back: its edges cancel each other, dropping it
      // keeps the surface closed.
      n_corners = first_corner;
      return;
    }
    EVOMESH_ASSERT(out.n_faces < kMaxPolyhedronFaces);
    out.face_begin[++out.n_faces] = n_corners;
  };

  for (int f = 0; f < in.n_faces; ++f) {
    const int begin = in.face_begin[f];
    const int size = in.face_begin[f + 1] - begin;
    const int* face = in.corner2vertex + begin;
    // Start the walk at a kept corner, so that every outside run is entered and left within it.
    int start = 0;
    while (start < size && side[face[start]] == Side::Outside) ++start;
    if (start == size) continue;  // the whole face is outside

    const int first_corner = n_corners;
    int cut_after[kMaxFaceCuts];  // output positions followed by a cut edge
    int n_cuts = 0;
    // The corners from start around the cycle (walked without a division: this loop is the hot one).
    int c = start, v = face[c];
    Side side_v = side[v];
    for (int step = 0; step < size; ++step) {
      c = c + 1 == size ? 0 : c + 1;
      const int w = face[c];
      const Side side_w = side[w];
      if (side_v != Side::Outside) push_corner(kept_vertex(v));
      if (side_v == Side::Inside && side_w == Side::Outside)
        push_corner(crossing_vertex(v, w));
      else if (side_v == Side::Outside && side_w == Side::Inside)
        push_corner(crossing_vertex(w, v));
      if (side_v != Side::Outside && side_w == Side::Outside) {
        EVOMESH_ASSERT(n_cuts < kMaxFaceCuts);
        cut_after[n_cuts++] = n_corners - 1;
      }
      v = w;
      side_v = side_w;
    }
    const int n_face_corners = n_corners - first_corner;
    for (int k = 0; k < n_cuts; ++k) {
      const int from = out.corner2vertex[cut_after[k]];
      const int next = cut_after[k] + 1 - first_corner;  // at most n_face_corners
      const int to = out.corner2vertex[first_corner + (next == n_face_corners ? 0 : next)];
      if (from == to) continue;
      EVOMESH_ASSERT(n_cap_edges < kMaxCapEdges);
      cap_from[n_cap_edges] = to;
      cap_to[n_cap_edges] = from;
      ++n_cap_edges;
    }
    commit_face(first_corner);
  }

  // The cap: the reversed cut edges enter and leave every vertex equally often (the clipped faces'
  // edges other than the cuts cancel in pairs), so following unused edges always returns to the start.
  bool used[kMaxCapEdges] = {};
  for (int e = 0; e < n_cap_edges; ++e) {
    if (used[e]) continue;
    const int first_corner = n_corners;
    const int start = cap_from[e];
    used[e] = true;
    push_corner(start);
    int current = cap_to[e];
    while (current != start) {
      int next = -1;
      for (int g = 0; g < n_cap_edges && next < 0; ++g)
        if (!used[g] && cap_from[g] == current) next = g;
      EVOMESH_ASSERT_MSG(next >= 0, "the cut edges of a clip must form closed cycles");
      used[next] = true;
      push_corner(current);
      current = cap_to[next];
    }
    commit_face(first_corner);
  }
  return out.n_faces > 0 ? ClipResult::Clipped : ClipResult::Empty;
}

/// Volume and moment by the divergence theorem: signed tetrahedra from a reference point to a fan of
/// each face. The reference is the mean of the vertices, inside the convex polyhedron, so that no
/// tetrahedron is negative and the sum does not cancel; each determinant takes its face's fan edges,
/// so its rounding scales with the face's area times the distance to the reference, not with the
/// polyhedron's size cubed: about eps relative to the volume, even for a polyhedron of many faces.
Overlap polyhedron_integrals(const Polyhedron& p) {
  if (p.n_faces == 0) return {};
  Point3 reference{0.0, 0.0, 0.0};
  for (int v = 0; v < p.n_vertices; ++v) reference = add(reference, p.vertex[v]);
  reference = times(1.0 / p.n_vertices, reference);
  double six_volume = 0.0;
  Point3 moment_sum{0.0, 0.0, 0.0};  // 24 times the moment relative to the reference
  for (int f = 0; f < p.n_faces; ++f) {
    const int begin = p.face_begin[f], end = p.face_begin[f + 1];
    const Point3& apex = p.vertex[p.corner2vertex[begin]];
    const Point3 u = sub(apex, reference);
    for (int c = begin + 1; c + 1 < end; ++c) {
      const Point3 v = sub(p.vertex[p.corner2vertex[c]], apex);
      const Point3 w = sub(p.vertex[p.corner2vertex[c + 1]], apex);
      const double tetrahedron = dot(u, cross(v, w));
      six_volume += tetrahedron;
      // The tetrahedron's centroid relative to the reference, times 4: u + (u + v) + (u + w).
      moment_sum = add(moment_sum, times(tetrahedron, add(times(3.0, u), add(v, w))));
    }
  }
  Overlap result;
  result.measure = six_volume / 6.0;
  result.moment = add(times(result.measure, reference), times(1.0 / 24.0, moment_sum));
  return nonnegative(result);
}

// ---- Preparation and classification -------------------------------------------------------------

template <int Dim>
PreparedSimplex<Dim> prepare(const std::array<Point3, Dim + 1>& x) {
  constexpr int N = Dim + 1;
  PreparedSimplex<Dim> s;
  s.corners = x;
  s.vertex = x;
  if (Dim == 2)
    for (Point3& p : s.vertex) p[2] = 0.0;
  for (int i = 0; i < N; ++i) s.local[i] = sub(s.vertex[i], s.vertex[0]);
  box_and_tolerance<Dim>(s.vertex, s.low, s.high, s.tolerance);

  // The signed measure (times 2 or 6) in the given order, from the local frame: the very numbers
  // triangle_integrals / tetrahedron_integrals compute (their sub(t[i], t[0]) is local[i]).
  double signed_measure = 0.0;
  if constexpr (Dim == 2) {
    signed_measure = cross_2d(s.local[1], s.local[2]);
    s.integrals = flat_triangle_integrals(s.vertex, signed_measure);
  } else {
    signed_measure = dot(s.local[1], cross(s.local[2], s.local[3]));
    s.integrals = tetrahedron_integrals_of(s.vertex, signed_measure);
  }
  if (signed_measure == 0.0) return s;  // degenerate
  if (signed_measure < 0.0) {
    std::swap(s.vertex[Dim - 1], s.vertex[Dim]);
    std::swap(s.local[Dim - 1], s.local[Dim]);
  }

  for (int k = 0; k < N; ++k) {
    if constexpr (Dim == 2) {
      // Edge k from vertex k to k + 1, the triangle (counter-clockwise) on its left.
      const Point3& p = s.local[k];
      const Point3& q = s.local[(k + 1) % 3];
      const double dx = q[0] - p[0], dy = q[1] - p[1];
      const double length = std::sqrt(dx * dx + dy * dy);
      if (length == 0.0) return s;
      s.normal[k] = {dy / length, -dx / length, 0.0};
    } else {
      const Point3& p0 = s.local[kTetrahedronFaces[k][0]];
      const Point3 normal =
          cross(sub(s.local[kTetrahedronFaces[k][1]], p0), sub(s.local[kTetrahedronFaces[k][2]], p0));
      const double length = norm(normal);
      if (length == 0.0) return s;
      s.normal[k] = times(1.0 / length, normal);
    }
  }
  s.degenerate = false;
  return s;
}

/// What the vertices of a say about the planes of b, each vertex classified once against each
/// plane, and whether the converse found a vertex of b outside a.
template <int Dim>
struct PairClassification {
  static constexpr int N = Dim + 1;
  double distance[2 * N][N];  // [plane k of b][vertex i of a], then [N + plane k of a][vertex j of b]
  Side side[N][N];            // [plane k of b][vertex i of a]
  bool cuts[N];               // plane k of b has a vertex of a Outside
  bool a_in_b;                // no vertex of a Outside a plane of b
  bool b_in_a;                // no vertex of b Outside a plane of a
};

/// The points against one plane, as bit masks: bit i of `inside` (`outside`) when point i is Inside
/// (Outside). The points in `on` (equal to a vertex of the plane's face) are On whatever their computed
/// distance. Written without a branch: the sides of a patch's pairs follow no pattern a predictor learns.
template <std::size_t N>
void test_plane(const Point3& normal, const Point3& origin, const std::array<Point3, N>& points, unsigned on,
                double tolerance, double* distance, unsigned& inside, unsigned& outside) {
  unsigned in = 0, out = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double d = dot(normal, sub(points[i], origin));  // signed_distance
    distance[i] = d;
    in |= static_cast<unsigned>(d < -tolerance) << i;     // classify
    out |= static_cast<unsigned>(d > tolerance) << i;
  }
  inside = in & ~on;
  outside = out & ~on;
}

/// The classification of the header's step 2, with b_local the vertices of b in a's frame. False as
/// soon as a plane separates a from b (the rest of `c` is then meaningless).
template <int Dim>
bool classify_pair(const PreparedSimplex<Dim>& a, const PreparedSimplex<Dim>& b,
                   const std::array<Point3, Dim + 1>& b_local, double tolerance, PairClassification<Dim>& c) {
  constexpr int N = Dim + 1;
  // Exactly shared vertices: bit j of equal[i] (bit i of equal_t[j]) when vertex i of a is vertex j
  // of b. A simplex that is not degenerate has distinct vertices (two equal ones give a face normal of
  // zero length), so each row and column has at most one bit. The x coordinates are compared first,
  // all 16 (or 9) pairs without a branch; y and z only where x is equal.
  unsigned equal[N] = {}, equal_t[N] = {};
  for (int i = 0; i < N; ++i) {
    unsigned candidates = 0;
    for (int j = 0; j < N; ++j) candidates |= static_cast<unsigned>(a.vertex[i][0] == b.vertex[j][0]) << j;
    if (candidates == 0) continue;
    for (int j = 0; j < N; ++j)
      if ((candidates >> j & 1u) && a.vertex[i][1] == b.vertex[j][1] && a.vertex[i][2] == b.vertex[j][2]) {
        equal[i] = 1u << j;
        equal_t[j] = 1u << i;
      }
  }
  unsigned shared_a = 0, shared_b = 0;
  for (int i = 0; i < N; ++i) {
    shared_a |= equal_t[i];
    shared_b |= equal[i];
  }
  // on[k], k < N: the vertices of a equal to a vertex of face k of b (all shared ones but the one
  // equal to the vertex off the face); on[N + k]: those of b equal to a vertex of face k of a.
  unsigned on[2 * N];
  for (int k = 0; k < N; ++k) {
    on[k] = shared_a & ~equal_t[off_face<Dim>(k)];
    on[N + k] = shared_b & ~equal[off_face<Dim>(k)];
  }
  // The planes through the most shared vertices first: the count of face k is that of its simplex,
  // less one when the vertex off the face is shared.
  int order[2 * N];
  int front = 0, back = 2 * N;
  for (int p = 0; p < 2 * N; ++p) {
    const unsigned shared = p < N ? shared_b : shared_a;
    if (shared >> off_face<Dim>(p < N ? p : p - N) & 1u)
      order[--back] = p;
    else
      order[front++] = p;
  }

  unsigned outside[2 * N];
  for (int n = 0; n < 2 * N; ++n) {
    const int p = order[n];
    const bool of_b = p < N;
    const int k = of_b ? p : p - N;
    const PreparedSimplex<Dim>& owner = of_b ? b : a;
    const Point3& origin = of_b ? b_local[face_origin<Dim>(k)] : a.local[face_origin<Dim>(k)];
    unsigned inside;
    test_plane(owner.normal[k], origin, of_b ? a.local : b_local, on[p], tolerance, c.distance[p], inside,
               outside[p]);
    if (inside == 0) return false;
    if (of_b)
      for (int i = 0; i < N; ++i)
        c.side[k][i] = static_cast<Side>(1 + static_cast<int>(outside[p] >> i & 1u) -
                                         static_cast<int>(inside >> i & 1u));  // Inside 0, On 1, Outside 2
  }
  unsigned any_b = 0, any_a = 0;
  for (int k = 0; k < N; ++k) {
    c.cuts[k] = outside[k] != 0;
    any_b |= outside[k];
    any_a |= outside[N + k];
  }
  c.a_in_b = any_b == 0;
  c.b_in_a = any_a == 0;
  return true;
}

/// a clipped by the planes of b that cut it, in a's frame.
Overlap clipped(const PreparedSimplex<2>& a, const PreparedSimplex<2>& b, const std::array<Point3, 3>& b_local,
                const PairClassification<2>& c, double tolerance) {
  Polygon buffers[2];
  int current = 0;
  buffers[0].n_vertices = 3;
  for (int i = 0; i < 3; ++i) {
    buffers[0].vertex[i] = a.local[i];
    buffers[0].source[i] = static_cast<signed char>(i);
  }
  for (int k = 0; k < 3; ++k) {
    if (!c.cuts[k]) continue;  // a lies in this half-plane, and so does what is left of it
    const HalfSpace line{b_local[face_origin<2>(k)], b.normal[k]};
    switch (clip_polygon(buffers[current], line, c.distance[k], c.side[k], tolerance, buffers[1 - current])) {
      case ClipResult::Empty: return {};
      case ClipResult::Unchanged: break;
      case ClipResult::Clipped: current = 1 - current; break;
    }
  }
  return polygon_integrals(buffers[current]);
}

Overlap clipped(const PreparedSimplex<3>& a, const PreparedSimplex<3>& b, const std::array<Point3, 4>& b_local,
                const PairClassification<3>& c, double tolerance) {
  Polyhedron buffers[2];
  int current = 0;
  set_tetrahedron(a.local, buffers[0]);
  for (int k = 0; k < 4; ++k) {
    if (!c.cuts[k]) continue;  // a lies in this half-space, and so does what is left of it
    const HalfSpace plane{b_local[face_origin<3>(k)], b.normal[k]};
    switch (clip_polyhedron(buffers[current], plane, c.distance[k], c.side[k], tolerance, buffers[1 - current])) {
      case ClipResult::Empty: return {};
      case ClipResult::Unchanged: break;
      case ClipResult::Clipped: current = 1 - current; break;
    }
  }
  return polyhedron_integrals(buffers[current]);
}

/// The rejection of prepared_overlap by boxes, before anything is prepared: the same boxes and
/// tolerances as prepare's, so the same decision.
template <int Dim>
bool boxes_may_overlap(const std::array<Point3, Dim + 1>& a, const std::array<Point3, Dim + 1>& b) {
  Point3 a_low, a_high, b_low, b_high;
  double a_tolerance, b_tolerance;
  box_and_tolerance<Dim>(a, a_low, a_high, a_tolerance);
  box_and_tolerance<Dim>(b, b_low, b_high, b_tolerance);
  return detail::prepared_boxes_overlap<Dim>(a_low, a_high, b_low, b_high, std::max(a_tolerance, b_tolerance));
}

}  // namespace

// ---- Preparation and the prepared overlap --------------------------------------------------------

template <int Dim>
PreparedSimplex<Dim> prepare_simplex(const std::array<Point3, Dim + 1>& x) {
  return prepare<Dim>(x);
}

template PreparedSimplex<2> prepare_simplex<2>(const std::array<Point3, 3>& x);
template PreparedSimplex<3> prepare_simplex<3>(const std::array<Point3, 4>& x);

namespace detail {

template <int Dim>
Overlap prepared_overlap_unboxed(const PreparedSimplex<Dim>& a, const PreparedSimplex<Dim>& b, double tolerance) {
  constexpr int N = Dim + 1;
  const Point3& origin = a.vertex[0];
  std::array<Point3, N> b_local;
  for (int j = 0; j < N; ++j) b_local[j] = sub(b.vertex[j], origin);
  PairClassification<Dim> c;
  if (!classify_pair(a, b, b_local, tolerance, c)) return {};
  if (c.a_in_b) return a.integrals;
  if (c.b_in_a) return b.integrals;
  return shifted_back(clipped(a, b, b_local, c, tolerance), origin);
}

template Overlap prepared_overlap_unboxed<2>(const PreparedSimplex<2>&, const PreparedSimplex<2>&, double);
template Overlap prepared_overlap_unboxed<3>(const PreparedSimplex<3>&, const PreparedSimplex<3>&, double);

}  // namespace detail

// ---- Whole simplices -----------------------------------------------------------------------------

Overlap triangle_integrals(const std::array<Point3, 3>& a) {
  const std::array<Point3, 3> t = flattened(a);
  return flat_triangle_integrals(t, cross_2d(sub(t[1], t[0]), sub(t[2], t[0])));
}

Overlap tetrahedron_integrals(const std::array<Point3, 4>& a) {
  return tetrahedron_integrals_of(a, six_signed_volume(a));
}

// ---- Overlaps of simplices given by their corners --------------------------------------------------

Overlap triangle_overlap(const std::array<Point3, 3>& a, const std::array<Point3, 3>& b) {
  if (!boxes_may_overlap<2>(flattened(a), flattened(b))) return {};
  return prepared_overlap(prepare<2>(a), prepare<2>(b));
}

Overlap tetrahedron_overlap(const std::array<Point3, 4>& a, const std::array<Point3, 4>& b) {
  if (!boxes_may_overlap<3>(a, b)) return {};
  return prepared_overlap(prepare<3>(a), prepare<3>(b));
}

}  // namespace evomesh
