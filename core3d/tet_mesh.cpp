#include "core3d/tet_mesh.h"

#include "core3d/check.h"

#include "common/element_quality.h"
#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "io/field_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace evomesh::core3d {

namespace {

struct FaceKey {
  std::array<int, 3> v;
  bool operator==(const FaceKey& o) const { return v == o.v; }
};
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::uint64_t h = static_cast<std::uint32_t>(k.v[0]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(k.v[1]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(k.v[2]);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
FaceKey sorted_key(int a, int b, int c) {
  FaceKey k{{a, b, c}};
  std::sort(k.v.begin(), k.v.end());
  return k;
}
// Whether y is the triangle x with the opposite orientation (the same vertices, the other cycle).
bool same_set_reversed(const std::array<int, 3>& x, const std::array<int, 3>& y) {
  const std::array<int, 3> r{y[0], y[2], y[1]};
  for (int s = 0; s < 3; ++s)
    if (x[0] == r[static_cast<std::size_t>(s)] && x[1] == r[static_cast<std::size_t>((s + 1) % 3)] && x[2] == r[static_cast<std::size_t>((s + 2) % 3)])
      return true;
  return false;
}
// Parity of the cyclic order: (a b c) and its sorted form have the same orientation iff even.
bool same_cycle(const std::array<int, 3>& x, const std::array<int, 3>& y) {
  for (int s = 0; s < 3; ++s)
    if (x[0] == y[static_cast<std::size_t>(s)] && x[1] == y[static_cast<std::size_t>((s + 1) % 3)] &&
        x[2] == y[static_cast<std::size_t>((s + 2) % 3)])
      return true;
  return false;
}
std::int64_t line_of(const std::vector<std::int64_t>& lines, std::size_t i) { return i < lines.size() ? lines[i] : 0; }
std::string node_name(const MeshData& data, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  return std::to_string(k < data.point_file_ids.size() ? data.point_file_ids[k] : static_cast<std::int64_t>(i) + 1);
}

}  // namespace

int TetMesh::add_field(const FieldInfo& info) {
  EVOMESH_ASSERT_MSG(find_field(info.name) < 0, "field '" + info.name + "' exists already");
  fields_.push_back(info);
  field_values_.emplace_back(3 * points_.size(), 0.0);
  return n_fields() - 1;
}

int TetMesh::find_field(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::array<Point3, 4> TetMesh::tet_points(int t) const {
  const auto& v = tet(t);
  return {point(v[0]), point(v[1]), point(v[2]), point(v[3])};
}

double TetMesh::element_measure(int t) const {
  const auto x = tet_points(t);
  return tetrahedron_signed_volume(x[0], x[1], x[2], x[3]);
}

TetMesh TetMesh::from_data(const MeshData& data, std::vector<std::string>& warnings, const BuildOptions& options) {
  const std::string& file = data.source;
  if (data.dim != 3) throw InputError(file, 0, "not a tetrahedral mesh (dimension " + std::to_string(data.dim) + ")");
  const std::size_t n_points = data.n_points();
  const std::size_t n_tets = data.n_elements();
  if (n_tets == 0) throw InputError(file, 0, "the mesh has no tetrahedra");

  for (std::size_t i = 0; i < n_points; ++i)
    for (double x : data.points[i])
      if (!coordinate_in_range(x))
        throw InputError(file, line_of(data.point_lines, i), "node " + node_name(data, static_cast<int>(i)) +
                                                                 ": coordinate outside the supported range (finite, 0 or 1e-40..1e40 in magnitude)");
  {
    std::vector<int> order(n_points);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return data.points[static_cast<std::size_t>(a)] < data.points[static_cast<std::size_t>(b)]; });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (data.points[static_cast<std::size_t>(order[i])] == data.points[static_cast<std::size_t>(order[i - 1])]) {
        const int a = std::min(order[i], order[i - 1]), b = std::max(order[i], order[i - 1]);
        throw InputError(file, line_of(data.point_lines, static_cast<std::size_t>(b)),
                         "nodes " + node_name(data, a) + " and " + node_name(data, b) +
                             " are duplicates (same coordinates): a slit (a crack whose two sides have their own nodes) or parts not "
                             "merged are not supported; merge the nodes (gmsh: Coherence Mesh), or give a crack surface as an "
                             "interface between two volumes");
      }
  }

  TetMesh mesh;
  mesh.points_ = data.points;
  mesh.vertex_id_.resize(n_points);
  std::iota(mesh.vertex_id_.begin(), mesh.vertex_id_.end(), std::int64_t{0});
  mesh.next_id_ = static_cast<std::int64_t>(n_points);
  mesh.rho_.assign(n_points, 0.0);
  mesh.frozen_.assign(n_points, 0);
  mesh.vertex_deleted_.assign(n_points, 0);
  mesh.tet2vert_.resize(n_tets);
  mesh.tet2tet_.assign(n_tets, {0, 0, 0, 0});
  mesh.tet_region_.resize(n_tets);
  mesh.element_id_.resize(n_tets);
  std::iota(mesh.element_id_.begin(), mesh.element_id_.end(), std::int64_t{0});
  mesh.next_element_id_ = static_cast<std::int64_t>(n_tets);

  std::size_t n_negative = 0;
  std::size_t first_negative = n_tets;
  for (std::size_t t = 0; t < n_tets; ++t) {
    auto& tv = mesh.tet2vert_[t];
    for (int k = 0; k < 4; ++k) tv[static_cast<std::size_t>(k)] = data.elements[4 * t + static_cast<std::size_t>(k)];
    const std::int64_t line = line_of(data.element_lines, t);
    const std::string name = "tetrahedron " + std::to_string(t + 1);
    for (int v : tv)
      if (v < 0 || static_cast<std::size_t>(v) >= n_points) throw InputError(file, line, name + " names a node that does not exist");
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        if (tv[static_cast<std::size_t>(a)] == tv[static_cast<std::size_t>(b)]) throw InputError(file, line, name + " repeats a node");
    const Orientation o = orient3d(mesh.points_[static_cast<std::size_t>(tv[0])].data(), mesh.points_[static_cast<std::size_t>(tv[1])].data(),
                                   mesh.points_[static_cast<std::size_t>(tv[2])].data(), mesh.points_[static_cast<std::size_t>(tv[3])].data());
    if (o == Orientation::Zero) throw InputError(file, line, name + " has zero volume");
    if (o == Orientation::Negative && n_negative++ == 0) first_negative = t;
    mesh.tet_region_[t] = t < data.element_tags.size() ? data.element_tags[t] : 0;
  }
  if (n_negative > 0) {
    if (n_negative == n_tets && options.reorient) {
      for (auto& tv : mesh.tet2vert_) std::swap(tv[2], tv[3]);
      warnings.push_back(file + ": every tetrahedron was negatively oriented; reversed as requested");
    } else {
      const bool consistently = n_negative == n_tets;
      std::string hint = consistently ? ", and so is every tetrahedron: the mesh is consistently reversed"
                         : options.reorient ? " (" + std::to_string(n_negative) + " of " + std::to_string(n_tets) + " are inverted: not consistently reversed, so reorienting cannot fix it)"
                                            : "";
      throw InputError(file, line_of(data.element_lines, first_negative),
                       "tetrahedron " + std::to_string(first_negative + 1) + " is inverted (negative volume)" + hint,
                       consistently ? InputError::Reason::ConsistentlyReversed : InputError::Reason::Other);
    }
  }

  // Faces: neighbours across shared faces; a third use is a non-manifold face; two uses in the same
  // orientation mean the two tetrahedra lie on the same side of it (they overlap).
  struct FaceUse { int tet; int local; };
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> open_faces;
  open_faces.reserve(2 * n_tets + 16);
  std::vector<char> closed(n_tets * 4, 0);
  for (std::size_t t = 0; t < n_tets; ++t) {
    const auto& tv = mesh.tet2vert_[t];
    for (int i = 0; i < 4; ++i) {
      const std::array<int, 3> f{tv[static_cast<std::size_t>(kFaceVertices[i][0])], tv[static_cast<std::size_t>(kFaceVertices[i][1])],
                                 tv[static_cast<std::size_t>(kFaceVertices[i][2])]};
      const FaceKey key = sorted_key(f[0], f[1], f[2]);
      auto it = open_faces.find(key);
      if (it == open_faces.end()) {
        open_faces.emplace(key, FaceUse{static_cast<int>(t), i});
        continue;
      }
      const FaceUse other = it->second;
      const std::int64_t line = line_of(data.element_lines, t);
      if (other.tet < 0)
        throw InputError(file, line, "face " + node_name(data, f[0]) + " " + node_name(data, f[1]) + " " + node_name(data, f[2]) +
                                         " is shared by more than two tetrahedra (non-manifold); the third is tetrahedron " + std::to_string(t + 1));
      const auto& ov = mesh.tet2vert_[static_cast<std::size_t>(other.tet)];
      const std::array<int, 3> g{ov[static_cast<std::size_t>(kFaceVertices[other.local][0])], ov[static_cast<std::size_t>(kFaceVertices[other.local][1])],
                                 ov[static_cast<std::size_t>(kFaceVertices[other.local][2])]};
      if (same_cycle(f, g))
        throw InputError(file, line, "tetrahedra " + std::to_string(other.tet + 1) + " and " + std::to_string(t + 1) +
                                         " overlap (both lie on the same side of their common face)");
      mesh.tet2tet_[t][static_cast<std::size_t>(i)] = other.tet;
      mesh.tet2tet_[static_cast<std::size_t>(other.tet)][static_cast<std::size_t>(other.local)] = static_cast<int>(t);
      closed[4 * t + static_cast<std::size_t>(i)] = 1;
      closed[4 * static_cast<std::size_t>(other.tet) + static_cast<std::size_t>(other.local)] = 1;
      it->second.tet = -1;  // closed: a third use is non-manifold
    }
  }

  // Boundary faces: the faces used once, outward as the tetrahedron sees them; tags from the file.
  // A face between two regions is cut into a twin pair, one face outward for each side.
  std::unordered_map<FaceKey, int, FaceKeyHash> bface_of;  // the (primary) face on each triangle
  auto add_face = [&](std::size_t t, int i) {
    const auto& tv = mesh.tet2vert_[t];
    BoundaryFace bf;
    bf.v = {tv[static_cast<std::size_t>(kFaceVertices[i][0])], tv[static_cast<std::size_t>(kFaceVertices[i][1])], tv[static_cast<std::size_t>(kFaceVertices[i][2])]};
    bf.tet = static_cast<int>(t);
    bf.local = i;
    const int index = static_cast<int>(mesh.boundary_faces_.size());
    mesh.tet2tet_[t][static_cast<std::size_t>(i)] = encode_boundary_face(index);
    bface_of.emplace(sorted_key(bf.v[0], bf.v[1], bf.v[2]), index);
    mesh.boundary_faces_.push_back(bf);
    return index;
  };
  for (std::size_t t = 0; t < n_tets; ++t) {
    for (int i = 0; i < 4; ++i) {
      if (!closed[4 * t + static_cast<std::size_t>(i)]) {
        add_face(t, i);
        continue;
      }
      const int n = mesh.tet2tet_[t][static_cast<std::size_t>(i)];
      if (!is_tet(n) || static_cast<std::size_t>(n) < t || mesh.tet_region_[static_cast<std::size_t>(n)] == mesh.tet_region_[t]) continue;
      int back = 0;
      while (mesh.tet2tet_[static_cast<std::size_t>(n)][static_cast<std::size_t>(back)] != static_cast<int>(t)) ++back;
      const int f = add_face(t, i), g = add_face(static_cast<std::size_t>(n), back);
      mesh.boundary_faces_[static_cast<std::size_t>(f)].twin = g;
      mesh.boundary_faces_[static_cast<std::size_t>(g)].twin = f;
    }
  }
  std::vector<char> tagged(mesh.boundary_faces_.size(), 0);
  std::size_t n_interior = 0;
  for (std::size_t k = 0; k < data.n_facets(); ++k) {
    const int a = data.facets[3 * k], b = data.facets[3 * k + 1], c = data.facets[3 * k + 2];
    const std::int64_t line = line_of(data.facet_lines, k);
    for (int v : {a, b, c})
      if (v < 0 || static_cast<std::size_t>(v) >= n_points) throw InputError(file, line, "boundary triangle " + std::to_string(k + 1) + " names an invalid node");
    const FaceKey key = sorted_key(a, b, c);
    auto it = bface_of.find(key);
    if (it == bface_of.end()) {
      if (open_faces.count(key)) { ++n_interior; continue; }
      throw InputError(file, line, "boundary triangle " + std::to_string(k + 1) + " (nodes " + node_name(data, a) + " " + node_name(data, b) + " " +
                                       node_name(data, c) + ") is not a face of any tetrahedron");
    }
    const int tag = k < data.facet_tags.size() ? data.facet_tags[k] : 0;
    for (int f : {it->second, mesh.boundary_faces_[static_cast<std::size_t>(it->second)].twin}) {
      if (f < 0) continue;
      mesh.boundary_faces_[static_cast<std::size_t>(f)].tag = tag;
      tagged[static_cast<std::size_t>(f)] = 1;
    }
  }
  if (n_interior) warnings.push_back(file + ": " + std::to_string(n_interior) + " triangles lie inside a region: ignored");
  std::size_t n_untagged = 0, n_untagged_interface = 0;
  for (std::size_t f = 0; f < mesh.boundary_faces_.size(); ++f)
    if (!tagged[f] && mesh.is_primary_face(static_cast<int>(f))) ++(mesh.is_interface_face(static_cast<int>(f)) ? n_untagged_interface : n_untagged);
  if (n_untagged) warnings.push_back(file + ": " + std::to_string(n_untagged) + " boundary faces have no boundary element: tag 0");
  if (n_untagged_interface)
    warnings.push_back(file + ": " + std::to_string(n_untagged_interface) + " faces between two regions have no boundary element: interface tag 0");

  // The boundary of each region (its outer faces and its side of the interfaces) is a closed,
  // consistently oriented surface: each directed boundary edge once, and its reverse once.
  {
    std::map<int, std::unordered_map<std::uint64_t, int>> directed;  // per region
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
    for (const BoundaryFace& bf : mesh.boundary_faces_) {
      auto& edges = directed[mesh.tet_region_[static_cast<std::size_t>(bf.tet)]];
      for (int k = 0; k < 3; ++k) {
        const int a = bf.v[static_cast<std::size_t>(k)], b = bf.v[static_cast<std::size_t>((k + 1) % 3)];
        if (++edges[key(a, b)] > 1)
          throw InputError(file, line_of(data.element_lines, static_cast<std::size_t>(bf.tet)),
                           "boundary edge " + node_name(data, a) + "-" + node_name(data, b) + " is shared by more than two boundary faces (non-manifold)");
      }
    }
    for (const auto& [region, edges] : directed)
      for (const auto& [k, count] : edges) {
        (void)count;
        const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
        if (!edges.count(key(b, a)))
          throw InputError(file, 0, "the boundary surface " + (directed.size() > 1 ? "of region " + std::to_string(region) + " " : std::string()) +
                                        "is not closed at edge " + node_name(data, a) + "-" + node_name(data, b));
      }
  }

  std::vector<char> used(n_points, 0);
  for (const auto& tv : mesh.tet2vert_)
    for (int v : tv) used[static_cast<std::size_t>(v)] = 1;
  for (std::size_t i = 0; i < n_points; ++i)
    if (!used[i]) throw InputError(file, line_of(data.point_lines, i), "node " + node_name(data, static_cast<int>(i)) + " belongs to no tetrahedron");

  mesh.tag_names_ = data.tag_names;
  for (const PointField& pf : data.point_fields) {
    if (pf.components < 1 || pf.components > 3 || pf.values.size() != n_points * static_cast<std::size_t>(pf.components))
      throw InputError(file, 0, "point field '" + pf.name + "' has the wrong number of values or components");
    for (double x : pf.values)
      if (!std::isfinite(x)) throw InputError(file, 0, "point field '" + pf.name + "' has a value that is not finite");
    if (pf.name == "rho" && pf.components == 1) {
      for (std::size_t i = 0; i < n_points; ++i) {
        if (!(pf.values[i] > 0)) throw InputError(file, 0, "point field 'rho' must be positive (node " + node_name(data, static_cast<int>(i)) + ")");
        mesh.rho_[i] = pf.values[i];
      }
      mesh.has_rho_ = true;
      continue;
    }
    if (mesh.find_field(pf.name) >= 0) throw InputError(file, 0, "point field '" + pf.name + "' appears twice");
    const int fi = mesh.add_field(FieldInfo{pf.name, pf.components, transfer_rule_or_default(pf.rule)});
    for (std::size_t i = 0; i < n_points; ++i)
      for (int c = 0; c < pf.components; ++c)
        mesh.field(static_cast<int>(i), fi, c) = pf.values[i * static_cast<std::size_t>(pf.components) + static_cast<std::size_t>(c)];
  }
  for (const CellField& cf : data.cell_fields) {
    check_element_field(cf, n_tets, file);
    if (mesh.find_element_field(cf.name) >= 0) throw InputError(file, 0, "element field '" + cf.name + "' appears twice");
    const int fi = mesh.add_element_field(ElementFieldInfo{cf.name, cf.components, element_rule_or_default(cf.rule)});
    for (std::size_t t = 0; t < n_tets; ++t)
      for (int c = 0; c < cf.components; ++c) mesh.element_field(static_cast<int>(t), fi, c) = cf.values[t * at(cf.components) + at(c)];
  }
  mesh.rebuild_vertex_tets();
  // Tetrahedra that touch at a vertex only (the 3D bow-tie, which 2D refuses above as a
  // non-manifold node): no operator can work around such a vertex.
  CheckReport manifold;
  check_vertex_manifold(mesh, manifold);
  if (!manifold.ok()) throw InputError(file, 0, manifold.problems.front());
  return mesh;
}

int TetMesh::add_vertex(const Point3& p) {
  const int v = static_cast<int>(points_.size());
  points_.push_back(p);
  vertex_id_.push_back(next_id_++);
  rho_.push_back(0.0);
  frozen_.push_back(0);
  vertex_tet_.push_back(-1);
  vertex_deleted_.push_back(0);
  for (auto& values : field_values_) values.insert(values.end(), 3, 0.0);
  return v;
}

void TetMesh::delete_vertex(int v) {
  EVOMESH_ASSERT(v >= 0 && static_cast<std::size_t>(v) < points_.size() && !is_vertex_deleted(v));
  const int seed = vertex_tet_[static_cast<std::size_t>(v)];
  if (seed >= 0 && !is_deleted(seed)) {
    const auto& tv = tet(seed);
    EVOMESH_ASSERT_MSG(std::find(tv.begin(), tv.end(), v) == tv.end(), "delete_vertex: a live tetrahedron still holds the vertex");
  }
  vertex_deleted_[static_cast<std::size_t>(v)] = 1;
  vertex_tet_[static_cast<std::size_t>(v)] = -1;
  ++n_deleted_vertices_;
}

void TetMesh::set_tet_vertex(int t, int local, int v) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < tet2vert_.size() && !is_deleted(t) && local >= 0 && local < 4);
  EVOMESH_ASSERT(v >= 0 && static_cast<std::size_t>(v) < points_.size() && !is_vertex_deleted(v));
  tet2vert_[static_cast<std::size_t>(t)][static_cast<std::size_t>(local)] = v;
  vertex_tet_[static_cast<std::size_t>(v)] = t;
}

void TetMesh::set_vertex_tet(int v, int t) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < tet2vert_.size() && !is_deleted(t));
  const auto& tv = tet(t);
  EVOMESH_ASSERT(std::find(tv.begin(), tv.end(), v) != tv.end());
  vertex_tet_[static_cast<std::size_t>(v)] = t;
}

int TetMesh::add_element_field(const ElementFieldInfo& info) {
  EVOMESH_ASSERT_MSG(find_element_field(info.name) < 0, "element field '" + info.name + "' exists already");
  EVOMESH_ASSERT(info.components >= 1 && info.components <= 3);
  element_fields_.push_back(info);
  element_values_.emplace_back(3 * tet2vert_.size(), 0.0);
  return n_element_fields() - 1;
}

int TetMesh::find_element_field(const std::string& name) const {
  for (std::size_t i = 0; i < element_fields_.size(); ++i)
    if (element_fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

void TetMesh::remove_element_field(int i) {
  EVOMESH_ASSERT(i >= 0 && i < n_element_fields());
  element_fields_.erase(element_fields_.begin() + i);
  element_values_.erase(element_values_.begin() + i);
}

void TetMesh::elements_near(int e, std::vector<int>& out, bool wide) const {
  out.clear();
  out.push_back(e);
  if (!wide) {
    for (std::size_t k = 0; k < out.size() && k < 5; ++k)  // e, then its (up to four) neighbours
      for (int n : neighbours(out[k]))
        if (is_tet(n) && std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    return;
  }
  // A walk over face neighbours from e through the tetrahedra holding one of e's corners. Visited
  // tetrahedra carry the walk's stamp (a scratch of the thread, grown with the mesh).
  thread_local std::vector<unsigned> stamp;
  thread_local unsigned current = 0;
  if (stamp.size() < tet2vert_.size()) stamp.resize(tet2vert_.size() + tet2vert_.size() / 2 + 16, 0);
  if (++current == 0) {
    std::fill(stamp.begin(), stamp.end(), 0u);
    current = 1;
  }
  const std::array<int, 4> corners = tet(e);
  auto touches = [&](int t) {
    for (int x : tet(t))
      if (x == corners[0] || x == corners[1] || x == corners[2] || x == corners[3]) return true;
    return false;
  };
  stamp[at(e)] = current;
  for (std::size_t k = 0; k < out.size(); ++k)
    for (int n : neighbours(out[k])) {
      if (!is_tet(n) || stamp[at(n)] == current) continue;
      stamp[at(n)] = current;
      if (touches(n)) out.push_back(n);
    }
}

void TetMesh::remove_field(int i) {
  EVOMESH_ASSERT(i >= 0 && i < n_fields());
  fields_.erase(fields_.begin() + i);
  field_values_.erase(field_values_.begin() + i);
}

int TetMesh::add_tet(const std::array<int, 4>& v, int region) {
  for (int x : v) EVOMESH_ASSERT(x >= 0 && static_cast<std::size_t>(x) < points_.size());
  int t;
  if (!free_tets_.empty()) {
    t = free_tets_.back();
    free_tets_.pop_back();
    tet2vert_[static_cast<std::size_t>(t)] = v;
    tet2tet_[static_cast<std::size_t>(t)] = {kNoNeighbour, kNoNeighbour, kNoNeighbour, kNoNeighbour};
    tet_region_[static_cast<std::size_t>(t)] = region;
    element_id_[at(t)] = next_element_id_++;
    for (auto& values : element_values_) std::fill_n(values.begin() + 3 * static_cast<std::ptrdiff_t>(t), 3, 0.0);
  } else {
    t = static_cast<int>(tet2vert_.size());
    tet2vert_.push_back(v);
    tet2tet_.push_back({kNoNeighbour, kNoNeighbour, kNoNeighbour, kNoNeighbour});
    tet_region_.push_back(region);
    element_id_.push_back(next_element_id_++);
    for (auto& values : element_values_) values.insert(values.end(), 3, 0.0);
  }
  for (int x : v) vertex_tet_[static_cast<std::size_t>(x)] = t;
  return t;
}

void TetMesh::delete_tet(int t) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < tet2vert_.size() && !is_deleted(t));
  tet2vert_[static_cast<std::size_t>(t)] = {-1, -1, -1, -1};
  tet2tet_[static_cast<std::size_t>(t)] = {kNoNeighbour, kNoNeighbour, kNoNeighbour, kNoNeighbour};
  free_tets_.push_back(t);
}

void TetMesh::set_boundary_face(int t, int local, int f) {
  EVOMESH_ASSERT(f >= 0 && static_cast<std::size_t>(f) < boundary_faces_.size());
  BoundaryFace& bf = boundary_faces_[static_cast<std::size_t>(f)];
  bf.tet = t;
  bf.local = local;
  set_neighbour(t, local, encode_boundary_face(f));
}

int TetMesh::add_boundary_face(const std::array<int, 3>& v, int tag) {
  for (int x : v) EVOMESH_ASSERT(x >= 0 && static_cast<std::size_t>(x) < points_.size());
  BoundaryFace bf;
  bf.v = v;
  bf.tag = tag;
  boundary_faces_.push_back(bf);
  return static_cast<int>(boundary_faces_.size()) - 1;
}

void TetMesh::set_twins(int f, int g) {
  EVOMESH_ASSERT(f >= 0 && g >= 0 && f != g && static_cast<std::size_t>(std::max(f, g)) < boundary_faces_.size());
  BoundaryFace &a = boundary_faces_[static_cast<std::size_t>(f)], &b = boundary_faces_[static_cast<std::size_t>(g)];
  EVOMESH_ASSERT_MSG(a.tag == b.tag && same_set_reversed(a.v, b.v),
                     "set_twins: the faces are not one triangle seen from its two sides");
  a.twin = g;
  b.twin = f;
}

std::size_t TetMesh::n_interface_faces() const {
  std::size_t n = 0;
  for (const BoundaryFace& bf : boundary_faces_) n += bf.twin >= 0 ? 1 : 0;
  return n / 2;
}

void TetMesh::set_boundary_face_vertices(int f, const std::array<int, 3>& v) {
  EVOMESH_ASSERT(f >= 0 && static_cast<std::size_t>(f) < boundary_faces_.size());
  for (int x : v) EVOMESH_ASSERT(x >= 0 && static_cast<std::size_t>(x) < points_.size());
  boundary_faces_[static_cast<std::size_t>(f)].v = v;
}

int TetMesh::remove_boundary_face(int f) {
  EVOMESH_ASSERT(f >= 0 && static_cast<std::size_t>(f) < boundary_faces_.size());
  const int last = static_cast<int>(boundary_faces_.size()) - 1;
  if (f != last) {
    const BoundaryFace moved = boundary_faces_.back();
    boundary_faces_[static_cast<std::size_t>(f)] = moved;
    if (moved.tet >= 0 && !is_deleted(moved.tet) && neighbours(moved.tet)[static_cast<std::size_t>(moved.local)] == encode_boundary_face(last))
      set_neighbour(moved.tet, moved.local, encode_boundary_face(f));
    if (moved.twin >= 0 && moved.twin != f) boundary_faces_[static_cast<std::size_t>(moved.twin)].twin = f;
  }
  boundary_faces_.pop_back();
  return last;
}

void TetMesh::attach(int t, int local, int value, int back) {
  if (is_tet(value)) link_faces(t, local, value, back);
  else if (value != kNoNeighbour) set_boundary_face(t, local, boundary_face_of(value));
  else set_neighbour(t, local, kNoNeighbour);
}

void TetMesh::replace_tets(const int* old_tets, int n_old, const std::array<int, 4>* new_tets, int n_new, int* created) {
  EVOMESH_ASSERT(n_old > 0 && n_new > 0);
  struct Outer {
    FaceKey key;
    int value;
    int back;
    bool used;
  };
  thread_local std::vector<Outer> outer;  // scratch that keeps its capacity (a swap allocates nothing)
  outer.clear();
  ElementPatch<TetMesh> patch(*this);  // the element fields of the old set go to the new one
  for (int k = 0; k < n_old; ++k) patch.add_old(old_tets[k]);
  auto is_old = [&](int t) { return std::find(old_tets, old_tets + n_old, t) != old_tets + n_old; };
  for (int k = 0; k < n_old; ++k) {
    const int t = old_tets[k];
    EVOMESH_ASSERT(!is_deleted(t));
    const auto& tv = tet(t);
    for (int i = 0; i < 4; ++i) {
      const int n = neighbours(t)[static_cast<std::size_t>(i)];
      if (is_tet(n) && is_old(n)) continue;
      int back = -1;
      if (is_tet(n))
        for (int j = 0; j < 4; ++j)
          if (neighbours(n)[static_cast<std::size_t>(j)] == t) back = j;
      outer.push_back(Outer{sorted_key(tv[static_cast<std::size_t>(kFaceVertices[i][0])], tv[static_cast<std::size_t>(kFaceVertices[i][1])],
                                       tv[static_cast<std::size_t>(kFaceVertices[i][2])]),
                            n, back, false});
    }
  }
  const int old_region = region(old_tets[0]);
  for (int k = 0; k < n_old; ++k) delete_tet(old_tets[k]);
  auto face_key = [](const std::array<int, 4>& tv, int i) {
    return sorted_key(tv[static_cast<std::size_t>(kFaceVertices[i][0])], tv[static_cast<std::size_t>(kFaceVertices[i][1])],
                      tv[static_cast<std::size_t>(kFaceVertices[i][2])]);
  };
  for (int k = 0; k < n_new; ++k) created[k] = add_tet(new_tets[k], old_region);
  for (int k = 0; k < n_new; ++k) {
    for (int i = 0; i < 4; ++i) {
      const FaceKey key = face_key(new_tets[k], i);
      bool done = false;
      for (int m = 0; m < n_new && !done; ++m) {
        if (m == k) continue;
        for (int j = 0; j < 4 && !done; ++j)
          if (face_key(new_tets[m], j) == key) {
            set_neighbour(created[k], i, created[m]);
            done = true;
          }
      }
      for (Outer& o : outer) {
        if (done) break;
        if (o.used || !(o.key == key)) continue;
        attach(created[k], i, o.value, o.back);
        o.used = true;
        done = true;
      }
      EVOMESH_ASSERT_MSG(done, "replace_tets: a face of a new tetrahedron is neither shared nor an outer face");
    }
  }
  for (const Outer& o : outer) EVOMESH_ASSERT_MSG(o.used, "replace_tets: an outer face of the old tetrahedra is not covered");
  patch.finish(created, n_new);
}

std::vector<int> TetMesh::compact(std::vector<int>* vertex_old2new) {
  std::vector<int> old2new(tet2vert_.size(), -1);
  int n = 0;
  for (std::size_t t = 0; t < tet2vert_.size(); ++t)
    if (tet2vert_[t][0] >= 0) old2new[t] = n++;
  for (std::size_t t = 0; t < tet2vert_.size(); ++t) {
    const int nt = old2new[t];
    if (nt < 0) continue;
    const std::size_t k = static_cast<std::size_t>(nt);
    tet2vert_[k] = tet2vert_[t];
    tet_region_[k] = tet_region_[t];
    element_id_[k] = element_id_[t];
    for (auto& values : element_values_)
      for (std::size_t c = 0; c < 3; ++c) values[3 * k + c] = values[3 * t + c];
    auto nb = tet2tet_[t];
    for (int& x : nb)
      if (is_tet(x)) x = old2new[static_cast<std::size_t>(x)];
    tet2tet_[k] = nb;
  }
  const std::size_t live = static_cast<std::size_t>(n);
  tet2vert_.resize(live);
  tet2tet_.resize(live);
  tet_region_.resize(live);
  element_id_.resize(live);
  for (auto& values : element_values_) values.resize(3 * live);
  free_tets_.clear();
  for (BoundaryFace& bf : boundary_faces_)
    if (bf.tet >= 0) bf.tet = old2new[static_cast<std::size_t>(bf.tet)];
  for (int& t : vertex_tet_)
    if (t >= 0) t = old2new[static_cast<std::size_t>(t)];

  // Vertices: the live ones move down, in order; every array indexed by vertex follows.
  std::vector<int> v_old2new(points_.size());
  int nv = 0;
  for (std::size_t v = 0; v < points_.size(); ++v) v_old2new[v] = vertex_deleted_[v] ? -1 : nv++;
  if (n_deleted_vertices_ > 0) {
    for (std::size_t v = 0; v < points_.size(); ++v) {
      const int w = v_old2new[v];
      if (w < 0 || static_cast<std::size_t>(w) == v) continue;
      const std::size_t k = static_cast<std::size_t>(w);
      points_[k] = points_[v];
      vertex_id_[k] = vertex_id_[v];
      rho_[k] = rho_[v];
      frozen_[k] = frozen_[v];
      vertex_tet_[k] = vertex_tet_[v];
      for (auto& values : field_values_)
        for (std::size_t c = 0; c < 3; ++c) values[3 * k + c] = values[3 * v + c];
    }
    const std::size_t live_vertices = static_cast<std::size_t>(nv);
    points_.resize(live_vertices);
    vertex_id_.resize(live_vertices);
    rho_.resize(live_vertices);
    frozen_.resize(live_vertices);
    vertex_tet_.resize(live_vertices);
    for (auto& values : field_values_) values.resize(3 * live_vertices);
    vertex_deleted_.assign(live_vertices, 0);
    n_deleted_vertices_ = 0;
    for (auto& tv : tet2vert_)
      for (int& x : tv) x = v_old2new[static_cast<std::size_t>(x)];
    for (BoundaryFace& bf : boundary_faces_)
      for (int& x : bf.v) x = v_old2new[static_cast<std::size_t>(x)];
  }
  if (vertex_old2new) *vertex_old2new = std::move(v_old2new);
  return old2new;
}

void TetMesh::rebuild_vertex_tets() {
  vertex_tet_.assign(points_.size(), -1);
  for (std::size_t t = 0; t < tet2vert_.size(); ++t) {
    if (tet2vert_[t][0] < 0) continue;
    for (int v : tet2vert_[t]) vertex_tet_[static_cast<std::size_t>(v)] = static_cast<int>(t);
  }
}

MeshData TetMesh::to_data() const {
  // Deleted vertices (slots an edge collapse left before compaction) are not written: the live ones
  // are numbered in order.
  std::vector<int> old2new(points_.size());
  int nv = 0;
  for (std::size_t v = 0; v < points_.size(); ++v) old2new[v] = vertex_deleted_[v] ? -1 : nv++;
  auto live = [&](std::size_t v) { return !vertex_deleted_[v]; };
  MeshData data;
  data.dim = 3;
  data.points.reserve(static_cast<std::size_t>(nv));
  for (std::size_t v = 0; v < points_.size(); ++v)
    if (live(v)) data.points.push_back(points_[v]);
  for (std::size_t t = 0; t < tet2vert_.size(); ++t) {
    if (tet2vert_[t][0] < 0) continue;
    for (int v : tet2vert_[t]) data.elements.push_back(old2new[static_cast<std::size_t>(v)]);
    data.element_tags.push_back(tet_region_[t]);
  }
  for (std::size_t f = 0; f < boundary_faces_.size(); ++f) {
    if (!is_primary_face(static_cast<int>(f))) continue;  // an interface face once
    const BoundaryFace& bf = boundary_faces_[f];
    for (int v : bf.v) data.facets.push_back(old2new[static_cast<std::size_t>(v)]);
    data.facet_tags.push_back(bf.tag);
  }
  data.tag_names = tag_names_;
  if (has_rho_) {
    PointField pf{"rho", 1, {}};
    for (std::size_t v = 0; v < points_.size(); ++v)
      if (live(v)) pf.values.push_back(rho_[v]);
    data.point_fields.push_back(std::move(pf));
  }
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].internal) continue;  // the library's own (common/field_set.h)
    PointField pf{fields_[i].name, fields_[i].components, {}, static_cast<int>(fields_[i].rule)};
    for (std::size_t v = 0; v < points_.size(); ++v) {
      if (!live(v)) continue;
      for (int c = 0; c < fields_[i].components; ++c) pf.values.push_back(field_values_[i][3 * v + static_cast<std::size_t>(c)]);
    }
    data.point_fields.push_back(std::move(pf));
  }
  for (std::size_t i = 0; i < element_fields_.size(); ++i) {
    CellField cf{element_fields_[i].name, element_fields_[i].components, {}, static_cast<int>(element_fields_[i].rule)};
    for (std::size_t t = 0; t < tet2vert_.size(); ++t) {
      if (tet2vert_[t][0] < 0) continue;
      for (int c = 0; c < element_fields_[i].components; ++c) cf.values.push_back(element_values_[i][3 * t + static_cast<std::size_t>(c)]);
    }
    data.cell_fields.push_back(std::move(cf));
  }
  return data;
}

}  // namespace evomesh::core3d
