#include "core2d/check.h"

#include "common/facet_intersection.h"
#include "common/facet_winding.h"
#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace evomesh::core2d {

namespace {

constexpr std::size_t kMaxProblems = 50;  // a broken mesh can have millions; the first ones tell

// Item 4's message for duplicated boundary nodes (check.h says why a slit is refused).
constexpr const char* kSlitAdvice =
    "(a zero-width crack whose two sides are meshed with duplicated nodes), which evomesh does not support: mesh the crack path "
    "as an interface instead, an internal line with a physical tag whose nodes the two sides share (README, \"A user's mesh: "
    "regions, interfaces, sizes\")";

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

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

// Item 6: the area as the operators compute it (the double cross product of two edge vectors, from
// each corner in turn), and the normalised area 2A / l_max^2 against `floor`.
void check_face_measure(const TriMesh& m, FaceHandle f, const VertexHandle (&v)[3], double floor, Reporter& out) {
  auto cross_from = [&](int k) {
    const auto& p = m.point(v[k]);
    const auto& q = m.point(v[(k + 1) % 3]);
    const auto& r = m.point(v[(k + 2) % 3]);
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  };
  double longest = 0.0;
  for (int k = 0; k < 3; ++k) {
    const auto& p = m.point(v[k]);
    const auto& q = m.point(v[(k + 1) % 3]);
    longest = std::max(longest, (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]));
  }
  double twice_area = cross_from(0);
  int corner = 0;
  // The products from the other corners differ from this one by their rounding, less than 2e-15
  // l_max^2; past 1e-12 l_max^2 they are all positive.
  if (!(twice_area > 1e-12 * longest))
    for (int k = 1; k < 3; ++k) {
      const double cross = cross_from(k);
      if (!(cross >= twice_area)) { twice_area = cross; corner = k; }
    }
  if (!(twice_area > 0.0)) {
    out.add(fname(m, f) + ": its area is positive (exactly) but " + number(0.5 * twice_area) + " in double precision (from vertex " +
            vname(m, v[corner]) + "): too flat for the operators' arithmetic");
    return;
  }
  if (twice_area < floor * longest)
    out.add(fname(m, f) + ": is degenerate: 2A / l_max^2 = " + number(twice_area / longest) + ", below the floor " + number(floor));
}

// floor < 0: no item 6; 0: the double-precision area only (check_local); > 0: and the floor.
void check_face(const TriMesh& m, FaceHandle f, double floor, Reporter& out) {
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
  if (o != Orientation::Positive) {
    out.add(fname(m, f) + (o == Orientation::Zero ? ": has zero area" : ": is inverted (clockwise)"));
    return;
  }
  if (floor >= 0.0) check_face_measure(m, f, v, floor, out);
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

// Items 7 and 8 (check.h): the boundary loops are disjoint simple polygons, and every one of them
// has the mesh covering its inner side once.
void check_boundary_embedding(const TriMesh& m, Reporter& out) {
  // The loops, oriented with the mesh on their left: the segment of boundary halfedge h (whose face
  // is on the other side) runs from to(h) to from(h). Vertices are numbered locally.
  std::vector<int> local(m.n_vertices(), -1);
  std::vector<VertexHandle> vertex;  // local -> handle
  std::vector<Point3> x;
  std::vector<std::array<int, 2>> segments;
  std::vector<int> segment_loop, loop_start;
  std::vector<char> seen(m.n_halfedges(), 0);
  auto number_of = [&](VertexHandle v) {
    int& l = local[static_cast<std::size_t>(v.idx())];
    if (l < 0) {
      l = static_cast<int>(vertex.size());
      vertex.push_back(v);
      const auto& p = m.point(v);
      x.push_back({p[0], p[1], 0.0});
    }
    return l;
  };
  for (HalfedgeHandle h0 : m.halfedges()) {
    if (!m.is_boundary(h0) || seen[static_cast<std::size_t>(h0.idx())]) continue;
    const int loop = static_cast<int>(loop_start.size());
    loop_start.push_back(static_cast<int>(segments.size()));
    HalfedgeHandle h = h0;
    do {
      seen[static_cast<std::size_t>(h.idx())] = 1;
      segments.push_back({number_of(m.to_vertex_handle(h)), number_of(m.from_vertex_handle(h))});
      segment_loop.push_back(loop);
      h = m.next_halfedge_handle(h);
    } while (h != h0);
  }
  loop_start.push_back(static_cast<int>(segments.size()));
  auto edge_name = [&](int s) {
    return vname(m, vertex[static_cast<std::size_t>(segments[static_cast<std::size_t>(s)][0])]) + "-" +
           vname(m, vertex[static_cast<std::size_t>(segments[static_cast<std::size_t>(s)][1])]);
  };

  // Item 7: no two boundary edges meet but at the vertex they share.
  const std::vector<FacetPair> pairs = improper_segment_pairs(x, segments, kMaxProblems);
  for (const FacetPair& p : pairs) {
    const std::string edges = "boundary edges " + edge_name(p.first) + " and " + edge_name(p.second);
    switch (p.contact) {
      case FacetContact::Crossing: out.add(edges + " cross: the mesh overlaps itself"); break;
      case FacetContact::Touching: out.add(edges + " touch (a vertex of one lies on the other): the boundary is not a set of disjoint simple loops"); break;
      default: out.add(edges + " overlap (collinear): the mesh overlaps itself"); break;
    }
  }
  if (!pairs.empty()) return;

  // Item 8: at the lexicographically largest vertex v of each loop, the mesh beside the loop is
  // covered (winding of the other loops at v) + (the loop's own share: 1 on the inner side of a
  // counter-clockwise loop, the outer boundary of a component; 0 beside a clockwise one, a hole)
  // times. At that vertex the loop turns the way it winds: its neighbours along the loop are
  // lexicographically smaller, so they cannot be collinear with it on both sides (item 7 refused
  // folded edges), and orient2d(prev, v, next) is the loop's orientation.
  const int n_loops = static_cast<int>(loop_start.size()) - 1;
  std::vector<WindingQuery> queries(static_cast<std::size_t>(n_loops));
  std::vector<int> own(static_cast<std::size_t>(n_loops));
  for (int l = 0; l < n_loops; ++l) {
    const int first = loop_start[static_cast<std::size_t>(l)], end = loop_start[static_cast<std::size_t>(l) + 1];
    int best = first;
    for (int s = first + 1; s < end; ++s)
      if (x[static_cast<std::size_t>(segments[static_cast<std::size_t>(s)][0])] > x[static_cast<std::size_t>(segments[static_cast<std::size_t>(best)][0])]) best = s;
    const int previous = best + 1 == end ? first : best + 1;  // the segment ending at the vertex (loops are stored backwards)
    const int v = segments[static_cast<std::size_t>(best)][0];
    const Point3& a = x[static_cast<std::size_t>(segments[static_cast<std::size_t>(previous)][0])];
    const Point3& c = x[static_cast<std::size_t>(segments[static_cast<std::size_t>(best)][1])];
    own[static_cast<std::size_t>(l)] = orient2d(a.data(), x[static_cast<std::size_t>(v)].data(), c.data()) == Orientation::Positive ? 1 : 0;
    queries[static_cast<std::size_t>(l)] = {v, l};
  }
  const std::vector<Winding> winding = winding_numbers_2(x, segments, segment_loop, queries);
  for (int l = 0; l < n_loops; ++l) {
    const Winding& w = winding[static_cast<std::size_t>(l)];
    const std::string loop = "the boundary loop through " + vname(m, vertex[static_cast<std::size_t>(queries[static_cast<std::size_t>(l)].point)]) + " (" +
                             std::to_string(loop_start[static_cast<std::size_t>(l) + 1] - loop_start[static_cast<std::size_t>(l)]) + " edges)";
    if (w.on_facet >= 0) { out.add(loop + " touches boundary edge " + edge_name(w.on_facet)); continue; }
    const int cover = w.value + own[static_cast<std::size_t>(l)];
    if (cover == 1) continue;
    // Name a loop that winds around it (the failure path: a plain scan is enough).
    std::string around;
    const Point3& q = x[static_cast<std::size_t>(queries[static_cast<std::size_t>(l)].point)];
    for (int k = 0; k < n_loops && around.empty(); ++k) {
      if (k == l) continue;
      int count = 0;
      bool on = false;
      for (int s = loop_start[static_cast<std::size_t>(k)]; s < loop_start[static_cast<std::size_t>(k) + 1]; ++s)
        count += ray_crossing_2(x[static_cast<std::size_t>(segments[static_cast<std::size_t>(s)][0])], x[static_cast<std::size_t>(segments[static_cast<std::size_t>(s)][1])], q, on);
      if (count != 0) around = " inside the boundary loop through " + vname(m, vertex[static_cast<std::size_t>(segments[static_cast<std::size_t>(loop_start[static_cast<std::size_t>(k)])][0])]);
    }
    out.add(loop + " lies" + (around.empty() ? std::string(" inside another part of the mesh") : around) + ": the mesh beside it is covered " +
            std::to_string(cover) + " times, not once (overlapping components, or a part nested in another)");
  }
}

}  // namespace

CheckReport check_mesh(const TriMesh& m, const CheckOptions& options) {
  CheckReport report;
  Reporter out(report);
  for (FaceHandle f : m.faces()) check_face(m, f, options.min_normalized_area, out);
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
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (m.point(order[i]) != m.point(order[i - 1])) continue;
    const std::string both = "vertices " + vname(m, order[i - 1]) + " and " + vname(m, order[i]) + " have the same coordinates";
    if (m.is_boundary(order[i]) && m.is_boundary(order[i - 1]))
      out.add(both + " (" + number(m.point(order[i])[0]) + ", " + number(m.point(order[i])[1]) + ") and both lie on the boundary: a slit " + kSlitAdvice);
    else
      out.add(both);
  }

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
  if (report.ok()) check_boundary_embedding(m, out);
  return report;
}

CheckReport check_local(const TriMesh& m, const std::vector<FaceHandle>& faces) {
  CheckReport report;
  Reporter out(report);
  for (FaceHandle f : faces) {
    if (!f.is_valid() || static_cast<std::size_t>(f.idx()) >= m.n_faces()) { out.add("invalid face handle"); continue; }
    if (m.status(f).deleted()) continue;
    check_face(m, f, 0.0, out);
    if (!report.ok()) continue;
    for (HalfedgeHandle h : m.fh_range(f)) check_edge(m, m.edge_handle(h), out);
    for (VertexHandle v : m.fv_range(f)) check_vertex(m, v, out);
  }
  return report;
}

}  // namespace evomesh::core2d
