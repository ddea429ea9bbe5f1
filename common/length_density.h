// The dimension-free vocabulary of the length density function rho (paper section 3): where rho
// comes from, the options and report of the interior Laplace solve, and the sparse solver both
// dimensions use for it. The essay on rho and its Laplace problem is in core2d/length_density.h;
// core3d/length_density.h adds the 3D conventions.
#pragma once

#include <cstddef>
#include <vector>

namespace evomesh {

enum class DensitySource { Boundary, Uniform, Analytic, Field };

/// The linear solver of the interior Laplace problem (Eigen).
enum class LaplaceSolver {
  Auto,                                // 2D: SparseCholesky up to 1e5 unknowns, above it
                                       // ConjugateGradientMultigrid; 3D: ConjugateGradientDiagonal
                                       // (the fastest measured, see the .cpp)
  SparseCholesky,                      // SimplicialLDLT with AMD ordering: exact, memory grows fast in 3D
  ConjugateGradientIncompleteCholesky, // CG preconditioned by Eigen's IncompleteCholesky (IC(0))
  ConjugateGradientDiagonal,           // CG preconditioned by the diagonal (Jacobi)
  ConjugateGradientMultigrid,          // CG preconditioned by one V-cycle of smoothed aggregation
                                       // multigrid (iterations nearly independent of the size)
};

const char* to_string(LaplaceSolver solver);

struct LaplaceOptions {
  LaplaceSolver solver = LaplaceSolver::Auto;  // see LaplaceSolver
  double tolerance = 1e-10;  // CG: stop when |b - K x| <= tolerance |b| (a density needs no more)
  int max_iterations = 0;    // CG: iteration cap; 0 means Eigen's default, twice the unknowns
                             // (CG+multigrid: twice the unknowns, at most 1000)
};

/// What a Laplace solve did. A CG that stops before its tolerance is a value here, not an error:
/// rho is still written (clamped) and `converged` is false.
struct LaplaceReport {
  std::size_t n_unknowns = 0;    // interior vertices solved for (0: only boundary means were set)
  LaplaceSolver solver = LaplaceSolver::Auto;  // the solver used (Auto when there was nothing to solve)
  int iterations = 0;            // CG iterations; 0 for the direct solver
  double residual = 0.0;         // |b - K x| / |b| before clamping
  bool converged = true;         // false: CG hit max_iterations, or a factorization failed
  std::size_t n_clamped = 0;     // interior values that were outside [min, max] of the boundary
                                 // values by more than roundoff (1e-12 relative), now clamped
};

/// The eliminated system K_II x = rhs over the unknowns, symmetric, both triangles stored, in
/// compressed column storage: column c holds rows row_index[column_start[c] .. column_start[c+1]),
/// sorted, with the diagonal.
struct LaplaceSystem {
  std::size_t n = 0;
  std::vector<int> column_start;  // n + 1 entries
  std::vector<int> row_index;
  std::vector<double> value;
  std::vector<double> rhs;        // n entries
};

/// Solves `system` with the solver options ask for (`dimension` 2 or 3 decides Auto) and clamps the
/// solution to [low, high], the range of the Dirichlet values; `x` holds the initial guess (used by
/// CG) on entry and the clamped solution on exit.
LaplaceReport solve_laplace_system(const LaplaceSystem& system, std::vector<double>& x, double low, double high,
                                   const LaplaceOptions& options, int dimension);

}  // namespace evomesh
