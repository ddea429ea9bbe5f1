// The fields of space after a movement stage (paper section 6 moves the vertices; field_set.h says
// what each rule means), written once for triangles and tetrahedra.
//
// A field with rule Interpolate is a field of space: after the vertices have moved, vertex v takes
// the value the field had at v's NEW position, interpolated linearly in the mesh as it was before the
// move (the same connectivity, the stage-start positions). The old element holding the new position
// is found by a walk from an element of v: in the current element, the barycentric coordinate of the
// position that is most negative names the facet to cross, and the element across it is the one
// sharing that facet's vertices (from a vertex -> elements incidence built once). Where the new
// position lies outside the old mesh (a boundary moved outwards) the walk ends at a boundary facet and
// the value is the linear extension of that last element. Both are exact for a linear field.
// MoveWithVertex (a material quantity), KeepSurvivor and Recompute keep the vertex's value; rho is
// not touched (it is carried with the vertices, common/length_density.h).
//
// Cost: one incidence build (linear) and, per moved vertex, a walk whose length is the number of
// elements the vertex crossed; no allocation per vertex.
#pragma once

#include "common/field_set.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace evomesh {

namespace detail {

// The barycentric coordinates of p in the simplex `x` (dim + 1 corners): each the measure of the
// simplex with that corner replaced by p, over the simplex's measure.
template <int Dim>
std::array<double, Dim + 1> barycentric(const std::array<Point3, Dim + 1>& x, const Point3& p) {
  auto measure = [](const std::array<Point3, Dim + 1>& y) {
    if constexpr (Dim == 2) {
      return (y[1][0] - y[0][0]) * (y[2][1] - y[0][1]) - (y[2][0] - y[0][0]) * (y[1][1] - y[0][1]);
    } else {
      const double a[3] = {y[1][0] - y[0][0], y[1][1] - y[0][1], y[1][2] - y[0][2]};
      const double b[3] = {y[2][0] - y[0][0], y[2][1] - y[0][1], y[2][2] - y[0][2]};
      const double c[3] = {y[3][0] - y[0][0], y[3][1] - y[0][1], y[3][2] - y[0][2]};
      return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
  };
  const double whole = measure(x);
  std::array<double, Dim + 1> lambda{};
  for (int i = 0; i <= Dim; ++i) {
    std::array<Point3, Dim + 1> y = x;
    y[static_cast<std::size_t>(i)] = p;
    lambda[static_cast<std::size_t>(i)] = measure(y) / whole;
  }
  return lambda;
}

}  // namespace detail

/// The Interpolate fields of `mesh` resampled at the vertices' current positions in the mesh at
/// `start` (the positions before the move, by vertex slot; the connectivity unchanged). Returns the
/// number of vertices whose new position lay outside the old mesh (linear extension used).
template <class Mesh>
std::size_t resample_moved_fields(Mesh& mesh, const std::vector<Point3>& start) {
  constexpr int kNodes = Mesh::dim + 1;
  std::vector<int> fields;
  for (int f = 0; f < mesh.n_fields(); ++f)
    if (mesh.field_info(f).rule == TransferRule::Interpolate) fields.push_back(f);
  if (fields.empty()) return 0;
  const std::size_t n = mesh.n_vertex_slots();
  // vertex -> live elements, compressed rows.
  std::vector<int> start_of(n + 1, 0), incident;
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e))
      for (int v : mesh.element_vertices(e)) ++start_of[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < n; ++v) start_of[v + 1] += start_of[v];
  incident.resize(static_cast<std::size_t>(start_of[n]));
  {
    std::vector<int> fill(start_of.begin(), start_of.end() - 1);
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
      if (mesh.is_element_live(e))
        for (int v : mesh.element_vertices(e)) incident[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = e;
  }
  // The element across the facet of e opposite its corner i (-1 on the boundary).
  auto across = [&](int e, int i) {
    const auto& ev = mesh.element_vertices(e);
    const int a = ev[static_cast<std::size_t>((i + 1) % kNodes)];
    for (int k = start_of[static_cast<std::size_t>(a)]; k < start_of[static_cast<std::size_t>(a) + 1]; ++k) {
      const int g = incident[static_cast<std::size_t>(k)];
      if (g == e) continue;
      const auto& gv = mesh.element_vertices(g);
      bool shares = true;
      for (int j = 0; j < kNodes && shares; ++j) {
        if (j == i) continue;
        const int x = ev[static_cast<std::size_t>(j)];
        shares = false;
        for (int y : gv) shares = shares || y == x;
      }
      if (shares) return g;
    }
    return -1;
  };
  std::vector<double> values;  // the new values, per (vertex, field, component)
  std::vector<char> moved(n, 0);
  values.assign(n * fields.size() * 3, 0.0);
  std::size_t outside = 0;
  const int max_steps = 4 * static_cast<int>(mesh.n_elements()) + 16;
  for (std::size_t v = 0; v < n; ++v) {
    if (!mesh.is_vertex_live(static_cast<int>(v)) || start_of[v] == start_of[v + 1]) continue;
    const Point3& p = mesh.position(static_cast<int>(v));
    if (p == start[v]) continue;
    moved[v] = 1;
    int e = incident[static_cast<std::size_t>(start_of[v])];
    std::array<double, kNodes> lambda{};
    for (int step = 0; step < max_steps; ++step) {
      const auto& ev = mesh.element_vertices(e);
      std::array<Point3, kNodes> x;
      for (int i = 0; i < kNodes; ++i) x[static_cast<std::size_t>(i)] = start[static_cast<std::size_t>(ev[static_cast<std::size_t>(i)])];
      lambda = detail::barycentric<Mesh::dim>(x, p);
      int worst = 0;
      for (int i = 1; i < kNodes; ++i)
        if (lambda[static_cast<std::size_t>(i)] < lambda[static_cast<std::size_t>(worst)]) worst = i;
      if (!(lambda[static_cast<std::size_t>(worst)] < -1e-12)) break;
      const int next = across(e, worst);
      if (next < 0) {  // outside the old mesh: the linear extension of e
        ++outside;
        break;
      }
      e = next;
    }
    const auto& ev = mesh.element_vertices(e);
    for (std::size_t k = 0; k < fields.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int i = 0; i < kNodes; ++i) sum += lambda[static_cast<std::size_t>(i)] * mesh.field(ev[static_cast<std::size_t>(i)], fields[k], c);
        values[(v * fields.size() + k) * 3 + static_cast<std::size_t>(c)] = sum;
      }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (moved[v])
      for (std::size_t k = 0; k < fields.size(); ++k)
        for (int c = 0; c < 3; ++c) mesh.field(static_cast<int>(v), fields[k], c) = values[(v * fields.size() + k) * 3 + static_cast<std::size_t>(c)];
  return outside;
}

}  // namespace evomesh
