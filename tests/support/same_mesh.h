// "The same mesh", for tests that claim it (STYLE rule 8: step() and run() give the same mesh):
// mesh_difference(a, b) compares two meshes of one type slot by slot and returns the first
// difference it finds, "" when there is none. Written once over the drivers' mesh interface
// (common/simplex_mesh.h), so it serves core2d::TriMesh and core3d::TetMesh alike; a test family
// includes only its own mesh type.
//
// Compared, in this order:
//   the slot counts (vertices and elements, deleted slots included);
//   every vertex slot: live or deleted; for a live one its stable id, its position, rho (when both
//   have rho) and every component of every field, bit for bit;
//   every element slot: live or deleted; for a live one its region and its vertices by stable id,
//   equal up to an even permutation: the same simplex with the same orientation (a rotation of a
//   triangle, a tetrahedron's vertices reordered without turning it inside out);
//   the boundary facets (edges in 2D, faces in 3D) in the mesh's order, their vertices the same way
//   and their tags.
// Slot by slot is exact for what a step-vs-run test compares (one algorithm on copies of one mesh
// numbers everything alike). Meshes with different histories must be compacted first, and only
// compare equal if their numbering came out alike.
//
// Use as CHECK(mesh_difference(a, b) == ""): Catch prints the difference when the check fails.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace evomesh_test {

namespace detail {

// True when y is x reordered by an even permutation (for two entries: the same order).
template <std::size_t N>
bool same_up_to_even_permutation(const std::array<std::int64_t, N>& x, const std::array<std::int64_t, N>& y) {
  std::array<std::size_t, N> where{};
  for (std::size_t i = 0; i < N; ++i) {
    std::size_t j = 0;
    while (j < N && y[j] != x[i]) ++j;
    if (j == N) return false;
    where[i] = j;
  }
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = i + 1; k < N; ++k)
      if (where[i] == where[k]) return x == y;  // a repeated vertex: only the same order will do
  std::size_t inversions = 0;
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = i + 1; k < N; ++k) inversions += where[i] > where[k];
  return inversions % 2 == 0;
}

template <class Mesh, std::size_t N>
std::array<std::int64_t, N> stable_ids(const Mesh& mesh, const std::array<int, N>& vertices) {
  std::array<std::int64_t, N> ids{};
  for (std::size_t i = 0; i < N; ++i) ids[i] = mesh.id(vertices[i]);
  return ids;
}

// Doubles with 17 digits: two values that print alike are alike.
inline std::string to_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

template <class Values>
std::string to_text(const Values& values) {
  std::string text = "(";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if constexpr (std::is_integral_v<typename Values::value_type>)
      text += (i ? ", " : "") + std::to_string(values[i]);
    else
      text += (i ? ", " : "") + to_text(values[i]);
  }
  return text + ")";
}

template <class Mesh>
struct BoundaryFacet {
  std::array<int, Mesh::dim> vertices;
  int tag;
};

template <class Mesh>
std::vector<BoundaryFacet<Mesh>> boundary_facets(const Mesh& mesh) {
  std::vector<BoundaryFacet<Mesh>> facets;
  mesh.for_each_boundary_facet([&](const std::array<int, Mesh::dim>& vertices, int tag) { facets.push_back({vertices, tag}); });
  return facets;
}

inline std::string against(const std::string& what, const std::string& in_a, const std::string& in_b) {
  return what + " " + in_a + " against " + in_b;
}

}  // namespace detail

template <class Mesh>
std::string mesh_difference(const Mesh& a, const Mesh& b) {
  using detail::against;
  using detail::to_text;
  using std::to_string;
  if (a.n_vertex_slots() != b.n_vertex_slots()) return against("vertex slots", to_string(a.n_vertex_slots()), to_string(b.n_vertex_slots()));
  if (a.n_element_slots() != b.n_element_slots()) return against("element slots", to_string(a.n_element_slots()), to_string(b.n_element_slots()));
  if (a.has_rho() != b.has_rho()) return "rho set in one mesh only";
  if (a.n_fields() != b.n_fields()) return against("fields", to_string(a.n_fields()), to_string(b.n_fields()));
  for (int v = 0; v < static_cast<int>(a.n_vertex_slots()); ++v) {
    const std::string vertex = "vertex " + to_string(v);
    if (a.is_vertex_live(v) != b.is_vertex_live(v)) return vertex + ": deleted in one mesh only";
    if (!a.is_vertex_live(v)) continue;
    if (a.id(v) != b.id(v)) return vertex + ": " + against("id", to_string(a.id(v)), to_string(b.id(v)));
    const std::string where = vertex + " (id " + to_string(a.id(v)) + "): ";
    if (a.position(v) != b.position(v)) return where + against("position", to_text(a.position(v)), to_text(b.position(v)));
    if (a.has_rho() && a.rho(v) != b.rho(v)) return where + against("rho", to_text(a.rho(v)), to_text(b.rho(v)));
    for (int i = 0; i < a.n_fields(); ++i)
      for (int c = 0; c < a.field_info(i).components; ++c)
        if (a.field(v, i, c) != b.field(v, i, c))
          return where + against("field " + a.field_info(i).name + "[" + to_string(c) + "]", to_text(a.field(v, i, c)), to_text(b.field(v, i, c)));
  }
  for (int e = 0; e < static_cast<int>(a.n_element_slots()); ++e) {
    const std::string where = "element " + to_string(e) + ": ";
    if (a.is_element_live(e) != b.is_element_live(e)) return where + "deleted in one mesh only";
    if (!a.is_element_live(e)) continue;
    const auto ids_a = detail::stable_ids(a, a.element_vertices(e)), ids_b = detail::stable_ids(b, b.element_vertices(e));
    if (!detail::same_up_to_even_permutation(ids_a, ids_b)) return where + against("vertex ids", to_text(ids_a), to_text(ids_b));
    if (a.element_region(e) != b.element_region(e)) return where + against("region", to_string(a.element_region(e)), to_string(b.element_region(e)));
  }
  const auto facets_a = detail::boundary_facets(a), facets_b = detail::boundary_facets(b);
  if (facets_a.size() != facets_b.size()) return against("boundary facets", to_string(facets_a.size()), to_string(facets_b.size()));
  for (std::size_t f = 0; f < facets_a.size(); ++f) {
    const std::string where = "boundary facet " + to_string(f) + ": ";
    const auto ids_a = detail::stable_ids(a, facets_a[f].vertices), ids_b = detail::stable_ids(b, facets_b[f].vertices);
    if (!detail::same_up_to_even_permutation(ids_a, ids_b)) return where + against("vertex ids", to_text(ids_a), to_text(ids_b));
    if (facets_a[f].tag != facets_b[f].tag) return where + against("tag", to_string(facets_a[f].tag), to_string(facets_b[f].tag));
  }
  return "";
}

}  // namespace evomesh_test
