#include "core3d/surface_tetrahedralization.h"

#include "core3d/check.h"

#include "common/error.h"
#include "common/facet_intersection.h"
#include "common/predicates.h"
#include "common/element_quality.h"
#include "core3d/box_mesh.h"
#include "core3d/edge_swap.h"
#include "core3d/face_swap.h"
#include "core3d/vertex_insert.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

namespace evomesh::core3d {

namespace {

using Point2 = std::array<double, 2>;
using Triangle = std::array<int, 3>;

constexpr int kNoNode = std::numeric_limits<int>::max();

int next3(int i) { return i == 2 ? 0 : i + 1; }
int prev3(int i) { return i == 0 ? 2 : i - 1; }

std::int64_t line_of(const std::vector<std::int64_t>& lines, std::size_t i) { return i < lines.size() ? lines[i] : 0; }

std::string node_name(const MeshData& data, int i) {
  const std::size_t k = at(i);
  return std::to_string(k < data.point_file_ids.size() ? data.point_file_ids[k] : static_cast<std::int64_t>(i) + 1);
}

std::string facet_name(const MeshData& data, int f) {
  const std::int64_t line = line_of(data.facet_lines, at(f));
  return "facet " + std::to_string(f + 1) + (line > 0 ? " (line " + std::to_string(line) + ")" : std::string());
}

std::string file_prefix(const MeshData& data) { return data.source.empty() ? std::string("<input>") : data.source; }

const char* contact_name(FacetContact contact) {
  switch (contact) {
    case FacetContact::Crossing: return "cross";
    case FacetContact::Touching: return "touch";
    case FacetContact::Overlapping: return "overlap";
    default: return "meet";
  }
}

// ---- 1. Validation ------------------------------------------------------------------------------

bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  for (int k = 0; k < 3; ++k) {
    const int x = k, y = (k + 1) % 3;
    const Point2 pa{a[at(x)], a[at(y)]}, pb{b[at(x)], b[at(y)]}, pc{c[at(x)], c[at(y)]};
    if (orient2d(pa, pb, pc) != Orientation::Zero) return false;
  }
  return true;
}

std::vector<Triangle> validate_surface(const MeshData& s) {
  const std::string& file = s.source;
  if (s.dim != 3) throw InputError(file, 0, "not a surface in space (dimension " + std::to_string(s.dim) + ")");
  if (s.facets.size() % 3 != 0) throw InputError(file, 0, "the facet list is not a list of triangles");
  const std::size_t n = s.n_facets();
  if (n == 0) throw InputError(file, 0, "the surface has no facets");
  std::vector<Triangle> triangles(n);
  for (std::size_t f = 0; f < n; ++f) {
    const std::int64_t line = line_of(s.facet_lines, f);
    const std::string name = facet_name(s, static_cast<int>(f));
    Triangle& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      t[at(k)] = s.facets[3 * f + at(k)];
      if (t[at(k)] < 0 || at(t[at(k)]) >= s.n_points()) throw InputError(file, line, name + " names a node that does not exist");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) throw InputError(file, line, name + " repeats a node");
    if (collinear(s.points[at(t[0])], s.points[at(t[1])], s.points[at(t[2])]))
      throw InputError(file, line, name + " (nodes " + node_name(s, t[0]) + " " + node_name(s, t[1]) + " " + node_name(s, t[2]) +
                                       ") is degenerate: its corners are collinear");
  }
  {
    std::vector<std::pair<Triangle, int>> sorted(n);
    for (std::size_t f = 0; f < n; ++f) {
      Triangle k = triangles[f];
      std::sort(k.begin(), k.end());
      sorted[f] = {k, static_cast<int>(f)};
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < n; ++i)
      if (sorted[i].first == sorted[i - 1].first) {
        const int a = sorted[i - 1].second, b = sorted[i].second;
        throw InputError(file, line_of(s.facet_lines, at(b)), facet_name(s, a) + " and " + facet_name(s, b) + " have the same nodes");
      }
  }
  {
    std::vector<std::tuple<int, int, int>> edges;
    edges.reserve(3 * n);
    for (std::size_t f = 0; f < n; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[f][at(k)], b = triangles[f][at(next3(k))];
        edges.emplace_back(std::min(a, b), std::max(a, b), static_cast<int>(f));
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i + 1;
      while (j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) && std::get<1>(edges[j]) == std::get<1>(edges[i])) ++j;
      if (j - i == 1) {
        const int f = std::get<2>(edges[i]);
        throw InputError(file, line_of(s.facet_lines, at(f)),
                         "the surface is not closed: edge " + node_name(s, std::get<0>(edges[i])) + "-" + node_name(s, std::get<1>(edges[i])) + " of " +
                             facet_name(s, f) + " has no other facet");
      }
      i = j;
    }
  }
  const std::vector<FacetPair> pairs = improper_triangle_pairs(s.points, triangles, 1);
  if (!pairs.empty()) {
    const FacetPair& p = pairs.front();
    throw InputError(file, line_of(s.facet_lines, at(p.first)),
                     "the surface meets itself: " + facet_name(s, p.first) + " and " + facet_name(s, p.second) + " " + contact_name(p.contact));
  }
  return triangles;
}

// ---- 2. The insertion order ---------------------------------------------------------------------

std::uint64_t spread_bits(std::uint64_t x) {  // 21 bits to every third bit of 63
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

// BRIO (see the header): round r holds each node with probability 2^-(r+1), the rarest round first,
// each round in Morton order. A fixed-seed mt19937 (its sequence is fixed by the standard).
std::vector<int> insertion_order(const std::vector<Point3>& points, const std::vector<int>& nodes, const Point3& lo, const Point3& hi) {
  std::mt19937 random(20030611u);
  std::vector<std::pair<std::uint64_t, int>> keys;
  keys.reserve(nodes.size());
  for (int v : nodes) {
    std::uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double extent = hi[at(k)] - lo[at(k)];
      const double u = extent > 0 ? (points[at(v)][at(k)] - lo[at(k)]) / extent : 0.0;
      const auto q = static_cast<std::uint64_t>(std::clamp(u, 0.0, 1.0) * 2097151.0);
      code |= spread_bits(q) << k;
    }
    int round = 0;
    while (round < 30 && (random() & 1u)) ++round;
    keys.emplace_back((static_cast<std::uint64_t>(30 - round) << 58) ^ (code >> 5), v);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<int> order;
  order.reserve(keys.size());
  for (const auto& k : keys) order.push_back(k.second);
  return order;
}

// ---- 3. The facets' own triangulations ----------------------------------------------------------

struct Segment {
  int p = -1, q = -1;         // its input nodes, p < q
  std::vector<double> t;      // the parameters of its points along p -> q, increasing from 0 to 1
  std::vector<int> vertex;    // their vertices in the tetrahedralization
  std::vector<int> facets;    // the input facets holding it
};

struct FacetTriangle {
  std::array<int, 3> v;  // local points, counter-clockwise in the frame
  std::array<int, 3> n;  // across the edge opposite v[i]: a triangle, or -1 (a subsegment)
};

struct FacetPlane {
  Triangle corner{};               // input nodes, counter-clockwise in the frame
  std::array<int, 3> segment{};    // segment[k] joins corner k and corner k + 1
  Point3 origin{}, e1{}, e2{};     // the frame: origin at corner 0, e1 along its first edge
  std::vector<int> vertex;         // the tetrahedralization's vertex of each local point
  std::vector<Point2> uv;          // its frame coordinates
  std::vector<FacetTriangle> triangles;
};

Point2 circumcenter_2d(const Point2& a, const Point2& b, const Point2& c) {
  const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
  const double d = 2.0 * (bx * cy - by * cx);
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  return {a[0] + (cy * b2 - by * c2) / d, a[1] + (bx * c2 - cx * b2) / d};
}

double segment_distance_2d(const Point2& a, const Point2& b, const Point2& p) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  const double s = len2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = a[0] + s * dx - p[0], ey = a[1] + s * dy - p[1];
  return ex * ex + ey * ey;
}

void replace_neighbour(FacetPlane& f, int t, int from, int to) {
  if (t < 0) return;
  for (int& n : f.triangles[at(t)].n)
    if (n == from) {
      n = to;
      return;
    }
}

// Lawson flips from the triangles in `stack` (pairs: triangle, the corner holding the new point).
void legalize(FacetPlane& f, std::vector<std::pair<int, int>>& stack) {
  while (!stack.empty()) {
    const auto [t, j] = stack.back();
    stack.pop_back();
    const FacetTriangle T = f.triangles[at(t)];
    const int u = T.n[at(j)];
    if (u < 0) continue;
    const FacetTriangle U = f.triangles[at(u)];
    int k = 0;
    while (k < 3 && U.n[at(k)] != t) ++k;
    EVOMESH_ASSERT(k < 3);
    const int p = T.v[at(j)], a = T.v[at(next3(j))], b = T.v[at(prev3(j))], d = U.v[at(k)];
    const Point2 &up = f.uv[at(p)], &ua = f.uv[at(a)], &ub = f.uv[at(b)], &ud = f.uv[at(d)];
    if (incircle(up, ua, ub, ud) != Orientation::Positive) continue;
    if (orient2d(up, ua, ud) != Orientation::Positive || orient2d(up, ud, ub) != Orientation::Positive) continue;
    const int t_across_bp = T.n[at(next3(j))], t_across_pa = T.n[at(prev3(j))];
    const int u_across_ad = U.n[at(next3(k))], u_across_db = U.n[at(prev3(k))];
    f.triangles[at(t)] = FacetTriangle{{p, a, d}, {u_across_ad, u, t_across_pa}};
    f.triangles[at(u)] = FacetTriangle{{p, d, b}, {u_across_db, t_across_bp, t}};
    replace_neighbour(f, u_across_ad, u, t);
    replace_neighbour(f, t_across_bp, t, u);
    stack.emplace_back(t, 0);
    stack.emplace_back(u, 0);
  }
}

int add_local_point(FacetPlane& f, int vertex, const Point2& uv) {
  f.vertex.push_back(vertex);
  f.uv.push_back(uv);
  return static_cast<int>(f.vertex.size()) - 1;
}

int local_of(const FacetPlane& f, int vertex) {
  for (std::size_t i = 0; i < f.vertex.size(); ++i)
    if (f.vertex[i] == vertex) return static_cast<int>(i);
  return -1;
}

// Splits the edge opposite corner i of triangle t at local point p: a subsegment (n[i] == -1) splits
// t in two, an inner edge splits t and the triangle across in four.
void split_facet_edge(FacetPlane& f, int t, int i, int p, std::vector<std::pair<int, int>>& stack) {
  const FacetTriangle T = f.triangles[at(t)];
  const int a = T.v[at(i)], b = T.v[at(next3(i))], c = T.v[at(prev3(i))];
  const int across_ab = T.n[at(prev3(i))], across_ca = T.n[at(next3(i))];
  const int u = T.n[at(i)];
  const int t1 = static_cast<int>(f.triangles.size());
  if (u < 0) {
    f.triangles[at(t)] = FacetTriangle{{a, b, p}, {-1, t1, across_ab}};
    f.triangles.push_back(FacetTriangle{{a, p, c}, {-1, across_ca, t}});
    replace_neighbour(f, across_ca, t, t1);
    stack.emplace_back(t, 2);
    stack.emplace_back(t1, 1);
    legalize(f, stack);
    return;
  }
  const FacetTriangle U = f.triangles[at(u)];
  int j = 0;
  while (j < 3 && U.n[at(j)] != t) ++j;
  EVOMESH_ASSERT(j < 3);
  const int d = U.v[at(j)];
  const int across_bd = U.n[at(next3(j))], across_dc = U.n[at(prev3(j))];
  const int u1 = t1 + 1;
  f.triangles[at(t)] = FacetTriangle{{a, b, p}, {u, t1, across_ab}};
  f.triangles.push_back(FacetTriangle{{a, p, c}, {u1, across_ca, t}});
  f.triangles[at(u)] = FacetTriangle{{d, p, b}, {t, across_bd, u1}};
  f.triangles.push_back(FacetTriangle{{d, c, p}, {t1, u, across_dc}});
  replace_neighbour(f, across_ca, t, t1);
  replace_neighbour(f, across_dc, u, u1);
  stack.emplace_back(t, 2);
  stack.emplace_back(t1, 1);
  stack.emplace_back(u, 1);
  stack.emplace_back(u1, 2);
  legalize(f, stack);
}

void split_facet_triangle(FacetPlane& f, int t, int p, std::vector<std::pair<int, int>>& stack) {
  const FacetTriangle T = f.triangles[at(t)];
  const int a = T.v[0], b = T.v[1], c = T.v[2];
  const int t1 = static_cast<int>(f.triangles.size()), t2 = t1 + 1;
  f.triangles[at(t)] = FacetTriangle{{a, b, p}, {t1, t2, T.n[2]}};
  f.triangles.push_back(FacetTriangle{{b, c, p}, {t2, t, T.n[0]}});
  f.triangles.push_back(FacetTriangle{{c, a, p}, {t, t1, T.n[1]}});
  replace_neighbour(f, T.n[0], t, t1);
  replace_neighbour(f, T.n[1], t, t2);
  stack.emplace_back(t, 2);
  stack.emplace_back(t1, 2);
  stack.emplace_back(t2, 2);
  legalize(f, stack);
}

// Where a point of the frame lies: the triangle holding it and, on an edge, the corner opposite it
// (-1 strictly inside); tri = -1 when no triangle holds it.
struct FacetLocation {
  int tri = -1;
  int edge = -1;
  int zeros = 0;
};

FacetLocation locate_in_facet(const FacetPlane& f, const Point2& p) {
  for (std::size_t t = 0; t < f.triangles.size(); ++t) {
    const FacetTriangle& T = f.triangles[t];
    int zeros = 0, edge = -1;
    bool outside = false;
    for (int i = 0; i < 3 && !outside; ++i) {
      const Orientation o = orient2d(f.uv[at(T.v[at(next3(i))])], f.uv[at(T.v[at(prev3(i))])], p);
      if (o == Orientation::Negative) outside = true;
      if (o == Orientation::Zero) {
        ++zeros;
        edge = i;
      }
    }
    if (!outside) return FacetLocation{static_cast<int>(t), zeros == 1 ? edge : -1, zeros};
  }
  return {};
}

// ---- The tetrahedralizer ------------------------------------------------------------------------

class Tetrahedralizer {
public:
  Tetrahedralizer(const MeshData& surface, const std::vector<Triangle>& triangles, std::size_t max_steiner);
  void build_delaunay();
  void recover();
  bool remove_flat_tets();
  template <class IsSubfacet>
  bool swap_flat_face(int t, const IsSubfacet& is_subfacet);
  MeshData classify_and_write(const RegionSeeds& seeds, std::vector<std::string>& warnings, SurfaceTetrahedralizationReport* report);

private:
  const Point3& node(int i) const { return surface_.points[at(i)]; }
  bool is_dirty(int v) const { return at(v) >= dirty_.size() || dirty_[at(v)] != 0; }
  int insert_point(const Point3& p, int start);
  void gather_star(int a);
  int find_tet(int a, int b, int c, int* local);
  bool present(int a, int b, int c = -1) { int local; return find_tet(a, b, c, &local) >= 0; }
  double shell_split(const Segment& s, std::size_t k) const;
  void split_segment(int s, std::size_t k);
  void split_subsegment_of_facet(int f, int la, int lb);
  void refine_subfacet(int f, int t);
  bool recover_segment(int s);
  bool recover_facet(int f);
  void count_steiner_point();
  [[noreturn]] void throw_unrecovered();
  int classify_point(int t, const Point3& p) const;

  const MeshData& surface_;
  const std::vector<Triangle>& triangles_;
  std::size_t max_steiner_;
  std::size_t n_steiner_ = 0;
  int rounds_ = 0;
  std::size_t n_flat_removed_ = 0, n_flat_split_ = 0, n_flat_left_ = 0;
  Point3 lo_{}, hi_{};
  TetMesh mesh_;
  CavityInserter inserter_;
  std::vector<int> node2vertex_;
  std::vector<int> vertex2node_;
  std::vector<Segment> segments_;
  std::vector<FacetPlane> facets_;
  std::vector<char> dirty_, dirty_next_;
  std::vector<unsigned> stamp_;
  unsigned stamp_value_ = 0;
  std::vector<int> star_;
  std::vector<std::pair<int, int>> flip_stack_;
  int last_tet_ = 0;
};

Tetrahedralizer::Tetrahedralizer(const MeshData& surface, const std::vector<Triangle>& triangles, std::size_t max_steiner)
    : surface_(surface), triangles_(triangles), max_steiner_(max_steiner), mesh_(), inserter_(mesh_) {
  node2vertex_.assign(surface.n_points(), -1);
  lo_ = hi_ = node(triangles.front()[0]);
  for (const Triangle& t : triangles)
    for (int v : t)
      for (int k = 0; k < 3; ++k) {
        lo_[at(k)] = std::min(lo_[at(k)], node(v)[at(k)]);
        hi_[at(k)] = std::max(hi_[at(k)], node(v)[at(k)]);
      }
  const double diagonal = std::sqrt(squared_distance(lo_, hi_));
  BoxOptions box;
  box.x0 = lo_[0] - diagonal, box.y0 = lo_[1] - diagonal, box.z0 = lo_[2] - diagonal;
  box.x1 = hi_[0] + diagonal, box.y1 = hi_[1] + diagonal, box.z1 = hi_[2] + diagonal;
  box.nx = box.ny = box.nz = 1;
  mesh_ = make_box_mesh(box);
  vertex2node_.assign(mesh_.n_vertices(), kNoNode);
}

int Tetrahedralizer::insert_point(const Point3& p, int start) {
  const PointLocation location = locate_point(mesh_, p, start);
  if (location.where == Location::OnVertex) return -1;
  EVOMESH_ASSERT_MSG(location.where != Location::Outside, "a point outside the enclosing box");
  // After remove_flat_tets' swaps the tetrahedralization is no longer Delaunay, and a Steiner point
  // may find no valid cavity (found by fuzz_boundary: an internal error). The callers refuse the
  // surface then, naming the facets not recovered.
  if (inserter_.find_cavity(p, location.tet) != Refusal::None) return -1;
  const int v = inserter_.insert(p);
  vertex2node_.push_back(kNoNode);
  if (dirty_next_.size() < mesh_.n_vertices()) dirty_next_.resize(mesh_.n_vertices() + mesh_.n_vertices() / 2, 0);
  for (int t : inserter_.new_tets())
    for (int w : mesh_.tet(t)) dirty_next_[at(w)] = 1;
  last_tet_ = inserter_.new_tets().front();
  return v;
}

void Tetrahedralizer::build_delaunay() {
  std::vector<int> nodes;
  for (const Triangle& t : triangles_)
    for (int v : t)
      if (node2vertex_[at(v)] == -1) {
        node2vertex_[at(v)] = -2;
        nodes.push_back(v);
      }
  last_tet_ = mesh_.vertex_tet(0);
  for (int v : insertion_order(surface_.points, nodes, lo_, hi_)) {
    const int w = insert_point(node(v), last_tet_);
    EVOMESH_ASSERT_MSG(w >= 0, "two nodes at the same coordinates passed validation");
    node2vertex_[at(v)] = w;
    vertex2node_[at(w)] = v;
  }

  // The segments and the facets' frames and first triangles.
  std::map<std::pair<int, int>, int> segment_of;
  facets_.resize(triangles_.size());
  for (std::size_t f = 0; f < triangles_.size(); ++f) {
    FacetPlane& plane = facets_[f];
    Triangle c = triangles_[f];
    const Point3 a = node(c[0]);
    plane.origin = a;
    const Point3 ab = sub(node(c[1]), a), ac = sub(node(c[2]), a);
    plane.e1 = times(1.0 / norm(ab), ab);
    const Point3 normal = cross(ab, ac);
    const Point3 e2 = cross(normal, plane.e1);
    plane.e2 = times(1.0 / norm(e2), e2);
    auto frame = [&](const Point3& x) { const Point3 d = sub(x, a); return Point2{dot(d, plane.e1), dot(d, plane.e2)}; };
    const Point2 origin{0.0, 0.0};
    if (orient2d(origin, frame(node(c[1])), frame(node(c[2]))) != Orientation::Positive)
      throw InputError(surface_.source, line_of(surface_.facet_lines, f),
                       facet_name(surface_, static_cast<int>(f)) + " is too thin to triangulate (its corners are collinear to rounding)");
    plane.corner = c;
    for (int k = 0; k < 3; ++k) add_local_point(plane, node2vertex_[at(c[at(k)])], k == 0 ? origin : frame(node(c[at(k)])));
    plane.triangles.push_back(FacetTriangle{{0, 1, 2}, {-1, -1, -1}});
    for (int k = 0; k < 3; ++k) {
      const int p = std::min(c[at(k)], c[at(next3(k))]), q = std::max(c[at(k)], c[at(next3(k))]);
      auto [it, fresh] = segment_of.emplace(std::make_pair(p, q), static_cast<int>(segments_.size()));
      if (fresh) {
        Segment s;
        s.p = p;
        s.q = q;
        s.t = {0.0, 1.0};
        s.vertex = {node2vertex_[at(p)], node2vertex_[at(q)]};
        segments_.push_back(s);
      }
      segments_[at(it->second)].facets.push_back(static_cast<int>(f));
      plane.segment[at(k)] = it->second;
    }
  }
}

void Tetrahedralizer::gather_star(int a) {
  if (stamp_.size() < mesh_.n_tet_slots()) stamp_.resize(mesh_.n_tet_slots() + mesh_.n_tet_slots() / 2, 0);
  if (++stamp_value_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    stamp_value_ = 1;
  }
  star_.clear();
  const int seed = mesh_.vertex_tet(a);
  star_.push_back(seed);
  stamp_[at(seed)] = stamp_value_;
  for (std::size_t k = 0; k < star_.size(); ++k) {
    const int t = star_[k];
    const auto& tv = mesh_.tet(t);
    for (int i = 0; i < 4; ++i) {
      if (tv[at(i)] == a) continue;
      const int n = mesh_.neighbours(t)[at(i)];
      if (!is_tet(n) || stamp_[at(n)] == stamp_value_) continue;
      stamp_[at(n)] = stamp_value_;
      star_.push_back(n);
    }
  }
}

int Tetrahedralizer::find_tet(int a, int b, int c, int* local) {
  gather_star(a);
  for (int t : star_) {
    const auto& tv = mesh_.tet(t);
    int other = -1;
    bool has_b = false, has_c = c < 0;
    for (int i = 0; i < 4; ++i) {
      const int v = tv[at(i)];
      if (v == b) has_b = true;
      else if (v == c) has_c = true;
      else if (v != a) other = i;
    }
    if (has_b && has_c) {
      *local = other;
      return t;
    }
  }
  return -1;
}

void Tetrahedralizer::count_steiner_point() {
  if (n_steiner_ >= max_steiner_) throw_unrecovered();
  ++n_steiner_;
}

// The split parameter of subsegment k of s (see the header: concentric shells about a node).
double Tetrahedralizer::shell_split(const Segment& s, std::size_t k) const {
  const double t1 = s.t[k], t2 = s.t[k + 1];
  const double mid = 0.5 * (t1 + t2);
  const bool at_p = k == 0, at_q = k + 2 == s.t.size();
  if (at_p == at_q) return mid;
  const double length = std::sqrt(squared_distance(node(s.p), node(s.q)));
  const double piece = (t2 - t1) * length;
  double d = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(piece / 3.0))));
  while (d >= 2.0 * piece / 3.0) d *= 0.5;
  while (d < piece / 3.0) d *= 2.0;
  const double t = at_p ? d / length : 1.0 - d / length;
  return t > t1 && t < t2 ? t : mid;
}

void Tetrahedralizer::split_segment(int si, std::size_t k) {
  count_steiner_point();
  Segment& s = segments_[at(si)];
  const double t = shell_split(s, k);
  const Point3 &p = node(s.p), &q = node(s.q);
  const Point3 x{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])};
  const int va = s.vertex[k], vb = s.vertex[k + 1];
  const int v = insert_point(x, mesh_.vertex_tet(va));
  if (v < 0) throw_unrecovered();
  s.t.insert(s.t.begin() + static_cast<std::ptrdiff_t>(k + 1), t);
  s.vertex.insert(s.vertex.begin() + static_cast<std::ptrdiff_t>(k + 1), v);
  for (int fi : s.facets) {
    FacetPlane& f = facets_[at(fi)];
    int cp = 0, cq = 0;
    for (int c = 0; c < 3; ++c) {
      if (f.corner[at(c)] == s.p) cp = c;
      if (f.corner[at(c)] == s.q) cq = c;
    }
    const Point2 &up = f.uv[at(cp)], &uq = f.uv[at(cq)];
    const int lp = add_local_point(f, v, Point2{up[0] + t * (uq[0] - up[0]), up[1] + t * (uq[1] - up[1])});
    const int la = local_of(f, va), lb = local_of(f, vb);
    bool done = false;
    for (std::size_t ti = 0; ti < f.triangles.size() && !done; ++ti)
      for (int i = 0; i < 3 && !done; ++i) {
        const FacetTriangle& T = f.triangles[ti];
        if (T.n[at(i)] >= 0) continue;
        const int x0 = T.v[at(next3(i))], x1 = T.v[at(prev3(i))];
        if ((x0 == la && x1 == lb) || (x0 == lb && x1 == la)) {
          split_facet_edge(f, static_cast<int>(ti), i, lp, flip_stack_);
          done = true;
        }
      }
    EVOMESH_ASSERT_MSG(done, "a subsegment that is not an edge of its facet's triangulation");
  }
}

void Tetrahedralizer::split_subsegment_of_facet(int fi, int la, int lb) {
  const FacetPlane& f = facets_[at(fi)];
  const int va = f.vertex[at(la)], vb = f.vertex[at(lb)];
  for (int si : f.segment) {
    const Segment& s = segments_[at(si)];
    for (std::size_t k = 0; k + 1 < s.vertex.size(); ++k)
      if ((s.vertex[k] == va && s.vertex[k + 1] == vb) || (s.vertex[k] == vb && s.vertex[k + 1] == va)) {
        split_segment(si, k);
        return;
      }
  }
  EVOMESH_ASSERT_MSG(false, "a boundary edge of a facet's triangulation on none of its segments");
}

void Tetrahedralizer::refine_subfacet(int fi, int ti) {
  FacetPlane& f = facets_[at(fi)];
  const FacetTriangle T = f.triangles[at(ti)];
  const Point2 c = circumcenter_2d(f.uv[at(T.v[0])], f.uv[at(T.v[1])], f.uv[at(T.v[2])]);
  // Ruppert: a circumcenter in a subsegment's closed diametral circle splits that subsegment; so
  // does one outside the facet (the nearest subsegment) or on its boundary.
  int nearest_a = -1, nearest_b = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (const FacetTriangle& U : f.triangles)
    for (int i = 0; i < 3; ++i) {
      if (U.n[at(i)] >= 0) continue;
      const int a = U.v[at(next3(i))], b = U.v[at(prev3(i))];
      if (in_diametral_circle(f.uv[at(a)].data(), f.uv[at(b)].data(), c.data()) != Orientation::Negative) {
        split_subsegment_of_facet(fi, a, b);
        return;
      }
      const double d = segment_distance_2d(f.uv[at(a)], f.uv[at(b)], c);
      if (d < nearest) {
        nearest = d;
        nearest_a = a;
        nearest_b = b;
      }
    }
  const FacetLocation where = locate_in_facet(f, c);
  if (where.tri < 0 || where.zeros > 1 || (where.edge >= 0 && f.triangles[at(where.tri)].n[at(where.edge)] < 0)) {
    split_subsegment_of_facet(fi, nearest_a, nearest_b);
    return;
  }
  count_steiner_point();
  const Point2 &ub = f.uv[1], &uc = f.uv[2];
  const double det = ub[0] * uc[1] - ub[1] * uc[0];
  const double beta = (c[0] * uc[1] - c[1] * uc[0]) / det, gamma = (ub[0] * c[1] - ub[1] * c[0]) / det;
  const Point3 &a3 = node(f.corner[0]), &b3 = node(f.corner[1]), &c3 = node(f.corner[2]);
  Point3 x;
  for (int k = 0; k < 3; ++k) x[at(k)] = a3[at(k)] + beta * (b3[at(k)] - a3[at(k)]) + gamma * (c3[at(k)] - a3[at(k)]);
  const int v = insert_point(x, mesh_.vertex_tet(f.vertex[at(T.v[0])]));
  if (v < 0) throw_unrecovered();
  const int p = add_local_point(f, v, c);
  if (where.edge >= 0) split_facet_edge(f, where.tri, where.edge, p, flip_stack_);
  else split_facet_triangle(f, where.tri, p, flip_stack_);
}

bool Tetrahedralizer::recover_segment(int si) {
  bool changed = false;
  for (std::size_t k = 0; k + 1 < segments_[at(si)].vertex.size();) {
    const int a = segments_[at(si)].vertex[k], b = segments_[at(si)].vertex[k + 1];
    if ((is_dirty(a) || is_dirty(b)) && !present(a, b)) {
      split_segment(si, k);
      changed = true;
    } else {
      ++k;
    }
  }
  return changed;
}

bool Tetrahedralizer::recover_facet(int fi) {
  bool changed = false;
  for (std::size_t ti = 0; ti < facets_[at(fi)].triangles.size(); ++ti) {
    const FacetPlane& f = facets_[at(fi)];
    const auto& v = f.triangles[ti].v;
    const int a = f.vertex[at(v[0])], b = f.vertex[at(v[1])], c = f.vertex[at(v[2])];
    if ((is_dirty(a) || is_dirty(b) || is_dirty(c)) && !present(a, b, c)) {
      refine_subfacet(fi, static_cast<int>(ti));
      changed = true;
    }
  }
  return changed;
}

void Tetrahedralizer::recover() {
  dirty_.assign(mesh_.n_vertices(), 1);
  for (;;) {
    ++rounds_;
    dirty_next_.assign(mesh_.n_vertices(), 0);
    bool changed = false;
    for (std::size_t s = 0; s < segments_.size(); ++s) changed = recover_segment(static_cast<int>(s)) || changed;
    for (std::size_t f = 0; f < facets_.size(); ++f) changed = recover_facet(static_cast<int>(f)) || changed;
    if (!changed) break;
    dirty_.swap(dirty_next_);
  }
}

void Tetrahedralizer::throw_unrecovered() {
  std::vector<int> missing;
  std::size_t n_missing = 0;
  for (std::size_t fi = 0; fi < facets_.size(); ++fi) {
    const FacetPlane& f = facets_[fi];
    for (const FacetTriangle& T : f.triangles)
      if (!present(f.vertex[at(T.v[0])], f.vertex[at(T.v[1])], f.vertex[at(T.v[2])])) {
        if (missing.size() < 5) missing.push_back(static_cast<int>(fi));
        ++n_missing;
        break;
      }
  }
  if (missing.empty()) missing.push_back(0);
  std::string names;
  for (std::size_t i = 0; i < missing.size(); ++i) names += (i ? ", " : "") + facet_name(surface_, missing[i]);
  if (n_missing > missing.size()) names += " and " + std::to_string(n_missing - missing.size()) + " more";
  throw InputError(surface_.source, line_of(surface_.facet_lines, at(missing.front())),
                   "cannot recover " + names + " after " + std::to_string(n_steiner_) +
                       " Steiner points (the bound): small angles between facets, or facets very close to each other?");
}

// A tetrahedron with 6V / l_max^3 below this in doubles is flat to rounding (step 3's last part).
constexpr double kFlatVolume = 1e-8;

// 6V / l_max^3 in doubles (0.707 for a regular tetrahedron; at most 0 for a flat one to rounding).
double normalized_volume(const std::array<Point3, 4>& x) {
  double longest = 0;
  for (const auto& e : tet_edge_vertices) longest = std::max(longest, squared_distance(x[at(e[0])], x[at(e[1])]));
  return orient3d_value(x[0], x[1], x[2], x[3]) / (longest * std::sqrt(longest));
}

// The 2-3 swap of the face of flat tetrahedron t (no subfacet) whose three new tetrahedra are the
// least flat, when they are less flat than t (where no edge removal helps: a cluster of flat
// tetrahedra on four cocircular points).
template <class IsSubfacet>
bool Tetrahedralizer::swap_flat_face(int t, const IsSubfacet& is_subfacet) {
  const auto& tv = mesh_.tet(t);
  const double flatness = normalized_volume(mesh_.tet_points(t));
  int best = -1;
  double best_volume = flatness;
  for (int i = 0; i < 4; ++i) {
    const std::array<int, 3> face{tv[at(kFaceVertices[i][0])], tv[at(kFaceVertices[i][1])], tv[at(kFaceVertices[i][2])]};
    if (is_subfacet(face[0], face[1], face[2]) || can_swap_23(mesh_, t, i) != Refusal::None) continue;
    const int u = mesh_.neighbours(t)[at(i)];
    int e = -1;
    for (int v : mesh_.tet(u))
      if (v != face[0] && v != face[1] && v != face[2]) e = v;
    double worst = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      worst = std::min(worst, std::fabs(normalized_volume({mesh_.point(tv[at(i)]), mesh_.point(e), mesh_.point(face[at(k)]), mesh_.point(face[at(next3(k))])})));
    if (worst > best_volume) {
      best_volume = worst;
      best = i;
    }
  }
  if (best < 0) return false;
  swap_23(mesh_, t, best);
  return true;
}

// A tetrahedron flat to rounding (four points of a facet's plane, or four cocircular points of a
// sphere, whose exact volume is positive only through the rounding of their coordinates) is taken out
// by removing one of its edges (core3d/edge_swap.h) that is no subsegment and lies on no subfacet
// (the faces and edges of the ring's outside are kept, so every subsegment and subfacet stays), else
// by the 2-3 swap of a face that is no subfacet, else, when one of its edges is a subsegment, by
// splitting that subsegment (four cocircular corners of a tilted square, the flat tetrahedron on
// its two subfacets: the new point on its edge puts it in the cavity). True when a subsegment was
// split: the caller recovers again, then calls this again.
bool Tetrahedralizer::remove_flat_tets() {
  std::vector<Triangle> subfacets;
  std::vector<std::pair<int, int>> subsegments;
  for (const FacetPlane& f : facets_)
    for (const FacetTriangle& T : f.triangles) {
      Triangle k{f.vertex[at(T.v[0])], f.vertex[at(T.v[1])], f.vertex[at(T.v[2])]};
      std::sort(k.begin(), k.end());
      subfacets.push_back(k);
    }
  for (const Segment& s : segments_)
    for (std::size_t k = 0; k + 1 < s.vertex.size(); ++k)
      subsegments.emplace_back(std::min(s.vertex[k], s.vertex[k + 1]), std::max(s.vertex[k], s.vertex[k + 1]));
  std::sort(subfacets.begin(), subfacets.end());
  std::sort(subsegments.begin(), subsegments.end());
  auto is_subfacet = [&](int a, int b, int c) {
    Triangle k{a, b, c};
    std::sort(k.begin(), k.end());
    return std::binary_search(subfacets.begin(), subfacets.end(), k);
  };
  auto is_subsegment = [&](const std::pair<int, int>& e) { return std::binary_search(subsegments.begin(), subsegments.end(), e); };
  EdgeRemover remover;
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    n_flat_left_ = 0;
    for (std::size_t s = 0; s < mesh_.n_tet_slots(); ++s) {
      const int t = static_cast<int>(s);
      if (mesh_.is_deleted(t) || normalized_volume(mesh_.tet_points(t)) >= kFlatVolume) continue;
      bool removed = false;
      for (int k = 0; k < 6 && !removed; ++k) {
        const int a = mesh_.tet(t)[at(tet_edge_vertices[k][0])], b = mesh_.tet(t)[at(tet_edge_vertices[k][1])];
        if (is_subsegment(std::make_pair(std::min(a, b), std::max(a, b)))) continue;
        if (remover.plan(mesh_, t, k).refusal != Refusal::None) continue;
        bool constrained = false;
        for (int r : remover.ring_vertices()) constrained = constrained || is_subfacet(a, b, r);
        if (constrained) continue;
        remover.remove(mesh_);
        removed = true;
      }
      if (!removed) removed = swap_flat_face(t, is_subfacet);
      if (!removed)
        for (std::size_t si = 0; si < segments_.size(); ++si)
          for (std::size_t k = 0; k + 1 < segments_[si].vertex.size(); ++k) {
            const int a = segments_[si].vertex[k], b = segments_[si].vertex[k + 1];
            const auto& tv = mesh_.tet(t);
            if (std::find(tv.begin(), tv.end(), a) == tv.end() || std::find(tv.begin(), tv.end(), b) == tv.end()) continue;
            if (n_steiner_ >= max_steiner_) continue;
            split_segment(static_cast<int>(si), k);
            ++n_flat_removed_;
            ++n_flat_split_;
            return true;
          }
      if (removed) {
        ++n_flat_removed_;
        changed = true;
      } else {
        ++n_flat_left_;
      }
    }
    if (!changed) break;
  }
  return false;
}

int Tetrahedralizer::classify_point(int t, const Point3& p) const {
  int zeros = 0;
  for (int i = 0; i < 4; ++i) {
    auto x = mesh_.tet_points(t);
    x[at(i)] = p;
    const Orientation o = orient3d(x[0], x[1], x[2], x[3]);
    if (o == Orientation::Negative) return -1;
    if (o == Orientation::Zero) ++zeros;
  }
  return zeros;
}

MeshData Tetrahedralizer::classify_and_write(const RegionSeeds& seeds, std::vector<std::string>& warnings, SurfaceTetrahedralizationReport* report) {
  const std::string& file = surface_.source;
  const std::size_t n_slots = mesh_.n_tet_slots();
  // The subfacets as faces of the tetrahedralization: face_facet[4 t + i] is the input facet on face
  // i of t (-1 for none).
  std::vector<int> face_facet(4 * n_slots, -1);
  for (std::size_t fi = 0; fi < facets_.size(); ++fi) {
    const FacetPlane& f = facets_[fi];
    for (const FacetTriangle& T : f.triangles) {
      int local = -1;
      const int t = find_tet(f.vertex[at(T.v[0])], f.vertex[at(T.v[1])], f.vertex[at(T.v[2])], &local);
      EVOMESH_ASSERT_MSG(t >= 0, "a subfacet missing after recovery");
      const int n = mesh_.neighbours(t)[at(local)];
      EVOMESH_ASSERT(is_tet(n));
      int back = 0;
      while (mesh_.neighbours(n)[at(back)] != t) ++back;
      face_facet[4 * at(t) + at(local)] = static_cast<int>(fi);
      face_facet[4 * at(n) + at(back)] = static_cast<int>(fi);
    }
  }

  // Components, flooded across the faces that are not subfacets.
  std::vector<int> component(n_slots, -1);
  int n_components = 0;
  std::vector<int> queue;
  for (std::size_t s = 0; s < n_slots; ++s) {
    if (mesh_.is_deleted(static_cast<int>(s)) || component[s] >= 0) continue;
    queue.assign(1, static_cast<int>(s));
    component[s] = n_components;
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const int t = queue[k];
      for (int i = 0; i < 4; ++i) {
        const int n = mesh_.neighbours(t)[at(i)];
        if (!is_tet(n) || component[at(n)] >= 0 || face_facet[4 * at(t) + at(i)] >= 0) continue;
        component[at(n)] = n_components;
        queue.push_back(n);
      }
    }
    ++n_components;
  }
  const int outside = component[at(mesh_.vertex_tet(0))];
  std::vector<std::vector<int>> across(at(n_components));
  for (std::size_t t = 0; t < n_slots; ++t)
    for (int i = 0; i < 4; ++i) {
      if (face_facet[4 * t + at(i)] < 0) continue;
      const int n = mesh_.neighbours(static_cast<int>(t))[at(i)];
      if (component[at(n)] != component[t]) across[at(component[t])].push_back(component[at(n)]);
    }
  std::vector<int> depth(at(n_components), -1);
  depth[at(outside)] = 0;
  queue.assign(1, outside);
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (int c : across[at(queue[k])])
      if (depth[at(c)] < 0) {
        depth[at(c)] = depth[at(queue[k])] + 1;
        queue.push_back(c);
      }

  // Seeds: every tetrahedron whose closed set holds the seed must be in one component.
  std::vector<int> seed_of(at(n_components), -1);
  for (std::size_t si = 0; si < seeds.size(); ++si) {
    const RegionSeed& seed = seeds[si];
    bool in_box = true;
    for (int k = 0; k < 3; ++k) in_box = in_box && seed.p[at(k)] >= lo_[at(k)] && seed.p[at(k)] <= hi_[at(k)];
    if (!in_box) refuse_seeds(file, "the seed " + seed.origin + " lies outside the surface's bounding box", seed);
    const PointLocation location = locate_point(mesh_, seed.p, last_tet_);
    EVOMESH_ASSERT(location.where != Location::Outside);
    std::vector<int> holding{location.tet};
    std::set<int> seen{location.tet};
    for (std::size_t k = 0; k < holding.size(); ++k)
      for (int n : mesh_.neighbours(holding[k]))
        if (is_tet(n) && seen.insert(n).second && classify_point(n, seed.p) >= 0) holding.push_back(n);
    const int c = component[at(holding.front())];
    for (int t : holding)
      if (component[at(t)] != c) {
        int on = -1;
        for (int u : holding)
          for (int i = 0; i < 4 && on < 0; ++i) {
            const int n = mesh_.neighbours(u)[at(i)];
            if (face_facet[4 * at(u) + at(i)] >= 0 && is_tet(n) && seen.count(n) && classify_point(n, seed.p) >= 0) on = face_facet[4 * at(u) + at(i)];
          }
        refuse_seeds(file, "the seed " + seed.origin + " lies on the surface" + (on >= 0 ? " (on " + facet_name(surface_, on) + ")" : std::string()), seed);
      }
    if (c == outside) {
      if (seed.hole) {
        warnings.push_back(file_prefix(surface_) + ": the hole seed " + seed.origin + " lies outside the surface: ignored");
        continue;
      }
      refuse_seeds(file, "the region seed " + seed.origin + " lies outside the surface", seed);
    }
    const int previous = seed_of[at(c)];
    if (previous >= 0) {
      const RegionSeed& other = seeds[at(previous)];
      if (other.hole != seed.hole || (!seed.hole && other.tag != seed.tag))
        refuse_seeds(file,
                     "the seeds " + other.origin + " and " + seed.origin + " lie in the same part of the volume but disagree (" +
                         (other.hole ? std::string("hole") : "region " + std::to_string(other.tag)) + ", " +
                         (seed.hole ? std::string("hole") : "region " + std::to_string(seed.tag)) + ")",
                     seed, &other);
      continue;
    }
    seed_of[at(c)] = static_cast<int>(si);
  }

  // Which components stay, and their tags.
  std::vector<char> kept(at(n_components), 0);
  std::vector<int> tag(at(n_components), 0);
  std::set<int> seed_tags;
  for (int c = 0; c < n_components; ++c) {
    if (c == outside) continue;
    if (seed_of[at(c)] >= 0) {
      const RegionSeed& seed = seeds[at(seed_of[at(c)])];
      kept[at(c)] = seed.hole ? 0 : 1;
      tag[at(c)] = seed.tag;
      if (!seed.hole) seed_tags.insert(seed.tag);
    } else {
      kept[at(c)] = depth[at(c)] % 2 == 1 ? 1 : 0;
    }
  }
  std::vector<int> smallest_node(at(n_components), kNoNode);
  for (std::size_t t = 0; t < n_slots; ++t) {
    if (component[t] < 0) continue;
    for (int v : mesh_.tet(static_cast<int>(t))) smallest_node[at(component[t])] = std::min(smallest_node[at(component[t])], vertex2node_[at(v)]);
  }
  std::vector<int> unseeded;
  for (int c = 0; c < n_components; ++c)
    if (kept[at(c)] && seed_of[at(c)] < 0) unseeded.push_back(c);
  std::sort(unseeded.begin(), unseeded.end(), [&](int a, int b) { return smallest_node[at(a)] < smallest_node[at(b)]; });
  std::size_t n_kept = 0;
  for (char k : kept) n_kept += k ? 1 : 0;
  if (n_kept == 1 && unseeded.size() == 1) {  // no region seed
    tag[at(unseeded.front())] = 0;
  } else {
    int next = 1;
    for (int c : unseeded) {
      while (seed_tags.count(next)) ++next;
      tag[at(c)] = next++;
    }
  }
  if (n_kept == 0) throw InputError(file, 0, "the surface encloses no volume to mesh (every part is a hole)");

  // Output: points used by kept tetrahedra, input nodes first.
  MeshData out;
  out.dim = 3;
  out.source = surface_.source;
  out.tag_names = surface_.tag_names;
  std::vector<int> vertex2out(mesh_.n_vertices(), -1);
  for (std::size_t t = 0; t < n_slots; ++t)
    if (component[t] >= 0 && kept[at(component[t])])
      for (int v : mesh_.tet(static_cast<int>(t))) vertex2out[at(v)] = 0;
  std::size_t n_nodes = 0, n_dropped = 0;
  for (std::size_t i = 0; i < surface_.n_points(); ++i) {
    const int v = node2vertex_[i];
    if (v < 0) continue;
    ++n_nodes;
    if (vertex2out[at(v)] < 0) {
      ++n_dropped;
      continue;
    }
    vertex2out[at(v)] = static_cast<int>(out.points.size());
    out.points.push_back(surface_.points[i]);
  }
  const std::size_t n_out_nodes = out.points.size();
  for (std::size_t v = 0; v < mesh_.n_vertices(); ++v)
    if (vertex2node_[v] == kNoNode && vertex2out[v] == 0 && v >= 8) {
      vertex2out[v] = static_cast<int>(out.points.size());
      out.points.push_back(mesh_.point(static_cast<int>(v)));
    }
  std::set<int> region_tags;
  for (std::size_t t = 0; t < n_slots; ++t) {
    if (component[t] < 0 || !kept[at(component[t])]) continue;
    // A kept tetrahedron as flat as the checker's floor (core3d/check.h, kMinNormalizedVolume) that
    // nothing above could remove comes from the surface: facets that nearly touch or fold at a very
    // small angle. Refused, naming its corners (found by fuzz_boundary).
    const double flat = normalized_volume(mesh_.tet_points(static_cast<int>(t)));
    if (flat < kMinNormalizedVolume) {
      std::string corners;
      for (int v : mesh_.tet(static_cast<int>(t)))
        corners += (corners.empty() ? "" : ", ") +
                   (vertex2node_[at(v)] != kNoNode ? "node " + node_name(surface_, vertex2node_[at(v)]) : std::string("a Steiner point"));
      throw InputError(surface_.source, 0,
                       "the surface cannot be tetrahedralized: the tetrahedron between " + corners + " stays flat (6V / l^3 = " +
                           std::to_string(flat) + ", below 1e-10): facets that nearly touch, or meet at a very small angle, there");
    }
    for (int v : mesh_.tet(static_cast<int>(t))) out.elements.push_back(vertex2out[at(v)]);
    out.element_tags.push_back(tag[at(component[t])]);
    region_tags.insert(tag[at(component[t])]);
  }
  std::size_t n_inside = 0;
  for (std::size_t t = 0; t < n_slots; ++t)
    for (int i = 0; i < 4; ++i) {
      const int fi = face_facet[4 * t + at(i)];
      if (fi < 0) continue;
      const int n = mesh_.neighbours(static_cast<int>(t))[at(i)];
      const bool here = kept[at(component[t])] != 0, there = kept[at(component[at(n)])] != 0;
      // Each subfacet once: from its kept side, or from the side of the smaller index when both are.
      if (!here || (there && static_cast<std::size_t>(n) < t)) continue;
      if (there && tag[at(component[t])] == tag[at(component[at(n)])]) {
        ++n_inside;
        continue;
      }
      const auto& tv = mesh_.tet(static_cast<int>(t));
      for (int k = 0; k < 3; ++k) out.facets.push_back(vertex2out[at(tv[at(kFaceVertices[i][k])])]);
      out.facet_tags.push_back(at(fi) < surface_.facet_tags.size() ? surface_.facet_tags[at(fi)] : 0);
      out.facet_lines.push_back(line_of(surface_.facet_lines, at(fi)));
    }
  const std::string prefix = file_prefix(surface_);
  if (n_dropped) warnings.push_back(prefix + ": " + std::to_string(n_dropped) + " nodes bound only removed parts: not in the mesh");
  if (n_inside) warnings.push_back(prefix + ": " + std::to_string(n_inside) + " subfacets lie inside a region (the same tag on both sides): dropped");
  if (report) {
    report->n_input_points = n_nodes;
    report->n_steiner_points = out.points.size() - n_out_nodes;
    report->n_tets = out.n_elements();
    report->n_regions = region_tags.size();
    report->n_facets = out.n_facets();
    report->recovery_rounds = rounds_;
    report->n_flat_removed = n_flat_removed_;
    report->n_flat_split = n_flat_split_;
    report->n_flat_left = n_flat_left_;
  }
  return out;
}

}  // namespace

MeshData tetrahedralize_surface(const MeshData& surface, const RegionSeeds& seeds, std::vector<std::string>& warnings,
                                const SurfaceTetrahedralizationOptions& options, SurfaceTetrahedralizationReport* report) {
  const std::vector<Triangle> triangles = validate_surface(surface);
  {
    std::vector<char> named(surface.n_points(), 0);
    for (const Triangle& t : triangles)
      for (int v : t) named[at(v)] = 1;
    const auto n_unnamed = static_cast<std::size_t>(std::count(named.begin(), named.end(), 0));
    if (n_unnamed)
      warnings.push_back(file_prefix(surface) + ": " + std::to_string(n_unnamed) + " nodes are on no facet: not meshed");
  }
  const std::size_t bound = options.max_steiner_points > 0 ? options.max_steiner_points : 50 * triangles.size() + 1000;
  Tetrahedralizer tetrahedralizer(surface, triangles, bound);
  tetrahedralizer.build_delaunay();
  tetrahedralizer.recover();
  while (tetrahedralizer.remove_flat_tets()) tetrahedralizer.recover();
  return tetrahedralizer.classify_and_write(seeds, warnings, report);
}

int set_flat_surfaces(TetMesh& mesh) {
  std::map<int, std::vector<int>> faces_of;
  for (std::size_t f = 0; f < mesh.n_boundary_faces(); ++f)
    if (mesh.is_primary_face(static_cast<int>(f))) faces_of[mesh.boundary_face(static_cast<int>(f)).tag].push_back(static_cast<int>(f));
  int n_set = 0;
  for (const auto& [tag, faces] : faces_of) {
    if (mesh.surface(tag).kind != SurfaceKind::None) continue;
    // The reference plane: the face of largest area.
    int best = faces.front();
    double best_area = -1;
    Point3 lo = mesh.point(mesh.boundary_face(best).v[0]), hi = lo;
    for (int f : faces) {
      const auto& v = mesh.boundary_face(f).v;
      const double area = norm(cross(sub(mesh.point(v[1]), mesh.point(v[0])), sub(mesh.point(v[2]), mesh.point(v[0]))));
      if (area > best_area) {
        best_area = area;
        best = f;
      }
      for (int x : v)
        for (int k = 0; k < 3; ++k) {
          lo[at(k)] = std::min(lo[at(k)], mesh.point(x)[at(k)]);
          hi[at(k)] = std::max(hi[at(k)], mesh.point(x)[at(k)]);
        }
    }
    const auto& r = mesh.boundary_face(best).v;
    const Point3 &a = mesh.point(r[0]), &b = mesh.point(r[1]), &c = mesh.point(r[2]);
    const Point3 normal = cross(sub(b, a), sub(c, a));
    const double length = norm(normal);
    if (!(length > 0)) continue;
    const Point3 unit = times(1.0 / length, normal);
    const double tolerance = 1e-12 * std::sqrt(squared_distance(lo, hi));
    bool flat = true;
    for (std::size_t k = 0; k < faces.size() && flat; ++k)
      for (int x : mesh.boundary_face(faces[k]).v) {
        const Point3& p = mesh.point(x);
        if (orient3d(a, b, c, p) != Orientation::Zero && std::fabs(dot(sub(p, a), unit)) > tolerance) {
          flat = false;
          break;
        }
      }
    if (!flat) continue;
    mesh.set_surface(tag, SurfaceShape::plane(a, unit));
    ++n_set;
  }
  return n_set;
}

int set_faceted_surfaces(TetMesh& mesh) {
  int n_set = set_flat_surfaces(mesh);
  std::set<int> tags;
  for (const BoundaryFace& bf : mesh.boundary_faces()) tags.insert(bf.tag);
  for (int tag : tags) {
    if (mesh.surface(tag).kind != SurfaceKind::None) continue;
    mesh.set_surface(tag, SurfaceShape::faceted());
    ++n_set;
  }
  return n_set;
}

}  // namespace evomesh::core3d
