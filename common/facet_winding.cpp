// Exact winding numbers by signed ray crossings: see facet_winding.h for the rules and why they
// count every crossing once.
#include "common/facet_winding.h"

#include "common/predicates.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace evomesh {

namespace {

using Planar = std::array<double, 2>;

int sign(Orientation o) { return static_cast<int>(o); }
int compare(double a, double b) { return (a > b) - (a < b); }

// The side of a -> b on which q + (e, e^2) lies (never 0 for a != b).
int perturbed_side(const Planar& a, const Planar& b, const Planar& q) {
  const int o = sign(orient2d(a, b, q));
  if (o != 0) return o;
  const int first = compare(a[1], b[1]);
  if (first != 0) return first;
  return compare(b[0], a[0]);
}

// Buckets along one coordinate: bucket(x) is monotone in x (a rounded subtraction and product,
// then a truncation, each monotone), so every value inside a facet's range falls in a bucket
// between those of the range's ends.
struct Axis {
  double origin = 0.0;
  double scale = 0.0;  // buckets per unit length; 0 for a single bucket
  int n = 1;
  Axis() = default;
  Axis(double low, double high, int buckets) : origin(low), n(std::max(1, buckets)) {
    if (high > low && n > 1) scale = static_cast<double>(n) / (high - low);
    if (!std::isfinite(scale)) scale = 0.0;
    if (scale == 0.0) n = 1;
  }
  int bucket(double x) const {
    if (scale == 0.0) return 0;
    const double t = (x - origin) * scale;
    if (!(t > 0.0)) return 0;
    if (t >= static_cast<double>(n)) return n - 1;
    return static_cast<int>(t);
  }
};

// A compressed list of facets per cell of a grid of (a columns) x (b rows).
struct Buckets {
  Axis a, b;
  std::vector<int> start, facets;
  int cell(int i, int j) const { return j * a.n + i; }
};

template <std::size_t N, class Range>
Buckets bucket_facets(const std::vector<Point3>& x, const std::vector<std::array<int, N>>& facets, int coordinate_a, int coordinate_b,
                      Range&& facet_range) {
  Buckets grid;
  const std::size_t n = facets.size();
  double low_a = 0.0, high_a = 0.0, low_b = 0.0, high_b = 0.0;
  for (std::size_t f = 0; f < n; ++f)
    for (int v : facets[f]) {
      const Point3& p = x[static_cast<std::size_t>(v)];
      const double pa = coordinate_a >= 0 ? p[static_cast<std::size_t>(coordinate_a)] : 0.0, pb = p[static_cast<std::size_t>(coordinate_b)];
      if (f == 0 && v == facets[f][0]) { low_a = high_a = pa; low_b = high_b = pb; }
      low_a = std::min(low_a, pa); high_a = std::max(high_a, pa);
      low_b = std::min(low_b, pb); high_b = std::max(high_b, pb);
    }
  // About two facets a cell; in 3D the cells follow the box's aspect ratio.
  const double cells = std::max(1.0, static_cast<double>(n) / 2.0);
  int na = 1, nb = 1;
  if (coordinate_a < 0) {
    nb = static_cast<int>(std::min(cells, 1048576.0));
  } else {
    const double ea = high_a - low_a, eb = high_b - low_b;
    if (ea > 0.0 && eb > 0.0) {
      na = static_cast<int>(std::clamp(std::sqrt(cells * ea / eb), 1.0, 2048.0));
      nb = static_cast<int>(std::clamp(cells / na, 1.0, 2048.0));
    } else if (ea > 0.0) {
      na = static_cast<int>(std::min(cells, 4096.0));
    } else if (eb > 0.0) {
      nb = static_cast<int>(std::min(cells, 4096.0));
    }
  }
  grid.a = Axis(low_a, high_a, na);
  grid.b = Axis(low_b, high_b, nb);
  const std::size_t n_cells = static_cast<std::size_t>(grid.a.n) * static_cast<std::size_t>(grid.b.n);
  grid.start.assign(n_cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < n_cells; ++c) grid.start[c + 1] += grid.start[c];
      grid.facets.resize(static_cast<std::size_t>(grid.start[n_cells]));
      fill.assign(grid.start.begin(), grid.start.end() - 1);
    }
    for (std::size_t f = 0; f < n; ++f) {
      double la, ha, lb, hb;
      facet_range(f, la, ha, lb, hb);
      const int ia0 = grid.a.bucket(la), ia1 = grid.a.bucket(ha), ib0 = grid.b.bucket(lb), ib1 = grid.b.bucket(hb);
      for (int j = ib0; j <= ib1; ++j)
        for (int i = ia0; i <= ia1; ++i) {
          const std::size_t c = static_cast<std::size_t>(grid.cell(i, j));
          if (pass == 0) ++grid.start[c + 1];
          else grid.facets[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(f);
        }
    }
  }
  return grid;
}

}  // namespace

int ray_crossing_2(const Point3& a, const Point3& b, const Point3& q, bool& on) {
  if (a[1] <= q[1]) {
    if (b[1] > q[1]) {
      const Orientation o = orient2d(a.data(), b.data(), q.data());
      if (o == Orientation::Zero) on = true;
      else if (o == Orientation::Positive) return 1;
    }
  } else if (b[1] <= q[1]) {
    const Orientation o = orient2d(a.data(), b.data(), q.data());
    if (o == Orientation::Zero) on = true;
    else if (o == Orientation::Negative) return -1;
  }
  return 0;
}

int ray_crossing_3(const Point3& a, const Point3& b, const Point3& c, const Point3& q, bool& on) {
  const Planar pa{a[1], a[2]}, pb{b[1], b[2]}, pc{c[1], c[2]}, pq{q[1], q[2]};
  const int s = sign(orient2d(pa, pb, pc));  // sign of the normal's x component
  if (s == 0) return 0;
  if (perturbed_side(pa, pb, pq) != s || perturbed_side(pb, pc, pq) != s || perturbed_side(pc, pa, pq) != s) return 0;
  const int o = sign(orient3d(a.data(), b.data(), c.data(), q.data()));
  if (o == 0) {
    on = true;
    return 0;
  }
  // The plane is ahead of q (at larger x) when q lies on the side its normal points away from.
  return o == -s ? s : 0;
}

std::vector<Winding> winding_numbers_2(const std::vector<Point3>& x, const std::vector<std::array<int, 2>>& segments,
                                       const std::vector<int>& labels, const std::vector<WindingQuery>& queries) {
  const Buckets rows = bucket_facets(x, segments, -1, 1, [&](std::size_t f, double& la, double& ha, double& lb, double& hb) {
    la = ha = 0.0;
    const double y0 = x[static_cast<std::size_t>(segments[f][0])][1], y1 = x[static_cast<std::size_t>(segments[f][1])][1];
    lb = std::min(y0, y1);
    hb = std::max(y0, y1);
  });
  std::vector<Winding> result(queries.size());
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const Point3& q = x[static_cast<std::size_t>(queries[k].point)];
    const int cell = rows.cell(0, rows.b.bucket(q[1]));
    for (int i = rows.start[static_cast<std::size_t>(cell)]; i < rows.start[static_cast<std::size_t>(cell) + 1]; ++i) {
      const int f = rows.facets[static_cast<std::size_t>(i)];
      if (labels[static_cast<std::size_t>(f)] == queries[k].label) continue;
      const auto& s = segments[static_cast<std::size_t>(f)];
      bool on = false;
      result[k].value += ray_crossing_2(x[static_cast<std::size_t>(s[0])], x[static_cast<std::size_t>(s[1])], q, on);
      if (on && result[k].on_facet < 0) result[k].on_facet = f;
    }
  }
  return result;
}

std::vector<Winding> winding_numbers_3(const std::vector<Point3>& x, const std::vector<std::array<int, 3>>& triangles,
                                       const std::vector<int>& labels, const std::vector<WindingQuery>& queries) {
  std::vector<double> high_x(triangles.size());
  const Buckets cells = bucket_facets(x, triangles, 1, 2, [&](std::size_t f, double& la, double& ha, double& lb, double& hb) {
    const Point3& p = x[static_cast<std::size_t>(triangles[f][0])];
    la = ha = p[1];
    lb = hb = p[2];
    high_x[f] = p[0];
    for (int v : triangles[f]) {
      const Point3& r = x[static_cast<std::size_t>(v)];
      la = std::min(la, r[1]); ha = std::max(ha, r[1]);
      lb = std::min(lb, r[2]); hb = std::max(hb, r[2]);
      high_x[f] = std::max(high_x[f], r[0]);
    }
  });
  std::vector<Winding> result(queries.size());
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const Point3& q = x[static_cast<std::size_t>(queries[k].point)];
    const int cell = cells.cell(cells.a.bucket(q[1]), cells.b.bucket(q[2]));
    for (int i = cells.start[static_cast<std::size_t>(cell)]; i < cells.start[static_cast<std::size_t>(cell) + 1]; ++i) {
      const int f = cells.facets[static_cast<std::size_t>(i)];
      if (labels[static_cast<std::size_t>(f)] == queries[k].label || high_x[static_cast<std::size_t>(f)] < q[0]) continue;
      const auto& t = triangles[static_cast<std::size_t>(f)];
      bool on = false;
      result[k].value += ray_crossing_3(x[static_cast<std::size_t>(t[0])], x[static_cast<std::size_t>(t[1])], x[static_cast<std::size_t>(t[2])], q, on);
      if (on && result[k].on_facet < 0) result[k].on_facet = f;
    }
  }
  return result;
}

}  // namespace evomesh
