#include "core2d/tri_mesh.h"

#include "common/error.h"
#include "common/predicates.h"
#include "io/field_checks.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace evomesh::core2d {

namespace {

std::string at_line(const std::vector<std::int64_t>& lines, std::size_t i, std::int64_t* line) {
  *line = i < lines.size() ? lines[i] : 0;
  return std::string();
}

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

std::string node_name(const MeshData& data, std::int32_t i) {
  const std::size_t k = static_cast<std::size_t>(i);
  const std::int64_t id = k < data.point_file_ids.size() ? data.point_file_ids[k] : static_cast<std::int64_t>(i) + 1;
  return std::to_string(id);
}

}  // namespace

TriMesh::TriMesh() {
  add_property(tag_, "evomesh:tag");
  add_property(curve_, "evomesh:curve");
  add_property(corner_, "evomesh:corner");
  add_property(frozen_, "evomesh:frozen");
  add_property(vertex_curve_, "evomesh:vertex_curve");
  add_property(rho_, "evomesh:rho");
  add_property(id_, "evomesh:id");
  add_property(region_, "evomesh:region");
  add_property(element_id_, "evomesh:element_id");
}

VertexHandle TriMesh::new_vertex(const Vec3& p) {
  const VertexHandle v = add_vertex(p);
  property(id_, v) = next_id_++;
  property(corner_, v) = 0;
  property(frozen_, v) = 0;
  property(vertex_curve_, v) = -1;
  property(rho_, v) = 0.0;
  for (const Field& f : fields_) property(f.handle, v) = Vec3(0, 0, 0);
  return v;
}

int TriMesh::add_field(const FieldInfo& info) {
  EVOMESH_ASSERT_MSG(find_field(info.name) < 0, "field '" + info.name + "' exists already");
  EVOMESH_ASSERT(info.components >= 1 && info.components <= 3);
  Field f;
  f.info = info;
  add_property(f.handle, "evomesh:field:" + info.name);
  for (VertexHandle v : vertices()) property(f.handle, v) = Vec3(0, 0, 0);
  fields_.push_back(f);
  return n_fields() - 1;
}

int TriMesh::add_element_field(const ElementFieldInfo& info) {
  EVOMESH_ASSERT_MSG(find_element_field(info.name) < 0, "element field '" + info.name + "' exists already");
  EVOMESH_ASSERT(info.components >= 1 && info.components <= 3);
  ElementField f;
  f.info = info;
  add_property(f.handle, "evomesh:element_field:" + info.name);
  for (FaceHandle face : all_faces()) property(f.handle, face) = Vec3(0, 0, 0);
  element_fields_.push_back(f);
  return n_element_fields() - 1;
}

int TriMesh::find_element_field(const std::string& name) const {
  for (std::size_t i = 0; i < element_fields_.size(); ++i)
    if (element_fields_[i].info.name == name) return static_cast<int>(i);
  return -1;
}

void TriMesh::remove_element_field(int i) {
  EVOMESH_ASSERT(i >= 0 && i < n_element_fields());
  remove_property(element_fields_[at(i)].handle);
  element_fields_.erase(element_fields_.begin() + i);
}

void TriMesh::elements_near(int e, std::vector<int>& out, bool wide) const {
  (void)wide;
  out.clear();
  out.push_back(e);
  for (VertexHandle v : fv_range(FaceHandle(e)))
    for (FaceHandle f : vf_range(v))
      if (std::find(out.begin(), out.end(), f.idx()) == out.end()) out.push_back(f.idx());  // a dozen at most
}

int TriMesh::find_field(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].info.name == name) return static_cast<int>(i);
  return -1;
}

void TriMesh::remove_field(int i) {
  EVOMESH_ASSERT(i >= 0 && i < n_fields());
  remove_property(fields_[static_cast<std::size_t>(i)].handle);
  fields_.erase(fields_.begin() + i);
}

std::size_t TriMesh::n_live_vertices() const {
  std::size_t n = 0;
  for (VertexHandle v : vertices()) { (void)v; ++n; }
  return n;
}

std::array<int, 3> TriMesh::element_vertices(int f) const {
  std::array<int, 3> v{};
  int k = 0;
  for (VertexHandle w : fv_range(FaceHandle(f))) v[static_cast<std::size_t>(k++)] = w.idx();
  return v;
}

double TriMesh::element_measure(int f) const {
  const HalfedgeHandle h = halfedge_handle(FaceHandle(f));
  const Vec3& a = point(from_vertex_handle(h));
  const Vec3& b = point(to_vertex_handle(h));
  const Vec3& c = point(to_vertex_handle(next_halfedge_handle(h)));
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

std::size_t TriMesh::n_live_faces() const {
  std::size_t n = 0;
  for (FaceHandle f : faces()) { (void)f; ++n; }
  return n;
}

std::size_t TriMesh::n_boundary_edges() const {
  std::size_t n = 0;
  for (EdgeHandle e : edges())
    if (is_boundary(e)) ++n;
  return n;
}

std::size_t TriMesh::n_interface_edges() const {
  std::size_t n = 0;
  for (EdgeHandle e : edges())
    if (is_interface(e)) ++n;
  return n;
}

bool TriMesh::is_constrained(VertexHandle v) const {
  for (HalfedgeHandle h : voh_range(v))
    if (is_constrained(edge_handle(h))) return true;
  return false;
}

int TriMesh::n_constrained_edges(VertexHandle v) const {
  int n = 0;
  for (HalfedgeHandle h : voh_range(v))
    if (is_constrained(edge_handle(h))) ++n;
  return n;
}

Vec3 TriMesh::curve_normal(VertexHandle v, const Vec3& side) const {
  // The tangent at v of the circle through v and its two neighbours a, b along the curve:
  // t = |v - a|^2 (b - v) + |b - v|^2 (v - a) (each edge's direction weighted by the other's length;
  // exact on a circle whatever the spacing, where the mean of the two edge normals is exact only
  // for equal edges), turned a quarter and towards `side`.
  VertexHandle ends[2];
  int n = 0;
  for (HalfedgeHandle h : voh_range(v)) {
    if (!is_constrained(edge_handle(h))) continue;
    if (n < 2) ends[n] = to_vertex_handle(h);
    ++n;
  }
  if (n != 2) return Vec3(0, 0, 0);
  const Vec3 va = point(v) - point(ends[0]), bv = point(ends[1]) - point(v);
  const Vec3 t = va.sqrnorm() * bv + bv.sqrnorm() * va;
  Vec3 normal(-t[1], t[0], 0.0);
  const double len = normal.norm();
  if (!(len > 0)) return Vec3(0, 0, 0);
  if ((normal | side) < 0) normal = -normal;
  return normal / len;
}

std::vector<int> TriMesh::compact() {
  // Stable ids survive garbage collection: map old index -> id before, id -> new index after.
  std::vector<std::int64_t> old_ids(n_vertices(), -1);
  for (std::size_t i = 0; i < n_vertices(); ++i) {
    const VertexHandle v(static_cast<int>(i));
    if (!status(v).deleted()) old_ids[i] = id(v);
  }
  garbage_collection();
  std::unordered_map<std::int64_t, int> id2new;
  id2new.reserve(n_vertices());
  for (VertexHandle v : vertices()) id2new.emplace(id(v), v.idx());
  std::vector<int> old2new(old_ids.size(), -1);
  for (std::size_t i = 0; i < old_ids.size(); ++i)
    if (old_ids[i] >= 0) old2new[i] = id2new.at(old_ids[i]);
  return old2new;
}

void TriMesh::detect_corners_and_curves(double corner_angle_deg) {
  curves_.clear();
  for (VertexHandle v : vertices()) {
    set_corner(v, false);
    set_vertex_curve(v, -1);
  }
  for (EdgeHandle e : edges()) set_curve(e, -1);
  const double cos_limit = std::cos(corner_angle_deg * M_PI / 180.0);
  // Corners: two tags meet, or the direction turns by more than the angle.
  for (VertexHandle v : vertices()) {
    if (!is_boundary(v)) continue;
    HalfedgeHandle out;
    for (HalfedgeHandle h : voh_range(v))
      if (is_boundary(h)) { out = h; break; }
    const HalfedgeHandle in = prev_halfedge_handle(out);
    const int t_out = tag(edge_handle(out)), t_in = tag(edge_handle(in));
    Vec3 d_out = point(to_vertex_handle(out)) - point(v);
    Vec3 d_in = point(v) - point(from_vertex_handle(in));
    const double denom = d_out.norm() * d_in.norm();
    const double cos_turn = denom > 0 ? (d_out | d_in) / denom : -1.0;
    if (t_out != t_in || cos_turn < cos_limit) set_corner(v, true);
  }
  // Interfaces: a vertex where other than two constrained edges meet (an interface reaching the
  // boundary, a junction, the end of an internal curve) is a corner; so is one where the two
  // interface edges differ in tag or turn by more than the angle.
  bool any_interface = false;
  for (EdgeHandle e : edges())
    if (is_interface(e)) { any_interface = true; break; }
  if (any_interface) {
    for (VertexHandle v : vertices()) {
      const int n = n_constrained_edges(v);
      if (n == 0 || (is_boundary(v) && n == 2)) continue;
      if (n != 2) { set_corner(v, true); continue; }
      HalfedgeHandle ends[2];
      int k = 0;
      for (HalfedgeHandle h : voh_range(v))
        if (is_constrained(edge_handle(h))) ends[k++] = h;
      const Vec3 d_out = point(to_vertex_handle(ends[0])) - point(v);
      const Vec3 d_in = point(v) - point(to_vertex_handle(ends[1]));
      const double denom = d_out.norm() * d_in.norm();
      const double cos_turn = denom > 0 ? (d_out | d_in) / denom : -1.0;
      if (tag(edge_handle(ends[0])) != tag(edge_handle(ends[1])) || cos_turn < cos_limit) set_corner(v, true);
    }
  }
  // Curves: walk each boundary loop; a chain starts after a corner.
  std::vector<char> seen(n_halfedges(), 0);
  for (HalfedgeHandle h0 : halfedges()) {
    if (!is_boundary(h0) || seen[static_cast<std::size_t>(h0.idx())]) continue;
    // Find a start: a halfedge leaving a corner, if the loop has one.
    HalfedgeHandle start = h0;
    for (HalfedgeHandle h = h0;;) {
      if (is_corner(from_vertex_handle(h))) { start = h; break; }
      h = next_halfedge_handle(h);
      if (h == h0) break;
    }
    int current = -1;
    HalfedgeHandle h = start;
    do {
      seen[static_cast<std::size_t>(h.idx())] = 1;
      if (current < 0 || is_corner(from_vertex_handle(h))) {
        curves_.push_back(BoundaryCurve::polyline(tag(edge_handle(h))));
        current = static_cast<int>(curves_.size()) - 1;
      }
      set_curve(edge_handle(h), current);
      const VertexHandle to = to_vertex_handle(h);
      if (!is_corner(to)) set_vertex_curve(to, current);
      h = next_halfedge_handle(h);
    } while (h != start);
  }
  if (!any_interface) return;
  // Interface curves: each chain of interface edges between corners (or a closed loop), walked from
  // its first edge after a corner. Through a non-corner vertex a chain goes on by its other
  // constrained edge (it has exactly two).
  const auto next_along = [&](HalfedgeHandle h) {  // the chain's halfedge leaving to_vertex(h)
    const VertexHandle v = to_vertex_handle(h);
    for (HalfedgeHandle g : voh_range(v))
      if (edge_handle(g) != edge_handle(h) && is_interface(edge_handle(g))) return g;
    return HalfedgeHandle();
  };
  for (EdgeHandle e0 : edges()) {
    if (!is_interface(e0) || curve(e0) >= 0) continue;
    // Back to the chain's start: the first halfedge leaving a corner, or e0 itself on a loop.
    HalfedgeHandle start = halfedge_handle(e0, 0);
    for (HalfedgeHandle h = start;;) {
      if (is_corner(from_vertex_handle(h))) { start = h; break; }
      const HalfedgeHandle back = next_along(opposite_halfedge_handle(h));
      if (!back.is_valid()) { start = h; break; }
      h = opposite_halfedge_handle(back);
      if (edge_handle(h) == e0) break;
    }
    curves_.push_back(BoundaryCurve::polyline(tag(edge_handle(start))));
    const int current = static_cast<int>(curves_.size()) - 1;
    HalfedgeHandle h = start;
    do {
      set_curve(edge_handle(h), current);
      const VertexHandle to = to_vertex_handle(h);
      if (is_corner(to)) break;
      set_vertex_curve(to, current);
      h = next_along(h);
    } while (h.is_valid() && edge_handle(h) != edge_handle(start));
  }
}

TriMesh TriMesh::from_data(const MeshData& data, std::vector<std::string>& warnings, const BuildOptions& options) {
  const std::string& file = data.source;
  if (data.dim != 2)
    throw InputError(file, 0, "not a triangle mesh (dimension " + std::to_string(data.dim) + ")");
  const std::size_t n_points = data.n_points();
  const std::size_t n_tri = data.n_elements();
  if (n_tri == 0) throw InputError(file, 0, "the mesh has no triangles");
  std::int64_t line = 0;

  // Points: finite, in the predicates' range, in the plane z = 0, distinct.
  for (std::size_t i = 0; i < n_points; ++i) {
    const auto& p = data.points[i];
    for (int k = 0; k < 3; ++k) {
      if (!coordinate_in_range(p[static_cast<std::size_t>(k)])) {
        at_line(data.point_lines, i, &line);
        throw InputError(file, line, "node " + node_name(data, static_cast<std::int32_t>(i)) +
                                         ": coordinate outside the supported range (finite, 0 or 1e-40..1e40 in magnitude)");
      }
    }
    if (p[2] != 0.0) {
      at_line(data.point_lines, i, &line);
      throw InputError(file, line, "node " + node_name(data, static_cast<std::int32_t>(i)) +
                                       " has z = " + std::to_string(p[2]) + ": a triangle mesh must lie in the plane z = 0");
    }
  }
  {
    std::vector<std::int32_t> order(n_points);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
      return data.points[static_cast<std::size_t>(a)] < data.points[static_cast<std::size_t>(b)];
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (data.points[static_cast<std::size_t>(order[i])] == data.points[static_cast<std::size_t>(order[i - 1])]) {
        const std::int32_t a = std::min(order[i], order[i - 1]), b = std::max(order[i], order[i - 1]);
        at_line(data.point_lines, static_cast<std::size_t>(b), &line);
        throw InputError(file, line, "nodes " + node_name(data, a) + " and " + node_name(data, b) +
                                         " are duplicates (same coordinates): a slit (a crack whose two sides have their own nodes) or parts "
                                         "not merged are not supported; merge the nodes (gmsh: Coherence Mesh), or give a crack as an internal "
                                         "curve (a tagged line element inside the domain)");
      }
    }
  }

  // Triangles: valid indices, no repeated node, orientation by the exact predicate.
  std::vector<std::array<std::int32_t, 3>> tris(n_tri);
  std::size_t n_negative = 0;
  for (std::size_t t = 0; t < n_tri; ++t) {
    auto& tri = tris[t];
    for (int k = 0; k < 3; ++k) tri[static_cast<std::size_t>(k)] = data.elements[3 * t + static_cast<std::size_t>(k)];
    at_line(data.element_lines, t, &line);
    for (std::int32_t v : tri)
      if (v < 0 || static_cast<std::size_t>(v) >= n_points)
        throw InputError(file, line, "triangle " + std::to_string(t + 1) + " names a node that does not exist");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError(file, line, "triangle " + std::to_string(t + 1) + " repeats a node");
    const Orientation o = orient2d(data.points[static_cast<std::size_t>(tri[0])].data(),
                                   data.points[static_cast<std::size_t>(tri[1])].data(),
                                   data.points[static_cast<std::size_t>(tri[2])].data());
    if (o == Orientation::Zero)
      throw InputError(file, line, "triangle " + std::to_string(t + 1) + " (nodes " + node_name(data, tri[0]) + " " +
                                       node_name(data, tri[1]) + " " + node_name(data, tri[2]) + ") has zero area");
    if (o == Orientation::Negative) ++n_negative;
  }
  const bool reverse = n_negative == n_tri && options.reorient;
  if (n_negative > 0 && !reverse) {
    std::size_t t = 0;
    for (; t < n_tri; ++t) {
      const auto& tri = tris[t];
      if (orient2d(data.points[static_cast<std::size_t>(tri[0])].data(), data.points[static_cast<std::size_t>(tri[1])].data(),
                   data.points[static_cast<std::size_t>(tri[2])].data()) == Orientation::Negative)
        break;
    }
    at_line(data.element_lines, t, &line);
    std::string hint;
    InputError::Reason reason = InputError::Reason::Other;
    if (n_negative == n_tri) {
      hint = ", and so is every triangle: the mesh is consistently reversed";
      reason = InputError::Reason::ConsistentlyReversed;
    } else if (options.reorient) {
      hint = " (" + std::to_string(n_negative) + " of " + std::to_string(n_tri) + " triangles are clockwise: the mesh is not consistently reversed, so reorienting cannot fix it)";
    }
    throw InputError(file, line, "triangle " + std::to_string(t + 1) + " (nodes " + node_name(data, tris[t][0]) + " " +
                                     node_name(data, tris[t][1]) + " " + node_name(data, tris[t][2]) + ") is clockwise" + hint, reason);
  }
  if (reverse) {
    for (auto& tri : tris) std::swap(tri[1], tri[2]);
    warnings.push_back(file + ": every triangle was clockwise; reversed as requested");
  }

  // Edges: at most two triangles, used once in each direction (two positive triangles sharing a
  // directed edge overlap); boundary edges found by their single use.
  struct EdgeUse { std::int32_t first_triangle = -1; int count = 0; bool forward = false; };
  std::unordered_map<std::uint64_t, EdgeUse> edge_use;
  edge_use.reserve(3 * n_tri);
  for (std::size_t t = 0; t < n_tri; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = tris[t][static_cast<std::size_t>(k)], b = tris[t][static_cast<std::size_t>((k + 1) % 3)];
      EdgeUse& use = edge_use[edge_key(a, b)];
      const bool forward = a < b;
      at_line(data.element_lines, t, &line);
      if (use.count == 2)
        throw InputError(file, line, "edge " + node_name(data, a) + "-" + node_name(data, b) + " is shared by more than two triangles (non-manifold), the third is triangle " + std::to_string(t + 1));
      if (use.count == 1 && use.forward == forward)
        throw InputError(file, line, "triangles " + std::to_string(use.first_triangle + 1) + " and " + std::to_string(t + 1) +
                                         " overlap (they use edge " + node_name(data, a) + "-" + node_name(data, b) + " in the same direction)");
      if (use.count == 0) { use.first_triangle = static_cast<std::int32_t>(t); use.forward = forward; }
      ++use.count;
    }
  }
  // Non-manifold vertices: more than one boundary edge leaving a vertex (two fans touching at a point).
  {
    std::vector<int> boundary_out(n_points, 0);
    for (std::size_t t = 0; t < n_tri; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::int32_t a = tris[t][static_cast<std::size_t>(k)], b = tris[t][static_cast<std::size_t>((k + 1) % 3)];
        if (edge_use[edge_key(a, b)].count == 1 && ++boundary_out[static_cast<std::size_t>(a)] > 1) {
          at_line(data.element_lines, t, &line);
          throw InputError(file, line, "node " + node_name(data, a) + " is non-manifold (two separate fans of triangles meet there)");
        }
      }
  }

  // Unused nodes are refused here (readers drop them with a warning before this point).
  std::vector<char> used(n_points, 0);
  for (const auto& tri : tris)
    for (std::int32_t v : tri) used[static_cast<std::size_t>(v)] = 1;
  for (std::size_t i = 0; i < n_points; ++i)
    if (!used[i]) {
      at_line(data.point_lines, i, &line);
      throw InputError(file, line, "node " + node_name(data, static_cast<std::int32_t>(i)) + " belongs to no triangle");
    }

  TriMesh mesh;
  mesh.reserve(n_points, n_points + n_tri + 1, n_tri);
  std::vector<VertexHandle> vh(n_points);
  for (std::size_t i = 0; i < n_points; ++i) {
    const auto& p = data.points[i];
    vh[i] = mesh.new_vertex(Vec3(p[0], p[1], 0.0));
  }
  for (std::size_t t = 0; t < n_tri; ++t) {
    const auto& tri = tris[t];
    const FaceHandle f = mesh.add_face(vh[static_cast<std::size_t>(tri[0])], vh[static_cast<std::size_t>(tri[1])], vh[static_cast<std::size_t>(tri[2])]);
    if (!f.is_valid()) {
      at_line(data.element_lines, t, &line);
      throw InputError(file, line, "triangle " + std::to_string(t + 1) + " cannot be added: the triangulation is not manifold there");
    }
    mesh.set_region(f, t < data.element_tags.size() ? data.element_tags[t] : 0);
    mesh.assign_element_id(f.idx());
  }
  for (EdgeHandle e : mesh.edges()) {
    mesh.set_tag(e, 0);
    mesh.set_curve(e, -1);
  }

  // Boundary facets: each must be a boundary edge; its tag goes to the edge.
  const std::size_t n_facets = data.n_facets();
  std::size_t n_interior_lines = 0;
  std::vector<char> tagged(mesh.n_edges(), 0);
  for (std::size_t k = 0; k < n_facets; ++k) {
    const std::int32_t a = data.facets[2 * k], b = data.facets[2 * k + 1];
    at_line(data.facet_lines, k, &line);
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n_points || static_cast<std::size_t>(b) >= n_points || a == b)
      throw InputError(file, line, "boundary edge " + std::to_string(k + 1) + " names an invalid node");
    const HalfedgeHandle h = mesh.find_halfedge(vh[static_cast<std::size_t>(a)], vh[static_cast<std::size_t>(b)]);
    if (!h.is_valid())
      throw InputError(file, line, "boundary edge " + std::to_string(k + 1) + " (nodes " + node_name(data, a) + " " + node_name(data, b) + ") is not an edge of any triangle");
    const EdgeHandle e = mesh.edge_handle(h);
    const int t = k < data.facet_tags.size() ? data.facet_tags[k] : 0;
    // A line element inside is an internal curve (a constraint) when it has a tag; an untagged one
    // adds nothing (an edge between two regions is an interface whether a line names it or not).
    if (!mesh.is_boundary(e)) {
      if (t == 0) ++n_interior_lines;
      else mesh.set_tag(e, t);
      continue;
    }
    mesh.set_tag(e, t);
    tagged[static_cast<std::size_t>(e.idx())] = 1;
  }
  if (n_interior_lines > 0)
    warnings.push_back(file + ": " + std::to_string(n_interior_lines) + " untagged line elements lie inside the domain: ignored");
  std::size_t n_untagged = 0;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_boundary(e) && !tagged[static_cast<std::size_t>(e.idx())]) ++n_untagged;
  if (n_untagged > 0)  // (boundary elements with tag 0 are the reader's to report)
    warnings.push_back(file + ": " + std::to_string(n_untagged) + " boundary edges have no boundary element: tag 0");

  mesh.tag_names_ = data.tag_names;
  for (const PointField& pf : data.point_fields) {
    if (pf.values.size() != n_points * static_cast<std::size_t>(pf.components))
      throw InputError(file, 0, "point field '" + pf.name + "' has " + std::to_string(pf.values.size()) + " values for " + std::to_string(n_points) + " nodes");
    if (pf.components < 1 || pf.components > 3)
      throw InputError(file, 0, "point field '" + pf.name + "' has " + std::to_string(pf.components) + " components (1 to 3 supported)");
    for (double x : pf.values)
      if (!std::isfinite(x)) throw InputError(file, 0, "point field '" + pf.name + "' has a value that is not finite");
    if (pf.name == "rho" && pf.components == 1) {
      for (std::size_t i = 0; i < n_points; ++i) {
        if (!(pf.values[i] > 0)) throw InputError(file, 0, "point field 'rho' must be positive (node " + node_name(data, static_cast<std::int32_t>(i)) + ")");
        mesh.set_rho(vh[i], pf.values[i]);
      }
      mesh.has_rho_ = true;
      continue;
    }
    if (mesh.find_field(pf.name) >= 0) throw InputError(file, 0, "point field '" + pf.name + "' appears twice");
    const int fi = mesh.add_field(FieldInfo{pf.name, pf.components, transfer_rule_or_default(pf.rule)});
    for (std::size_t i = 0; i < n_points; ++i) {
      Vec3 value(0, 0, 0);
      for (int c = 0; c < pf.components; ++c) value[c] = pf.values[i * static_cast<std::size_t>(pf.components) + static_cast<std::size_t>(c)];
      mesh.field(vh[i], fi) = value;
    }
  }
  for (const CellField& cf : data.cell_fields) {
    check_element_field(cf, n_tri, file);
    if (mesh.find_element_field(cf.name) >= 0) throw InputError(file, 0, "element field '" + cf.name + "' appears twice");
    const int fi = mesh.add_element_field(ElementFieldInfo{cf.name, cf.components, element_rule_or_default(cf.rule)});
    int e = 0;
    for (FaceHandle f : mesh.faces()) {  // the faces in file order (none deleted yet)
      for (int c = 0; c < cf.components; ++c) mesh.element_field(f.idx(), fi, c) = cf.values[at(e) * at(cf.components) + at(c)];
      ++e;
    }
  }
  mesh.detect_corners_and_curves(options.corner_angle_deg);
  return mesh;
}

MeshData TriMesh::to_data() const {
  MeshData data;
  data.dim = 2;
  std::vector<std::int32_t> index(n_vertices(), -1);
  for (VertexHandle v : vertices()) {
    index[static_cast<std::size_t>(v.idx())] = static_cast<std::int32_t>(data.points.size());
    const Vec3& p = point(v);
    data.points.push_back({p[0], p[1], 0.0});
  }
  for (FaceHandle f : faces()) {
    for (VertexHandle v : fv_range(f)) data.elements.push_back(index[static_cast<std::size_t>(v.idx())]);
    data.element_tags.push_back(region(f));
  }
  for (HalfedgeHandle h : halfedges()) {
    // One facet per boundary edge, oriented along its triangle (counter-clockwise around the domain).
    if (!is_boundary(h)) continue;
    const HalfedgeHandle inner = opposite_halfedge_handle(h);
    data.facets.push_back(index[static_cast<std::size_t>(from_vertex_handle(inner).idx())]);
    data.facets.push_back(index[static_cast<std::size_t>(to_vertex_handle(inner).idx())]);
    data.facet_tags.push_back(tag(edge_handle(h)));
  }
  for (EdgeHandle e : edges()) {
    // One facet per tagged interface edge (an internal curve); an untagged interface is implied by
    // the regions on its two sides.
    if (is_boundary(e) || tag(e) == 0) continue;
    const HalfedgeHandle h = halfedge_handle(e, 0);
    data.facets.push_back(index[static_cast<std::size_t>(from_vertex_handle(h).idx())]);
    data.facets.push_back(index[static_cast<std::size_t>(to_vertex_handle(h).idx())]);
    data.facet_tags.push_back(tag(e));
  }
  data.tag_names = tag_names_;
  if (has_rho_) {
    PointField rho_field{"rho", 1, {}};
    for (VertexHandle v : vertices()) rho_field.values.push_back(rho(v));
    data.point_fields.push_back(std::move(rho_field));
  }
  for (const Field& f : fields_) {
    if (f.info.internal) continue;  // the library's own (common/field_set.h)
    PointField pf{f.info.name, f.info.components, {}, static_cast<int>(f.info.rule)};
    pf.values.reserve(data.points.size() * static_cast<std::size_t>(f.info.components));
    for (VertexHandle v : vertices())
      for (int c = 0; c < f.info.components; ++c) pf.values.push_back(property(f.handle, v)[c]);
    data.point_fields.push_back(std::move(pf));
  }
  for (const ElementField& f : element_fields_) {
    CellField cf{f.info.name, f.info.components, {}, static_cast<int>(f.info.rule)};
    cf.values.reserve(data.n_elements() * at(f.info.components));
    for (FaceHandle face : faces())
      for (int c = 0; c < f.info.components; ++c) cf.values.push_back(property(f.handle, face)[c]);
    data.cell_fields.push_back(std::move(cf));
  }
  return data;
}

}  // namespace evomesh::core2d
