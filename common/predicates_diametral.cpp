// in_diametral_circle: the sign of -(a - p) . (b - p), exact.
//
// Filter: the dot product in doubles with the error bound 8 eps (|ax-px||bx-px| + |ay-py||by-py|)
// (each difference and product is rounded once, the sum once). Exact fallback: the dot product
// expands into eight products of input coordinates, (ax bx - ax px - px bx + px px) + (the same in
// y); each product is split exactly into hi + lo with a fused multiply-add (std::fma is exact by
// definition), and the sixteen terms are summed exactly into a nonoverlapping expansion (two_sum,
// Shewchuk's grow-expansion), whose sign is the sign of its largest nonzero component. Products of
// coordinates within the supported range (1e-40..1e40) neither overflow nor underflow.
#include "common/predicates.h"

#include <cmath>

namespace evomesh {

namespace {

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

}  // namespace

Orientation in_diametral_circle(const double* a, const double* b, const double* p) {
  const double ux = a[0] - p[0], uy = a[1] - p[1], wx = b[0] - p[0], wy = b[1] - p[1];
  const double dot = ux * wx + uy * wy;
  const double bound = 8.0 * 1.1102230246251565e-16 * (std::fabs(ux * wx) + std::fabs(uy * wy));
  if (dot < -bound) return Orientation::Positive;
  if (dot > bound) return Orientation::Negative;
  // Exact: the sixteen parts of the eight products, summed into an expansion e[0..n).
  const double terms[8][2] = {{a[0], b[0]}, {-a[0], p[0]}, {-p[0], b[0]}, {p[0], p[0]},
                              {a[1], b[1]}, {-a[1], p[1]}, {-p[1], b[1]}, {p[1], p[1]}};
  double e[17];
  int n = 0;
  for (const auto& t : terms) {
    const double hi = t[0] * t[1];
    const double lo = std::fma(t[0], t[1], -hi);
    for (double q : {hi, lo}) {
      // grow-expansion with zero elimination: add q to e (increasing magnitude, nonoverlapping)
      int m = 0;
      for (int i = 0; i < n; ++i) {
        double sum, err;
        two_sum(q, e[i], sum, err);
        q = sum;
        if (err != 0.0) e[m++] = err;
      }
      if (q != 0.0) e[m++] = q;
      n = m;
    }
  }
  if (n == 0) return Orientation::Zero;
  return e[n - 1] < 0 ? Orientation::Positive : Orientation::Negative;
}

}  // namespace evomesh
