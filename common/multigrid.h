// CG preconditioned by smoothed aggregation multigrid: the solver of the large symmetric positive
// definite Laplacians in 2D (rho from the boundary, core2d/length_density.h; the Laplace movement
// scheme above 1e5 unknowns, core2d/laplace_motion.h through common/sparse_motion_solver.h).
//
// Smoothed aggregation (Vanek, Mandel, Brezina 1996) builds a hierarchy from the matrix alone:
//  - strength: j is a strong neighbour of i when |a_ij| >= theta sqrt(a_ii a_jj) (theta 0.08 on
//    the finest level, halved on each coarser one);
//  - aggregation (greedy, three passes): a node whose strong neighbours are all free becomes the root
//    of an aggregate with them; a free node then joins the aggregate of a strong neighbour from the
//    first pass; what is left makes aggregates with its free strong neighbours;
//  - prolongation: the tentative T (1 where node i belongs to aggregate k: the constants, the
//    Laplacian's near null space) smoothed by one damped Jacobi step, P = (I - omega D^-1 A) T with
//    omega = 4 / (3 rho), rho the Gershgorin bound of D^-1 A;
//  - coarse matrix A_c = P^T A P (Galerkin), until at most kCoarseSize unknowns, factorized (LDLT).
// One V-cycle (a forward Gauss-Seidel sweep before the coarse correction, a backward one after: the
// cycle is then a symmetric positive definite operator) preconditions CG. On the 2D Laplacian its
// iteration count hardly grows with the mesh size, unlike the diagonal's (sqrt of the condition
// number, ~ 1/h).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace evomesh {

inline constexpr Eigen::Index kMultigridCoarseSize = 1500;  // unknowns of the factorized coarsest level

/// The near null space of a matrix whose unknowns come in blocks of `block` consecutive ones (the
/// Dim displacement components of a vertex, interleaved): column c of `modes` is mode c at every
/// unknown. Empty: a scalar problem whose near null space is the constants.
struct NearNullSpace {
  int block = 1;
  Eigen::MatrixXd modes;
};

/// The rigid-body modes of linear elasticity at the nodes `points` (x, y[, z] each; dim unknowns per
/// node, interleaved), about the nodes' centroid and divided by their extent so that every mode is
/// of order one: 2D the two translations and the rotation (-y, x); 3D three translations and three
/// rotations. A rigid motion strains nothing, so K times each mode is zero up to the Dirichlet rows.
NearNullSpace rigid_body_modes(int dim, const std::vector<double>& points);

/// Smoothed aggregation for blocked unknowns with a given near null space (Vanek, Mandel, Brezina
/// 1996, section 3): the strength of node J for node I from the Frobenius norms of the blocks,
/// |A_IJ| >= theta sqrt(|A_II| |A_JJ|); the same three aggregation passes on the nodes; the tentative
/// prolongation T from a QR factorisation of each aggregate's rows of the modes (T's block the
/// orthonormal Q, the coarse modes the R; a mode that depends on the others there, a rotation seen
/// by a single node, is dropped, so coarse nodes have 1 to m unknowns); P = (I - omega D^-1 A) T.
/// `node_start` holds each node's first unknown (n_nodes + 1 entries); on return `coarse_start` and
/// `coarse_modes` describe the next level. Returns P.
Eigen::SparseMatrix<double, Eigen::ColMajor, int> block_prolongation(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a,
                                                                     const Eigen::VectorXd& inverse_diagonal, double theta,
                                                                     const std::vector<int>& node_start, const Eigen::MatrixXd& modes,
                                                                     std::vector<int>& coarse_start, Eigen::MatrixXd& coarse_modes);

/// omega = 4 / (3 rho) of the prolongation smoother, rho the Gershgorin bound of D^-1 A.
double smoothing_weight(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a, const Eigen::VectorXd& inverse_diagonal);

/// The greedy aggregation of the essay's three passes on a graph of n nodes in compressed rows
/// (node i's neighbours neighbour[start[i] .. start[i + 1]), entry k strong when strong[k]): the
/// aggregate of every node in `aggregate`, numbered from 0; returns their number.
int aggregate_nodes(Eigen::Index n, const int* start, const int* neighbour, const std::vector<char>& strong, std::vector<int>& aggregate);

/// The hierarchy of one matrix and its V-cycle (see the essay above).
class MultigridPreconditioner {
public:
  /// The scalar hierarchy (near null space: the constants) or, with `near_null_space` modes, the
  /// blocked one (elasticity: common/elastic_motion.h).
  bool setup(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a, const NearNullSpace& near_null_space = {}) {
    levels_.clear();
    levels_.reserve(25);  // no reallocation: a Level (Eigen matrices) would be copied, not moved
    levels_.push_back(Level{a, {}, {}, {}, {}, {}, {}});
    double theta = 0.08;
    const bool blocked = near_null_space.modes.size() > 0;
    std::vector<int> node_start;
    Eigen::MatrixXd modes;
    if (blocked) {
      const int b = near_null_space.block;
      if (b < 1 || a.rows() % b != 0 || near_null_space.modes.rows() != a.rows()) return false;
      node_start.resize(static_cast<std::size_t>(a.rows() / b) + 1);
      for (std::size_t i = 0; i < node_start.size(); ++i) node_start[i] = b * static_cast<int>(i);
      modes = near_null_space.modes;
    }
    while (levels_.back().a.rows() > kMultigridCoarseSize && levels_.size() < 25) {
      Level& fine = levels_.back();
      const Eigen::Index n = fine.a.rows();
      fine.inverse_diagonal.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double d = fine.a.coeff(i, i);
        if (!(d > 0.0)) return false;
        fine.inverse_diagonal[i] = 1.0 / d;
      }
      Eigen::SparseMatrix<double, Eigen::ColMajor, int> r;
      if (blocked) {
        std::vector<int> coarse_start;
        Eigen::MatrixXd coarse_modes;
        r = block_prolongation(fine.a, fine.inverse_diagonal, theta, node_start, modes, coarse_start, coarse_modes).transpose();
        node_start = std::move(coarse_start);
        modes = std::move(coarse_modes);
      } else {
        r = restriction(fine.a, fine.inverse_diagonal, theta);
      }
      if (r.rows() == 0 || r.rows() > (9 * n) / 10) break;  // coarsening stalled: factorize this level
      fine.p = r.transpose();
      Eigen::SparseMatrix<double, Eigen::ColMajor, int> ap = fine.a * fine.p;
      Eigen::SparseMatrix<double, Eigen::ColMajor, int> coarse = r * ap;
      fine.r = std::move(r);
      fine.x.resize(n);
      fine.b.resize(n);
      fine.residual.resize(n);
      levels_.push_back(Level{std::move(coarse), {}, {}, {}, {}, {}, {}});
      theta *= 0.5;
    }
    Level& last = levels_.back();
    last.x.resize(last.a.rows());
    last.b.resize(last.a.rows());
    coarse_.compute(last.a);
    return coarse_.info() == Eigen::Success;
  }

  std::size_t n_levels() const { return levels_.size(); }

  /// A new matrix on the pattern of the finest level's, its coarser levels kept: the smoother then
  /// works on `a` and the coarse correction on the old Galerkin matrices, which still make one
  /// symmetric positive definite V-cycle, a slightly weaker preconditioner of `a` (the movement
  /// stage's geometries differ by one sub-step). False (nothing changed) when there is no coarser
  /// level to keep, the pattern differs or a diagonal is not positive: set up again.
  bool refresh_finest(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a) {
    if (levels_.size() < 2) return false;
    Level& fine = levels_.front();
    if (a.rows() != fine.a.rows() || a.nonZeros() != fine.a.nonZeros() ||
        !std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), fine.a.innerIndexPtr()) ||
        !std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, fine.a.outerIndexPtr()))
      return false;
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!(a.coeff(i, i) > 0.0)) return false;
    std::copy(a.valuePtr(), a.valuePtr() + a.nonZeros(), fine.a.valuePtr());
    for (Eigen::Index i = 0; i < a.rows(); ++i) fine.inverse_diagonal[i] = 1.0 / fine.a.coeff(i, i);
    return true;
  }

  /// z = M^-1 r: one V-cycle from a zero guess.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    levels_.front().b = r;
    cycle(0);
    z = levels_.front().x;
  }

private:
  struct Level {
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> a;            // this level's matrix (column i holds row i: symmetric)
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> p, r;         // to and from the next coarser level (r = p^T); empty on the last
    Eigen::VectorXd inverse_diagonal;
    Eigen::VectorXd x, b, residual;
  };

  // The restriction R = P^T of the aggregation of a (see the essay above).
  static Eigen::SparseMatrix<double, Eigen::ColMajor, int> restriction(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a, const Eigen::VectorXd& inverse_diagonal, double theta) {
    const Eigen::Index n = a.rows();
    const int* start = a.outerIndexPtr();
    const int* row = a.innerIndexPtr();
    const double* value = a.valuePtr();
    std::vector<char> strong(static_cast<std::size_t>(a.nonZeros()), 0);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = start[i]; k < start[i + 1]; ++k) {
        const Eigen::Index j = row[k];
        strong[static_cast<std::size_t>(k)] = j != i && std::abs(value[k]) >= theta * std::sqrt(1.0 / (inverse_diagonal[i] * inverse_diagonal[j]));
      }
    std::vector<int> aggregate;
    const int n_aggregates = aggregate_nodes(n, start, row, strong, aggregate);
    // P = T - omega D^-1 A T, built as its transpose R = P^T in compressed columns: column i of R is
    // row i of P, whose entries sum -omega a_ij / a_ii over the aggregates of the neighbours j (plus 1
    // at i's own aggregate), so each column is assembled from column i of A alone.
    const double omega = smoothing_weight(a, inverse_diagonal);
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> r(n_aggregates, n);
    r.resizeNonZeros(a.nonZeros());
    int* r_start = r.outerIndexPtr();
    int* r_row = r.innerIndexPtr();
    double* r_value = r.valuePtr();
    std::vector<std::pair<int, double>> column;
    int nnz = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      r_start[i] = nnz;
      column.clear();
      for (int k = start[i]; k < start[i + 1]; ++k) {
        const double w = (row[k] == i ? 1.0 : 0.0) - omega * inverse_diagonal[i] * value[k];
        column.emplace_back(aggregate[static_cast<std::size_t>(row[k])], w);
      }
      std::sort(column.begin(), column.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (std::size_t c = 0; c < column.size(); ++c) {
        if (c > 0 && column[c].first == column[c - 1].first) {
          r_value[nnz - 1] += column[c].second;
        } else {
          r_row[nnz] = column[c].first;
          r_value[nnz] = column[c].second;
          ++nnz;
        }
      }
    }
    r_start[n] = nnz;
    r.resizeNonZeros(nnz);
    return r;
  }

  // Gauss-Seidel on level l, forward or backward: x_i <- (b_i - sum_{j != i} a_ij x_j) / a_ii, the
  // row of i read from its column (the matrix is symmetric), written as the correction
  // x_i += (b_i - sum_j a_ij x_j) / a_ii so that the inner loop has no branch.
  void gauss_seidel(Level& level, bool forward) {
    const Eigen::Index n = level.a.rows();
    const int* start = level.a.outerIndexPtr();
    const int* row = level.a.innerIndexPtr();
    const double* value = level.a.valuePtr();
    double* x = level.x.data();
    const double* b = level.b.data();
    const double* inverse_diagonal = level.inverse_diagonal.data();
    for (Eigen::Index step = 0; step < n; ++step) {
      const Eigen::Index i = forward ? step : n - 1 - step;
      double sum = b[i];
      for (int k = start[i]; k < start[i + 1]; ++k) sum -= value[k] * x[row[k]];
      x[i] += sum * inverse_diagonal[i];
    }
  }

  void cycle(std::size_t l) {
    Level& level = levels_[l];
    if (l + 1 == levels_.size()) {
      level.x = coarse_.solve(level.b);
      return;
    }
    level.x.setZero();
    gauss_seidel(level, true);
    level.residual.noalias() = level.a * level.x;
    level.residual = level.b - level.residual;
    Level& coarse = levels_[l + 1];
    coarse.b.noalias() = level.r * level.residual;
    cycle(l + 1);
    level.x.noalias() += level.p * coarse.x;
    gauss_seidel(level, false);
  }

  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Lower, Eigen::AMDOrdering<int>> coarse_;
};

struct MultigridCgResult {
  int iterations = 0;
  bool converged = true;
};

/// Preconditioned CG (Hestenes-Stiefel) with a hierarchy already set up for `a`: stops when |b - A x|
/// <= tolerance |b| (Eigen's rule), from the initial guess in x; max_iterations 0 means min(2 n, 1000).
MultigridCgResult multigrid_cg(MultigridPreconditioner& m, const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a,
                               const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations);

}  // namespace evomesh
