// The flat connectivity the movement schemes share (Jacobi, Laplace, elasticity: paper section 6),
// built once per movement stage from any mesh of the simplex-mesh interface (common/simplex_mesh.h),
// and eq (5)'s variable diffusivity on it.
//
// The unknowns are the live vertices of live elements that lie on no boundary facet (edge in 2D,
// face in 3D); the other vertices of live elements are the Dirichlet (boundary) vertices. Deleted
// and isolated vertices are neither: the schemes never read or write them. Element k is the k-th
// live element in slot order. Everything is indexed by vertex slot, as the mesh is.
#pragma once

#include "common/motion_common.h"
#include "common/motion_exchange.h"
#include "common/point.h"
#include "common/simplex.h"
#include "common/simplex_mesh.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace evomesh {

template <int Dim>
struct MotionTopology {
  static constexpr int kNodes = Dim + 1;  // vertices per element

  std::size_t n_vertices = 0;         // the mesh's vertex slots when built (deleted included)
  std::size_t n_element_slots = 0;    // the mesh's element slots when built (deleted included)
  std::vector<int> elements;          // the live elements (slot), in slot order; "element k" = elements[k]
  std::vector<int> element2vertex;    // kNodes vertices per element k, positively oriented as in the mesh
  std::vector<int> unknown2vertex;    // the interior vertices, increasing index
  std::vector<int> vertex2unknown;    // the inverse; -1 for Dirichlet, isolated and deleted vertices
  std::vector<int> boundary_vertices; // the Dirichlet vertices, increasing index
  std::vector<int> borrowed_vertices; // with an exchange: the Dirichlet vertices whose boundary facet
                                      // is in another part (their displacement comes from there)
  // Row r (unknown r) of the edge graph, in compressed rows, split in two parts:
  //  coupled: r itself and its interior neighbours, sorted by unknown (the pattern of K_II);
  std::vector<int> coupled_start;     // n_unknowns() + 1 entries
  std::vector<int> coupled_unknown;   // the column unknown of each entry
  //  Dirichlet: its boundary neighbours, sorted by vertex index (the pattern of K_IB).
  std::vector<int> dirichlet_start;   // n_unknowns() + 1 entries
  std::vector<int> dirichlet_vertex;  // the vertex index of each entry
  // element2entry[kNodes^2 k + kNodes i + j] for local vertices i (row) and j (column) of element k:
  // e >= 0 is coupled entry e, -2 - e is Dirichlet entry e, -1 means vertex i is not an unknown.
  std::vector<int> element2entry;

  std::size_t n_unknowns() const { return unknown2vertex.size(); }
  std::size_t n_elements() const { return elements.size(); }
  /// The corner points of element k in `points` (indexed by vertex).
  void corners(const std::vector<Point3>& points, std::size_t k, const Point3* (&p)[kNodes]) const {
    for (int i = 0; i < kNodes; ++i) p[i] = &points[static_cast<std::size_t>(element2vertex[kNodes * k + static_cast<std::size_t>(i)])];
  }
  /// Adds the scalar element matrix m of element k (local vertex order) to a system on this
  /// topology: `value` in the order of coupled_unknown, `dirichlet` by Dirichlet entry.
  void add_element_matrix(std::size_t k, const double (&m)[kNodes][kNodes], double* value, double* dirichlet) const {
    const int* entry = &element2entry[kNodes * kNodes * k];
    for (int i = 0; i < kNodes; ++i) {
      if (entry[kNodes * i] == -1) continue;  // vertex i is not an unknown
      for (int j = 0; j < kNodes; ++j) {
        const int e = entry[kNodes * i + j];
        if (e >= 0)
          value[e] += m[i][j];
        else
          dirichlet[-2 - e] += m[i][j];
      }
    }
  }
  /// Component c of a scalar system per component: rhs = -K_IB u_B from the Dirichlet couplings and
  /// the boundary values of `u`, x = the interior values of `u` (CG's first guess).
  void component_system(const std::vector<double>& dirichlet, const std::vector<Point3>& u, std::size_t c, double* rhs, double* x) const {
    for (std::size_t r = 0; r < n_unknowns(); ++r) {
      double b = 0.0;
      for (int e = dirichlet_start[r]; e < dirichlet_start[r + 1]; ++e)
        b -= dirichlet[static_cast<std::size_t>(e)] * u[static_cast<std::size_t>(dirichlet_vertex[static_cast<std::size_t>(e)])][c];
      rhs[r] = b;
      x[r] = u[static_cast<std::size_t>(unknown2vertex[r])][c];
    }
  }
  /// Writes component c of the interior solution x back into `u`.
  void set_component(const double* x, std::size_t c, std::vector<Point3>& u) const {
    for (std::size_t r = 0; r < n_unknowns(); ++r) u[static_cast<std::size_t>(unknown2vertex[r])][c] = x[r];
  }
};

/// Builds the connectivity of `mesh` (one pass over its elements and boundary facets; no circulator).
/// With an exchange (a part of a distributed mesh, common/motion_exchange.h) the facets of its
/// interface tag are no boundary: their vertices are unknowns unless a boundary facet holds them in
/// some part (a part that holds such a vertex without the facet lists it in borrowed_vertices, and
/// takes its displacement from the part that has it). Binds the exchange to the mesh. Collective.
template <class Mesh>
MotionTopology<Mesh::dim> build_motion_topology(const Mesh& mesh, MotionExchange* exchange = nullptr) {
  constexpr int kNodes = Mesh::dim + 1;
  MotionTopology<Mesh::dim> t;
  const std::size_t n = mesh.n_vertex_slots();
  t.n_vertices = n;
  t.n_element_slots = mesh.n_element_slots();
  t.elements.reserve(mesh.n_elements());
  t.element2vertex.reserve(kNodes * mesh.n_elements());
  std::vector<std::uint8_t> in_element(n, 0), on_boundary(n, 0);
  std::vector<int> element_start(n + 1, 0);  // vertex -> elements k, compressed rows
  for (int e = 0; e < static_cast<int>(t.n_element_slots); ++e) {
    if (!mesh.is_element_live(e)) continue;
    t.elements.push_back(e);
    for (int v : mesh.element_vertices(e)) {
      t.element2vertex.push_back(v);
      in_element[static_cast<std::size_t>(v)] = 1;
      ++element_start[static_cast<std::size_t>(v) + 1];
    }
  }
  const bool cut = exchange != nullptr;
  const int interface_tag = cut ? exchange->interface_tag() : 0;
  mesh.for_each_constrained_facet([&](const auto& facet, int tag) {
    if (cut && tag == interface_tag) return;
    for (int v : facet) on_boundary[static_cast<std::size_t>(v)] = 1;
  });
  std::vector<std::uint8_t> borrowed(n, 0);
  if (cut) {
    exchange->bind(vertex_slot_ids(mesh));
    std::vector<double> flag(n);
    for (std::size_t v = 0; v < n; ++v) flag[v] = on_boundary[v] ? 1.0 : 0.0;
    exchange->max_shared(flag.data(), n, 1);
    for (std::size_t v = 0; v < n; ++v)
      if (!on_boundary[v] && flag[v] > 0.0) on_boundary[v] = borrowed[v] = 1;
    // An interface between regions that no facet names (2D: implied by the regions, as in the
    // serial mesh) may run along the cut, one region on each side: no part sees it. A shared vertex
    // whose star holds two regions, over all its copies, lies on such an interface (an interior
    // vertex's star is connected, so two regions meet at a facet through it): Dirichlet, as serially.
    std::vector<double> region_range(2 * n, -std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < t.elements.size(); ++k) {
      const double region = static_cast<double>(mesh.element_region(t.elements[k]));
      for (int i = 0; i < kNodes; ++i) {
        const std::size_t v = static_cast<std::size_t>(t.element2vertex[kNodes * k + static_cast<std::size_t>(i)]);
        region_range[2 * v] = std::max(region_range[2 * v], region);
        region_range[2 * v + 1] = std::max(region_range[2 * v + 1], -region);
      }
    }
    exchange->max_shared(region_range.data(), n, 2);
    for (std::size_t v = 0; v < n; ++v)
      if (!on_boundary[v] && in_element[v] && region_range[2 * v] != -region_range[2 * v + 1]) on_boundary[v] = borrowed[v] = 1;
  }
  t.vertex2unknown.assign(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!in_element[v] || !mesh.is_vertex_live(static_cast<int>(v))) continue;
    if (on_boundary[v]) {
      t.boundary_vertices.push_back(static_cast<int>(v));
      if (borrowed[v]) t.borrowed_vertices.push_back(static_cast<int>(v));
    } else {
      t.vertex2unknown[v] = static_cast<int>(t.unknown2vertex.size());
      t.unknown2vertex.push_back(static_cast<int>(v));
    }
  }
  for (std::size_t v = 0; v < n; ++v) element_start[v + 1] += element_start[v];
  std::vector<int> vertex2element(static_cast<std::size_t>(element_start[n]));
  {
    std::vector<int> fill(element_start.begin(), element_start.end() - 1);
    for (std::size_t k = 0; k < t.elements.size(); ++k)
      for (int i = 0; i < kNodes; ++i) {
        const int v = t.element2vertex[kNodes * k + static_cast<std::size_t>(i)];
        vertex2element[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(k);
      }
  }

  const std::size_t n_unknowns = t.unknown2vertex.size();
  t.coupled_start.assign(n_unknowns + 1, 0);
  t.dirichlet_start.assign(n_unknowns + 1, 0);
  t.coupled_unknown.reserve((Mesh::dim == 2 ? 7 : 16) * n_unknowns);
  t.element2entry.assign(kNodes * kNodes * t.elements.size(), -1);
  std::vector<int> coupled, dirichlet;
  std::vector<int> stamp(n, -1);  // stamp[w] == r: w already listed in row r
  std::vector<int> entry_of(n);   // ... and its entry of row r (element2entry's code)
  for (std::size_t r = 0; r < n_unknowns; ++r) {
    coupled.clear();
    dirichlet.clear();
    const int v = t.unknown2vertex[r];
    const int first = element_start[static_cast<std::size_t>(v)], last = element_start[static_cast<std::size_t>(v) + 1];
    for (int e = first; e < last; ++e) {
      const std::size_t k = static_cast<std::size_t>(vertex2element[static_cast<std::size_t>(e)]);
      for (int i = 0; i < kNodes; ++i) {
        const int w = t.element2vertex[kNodes * k + static_cast<std::size_t>(i)];
        if (stamp[static_cast<std::size_t>(w)] == static_cast<int>(r)) continue;
        stamp[static_cast<std::size_t>(w)] = static_cast<int>(r);
        const int u = t.vertex2unknown[static_cast<std::size_t>(w)];
        if (u >= 0)
          coupled.push_back(u);  // v itself included
        else
          dirichlet.push_back(w);
      }
    }
    std::sort(coupled.begin(), coupled.end());
    std::sort(dirichlet.begin(), dirichlet.end());
    const int coupled_base = static_cast<int>(t.coupled_unknown.size()), dirichlet_base = static_cast<int>(t.dirichlet_vertex.size());
    for (std::size_t q = 0; q < coupled.size(); ++q)
      entry_of[static_cast<std::size_t>(t.unknown2vertex[static_cast<std::size_t>(coupled[q])])] = coupled_base + static_cast<int>(q);
    for (std::size_t q = 0; q < dirichlet.size(); ++q) entry_of[static_cast<std::size_t>(dirichlet[q])] = -2 - (dirichlet_base + static_cast<int>(q));
    t.coupled_unknown.insert(t.coupled_unknown.end(), coupled.begin(), coupled.end());
    t.dirichlet_vertex.insert(t.dirichlet_vertex.end(), dirichlet.begin(), dirichlet.end());
    t.coupled_start[r + 1] = static_cast<int>(t.coupled_unknown.size());
    t.dirichlet_start[r + 1] = static_cast<int>(t.dirichlet_vertex.size());
    // Row r of every element around v: the entries of its corners, looked up (no search).
    for (int e = first; e < last; ++e) {
      const std::size_t k = static_cast<std::size_t>(vertex2element[static_cast<std::size_t>(e)]);
      int i = 0;
      while (t.element2vertex[kNodes * k + static_cast<std::size_t>(i)] != v) ++i;
      for (int j = 0; j < kNodes; ++j)
        t.element2entry[kNodes * kNodes * k + kNodes * static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] =
            entry_of[static_cast<std::size_t>(t.element2vertex[kNodes * k + static_cast<std::size_t>(j)])];
    }
  }
  return t;
}

/// eq (5) on the elements of `topology` with vertex positions `points` (indexed by vertex): tau[k]
/// for element k, tau = 1 + (V_max - V_min) / V. An element whose measure is not positive gets the
/// floor of diffusivity_from_measures (on a valid mesh this never happens). `tau` is resized.
template <int Dim>
void element_diffusivity(const MotionTopology<Dim>& topology, const std::vector<Point3>& points, std::vector<double>& tau,
                         MotionExchange* exchange = nullptr) {
  const std::size_t n = topology.n_elements();
  tau.resize(n);
  const Point3* p[Dim + 1];
  for (std::size_t k = 0; k < n; ++k) {
    topology.corners(points, k, p);
    tau[k] = Simplex<Dim>::signed_measure(p);
  }
  diffusivity_from_measures(tau, exchange);
}

/// eq (5) for every element of the mesh, by element slot (0 for deleted slots).
template <class Mesh>
std::vector<double> element_diffusivity(const Mesh& mesh) {
  const auto topology = build_motion_topology(mesh);
  std::vector<double> per_element;
  element_diffusivity(topology, positions(mesh), per_element);
  std::vector<double> tau(mesh.n_element_slots(), 0.0);
  for (std::size_t k = 0; k < topology.n_elements(); ++k) tau[static_cast<std::size_t>(topology.elements[k])] = per_element[k];
  return tau;
}

}  // namespace evomesh
