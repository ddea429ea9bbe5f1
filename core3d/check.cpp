#include "core3d/check.h"

#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace evomesh::core3d {

namespace {

constexpr std::size_t kMaxProblems = 50;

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

void check_tet(const TetMesh& m, int t, CheckReport& report) {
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

}  // namespace

CheckReport check_mesh(const TetMesh& m) {
  CheckReport report;
  std::vector<char> used(m.n_vertices(), 0);
  for (int t = 0; t < static_cast<int>(m.n_tet_slots()); ++t) {
    if (m.is_deleted(t)) continue;
    check_tet(m, t, report);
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
  for (std::size_t i = 1; i < order.size(); ++i)
    if (m.point(order[i]) == m.point(order[i - 1]))
      add(report, "vertices #" + std::to_string(m.id(order[i - 1])) + " and #" + std::to_string(m.id(order[i])) + " have the same coordinates");
  return report;
}

CheckReport check_local(const TetMesh& m, const std::vector<int>& tets) {
  CheckReport report;
  for (int t : tets) {
    if (t < 0 || t >= static_cast<int>(m.n_tet_slots())) { add(report, "invalid tetrahedron index " + std::to_string(t)); continue; }
    if (!m.is_deleted(t)) check_tet(m, t, report);
  }
  return report;
}

}  // namespace evomesh::core3d
