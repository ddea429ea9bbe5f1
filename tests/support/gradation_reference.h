// Reference computations for the tests of the gradation bound (common/length_density.h, hgrad),
// written independently of the library: plain Dijkstra without a heap, and the fixpoint of the bound
// by relaxing every edge until nothing changes. Dimension-free: the tests pass the mesh's edges.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace evomesh_test {

struct Edge {
  int a = 0, b = 0;
  double length = 0.0;
};

// Graph distances from `source` along the edges, by Dijkstra in its O(n^2) form (no heap).
std::vector<double> graph_distance(std::size_t n, const std::vector<Edge>& edges, int source) {
  std::vector<std::vector<std::pair<int, double>>> adjacent(n);
  for (const Edge& e : edges) {
    adjacent[static_cast<std::size_t>(e.a)].push_back({e.b, e.length});
    adjacent[static_cast<std::size_t>(e.b)].push_back({e.a, e.length});
  }
  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> d(n, infinity);
  std::vector<bool> done(n, false);
  d[static_cast<std::size_t>(source)] = 0.0;
  for (;;) {
    std::size_t best = n;
    for (std::size_t v = 0; v < n; ++v)
      if (!done[v] && d[v] < infinity && (best == n || d[v] < d[best])) best = v;
    if (best == n) break;
    done[best] = true;
    for (const auto& [u, length] : adjacent[best])
      d[static_cast<std::size_t>(u)] = std::min(d[static_cast<std::size_t>(u)], d[best] + length);
  }
  return d;
}

// The largest rho below `rho` with rho(b) <= rho(a) + (G - 1)|ab| on every edge, by relaxing every
// edge in both directions until nothing changes (Bellman-Ford); `lowered` says which values moved.
std::vector<double> graded_fixpoint(std::vector<double> rho, const std::vector<Edge>& edges, double hgrad,
                                    std::vector<bool>* lowered = nullptr) {
  const double slope = hgrad - 1.0;
  if (lowered) lowered->assign(rho.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (const Edge& e : edges)
      for (const auto& [from, to] : {std::pair<int, int>{e.a, e.b}, std::pair<int, int>{e.b, e.a}}) {
        const double bound = rho[static_cast<std::size_t>(from)] + slope * e.length;
        if (bound < rho[static_cast<std::size_t>(to)]) {
          rho[static_cast<std::size_t>(to)] = bound;
          if (lowered) (*lowered)[static_cast<std::size_t>(to)] = true;
          changed = true;
        }
      }
  }
  return rho;
}


/// The gradation bound on every edge, both ways, on the mesh's rho (either dimension).
template <class Mesh>
void check_gradation(const Mesh& mesh, const std::vector<Edge>& edges, double hgrad) {
  for (const Edge& e : edges) {
    CAPTURE(e.a, e.b);
    CHECK(mesh.rho(e.b) <= mesh.rho(e.a) + (hgrad - 1.0) * e.length + 1e-12);
    CHECK(mesh.rho(e.a) <= mesh.rho(e.b) + (hgrad - 1.0) * e.length + 1e-12);
  }
}

}  // namespace evomesh_test
