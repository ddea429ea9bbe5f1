// Exact contact tests between boundary facets and the search for improper pairs: see
// facet_intersection.h for what is decided and why it is complete.
#include "common/facet_intersection.h"

#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace evomesh {

namespace {

using Planar = std::array<double, 2>;

int sign(Orientation o) { return static_cast<int>(o); }
int compare(double a, double b) { return (a > b) - (a < b); }

// orient3d, with the commonest exactly coplanar case first: four points with one equal coordinate
// (a face of an axis-aligned boundary and its neighbours) have a zero row, so a zero determinant,
// which the predicate would reach only through its slow exact stage.
Orientation orient3d_quick(const double* a, const double* b, const double* c, const double* d) {
  for (int k = 0; k < 3; ++k)
    if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return Orientation::Zero;
  return orient3d(a, b, c, d);
}

// The same for orient2d: three points on one horizontal or vertical line (a rectangle's side).
Orientation orient2d_quick(const double* a, const double* b, const double* c) {
  if ((a[0] == b[0] && a[0] == c[0]) || (a[1] == b[1] && a[1] == c[1])) return Orientation::Zero;
  return orient2d(a, b, c);
}
Orientation orient2d_quick(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return orient2d_quick(a.data(), b.data(), c.data());
}

// The side of plane abc on which p lies when the double determinant decides it beyond doubt, 0
// otherwise: for bucketing only, where 0 ("maybe on it") is the conservative answer. The bound, 1e-14
// of the permanent, is ten times Shewchuk's error bound for this expression.
int clear_side(const Point3& a, const Point3& b, const Point3& c, const Point3& p) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = p[0] - a[0], wy = p[1] - a[1], wz = p[2] - a[2];
  const double det = ux * (vy * wz - vz * wy) + uy * (vz * wx - vx * wz) + uz * (vx * wy - vy * wx);
  const double permanent = std::abs(ux) * (std::abs(vy * wz) + std::abs(vz * wy)) + std::abs(uy) * (std::abs(vz * wx) + std::abs(vx * wz)) +
                           std::abs(uz) * (std::abs(vx * wy) + std::abs(vy * wx));
  const double bound = 1e-14 * permanent;
  if (!(bound < 1e300)) return 0;
  return det > bound ? 1 : det < -bound ? -1 : 0;
}

FacetContact worse(FacetContact a, FacetContact b) { return static_cast<int>(a) > static_cast<int>(b) ? a : b; }

// clear_side for the line ab of the plane (z ignored); the bound is ten times Shewchuk's.
int clear_side_2(const Point3& a, const Point3& b, const Point3& p) {
  const double det = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
  const double bound = 4e-15 * (std::abs((b[0] - a[0]) * (p[1] - a[1])) + std::abs((b[1] - a[1]) * (p[0] - a[0])));
  if (!(bound < 1e300)) return 0;
  return det > bound ? 1 : det < -bound ? -1 : 0;
}

// ---- planar primitives (points as x, y; 3D callers pass projections) -------------------------------

// Two closed segments ab, cd with no vertex in common by index.
FacetContact closed_segments(const double* a, const double* b, const double* c, const double* d) {
  const int o1 = sign(orient2d_quick(a, b, c)), o2 = sign(orient2d_quick(a, b, d));
  if (o1 != 0 && o1 == o2) return FacetContact::None;
  const int o3 = sign(orient2d_quick(c, d, a)), o4 = sign(orient2d_quick(c, d, b));
  if (o3 != 0 && o3 == o4) return FacetContact::None;
  if (o1 == 0 && o2 == 0) {
    // Collinear: compare along x, or along y for a vertical line.
    const int k = a[0] != b[0] ? 0 : 1;
    const double low = std::max(std::min(a[k], b[k]), std::min(c[k], d[k]));
    const double high = std::min(std::max(a[k], b[k]), std::max(c[k], d[k]));
    if (low > high) return FacetContact::None;
    return low == high ? FacetContact::Touching : FacetContact::Overlapping;
  }
  if (o1 == 0 || o2 == 0 || o3 == 0 || o4 == 0) return FacetContact::Touching;
  return FacetContact::Crossing;
}

// -1 outside, 0 on the boundary, 1 strictly inside the closed triangle abc (non-degenerate).
int in_triangle(const double* a, const double* b, const double* c, const double* p) {
  const int o1 = sign(orient2d_quick(a, b, p)), o2 = sign(orient2d_quick(b, c, p)), o3 = sign(orient2d_quick(c, a, p));
  const bool negative = o1 < 0 || o2 < 0 || o3 < 0, positive = o1 > 0 || o2 > 0 || o3 > 0;
  if (negative && positive) return -1;
  return o1 != 0 && o2 != 0 && o3 != 0 ? 1 : 0;
}

// Whether direction p - v lies in the closed angle (v; e, f) (less than 180 degrees, non-degenerate).
bool in_angle(const double* v, const double* e, const double* f, const double* p) {
  const int o = sign(orient2d_quick(v, e, f));
  return sign(orient2d_quick(v, e, p)) * o >= 0 && sign(orient2d_quick(v, p, f)) * o >= 0;
}

// ---- projection of coplanar points on a coordinate plane ------------------------------------------

// The coordinate dropped so that the projection of triangle abc keeps a non-zero area: 0 keeps
// (y, z), 1 (z, x), 2 (x, y), each the cyclic order whose orientation is the sign of that component
// of the normal. -1 for a degenerate triangle.
int drop_axis(const Point3& a, const Point3& b, const Point3& c) {
  // The largest component of the double normal, when it clearly exceeds its rounding error (about
  // 1e-15 of |u| |v|: then its exact sign is that of the double); otherwise the exact search.
  const Point3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {std::abs(u[1] * v[2] - u[2] * v[1]), std::abs(u[2] * v[0] - u[0] * v[2]), std::abs(u[0] * v[1] - u[1] * v[0])};
  const int k = n[0] > n[1] ? (n[0] > n[2] ? 0 : 2) : (n[1] > n[2] ? 1 : 2);
  const double scale = (std::abs(u[0]) + std::abs(u[1]) + std::abs(u[2])) * (std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]));
  if (n[k] > 1e-13 * scale) return k;
  for (int j : {2, 0, 1}) {
    const Planar pa{a[(j + 1) % 3], a[(j + 2) % 3]}, pb{b[(j + 1) % 3], b[(j + 2) % 3]}, pc{c[(j + 1) % 3], c[(j + 2) % 3]};
    if (orient2d_quick(pa, pb, pc) != Orientation::Zero) return j;
  }
  return -1;
}

Planar project(const Point3& p, int k) { return {p[(k + 1) % 3], p[(k + 2) % 3]}; }

// Two coplanar triangles with no vertex in common by index.
FacetContact coplanar_triangles(const std::array<Point3, 3>& s, const std::array<Point3, 3>& t) {
  const int k = drop_axis(s[0], s[1], s[2]);
  if (k < 0 || drop_axis(t[0], t[1], t[2]) < 0) return FacetContact::None;
  std::array<Planar, 3> ps, pt;
  for (int i = 0; i < 3; ++i) {
    ps[static_cast<std::size_t>(i)] = project(s[static_cast<std::size_t>(i)], k);
    pt[static_cast<std::size_t>(i)] = project(t[static_cast<std::size_t>(i)], k);
  }
  // Separating axes first: two closed triangles are disjoint exactly when the line of an edge of
  // one leaves the other strictly on its outer side (the common case, a few orientations).
  for (int pass = 0; pass < 2; ++pass) {
    const std::array<Planar, 3>& a = pass == 0 ? ps : pt;
    const std::array<Planar, 3>& b = pass == 0 ? pt : ps;
    for (int i = 0; i < 3; ++i) {
      const Planar& p = a[static_cast<std::size_t>(i)];
      const Planar& q = a[static_cast<std::size_t>((i + 1) % 3)];
      const int inner = sign(orient2d_quick(p, q, a[static_cast<std::size_t>((i + 2) % 3)]));
      bool separated = true;
      for (int j = 0; j < 3 && separated; ++j) separated = sign(orient2d_quick(p, q, b[static_cast<std::size_t>(j)])) == -inner;
      if (separated) return FacetContact::None;
    }
  }
  FacetContact result = FacetContact::None;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const FacetContact c = closed_segments(ps[static_cast<std::size_t>(i)].data(), ps[static_cast<std::size_t>((i + 1) % 3)].data(),
                                             pt[static_cast<std::size_t>(j)].data(), pt[static_cast<std::size_t>((j + 1) % 3)].data());
      // Coplanar edges crossing properly: the triangles share an area.
      result = worse(result, c == FacetContact::Crossing ? FacetContact::Overlapping : c == FacetContact::None ? c : FacetContact::Touching);
    }
  for (int i = 0; i < 3; ++i) {
    const int a = in_triangle(pt[0].data(), pt[1].data(), pt[2].data(), ps[static_cast<std::size_t>(i)].data());
    const int b = in_triangle(ps[0].data(), ps[1].data(), ps[2].data(), pt[static_cast<std::size_t>(i)].data());
    if (a > 0 || b > 0) result = FacetContact::Overlapping;
    else if (a == 0 || b == 0) result = worse(result, FacetContact::Touching);
  }
  return result;
}

// The closed segment pq against the closed non-degenerate triangle abc of space.
FacetContact segment_triangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b, const Point3& c) {
  const int op = sign(orient3d_quick(a.data(), b.data(), c.data(), p.data())), oq = sign(orient3d_quick(a.data(), b.data(), c.data(), q.data()));
  if (op != 0 && op == oq) return FacetContact::None;
  if (op == 0 || oq == 0) {
    const int k = drop_axis(a, b, c);
    if (k < 0) return FacetContact::None;
    const Planar pa = project(a, k), pb = project(b, k), pc = project(c, k), pp = project(p, k), pq = project(q, k);
    if (op == 0 && in_triangle(pa.data(), pb.data(), pc.data(), pp.data()) >= 0) return FacetContact::Touching;
    if (oq == 0 && in_triangle(pa.data(), pb.data(), pc.data(), pq.data()) >= 0) return FacetContact::Touching;
    if (op != 0 || oq != 0) return FacetContact::None;
    // The segment lies in the plane, both ends outside the triangle: it meets it through an edge.
    const Planar* corner[3] = {&pa, &pb, &pc};
    for (int i = 0; i < 3; ++i)
      if (closed_segments(pp.data(), pq.data(), corner[i]->data(), corner[(i + 1) % 3]->data()) != FacetContact::None)
        return FacetContact::Touching;
    return FacetContact::None;
  }
  // p and q strictly on either side: the line pq meets the closed triangle when its three
  // orientations against the triangle's edges do not disagree.
  const int s1 = sign(orient3d_quick(p.data(), q.data(), a.data(), b.data()));
  const int s2 = sign(orient3d_quick(p.data(), q.data(), b.data(), c.data()));
  const int s3 = sign(orient3d_quick(p.data(), q.data(), c.data(), a.data()));
  const bool negative = s1 < 0 || s2 < 0 || s3 < 0, positive = s1 > 0 || s2 > 0 || s3 > 0;
  if (negative && positive) return FacetContact::None;
  return s1 != 0 && s2 != 0 && s3 != 0 ? FacetContact::Crossing : FacetContact::Touching;
}

// Triangles (v, b, c) and (v, e, f) sharing exactly vertex v.
FacetContact triangles_sharing_vertex(const Point3& v, const Point3& b, const Point3& c, const Point3& e, const Point3& f) {
  const int oe = sign(orient3d_quick(v.data(), b.data(), c.data(), e.data())), of = sign(orient3d_quick(v.data(), b.data(), c.data(), f.data()));
  if (oe != 0 && oe == of) return FacetContact::None;
  const int ob = sign(orient3d_quick(v.data(), e.data(), f.data(), b.data())), oc = sign(orient3d_quick(v.data(), e.data(), f.data(), c.data()));
  if (ob != 0 && ob == oc) return FacetContact::None;
  const int ks = drop_axis(v, b, c), kt = drop_axis(v, e, f);
  if (ks < 0 || kt < 0) return FacetContact::None;
  if (oe == 0 && of == 0) {
    // Coplanar: they share more than v exactly when their angles at v overlap.
    const Planar pv = project(v, ks), pb = project(b, ks), pc = project(c, ks), pe = project(e, ks), pf = project(f, ks);
    if (in_angle(pv.data(), pe.data(), pf.data(), pb.data()) || in_angle(pv.data(), pe.data(), pf.data(), pc.data()) ||
        in_angle(pv.data(), pb.data(), pc.data(), pe.data()) || in_angle(pv.data(), pb.data(), pc.data(), pf.data()))
      return FacetContact::Overlapping;
    return FacetContact::None;
  }
  // Not coplanar: the intersection is a segment from v whose other end lies on an edge of one.
  FacetContact result = worse(segment_triangle(b, c, v, e, f), segment_triangle(e, f, v, b, c));
  auto edge_in_angle = [](const Point3& v0, const Point3& e0, const Point3& f0, const Point3& p, int k) {
    const Planar pv = project(v0, k), pe = project(e0, k), pf = project(f0, k), pp = project(p, k);
    return in_angle(pv.data(), pe.data(), pf.data(), pp.data());
  };
  if ((ob == 0 && edge_in_angle(v, e, f, b, kt)) || (oc == 0 && edge_in_angle(v, e, f, c, kt)) ||
      (oe == 0 && edge_in_angle(v, b, c, e, ks)) || (of == 0 && edge_in_angle(v, b, c, f, ks)))
    result = worse(result, FacetContact::Touching);
  return result;
}

// ---- the search ------------------------------------------------------------------------------------

template <int Dim>
struct FacetTraits;

template <>
struct FacetTraits<2> {
  using Facet = std::array<int, 2>;
  static FacetContact contact(const std::vector<Point3>& x, const Facet& s, const Facet& t) { return segment_contact(x, s, t); }
  // Conservative: false only when the segment's line leaves every corner of the box strictly on one side.
  static bool line_meets(const std::vector<Point3>& x, const Facet& s, const Point3& low, const Point3& high) {
    const Point3& a = x[static_cast<std::size_t>(s[0])];
    const Point3& b = x[static_cast<std::size_t>(s[1])];
    int seen = 0;
    for (int i = 0; i < 4; ++i) {
      const Point3 corner{(i & 1) ? high[0] : low[0], (i & 2) ? high[1] : low[1], 0.0};
      const int o = clear_side_2(a, b, corner);
      if (o == 0) return true;
      seen |= o > 0 ? 1 : 2;
      if (seen == 3) return true;
    }
    return false;
  }
};

template <>
struct FacetTraits<3> {
  using Facet = std::array<int, 3>;
  static FacetContact contact(const std::vector<Point3>& x, const Facet& s, const Facet& t) { return triangle_contact(x, s, t); }
  static bool line_meets(const std::vector<Point3>& x, const Facet& s, const Point3& low, const Point3& high) {
    const Point3& a = x[static_cast<std::size_t>(s[0])];
    const Point3& b = x[static_cast<std::size_t>(s[1])];
    const Point3& c = x[static_cast<std::size_t>(s[2])];
    int seen = 0;
    for (int i = 0; i < 8; ++i) {
      const Point3 corner{(i & 1) ? high[0] : low[0], (i & 2) ? high[1] : low[1], (i & 4) ? high[2] : low[2]};
      const int o = clear_side(a, b, c, corner);
      if (o == 0) return true;
      seen |= o > 0 ? 1 : 2;
      if (seen == 3) return true;
    }
    return false;
  }
};

constexpr std::size_t kLeafSize = 24;
constexpr int kMaxDepth = 48;

template <int Dim>
std::vector<FacetPair> improper_pairs(const std::vector<Point3>& x, const std::vector<typename FacetTraits<Dim>::Facet>& facets,
                                      std::size_t max_pairs) {
  using Traits = FacetTraits<Dim>;
  const std::size_t n = facets.size();
  std::vector<Point3> low(n), high(n);
  Point3 root_low{0.0, 0.0, 0.0}, root_high{0.0, 0.0, 0.0};
  for (std::size_t f = 0; f < n; ++f) {
    low[f] = high[f] = x[static_cast<std::size_t>(facets[f][0])];
    for (int v : facets[f])
      for (int d = 0; d < Dim; ++d) {
        low[f][static_cast<std::size_t>(d)] = std::min(low[f][static_cast<std::size_t>(d)], x[static_cast<std::size_t>(v)][static_cast<std::size_t>(d)]);
        high[f][static_cast<std::size_t>(d)] = std::max(high[f][static_cast<std::size_t>(d)], x[static_cast<std::size_t>(v)][static_cast<std::size_t>(d)]);
      }
    for (int d = 0; d < Dim; ++d) {
      const std::size_t k = static_cast<std::size_t>(d);
      root_low[k] = f == 0 ? low[f][k] : std::min(root_low[k], low[f][k]);
      root_high[k] = f == 0 ? high[f][k] : std::max(root_high[k], high[f][k]);
    }
  }
  auto boxes_overlap = [&](const Point3& lo_a, const Point3& hi_a, const Point3& lo_b, const Point3& hi_b) {
    for (int d = 0; d < Dim; ++d)
      if (hi_a[static_cast<std::size_t>(d)] < lo_b[static_cast<std::size_t>(d)] || hi_b[static_cast<std::size_t>(d)] < lo_a[static_cast<std::size_t>(d)])
        return false;
    return true;
  };

  std::map<std::pair<int, int>, FacetContact> found;
  // The nodes to split, each a range of `pool` (the children's ranges are appended to it, so no
  // node owns an allocation; a finished leaf gives its range back).
  struct Node {
    Point3 low, high;
    std::size_t begin, end;
    int depth;
    int stalled;  // how many splits in a row kept all of the parent's facets in this node
  };
  std::vector<int> pool(n);
  for (std::size_t f = 0; f < n; ++f) pool[f] = static_cast<int>(f);
  pool.reserve(8 * n + 64);
  std::vector<Node> stack;
  if (n >= 2) stack.push_back({root_low, root_high, 0, n, 0, 0});
  // Whether facet i meets the closed box: inside it by its bounding box, or overlapping it and not
  // leaving its corners on one side.
  auto meets = [&](std::size_t i, const Point3& lo, const Point3& hi) {
    if (!boxes_overlap(low[i], high[i], lo, hi)) return false;
    bool inside = true;
    for (int d = 0; d < Dim; ++d)
      inside = inside && lo[static_cast<std::size_t>(d)] <= low[i][static_cast<std::size_t>(d)] && high[i][static_cast<std::size_t>(d)] <= hi[static_cast<std::size_t>(d)];
    return inside || Traits::line_meets(x, facets[i], lo, hi);
  };
  while (!stack.empty() && found.size() < max_pairs) {
    const Node node = stack.back();
    stack.pop_back();
    const std::size_t count = node.end - node.begin;
    bool leaf = count <= kLeafSize || node.depth >= kMaxDepth || node.stalled >= Dim;
    if (!leaf) {
      int axis = 0;
      for (int d = 1; d < Dim; ++d)
        if (node.high[static_cast<std::size_t>(d)] - node.low[static_cast<std::size_t>(d)] >
            node.high[static_cast<std::size_t>(axis)] - node.low[static_cast<std::size_t>(axis)])
          axis = d;
      const std::size_t k = static_cast<std::size_t>(axis);
      const double middle = 0.5 * (node.low[k] + node.high[k]);
      if (!(middle > node.low[k] && middle < node.high[k])) {
        leaf = true;
      } else {
        Node left{node.low, node.high, 0, 0, node.depth + 1, 0}, right{node.low, node.high, 0, 0, node.depth + 1, 0};
        left.high[k] = middle;
        right.low[k] = middle;
        // The right child's range first, so that the left one, split next, lies on top of the pool.
        right.begin = pool.size();
        for (std::size_t i = node.begin; i < node.end; ++i)
          if (const int f = pool[i]; meets(static_cast<std::size_t>(f), right.low, right.high)) pool.push_back(f);
        right.end = left.begin = pool.size();
        for (std::size_t i = node.begin; i < node.end; ++i)
          if (const int f = pool[i]; meets(static_cast<std::size_t>(f), left.low, left.high)) pool.push_back(f);
        left.end = pool.size();
        if (left.end - left.begin == count && right.end - right.begin == count) {
          leaf = true;  // this split separates nothing (facets crowding at one point)
          pool.resize(right.begin);
        } else {
          if (right.end - right.begin == count) right.stalled = node.stalled + 1;
          if (left.end - left.begin == count) left.stalled = node.stalled + 1;
          if (right.end - right.begin >= 2) stack.push_back(right);
          if (left.end - left.begin >= 2) stack.push_back(left);
        }
      }
    }
    if (!leaf) continue;
    for (std::size_t a = node.begin; a < node.end && found.size() < max_pairs; ++a)
      for (std::size_t b = a + 1; b < node.end && found.size() < max_pairs; ++b) {
        const int f = std::min(pool[a], pool[b]), g = std::max(pool[a], pool[b]);
        if (!boxes_overlap(low[static_cast<std::size_t>(f)], high[static_cast<std::size_t>(f)], low[static_cast<std::size_t>(g)], high[static_cast<std::size_t>(g)]))
          continue;
        if (!found.empty() && found.count({f, g})) continue;
        const FacetContact c = Traits::contact(x, facets[static_cast<std::size_t>(f)], facets[static_cast<std::size_t>(g)]);
        if (c != FacetContact::None) found[{f, g}] = c;
      }
    // Every node still on the stack lies below this leaf's range (children are appended above
    // their parent's siblings), so the pool shrinks back to it.
    pool.resize(node.begin);
  }
  std::vector<FacetPair> pairs;
  pairs.reserve(found.size());
  for (const auto& [key, contact] : found) pairs.push_back({key.first, key.second, contact});
  return pairs;
}

}  // namespace

FacetContact segment_contact(const std::vector<Point3>& x, const std::array<int, 2>& s, const std::array<int, 2>& t) {
  const Point3 &a = x[static_cast<std::size_t>(s[0])], &b = x[static_cast<std::size_t>(s[1])];
  const Point3 &c = x[static_cast<std::size_t>(t[0])], &d = x[static_cast<std::size_t>(t[1])];
  const bool same0 = s[0] == t[0] || s[0] == t[1], same1 = s[1] == t[0] || s[1] == t[1];
  if (same0 && same1) return FacetContact::Overlapping;
  if (!same0 && !same1) return closed_segments(a.data(), b.data(), c.data(), d.data());
  // One shared vertex v: improper when the other ends are collinear with it, on the same side.
  const Point3& v = same0 ? a : b;
  const Point3& p = same0 ? b : a;
  const Point3& q = (t[0] == s[0] || t[0] == s[1]) ? d : c;
  if (orient2d_quick(v.data(), p.data(), q.data()) != Orientation::Zero) return FacetContact::None;
  int sp = compare(p[0], v[0]), sq = compare(q[0], v[0]);
  if (sp == 0 && sq == 0) {
    sp = compare(p[1], v[1]);
    sq = compare(q[1], v[1]);
  }
  return sp == sq ? FacetContact::Overlapping : FacetContact::None;
}

FacetContact triangle_contact(const std::vector<Point3>& x, const std::array<int, 3>& s, const std::array<int, 3>& t) {
  auto at = [&](int v) -> const Point3& { return x[static_cast<std::size_t>(v)]; };
  int shared = 0;
  for (int a : s)
    for (int b : t) shared += a == b ? 1 : 0;
  if (shared >= 3) return FacetContact::Overlapping;
  auto in_t = [&](int v) { return v == t[0] || v == t[1] || v == t[2]; };
  if (shared == 2) {
    // Rotate s to (u, v, c) with c its own vertex, t to (u', v', f).
    int cs = 0, ct = 0;
    for (int i = 0; i < 3; ++i) {
      if (!in_t(s[static_cast<std::size_t>(i)])) cs = i;
      if (t[static_cast<std::size_t>(i)] != s[0] && t[static_cast<std::size_t>(i)] != s[1] && t[static_cast<std::size_t>(i)] != s[2]) ct = i;
    }
    const Point3& u = at(s[static_cast<std::size_t>((cs + 1) % 3)]);
    const Point3& v = at(s[static_cast<std::size_t>((cs + 2) % 3)]);
    const Point3& c = at(s[static_cast<std::size_t>(cs)]);
    const Point3& f = at(t[static_cast<std::size_t>(ct)]);
    if (orient3d_quick(u.data(), v.data(), c.data(), f.data()) != Orientation::Zero) return FacetContact::None;
    const int k = drop_axis(u, v, c);
    if (k < 0) return FacetContact::None;
    const Planar pu = project(u, k), pv = project(v, k), pc = project(c, k), pf = project(f, k);
    const Orientation oc = orient2d_quick(pu, pv, pc), of = orient2d_quick(pu, pv, pf);
    if (of == Orientation::Zero) return FacetContact::Touching;
    return oc == of ? FacetContact::Overlapping : FacetContact::None;
  }
  if (shared == 1) {
    int is = 0, it = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (s[static_cast<std::size_t>(i)] == t[static_cast<std::size_t>(j)]) { is = i; it = j; }
    return triangles_sharing_vertex(at(s[static_cast<std::size_t>(is)]), at(s[static_cast<std::size_t>((is + 1) % 3)]),
                                    at(s[static_cast<std::size_t>((is + 2) % 3)]), at(t[static_cast<std::size_t>((it + 1) % 3)]),
                                    at(t[static_cast<std::size_t>((it + 2) % 3)]));
  }
  const std::array<Point3, 3> ps{at(s[0]), at(s[1]), at(s[2])}, pt{at(t[0]), at(t[1]), at(t[2])};
  int o[3], p[3];
  for (int i = 0; i < 3; ++i) o[i] = sign(orient3d_quick(ps[0].data(), ps[1].data(), ps[2].data(), pt[static_cast<std::size_t>(i)].data()));
  if (o[0] != 0 && o[0] == o[1] && o[1] == o[2]) return FacetContact::None;
  for (int i = 0; i < 3; ++i) p[i] = sign(orient3d_quick(pt[0].data(), pt[1].data(), pt[2].data(), ps[static_cast<std::size_t>(i)].data()));
  if (p[0] != 0 && p[0] == p[1] && p[1] == p[2]) return FacetContact::None;
  if (o[0] == 0 && o[1] == 0 && o[2] == 0) return coplanar_triangles(ps, pt);
  FacetContact result = FacetContact::None;
  for (int i = 0; i < 3; ++i) {
    result = worse(result, segment_triangle(ps[static_cast<std::size_t>(i)], ps[static_cast<std::size_t>((i + 1) % 3)], pt[0], pt[1], pt[2]));
    result = worse(result, segment_triangle(pt[static_cast<std::size_t>(i)], pt[static_cast<std::size_t>((i + 1) % 3)], ps[0], ps[1], ps[2]));
  }
  return result;
}

std::vector<FacetPair> improper_segment_pairs(const std::vector<Point3>& points, const std::vector<std::array<int, 2>>& segments,
                                              std::size_t max_pairs) {
  return improper_pairs<2>(points, segments, max_pairs);
}

std::vector<FacetPair> improper_triangle_pairs(const std::vector<Point3>& points, const std::vector<std::array<int, 3>>& triangles,
                                               std::size_t max_pairs) {
  return improper_pairs<3>(points, triangles, max_pairs);
}

}  // namespace evomesh
