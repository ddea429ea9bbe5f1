#include "common/laplace_motion.h"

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
// 2D Auto: LDLT up to 1e5 unknowns, CG with the multigrid V-cycle above (W5, 5.8e5 unknowns: the
// direct solve's analysis and factorisation took 20 s; bench/README.md has the measurement).
constexpr std::size_t kDirectLimit2d = 100000;
}  // namespace

template <>
MotionLinearSolver resolved_laplace_solver<2>(MotionLinearSolver solver, std::size_t n_unknowns) {
  if (solver != MotionLinearSolver::Auto) return solver;
  return n_unknowns <= kDirectLimit2d ? MotionLinearSolver::SparseCholesky : MotionLinearSolver::ConjugateGradientMultigrid;
}

template <>
MotionLinearSolver resolved_laplace_solver<3>(MotionLinearSolver solver, std::size_t) {
  return solver == MotionLinearSolver::Auto ? MotionLinearSolver::ConjugateGradientIncompleteCholesky : solver;
}

template <int Dim>
struct LaplaceMotion<Dim>::Impl {
  static constexpr int kNodes = Dim + 1;
  MotionTopology<Dim> topology;
  LaplaceMotionOptions options;
  SparseMotionSolver solver;
  std::vector<double> dirichlet_value;  // K_IB, by Dirichlet entry
  std::vector<Point3> reference;        // the points of the last update_geometry
  std::vector<Point3> moved;            // reference + displacement (iterations > 1)
  std::vector<double> tau, tau_moved;
  std::vector<double> rhs, x;
  bool factor_is_reference = false;  // the factorisation is that of update_geometry's tau
  // With an exchange (a part of a distributed mesh): per vertex slot, the work vectors of the
  // distributed CG, and each vertex's share of a dot product (1 / the parts holding it).
  MotionExchange* exchange = nullptr;
  std::vector<double> share, diagonal, b, xi;
  SharedCgWork work;

  // y = K x on the unknowns, summed over the parts (x and y per vertex slot).
  void product(const std::vector<double>& x, std::vector<double>& y) {
    const MotionTopology<Dim>& t = topology;
    const double* value = solver.values();
    for (std::size_t u = 0; u < t.n_unknowns(); ++u) {
      double sum = 0.0;
      for (int e = t.coupled_start[u]; e < t.coupled_start[u + 1]; ++e)
        sum += value[e] * x[static_cast<std::size_t>(t.unknown2vertex[static_cast<std::size_t>(t.coupled_unknown[static_cast<std::size_t>(e)])])];
      y[static_cast<std::size_t>(t.unknown2vertex[u])] = sum;
    }
    exchange->sum_shared(y.data(), y.size(), 1);
  }
  // Set up once per stage: the shares and the diagonal (of the current matrix).
  void prepare_shared() {
    const MotionTopology<Dim>& t = topology;
    const std::size_t n = t.n_vertices;
    share = dot_shares(t.unknown2vertex, n, *exchange);
    diagonal.assign(n, 0.0);
    b.assign(n, 0.0);
    xi.assign(n, 0.0);
    work.resize(n);
    const double* value = solver.values();
    for (std::size_t u = 0; u < t.n_unknowns(); ++u)
      for (int e = t.coupled_start[u]; e < t.coupled_start[u + 1]; ++e)
        if (t.coupled_unknown[static_cast<std::size_t>(e)] == static_cast<int>(u)) diagonal[static_cast<std::size_t>(t.unknown2vertex[u])] = value[e];
    exchange->sum_shared(diagonal.data(), n, 1);
  }
  // Component c of the displacement: K_II u_I = -K_IB u_B across the parts, from the current u_I.
  void solve_shared(std::vector<Point3>& u, std::size_t c, LinearMotionReport& report) {
    const MotionTopology<Dim>& t = topology;
    const std::size_t n = t.n_vertices;
    for (std::size_t k = 0; k < t.n_unknowns(); ++k) {
      double sum = 0.0;
      for (int e = t.dirichlet_start[k]; e < t.dirichlet_start[k + 1]; ++e)
        sum -= dirichlet_value[static_cast<std::size_t>(e)] * u[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])][c];
      b[static_cast<std::size_t>(t.unknown2vertex[k])] = sum;
      xi[static_cast<std::size_t>(t.unknown2vertex[k])] = u[static_cast<std::size_t>(t.unknown2vertex[k])][c];
    }
    exchange->sum_shared(b.data(), n, 1);
    const SharedCgResult result = shared_cg(
        t.unknown2vertex, 1, share, *exchange, b, xi, work, [&](const std::vector<double>& x, std::vector<double>& y) { product(x, y); },
        [&](const std::vector<double>& r, std::vector<double>& z) {
          for (int v : t.unknown2vertex) z[static_cast<std::size_t>(v)] = r[static_cast<std::size_t>(v)] / diagonal[static_cast<std::size_t>(v)];
        },
        options.tolerance, options.max_iterations);
    for (int v : t.unknown2vertex) u[static_cast<std::size_t>(v)][c] = xi[static_cast<std::size_t>(v)];
    report.cg_iterations = result.iterations;
    report.residual = std::max(report.residual, result.residual);
    report.converged = report.converged && result.residual <= options.tolerance;
  }

  // P1 stiffness on `points`, eq (5) tau per element (common/simplex.h has the element matrices).
  void assemble(const std::vector<Point3>& points, const std::vector<double>& element_tau) {
    const MotionTopology<Dim>& t = topology;
    double* value = solver.values();
    std::fill(value, value + t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_value.begin(), dirichlet_value.end(), 0.0);
    const Point3* p[kNodes];
    double k_element[kNodes][kNodes];
    for (std::size_t k = 0; k < t.n_elements(); ++k) {
      t.corners(points, k, p);
      EVOMESH_ASSERT_MSG(Simplex<Dim>::laplace_stiffness(p, element_tau[k], k_element),
                         "degenerate or inverted element " + std::to_string(t.elements[k]));
      t.add_element_matrix(k, k_element, value, dirichlet_value.data());
    }
  }

  void reference_tau() {
    if (options.variable_diffusivity)
      element_diffusivity(topology, reference, tau, exchange);
    else
      tau.assign(topology.n_elements(), 1.0);
  }
};

template <int Dim>
LaplaceMotion<Dim>::LaplaceMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const LaplaceMotionOptions& options,
                                  MotionExchange* exchange)
    : impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT(options.iterations >= 1);
  Impl& s = *impl_;
  s.options = options;
  s.exchange = exchange;
  s.topology = std::move(topology);
  // (across the parts: CG with the diagonal, whatever was asked)
  s.solver.set_pattern(s.topology.n_unknowns(), s.topology.coupled_start, s.topology.coupled_unknown,
                       exchange ? MotionLinearSolver::ConjugateGradientDiagonal : resolved_laplace_solver<Dim>(options.solver, s.topology.n_unknowns()), options.tolerance,
                       options.max_iterations);
  s.dirichlet_value.assign(s.topology.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(s.topology.n_unknowns(), 0.0);
  s.x.assign(s.topology.n_unknowns(), 0.0);
  update_geometry(points);
}

template <int Dim>
LaplaceMotion<Dim>::~LaplaceMotion() = default;
template <int Dim>
LaplaceMotion<Dim>::LaplaceMotion(LaplaceMotion&&) noexcept = default;
template <int Dim>
LaplaceMotion<Dim>& LaplaceMotion<Dim>::operator=(LaplaceMotion&&) noexcept = default;

template <int Dim>
const MotionTopology<Dim>& LaplaceMotion<Dim>::topology() const {
  return impl_->topology;
}

template <int Dim>
void LaplaceMotion<Dim>::update_geometry(const std::vector<Point3>& points) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(points.size() == s.topology.n_vertices);
  s.reference = points;
  s.reference_tau();
  s.assemble(s.reference, s.tau);
  if (s.exchange)
    s.prepare_shared();
  else
    s.solver.factorize();
  s.factor_is_reference = true;
}

template <int Dim>
LinearMotionReport LaplaceMotion<Dim>::solve(std::vector<Point3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology<Dim>& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = t.n_unknowns();
  report.solver = s.exchange ? MotionLinearSolver::ConjugateGradientDiagonal : resolved_laplace_solver<Dim>(s.options.solver, t.n_unknowns());
  if (t.n_unknowns() == 0 && !s.exchange) return report;  // (a part's CG is collective)
  // With tau = 1 the coefficients do not depend on the moved mesh: one solve is the answer.
  const int iterations = s.options.variable_diffusivity ? s.options.iterations : 1;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (iteration == 0 && !s.factor_is_reference) {
      s.assemble(s.reference, s.tau);
      if (s.exchange)
        s.prepare_shared();
      else
        s.solver.factorize();
      s.factor_is_reference = true;
    }
    report.residual = 0.0;
    for (std::size_t c = 0; c < static_cast<std::size_t>(Dim); ++c) {
      if (s.exchange) {
        s.solve_shared(displacement, c, report);
        continue;
      }
      t.component_system(s.dirichlet_value, displacement, c, s.rhs.data(), s.x.data());
      s.solver.solve(s.rhs.data(), s.x.data(), report);
      t.set_component(s.x.data(), c, displacement);
    }
    report.iterations = iteration + 1;
    if (iteration + 1 < iterations) {
      // Section 6's iteration: tau of eq (5) on the moved mesh, stiffness on the unmoved one.
      s.moved.resize(t.n_vertices);
      for (std::size_t v = 0; v < t.n_vertices; ++v)
        for (std::size_t c = 0; c < 3; ++c) s.moved[v][c] = s.reference[v][c] + displacement[v][c];
      element_diffusivity(t, s.moved, s.tau_moved, s.exchange);
      s.assemble(s.reference, s.tau_moved);
      if (s.exchange)
        s.prepare_shared();
      else
        s.solver.factorize();
      s.factor_is_reference = false;
    }
  }
  return report;
}

template class LaplaceMotion<2>;
template class LaplaceMotion<3>;

}  // namespace evomesh
