// The sparse symmetric positive definite solver of the Laplace and elastic movement schemes (paper
// section 6), in 2D and 3D: a matrix whose pattern is fixed for a movement stage, analysed once
// (fill-reducing ordering), refactorised once per geometry, solved for any number of right-hand
// sides. The movement stage re-solves on one geometry after every halving of its step (section 8),
// which only a kept factorisation makes cheap; core2d/laplace_motion.h has the measured costs that
// make the direct solver the default.
#pragma once

#include "common/motion_common.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace evomesh {

/// Full (both triangles) compressed column storage with sorted rows.
class SparseMotionSolver {
public:
  SparseMotionSolver();
  ~SparseMotionSolver();
  SparseMotionSolver(SparseMotionSolver&&) noexcept;
  SparseMotionSolver& operator=(SparseMotionSolver&&) noexcept;

  /// Sets the pattern (n columns; column c holds rows row_index[column_start[c] .. column_start[c+1]))
  /// and analyses it. tolerance and max_iterations are CG's (relative residual; 0: Eigen's default).
  void set_pattern(std::size_t n, const std::vector<int>& column_start, const std::vector<int>& row_index,
                   MotionLinearSolver solver, double tolerance, int max_iterations);
  std::size_t n() const;
  /// ConjugateGradientMultigrid on a blocked system (elasticity): the nodes' points, block values
  /// each (x, y[, z]), from which the next set-up of the hierarchy takes the rigid-body modes
  /// (common/multigrid.h). Without them the hierarchy is the scalar one.
  void set_rigid_body_nodes(int block, std::vector<double> points);
  /// The values, in the order of the pattern: write them, then factorize().
  double* values();
  /// Factorises (direct) or prepares the preconditioner (CG). Returns false when it fails (the
  /// matrix is not positive definite); the next solve then falls back to diagonal CG.
  bool factorize();
  /// Solves K x = b for one right-hand side; x holds the first guess (used by CG) on entry. Updates
  /// report.cg_iterations, residual (max with its current value), converged, solver.
  void solve(const double* b, double* x, LinearMotionReport& report);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evomesh
