// Exact geometric predicates: a static floating-point filter, then exact expansion arithmetic.
// Conventions and the public contract are in predicates.h; this file holds the arithmetic and the
// arguments for why it is exact.
//
// Algorithms after J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust
// Geometric Predicates" (Discrete Comput. Geom. 18, 1997): two_sum (Knuth), Dekker's split and
// two_product, scale_expansion, linear_expansion_sum, compress, and the static error-bound
// constants of his filters. The code is written for evomesh.
//
// ---- Why the exact stage is exact, and why its buffers suffice ---------------------------------
// Notation: an expansion is a sum of doubles ("components") kept in increasing order of magnitude,
// nonoverlapping (the lowest set bit of each component is above the highest set bit of the one
// before) and without zeros. Its sign is the sign of its last (largest) component.
//
// (a) No underflow. Every double x != 0 is a multiple of ulp(x) = 2^(floor(log2|x|) - 52). In the
//     supported range |x| >= 1e-40 > 2^-133, so every coordinate is a multiple of g = 2^-185 (for
//     0 trivially). The exact difference of two coordinates is then a multiple of g, and so are both
//     components that two_diff returns (rounding a multiple of g gives a multiple of g: when rounding
//     happens at all, it is to a multiple of an ulp larger than g). A product of k such components
//     is a multiple of g^k, and every component any later step produces (two_sum, two_product,
//     split, compress) is again an exact multiple of the granularity of its inputs. The degree of
//     the determinants is k = 2 (orient2d), 3 (orient3d), 4 (incircle), 5 (insphere), and
//     g^5 = 2^-925 > 2^-1022, the smallest normal double: no nonzero intermediate value can be
//     subnormal, so two_product (which needs its low-order partial products not to underflow) and
//     two_sum are error-free. The same holds in the fast path, so Shewchuk's error analysis, which
//     assumes no underflow, applies unchanged.
//     Outside the range, the exact stage still accepts nonzero |x| >= the low end of its window
//     (k*Window below), chosen so that 2^(floor(log2 low) - 52) raised to the power k is still
//     >= 2^-1022; anything else reaching the exact stage is refused with std::invalid_argument.
// (b) No overflow. In range |difference| < 2^134; the largest determinant, insphere, is a sum of
//     terms bounded by 72 * (2^134)^5 < 2^677, and Dekker's split multiplies by 2^27 + 1: all values
//     stay below 2^705, far from 2^1024 (every component is bounded by the permanent of the
//     subexpression it belongs to, up to (1 + e) factors). The high ends of the exact windows keep
//     every value below 2^1014 the same way. Should an overflow happen anyway, an Inf or NaN propagates to the
//     largest component (every later two_sum carries it up), and sign() refuses it: never a wrong
//     sign.
// (c) Buffer capacities. Every buffer is an Accumulator (or a copy of one): it only ever receives
//     expansion sums, whose output has at most m + n components, followed by compress, which never
//     lengthens. So an accumulator never holds more components than the total number added to it;
//     scale_expansion of an m-component expansion gives at most 2m. The structural bounds are
//        orient2d:  2 products of 2x2 components -> 2 * (2 scalings * 4) = 16
//        orient3d:  minors 16; 3 terms * 2 scalings of a 16-expansion (32 each) = 192
//        incircle:  minors 16, lifts 16; 3 terms * 16 scalings * 32 = 1536
//        insphere:  minors 16, triple products 192, lifts 24; 4 terms * 24 * 384 = 36864
//     For insphere a second bound is smaller: all its final components are nonzero multiples of
//     g^5 >= 2^-1022 and below 2^1024, i.e. each occupies at least one of the 2046 bit positions
//     2^-1022 .. 2^1023, and nonoverlapping components occupy disjoint positions: at most 2046
//     components, in any expansion the sum or compress produces (both keep the nonoverlapping
//     property: Shewchuk's Theorems 12 and 23; scale_expansion: Theorem 19). Capacity 2048.
//     Every write is still checked; an overflow would throw evomesh::InternalError (a bug),
//     never return a silently wrong sign.
//     Stack use: about 45 KB for insphere, 25 KB for incircle, less than 4 KB for the orientations.
// (d) Exactness of the value never depends on the nonoverlapping property: every step is an
//     error-free transformation (two_sum is used even where Shewchuk's proofs allow fast_two_sum), so
//     the expansion always represents the determinant exactly; the nonoverlapping property only makes
//     the largest component carry the sign.
#include "common/predicates.h"

#include "common/error.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__FAST_MATH__)
#error "predicates.cpp must not be compiled with -ffast-math: the exact predicates need IEEE arithmetic"
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "predicates.cpp needs FLT_EVAL_METHOD == 0 (SSE2 doubles, no x87 extended precision)"
#endif
static_assert(std::numeric_limits<double>::is_iec559, "IEEE 754 doubles required");
static_assert(std::numeric_limits<double>::digits == 53, "binary64 doubles required");
static_assert(std::numeric_limits<double>::round_style == std::round_to_nearest, "round to nearest required");

#if defined(__GNUC__)
#define EVOMESH_PRED_COLD __attribute__((noinline, cold))
#else
#define EVOMESH_PRED_COLD
#endif

namespace evomesh {
namespace {

// ---- Constants ----------------------------------------------------------------------------------

constexpr double kEpsilon = 0x1p-53;           // half an ulp of 1: the unit roundoff
#if !defined(__FP_FAST_FMA)
constexpr double kSplitter = 0x1p27 + 1.0;     // Dekker's splitter for 53-bit doubles
#endif
// Shewchuk's static error bounds, relative to the permanent.
constexpr double kOrient2dBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
constexpr double kOrient3dBound = (7.0 + 56.0 * kEpsilon) * kEpsilon;
constexpr double kIncircleBound = (10.0 + 96.0 * kEpsilon) * kEpsilon;
constexpr double kInsphereBound = (16.0 + 224.0 * kEpsilon) * kEpsilon;
// Below this permanent the filter never decides: nothing can have underflowed unnoticed.
constexpr double kTinyPermanent = 1e-200;

// Windows of nonzero |coordinate| that the exact stage accepts, by degree (see (a) and (b) above).
// Each contains [kMinCoordinate, kMaxCoordinate].
//   orient2d  (2): 1e-137 >= 2^-456, ulp >= 2^-508, squared >= 2^-1016;  2 * (2e148)^2   < 2^987
//   orient3d  (3): 1e-86  >= 2^-286, ulp >= 2^-338, cubed   >= 2^-1014;  6 * (2e98)^3    < 2^983
//   incircle  (4): 1e-60  >= 2^-200, ulp >= 2^-252, ^4      >= 2^-1008;  12 * (2e73)^4   < 2^978
//   insphere  (5): 1e-45  >= 2^-150, ulp >= 2^-202, ^5      >= 2^-1010;  72 * (2e58)^5   < 2^977
struct ExactWindow {
  double low, high;
};
constexpr ExactWindow kOrient2dWindow{1e-137, 1e148};
constexpr ExactWindow kOrient3dWindow{1e-86, 1e98};
constexpr ExactWindow kIncircleWindow{1e-60, 1e73};
constexpr ExactWindow kInsphereWindow{1e-45, 1e58};
static_assert(kOrient2dWindow.low <= kMinCoordinate && kOrient2dWindow.high >= kMaxCoordinate, "window");
static_assert(kOrient3dWindow.low <= kMinCoordinate && kOrient3dWindow.high >= kMaxCoordinate, "window");
static_assert(kIncircleWindow.low <= kMinCoordinate && kIncircleWindow.high >= kMaxCoordinate, "window");
static_assert(kInsphereWindow.low <= kMinCoordinate && kInsphereWindow.high >= kMaxCoordinate, "window");

// The shortest of %.15g, %.16g, %.17g that reads back as x (so 1e-41 prints as "1e-41").
std::string format_value(double x) {
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

[[noreturn]] EVOMESH_PRED_COLD void refuse_coordinate(const char* predicate, double x) {
  throw std::invalid_argument(std::string("evomesh::") + predicate + ": coordinate " + format_value(x) +
                              " cannot be decided exactly (supported: finite, 0 or " + format_value(kMinCoordinate) +
                              " <= |x| <= " + format_value(kMaxCoordinate) + ")");
}

// Checks every coordinate of the points against the exact stage's window.
void require_exact_window(const char* predicate, std::initializer_list<const double*> points, int dim, ExactWindow w) {
  for (const double* p : points)
    for (int i = 0; i < dim; ++i) {
      const double x = p[i];
      const double m = std::fabs(x);
      if (!(m == 0.0 || (m >= w.low && m <= w.high))) refuse_coordinate(predicate, x);  // NaN fails too
    }
}

[[noreturn]] EVOMESH_PRED_COLD void capacity_exceeded() {
  throw InternalError("evomesh predicates: exact expansion buffer capacity exceeded (a bug: see predicates.cpp)");
}

// ---- Error-free transformations -----------------------------------------------------------------

// x + y == a + b exactly, x = fl(a + b) (Knuth's two_sum; no condition on |a|, |b|).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  const double b_round = b - b_virtual;
  const double a_round = a - a_virtual;
  y = a_round + b_round;
}

#if defined(__FP_FAST_FMA)
// x + y == a * b exactly, x = fl(a * b). The target has a hardware fused multiply-add, so the
// compiler could contract Dekker's split below (should -ffp-contract=off ever be lost); the fused
// operation itself gives the exact error instead (exact since nothing underflows, see (a)).
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}
#else
// a = hi + lo, each with at most 26 significant bits (Dekker).
inline void split(double a, double& hi, double& lo) {
  const double c = kSplitter * a;
  const double big = c - a;
  hi = c - big;
  lo = a - hi;
}

// x + y == a * b exactly, x = fl(a * b) (Dekker's product). Without hardware FMA (the portable
// x86-64 baseline) no contraction can happen either.
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double a_hi, a_lo, b_hi, b_lo;
  split(a, a_hi, a_lo);
  split(b, b_hi, b_lo);
  const double err1 = x - a_hi * b_hi;
  const double err2 = err1 - a_lo * b_hi;
  const double err3 = err2 - a_hi * b_lo;
  y = a_lo * b_lo - err3;
}
#endif

// ---- Expansion arithmetic -----------------------------------------------------------------------

// h = e + s * f (s = +1 or -1), zero-eliminated; returns the length. Shewchuk's linear expansion sum:
// the components of e and f are merged by magnitude and accumulated with a two-component running
// sum (Q, q), emitting the low parts. Writes at most cap components (checked).
int expansion_sum(const double* e, int ne, const double* f, int nf, double s, double* h, int cap) {
  int i = 0, j = 0, k = 0;
  auto next = [&]() -> double {
    if (j >= nf || (i < ne && std::fabs(e[i]) <= std::fabs(f[j]))) return e[i++];
    return s * f[j++];
  };
  auto emit = [&](double v) {
    if (v != 0.0) {
      if (k >= cap) capacity_exceeded();
      h[k++] = v;
    }
  };
  const int total = ne + nf;
  if (total == 0) return 0;
  if (total == 1) {
    emit(next());
    return k;
  }
  const double g1 = next();
  const double g2 = next();
  double Q, q;
  two_sum(g2, g1, Q, q);
  for (int t = 2; t < total; ++t) {
    double R, low;
    two_sum(next(), q, R, low);
    emit(low);
    two_sum(Q, R, Q, q);
  }
  emit(q);
  emit(Q);
  return k;
}

// h = b * e, zero-eliminated; returns the length (at most 2 * ne, checked against cap).
int scale_expansion(const double* e, int ne, double b, double* h, int cap) {
  if (ne == 0 || b == 0.0) return 0;
  if (2 * ne > cap) capacity_exceeded();
  int k = 0;
  double Q, low;
  two_product(e[0], b, Q, low);
  if (low != 0.0) h[k++] = low;
  for (int i = 1; i < ne; ++i) {
    double T, t, sum;
    two_product(e[i], b, T, t);
    two_sum(Q, t, sum, low);
    if (low != 0.0) h[k++] = low;
    two_sum(T, sum, Q, low);
    if (low != 0.0) h[k++] = low;
  }
  if (Q != 0.0) h[k++] = Q;
  return k;
}

// In place: the same value in as few components as the two sweeps find (Shewchuk's compress);
// returns the new length. Nonoverlapping in, nonoverlapping out, largest component last.
int compress(double* e, int m) {
  if (m == 0) return 0;
  int bottom = m - 1;
  double Q = e[m - 1];
  for (int i = m - 2; i >= 0; --i) {
    double sum, q;
    two_sum(Q, e[i], sum, q);
    if (q != 0.0) {
      e[bottom--] = sum;  // bottom > i: e[i] has been read
      Q = q;
    } else {
      Q = sum;
    }
  }
  e[bottom] = Q;
  int top = 0;
  for (int i = bottom + 1; i < m; ++i) {
    double sum, q;
    two_sum(e[i], Q, sum, q);
    if (q != 0.0) e[top++] = q;  // top < i: e[i] has been read
    Q = sum;
  }
  if (Q != 0.0) e[top++] = Q;
  return top;
}

// A running exact sum on two fixed buffers (ping-pong), compressed after every addition.
template <int N>
class Accumulator {
public:
  int size() const { return n_; }
  const double* data() const { return buf_[cur_]; }

  // this += s * f
  void add(const double* f, int nf, double s = 1.0) {
    if (nf == 0) return;
    const int other = 1 - cur_;
    const int k = expansion_sum(buf_[cur_], n_, f, nf, s, buf_[other], N);
    n_ = compress(buf_[other], k);
    cur_ = other;
  }

  // this += s * e * f, as the sum over the components of f of scale_expansion(e, s * f_j).
  template <int S>
  void add_product(const double* e, int ne, const double* f, int nf, double s, double (&scratch)[S]) {
    for (int j = 0; j < nf; ++j) add(scratch, scale_expansion(e, ne, s * f[j], scratch, S));
  }

  Orientation sign() const {
    if (n_ == 0) return Orientation::Zero;
    const double top = buf_[cur_][n_ - 1];
    if (!std::isfinite(top)) throw InternalError("evomesh predicates: non-finite exact result (overflow: a bug)");
    return top > 0.0 ? Orientation::Positive : Orientation::Negative;
  }

private:
  double buf_[2][N];
  int cur_ = 0;
  int n_ = 0;
};

// A finished expansion of at most N components.
template <int N>
struct Expansion {
  double c[N];
  int n = 0;

  template <int M>
  void assign(const Accumulator<M>& a) {
    if (a.size() > N) capacity_exceeded();
    n = a.size();
    for (int i = 0; i < n; ++i) c[i] = a.data()[i];
  }
};

// The exact difference a - b as an expansion of at most 2 components.
inline Expansion<2> difference(double a, double b) {
  Expansion<2> d;
  double x, y;
  two_sum(a, -b, x, y);
  if (y != 0.0) d.c[d.n++] = y;
  if (x != 0.0) d.c[d.n++] = x;
  return d;
}

// p * q - r * s for 2-component p, q, r, s (at most 16 components).
Expansion<16> minor2(const Expansion<2>& p, const Expansion<2>& q, const Expansion<2>& r, const Expansion<2>& s) {
  Accumulator<16> acc;
  double scratch[4];
  acc.add_product(p.c, p.n, q.c, q.n, 1.0, scratch);
  acc.add_product(r.c, r.n, s.c, s.n, -1.0, scratch);
  Expansion<16> out;
  out.assign(acc);
  return out;
}

// x^2 + y^2 (+ z^2) for 2-component coordinate differences.
template <int N>
Expansion<N> lift(std::initializer_list<const Expansion<2>*> coords) {
  Accumulator<N> acc;
  double scratch[4];
  for (const Expansion<2>* x : coords) acc.add_product(x->c, x->n, x->c, x->n, 1.0, scratch);
  Expansion<N> out;
  out.assign(acc);
  return out;
}

// s1 * z1 * m1 + s2 * z2 * m2 + s3 * z3 * m3 (2-component z, 16-component minors; at most 192).
Expansion<192> triple(const Expansion<2>& z1, const Expansion<16>& m1, double s1, const Expansion<2>& z2,
                      const Expansion<16>& m2, double s2, const Expansion<2>& z3, const Expansion<16>& m3, double s3) {
  Accumulator<192> acc;
  double scratch[32];
  acc.add_product(m1.c, m1.n, z1.c, z1.n, s1, scratch);
  acc.add_product(m2.c, m2.n, z2.c, z2.n, s2, scratch);
  acc.add_product(m3.c, m3.n, z3.c, z3.n, s3, scratch);
  Expansion<192> out;
  out.assign(acc);
  return out;
}

}  // namespace

// ---- Range --------------------------------------------------------------------------------------

bool coordinate_in_range(double x) noexcept {
  const double m = std::fabs(x);
  return m == 0.0 || (m >= kMinCoordinate && m <= kMaxCoordinate);  // NaN and Inf fail
}

void check_coordinate_in_range(double x) {
  if (!coordinate_in_range(x))
    throw std::invalid_argument("coordinate " + format_value(x) + " is outside the supported range (finite, 0 or " +
                                format_value(kMinCoordinate) + " <= |x| <= " + format_value(kMaxCoordinate) + ")");
}

// ---- Exact stages -------------------------------------------------------------------------------

namespace detail {

EVOMESH_PRED_COLD Orientation orient2d_exact(const double* a, const double* b, const double* c) {
  require_exact_window("orient2d", {a, b, c}, 2, kOrient2dWindow);
  const Expansion<2> acx = difference(a[0], c[0]), acy = difference(a[1], c[1]);
  const Expansion<2> bcx = difference(b[0], c[0]), bcy = difference(b[1], c[1]);
  Accumulator<16> acc;
  double scratch[4];
  acc.add_product(acx.c, acx.n, bcy.c, bcy.n, 1.0, scratch);
  acc.add_product(acy.c, acy.n, bcx.c, bcx.n, -1.0, scratch);
  return acc.sign();
}

EVOMESH_PRED_COLD Orientation orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  require_exact_window("orient3d", {a, b, c, d}, 3, kOrient3dWindow);
  // Rows u = b - a, v = c - a, w = d - a: det = uz (vx wy - vy wx) + vz (wx uy - wy ux) + wz (ux vy - uy vx).
  const Expansion<2> ux = difference(b[0], a[0]), uy = difference(b[1], a[1]), uz = difference(b[2], a[2]);
  const Expansion<2> vx = difference(c[0], a[0]), vy = difference(c[1], a[1]), vz = difference(c[2], a[2]);
  const Expansion<2> wx = difference(d[0], a[0]), wy = difference(d[1], a[1]), wz = difference(d[2], a[2]);
  const Expansion<16> m1 = minor2(vx, wy, vy, wx);
  const Expansion<16> m2 = minor2(wx, uy, wy, ux);
  const Expansion<16> m3 = minor2(ux, vy, uy, vx);
  Accumulator<192> acc;
  double scratch[32];
  acc.add_product(m1.c, m1.n, uz.c, uz.n, 1.0, scratch);
  acc.add_product(m2.c, m2.n, vz.c, vz.n, 1.0, scratch);
  acc.add_product(m3.c, m3.n, wz.c, wz.n, 1.0, scratch);
  return acc.sign();
}

EVOMESH_PRED_COLD Orientation incircle_exact(const double* a, const double* b, const double* c, const double* d) {
  require_exact_window("incircle", {a, b, c, d}, 2, kIncircleWindow);
  const Expansion<2> adx = difference(a[0], d[0]), ady = difference(a[1], d[1]);
  const Expansion<2> bdx = difference(b[0], d[0]), bdy = difference(b[1], d[1]);
  const Expansion<2> cdx = difference(c[0], d[0]), cdy = difference(c[1], d[1]);
  const Expansion<16> alift = lift<16>({&adx, &ady}), blift = lift<16>({&bdx, &bdy}), clift = lift<16>({&cdx, &cdy});
  const Expansion<16> bc = minor2(bdx, cdy, cdx, bdy);
  const Expansion<16> ca = minor2(cdx, ady, adx, cdy);
  const Expansion<16> ab = minor2(adx, bdy, bdx, ady);
  Accumulator<1536> acc;
  double scratch[32];
  acc.add_product(bc.c, bc.n, alift.c, alift.n, 1.0, scratch);
  acc.add_product(ca.c, ca.n, blift.c, blift.n, 1.0, scratch);
  acc.add_product(ab.c, ab.n, clift.c, clift.n, 1.0, scratch);
  return acc.sign();
}

EVOMESH_PRED_COLD Orientation insphere_exact(const double* a, const double* b, const double* c, const double* d,
                                             const double* e) {
  require_exact_window("insphere", {a, b, c, d, e}, 3, kInsphereWindow);
  const Expansion<2> aex = difference(a[0], e[0]), aey = difference(a[1], e[1]), aez = difference(a[2], e[2]);
  const Expansion<2> bex = difference(b[0], e[0]), bey = difference(b[1], e[1]), bez = difference(b[2], e[2]);
  const Expansion<2> cex = difference(c[0], e[0]), cey = difference(c[1], e[1]), cez = difference(c[2], e[2]);
  const Expansion<2> dex = difference(d[0], e[0]), dey = difference(d[1], e[1]), dez = difference(d[2], e[2]);
  // xy minors of pairs of rows.
  const Expansion<16> ab = minor2(aex, bey, bex, aey), bc = minor2(bex, cey, cex, bey);
  const Expansion<16> cd = minor2(cex, dey, dex, cey), da = minor2(dex, aey, aex, dey);
  const Expansion<16> ac = minor2(aex, cey, cex, aey), bd = minor2(bex, dey, dex, bey);
  // 3x3 minors (x, y, z columns) of triples of rows.
  const Expansion<192> abc = triple(aez, bc, 1.0, bez, ac, -1.0, cez, ab, 1.0);
  const Expansion<192> bcd = triple(bez, cd, 1.0, cez, bd, -1.0, dez, bc, 1.0);
  const Expansion<192> cda = triple(cez, da, 1.0, dez, ac, 1.0, aez, cd, 1.0);
  const Expansion<192> dab = triple(dez, ab, 1.0, aez, bd, 1.0, bez, da, 1.0);
  const Expansion<24> alift = lift<24>({&aex, &aey, &aez}), blift = lift<24>({&bex, &bey, &bez});
  const Expansion<24> clift = lift<24>({&cex, &cey, &cez}), dlift = lift<24>({&dex, &dey, &dez});
  // -det4 = (alift bcd - blift cda) + (clift dab - dlift abc)
  Accumulator<2048> acc;
  double scratch[384];
  acc.add_product(bcd.c, bcd.n, alift.c, alift.n, 1.0, scratch);
  acc.add_product(cda.c, cda.n, blift.c, blift.n, -1.0, scratch);
  acc.add_product(dab.c, dab.n, clift.c, clift.n, 1.0, scratch);
  acc.add_product(abc.c, abc.n, dlift.c, dlift.n, -1.0, scratch);
  return acc.sign();
}

}  // namespace detail

// ---- Filtered predicates ------------------------------------------------------------------------
// Each evaluates the determinant in the same operation order as Shewchuk's error analysis assumes
// (the bound depends on it), decides when |det| > C * permanent, and otherwise calls the exact
// stage. `perm >= kTinyPermanent` is false for NaN as well, and |det| > Inf is false, so NaN and
// overflow go to the exact stage (which refuses them). The two tests are nearly always true, so
// their branches predict well; the sign itself is computed without a branch (random signs would
// otherwise cost a misprediction per call).

namespace {
inline Orientation sign_of(double x) { return static_cast<Orientation>((x > 0.0) - (x < 0.0)); }
}  // namespace

Orientation orient2d(const double* a, const double* b, const double* c) {
  const double acx = a[0] - c[0], bcx = b[0] - c[0];
  const double acy = a[1] - c[1], bcy = b[1] - c[1];
  const double left = acx * bcy;
  const double right = acy * bcx;
  const double det = left - right;
  const double perm = std::fabs(left) + std::fabs(right);
  if (perm >= kTinyPermanent) {
    if (std::fabs(det) > kOrient2dBound * perm) return sign_of(det);
  }
  return detail::orient2d_exact(a, b, c);
}

double orient2d_value(const double* a, const double* b, const double* c) {
  return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}

Orientation orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  const double vxwy = vx * wy, vywx = vy * wx;
  const double wxuy = wx * uy, wyux = wy * ux;
  const double uxvy = ux * vy, uyvx = uy * vx;
  const double det = uz * (vxwy - vywx) + vz * (wxuy - wyux) + wz * (uxvy - uyvx);
  const double perm = (std::fabs(vxwy) + std::fabs(vywx)) * std::fabs(uz) +
                      (std::fabs(wxuy) + std::fabs(wyux)) * std::fabs(vz) +
                      (std::fabs(uxvy) + std::fabs(uyvx)) * std::fabs(wz);
  if (perm >= kTinyPermanent) {
    if (std::fabs(det) > kOrient3dBound * perm) return sign_of(det);
  }
  return detail::orient3d_exact(a, b, c, d);
}

double orient3d_value(const double* a, const double* b, const double* c, const double* d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return uz * (vx * wy - vy * wx) + vz * (wx * uy - wy * ux) + wz * (ux * vy - uy * vx);
}

Orientation incircle(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double alift = adx * adx + ady * ady;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double blift = bdx * bdx + bdy * bdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double clift = cdx * cdx + cdy * cdy;
  const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double perm = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift + (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                      (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
  if (perm >= kTinyPermanent) {
    if (std::fabs(det) > kIncircleBound * perm) return sign_of(det);
  }
  return detail::incircle_exact(a, b, c, d);
}

Orientation insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const double aex = a[0] - e[0], aey = a[1] - e[1], aez = a[2] - e[2];
  const double bex = b[0] - e[0], bey = b[1] - e[1], bez = b[2] - e[2];
  const double cex = c[0] - e[0], cey = c[1] - e[1], cez = c[2] - e[2];
  const double dex = d[0] - e[0], dey = d[1] - e[1], dez = d[2] - e[2];

  const double aexbey = aex * bey, bexaey = bex * aey;
  const double bexcey = bex * cey, cexbey = cex * bey;
  const double cexdey = cex * dey, dexcey = dex * cey;
  const double dexaey = dex * aey, aexdey = aex * dey;
  const double aexcey = aex * cey, cexaey = cex * aey;
  const double bexdey = bex * dey, dexbey = dex * bey;
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;

  const double abc = aez * bc - bez * ac + cez * ab;
  const double bcd = bez * cd - cez * bd + dez * bc;
  const double cda = cez * da + dez * ac + aez * cd;
  const double dab = dez * ab + aez * bd + bez * da;

  const double alift = aex * aex + aey * aey + aez * aez;
  const double blift = bex * bex + bey * bey + bez * bez;
  const double clift = cex * cex + cey * cey + cez * cez;
  const double dlift = dex * dex + dey * dey + dez * dez;

  // Shewchuk's determinant (positive inside for his orientation); ours is its negative.
  const double det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);

  const double aezp = std::fabs(aez), bezp = std::fabs(bez), cezp = std::fabs(cez), dezp = std::fabs(dez);
  const double abp = std::fabs(aexbey) + std::fabs(bexaey), bcp = std::fabs(bexcey) + std::fabs(cexbey);
  const double cdp = std::fabs(cexdey) + std::fabs(dexcey), dap = std::fabs(dexaey) + std::fabs(aexdey);
  const double acp = std::fabs(aexcey) + std::fabs(cexaey), bdp = std::fabs(bexdey) + std::fabs(dexbey);
  const double perm = (cdp * bezp + bdp * cezp + bcp * dezp) * alift + (dap * cezp + acp * dezp + cdp * aezp) * blift +
                      (abp * dezp + bdp * aezp + dap * bezp) * clift + (bcp * aezp + acp * bezp + abp * cezp) * dlift;
  if (perm >= kTinyPermanent) {
    if (std::fabs(det) > kInsphereBound * perm) return sign_of(-det);
  }
  return detail::insphere_exact(a, b, c, d, e);
}

}  // namespace evomesh
