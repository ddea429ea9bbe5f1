// Helpers of the element-field tests of both dimensions (tests/core2d/element_fields_test.cpp,
// tests/core3d/element_fields_test.cpp): totals, ranges, and the fields set from a function of the
// element's centroid.
#pragma once

#include "common/point.h"
#include "common/simplex.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace evomesh_test {

template <class Mesh>
evomesh::Point3 centroid(const Mesh& mesh, int e) {
  evomesh::Point3 c{0, 0, 0};
  for (int v : mesh.element_vertices(e)) c = evomesh::add(c, mesh.position(v));
  return evomesh::times(1.0 / (Mesh::dim + 1), c);
}

/// Sets component 0 of element field f to value(centroid, region) on every live element (the mean
/// of a linear function over a simplex is its value at the centroid).
template <class Mesh, class Value>
void set_by_centroid(Mesh& mesh, int f, Value value) {
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e)) mesh.element_field(e, f, 0) = value(centroid(mesh, e), mesh.element_region(e));
}

/// The integral (value times measure) of component c of element field f, per region.
template <class Mesh>
std::map<int, double> totals(const Mesh& mesh, int f, int c = 0) {
  std::map<int, double> sum;
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e)) sum[mesh.element_region(e)] += mesh.element_field(e, f, c) * mesh.element_measure(e);
  return sum;
}

/// The largest relative difference of two per-region totals (1 when the regions differ).
inline double total_change(const std::map<int, double>& a, const std::map<int, double>& b) {
  if (a.size() != b.size()) return 1.0;
  double worst = 0;
  for (const auto& [region, x] : a) {
    const auto it = b.find(region);
    if (it == b.end()) return 1.0;
    worst = std::max(worst, std::fabs(it->second - x) / std::max(std::fabs(x), 1e-300));
  }
  return worst;
}

/// [min, max] of component 0 of element field f over the live elements.
template <class Mesh>
std::pair<double, double> range(const Mesh& mesh, int f) {
  double lo = 1e300, hi = -1e300;
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
    if (mesh.is_element_live(e)) {
      lo = std::min(lo, mesh.element_field(e, f, 0));
      hi = std::max(hi, mesh.element_field(e, f, 0));
    }
  return {lo, hi};
}

}  // namespace evomesh_test
