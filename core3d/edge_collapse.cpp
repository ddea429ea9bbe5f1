#include "core3d/edge_collapse.h"
#include "core3d/check.h"

#include "core3d/edge_split.h"

#include "common/element_quality.h"
#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {

constexpr int kGhost = -1;  // the vertex joined to every boundary face (the link condition's cone)
constexpr double kInfinity = std::numeric_limits<double>::infinity();


int local_of(const std::array<int, 4>& tv, int v) {
  for (int i = 0; i < 4; ++i)
    if (tv[at(i)] == v) return i;
  return -1;
}

bool holds(const std::array<int, 4>& tv, int v) { return local_of(tv, v) >= 0; }
bool holds(const std::array<int, 3>& fv, int v) { return fv[0] == v || fv[1] == v || fv[2] == v; }

unsigned next_stamp(const TetMesh& mesh, CollapseScratch& s) {
  if (s.stamp.size() < mesh.n_tet_slots()) s.stamp.resize(mesh.n_tet_slots(), 0);
  if (++s.current == 0) {
    std::fill(s.stamp.begin(), s.stamp.end(), 0u);
    s.current = 1;
  }
  return s.current;
}

std::uint64_t edge_key(int a, int b) {
  std::uint32_t x = static_cast<std::uint32_t>(a + 1), y = static_cast<std::uint32_t>(b + 1);  // the ghost is 0
  if (x > y) std::swap(x, y);
  return (static_cast<std::uint64_t>(x) << 32) | y;
}

std::array<int, 3> sorted3(int a, int b, int c) {
  std::array<int, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

template <typename T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

double distance(const Point3& a, const Point3& b) { return norm(sub(a, b)); }

double angle_deg(const Point3& n, const Point3& m) { return std::atan2(norm(cross(n, m)), dot(n, m)) * 180.0 / M_PI; }

double point_segment_distance(const Point3& p, const Point3& a, const Point3& b) {
  const Point3 d = sub(b, a);
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(sub(p, a), d) / len2, 0.0, 1.0) : 0.0;
  return distance(p, {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]});
}

// The distance from p to triangle (a, b, c): the closest point by its Voronoi region (vertex, edge or
// face), as in Ericson's "Real-Time Collision Detection" 5.1.5; a degenerate triangle falls back to
// its edges.
double point_triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return distance(p, a);
  const Point3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return distance(p, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return point_segment_distance(p, a, b);
  const Point3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return distance(p, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return point_segment_distance(p, a, c);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return point_segment_distance(p, b, c);
  const double denominator = va + vb + vc;
  if (!(denominator > 0))
    return std::min({point_segment_distance(p, a, b), point_segment_distance(p, a, c), point_segment_distance(p, b, c)});
  const double v = vb / denominator, w = vc / denominator;
  return distance(p, {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w});
}

// The feature neighbour of feature vertex v0 other than v1 (from its boundary faces), or -1.
int other_feature_neighbour(const TetMesh& mesh, const BoundaryFeatures& features, int v0, int v1, const std::vector<int>& faces0) {
  for (int f : faces0)
    for (int x : mesh.boundary_face(f).v)
      if (x != v0 && x != v1 && features.is_feature_edge(v0, x)) return x;
  return -1;
}

// The link of v (with the ghost): vertices, edges and triangles, each sorted and unique.
// The vertices of the link of v (the ghost for its boundary faces), sorted: what the length test
// needs before the rest of the link is built.
void build_link_vertices(const TetMesh& mesh, int v, const std::vector<int>& star, const std::vector<int>& faces, std::vector<int>& vertices) {
  vertices.clear();
  for (int t : star)
    for (int x : mesh.tet(t))
      if (x != v) vertices.push_back(x);
  if (!faces.empty()) vertices.push_back(kGhost);
  sort_unique(vertices);
}

// The edges and triangles of the link of v.
void build_link_simplices(const TetMesh& mesh, int v, const std::vector<int>& star, const std::vector<int>& faces,
                          std::vector<std::uint64_t>& edges, std::vector<std::array<int, 3>>& triangles) {
  edges.clear();
  triangles.clear();
  for (int t : star) {
    const auto& tv = mesh.tet(t);
    int o[3], n = 0;
    for (int x : tv)
      if (x != v) o[n++] = x;
    edges.insert(edges.end(), {edge_key(o[0], o[1]), edge_key(o[1], o[2]), edge_key(o[0], o[2])});
    triangles.push_back(sorted3(o[0], o[1], o[2]));
  }
  for (int f : faces) {
    int o[2], n = 0;
    for (int x : mesh.boundary_face(f).v)
      if (x != v) o[n++] = x;
    edges.insert(edges.end(), {edge_key(kGhost, o[0]), edge_key(kGhost, o[1])});
    triangles.push_back(sorted3(kGhost, o[0], o[1]));
  }
  sort_unique(edges);
  sort_unique(triangles);
}

// The link condition (see the header) on the stars, ring, edge faces and link vertices already in s.
bool link_condition(const TetMesh& mesh, int v0, int v1, CollapseScratch& s) {
  build_link_simplices(mesh, v0, s.star0, s.faces0, s.link_edges0, s.link_triangles0);
  build_link_simplices(mesh, v1, s.star1, s.faces1, s.link_edges1, s.link_triangles1);
  s.link_vertices_edge.clear();
  s.link_edges_edge.clear();
  for (int r : s.ring) {
    int o[2], n = 0;
    for (int x : mesh.tet(r))
      if (x != v0 && x != v1) o[n++] = x;
    s.link_vertices_edge.insert(s.link_vertices_edge.end(), {o[0], o[1]});
    s.link_edges_edge.push_back(edge_key(o[0], o[1]));
  }
  for (int f : s.edge_faces)
    for (int x : mesh.boundary_face(f).v)
      if (x != v0 && x != v1) {
        s.link_vertices_edge.insert(s.link_vertices_edge.end(), {kGhost, x});
        s.link_edges_edge.push_back(edge_key(kGhost, x));
      }
  sort_unique(s.link_vertices_edge);
  sort_unique(s.link_edges_edge);

  s.common_vertices.clear();
  std::set_intersection(s.link_vertices0.begin(), s.link_vertices0.end(), s.link_vertices1.begin(), s.link_vertices1.end(),
                        std::back_inserter(s.common_vertices));
  if (!std::includes(s.link_vertices_edge.begin(), s.link_vertices_edge.end(), s.common_vertices.begin(), s.common_vertices.end())) return false;
  s.common_edges.clear();
  std::set_intersection(s.link_edges0.begin(), s.link_edges0.end(), s.link_edges1.begin(), s.link_edges1.end(), std::back_inserter(s.common_edges));
  if (!std::includes(s.link_edges_edge.begin(), s.link_edges_edge.end(), s.common_edges.begin(), s.common_edges.end())) return false;
  s.common_triangles.clear();
  std::set_intersection(s.link_triangles0.begin(), s.link_triangles0.end(), s.link_triangles1.begin(), s.link_triangles1.end(),
                        std::back_inserter(s.common_triangles));
  return s.common_triangles.empty();
}

std::array<Point3, 4> points_with(const TetMesh& mesh, const std::array<int, 4>& tv, int replaced, const Point3& p) {
  std::array<Point3, 4> x = {mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3])};
  if (replaced >= 0) x[at(replaced)] = p;
  return x;
}

void worsen(CollapseQuality& q, const std::array<Point3, 4>& x) {
  const TetrahedronWorst m = tetrahedron_worst(x[0], x[1], x[2], x[3]);
  q.min_dihedral_deg = std::min(q.min_dihedral_deg, m.min_dihedral_deg);
  q.max_radius_ratio = std::max(q.max_radius_ratio, m.radius_ratio);
}

int back_face(const TetMesh& mesh, int n, int t) {
  for (int j = 0; j < 4; ++j)
    if (mesh.neighbours(n)[at(j)] == t) return j;
  EVOMESH_ASSERT_MSG(false, "collapse_edge: a neighbour does not name the ring tetrahedron back");
  return -1;
}

}  // namespace

bool vertex_star(const TetMesh& mesh, int v, std::vector<int>& star, std::vector<int>* faces, CollapseScratch* scratch) {
  CollapseScratch local;
  CollapseScratch& s = scratch ? *scratch : local;
  EVOMESH_ASSERT(v >= 0 && at(v) < mesh.n_vertices() && !mesh.is_vertex_deleted(v));
  const int seed = mesh.vertex_tet(v);
  EVOMESH_ASSERT_MSG(seed >= 0 && !mesh.is_deleted(seed) && holds(mesh.tet(seed), v), "vertex_star: the vertex seed is not current");
  star.clear();
  if (faces) faces->clear();
  const unsigned mark = next_stamp(mesh, s);
  star.push_back(seed);
  s.stamp[at(seed)] = mark;
  bool boundary = false;
  for (std::size_t k = 0; k < star.size(); ++k) {
    const int t = star[k];
    const auto& tv = mesh.tet(t);
    for (int i = 0; i < 4; ++i) {
      if (tv[at(i)] == v) continue;  // the face opposite v does not hold it
      const int n = mesh.neighbours(t)[at(i)];
      if (is_tet(n)) {
        if (s.stamp[at(n)] != mark) {
          s.stamp[at(n)] = mark;
          star.push_back(n);
        }
      } else {
        boundary = true;
        const int f = boundary_face_of(n);
        if (faces) faces->push_back(f);
        const int g = mesh.twin(f);  // an interface face: the star goes on on the other side
        if (g >= 0) {
          const int u = mesh.boundary_face(g).tet;
          if (s.stamp[at(u)] != mark) {
            s.stamp[at(u)] = mark;
            star.push_back(u);
          }
        }
      }
    }
  }
  return boundary;
}

namespace {
// v's star and boundary faces, from the element's cache when it is on (CollapseScratch::star_cache).
void cached_star(const TetMesh& mesh, int v, std::vector<int>& star, std::vector<int>& faces, CollapseScratch& s) {
  if (s.star_cache_on)
    for (int i = 0; i < s.n_star_cache; ++i)
      if (s.star_cache[at(i)].vertex == v) {
        star = s.star_cache[at(i)].star;
        faces = s.star_cache[at(i)].faces;
        return;
      }
  vertex_star(mesh, v, star, &faces, &s);
  if (s.star_cache_on && s.n_star_cache < static_cast<int>(s.star_cache.size())) {
    CollapseScratch::CachedStar& c = s.star_cache[at(s.n_star_cache++)];
    c.vertex = v;
    c.star = star;
    c.faces = faces;
  }
}
}  // namespace

Refusal can_collapse_edge(const TetMesh& mesh, const BoundaryFeatures& features, int v0, int v1, const Point3& p, const CollapseOptions& options,
                          CollapseQuality* after, CollapseScratch* scratch) {
  CollapseScratch local;
  CollapseScratch& s = scratch ? *scratch : local;
  EVOMESH_ASSERT(v0 != v1 && v0 >= 0 && v1 >= 0 && at(v0) < mesh.n_vertices() && at(v1) < mesh.n_vertices());
  EVOMESH_ASSERT(!mesh.is_vertex_deleted(v0) && !mesh.is_vertex_deleted(v1));
  const VertexKind k0 = features.kind(v0), k1 = features.kind(v1);
  const bool b0 = k0 != VertexKind::Interior, b1 = k1 != VertexKind::Interior;
  const bool at_survivor = p == mesh.point(v1);

  // A kept (or frozen) vertex never goes and never moves (core3d/tet_mesh.h).
  if (mesh.is_kept(v0)) return Refusal::Boundary;
  if (mesh.is_kept(v1) && !at_survivor) return Refusal::Boundary;
  // Boundary rules that need no star: corners never go, boundary vertices never move.
  if (k0 == VertexKind::Corner) return Refusal::Boundary;
  if ((b0 || b1) && !at_survivor) return Refusal::Boundary;

  const bool cached = s.cache_valid && ((s.cached0 == v0 && s.cached1 == v1) || (s.cached0 == v1 && s.cached1 == v0));
  if (cached && s.cached0 == v1) {  // the same pair the other way round
    std::swap(s.star0, s.star1);
    std::swap(s.faces0, s.faces1);
    std::swap(s.link_vertices0, s.link_vertices1);
    std::swap(s.cached0, s.cached1);
  } else if (!cached) {
    cached_star(mesh, v0, s.star0, s.faces0, s);
    cached_star(mesh, v1, s.star1, s.faces1, s);
    s.links_built = false;
    if (s.cache_valid) {
      s.cached0 = v0;
      s.cached1 = v1;
      s.cached_link = -1;
    }
  }
  s.ring.clear();
  for (int t : s.star0)
    if (holds(mesh.tet(t), v1)) s.ring.push_back(t);
  if (s.ring.empty()) return Refusal::Topology;  // not an edge
  s.edge_faces.clear();
  for (int f : s.faces0)
    if (holds(mesh.boundary_face(f).v, v1)) s.edge_faces.push_back(f);
  const bool boundary_edge = !s.edge_faces.empty();

  // A boundary vertex goes only along a boundary edge (of its surface, or its feature); an interior
  // edge between two boundary vertices would pinch the domain.
  if (b0 && !boundary_edge) return Refusal::Boundary;
  int other = -1;
  if (k0 == VertexKind::Feature) {
    if (!features.is_feature_edge(v0, v1)) return Refusal::Boundary;
    other = other_feature_neighbour(mesh, features, v0, v1, s.faces0);
    if (other < 0 || features.is_feature_edge(v1, other)) return Refusal::Topology;
  }
  // Length first (the cheapest test, and what stops most collapses of coarsening, coarsening.h).
  if (options.max_edge_factor > 0.0 && mesh.has_rho()) {
    // The survivor's rho after the collapse (as collapse_edge carries it), and its new or changed
    // edges: to every vertex of v0's link it was not joined to, and, when it moves, to all.
    double rho1 = mesh.rho(v1);
    if (!at_survivor) {
      const Point3 d = sub(mesh.point(v1), mesh.point(v0));
      const double length2 = dot(d, d);
      const double w1 = length2 > 0 ? std::clamp(dot(sub(p, mesh.point(v0)), d) / length2, 0.0, 1.0) : 0.5;
      rho1 = (1.0 - w1) * mesh.rho(v0) + w1 * mesh.rho(v1);
    }
    auto too_long = [&](int x) {
      return x != kGhost && x != v0 && x != v1 && distance(p, mesh.point(x)) > options.max_edge_factor * 0.5 * (rho1 + mesh.rho(x));
    };
    // The link vertices from the stars directly (a vertex may be tested more than once): at the
    // survivor, those of v0's link that are not in v1's (marked first).
    if (s.vertex_stamp.size() < mesh.n_vertices()) s.vertex_stamp.resize(mesh.n_vertices(), 0u);
    if (++s.vertex_current == 0) {
      std::fill(s.vertex_stamp.begin(), s.vertex_stamp.end(), 0u);
      s.vertex_current = 1;
    }
    const unsigned in_link1 = s.vertex_current;
    if (at_survivor)
      for (int t : s.star1)
        for (int x : mesh.tet(t)) s.vertex_stamp[at(x)] = in_link1;
    for (int t : s.star0)
      for (int x : mesh.tet(t))
        if ((!at_survivor || s.vertex_stamp[at(x)] != in_link1) && too_long(x)) return Refusal::Quality;
    if (!at_survivor)
      for (int t : s.star1)
        for (int x : mesh.tet(t))
          if (too_long(x)) return Refusal::Quality;
  }
  // The link condition is the edge's, whichever way it collapses: once per pair while cached.
  const bool known = s.cache_valid && s.cached_link >= 0;
  if (!known && !s.links_built) {
    build_link_vertices(mesh, v0, s.star0, s.faces0, s.link_vertices0);
    build_link_vertices(mesh, v1, s.star1, s.faces1, s.link_vertices1);
    s.links_built = s.cache_valid;
  }
  const bool link = known ? s.cached_link == 1 : link_condition(mesh, v0, v1, s);
  if (s.cache_valid) s.cached_link = link ? 1 : 0;
  if (!link) return Refusal::Topology;

  // Boundary shape: the changed boundary faces (those of v0 off the edge) get v1 for v0.
  if (b0) {
    const Point3& x0 = mesh.point(v0);
    double nearest = kInfinity, longest = 0.0;
    for (int f : s.faces0) {
      const auto& fv = mesh.boundary_face(f).v;
      if (holds(fv, v1)) continue;
      Point3 x[3] = {mesh.point(fv[0]), mesh.point(fv[1]), mesh.point(fv[2])};
      const Point3 old_normal = cross(sub(x[1], x[0]), sub(x[2], x[0]));
      for (int i = 0; i < 3; ++i)
        if (fv[at(i)] == v0) x[i] = p;
      const Point3 new_normal = cross(sub(x[1], x[0]), sub(x[2], x[0]));
      if (angle_deg(old_normal, new_normal) > options.max_normal_turn_deg) return Refusal::Boundary;
      if (k0 == VertexKind::Surface) {
        nearest = std::min(nearest, point_triangle_distance(x0, x[0], x[1], x[2]));
        longest = std::max({longest, distance(x[0], x[1]), distance(x[1], x[2]), distance(x[2], x[0])});
      }
    }
    const auto too_far = [&](double d, double length) { return d > options.hausdorff || d > options.hausdorff_ratio * length; };
    if (k0 == VertexKind::Surface && too_far(nearest, longest)) return Refusal::Boundary;
    if (k0 == VertexKind::Feature &&
        too_far(point_segment_distance(x0, mesh.point(other), mesh.point(v1)), distance(mesh.point(other), mesh.point(v1))))
      return Refusal::Boundary;
  }

  // Geometry: every tetrahedron that survives with v0 replaced by v1 at p, or with v1 moved to p.
  for (int t : s.star0) {
    const auto& tv = mesh.tet(t);
    if (holds(tv, v1)) continue;
    const auto x = points_with(mesh, tv, local_of(tv, v0), p);
    if (orient3d(x[0], x[1], x[2], x[3]) != Orientation::Positive || !usable_tetrahedron(x[0], x[1], x[2], x[3])) return Refusal::Inversion;
  }
  if (!at_survivor)
    for (int t : s.star1) {
      const auto& tv = mesh.tet(t);
      if (holds(tv, v0)) continue;
      const auto x = points_with(mesh, tv, local_of(tv, v1), p);
      if (orient3d(x[0], x[1], x[2], x[3]) != Orientation::Positive || !usable_tetrahedron(x[0], x[1], x[2], x[3])) return Refusal::Inversion;
    }

  // Quality: the changed tetrahedra after, against what they replace (themselves and the ring); the
  // tetrahedra before are measured only when the result misses a bound (most collapses do not).
  CollapseQuality result{180.0, 0.0};
  for (int t : s.star0) {
    const auto& tv = mesh.tet(t);
    if (!holds(tv, v1)) worsen(result, points_with(mesh, tv, local_of(tv, v0), p));
  }
  if (!at_survivor)
    for (int t : s.star1) {
      const auto& tv = mesh.tet(t);
      if (!holds(tv, v0)) worsen(result, points_with(mesh, tv, local_of(tv, v1), p));
    }
  if (result.min_dihedral_deg < options.min_dihedral_deg || result.max_radius_ratio > options.max_radius_ratio) {
    CollapseQuality before{180.0, 0.0};
    for (int t : s.star0) worsen(before, points_with(mesh, mesh.tet(t), -1, p));
    if (!at_survivor)
      for (int t : s.star1)
        if (!holds(mesh.tet(t), v0)) worsen(before, points_with(mesh, mesh.tet(t), -1, p));
    if (result.min_dihedral_deg < options.min_dihedral_deg && result.min_dihedral_deg < before.min_dihedral_deg) return Refusal::Quality;
    if (result.max_radius_ratio > options.max_radius_ratio && result.max_radius_ratio > before.max_radius_ratio) return Refusal::Quality;
  }
  if (after) *after = result;
  return Refusal::None;
}

Refusal plan_collapse(const TetMesh& mesh, const BoundaryFeatures& features, int t, int edge, const CollapseOptions& options, CollapsePlan* plan,
                      CollapseScratch* scratch) {
  CollapseScratch local;
  CollapseScratch& s = scratch ? *scratch : local;
  EVOMESH_ASSERT(t >= 0 && at(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && edge >= 0 && edge < 6);
  const int a = mesh.tet(t)[at(tet_edge_vertices[edge][0])], b = mesh.tet(t)[at(tet_edge_vertices[edge][1])];
  Refusal first = Refusal::Boundary;
  bool found = false;
  auto consider = [&](int removed, int survivor, const Point3& position) {
    CollapseQuality q;
    const Refusal why = can_collapse_edge(mesh, features, removed, survivor, position, options, &q, &s);
    if (why != Refusal::None) {
      if (!found && first == Refusal::Boundary) first = why;
      return;
    }
    if (!found || q.min_dihedral_deg > plan->after.min_dihedral_deg) {
      found = true;
      plan->removed = removed;
      plan->survivor = survivor;
      plan->position = position;
      plan->after = q;
    }
  };
  const Point3 pa = mesh.point(a), pb = mesh.point(b);
  // The mesh does not change between the considerations: they share the stars (cleared on every exit).
  struct CacheScope {
    CollapseScratch& s;
    ~CacheScope() { s.cache_valid = false; }
  } scope{s};
  s.cache_valid = true;
  s.cached0 = s.cached1 = -1;
  s.cached_link = -1;
  consider(a, b, pb);
  consider(b, a, pa);
  if (options.allow_midpoint && features.kind(a) == VertexKind::Interior && features.kind(b) == VertexKind::Interior)
    consider(a, b, {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])});
  return found ? Refusal::None : first;
}

int collapse_edge(TetMesh& mesh, BoundaryFeatures& features, const CollapsePlan& plan, std::vector<int>* changed, CollapseScratch* scratch) {
  CollapseScratch local;
  CollapseScratch& s = scratch ? *scratch : local;
  const int v0 = plan.removed, v1 = plan.survivor;
  const Point3 p = plan.position;
  CollapseOptions relaxed;
  relaxed.min_dihedral_deg = 0.0;
  relaxed.max_radius_ratio = kInfinity;
  relaxed.max_normal_turn_deg = 180.0;
  relaxed.hausdorff = kInfinity;
  relaxed.hausdorff_ratio = kInfinity;
  EVOMESH_ASSERT(can_collapse_edge(mesh, features, v0, v1, p, relaxed, nullptr, &s) == Refusal::None);
  // The check left v0's star, its boundary faces, the ring and the edge's boundary faces in s.
  const int other = features.kind(v0) == VertexKind::Feature ? other_feature_neighbour(mesh, features, v0, v1, s.faces0) : -1;
  // The element fields: v0's tetrahedra change (the ring vanishes, the others take v1), and so do
  // v1's when v1 moves.
  ElementPatch<TetMesh> patch(mesh);
  const bool moves = p != mesh.point(v1);
  s.changed_tets.clear();
  for (int t : s.star0) {
    patch.add_old(t);
    if (!holds(mesh.tet(t), v1)) s.changed_tets.push_back(t);
  }
  if (moves) {
    vertex_star(mesh, v1, s.star_survivor, nullptr, &s);
    for (int t : s.star_survivor)
      if (!holds(mesh.tet(t), v0)) {
        patch.add_old(t);
        s.changed_tets.push_back(t);
      }
  }

  // What each ring tetrahedron (v0 v1 x y) glues: the neighbour n0 across (v0 x y) and n1 across (v1 x y).
  s.ring_links.clear();
  for (int r : s.ring) {
    const auto& tv = mesh.tet(r);
    const int i0 = local_of(tv, v0), i1 = local_of(tv, v1);
    CollapseScratch::RingLink link{};
    int o[2], n = 0;
    for (int x : tv)
      if (x != v0 && x != v1) o[n++] = x;
    link.x = o[0];
    link.y = o[1];
    link.n0 = mesh.neighbours(r)[at(i1)];
    link.n1 = mesh.neighbours(r)[at(i0)];
    link.back0 = is_tet(link.n0) ? back_face(mesh, link.n0, r) : -1;
    link.back1 = is_tet(link.n1) ? back_face(mesh, link.n1, r) : -1;
    s.ring_links.push_back(link);
  }
  for (const auto& link : s.ring_links) {
    if (is_tet(link.n0) && is_tet(link.n1)) {
      mesh.link_faces(link.n0, link.back0, link.n1, link.back1);
    } else if (is_tet(link.n0)) {
      // (v1 x y) was a boundary face of the ring: it now bounds n0, whose face (v0 x y) becomes it
      // (the same cycle: the ring saw both faces outward, n0 saw (v0 x y) the other way).
      mesh.set_boundary_face(link.n0, link.back0, boundary_face_of(link.n1));
    } else {
      EVOMESH_ASSERT_MSG(is_tet(link.n1), "collapse_edge: a ring tetrahedron with two boundary faces off the edge");
      const int h = boundary_face_of(link.n0);
      std::array<int, 3> fv = mesh.boundary_face(h).v;
      for (int& x : fv)
        if (x == v0) x = v1;
      mesh.set_boundary_face_vertices(h, fv);
      mesh.set_boundary_face(link.n1, link.back1, h);
    }
  }
  // v0's other tetrahedra take v1 in place, with their boundary faces.
  for (int t : s.star0) {
    const auto& tv = mesh.tet(t);
    if (holds(tv, v1)) continue;
    const int i0 = local_of(tv, v0);
    mesh.set_tet_vertex(t, i0, v1);
    for (int i = 0; i < 4; ++i) {
      const int n = mesh.neighbours(t)[at(i)];
      if (i == i0 || is_tet(n) || n == kNoNeighbour) continue;
      const int f = boundary_face_of(n);
      std::array<int, 3> fv = mesh.boundary_face(f).v;
      bool replaced = false;
      for (int& x : fv)
        if (x == v0) {
          x = v1;
          replaced = true;
        }
      if (replaced) mesh.set_boundary_face_vertices(f, fv);
    }
  }
  // Seeds of the vertices whose seed may have been a ring tetrahedron.
  for (const auto& link : s.ring_links) {
    const int keep = is_tet(link.n0) ? link.n0 : link.n1;
    mesh.set_vertex_tet(v1, keep);
    mesh.set_vertex_tet(link.x, keep);
    mesh.set_vertex_tet(link.y, keep);
  }
  for (int r : s.ring) mesh.delete_tet(r);
  // The boundary faces on the edge go, the highest index first (each removal moves the last face).
  std::sort(s.edge_faces.begin(), s.edge_faces.end(), std::greater<int>());
  for (int f : s.edge_faces) mesh.remove_boundary_face(f);

  // The survivor's place and attributes.
  transfer_on_collapse(mesh, v0, v1, p);  // rho and the fields by their rules (common/field_set.h)
  mesh.set_point(v1, p);
  features.on_collapse(v0, v1, other);
  mesh.delete_vertex(v0);
  patch.finish(s.changed_tets.data(), static_cast<int>(s.changed_tets.size()));
  if (changed) vertex_star(mesh, v1, *changed, nullptr, &s);
  return v1;
}

std::array<int, 2> EdgeCollapser::edge(int t, int k) const {
  const auto& tv = mesh_.tet(t);
  return {tv[at(tet_edge_vertices[k][0])], tv[at(tet_edge_vertices[k][1])]};
}

void EdgeCollapser::apply(int t, int k, const Plan& plan, std::vector<int>& changed, std::vector<std::int64_t>* ring_ids) {
  scratch_.star_cache_on = false;  // the mesh changes: the element's stars are stale
  scratch_.n_star_cache = 0;
  if (ring_ids) {
    edge_star(mesh_, t, k, ring_);
    ring_ids->clear();
    for (int r : ring_)
      for (int v : mesh_.tet(r)) ring_ids->push_back(mesh_.id(v));
  }
  collapse_edge(mesh_, features_, plan, &changed, &scratch_);
}

}  // namespace evomesh::core3d
