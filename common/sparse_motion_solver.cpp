// The sparse solver of the movement schemes (see the header).
#include "common/sparse_motion_solver.h"

#include "common/error.h"
#include "common/multigrid.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace evomesh {

namespace {
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
}  // namespace

// Measured on 2 cores shared with other builds (load 3-6, so +-50%), Release, make_rectangle_mesh
// nx = ny = 700 (491,401 vertices, 980,000 triangles, 488,601 Laplace unknowns):
//   SparseCholesky (Laplace): AMD + symbolic analysis once per stage 1.4-2.3 s; numeric factorisation
//     per geometry 4-8 s (nnz(L) = 24 million); each solve of the two components 0.07-0.22 s.
//   CG + IncompleteCholesky, tolerance 1e-10, cold start: preconditioner 0.4 s, 472 iterations per
//     component, 10-11 s per solve. CG + diagonal: 1357 iterations, 9.5-12 s.
//   Elasticity (977,202 unknowns): SparseCholesky factorisation 80 s and 1.7 GB, solve 0.8 s;
//     CG + IncompleteCholesky 1004 iterations, 56 s, 0.86 GB.
// The movement stage solves several times per geometry (each refusal re-solves on the same mesh),
// which only the factorisation reuses, so the direct solver is the default (Auto) up to 1e5 unknowns;
// above, the 2D Laplace scheme takes CG with the multigrid V-cycle (common/multigrid.h), 4.8 s
// against LDLT's 13.6 s for the first solve on 5.8e5 unknowns (W5). CG with incomplete Cholesky or
// the diagonal is there for meshes whose factor does not fit in memory.
struct SparseMotionSolver::Impl {
  SparseMatrix matrix;
  MotionLinearSolver kind = MotionLinearSolver::SparseCholesky;
  double tolerance = 1e-10;
  int max_iterations = 0;
  bool factor_ok = false;
  bool fallback_ready = false;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
      cg_ic;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>
      cg_diagonal;
  MultigridPreconditioner multigrid;
  // The hierarchy is set up again only when CG needs it: a new geometry of the same pattern keeps
  // the coarse levels (MultigridPreconditioner::refresh_finest) until a solve takes more than twice
  // the iterations of the first solve after the last set-up, or fails to converge.
  bool rebuild = true;         // the next factorize sets the hierarchy up from scratch
  bool stale = false;          // the coarse levels are those of an earlier matrix
  int fresh_iterations = -1;   // CG iterations of the first solve after the last set-up

  int block = 0;                   // set_rigid_body_nodes: unknowns per node, 0 for a scalar system
  std::vector<double> node_points;  // their points

  bool setup_multigrid() {
    rebuild = false;
    stale = false;
    fresh_iterations = -1;
    if (block == 0) return multigrid.setup(matrix);
    return multigrid.setup(matrix, rigid_body_modes(block, node_points));
  }
};

SparseMotionSolver::SparseMotionSolver() : impl_(std::make_unique<Impl>()) {}
SparseMotionSolver::~SparseMotionSolver() = default;
SparseMotionSolver::SparseMotionSolver(SparseMotionSolver&&) noexcept = default;
SparseMotionSolver& SparseMotionSolver::operator=(SparseMotionSolver&&) noexcept = default;

void SparseMotionSolver::set_pattern(std::size_t n, const std::vector<int>& column_start,
                                     const std::vector<int>& row_index, MotionLinearSolver solver, double tolerance,
                                     int max_iterations) {
  EVOMESH_ASSERT(column_start.size() == n + 1);
  EVOMESH_ASSERT(static_cast<std::size_t>(column_start.back()) == row_index.size());
  EVOMESH_ASSERT(tolerance > 0.0);
  Impl& s = *impl_;
  s.kind = solver == MotionLinearSolver::Auto ? MotionLinearSolver::SparseCholesky : solver;
  s.tolerance = tolerance;
  s.max_iterations = max_iterations;
  s.factor_ok = false;
  s.fallback_ready = false;
  const Eigen::Index size = static_cast<Eigen::Index>(n);
  s.matrix = SparseMatrix(size, size);
  s.matrix.resizeNonZeros(static_cast<Eigen::Index>(row_index.size()));
  std::copy(column_start.begin(), column_start.end(), s.matrix.outerIndexPtr());
  std::copy(row_index.begin(), row_index.end(), s.matrix.innerIndexPtr());
  std::fill(s.matrix.valuePtr(), s.matrix.valuePtr() + row_index.size(), 0.0);
  if (n == 0) return;
  switch (s.kind) {
    case MotionLinearSolver::SparseCholesky: s.ldlt.analyzePattern(s.matrix); break;
    case MotionLinearSolver::ConjugateGradientIncompleteCholesky: s.cg_ic.analyzePattern(s.matrix); break;
    case MotionLinearSolver::ConjugateGradientMultigrid: break;  // the hierarchy depends on the values
    default: s.cg_diagonal.analyzePattern(s.matrix); break;
  }
}

void SparseMotionSolver::set_rigid_body_nodes(int block, std::vector<double> points) {
  EVOMESH_ASSERT(block == 2 || block == 3);
  EVOMESH_ASSERT(points.size() == static_cast<std::size_t>(impl_->matrix.rows()));
  impl_->block = block;
  impl_->node_points = std::move(points);
}

std::size_t SparseMotionSolver::n() const { return static_cast<std::size_t>(impl_->matrix.cols()); }

double* SparseMotionSolver::values() { return impl_->matrix.valuePtr(); }

bool SparseMotionSolver::factorize() {
  Impl& s = *impl_;
  s.fallback_ready = false;
  if (s.matrix.cols() == 0) return s.factor_ok = true;
  switch (s.kind) {
    case MotionLinearSolver::SparseCholesky:
      s.ldlt.factorize(s.matrix);
      s.factor_ok = s.ldlt.info() == Eigen::Success;
      break;
    case MotionLinearSolver::ConjugateGradientIncompleteCholesky:
      s.cg_ic.factorize(s.matrix);
      s.factor_ok = s.cg_ic.info() == Eigen::Success;
      break;
    case MotionLinearSolver::ConjugateGradientMultigrid:
      if (!s.rebuild && s.factor_ok && s.multigrid.refresh_finest(s.matrix)) {
        s.stale = true;
      } else {
        s.factor_ok = s.setup_multigrid();
      }
      break;
    default:
      s.cg_diagonal.factorize(s.matrix);
      s.factor_ok = s.cg_diagonal.info() == Eigen::Success;
      break;
  }
  return s.factor_ok;
}

namespace {
template <class Solver>
void run_cg(Solver& cg, double tolerance, int max_iterations, const Eigen::Map<const Eigen::VectorXd>& b,
            Eigen::Map<Eigen::VectorXd>& x, LinearMotionReport& report) {
  cg.setTolerance(tolerance);
  if (max_iterations > 0) cg.setMaxIterations(max_iterations);
  x = cg.solveWithGuess(b, Eigen::VectorXd(x));
  report.cg_iterations = static_cast<int>(cg.iterations());
  if (cg.info() != Eigen::Success) report.converged = false;
}
}  // namespace

void SparseMotionSolver::solve(const double* b_data, double* x_data, LinearMotionReport& report) {
  Impl& s = *impl_;
  const Eigen::Index n = s.matrix.cols();
  if (n == 0) return;
  const Eigen::Map<const Eigen::VectorXd> b(b_data, n);
  Eigen::Map<Eigen::VectorXd> x(x_data, n);
  const double b_norm = b.norm();
  if (b_norm == 0.0) {  // K positive definite: the solution is 0, exactly
    x.setZero();
    report.solver = s.kind;
    return;
  }
  MotionLinearSolver used = s.kind;
  if (!s.factor_ok) {  // not positive definite (a degenerate mesh): diagonal CG does what it can
    used = MotionLinearSolver::ConjugateGradientDiagonal;
    report.converged = false;
    if (!s.fallback_ready) {
      s.cg_diagonal.compute(s.matrix);
      s.fallback_ready = true;
    }
  }
  switch (used) {
    case MotionLinearSolver::SparseCholesky:
      x = s.ldlt.solve(b);
      report.cg_iterations = 0;
      break;
    case MotionLinearSolver::ConjugateGradientIncompleteCholesky:
      run_cg(s.cg_ic, s.tolerance, s.max_iterations, b, x, report);
      break;
    case MotionLinearSolver::ConjugateGradientMultigrid: {
      Eigen::VectorXd guess = x;
      MultigridCgResult r = multigrid_cg(s.multigrid, s.matrix, Eigen::VectorXd(b), guess, s.tolerance, s.max_iterations);
      if (s.stale && (!r.converged || r.iterations > 2 * s.fresh_iterations + 2)) {
        if (!r.converged) {  // the kept levels did not do: set up on this matrix and solve again
          guess = x;
          if (s.setup_multigrid()) r = multigrid_cg(s.multigrid, s.matrix, Eigen::VectorXd(b), guess, s.tolerance, s.max_iterations);
        } else {
          s.rebuild = true;  // the next geometry sets up from scratch
        }
      }
      if (s.fresh_iterations < 0) s.fresh_iterations = r.iterations;
      x = guess;
      report.cg_iterations = r.iterations;
      if (!r.converged) report.converged = false;
      break;
    }
    default: run_cg(s.cg_diagonal, s.tolerance, s.max_iterations, b, x, report); break;
  }
  report.solver = used;
  const double residual = (b - s.matrix * x).norm() / b_norm;
  if (!std::isfinite(residual)) report.converged = false;
  report.residual = std::max(report.residual, residual);
}

}  // namespace evomesh
