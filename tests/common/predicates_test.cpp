// The exact predicates against an exact rational oracle (GMP mpq_class).
//
// Each case is decided three ways: by the predicate (filter + exact stage), by the exact stage alone
// (detail::*_exact, so that the expansion arithmetic is exercised on every case, not only on the
// ones the filter leaves), and by the oracle; the three must agree. Case families, per predicate:
// uniform random points, nearly degenerate points (a point computed on the line / plane / circle /
// sphere in double precision, so rounded off it, then moved by a few ulps), exactly degenerate
// points (integer configurations scaled by a power of two), coordinates at both ends of the
// supported range mixed with 0, and duplicated points. Swapping two arguments must flip the sign.
// All seeds are fixed; random doubles are built from raw mt19937_64 bits (portable).
#include "common/predicates.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using evomesh::Orientation;
namespace pred = evomesh;

namespace {

using P2 = std::array<double, 2>;
using P3 = std::array<double, 3>;

constexpr double kInf = std::numeric_limits<double>::infinity();

int as_int(Orientation o) { return static_cast<int>(o); }

// ---- The rational oracle ------------------------------------------------------------------------

int oracle_orient2d(const P2& a, const P2& b, const P2& c) {
  const mpq_class acx = mpq_class(a[0]) - mpq_class(c[0]), acy = mpq_class(a[1]) - mpq_class(c[1]);
  const mpq_class bcx = mpq_class(b[0]) - mpq_class(c[0]), bcy = mpq_class(b[1]) - mpq_class(c[1]);
  return sgn(mpq_class(acx * bcy - acy * bcx));
}

mpq_class det3(const mpq_class m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// Laplace expansion along the first row.
mpq_class det4(const mpq_class m[4][4]) {
  mpq_class total = 0;
  for (int j = 0; j < 4; ++j) {
    mpq_class sub[3][3];
    for (int r = 1; r < 4; ++r)
      for (int c = 0, k = 0; c < 4; ++c)
        if (c != j) sub[r - 1][k++] = m[r][c];
    const mpq_class term = m[0][j] * det3(sub);
    if (j % 2 == 0)
      total += term;
    else
      total -= term;
  }
  return total;
}

// det[b-a, c-a, d-a] (the determinant of the rows equals that of the columns).
int oracle_orient3d(const P3& a, const P3& b, const P3& c, const P3& d) {
  mpq_class m[3][3];
  const P3* rows[3] = {&b, &c, &d};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) m[r][k] = mpq_class((*rows[r])[k]) - mpq_class(a[k]);
  return sgn(det3(m));
}

// det rows (p - d, |p - d|^2), p = a, b, c.
int oracle_incircle(const P2& a, const P2& b, const P2& c, const P2& d) {
  mpq_class m[3][3];
  const P2* rows[3] = {&a, &b, &c};
  for (int r = 0; r < 3; ++r) {
    m[r][0] = mpq_class((*rows[r])[0]) - mpq_class(d[0]);
    m[r][1] = mpq_class((*rows[r])[1]) - mpq_class(d[1]);
    m[r][2] = m[r][0] * m[r][0] + m[r][1] * m[r][1];
  }
  return sgn(det3(m));
}

// -det rows (p - e, |p - e|^2), p = a, b, c, d.
int oracle_insphere(const P3& a, const P3& b, const P3& c, const P3& d, const P3& e) {
  mpq_class m[4][4];
  const P3* rows[4] = {&a, &b, &c, &d};
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 3; ++k) m[r][k] = mpq_class((*rows[r])[k]) - mpq_class(e[k]);
    m[r][3] = m[r][0] * m[r][0] + m[r][1] * m[r][1] + m[r][2] * m[r][2];
  }
  return -sgn(det4(m));
}

// ---- Naive double determinants (to show that a family of cases is adversarial) -----------------

int sign_of(double x) { return (x > 0) - (x < 0); }

int naive_incircle(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1], bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  return sign_of((adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                 (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady));
}

int naive_insphere(const P3& a, const P3& b, const P3& c, const P3& d, const P3& e) {
  double m[4][4];
  const P3* rows[4] = {&a, &b, &c, &d};
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 3; ++k) m[r][k] = (*rows[r])[k] - e[k];
    m[r][3] = m[r][0] * m[r][0] + m[r][1] * m[r][1] + m[r][2] * m[r][2];
  }
  auto d3 = [&](int r0, int r1, int r2, int c0, int c1, int c2) {
    return m[r0][c0] * (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) -
           m[r0][c1] * (m[r1][c0] * m[r2][c2] - m[r1][c2] * m[r2][c0]) +
           m[r0][c2] * (m[r1][c0] * m[r2][c1] - m[r1][c1] * m[r2][c0]);
  };
  const double det = m[0][0] * d3(1, 2, 3, 1, 2, 3) - m[0][1] * d3(1, 2, 3, 0, 2, 3) + m[0][2] * d3(1, 2, 3, 0, 1, 3) -
                     m[0][3] * d3(1, 2, 3, 0, 1, 2);
  return -sign_of(det);
}

// ---- Random input -------------------------------------------------------------------------------

struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double unit() { return static_cast<double>(engine() >> 11) * 0x1p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(engine() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool coin() { return (engine() >> 63) != 0; }
};

// x moved by k ulps (k < 0: downwards).
double nudge(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, kInf);
  for (; k < 0; ++k) x = std::nextafter(x, -kInf);
  return x;
}

// A coordinate at either end of the supported range, or 0, or a moderate value.
double extreme_coordinate(Random& rng) {
  const double s = rng.coin() ? 1.0 : -1.0;
  switch (rng.integer(0, 7)) {
    case 0: return 0.0;
    case 1: return s * nudge(pred::kMinCoordinate, rng.integer(0, 3));
    case 2: return s * nudge(pred::kMaxCoordinate, -rng.integer(0, 3));
    case 3: return s * pred::kMinCoordinate * rng.uniform(1.0, 1000.0);
    case 4: return s * pred::kMaxCoordinate * rng.uniform(0.001, 1.0);
    case 5: return s * rng.uniform(0.5, 2.0);
    case 6: return s * pred::kMinCoordinate * (1 + rng.integer(0, 3));
    default: return s * pred::kMaxCoordinate / (1 + rng.integer(0, 3));
  }
}

// A moderate coordinate whose magnitude varies (so that differences often have rounding tails).
double scaled_coordinate(Random& rng) { return rng.uniform(-1.0, 1.0) * std::ldexp(1.0, rng.integer(-20, 20)); }

// Power-of-two scale for exactly degenerate integer configurations: keeps them exact and in range
// (integers up to 2^20 in magnitude, scaled by 2^-132 .. 2^110).
double dyadic_scale(Random& rng) {
  switch (rng.integer(0, 3)) {
    case 0: return std::ldexp(1.0, -132);
    case 1: return std::ldexp(1.0, 110);
    default: return std::ldexp(1.0, rng.integer(-40, 40));
  }
}

// ---- Case checking ------------------------------------------------------------------------------

struct Tally {
  long cases = 0;
  long mismatches = 0;
  long zeros = 0;        // oracle says degenerate
  long naive_wrong = 0;  // naive double determinant's sign differs from the oracle's
};

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
template <std::size_t N>
std::string fmt(const std::array<double, N>& p) {
  std::string s = "(";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + fmt(p[i]);
  return s + ")";
}

void report_mismatch(Tally& t, const std::string& what) {
  if (++t.mismatches <= 5) FAIL_CHECK(what);
}

void check_orient2d(Tally& t, const P2& a, const P2& b, const P2& c) {
  const int want = oracle_orient2d(a, b, c);
  const int got = as_int(pred::orient2d(a, b, c));
  const int exact = as_int(pred::detail::orient2d_exact(a.data(), b.data(), c.data()));
  const bool symmetric = as_int(pred::orient2d(b, a, c)) == -got && as_int(pred::orient2d(a, c, b)) == -got &&
                         as_int(pred::orient2d(c, b, a)) == -got && as_int(pred::orient2d(b, c, a)) == got;
  ++t.cases;
  t.zeros += want == 0;
  t.naive_wrong += sign_of(pred::orient2d_value(a, b, c)) != want;
  if (got != want || exact != want || !symmetric)
    report_mismatch(t, "orient2d" + fmt(a) + fmt(b) + fmt(c) + ": oracle " + std::to_string(want) + ", predicate " +
                           std::to_string(got) + ", exact stage " + std::to_string(exact) +
                           (symmetric ? "" : ", not antisymmetric"));
}

void check_orient3d(Tally& t, const P3& a, const P3& b, const P3& c, const P3& d) {
  const int want = oracle_orient3d(a, b, c, d);
  const int got = as_int(pred::orient3d(a, b, c, d));
  const int exact = as_int(pred::detail::orient3d_exact(a.data(), b.data(), c.data(), d.data()));
  const bool symmetric = as_int(pred::orient3d(b, a, c, d)) == -got && as_int(pred::orient3d(a, b, d, c)) == -got &&
                         as_int(pred::orient3d(d, b, c, a)) == -got && as_int(pred::orient3d(b, c, a, d)) == got;
  ++t.cases;
  t.zeros += want == 0;
  t.naive_wrong += sign_of(pred::orient3d_value(a, b, c, d)) != want;
  if (got != want || exact != want || !symmetric)
    report_mismatch(t, "orient3d" + fmt(a) + fmt(b) + fmt(c) + fmt(d) + ": oracle " + std::to_string(want) +
                           ", predicate " + std::to_string(got) + ", exact stage " + std::to_string(exact) +
                           (symmetric ? "" : ", not antisymmetric"));
}

void check_incircle(Tally& t, const P2& a, const P2& b, const P2& c, const P2& d) {
  const int want = oracle_incircle(a, b, c, d);
  const int got = as_int(pred::incircle(a, b, c, d));
  const int exact = as_int(pred::detail::incircle_exact(a.data(), b.data(), c.data(), d.data()));
  // The lifted determinant is alternating in all four points.
  const bool symmetric = as_int(pred::incircle(b, a, c, d)) == -got && as_int(pred::incircle(a, c, b, d)) == -got &&
                         as_int(pred::incircle(a, b, d, c)) == -got && as_int(pred::incircle(b, c, a, d)) == got;
  ++t.cases;
  t.zeros += want == 0;
  t.naive_wrong += naive_incircle(a, b, c, d) != want;
  if (got != want || exact != want || !symmetric)
    report_mismatch(t, "incircle" + fmt(a) + fmt(b) + fmt(c) + fmt(d) + ": oracle " + std::to_string(want) +
                           ", predicate " + std::to_string(got) + ", exact stage " + std::to_string(exact) +
                           (symmetric ? "" : ", not antisymmetric"));
}

void check_insphere(Tally& t, const P3& a, const P3& b, const P3& c, const P3& d, const P3& e) {
  const int want = oracle_insphere(a, b, c, d, e);
  const int got = as_int(pred::insphere(a, b, c, d, e));
  const int exact = as_int(pred::detail::insphere_exact(a.data(), b.data(), c.data(), d.data(), e.data()));
  // The lifted determinant is alternating in all five points.
  const bool symmetric = as_int(pred::insphere(b, a, c, d, e)) == -got &&
                         as_int(pred::insphere(a, b, c, e, d)) == -got &&
                         as_int(pred::insphere(b, c, a, d, e)) == got;
  ++t.cases;
  t.zeros += want == 0;
  t.naive_wrong += naive_insphere(a, b, c, d, e) != want;
  if (got != want || exact != want || !symmetric)
    report_mismatch(t, "insphere" + fmt(a) + fmt(b) + fmt(c) + fmt(d) + fmt(e) + ": oracle " + std::to_string(want) +
                           ", predicate " + std::to_string(got) + ", exact stage " + std::to_string(exact) +
                           (symmetric ? "" : ", not antisymmetric"));
}

void finish(const char* family, const Tally& t) {
  INFO(family << ": " << t.cases << " cases, " << t.zeros << " degenerate, naive sign wrong in " << t.naive_wrong);
  CHECK(t.mismatches == 0);
}

// Random moves of a point by a few ulps per coordinate (often none: exact degeneracy kept). Zero
// coordinates stay zero and no coordinate leaves the supported range.
template <std::size_t N>
std::array<double, N> wiggle(Random& rng, std::array<double, N> p, int max_ulps) {
  for (double& x : p)
    if (x != 0.0 && rng.integer(0, 2) == 0) {
      const double moved = nudge(x, rng.integer(-max_ulps, max_ulps));
      if (pred::coordinate_in_range(moved)) x = moved;
    }
  return p;
}

template <std::size_t N>
bool in_range(const std::array<double, N>& p) {
  for (double x : p)
    if (!pred::coordinate_in_range(x)) return false;
  return true;
}

// Integer lattice points on the circle x^2 + y^2 = r^2 and the sphere x^2 + y^2 + z^2 = r^2.
std::vector<P2> circle_lattice(int r) {
  std::vector<P2> pts;
  for (int x = -r; x <= r; ++x) {
    const long long rest = static_cast<long long>(r) * r - static_cast<long long>(x) * x;
    const long long y = std::llround(std::sqrt(static_cast<double>(rest)));
    if (y * y == rest) {
      pts.push_back({double(x), double(y)});
      if (y != 0) pts.push_back({double(x), double(-y)});
    }
  }
  return pts;
}
std::vector<P3> sphere_lattice(int r) {
  std::vector<P3> pts;
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y) {
      const long long rest = static_cast<long long>(r) * r - static_cast<long long>(x) * x - static_cast<long long>(y) * y;
      if (rest < 0) continue;
      const long long z = std::llround(std::sqrt(static_cast<double>(rest)));
      if (z * z == rest) {
        pts.push_back({double(x), double(y), double(z)});
        if (z != 0) pts.push_back({double(x), double(y), double(-z)});
      }
    }
  return pts;
}

template <std::size_t N>
std::array<double, N> scaled(const std::array<double, N>& p, const std::array<double, N>& offset, double s) {
  std::array<double, N> q;
  for (std::size_t i = 0; i < N; ++i) q[i] = (p[i] + offset[i]) * s;  // exact: small integers times 2^k
  return q;
}

}  // namespace

// ---- orient2d -----------------------------------------------------------------------------------

TEST_CASE("orient2d matches the rational oracle", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  Random rng(0x5eed0001);
  Tally uniform, near, exact_degenerate, extremes, duplicates;
  long out_of_range = 0;  // generated points must stay in the supported range
  for (int i = 0; i < 10000; ++i) {
    const P2 a{rng.uniform(-1, 1), rng.uniform(-1, 1)}, b{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const P2 c{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    check_orient2d(uniform, a, b, c);
  }
  for (int i = 0; i < 12000; ++i) {  // c computed on the line ab (rounded), then moved by a few ulps
    const P2 a{scaled_coordinate(rng), scaled_coordinate(rng)}, b{scaled_coordinate(rng), scaled_coordinate(rng)};
    const double s = rng.uniform(-1.0, 2.0);
    const P2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    check_orient2d(near, a, b, wiggle(rng, c, 3));
  }
  for (int i = 0; i < 8000; ++i) {  // exactly collinear integer points, scaled, sometimes moved by an ulp
    const P2 base{double(rng.integer(-1000, 1000)), double(rng.integer(-1000, 1000))};
    const P2 dir{double(rng.integer(-300, 300)), double(rng.integer(-300, 300))};
    const double s = dyadic_scale(rng);
    auto on_line = [&](int k) { return P2{(base[0] + k * dir[0]) * s, (base[1] + k * dir[1]) * s}; };
    const P2 a = on_line(rng.integer(-100, 100)), b = on_line(rng.integer(-100, 100)), c = on_line(rng.integer(-100, 100));
    check_orient2d(exact_degenerate, a, b, i % 2 ? wiggle(rng, c, 2) : c);
  }
  for (int i = 0; i < 10000; ++i) {
    P2 p[3];
    for (P2& q : p) q = {extreme_coordinate(rng), extreme_coordinate(rng)};
    if (i % 3 == 0) {  // nearly collinear at the ends of the range
      const double s = rng.coin() ? std::ldexp(1.0, -132) : std::ldexp(1.0, 110);
      const P2 dir{double(rng.integer(-50, 50)), double(rng.integer(-50, 50))};
      const P2 o{double(rng.integer(-9, 9)), double(rng.integer(-9, 9))};
      for (int k = 0; k < 3; ++k) p[k] = wiggle(rng, P2{(o[0] + k * dir[0]) * s, (o[1] + k * dir[1]) * s}, 2);
    }
    for (const P2& q : p) out_of_range += !in_range(q);
    check_orient2d(extremes, p[0], p[1], p[2]);
  }
  for (int i = 0; i < 2000; ++i) {
    const P2 a{scaled_coordinate(rng), extreme_coordinate(rng)}, b{extreme_coordinate(rng), scaled_coordinate(rng)};
    check_orient2d(duplicates, a, a, b);
    check_orient2d(duplicates, a, b, b);
    check_orient2d(duplicates, a, a, a);
  }
  finish("orient2d uniform", uniform);
  finish("orient2d nearly collinear", near);
  finish("orient2d exactly collinear", exact_degenerate);
  finish("orient2d extremes", extremes);
  finish("orient2d duplicates", duplicates);
  CHECK(near.naive_wrong > 0);
  CHECK(exact_degenerate.zeros > 2000);
  CHECK(duplicates.zeros == duplicates.cases);
  CHECK(out_of_range == 0);
}

TEST_CASE("orient2d on the 256x256 ulp grid near (0.5, 0.5) against (12, 12) and (24, 24)", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  // The classic failure of the naive determinant (Kettner et al., "Classroom examples of robustness
  // problems in geometric computations"): a = (0.5 + i ulp, 0.5 + j ulp) is almost on the line.
  const P2 b{12.0, 12.0}, c{24.0, 24.0};
  Tally grid;
  long naive_pivot_a_wrong = 0, naive_opposite = 0;
  double x = 0.5;
  for (int i = 0; i < 256; ++i, x = std::nextafter(x, kInf)) {
    double y = 0.5;
    for (int j = 0; j < 256; ++j, y = std::nextafter(y, kInf)) {
      const P2 a{x, y};
      check_orient2d(grid, a, b, c);
      // The textbook formula pivoting on a: (b - a) x (c - a).
      const int want = oracle_orient2d(a, b, c);
      const int naive = sign_of((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
      naive_pivot_a_wrong += naive != want;
      naive_opposite += naive == -want && want != 0;
    }
  }
  finish("orient2d grid", grid);
  INFO("naive (c pivot) wrong: " << grid.naive_wrong << ", naive (a pivot) wrong: " << naive_pivot_a_wrong
                                  << ", of which opposite sign: " << naive_opposite);
  CHECK(grid.cases == 65536);
  CHECK(grid.naive_wrong > 0);          // the grid is adversarial ...
  CHECK(naive_pivot_a_wrong > 0);
  CHECK(naive_opposite > 0);            // ... even to the point of opposite signs
  CHECK(grid.zeros == 256);             // exactly collinear on the diagonal i == j
}

// ---- orient3d -----------------------------------------------------------------------------------

TEST_CASE("orient3d matches the rational oracle", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  Random rng(0x5eed0002);
  Tally uniform, near, exact_degenerate, extremes, duplicates;
  long out_of_range = 0;  // generated points must stay in the supported range
  auto rand3 = [&](double lo, double hi) { return P3{rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)}; };
  auto scaled3 = [&]() { return P3{scaled_coordinate(rng), scaled_coordinate(rng), scaled_coordinate(rng)}; };
  for (int i = 0; i < 8000; ++i) check_orient3d(uniform, rand3(-1, 1), rand3(-1, 1), rand3(-1, 1), rand3(-1, 1));
  for (int i = 0; i < 10000; ++i) {  // d computed on the plane abc (rounded), then moved by a few ulps
    const P3 a = scaled3(), b = i % 2 ? scaled3() : rand3(-1, 1), c = scaled3();
    const double s = rng.uniform(-1.0, 2.0), t = rng.uniform(-1.0, 2.0);
    P3 d;
    for (int k = 0; k < 3; ++k) d[k] = a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]);
    check_orient3d(near, a, b, c, wiggle(rng, d, 3));
  }
  for (int i = 0; i < 6000; ++i) {  // exactly coplanar integer points (also collinear ones)
    const P3 o{double(rng.integer(-500, 500)), double(rng.integer(-500, 500)), double(rng.integer(-500, 500))};
    const P3 u{double(rng.integer(-60, 60)), double(rng.integer(-60, 60)), double(rng.integer(-60, 60))};
    const P3 v{double(rng.integer(-60, 60)), double(rng.integer(-60, 60)), double(rng.integer(-60, 60))};
    const double s = dyadic_scale(rng);
    auto on_plane = [&]() {
      const int p = rng.integer(-40, 40), q = i % 7 == 0 ? 0 : rng.integer(-40, 40);
      return P3{(o[0] + p * u[0] + q * v[0]) * s, (o[1] + p * u[1] + q * v[1]) * s, (o[2] + p * u[2] + q * v[2]) * s};
    };
    const P3 a = on_plane(), b = on_plane(), c = on_plane(), d = on_plane();
    check_orient3d(exact_degenerate, a, b, c, i % 2 ? wiggle(rng, d, 2) : d);
  }
  for (int i = 0; i < 8000; ++i) {
    P3 p[4];
    for (P3& q : p) q = {extreme_coordinate(rng), extreme_coordinate(rng), extreme_coordinate(rng)};
    if (i % 3 == 0) {  // nearly coplanar at the ends of the range
      const double s = rng.coin() ? std::ldexp(1.0, -132) : std::ldexp(1.0, 110);
      for (int k = 0; k < 3; ++k) p[k] = {double(rng.integer(-40, 40)) * s, double(rng.integer(-40, 40)) * s, 0.0};
      p[3] = {double(rng.integer(-40, 40)) * s, double(rng.integer(-40, 40)) * s, rng.coin() ? 0.0 : pred::kMinCoordinate};
      for (P3& q : p) q = wiggle(rng, q, 1);
    }
    for (const P3& q : p) out_of_range += !in_range(q);
    check_orient3d(extremes, p[0], p[1], p[2], p[3]);
  }
  for (int i = 0; i < 1500; ++i) {
    const P3 a = scaled3(), b = rand3(-1, 1), c{extreme_coordinate(rng), extreme_coordinate(rng), extreme_coordinate(rng)};
    check_orient3d(duplicates, a, a, b, c);
    check_orient3d(duplicates, a, b, c, c);
  }
  finish("orient3d uniform", uniform);
  finish("orient3d nearly coplanar", near);
  finish("orient3d exactly coplanar", exact_degenerate);
  finish("orient3d extremes", extremes);
  finish("orient3d duplicates", duplicates);
  CHECK(near.naive_wrong > 0);
  CHECK(exact_degenerate.zeros > 1500);
  CHECK(duplicates.zeros == duplicates.cases);
  CHECK(out_of_range == 0);
}

// ---- incircle -----------------------------------------------------------------------------------

TEST_CASE("incircle matches the rational oracle", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  Random rng(0x5eed0003);
  Tally uniform, near, exact_degenerate, extremes, duplicates;
  long out_of_range = 0;  // generated points must stay in the supported range
  auto rand2 = [&]() { return P2{rng.uniform(-1, 1), rng.uniform(-1, 1)}; };
  for (int i = 0; i < 8000; ++i) check_incircle(uniform, rand2(), rand2(), rand2(), rand2());
  for (int i = 0; i < 10000; ++i) {  // four points computed on one circle (rounded), moved by a few ulps
    const double scale = std::ldexp(1.0, rng.integer(-20, 20));
    const P2 center{rng.uniform(-10, 10) * scale, rng.uniform(-10, 10) * scale};
    const double r = rng.uniform(0.01, 5.0) * scale;
    P2 p[4];
    for (P2& q : p) {
      const double theta = rng.uniform(0.0, 6.283185307179586);
      q = wiggle(rng, P2{center[0] + r * std::cos(theta), center[1] + r * std::sin(theta)}, 3);
    }
    check_incircle(near, p[0], p[1], p[2], p[3]);
  }
  const std::vector<P2> ring = circle_lattice(1105);  // 1105 = 5 * 13 * 17: many lattice points
  REQUIRE(ring.size() > 100);
  for (int i = 0; i < 6000; ++i) {  // exactly cocircular integer points, scaled, sometimes moved by an ulp
    const P2 offset{double(rng.integer(-3000, 3000)), double(rng.integer(-3000, 3000))};
    const double s = dyadic_scale(rng);
    P2 p[4];
    for (P2& q : p) q = scaled(ring[static_cast<std::size_t>(rng.integer(0, int(ring.size()) - 1))], offset, s);
    check_incircle(exact_degenerate, p[0], p[1], p[2], i % 2 ? wiggle(rng, p[3], 2) : p[3]);
  }
  for (int i = 0; i < 8000; ++i) {
    P2 p[4];
    for (P2& q : p) q = {extreme_coordinate(rng), extreme_coordinate(rng)};
    if (i % 3 == 0) {  // nearly cocircular at the ends of the range
      const double s = rng.coin() ? std::ldexp(1.0, -132) : std::ldexp(1.0, 110);
      const std::vector<P2> small = circle_lattice(65);
      for (P2& q : p) q = wiggle(rng, scaled(small[static_cast<std::size_t>(rng.integer(0, int(small.size()) - 1))], P2{0, 0}, s), 1);
    }
    for (const P2& q : p) out_of_range += !in_range(q);
    check_incircle(extremes, p[0], p[1], p[2], p[3]);
  }
  for (int i = 0; i < 1500; ++i) {
    const P2 a = rand2(), b{extreme_coordinate(rng), extreme_coordinate(rng)}, c = rand2();
    check_incircle(duplicates, a, a, b, c);
    check_incircle(duplicates, a, b, c, b);
  }
  finish("incircle uniform", uniform);
  finish("incircle nearly cocircular", near);
  finish("incircle exactly cocircular", exact_degenerate);
  finish("incircle extremes", extremes);
  finish("incircle duplicates", duplicates);
  CHECK(near.naive_wrong > 0);
  CHECK(exact_degenerate.zeros > 2000);
  CHECK(duplicates.zeros == duplicates.cases);
  CHECK(out_of_range == 0);
}

// ---- insphere -----------------------------------------------------------------------------------

TEST_CASE("insphere matches the rational oracle", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  Random rng(0x5eed0004);
  Tally uniform, near, exact_degenerate, extremes, duplicates;
  long out_of_range = 0;  // generated points must stay in the supported range
  auto rand3 = [&]() { return P3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}; };
  for (int i = 0; i < 5000; ++i) check_insphere(uniform, rand3(), rand3(), rand3(), rand3(), rand3());
  for (int i = 0; i < 6000; ++i) {  // five points computed on one sphere (rounded), moved by a few ulps
    const double scale = std::ldexp(1.0, rng.integer(-20, 20));
    const P3 center{rng.uniform(-10, 10) * scale, rng.uniform(-10, 10) * scale, rng.uniform(-10, 10) * scale};
    const double r = rng.uniform(0.01, 5.0) * scale;
    P3 p[5];
    for (P3& q : p) {
      const double z = rng.uniform(-1.0, 1.0), theta = rng.uniform(0.0, 6.283185307179586);
      const double rho = std::sqrt(1.0 - z * z);
      q = wiggle(rng, P3{center[0] + r * rho * std::cos(theta), center[1] + r * rho * std::sin(theta), center[2] + r * z}, 3);
    }
    check_insphere(near, p[0], p[1], p[2], p[3], p[4]);
  }
  const std::vector<P3> ball = sphere_lattice(45);
  REQUIRE(ball.size() > 500);
  for (int i = 0; i < 4000; ++i) {  // exactly cospherical integer points, scaled, sometimes moved by an ulp
    const P3 offset{double(rng.integer(-200, 200)), double(rng.integer(-200, 200)), double(rng.integer(-200, 200))};
    const double s = dyadic_scale(rng);
    P3 p[5];
    for (P3& q : p) q = scaled(ball[static_cast<std::size_t>(rng.integer(0, int(ball.size()) - 1))], offset, s);
    check_insphere(exact_degenerate, p[0], p[1], p[2], p[3], i % 2 ? wiggle(rng, p[4], 2) : p[4]);
  }
  const std::vector<P3> small = sphere_lattice(9);
  for (int i = 0; i < 5000; ++i) {
    P3 p[5];
    for (P3& q : p) q = {extreme_coordinate(rng), extreme_coordinate(rng), extreme_coordinate(rng)};
    if (i % 3 == 0) {  // nearly cospherical at the ends of the range
      const double s = rng.coin() ? std::ldexp(1.0, -132) : std::ldexp(1.0, 110);
      for (P3& q : p) q = wiggle(rng, scaled(small[static_cast<std::size_t>(rng.integer(0, int(small.size()) - 1))], P3{0, 0, 0}, s), 1);
    }
    for (const P3& q : p) out_of_range += !in_range(q);
    check_insphere(extremes, p[0], p[1], p[2], p[3], p[4]);
  }
  for (int i = 0; i < 1000; ++i) {
    const P3 a = rand3(), b{extreme_coordinate(rng), extreme_coordinate(rng), extreme_coordinate(rng)};
    const P3 c = rand3(), d = rand3();
    check_insphere(duplicates, a, a, b, c, d);
    check_insphere(duplicates, a, b, c, d, c);
  }
  finish("insphere uniform", uniform);
  finish("insphere nearly cospherical", near);
  finish("insphere exactly cospherical", exact_degenerate);
  finish("insphere extremes", extremes);
  finish("insphere duplicates", duplicates);
  CHECK(near.naive_wrong > 0);
  CHECK(exact_degenerate.zeros > 1000);
  CHECK(duplicates.zeros == duplicates.cases);
  CHECK(out_of_range == 0);
}

// ---- Conventions, values, range -----------------------------------------------------------------

TEST_CASE("predicate sign conventions", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  const P2 o{0, 0}, x{1, 0}, y{0, 1};
  CHECK(pred::orient2d(o, x, y) == Orientation::Positive);  // counter-clockwise
  CHECK(pred::orient2d(o, y, x) == Orientation::Negative);
  CHECK(pred::orient2d(o, x, P2{2, 0}) == Orientation::Zero);
  CHECK(pred::orient2d_value(o, x, y) == 1.0);

  const P3 O{0, 0, 0}, X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
  CHECK(pred::orient3d(O, X, Y, Z) == Orientation::Positive);  // right-handed
  CHECK(pred::orient3d(O, Y, X, Z) == Orientation::Negative);
  CHECK(pred::orient3d(O, X, Y, P3{3, 4, 0}) == Orientation::Zero);
  CHECK(pred::orient3d_value(O, X, Y, Z) == 1.0);
  CHECK(pred::orient3d(O.data(), X.data(), Y.data(), Z.data()) == Orientation::Positive);

  // Unit circle through (1,0), (0,1), (-1,0), counter-clockwise.
  const P2 a{1, 0}, b{0, 1}, c{-1, 0};
  CHECK(pred::incircle(a, b, c, P2{0, 0}) == Orientation::Positive);
  CHECK(pred::incircle(a, b, c, P2{2, 0}) == Orientation::Negative);
  CHECK(pred::incircle(a, b, c, P2{0, -1}) == Orientation::Zero);
  CHECK(pred::incircle(c, b, a, P2{0, 0}) == Orientation::Negative);  // clockwise: reversed

  // Sphere through the corners of the positive unit tetrahedron: centre (1/2, 1/2, 1/2).
  CHECK(pred::insphere(O, X, Y, Z, P3{0.5, 0.5, 0.5}) == Orientation::Positive);
  CHECK(pred::insphere(O, X, Y, Z, P3{5, 5, 5}) == Orientation::Negative);
  CHECK(pred::insphere(O, X, Y, Z, P3{1, 1, 0}) == Orientation::Zero);
  CHECK(pred::insphere(O, Y, X, Z, P3{0.5, 0.5, 0.5}) == Orientation::Negative);  // negative tetrahedron: reversed
  CHECK(-Orientation::Positive == Orientation::Negative);
  CHECK(-Orientation::Zero == Orientation::Zero);
}

TEST_CASE("coordinate_in_range and its check", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  for (double x : {0.0, -0.0, 1e-40, -1e-40, 1e40, -1e40, 1.0, -3.5, 12345.678}) {
    CHECK(pred::coordinate_in_range(x));
    CHECK_NOTHROW(pred::check_coordinate_in_range(x));
  }
  for (double x : {1e-41, -1e-41, 2e40, -2e40, 1e-310, std::nextafter(1e-40, 0.0), std::nextafter(1e40, kInf)}) {
    CHECK_FALSE(pred::coordinate_in_range(x));
    CHECK_THROWS_AS(pred::check_coordinate_in_range(x), std::invalid_argument);
  }
  CHECK_THROWS_WITH(pred::check_coordinate_in_range(1e-41), Catch::Contains("1e-41"));
  CHECK_THROWS_WITH(pred::check_coordinate_in_range(2e40), Catch::Contains("2e+40"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const evomesh_test::NonFiniteInput non_finite;
  for (double x : {nan, kInf, -kInf}) {
    CHECK_FALSE(pred::coordinate_in_range(x));
    CHECK_THROWS_AS(pred::check_coordinate_in_range(x), std::invalid_argument);
  }
  CHECK_THROWS_WITH(pred::check_coordinate_in_range(nan), Catch::Contains("nan"));
}

TEST_CASE("predicates outside the supported range: a correct sign or an exception, never a wrong sign", "[predicates]") {
  evomesh_test::FloatingPointTrap trap;
  {
    const evomesh_test::NonFiniteInput non_finite_and_overflow;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Non-finite input always reaches the exact stage, which refuses it.
    CHECK_THROWS_AS(pred::orient2d(P2{nan, 0}, P2{1, 0}, P2{0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(pred::orient3d(P3{0, 0, 0}, P3{1, 0, 0}, P3{0, kInf, 0}, P3{0, 0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(pred::incircle(P2{1, 0}, P2{0, 1}, P2{-1, 0}, P2{nan, nan}), std::invalid_argument);
    CHECK_THROWS_AS(pred::insphere(P3{0, 0, 0}, P3{1, 0, 0}, P3{0, 1, 0}, P3{0, 0, 1}, P3{-kInf, 0, 0}),
                    std::invalid_argument);
    // Overflow (products beyond the double range) never decides in the filter.
    CHECK_THROWS_AS(pred::orient2d(P2{1e200, 1e200}, P2{2e200, 2e200}, P2{3e200, 3e200}), std::invalid_argument);
    CHECK_THROWS_WITH(pred::orient2d(P2{1e200, 1e200}, P2{2e200, 2e200}, P2{3e200, 3e200}), Catch::Contains("1e+200"));
  }
  // Underflow: everything tiny goes to the exact stage, which refuses subnormal-prone input.
  CHECK_THROWS_AS(pred::orient2d(P2{1e-300, 1e-300}, P2{2e-300, 2e-300}, P2{3e-300, 3e-300}), std::invalid_argument);
  CHECK_THROWS_AS(pred::insphere(P3{0, 0, 0}, P3{1e-50, 0, 0}, P3{0, 1e-50, 0}, P3{0, 0, 1e-50}, P3{1e-50, 1e-50, 1e-50}),
                  std::invalid_argument);
  // Slightly outside the range (e.g. a constructed midpoint of 1e-40 and -0.9e-40): still exact.
  const double mid = (1e-40 + -0.9e-40) / 2;
  REQUIRE_FALSE(pred::coordinate_in_range(mid));
  CHECK(pred::orient2d(P2{mid, 0}, P2{1, 0}, P2{2, 0}) == Orientation::Zero);
  CHECK(pred::orient2d(P2{mid, mid}, P2{2 * mid, 2 * mid}, P2{4 * mid, 4 * mid}) == Orientation::Zero);
  CHECK(pred::orient2d(P2{mid, mid}, P2{2 * mid, 2 * mid}, P2{4 * mid, std::nextafter(4 * mid, kInf)}) ==
        Orientation::Positive);
  CHECK(pred::insphere(P3{0, 0, 0}, P3{mid, 0, 0}, P3{0, mid, 0}, P3{0, 0, mid}, P3{mid, mid, 0}) == Orientation::Zero);
  CHECK(pred::orient3d(P3{0, 0, 0}, P3{mid, 0, 0}, P3{0, mid, 0}, P3{0, 0, mid}) == Orientation::Positive);
  // Decided by the filter: no exception even though a coordinate is tiny.
  CHECK(pred::orient2d(P2{1e-300, 0}, P2{1, 0}, P2{0, 1}) == Orientation::Positive);
}
