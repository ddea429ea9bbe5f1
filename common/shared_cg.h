// Preconditioned conjugate gradients on the system of a whole distributed mesh, run by each part on
// its own vertices (common/motion_exchange.h): the Laplace (eq 5) and elastic (eqs 6-9) movements
// of a part use it. Vectors are per vertex slot with `stride` values each (1 for Laplace's
// components one at a time, Dim for elasticity's interleaved ones); only the slots of `unknowns`
// are read or written. The caller's product sums K x over the parts (so every copy of a shared
// vertex holds the whole mesh's row), its preconditioner is local (a diagonal or block diagonal
// already summed); the dot products count each shared vertex once (`share` = 1 / the parts holding
// it) and are added by the exchange, so every part takes the same steps. Collective.
#pragma once

#include "common/motion_exchange.h"

#include <cmath>
#include <cstddef>
#include <vector>

namespace evomesh {

struct SharedCgWork {
  std::vector<double> r, z, p, q;  // per vertex slot, stride values each
  void resize(std::size_t n) {
    for (std::vector<double>* w : {&r, &z, &p, &q}) w->assign(n, 0.0);
  }
};

struct SharedCgResult {
  int iterations = 0;
  double residual = 0.0;  // |b - K x| / |b| at the end (0 when b = 0)
};

/// Each unknown vertex's share of a dot product: 1 / the parts holding it (0 elsewhere), for n slots.
inline std::vector<double> dot_shares(const std::vector<int>& unknowns, std::size_t n, MotionExchange& exchange) {
  std::vector<double> share(n, 0.0);
  for (int v : unknowns) share[static_cast<std::size_t>(v)] = 1.0;
  exchange.sum_shared(share.data(), n, 1);
  for (int v : unknowns) share[static_cast<std::size_t>(v)] = 1.0 / share[static_cast<std::size_t>(v)];
  return share;
}

inline double shared_dot(const std::vector<int>& unknowns, std::size_t stride, const std::vector<double>& share, MotionExchange& exchange,
                         const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (int v : unknowns) {
    const std::size_t i = static_cast<std::size_t>(v);
    double local = 0.0;
    for (std::size_t k = 0; k < stride; ++k) local += a[stride * i + k] * b[stride * i + k];
    sum += share[i] * local;
  }
  return exchange.sum(sum);
}

/// Solves K x = b from the x given, to the relative residual `tolerance` or `max_iterations`
/// iterations (0: twice the whole mesh's unknowns, plus 10). product(x, y): y = K x summed over the
/// parts; precondition(r, z): z = M^-1 r on the unknowns.
template <class Product, class Precondition>
SharedCgResult shared_cg(const std::vector<int>& unknowns, std::size_t stride, const std::vector<double>& share, MotionExchange& exchange,
                         const std::vector<double>& b, std::vector<double>& x, SharedCgWork& w, Product&& product,
                         Precondition&& precondition, double tolerance, int max_iterations) {
  const int cap = max_iterations > 0 ? max_iterations : static_cast<int>(2 * exchange.sum(static_cast<double>(stride * unknowns.size())) + 10);
  const auto dot = [&](const std::vector<double>& u, const std::vector<double>& v) { return shared_dot(unknowns, stride, share, exchange, u, v); };
  const auto each = [&](auto&& f) {
    for (int v : unknowns)
      for (std::size_t k = 0; k < stride; ++k) f(stride * static_cast<std::size_t>(v) + k);
  };
  product(x, w.q);
  each([&](std::size_t i) { w.r[i] = b[i] - w.q[i]; });
  const double norm_b = std::sqrt(dot(b, b));
  SharedCgResult out;
  out.residual = norm_b > 0.0 ? std::sqrt(dot(w.r, w.r)) / norm_b : 0.0;
  precondition(w.r, w.z);
  each([&](std::size_t i) { w.p[i] = w.z[i]; });
  double rz = dot(w.r, w.z);
  while (out.residual > tolerance && out.iterations < cap) {
    product(w.p, w.q);
    const double alpha = rz / dot(w.p, w.q);
    each([&](std::size_t i) {
      x[i] += alpha * w.p[i];
      w.r[i] -= alpha * w.q[i];
    });
    out.residual = std::sqrt(dot(w.r, w.r)) / norm_b;
    precondition(w.r, w.z);
    const double rz_next = dot(w.r, w.z);
    const double beta = rz_next / rz;
    rz = rz_next;
    each([&](std::size_t i) { w.p[i] = w.z[i] + beta * w.p[i]; });
    ++out.iterations;
  }
  return out;
}

}  // namespace evomesh
