#include "common/elastic_motion.h"

#include "common/error.h"
#include "common/motion_exchange.h"
#include "common/shared_cg.h"
#include "common/sparse_motion_solver.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace evomesh {

namespace {
// 2D Auto: LDLT up to 1e5 unknowns (5e4 vertices), CG with the rigid-body multigrid above (W4 at
// 1.1e6 triangles: the LDLT of 2.3e6 unknowns took 64 s and 2 GB; bench/README.md).
constexpr std::size_t kElasticDirectLimit2d = 100000;
}  // namespace

template <>
MotionLinearSolver resolved_elastic_solver<2>(MotionLinearSolver solver, std::size_t n_unknowns) {
  if (solver != MotionLinearSolver::Auto) return solver;
  return n_unknowns <= kElasticDirectLimit2d ? MotionLinearSolver::SparseCholesky : MotionLinearSolver::ConjugateGradientMultigrid;
}

template <>
MotionLinearSolver resolved_elastic_solver<3>(MotionLinearSolver solver, std::size_t) {
  return solver == MotionLinearSolver::Auto ? MotionLinearSolver::ConjugateGradientIncompleteCholesky : solver;
}

template <int Dim>
struct ElasticMotion<Dim>::Impl {
  static constexpr int kNodes = Dim + 1;
  static constexpr int kBlock = Dim * Dim;
  MotionTopology<Dim> topology;
  ElasticMotionOptions options;
  double lambda = 0.0;  // lambda / mu (mu = 1)
  SparseMotionSolver solver;
  std::vector<double> dirichlet_block;  // Dim^2 per Dirichlet entry: K_IB blocks, row-major (a, c)
  std::vector<double> tau;
  std::vector<double> rhs, x;  // Dim per unknown, interleaved
  MotionLinearSolver kind = MotionLinearSolver::Auto;  // resolved
  // With an exchange (a part of a distributed mesh): CG across the parts preconditioned by the
  // inverse of each vertex's Dim x Dim diagonal block (summed over the parts holding it); the work
  // vectors per vertex slot, Dim values each; a vertex's share of a dot product is 1 / its holders.
  MotionExchange* exchange = nullptr;
  std::vector<double> share, block_inverse, b, xi;
  SharedCgWork work;

  // The value index of K[Dim r + a][Dim u + c] for coupled entry e of row r: column Dim r + a of the
  // (symmetric) matrix holds, for each coupled entry of row r in order, the rows Dim u .. Dim u + Dim - 1.
  std::size_t value_index(std::size_t r, int e, int a, int c) const {
    const int start = topology.coupled_start[r];
    const int m = topology.coupled_start[r + 1] - start;
    return static_cast<std::size_t>(kBlock * start + Dim * m * a + Dim * (e - start) + c);
  }

  // y = K x on the unknowns, summed over the parts.
  void product(const std::vector<double>& x, std::vector<double>& y) {
    const MotionTopology<Dim>& t = topology;
    const double* value = solver.values();
    for (std::size_t u = 0; u < t.n_unknowns(); ++u) {
      double sum[Dim] = {};
      for (int e = t.coupled_start[u]; e < t.coupled_start[u + 1]; ++e) {
        const double* xc = &x[Dim * static_cast<std::size_t>(t.unknown2vertex[static_cast<std::size_t>(t.coupled_unknown[static_cast<std::size_t>(e)])])];
        for (int a = 0; a < Dim; ++a)
          for (int c = 0; c < Dim; ++c) sum[a] += value[value_index(u, e, a, c)] * xc[c];
      }
      double* yu = &y[Dim * static_cast<std::size_t>(t.unknown2vertex[u])];
      for (int a = 0; a < Dim; ++a) yu[a] = sum[a];
    }
    exchange->sum_shared(y.data(), t.n_vertices, Dim);
  }
  // z = the block-diagonal preconditioner applied to r.
  void precondition(const std::vector<double>& r, std::vector<double>& z) const {
    for (int v : topology.unknown2vertex) {
      const std::size_t i = static_cast<std::size_t>(v);
      const double* m = &block_inverse[kBlock * i];
      for (int a = 0; a < Dim; ++a) {
        double sum = 0.0;
        for (int c = 0; c < Dim; ++c) sum += m[Dim * a + c] * r[Dim * i + static_cast<std::size_t>(c)];
        z[Dim * i + static_cast<std::size_t>(a)] = sum;
      }
    }
  }
  // Once per geometry: the shares and the inverted diagonal blocks of the whole mesh's matrix.
  void prepare_shared() {
    const MotionTopology<Dim>& t = topology;
    const std::size_t n = t.n_vertices;
    share = dot_shares(t.unknown2vertex, n, *exchange);
    block_inverse.assign(kBlock * n, 0.0);
    b.assign(Dim * n, 0.0);
    xi.assign(Dim * n, 0.0);
    work.resize(Dim * n);
    const double* value = solver.values();
    for (std::size_t u = 0; u < t.n_unknowns(); ++u)
      for (int e = t.coupled_start[u]; e < t.coupled_start[u + 1]; ++e)
        if (t.coupled_unknown[static_cast<std::size_t>(e)] == static_cast<int>(u))
          for (int a = 0; a < Dim; ++a)
            for (int c = 0; c < Dim; ++c)
              block_inverse[kBlock * static_cast<std::size_t>(t.unknown2vertex[u]) + static_cast<std::size_t>(Dim * a + c)] = value[value_index(u, e, a, c)];
    exchange->sum_shared(block_inverse.data(), n, kBlock);
    for (int v : t.unknown2vertex) invert_block(&block_inverse[kBlock * static_cast<std::size_t>(v)]);
  }
  // The inverse of a symmetric positive definite Dim x Dim block, in place (its adjugate over the
  // determinant).
  static void invert_block(double* m) {
    if constexpr (Dim == 2) {
      const double det = m[0] * m[3] - m[1] * m[2];
      const double a = m[0];
      m[0] = m[3] / det;
      m[3] = a / det;
      m[1] = -m[1] / det;
      m[2] = -m[2] / det;
    } else {
      double inv[9];
      inv[0] = m[4] * m[8] - m[5] * m[7];
      inv[1] = m[2] * m[7] - m[1] * m[8];
      inv[2] = m[1] * m[5] - m[2] * m[4];
      inv[3] = m[5] * m[6] - m[3] * m[8];
      inv[4] = m[0] * m[8] - m[2] * m[6];
      inv[5] = m[2] * m[3] - m[0] * m[5];
      inv[6] = m[3] * m[7] - m[4] * m[6];
      inv[7] = m[1] * m[6] - m[0] * m[7];
      inv[8] = m[0] * m[4] - m[1] * m[3];
      const double det = m[0] * inv[0] + m[1] * inv[3] + m[2] * inv[6];
      for (int k = 0; k < 9; ++k) m[k] = inv[k] / det;
    }
  }
  // K_II u_I = -K_IB u_B of the whole mesh across the parts, from the current u_I (rhs: this
  // part's -K_IB u_B, interleaved by unknown).
  void solve_shared(std::vector<Point3>& u, LinearMotionReport& report) {
    const MotionTopology<Dim>& t = topology;
    const std::size_t n = t.n_vertices;
    std::fill(b.begin(), b.end(), 0.0);
    for (std::size_t k = 0; k < t.n_unknowns(); ++k) {
      const std::size_t v = static_cast<std::size_t>(t.unknown2vertex[k]);
      for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) {
        b[Dim * v + a] = rhs[Dim * k + a];
        xi[Dim * v + a] = u[v][a];
      }
    }
    exchange->sum_shared(b.data(), n, Dim);
    const SharedCgResult result = shared_cg(
        t.unknown2vertex, Dim, share, *exchange, b, xi, work, [&](const std::vector<double>& x, std::vector<double>& y) { product(x, y); },
        [&](const std::vector<double>& r, std::vector<double>& z) { precondition(r, z); }, options.tolerance, options.max_iterations);
    for (std::size_t k = 0; k < t.n_unknowns(); ++k) {
      const std::size_t v = static_cast<std::size_t>(t.unknown2vertex[k]);
      for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) x[Dim * k + a] = xi[Dim * v + a];
    }
    report.cg_iterations = result.iterations;
    report.residual = result.residual;
    report.converged = result.residual <= options.tolerance;
  }

  void assemble(const std::vector<Point3>& points) {
    const MotionTopology<Dim>& t = topology;
    double* value = solver.values();
    std::fill(value, value + kBlock * t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_block.begin(), dirichlet_block.end(), 0.0);
    const Point3* p[kNodes];
    double block[kNodes][kNodes][kBlock];
    for (std::size_t k = 0; k < t.n_elements(); ++k) {
      t.corners(points, k, p);
      EVOMESH_ASSERT_MSG(Simplex<Dim>::elastic_stiffness(p, tau[k], lambda, block),
                         "degenerate or inverted element " + std::to_string(t.elements[k]));
      const int* entry = &t.element2entry[kNodes * kNodes * k];
      for (int i = 0; i < kNodes; ++i) {
        if (entry[kNodes * i] == -1) continue;
        const std::size_t r = static_cast<std::size_t>(t.vertex2unknown[static_cast<std::size_t>(t.element2vertex[kNodes * k + static_cast<std::size_t>(i)])]);
        for (int j = 0; j < kNodes; ++j) {
          const int e = entry[kNodes * i + j];
          if (e >= 0) {
            for (int a = 0; a < Dim; ++a)
              for (int c = 0; c < Dim; ++c) value[value_index(r, e, a, c)] += block[i][j][Dim * a + c];
          } else {
            double* d = &dirichlet_block[kBlock * static_cast<std::size_t>(-2 - e)];
            for (int q = 0; q < kBlock; ++q) d[q] += block[i][j][q];
          }
        }
      }
    }
  }
};

template <int Dim>
ElasticMotion<Dim>::ElasticMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const ElasticMotionOptions& options,
                                  MotionExchange* exchange)
    : impl_(std::make_unique<Impl>()) {
  constexpr int kBlock = Impl::kBlock;
  Impl& s = *impl_;
  s.options = options;
  s.exchange = exchange;
  s.lambda = lame_ratio(options.poisson_ratio);
  s.topology = std::move(topology);
  const MotionTopology<Dim>& t = s.topology;
  const std::size_t n = t.n_unknowns();
  std::vector<int> column_start(Dim * n + 1, 0), row_index(kBlock * t.coupled_unknown.size());
  for (std::size_t r = 0; r < n; ++r) {
    const int start = t.coupled_start[r], end = t.coupled_start[r + 1];
    for (int a = 0; a < Dim; ++a) {
      std::size_t position = s.value_index(r, start, a, 0);
      for (int e = start; e < end; ++e) {
        const int u = t.coupled_unknown[static_cast<std::size_t>(e)];
        for (int c = 0; c < Dim; ++c) row_index[position++] = Dim * u + c;
      }
      column_start[Dim * r + static_cast<std::size_t>(a) + 1] = static_cast<int>(position);
    }
  }
  // (across the parts: CG with the block diagonal, whatever was asked)
  s.kind = exchange ? MotionLinearSolver::ConjugateGradientDiagonal : resolved_elastic_solver<Dim>(options.solver, Dim * n);
  s.solver.set_pattern(Dim * n, column_start, row_index, s.kind, options.tolerance, options.max_iterations);
  s.dirichlet_block.assign(kBlock * t.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(Dim * n, 0.0);
  s.x.assign(Dim * n, 0.0);
  update_geometry(points);
}

template <int Dim>
ElasticMotion<Dim>::~ElasticMotion() = default;
template <int Dim>
ElasticMotion<Dim>::ElasticMotion(ElasticMotion&&) noexcept = default;
template <int Dim>
ElasticMotion<Dim>& ElasticMotion<Dim>::operator=(ElasticMotion&&) noexcept = default;

template <int Dim>
const MotionTopology<Dim>& ElasticMotion<Dim>::topology() const {
  return impl_->topology;
}

template <int Dim>
void ElasticMotion<Dim>::update_geometry(const std::vector<Point3>& points) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(points.size() == s.topology.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(s.topology, points, s.tau, s.exchange);
  else
    s.tau.assign(s.topology.n_elements(), 1.0);
  s.assemble(points);
  if (s.exchange) {
    s.prepare_shared();
    return;
  }
  if (s.kind == MotionLinearSolver::ConjugateGradientMultigrid) {  // the rigid-body modes of this geometry
    std::vector<double> nodes(Dim * s.topology.n_unknowns());
    for (std::size_t r = 0; r < s.topology.n_unknowns(); ++r)
      for (std::size_t c = 0; c < static_cast<std::size_t>(Dim); ++c) nodes[Dim * r + c] = points[static_cast<std::size_t>(s.topology.unknown2vertex[r])][c];
    s.solver.set_rigid_body_nodes(Dim, std::move(nodes));
  }
  s.solver.factorize();
}

template <int Dim>
LinearMotionReport ElasticMotion<Dim>::solve(std::vector<Point3>& displacement) {
  constexpr int kBlock = Impl::kBlock;
  Impl& s = *impl_;
  const MotionTopology<Dim>& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = Dim * t.n_unknowns();
  report.solver = s.kind;
  if (t.n_unknowns() == 0 && !s.exchange) return report;  // (a part's CG is collective)
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double b[Dim] = {};
    for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e) {
      const Point3& ub = displacement[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])];
      const double* block = &s.dirichlet_block[kBlock * static_cast<std::size_t>(e)];
      for (int a = 0; a < Dim; ++a) {
        double force = block[Dim * a] * ub[0];
        for (int c = 1; c < Dim; ++c) force += block[Dim * a + c] * ub[static_cast<std::size_t>(c)];
        b[a] -= force;
      }
    }
    const Point3& guess = displacement[static_cast<std::size_t>(t.unknown2vertex[r])];
    for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) {
      s.rhs[Dim * r + a] = b[a];
      s.x[Dim * r + a] = guess[a];
    }
  }
  if (s.exchange)
    s.solve_shared(displacement, report);
  else
    s.solver.solve(s.rhs.data(), s.x.data(), report);
  report.iterations = 1;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    Point3& d = displacement[static_cast<std::size_t>(t.unknown2vertex[r])];
    d = {0, 0, 0};
    for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) d[a] = s.x[Dim * r + a];
  }
  return report;
}

template class ElasticMotion<2>;
template class ElasticMotion<3>;

}  // namespace evomesh
