#include "common/multigrid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh {

double smoothing_weight(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a, const Eigen::VectorXd& inverse_diagonal) {
  const int* start = a.outerIndexPtr();
  const double* value = a.valuePtr();
  double rho = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    double sum = 0.0;
    for (int k = start[i]; k < start[i + 1]; ++k) sum += std::abs(value[k]);
    rho = std::max(rho, sum * inverse_diagonal[i]);
  }
  return 4.0 / (3.0 * rho);
}

int aggregate_nodes(Eigen::Index n, const int* start, const int* neighbour, const std::vector<char>& strong, std::vector<int>& aggregate) {
  constexpr int kFree = -1;
  aggregate.assign(static_cast<std::size_t>(n), kFree);
  int n_aggregates = 0;
  for (Eigen::Index i = 0; i < n; ++i) {  // pass 1: roots whose strong neighbours are all free
    if (aggregate[static_cast<std::size_t>(i)] != kFree) continue;
    bool all_free = true, any = false;
    for (int k = start[i]; k < start[i + 1] && all_free; ++k)
      if (strong[static_cast<std::size_t>(k)]) {
        any = true;
        all_free = aggregate[static_cast<std::size_t>(neighbour[k])] == kFree;
      }
    if (!all_free || !any) continue;
    aggregate[static_cast<std::size_t>(i)] = n_aggregates;
    for (int k = start[i]; k < start[i + 1]; ++k)
      if (strong[static_cast<std::size_t>(k)]) aggregate[static_cast<std::size_t>(neighbour[k])] = n_aggregates;
    ++n_aggregates;
  }
  const std::vector<int> first_pass = aggregate;
  for (Eigen::Index i = 0; i < n; ++i) {  // pass 2: join a strong neighbour's first-pass aggregate
    if (aggregate[static_cast<std::size_t>(i)] != kFree) continue;
    for (int k = start[i]; k < start[i + 1]; ++k)
      if (strong[static_cast<std::size_t>(k)] && first_pass[static_cast<std::size_t>(neighbour[k])] != kFree) {
        aggregate[static_cast<std::size_t>(i)] = first_pass[static_cast<std::size_t>(neighbour[k])];
        break;
      }
  }
  for (Eigen::Index i = 0; i < n; ++i) {  // pass 3: the rest, with their free strong neighbours
    if (aggregate[static_cast<std::size_t>(i)] != kFree) continue;
    aggregate[static_cast<std::size_t>(i)] = n_aggregates;
    for (int k = start[i]; k < start[i + 1]; ++k)
      if (strong[static_cast<std::size_t>(k)] && aggregate[static_cast<std::size_t>(neighbour[k])] == kFree)
        aggregate[static_cast<std::size_t>(neighbour[k])] = n_aggregates;
    ++n_aggregates;
  }
  return n_aggregates;
}

Eigen::SparseMatrix<double, Eigen::ColMajor, int> block_prolongation(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a,
                                                                     const Eigen::VectorXd& inverse_diagonal, double theta,
                                                                     const std::vector<int>& node_start, const Eigen::MatrixXd& modes,
                                                                     std::vector<int>& coarse_start, Eigen::MatrixXd& coarse_modes) {
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  const Eigen::Index n = a.rows();
  const Eigen::Index n_nodes = static_cast<Eigen::Index>(node_start.size()) - 1;
  const Eigen::Index m = modes.cols();
  const int* start = a.outerIndexPtr();
  const int* row = a.innerIndexPtr();
  const double* value = a.valuePtr();
  std::vector<int> node_of(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n_nodes; ++i)
    for (int d = node_start[static_cast<std::size_t>(i)]; d < node_start[static_cast<std::size_t>(i) + 1]; ++d) node_of[static_cast<std::size_t>(d)] = static_cast<int>(i);

  // The node graph: |A_IJ|_F^2 gathered over the columns of node I (the matrix is symmetric).
  std::vector<double> norm2(static_cast<std::size_t>(n_nodes), 0.0), diagonal(static_cast<std::size_t>(n_nodes), 0.0);
  std::vector<int> touched, graph_start(1, 0), graph, seen(static_cast<std::size_t>(n_nodes), -1);  // seen[j] == i: in touched
  std::vector<double> graph_norm;
  for (Eigen::Index i = 0; i < n_nodes; ++i) {
    touched.clear();
    for (int d = node_start[static_cast<std::size_t>(i)]; d < node_start[static_cast<std::size_t>(i) + 1]; ++d)
      for (int k = start[d]; k < start[d + 1]; ++k) {
        const std::size_t j = static_cast<std::size_t>(node_of[static_cast<std::size_t>(row[k])]);
        if (seen[j] != static_cast<int>(i)) {
          seen[j] = static_cast<int>(i);
          touched.push_back(static_cast<int>(j));
        }
        norm2[j] += value[k] * value[k];
      }
    std::sort(touched.begin(), touched.end());
    for (int j : touched) {
      if (j == static_cast<int>(i)) {
        diagonal[static_cast<std::size_t>(i)] = std::sqrt(norm2[static_cast<std::size_t>(j)]);
      } else {
        graph.push_back(j);
        graph_norm.push_back(std::sqrt(norm2[static_cast<std::size_t>(j)]));
      }
      norm2[static_cast<std::size_t>(j)] = 0.0;
    }
    graph_start.push_back(static_cast<int>(graph.size()));
  }
  std::vector<char> strong(graph.size(), 0);
  for (Eigen::Index i = 0; i < n_nodes; ++i)
    for (int k = graph_start[static_cast<std::size_t>(i)]; k < graph_start[static_cast<std::size_t>(i) + 1]; ++k)
      strong[static_cast<std::size_t>(k)] =
          graph_norm[static_cast<std::size_t>(k)] >= theta * std::sqrt(diagonal[static_cast<std::size_t>(i)] * diagonal[static_cast<std::size_t>(graph[static_cast<std::size_t>(k)])]);
  std::vector<int> aggregate;
  const int n_aggregates = aggregate_nodes(n_nodes, graph_start.data(), graph.data(), strong, aggregate);

  // The nodes of each aggregate, in node order.
  std::vector<int> member_start(static_cast<std::size_t>(n_aggregates) + 1, 0), member(static_cast<std::size_t>(n_nodes));
  for (int g : aggregate) ++member_start[static_cast<std::size_t>(g) + 1];
  for (std::size_t g = 0; g < static_cast<std::size_t>(n_aggregates); ++g) member_start[g + 1] += member_start[g];
  {
    std::vector<int> fill(member_start.begin(), member_start.end() - 1);
    for (Eigen::Index i = 0; i < n_nodes; ++i) member[static_cast<std::size_t>(fill[static_cast<std::size_t>(aggregate[static_cast<std::size_t>(i)])]++)] = static_cast<int>(i);
  }

  // T and the coarse modes, aggregate by aggregate: modified Gram-Schmidt (twice) on the modes' rows.
  std::vector<Eigen::Triplet<double, int>> t_entries;
  t_entries.reserve(static_cast<std::size_t>(n * m));
  coarse_start.assign(1, 0);
  std::vector<double> coarse_rows;  // m values per coarse unknown
  Eigen::MatrixXd local, q;
  std::vector<int> dofs;
  for (int g = 0; g < n_aggregates; ++g) {
    dofs.clear();
    for (int k = member_start[static_cast<std::size_t>(g)]; k < member_start[static_cast<std::size_t>(g) + 1]; ++k)
      for (int d = node_start[static_cast<std::size_t>(member[static_cast<std::size_t>(k)])]; d < node_start[static_cast<std::size_t>(member[static_cast<std::size_t>(k)]) + 1]; ++d)
        dofs.push_back(d);
    const Eigen::Index rows = static_cast<Eigen::Index>(dofs.size());
    local.resize(rows, m);
    for (Eigen::Index r = 0; r < rows; ++r) local.row(r) = modes.row(dofs[static_cast<std::size_t>(r)]);
    q.resize(rows, m);
    double scale = 0.0;
    for (Eigen::Index c = 0; c < m; ++c) scale = std::max(scale, local.col(c).norm());
    Eigen::Index kept = 0;
    for (Eigen::Index c = 0; c < m && kept < rows; ++c) {
      Eigen::VectorXd v = local.col(c);
      for (int pass = 0; pass < 2; ++pass)
        for (Eigen::Index j = 0; j < kept; ++j) v -= q.col(j).dot(v) * q.col(j);
      const double length = v.norm();
      if (!(length > 1e-10 * scale)) continue;  // depends on the modes kept: dropped
      q.col(kept++) = v / length;
    }
    const Eigen::Index first = coarse_start.back();
    for (Eigen::Index r = 0; r < rows; ++r)
      for (Eigen::Index j = 0; j < kept; ++j) t_entries.emplace_back(dofs[static_cast<std::size_t>(r)], static_cast<int>(first + j), q(r, j));
    for (Eigen::Index j = 0; j < kept; ++j)
      for (Eigen::Index c = 0; c < m; ++c) coarse_rows.push_back(q.col(j).dot(local.col(c)));  // R = Q^T B
    coarse_start.push_back(static_cast<int>(first + kept));
  }
  const Eigen::Index n_coarse = coarse_start.back();
  coarse_modes.resize(n_coarse, m);
  for (Eigen::Index r = 0; r < n_coarse; ++r)
    for (Eigen::Index c = 0; c < m; ++c) coarse_modes(r, c) = coarse_rows[static_cast<std::size_t>(r * m + c)];
  SparseMatrix t(n, n_coarse);
  t.setFromTriplets(t_entries.begin(), t_entries.end());

  // P = T - omega D^-1 A T.
  const Eigen::VectorXd damping = smoothing_weight(a, inverse_diagonal) * inverse_diagonal;
  SparseMatrix at = a * t;
  at = damping.asDiagonal() * at;
  SparseMatrix p = t - at;
  p.prune(0.0);
  return p;
}

NearNullSpace rigid_body_modes(int dim, const std::vector<double>& points) {
  const Eigen::Index n_nodes = static_cast<Eigen::Index>(points.size()) / dim;
  NearNullSpace out;
  out.block = dim;
  const Eigen::Index m = dim == 2 ? 3 : 6;
  out.modes.setZero(dim * n_nodes, m);
  double centre[3] = {0, 0, 0}, low[3], high[3];
  for (int c = 0; c < dim; ++c) {
    low[c] = std::numeric_limits<double>::infinity();
    high[c] = -low[c];
  }
  for (Eigen::Index i = 0; i < n_nodes; ++i)
    for (int c = 0; c < dim; ++c) {
      const double x = points[static_cast<std::size_t>(dim * i + c)];
      centre[c] += x;
      low[c] = std::min(low[c], x);
      high[c] = std::max(high[c], x);
    }
  double extent = 0.0;
  for (int c = 0; c < dim; ++c) {
    centre[c] /= std::max<Eigen::Index>(n_nodes, 1);
    extent = std::max(extent, high[c] - low[c]);
  }
  if (!(extent > 0.0)) extent = 1.0;
  for (Eigen::Index i = 0; i < n_nodes; ++i) {
    double x[3] = {0, 0, 0};
    for (int c = 0; c < dim; ++c) x[c] = (points[static_cast<std::size_t>(dim * i + c)] - centre[c]) / extent;
    for (int c = 0; c < dim; ++c) out.modes(dim * i + c, c) = 1.0;  // the translations
    if (dim == 2) {
      out.modes(2 * i, 2) = -x[1];  // the rotation about z
      out.modes(2 * i + 1, 2) = x[0];
    } else {
      out.modes(3 * i + 1, 3) = -x[2];  // about x: (0, -z, y)
      out.modes(3 * i + 2, 3) = x[1];
      out.modes(3 * i, 4) = x[2];  // about y: (z, 0, -x)
      out.modes(3 * i + 2, 4) = -x[0];
      out.modes(3 * i, 5) = -x[1];  // about z: (-y, x, 0)
      out.modes(3 * i + 1, 5) = x[0];
    }
  }
  return out;
}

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
