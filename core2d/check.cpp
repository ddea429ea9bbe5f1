#include "core2d/check.h"

#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace evomesh::core2d {

namespace {

constexpr std::size_t kMaxProblems = 50;  // a broken mesh can have millions; the first ones tell

class Reporter {
public:
  explicit Reporter(CheckReport& report) : report_(report) {}
  void add(const std::string& problem) {
    if (report_.problems.size() < kMaxProblems) report_.problems.push_back(problem);
    else if (report_.problems.size() == kMaxProblems) report_.problems.push_back("... more problems not listed");
  }

private:
  CheckReport& report_;
};

std::string vname(const TriMesh& m, VertexHandle v) { return "#" + std::to_string(m.id(v)); }

std::string fname(const TriMesh& m, FaceHandle f) {
  std::string s = "triangle " + std::to_string(f.idx()) + " (";
  bool first = true;
  for (VertexHandle v : m.fv_range(f)) {
    s += (first ? "" : " ") + vname(m, v);
    first = false;
  }
  return s + ")";
}

void check_face(const TriMesh& m, FaceHandle f, Reporter& out) {
  HalfedgeHandle h0 = m.halfedge_handle(f);
  if (!h0.is_valid()) { out.add("triangle " + std::to_string(f.idx()) + " has no halfedge"); return; }
  VertexHandle v[3];
  HalfedgeHandle h = h0;
  for (int k = 0; k < 3; ++k) {
    if (m.face_handle(h) != f) { out.add(fname(m, f) + ": halfedge " + std::to_string(h.idx()) + " does not point back to it"); return; }
    if (m.status(m.edge_handle(h)).deleted()) { out.add(fname(m, f) + ": uses a deleted edge"); return; }
    if (m.next_halfedge_handle(m.prev_halfedge_handle(h)) != h) { out.add(fname(m, f) + ": next/prev links broken"); return; }
    if (m.opposite_halfedge_handle(m.opposite_halfedge_handle(h)) != h) { out.add(fname(m, f) + ": opposite links broken"); return; }
    v[k] = m.to_vertex_handle(h);
    if (m.status(v[k]).deleted()) { out.add(fname(m, f) + ": uses a deleted vertex"); return; }
    if (m.from_vertex_handle(m.next_halfedge_handle(h)) != v[k]) { out.add(fname(m, f) + ": halfedges do not chain"); return; }
    h = m.next_halfedge_handle(h);
  }
  if (h != h0) { out.add(fname(m, f) + ": is not a triangle (its halfedge loop does not close after 3)"); return; }
  if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) { out.add(fname(m, f) + ": repeats a vertex"); return; }
  const Orientation o = orient2d(m.point(v[0]).data(), m.point(v[1]).data(), m.point(v[2]).data());
  if (o != Orientation::Positive)
    out.add(fname(m, f) + (o == Orientation::Zero ? ": has zero area" : ": is inverted (clockwise)"));
}

void check_edge(const TriMesh& m, EdgeHandle e, Reporter& out) {
  const HalfedgeHandle h0 = m.halfedge_handle(e, 0), h1 = m.halfedge_handle(e, 1);
  const bool b0 = !m.face_handle(h0).is_valid(), b1 = !m.face_handle(h1).is_valid();
  const std::string name = "edge " + vname(m, m.from_vertex_handle(h0)) + "-" + vname(m, m.to_vertex_handle(h0));
  if (b0 && b1) { out.add(name + " has no triangle"); return; }
  if (m.is_boundary(e) != (b0 || b1)) out.add(name + ": boundary status inconsistent");
  if (m.is_constrained(e)) {
    const int c = m.curve(e);
    const char* what = b0 || b1 ? " is on the boundary but has no curve" : " is on an interface but has no curve";
    if (c < 0 || c >= static_cast<int>(m.curves().size())) out.add(name + what);
    else if (m.curves()[static_cast<std::size_t>(c)].tag != m.tag(e))
      out.add(name + ": its tag " + std::to_string(m.tag(e)) + " differs from its curve's tag " +
              std::to_string(m.curves()[static_cast<std::size_t>(c)].tag));
  } else if (m.curve(e) != -1) {
    out.add(name + " is interior (same region on both sides, no tag) but carries a curve");
  }
}

void check_vertex(const TriMesh& m, VertexHandle v, Reporter& out) {
  const auto& p = m.point(v);
  if (!std::isfinite(p[0]) || !std::isfinite(p[1])) out.add("vertex " + vname(m, v) + " has a coordinate that is not finite");
  if (p[2] != 0.0) out.add("vertex " + vname(m, v) + " is off the plane z = 0");
  if (m.is_isolated(v)) { out.add("vertex " + vname(m, v) + " belongs to no triangle"); return; }
  if (!m.is_manifold(v)) out.add("vertex " + vname(m, v) + " is not manifold");
  if (m.is_constrained(v)) {
    if (!m.is_corner(v)) {
      const int c = m.vertex_curve(v);
      const char* what = m.is_boundary(v) ? "boundary vertex " : "interface vertex ";
      if (c < 0 || c >= static_cast<int>(m.curves().size())) out.add(what + vname(m, v) + " is neither a corner nor on a curve");
      else if (m.n_constrained_edges(v) != 2) out.add(what + vname(m, v) + " is on " + std::to_string(m.n_constrained_edges(v)) + " constrained edges but not a corner");
    }
  } else if (m.is_corner(v) || m.vertex_curve(v) != -1) {
    out.add("interior vertex " + vname(m, v) + " is marked as a corner or as on a curve");
  }
}

}  // namespace

CheckReport check_mesh(const TriMesh& m) {
  CheckReport report;
  Reporter out(report);
  for (FaceHandle f : m.faces()) check_face(m, f, out);
  for (EdgeHandle e : m.edges()) check_edge(m, e, out);
  for (VertexHandle v : m.vertices()) check_vertex(m, v, out);
  if (!report.ok()) return report;  // counting below assumes consistent links

  // No duplicate vertices.
  std::vector<VertexHandle> order;
  order.reserve(m.n_vertices());
  for (VertexHandle v : m.vertices()) order.push_back(v);
  std::sort(order.begin(), order.end(), [&](VertexHandle a, VertexHandle b) {
    const auto &pa = m.point(a), &pb = m.point(b);
    return pa[0] < pb[0] || (pa[0] == pb[0] && pa[1] < pb[1]);
  });
  for (std::size_t i = 1; i < order.size(); ++i)
    if (m.point(order[i]) == m.point(order[i - 1]))
      out.add("vertices " + vname(m, order[i - 1]) + " and " + vname(m, order[i]) + " have the same coordinates");

  // Euler characteristic: V - E + F == 2C - L.
  long n_v = 0, n_e = 0, n_f = 0;
  for (VertexHandle v : m.vertices()) { (void)v; ++n_v; }
  for (EdgeHandle e : m.edges()) { (void)e; ++n_e; }
  for (FaceHandle f : m.faces()) { (void)f; ++n_f; }
  long loops = 0;
  std::vector<char> seen(m.n_halfedges(), 0);
  for (HalfedgeHandle h0 : m.halfedges()) {
    if (!m.is_boundary(h0) || seen[static_cast<std::size_t>(h0.idx())]) continue;
    ++loops;
    HalfedgeHandle h = h0;
    std::size_t guard = 0;
    do {
      seen[static_cast<std::size_t>(h.idx())] = 1;
      h = m.next_halfedge_handle(h);
    } while (h != h0 && ++guard <= m.n_halfedges());
    if (h != h0) { out.add("a boundary loop does not close"); return report; }
  }
  long components = 0;
  std::vector<char> visited(m.n_faces(), 0);
  std::vector<FaceHandle> stack;
  for (FaceHandle f0 : m.faces()) {
    if (visited[static_cast<std::size_t>(f0.idx())]) continue;
    ++components;
    stack.push_back(f0);
    visited[static_cast<std::size_t>(f0.idx())] = 1;
    while (!stack.empty()) {
      const FaceHandle f = stack.back();
      stack.pop_back();
      for (FaceHandle g : m.ff_range(f))
        if (!visited[static_cast<std::size_t>(g.idx())]) { visited[static_cast<std::size_t>(g.idx())] = 1; stack.push_back(g); }
    }
  }
  const long chi = n_v - n_e + n_f;
  if (chi != 2 * components - loops)
    out.add("Euler characteristic V - E + F = " + std::to_string(chi) + " but the mesh has " + std::to_string(components) +
            " components and " + std::to_string(loops) + " boundary loops (expected " + std::to_string(2 * components - loops) + ")");
  return report;
}

CheckReport check_local(const TriMesh& m, const std::vector<FaceHandle>& faces) {
  CheckReport report;
  Reporter out(report);
  for (FaceHandle f : faces) {
    if (!f.is_valid() || static_cast<std::size_t>(f.idx()) >= m.n_faces()) { out.add("invalid face handle"); continue; }
    if (m.status(f).deleted()) continue;
    check_face(m, f, out);
    if (!report.ok()) continue;
    for (HalfedgeHandle h : m.fh_range(f)) check_edge(m, m.edge_handle(h), out);
    for (VertexHandle v : m.fv_range(f)) check_vertex(m, v, out);
  }
  return report;
}

}  // namespace evomesh::core2d
