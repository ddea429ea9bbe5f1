#include "core3d/check.h"

#include "common/facet_intersection.h"
#include "common/facet_winding.h"
#include "common/predicates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <unordered_map>

namespace evomesh::core3d {

namespace {

constexpr std::size_t kMaxProblems = 50;

// Item 4's message for duplicated boundary nodes (check.h says why a slit is refused).
constexpr const char* kSlitAdvice =
    "(a zero-width crack whose two sides are meshed with duplicated nodes), which evomesh does not support: give the two sides "
    "of the crack two regions that share its nodes, an interface (README, \"A user's mesh: regions, interfaces, sizes\")";

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

std::string vname(const TetMesh& m, int v) { return "#" + std::to_string(m.id(v)); }

void add(CheckReport& report, const std::string& problem) {
  if (report.problems.size() < kMaxProblems) report.problems.push_back(problem);
  else if (report.problems.size() == kMaxProblems) report.problems.push_back("... more problems not listed");
}

std::string tname(const TetMesh& m, int t) {
  const auto& v = m.tet(t);
  return "tetrahedron " + std::to_string(t) + " (#" + std::to_string(m.id(v[0])) + " #" + std::to_string(m.id(v[1])) + " #" +
         std::to_string(m.id(v[2])) + " #" + std::to_string(m.id(v[3])) + ")";
}

std::array<int, 3> face_of(const TetMesh& m, int t, int i) {
  const auto& v = m.tet(t);
  return {v[static_cast<std::size_t>(kFaceVertices[i][0])], v[static_cast<std::size_t>(kFaceVertices[i][1])],
          v[static_cast<std::size_t>(kFaceVertices[i][2])]};
}

bool same_set(std::array<int, 3> a, std::array<int, 3> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

bool same_cycle(const std::array<int, 3>& x, const std::array<int, 3>& y) {
  for (int s = 0; s < 3; ++s)
    if (x[0] == y[static_cast<std::size_t>(s)] && x[1] == y[static_cast<std::size_t>((s + 1) % 3)] && x[2] == y[static_cast<std::size_t>((s + 2) % 3)])
      return true;
  return false;
}

// Item 6: six times the volume as the operators compute it (the double triple product of three
// edge vectors, from each corner in turn), and the normalised volume 6V / l_max^3 against `floor`.
// Six times the volume of x as the operators compute it (the double triple product of the edge
// vectors from a corner; the smallest over the corners when it is small), its corner, and l_max^3.
double smallest_triple_product(const std::array<Point3, 4>& x, int& corner, double& cube) {
  auto product_from = [&](int i, double& longest) {
    const Point3& o = x[static_cast<std::size_t>(i)];
    Point3 e[3];
    for (int k = 0; k < 3; ++k) {
      e[k] = sub(x[static_cast<std::size_t>(kFaceVertices[i][k])], o);
      longest = std::max(longest, dot(e[k], e[k]));
    }
    // From the corner opposite face i, its outward order makes the product positive.
    return dot(e[0], cross(e[1], e[2]));
  };
  double longest = 0.0;
  double six_volume = product_from(0, longest);
  const Point3 last = sub(x[3], x[1]), middle = sub(x[2], x[1]), across = sub(x[3], x[2]);
  longest = std::max({longest, dot(last, last), dot(middle, middle), dot(across, across)});
  cube = longest * std::sqrt(longest);
  corner = 0;
  // The products from the other corners differ from this one by their rounding, less than 2e-14
  // l_max^3 (ten roundings of at most 6 l_max^3); past 1e-12 l_max^3 they are all positive.
  if (!(six_volume > 1e-12 * cube))
    for (int i = 1; i < 4; ++i) {
      double unused = 0.0;
      const double product = product_from(i, unused);
      if (!(product >= six_volume)) { six_volume = product; corner = i; }
    }
  return six_volume;
}

void check_tet_measure(const TetMesh& m, int t, double floor, CheckReport& report) {
  const auto& v = m.tet(t);
  const std::array<Point3, 4> x = {m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])};
  int corner = 0;
  double cube = 0.0;
  const double six_volume = smallest_triple_product(x, corner, cube);
  if (!(six_volume > 0.0)) {
    add(report, tname(m, t) + ": its volume is positive (exactly) but " + number(six_volume / 6.0) + " in double precision (from vertex " +
                    vname(m, v[static_cast<std::size_t>(corner)]) + "): too flat for the operators' arithmetic");
    return;
  }
  if (six_volume < floor * cube)
    add(report, tname(m, t) + " is degenerate: 6V / l_max^3 = " + number(six_volume / cube) + ", below the floor " + number(floor));
}

// floor < 0: no item 6 (check_local); 0: the double-precision volume only; > 0: and the floor.
void check_tet(const TetMesh& m, int t, double floor, CheckReport& report) {
  const auto& v = m.tet(t);
  const int nv = static_cast<int>(m.n_vertices());
  for (int x : v)
    if (x < 0 || x >= nv) { add(report, "tetrahedron " + std::to_string(t) + " names vertex " + std::to_string(x) + " that does not exist"); return; }
  for (int x : v)
    if (m.is_vertex_deleted(x)) { add(report, tname(m, t) + " names the deleted vertex #" + std::to_string(m.id(x))); return; }
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      if (v[static_cast<std::size_t>(a)] == v[static_cast<std::size_t>(b)]) { add(report, tname(m, t) + " repeats a vertex"); return; }
  const Orientation o = orient3d(m.point(v[0]).data(), m.point(v[1]).data(), m.point(v[2]).data(), m.point(v[3]).data());
  if (o != Orientation::Positive) add(report, tname(m, t) + (o == Orientation::Zero ? " has zero volume" : " is inverted"));
  else if (floor >= 0.0) check_tet_measure(m, t, floor, report);
  for (int i = 0; i < 4; ++i) {
    const int n = m.neighbours(t)[static_cast<std::size_t>(i)];
    const auto f = face_of(m, t, i);
    if (is_tet(n)) {
      if (n >= static_cast<int>(m.n_tet_slots()) || m.is_deleted(n)) { add(report, tname(m, t) + ": neighbour " + std::to_string(i) + " is not a live tetrahedron"); continue; }
      int back = -1;
      for (int j = 0; j < 4; ++j)
        if (m.neighbours(n)[static_cast<std::size_t>(j)] == t) back = j;
      if (back < 0) { add(report, tname(m, t) + ": neighbour " + std::to_string(n) + " does not name it back"); continue; }
      const auto g = face_of(m, n, back);
      if (!same_set(f, g)) add(report, tname(m, t) + " and tetrahedron " + std::to_string(n) + " do not share the face between them");
      else if (same_cycle(f, g)) add(report, tname(m, t) + " and tetrahedron " + std::to_string(n) + " lie on the same side of their common face");
      else if (m.region(t) != m.region(n))
        add(report, tname(m, t) + " (region " + std::to_string(m.region(t)) + ") and tetrahedron " + std::to_string(n) + " (region " +
                        std::to_string(m.region(n)) + ") are neighbours: the interface between them is not held");
    } else {
      const int bf = boundary_face_of(n);
      if (bf < 0 || bf >= static_cast<int>(m.n_boundary_faces())) { add(report, tname(m, t) + ": face " + std::to_string(i) + " has no neighbour and no boundary face"); continue; }
      const BoundaryFace& b = m.boundary_face(bf);
      if (b.tet != t || b.local != i) add(report, "boundary face " + std::to_string(bf) + " does not name " + tname(m, t) + " face " + std::to_string(i) + " back");
      else if (!same_cycle(f, b.v)) add(report, "boundary face " + std::to_string(bf) + " is not outward for " + tname(m, t));
    }
  }
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x) {
    parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    x = parent[static_cast<std::size_t>(x)];
  }
  return x;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

int sign(Orientation o) { return static_cast<int>(o); }

// Positive when link vertex a lies beyond b in the gnomonic projection from v along the direction
// d* = (1, e, e^2) (check.h, item 9): the lexicographic order of (y, z) / (-phi) with phi(x) = x.d*,
// each comparison the sign of a difference of products of coordinate differences, whose leading
// coefficient in e is one orient2d of the coordinate projections of (v, a, b).
int gnomonic_compare(const Point3& v, const Point3& a, const Point3& b) {
  using Planar = std::array<double, 2>;
  const int xy = sign(orient2d(Planar{v[0], v[1]}, Planar{a[0], a[1]}, Planar{b[0], b[1]}));
  if (xy != 0) return xy;
  const int yz = sign(orient2d(Planar{v[1], v[2]}, Planar{a[1], a[2]}, Planar{b[1], b[2]}));
  if (yz != 0) return -yz;
  return sign(orient2d(Planar{v[0], v[2]}, Planar{a[0], a[2]}, Planar{b[0], b[2]}));
}

}  // namespace

// Item 7a: the tetrahedra around each vertex are connected through faces, inner ones or
// interface pairs (a union-find over the corners: corner k of t is node 4 t + k).
void check_vertex_manifold(const TetMesh& m, CheckReport& report) {
  const int slots = static_cast<int>(m.n_tet_slots());
  const std::size_t n_vertices = m.n_vertices();
  {
    std::vector<int> parent(4 * static_cast<std::size_t>(slots));
    std::iota(parent.begin(), parent.end(), 0);
    for (int t = 0; t < slots; ++t) {
      if (m.is_deleted(t)) continue;
      const auto& tv = m.tet(t);
      for (int i = 0; i < 4; ++i) {
        const int n = m.neighbours(t)[static_cast<std::size_t>(i)];
        int other = -1;
        if (is_tet(n)) other = n;
        else if (m.twin(boundary_face_of(n)) >= 0) other = m.boundary_face(m.twin(boundary_face_of(n))).tet;
        if (other <= t) continue;  // each pair once
        const auto& ov = m.tet(other);
        for (int k = 0; k < 3; ++k) {
          const int local = kFaceVertices[i][k];
          for (int j = 0; j < 4; ++j)
            if (ov[static_cast<std::size_t>(j)] == tv[static_cast<std::size_t>(local)]) unite(parent, 4 * t + local, 4 * other + j);
        }
      }
    }
    std::vector<int> root(n_vertices, -1), first(n_vertices, -1);
    std::vector<char> reported(n_vertices, 0);
    for (int t = 0; t < slots; ++t) {
      if (m.is_deleted(t)) continue;
      for (int k = 0; k < 4; ++k) {
        const std::size_t v = static_cast<std::size_t>(m.tet(t)[static_cast<std::size_t>(k)]);
        const int r = find_root(parent, 4 * t + k);
        if (root[v] < 0) { root[v] = r; first[v] = t; }
        else if (root[v] != r && !reported[v]) {
          reported[v] = 1;
          add(report, "vertex " + vname(m, static_cast<int>(v)) + " is not manifold: tetrahedra " + std::to_string(first[v]) + " and " +
                          std::to_string(t) + " hold it but are not connected through the faces around it (they touch at that vertex only)");
        }
      }
    }
  }
}

namespace {

// Items 7 to 9 (check.h): every vertex manifold, the outer boundary faces a disjoint union of
// embedded closed surfaces, and the mesh covering the inner side of each once.
void check_manifold_and_embedding(const TetMesh& m, CheckReport& report) {
  const std::size_t n_vertices = m.n_vertices();

  check_vertex_manifold(m, report);  // item 7a
  if (!report.ok()) return;

  // Item 7b: the outer boundary faces around each vertex form one fan, closed: as the link edges
  // a -> b of the faces (v, a, b), each link vertex starts one edge and ends one, in one cycle.
  std::vector<int> outer;  // outer face index -> boundary face
  std::vector<std::array<int, 3>> triangles;
  for (int f = 0; f < static_cast<int>(m.n_boundary_faces()); ++f)
    if (m.twin(f) < 0) {
      outer.push_back(f);
      triangles.push_back(m.boundary_face(f).v);
    }
  struct Corner {
    int v, a, b, face;
  };
  std::vector<Corner> corners;
  corners.reserve(3 * triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      corners.push_back({triangles[f][static_cast<std::size_t>(k)], triangles[f][static_cast<std::size_t>((k + 1) % 3)],
                         triangles[f][static_cast<std::size_t>((k + 2) % 3)], static_cast<int>(f)});
  std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) { return x.v < y.v || (x.v == y.v && x.a < y.a); });
  std::vector<int> parent(triangles.size());  // shells: faces joined through their fans
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> fan_begin(n_vertices, -1), fan_end(n_vertices, -1);
  auto next_in_fan = [&](int begin, int end, int a) {  // the corner (v, a, .) of the fan, or -1
    auto it = std::lower_bound(corners.begin() + begin, corners.begin() + end, a, [](const Corner& c, int key) { return c.a < key; });
    return it != corners.begin() + end && it->a == a ? static_cast<int>(it - corners.begin()) : -1;
  };
  for (std::size_t begin = 0; begin < corners.size();) {
    std::size_t end = begin;
    while (end < corners.size() && corners[end].v == corners[begin].v) ++end;
    const int v = corners[begin].v;
    const int b = static_cast<int>(begin), e = static_cast<int>(end);
    fan_begin[static_cast<std::size_t>(v)] = b;
    fan_end[static_cast<std::size_t>(v)] = e;
    std::string problem;
    for (std::size_t i = begin + 1; i < end && problem.empty(); ++i)
      if (corners[i].a == corners[i - 1].a)
        problem = "the boundary edge " + vname(m, v) + "-" + vname(m, corners[i].a) + " starts more than one boundary face around it";
    for (std::size_t i = begin; i < end && problem.empty(); ++i)
      if (next_in_fan(b, e, corners[i].b) < 0)
        problem = "the boundary edge " + vname(m, v) + "-" + vname(m, corners[i].b) + " is on one boundary face around it, not two";
    if (problem.empty()) {
      std::size_t length = 0;
      int c = b;
      do {
        ++length;
        unite(parent, corners[static_cast<std::size_t>(c)].face, corners[begin].face);
        c = next_in_fan(b, e, corners[static_cast<std::size_t>(c)].b);
      } while (c != b && length <= end - begin);
      if (length != end - begin)
        problem = "its boundary faces form more than one fan (the boundary touches itself there)";
    }
    if (!problem.empty()) add(report, "vertex " + vname(m, v) + " is not manifold: " + problem);
    begin = end;
  }
  if (!report.ok()) return;

  // Item 8: no two outer boundary faces meet but along what they share.
  auto face_name = [&](int f) {
    const auto& v = triangles[static_cast<std::size_t>(f)];
    return "boundary face " + std::to_string(outer[static_cast<std::size_t>(f)]) + " (" + vname(m, v[0]) + " " + vname(m, v[1]) + " " + vname(m, v[2]) + ")";
  };
  const std::vector<FacetPair> pairs = improper_triangle_pairs(m.points(), triangles, kMaxProblems);
  for (const FacetPair& p : pairs) {
    const std::string faces = face_name(p.first) + " and " + face_name(p.second);
    switch (p.contact) {
      case FacetContact::Crossing: add(report, faces + " cross: the mesh overlaps itself"); break;
      case FacetContact::Touching: add(report, faces + " touch (a vertex or an edge of one lies on the other): the boundary is not a set of disjoint closed surfaces"); break;
      default: add(report, faces + " overlap (coplanar): the mesh overlaps itself"); break;
    }
  }
  if (!pairs.empty()) return;

  // Item 9: one query per shell, at its lexicographically largest vertex.
  std::vector<int> label(triangles.size()), shell_of_root(triangles.size(), -1), shell_vertex;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const int r = find_root(parent, static_cast<int>(f));
    if (shell_of_root[static_cast<std::size_t>(r)] < 0) {
      shell_of_root[static_cast<std::size_t>(r)] = static_cast<int>(shell_vertex.size());
      shell_vertex.push_back(triangles[f][0]);
    }
    const int s = shell_of_root[static_cast<std::size_t>(r)];
    label[f] = s;
    for (int v : triangles[f])
      if (m.point(v) > m.point(shell_vertex[static_cast<std::size_t>(s)])) shell_vertex[static_cast<std::size_t>(s)] = v;
  }
  const std::size_t n_shells = shell_vertex.size();
  std::vector<WindingQuery> queries(n_shells);
  std::vector<int> own(n_shells), shell_faces(n_shells, 0);
  for (std::size_t f = 0; f < triangles.size(); ++f) ++shell_faces[static_cast<std::size_t>(label[f])];
  for (std::size_t s = 0; s < n_shells; ++s) {
    const int v = shell_vertex[s];
    queries[s] = {v, static_cast<int>(s)};
    const int b = fan_begin[static_cast<std::size_t>(v)], e = fan_end[static_cast<std::size_t>(v)];
    int best = b;
    for (int c = b + 1; c < e; ++c)
      if (gnomonic_compare(m.point(v), m.point(corners[static_cast<std::size_t>(c)].a), m.point(corners[static_cast<std::size_t>(best)].a)) > 0) best = c;
    const int a = corners[static_cast<std::size_t>(best)].a, next = corners[static_cast<std::size_t>(best)].b;
    int previous = a;
    for (int c = b; c < e; ++c)
      if (corners[static_cast<std::size_t>(c)].b == a) previous = corners[static_cast<std::size_t>(c)].a;
    own[s] = orient3d(m.point(v).data(), m.point(previous).data(), m.point(a).data(), m.point(next).data()) == Orientation::Negative ? 1 : 0;
  }
  const std::vector<Winding> winding = winding_numbers_3(m.points(), triangles, label, queries);
  for (std::size_t s = 0; s < n_shells; ++s) {
    const std::string shell = "the boundary surface through " + vname(m, shell_vertex[s]) + " (" + std::to_string(shell_faces[s]) + " faces)";
    if (winding[s].on_facet >= 0) { add(report, shell + " touches " + face_name(winding[s].on_facet)); continue; }
    const int cover = winding[s].value + own[s];
    if (cover == 1) continue;
    std::vector<int> around(n_shells, 0);
    bool on = false;
    for (std::size_t f = 0; f < triangles.size(); ++f)
      if (static_cast<std::size_t>(label[f]) != s)
        around[static_cast<std::size_t>(label[f])] += ray_crossing_3(m.point(triangles[f][0]), m.point(triangles[f][1]), m.point(triangles[f][2]),
                                                                     m.point(shell_vertex[s]), on);
    std::string inside = " inside another part of the mesh";
    for (std::size_t k = 0; k < n_shells; ++k)
      if (around[k] != 0) { inside = " inside the boundary surface through " + vname(m, shell_vertex[k]); break; }
    add(report, shell + " lies" + inside + ": the mesh beside it is covered " + std::to_string(cover) +
                    " times, not once (overlapping parts, or a part nested in another)");
  }
}

}  // namespace

CheckReport check_mesh(const TetMesh& m, const CheckOptions& options) {
  CheckReport report;
  std::vector<char> used(m.n_vertices(), 0);
  for (int t = 0; t < static_cast<int>(m.n_tet_slots()); ++t) {
    if (m.is_deleted(t)) continue;
    check_tet(m, t, options.min_normalized_volume, report);
    for (int v : m.tet(t))
      if (v >= 0 && v < static_cast<int>(m.n_vertices())) used[static_cast<std::size_t>(v)] = 1;
  }
  for (std::size_t f = 0; f < m.n_boundary_faces(); ++f) {
    const BoundaryFace& b = m.boundary_face(static_cast<int>(f));
    if (b.tet < 0 || b.tet >= static_cast<int>(m.n_tet_slots()) || m.is_deleted(b.tet) ||
        m.neighbours(b.tet)[static_cast<std::size_t>(b.local)] != encode_boundary_face(static_cast<int>(f)))
      add(report, "boundary face " + std::to_string(f) + " is not attached to its tetrahedron");
    for (int x : b.v)
      if (x >= 0 && x < static_cast<int>(m.n_vertices()) && m.is_vertex_deleted(x))
        add(report, "boundary face " + std::to_string(f) + " names the deleted vertex #" + std::to_string(m.id(x)));
    if (b.twin < 0) continue;
    if (b.twin >= static_cast<int>(m.n_boundary_faces()) || m.twin(b.twin) != static_cast<int>(f)) {
      add(report, "interface face " + std::to_string(f) + ": its twin " + std::to_string(b.twin) + " does not name it back");
      continue;
    }
    const BoundaryFace& o = m.boundary_face(b.twin);
    if (!same_set(b.v, o.v) || same_cycle(b.v, o.v) || o.tag != b.tag)
      add(report, "interface face " + std::to_string(f) + " and its twin " + std::to_string(b.twin) + " are not one triangle seen from its two sides with one tag");
    else if (b.tet >= 0 && o.tet >= 0 && b.tet < static_cast<int>(m.n_tet_slots()) && o.tet < static_cast<int>(m.n_tet_slots()) && !m.is_deleted(b.tet) &&
             !m.is_deleted(o.tet) && m.region(b.tet) == m.region(o.tet))
      add(report, "interface face " + std::to_string(f) + " has region " + std::to_string(m.region(b.tet)) + " on both sides");
  }
  // Items 4 and 5 on the live vertices: a deleted vertex (a slot an edge collapse left until
  // compaction) belongs to nothing.
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    if (m.is_vertex_deleted(static_cast<int>(v))) continue;
    for (double x : m.point(static_cast<int>(v)))
      if (!std::isfinite(x)) { add(report, "vertex #" + std::to_string(m.id(static_cast<int>(v))) + " has a coordinate that is not finite"); break; }
    if (!used[v]) add(report, "vertex #" + std::to_string(m.id(static_cast<int>(v))) + " belongs to no tetrahedron");
  }
  if (!report.ok()) return report;

  // Each region's boundary: a closed, consistently oriented surface.
  std::map<int, std::unordered_map<std::uint64_t, int>> directed;
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  for (const BoundaryFace& b : m.boundary_faces()) {
    auto& edges = directed[m.region(b.tet)];
    for (int k = 0; k < 3; ++k) ++edges[key(b.v[static_cast<std::size_t>(k)], b.v[static_cast<std::size_t>((k + 1) % 3)])];
  }
  for (const auto& [region, edges] : directed)
    for (const auto& [k, count] : edges) {
      const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
      auto it = edges.find(key(b, a));
      if (count != 1 || it == edges.end() || it->second != 1)
        add(report, "boundary edge #" + std::to_string(m.id(a)) + "-#" + std::to_string(m.id(b)) +
                        (directed.size() > 1 ? " of region " + std::to_string(region) : std::string()) +
                        " is not shared by exactly two consistently oriented boundary faces");
    }

  std::vector<int> order;
  order.reserve(m.n_live_vertices());
  for (int v = 0; v < static_cast<int>(m.n_vertices()); ++v)
    if (!m.is_vertex_deleted(v)) order.push_back(v);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.point(a) < m.point(b); });
  std::vector<char> on_boundary(m.n_vertices(), 0);
  for (const BoundaryFace& b : m.boundary_faces())
    if (b.twin < 0)
      for (int x : b.v) on_boundary[static_cast<std::size_t>(x)] = 1;
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (m.point(order[i]) != m.point(order[i - 1])) continue;
    const std::string both = "vertices #" + std::to_string(m.id(order[i - 1])) + " and #" + std::to_string(m.id(order[i])) + " have the same coordinates";
    const Point3& p = m.point(order[i]);
    if (on_boundary[static_cast<std::size_t>(order[i])] && on_boundary[static_cast<std::size_t>(order[i - 1])])
      add(report, both + " (" + number(p[0]) + ", " + number(p[1]) + ", " + number(p[2]) + ") and both lie on the boundary: a slit " + kSlitAdvice);
    else
      add(report, both);
  }
  if (report.ok()) check_manifold_and_embedding(m, report);
  return report;
}

CheckReport check_local(const TetMesh& m, const std::vector<int>& tets) {
  CheckReport report;
  for (int t : tets) {
    if (t < 0 || t >= static_cast<int>(m.n_tet_slots())) { add(report, "invalid tetrahedron index " + std::to_string(t)); continue; }
    if (!m.is_deleted(t)) check_tet(m, t, -1.0, report);
  }
  return report;
}

bool usable_tetrahedron(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  int corner = 0;
  double cube = 0.0;
  const double six_volume = smallest_triple_product({a, b, c, d}, corner, cube);
  return six_volume > 0.0 && six_volume >= kMinNormalizedVolume * cube;
}

}  // namespace evomesh::core3d
