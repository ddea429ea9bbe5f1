// Spatial orders for incremental insertion: consecutive points close in space make the walks of
// point location short and keep the memory an insertion touches in cache.
//
//  - HilbertGrid: the position of a point along the Hilbert curve of a 2^16 x 2^16 grid over a
//    bounding box (points outside it are clamped to its border cells).
//  - brio_order: the biased randomized insertion order of Amenta, Choi and Rote (2003): every point
//    goes to round r with probability 2^-(r+1) (the last round holds about half of them, the one
//    before a quarter, ...), rounds are inserted from the smallest, each in Hilbert order. The random
//    rounds keep Delaunay insertion's expected cost O(n log n) on inputs whose plain spatial order is
//    degenerate (points in order along a line make every cavity reach back to the start), the
//    Hilbert order inside a round keeps the walks short. Deterministic: a fixed-seed mt19937 (its
//    output sequence is fixed by the standard) and no standard distribution.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace evomesh::core2d {

namespace detail {

// The transform of the coordinates at a level is a swap of x and y and a complement of both (they
// commute): state = complement | swap << 1. One level: the bits (xb, yb) seen through the state are
// the quadrant (rx, ry), of rank (3 rx) ^ ry along the curve; the lower quadrants (ry = 0) turn the
// curve, swapping, and complementing too when rx = 1. Two levels make a 64-entry table indexed by
// state << 4 | x1 x0 y1 y0, holding the next state << 4 | the two ranks.
constexpr std::uint32_t hilbert_level(std::uint32_t& state, std::uint32_t xb, std::uint32_t yb) {
  const std::uint32_t flip = state & 1u, swap = state >> 1;
  const std::uint32_t swapped = (xb ^ yb) & swap;
  const std::uint32_t rx = xb ^ swapped ^ flip, ry = yb ^ swapped ^ flip;
  const std::uint32_t turn = ry ^ 1u;
  state = (flip ^ (turn & rx)) | ((swap ^ turn) << 1);
  return (3u * rx) ^ ry;
}

constexpr std::array<std::uint8_t, 64> make_hilbert_table() {
  std::array<std::uint8_t, 64> out{};
  for (std::uint32_t s0 = 0; s0 < 4; ++s0)
    for (std::uint32_t bits = 0; bits < 16; ++bits) {
      std::uint32_t state = s0;
      const std::uint32_t high = hilbert_level(state, (bits >> 3) & 1u, (bits >> 1) & 1u);
      const std::uint32_t low = hilbert_level(state, (bits >> 2) & 1u, bits & 1u);
      out[(s0 << 4) | bits] = static_cast<std::uint8_t>((state << 4) | (high << 2) | low);
    }
  return out;
}

inline constexpr std::array<std::uint8_t, 64> kHilbertTable = make_hilbert_table();

}  // namespace detail

class HilbertGrid {
public:
  HilbertGrid() = default;
  /// The grid over [lo, hi] (a degenerate extent maps to one cell in that direction).
  HilbertGrid(const std::array<double, 2>& lo, const std::array<double, 2>& hi) : lo_(lo) {
    for (int c = 0; c < 2; ++c) scale_[c] = hi[c] > lo[c] ? 65535.0 / (hi[c] - lo[c]) : 0.0;
  }

  /// The distance along the curve of the cell holding (x, y): from the top level down, two levels
  /// at a time, the four coordinate bits and the transform accumulated so far give four bits of the
  /// distance and the next transform (table(), the classic xy -> d conversion precomputed).
  std::uint32_t key(double x, double y) const {
    const std::uint32_t cx = cell(x, 0), cy = cell(y, 1);
    const auto& t = detail::kHilbertTable;
    std::uint32_t state = 0, d = 0;
    for (int level = 14; level >= 0; level -= 2) {
      const std::uint32_t bits = (((cx >> level) & 3u) << 2) | ((cy >> level) & 3u);
      const std::uint8_t entry = t[(state << 4) | bits];
      d = (d << 4) | (entry & 15u);
      state = entry >> 4;
    }
    return d;
  }

private:
  std::uint32_t cell(double v, int c) const {
    const double t = (v - lo_[static_cast<std::size_t>(c)]) * scale_[static_cast<std::size_t>(c)];
    return t > 0.0 ? static_cast<std::uint32_t>(std::min(t, 65535.0)) : 0u;
  }
  std::array<double, 2> lo_{0.0, 0.0};
  std::array<double, 2> scale_{0.0, 0.0};
};

/// The BRIO insertion order of `points` (x, y pairs): a permutation of their indices.
inline std::vector<std::size_t> brio_order(const std::vector<std::array<double, 2>>& points, std::uint32_t seed = 1) {
  std::vector<std::size_t> order(points.size());
  if (points.empty()) return order;
  std::array<double, 2> lo = points[0], hi = points[0];
  for (const auto& p : points)
    for (std::size_t c = 0; c < 2; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  const HilbertGrid grid(lo, hi);
  std::mt19937 random(seed);
  // Sort key: rounds first (more coin tosses won = an earlier, smaller round), then the curve.
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint32_t bits = static_cast<std::uint32_t>(random());
    std::uint64_t won = 0;
    while ((bits & 1u) != 0u && won < 31) {
      ++won;
      bits >>= 1;
    }
    keys[i] = {((31 - won) << 32) | grid.key(points[i][0], points[i][1]), i};
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].second;
  return order;
}

}  // namespace evomesh::core2d
