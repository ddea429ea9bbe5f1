#include "common/multigrid.h"

#include <algorithm>

namespace evomesh {

MultigridCgResult multigrid_cg(MultigridPreconditioner& m, const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a,
                               const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations) {
  MultigridCgResult result;
  const double b_norm = b.norm();
  if (max_iterations <= 0) max_iterations = static_cast<int>(std::min<Eigen::Index>(2 * a.rows(), 1000));
  if (b_norm == 0.0) {
    x.setZero();
    return result;
  }
  Eigen::VectorXd r = b - a * x, z(a.rows()), q(a.rows()), d(a.rows());
  if (r.norm() <= tolerance * b_norm) return result;
  m.apply(r, z);
  d = z;
  double rz = r.dot(z);
  for (int it = 1; it <= max_iterations; ++it) {
    q.noalias() = a * d;
    const double alpha = rz / d.dot(q);
    x += alpha * d;
    r -= alpha * q;
    result.iterations = it;
    if (r.norm() <= tolerance * b_norm) return result;
    m.apply(r, z);
    const double rz_next = r.dot(z);
    d = z + (rz_next / rz) * d;
    rz = rz_next;
  }
  result.converged = false;
  return result;
}

}  // namespace evomesh
