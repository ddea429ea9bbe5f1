// Spatial sorting for the point-set benchmark (W3): evomesh has no "triangulate a point set" API, so
// the benchmark inserts the points one by one and sorts them first so that consecutive points are
// close (the walk from the last insertion is then short).
//
// The order: the points are binned on a 2^16 x 2^16 grid over their bounding box and sorted by the
// index of their cell along the Hilbert curve (the classic iterative xy -> d conversion). Plain
// Hilbert order, no BRIO rounds (CGAL's spatial_sort uses a median-split Hilbert sort with BRIO);
// for uniform points the two give similar walk lengths.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace evomesh::bench {

/// The distance along the Hilbert curve of cell (x, y) of a 2^order grid: from the top level down,
/// the pair of coordinate bits seen through the transform accumulated so far (a swap of x and y and a
/// complement of both, which commute) gives the quadrant's rank and updates the transform (the
/// classic xy -> d conversion, without data-dependent branches).
inline std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int order) {
  std::uint64_t d = 0;
  std::uint32_t flip = 0, swap = 0;
  for (int level = order - 1; level >= 0; --level) {
    const std::uint32_t xb = (x >> level) & 1u, yb = (y >> level) & 1u;
    const std::uint32_t swapped = (xb ^ yb) & swap;
    const std::uint32_t rx = xb ^ swapped ^ flip, ry = yb ^ swapped ^ flip;
    d = (d << 2) | ((3u * rx) ^ ry);
    const std::uint32_t turn = ry ^ 1u;
    flip ^= turn & rx;
    swap ^= turn;
  }
  return d;
}

/// Sorts xy pairs in place along the Hilbert curve of their bounding box.
inline void hilbert_sort(std::vector<std::pair<double, double>>& points) {
  if (points.size() < 2) return;
  double x0 = points[0].first, x1 = x0, y0 = points[0].second, y1 = y0;
  for (const auto& p : points) {
    x0 = std::min(x0, p.first); x1 = std::max(x1, p.first);
    y0 = std::min(y0, p.second); y1 = std::max(y1, p.second);
  }
  constexpr int order = 16;
  const double cells = static_cast<double>((1u << order) - 1);
  const double sx = x1 > x0 ? cells / (x1 - x0) : 0.0, sy = y1 > y0 ? cells / (y1 - y0) : 0.0;
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto cx = static_cast<std::uint32_t>((points[i].first - x0) * sx);
    const auto cy = static_cast<std::uint32_t>((points[i].second - y0) * sy);
    keys[i] = {hilbert_index(cx, cy, order), i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::pair<double, double>> sorted(points.size());
  for (std::size_t i = 0; i < keys.size(); ++i) sorted[i] = points[keys[i].second];
  points.swap(sorted);
}

/// The benchmark's point set: n uniform points in (0,1)^2 from a fixed 64-bit generator
/// (splitmix64, so the set is the same with every standard library).
inline std::vector<std::pair<double, double>> uniform_points(std::size_t n, std::uint64_t seed) {
  std::uint64_t state = seed;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  std::vector<std::pair<double, double>> points;
  points.reserve(n);
  while (points.size() < n) {
    const double x = static_cast<double>(next() >> 11) * 0x1.0p-53;
    const double y = static_cast<double>(next() >> 11) * 0x1.0p-53;
    if (x > 0.0 && y > 0.0) points.emplace_back(x, y);  // strictly inside the unit square
  }
  return points;
}

}  // namespace evomesh::bench
