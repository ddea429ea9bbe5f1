#include "common/length_density.h"

#include "common/error.h"
#include "common/multigrid.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

namespace evomesh {

namespace detail {

std::string format_density_value(double value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

std::string format_density_point(const Point3& p, int dim) {
  std::string s = "(" + format_density_value(p[0]) + ", " + format_density_value(p[1]);
  if (dim == 3) s += ", " + format_density_value(p[2]);
  return s + ")";
}

void store_laplace_column(LaplaceSystem& system, std::size_t c, std::vector<std::pair<int, double>>& column, double rhs) {
  std::sort(column.begin(), column.end());
  std::size_t k = static_cast<std::size_t>(system.column_start[c]);
  for (const auto& [row, value] : column) {
    system.row_index[k] = row;
    system.value[k] = value;
    ++k;
  }
  system.rhs[c] = rhs;
}

void limit_gradation(std::vector<double>& rho, const std::vector<std::pair<int, int>>& edges, const std::vector<double>& length, double hgrad) {
  // The neighbours of each vertex (compressed rows), then Dijkstra from every vertex at once: the
  // smallest unsettled rho is final, and bounds its neighbours by rho + (G - 1) |ab|.
  const std::size_t n = rho.size();
  std::vector<int> start(n + 1, 0);
  for (const auto& [a, b] : edges) {
    ++start[static_cast<std::size_t>(a) + 1];
    ++start[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1), neighbour(static_cast<std::size_t>(start[n]));
  std::vector<double> edge_length(static_cast<std::size_t>(start[n]));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto [a, b] = edges[i];
    neighbour[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)])] = b;
    edge_length[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = length[i];
    neighbour[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)])] = a;
    edge_length[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = length[i];
  }
  const double slope = hgrad - 1.0;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;
  for (std::size_t v = 0; v < n; ++v)
    if (std::isfinite(rho[v]) && start[v] < start[v + 1]) front.emplace(rho[v], static_cast<int>(v));
  std::vector<std::uint8_t> settled(n, 0);
  while (!front.empty()) {
    const auto [r, v] = front.top();
    front.pop();
    const std::size_t sv = static_cast<std::size_t>(v);
    if (settled[sv] || r != rho[sv]) continue;
    settled[sv] = 1;
    for (int k = start[sv]; k < start[sv + 1]; ++k) {
      const std::size_t u = static_cast<std::size_t>(neighbour[static_cast<std::size_t>(k)]);
      const double bound = r + slope * edge_length[static_cast<std::size_t>(k)];
      if (!settled[u] && bound < rho[u]) {
        rho[u] = bound;
        front.emplace(bound, static_cast<int>(u));
      }
    }
  }
}

}  // namespace detail

const char* to_string(DensitySource source) {
  switch (source) {
    case DensitySource::Boundary: return "boundary";
    case DensitySource::Input: return "input";
    case DensitySource::Uniform: return "uniform";
    case DensitySource::Analytic: return "analytic";
    case DensitySource::Field: return "field";
    case DensitySource::Carried: return "carried";
  }
  return "?";
}

void validate_density_options(const LengthDensityOptions& options) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (options.source == DensitySource::Uniform && !(options.uniform_length > 0.0 && std::isfinite(options.uniform_length)))
    fail("the uniform size must be positive and finite, not " + detail::format_density_value(options.uniform_length));
  if (!(options.hmin >= 0.0 && std::isfinite(options.hmin))) fail("hmin must be >= 0 and finite, not " + detail::format_density_value(options.hmin));
  if (!(options.hmax > 0.0)) fail("hmax must be positive, not " + detail::format_density_value(options.hmax));
  if (options.hmax < options.hmin)
    fail("hmax " + detail::format_density_value(options.hmax) + " is below hmin " + detail::format_density_value(options.hmin));
  if (!(options.hgrad == 0.0 || (options.hgrad > 1.0 && std::isfinite(options.hgrad))))
    fail("hgrad must be above 1 (or 0 for none), not " + detail::format_density_value(options.hgrad));
  for (const auto& [tag, h] : options.tag_size)
    if (!(h > 0.0 && std::isfinite(h))) fail("the size of tag " + std::to_string(tag) + " must be positive and finite, not " + detail::format_density_value(h));
}

const char* to_string(LaplaceSolver solver) {
  switch (solver) {
    case LaplaceSolver::Auto: return "auto";
    case LaplaceSolver::SparseCholesky: return "sparse-cholesky";
    case LaplaceSolver::ConjugateGradientIncompleteCholesky: return "cg-incomplete-cholesky";
    case LaplaceSolver::ConjugateGradientDiagonal: return "cg-diagonal";
    case LaplaceSolver::ConjugateGradientMultigrid: return "cg-multigrid";
  }
  return "?";
}

// --- the shared solver -----------------------------------------------------------------------------

namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Auto, from measurements on 2 shared cores (Release; the whole compute_boundary_density call,
// assembly included; tolerance 1e-10; cold start):
//   2D rectangle 1e5 vertices: LDLT 0.5-0.9 s, CG+IC 0.8 s (282 it), CG+diagonal 0.65 s (1134 it)
//                5e5 vertices: LDLT 5.2 s, CG+IC 19 s (618 it), CG+diagonal 10.6 s (2498 it)
//                1e6 vertices: LDLT 13.6 s (1.3 GB peak), CG+diagonal 34 s (3496 it)
//   2D disk-in-duct (bench_evomesh rho-duct, CPU seconds):
//                1.2e4 unknowns: LDLT 0.07 s, CG+multigrid 0.06 s (12 it)
//                5.1e4 unknowns: LDLT 0.19 s, CG+multigrid 0.24 s (14 it)
//                1.4e5 unknowns: LDLT 1.17 s, CG+multigrid 0.86 s (12 it)
//                5.7e5 unknowns: LDLT 7.4-8.4 s, CG+multigrid 3.2-3.5 s (14 it)
//   3D box       1e5 vertices: LDLT 181 s, CG+IC 0.42 s (67 it), CG+diagonal 0.16 s (117 it)
//                1e6 vertices: CG+IC 8.2 s (134 it), CG+diagonal 5.0 s (241 it; 1.5 s assembly)
// In 2D the AMD-ordered factorization wins up to about 1e5 unknowns; beyond, its fill (n log n) and
// time (n^1.5) grow faster than multigrid's linear cost, whose iteration count stays flat. In 3D the
// fill grows like n^(4/3) and the diagonal preconditioner wins: Eigen's incomplete Cholesky halves the
// iterations, but its two triangular solves cost more than the iterations they save. It keeps the
// natural ordering (the mesh's own): with AMD ordering it was five times slower in 2D.
constexpr std::size_t kDirectLimit2d = 100000;  // unknowns: LDLT up to this, CG+multigrid above

LaplaceSolver choose_solver(LaplaceSolver asked, int dimension, std::size_t n) {
  if (asked != LaplaceSolver::Auto) return asked;
  if (dimension == 3) return LaplaceSolver::ConjugateGradientDiagonal;
  return n <= kDirectLimit2d ? LaplaceSolver::SparseCholesky : LaplaceSolver::ConjugateGradientMultigrid;
}

// The hierarchy, then preconditioned CG (common/multigrid.h).
bool run_multigrid_cg(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, const LaplaceOptions& options,
                      LaplaceReport& report) {
  MultigridPreconditioner m;
  if (!m.setup(a)) return false;
  const MultigridCgResult r = multigrid_cg(m, a, b, x, options.tolerance, options.max_iterations);
  report.iterations = r.iterations;
  report.converged = r.converged;
  return true;
}

template <class Solver>
bool run_cg(Solver& cg, const SparseMatrix& matrix, const Eigen::VectorXd& b, Eigen::VectorXd& x,
            const LaplaceOptions& options, LaplaceReport& report) {
  cg.setTolerance(options.tolerance);
  if (options.max_iterations > 0) cg.setMaxIterations(options.max_iterations);
  cg.compute(matrix);
  if (cg.info() != Eigen::Success) return false;
  x = cg.solveWithGuess(b, x);
  report.iterations = static_cast<int>(cg.iterations());
  report.converged = cg.info() == Eigen::Success;
  return true;
}

}  // namespace

LaplaceReport solve_laplace_system(const LaplaceSystem& system, std::vector<double>& x, double low, double high,
                                   const LaplaceOptions& options, int dimension) {
  EVOMESH_ASSERT(dimension == 2 || dimension == 3);
  EVOMESH_ASSERT(low <= high);
  EVOMESH_ASSERT(system.column_start.size() == system.n + 1 && system.rhs.size() == system.n && x.size() == system.n);
  EVOMESH_ASSERT(options.tolerance > 0.0);
  LaplaceReport report;
  report.n_unknowns = system.n;
  if (system.n == 0) return report;
  report.solver = choose_solver(options.solver, dimension, system.n);

  const Eigen::Index n = static_cast<Eigen::Index>(system.n);
  const Eigen::Index nnz = static_cast<Eigen::Index>(system.row_index.size());
  SparseMatrix matrix(n, n);
  matrix.resizeNonZeros(nnz);
  std::copy(system.column_start.begin(), system.column_start.end(), matrix.outerIndexPtr());
  std::copy(system.row_index.begin(), system.row_index.end(), matrix.innerIndexPtr());
  std::copy(system.value.begin(), system.value.end(), matrix.valuePtr());

  const Eigen::Map<const Eigen::VectorXd> b(system.rhs.data(), n);
  Eigen::VectorXd solution = Eigen::Map<const Eigen::VectorXd>(x.data(), n);

  if (report.solver == LaplaceSolver::SparseCholesky) {
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(matrix);
    if (ldlt.info() == Eigen::Success) solution = ldlt.solve(b);
    else report.solver = LaplaceSolver::ConjugateGradientDiagonal;  // not SPD: a degenerate mesh
  }
  if (report.solver == LaplaceSolver::ConjugateGradientMultigrid) {
    // A hierarchy that cannot be built (a zero diagonal, a singular coarse matrix): fall back.
    if (!run_multigrid_cg(matrix, b, solution, options, report)) report.solver = LaplaceSolver::ConjugateGradientDiagonal;
  }
  if (report.solver == LaplaceSolver::ConjugateGradientIncompleteCholesky) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
        cg;
    // An incomplete factorization can break down where the complete one would not: fall back.
    if (!run_cg(cg, matrix, b, solution, options, report)) report.solver = LaplaceSolver::ConjugateGradientDiagonal;
  }
  if (report.solver == LaplaceSolver::ConjugateGradientDiagonal) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
    if (!run_cg(cg, matrix, b, solution, options, report)) report.converged = false;
  }

  const double b_norm = b.norm();
  const double r_norm = (b - matrix * solution).norm();
  report.residual = b_norm > 0.0 ? r_norm / b_norm : r_norm;
  if (!std::isfinite(report.residual)) report.converged = false;
  // Values within roundoff of the range are clamped silently; only real overshoots are counted.
  const double roundoff = 1e-12 * std::max(std::abs(low), std::abs(high));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = solution[i];
    const double clamped = std::isnan(r) ? 0.5 * (low + high) : std::clamp(r, low, high);
    if (std::isnan(r) || std::abs(r - clamped) > roundoff) ++report.n_clamped;
    x[static_cast<std::size_t>(i)] = clamped;
  }
  return report;
}

}  // namespace evomesh
