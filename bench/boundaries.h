// The user's boundaries of W7 and W8 (bench/README.md), the same for evomesh and its peer: a planar
// boundary of segments, and a closed triangulated surface.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace evomesh::bench {

/// W7's boundary (`mesh-boundary`), the same for evomesh and CGAL: a gear, r(t) = 1 + 0.1 sin(12 t),
/// of `outer` vertices counter-clockwise, with a circular hole of radius 0.3 at the origin of `hole`
/// vertices clockwise; loops[0] is the gear, loops[1] the hole. The hole's seed is the origin.
inline std::vector<std::vector<std::pair<double, double>>> gear_boundary(int outer, int hole) {
  const double pi = 3.14159265358979323846;
  std::vector<std::vector<std::pair<double, double>>> loops(2);
  for (int i = 0; i < outer; ++i) {
    const double t = 2 * pi * i / outer, r = 1 + 0.1 * std::sin(12 * t);
    loops[0].emplace_back(r * std::cos(t), r * std::sin(t));
  }
  for (int i = 0; i < hole; ++i) {
    const double t = -2 * pi * i / hole;
    loops[1].emplace_back(0.3 * std::cos(t), 0.3 * std::sin(t));
  }
  return loops;
}

/// W8's surface: the unit sphere as an icosahedron whose faces are split in four `level` times, the
/// new points pushed onto the sphere (20 * 4^level triangles, outward orientation).
struct Surface {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

inline Surface icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  Surface s;
  for (const auto& p : std::vector<std::array<double, 3>>{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}}) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    s.points.push_back({p[0] / n, p[1] / n, p[2] / n});
  }
  s.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> middle;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      const auto& p = s.points[static_cast<std::size_t>(a)];
      const auto& q = s.points[static_cast<std::size_t>(b)];
      std::array<double, 3> m{p[0] + q[0], p[1] + q[1], p[2] + q[2]};
      const double n = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      s.points.push_back({m[0] / n, m[1] / n, m[2] / n});
      return middle[key] = static_cast<int>(s.points.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : s.triangles) {
      const int a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    s.triangles.swap(next);
  }
  return s;
}

}  // namespace evomesh::bench
