#include "common/jacobi_motion.h"

#include "common/error.h"
#include "common/jacobi_sweeps.h"
#include "common/sparse_motion_solver.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evomesh {

JacobiSolver resolved_jacobi_solver(JacobiSolver solver, std::size_t n_unknowns) {
  if (solver != JacobiSolver::Auto) return solver;
  return n_unknowns <= kJacobiSweepsLimit ? JacobiSolver::Sweeps : JacobiSolver::Multigrid;
}

template <int Dim>
struct JacobiMotion<Dim>::Impl {
  static constexpr int kNodes = Dim + 1;
  MotionTopology<Dim> topology;
  JacobiMotionOptions options;
  // Row r (unknown r): its neighbours, interior and boundary, in compressed rows (no diagonal).
  std::vector<int> row_start;         // n_unknowns + 1
  std::vector<int> neighbour;         // vertex index of each entry
  std::vector<int> element_entry;     // kNodes^2 per element k: the row entry of (i, j), -1 for none
  std::vector<double> weight;         // eps sigma_0k / S_0, per entry (eq 11)
  std::vector<double> tau;            // eq (5), per element k
  std::vector<double> values;         // the iterate: Dim components of every vertex, interleaved
  JacobiWorkspace workspace;          // the rings (common/jacobi_sweeps.h)
  std::vector<char> moving;           // per vertex: a Dirichlet vertex whose displacement is not zero
  // JacobiSolver::Multigrid: the edge-weighted system of eq (10) on the P1 pattern of the topology.
  SparseMotionSolver system;
  std::vector<double> dirichlet_value;  // -sigma_0k of each Dirichlet entry
  std::vector<double> rhs, x;
  // With an exchange (a part of a distributed mesh): per vertex slot, S_0 while it is summed, then
  // the updates of a sweep (Dim per slot).
  MotionExchange* exchange = nullptr;
  std::vector<double> row_sum, update;

  // A distributed solve (common/motion_exchange.h): full sweeps of eq (11), every update computed
  // from the iterate the sweep started from, the shared vertices' partial sums added over the parts
  // before any is applied, the residual the largest over the parts.
  void solve_shared(double scale, JacobiMotionReport& report) {
    const MotionTopology<Dim>& t = topology;
    const double threshold = options.tolerance * scale;
    double* phi = values.data();
    for (int sweep = 1; sweep <= options.max_sweeps; ++sweep) {
      for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
        const std::size_t v = static_cast<std::size_t>(t.unknown2vertex[r]);
        double d[Dim] = {};
        for (int e = row_start[r]; e < row_start[r + 1]; ++e) {
          const std::size_t w = static_cast<std::size_t>(neighbour[static_cast<std::size_t>(e)]);
          for (int c = 0; c < Dim; ++c) d[c] += weight[static_cast<std::size_t>(e)] * (phi[Dim * w + c] - phi[Dim * v + c]);
        }
        for (int c = 0; c < Dim; ++c) update[Dim * v + c] = d[c];
      }
      exchange->sum_shared(update.data(), t.n_vertices, Dim);
      double residual = 0.0;
      for (int v : t.unknown2vertex)
        for (int c = 0; c < Dim; ++c) {
          const std::size_t i = static_cast<std::size_t>(Dim * v + c);
          residual = std::max(residual, std::abs(update[i]));
          phi[i] += update[i];
        }
      residual = exchange->max(residual) / options.relaxation;
      report.sweeps = sweep;
      report.residual = residual;
      report.evaluations += t.n_unknowns();
      if (residual <= threshold) return;
    }
    report.converged = false;
  }

  bool multigrid() const { return options.solver == JacobiSolver::Multigrid; }

  // An element with diffusivity tau adds tau to sigma_0k of each of its edges (eq 10), so to the row
  // of its corner i: Dim tau on the diagonal (S_0 gets tau from each of the Dim edges at i) and
  // -tau for every other corner j. The matrix is the weighted graph Laplacian of the edges with the
  // Dirichlet columns moved to the right-hand side: symmetric (sigma_0k = sigma_k0), diagonally
  // dominant, positive definite as soon as one vertex is Dirichlet.
  void assemble() {
    const MotionTopology<Dim>& t = topology;
    double* value = system.values();
    std::fill(value, value + t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_value.begin(), dirichlet_value.end(), 0.0);
    double m[kNodes][kNodes];
    for (std::size_t k = 0; k < t.n_elements(); ++k) {
      for (int i = 0; i < kNodes; ++i)
        for (int j = 0; j < kNodes; ++j) m[i][j] = i == j ? Dim * tau[k] : -tau[k];
      t.add_element_matrix(k, m, value, dirichlet_value.data());
    }
  }

  void solve_system(std::vector<Point3>& displacement, JacobiMotionReport& report) {
    const MotionTopology<Dim>& t = topology;
    LinearMotionReport linear;
    for (std::size_t c = 0; c < static_cast<std::size_t>(Dim); ++c) {
      t.component_system(dirichlet_value, displacement, c, rhs.data(), x.data());
      linear.cg_iterations = 0;
      system.solve(rhs.data(), x.data(), linear);
      report.cg_iterations += linear.cg_iterations;
      t.set_component(x.data(), c, displacement);
    }
    report.evaluations = static_cast<std::size_t>(report.cg_iterations) * t.n_unknowns();
    report.residual = linear.residual * report.scale;  // relative to |b|: in the tolerance's length unit
    report.converged = linear.converged;
  }
};

template <int Dim>
JacobiMotion<Dim>::JacobiMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const JacobiMotionOptions& options,
                                MotionExchange* exchange)
    : impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT_MSG(options.relaxation > 0.0 && options.relaxation <= 1.0, "eq (11) needs 0 < eps <= 1");
  EVOMESH_ASSERT(options.tolerance >= 0.0 && options.max_sweeps >= 1 && options.cg_tolerance > 0.0);
  EVOMESH_ASSERT_MSG(options.active_drop >= 0.0 && options.active_drop <= 1.0 / 3.0,
                     "active_drop is at most a third of the stopping threshold (common/jacobi_sweeps.h)");
  constexpr int kNodes = Impl::kNodes;
  Impl& s = *impl_;
  s.options = options;
  s.topology = std::move(topology);
  const MotionTopology<Dim>& t = s.topology;
  const std::size_t n_unknowns = t.n_unknowns();

  s.exchange = exchange;
  s.options.solver = exchange ? JacobiSolver::Sweeps : resolved_jacobi_solver(options.solver, n_unknowns);
  if (exchange) {
    s.row_sum.assign(t.n_vertices, 0.0);
    s.update.assign(Dim * t.n_vertices, 0.0);
  }
  if (s.multigrid()) {
    s.system.set_pattern(n_unknowns, t.coupled_start, t.coupled_unknown, MotionLinearSolver::ConjugateGradientMultigrid,
                         options.cg_tolerance, options.max_sweeps);
    s.dirichlet_value.assign(t.dirichlet_vertex.size(), 0.0);
    s.rhs.assign(n_unknowns, 0.0);
    s.x.assign(n_unknowns, 0.0);
    update_geometry(points);
    return;
  }
  // The rows without the diagonal: coupled entries minus the unknown itself, then the Dirichlet ones.
  std::vector<int> coupled2entry(t.coupled_unknown.size(), -1), dirichlet2entry(t.dirichlet_vertex.size(), -1);
  s.row_start.assign(n_unknowns + 1, 0);
  s.neighbour.reserve(t.coupled_unknown.size() + t.dirichlet_vertex.size() - n_unknowns);
  for (std::size_t r = 0; r < n_unknowns; ++r) {
    for (int e = t.coupled_start[r]; e < t.coupled_start[r + 1]; ++e) {
      const int u = t.coupled_unknown[static_cast<std::size_t>(e)];
      if (u == static_cast<int>(r)) continue;
      coupled2entry[static_cast<std::size_t>(e)] = static_cast<int>(s.neighbour.size());
      s.neighbour.push_back(t.unknown2vertex[static_cast<std::size_t>(u)]);
    }
    for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e) {
      dirichlet2entry[static_cast<std::size_t>(e)] = static_cast<int>(s.neighbour.size());
      s.neighbour.push_back(t.dirichlet_vertex[static_cast<std::size_t>(e)]);
    }
    s.row_start[r + 1] = static_cast<int>(s.neighbour.size());
  }
  constexpr std::size_t kBlock = static_cast<std::size_t>(kNodes * kNodes);
  s.element_entry.assign(kBlock * t.n_elements(), -1);
  for (std::size_t q = 0; q < kBlock * t.n_elements(); ++q) {
    if ((q % kBlock) % static_cast<std::size_t>(kNodes + 1) == 0) continue;  // the diagonal (local i == j)
    const int e = t.element2entry[q];
    if (e == -1) continue;
    s.element_entry[q] = e >= 0 ? coupled2entry[static_cast<std::size_t>(e)] : dirichlet2entry[static_cast<std::size_t>(-2 - e)];
    EVOMESH_ASSERT(s.element_entry[q] >= 0);
  }
  s.weight.assign(s.neighbour.size(), 0.0);
  s.values.assign(Dim * t.n_vertices, 0.0);
  s.workspace.resize(n_unknowns, s.neighbour.size(), t.n_vertices, Dim);
  s.moving.assign(t.n_vertices, 0);
  update_geometry(points);
}

template <int Dim>
JacobiMotion<Dim>::~JacobiMotion() = default;
template <int Dim>
JacobiMotion<Dim>::JacobiMotion(JacobiMotion&&) noexcept = default;
template <int Dim>
JacobiMotion<Dim>& JacobiMotion<Dim>::operator=(JacobiMotion&&) noexcept = default;

template <int Dim>
const MotionTopology<Dim>& JacobiMotion<Dim>::topology() const {
  return impl_->topology;
}

template <int Dim>
void JacobiMotion<Dim>::update_geometry(const std::vector<Point3>& points) {
  constexpr std::size_t kBlock = static_cast<std::size_t>(Impl::kNodes * Impl::kNodes);
  Impl& s = *impl_;
  const MotionTopology<Dim>& t = s.topology;
  EVOMESH_ASSERT(points.size() == t.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(t, points, s.tau, s.exchange);  // (eq 5's V_min, V_max: the whole mesh's)
  else
    s.tau.assign(t.n_elements(), 1.0);
  if (s.multigrid()) {
    s.assemble();
    s.system.factorize();
    return;
  }
  // sigma_0k: the tau of the elements incident to the edge (eq 10), summed in element order.
  std::fill(s.weight.begin(), s.weight.end(), 0.0);
  for (std::size_t k = 0; k < t.n_elements(); ++k)
    for (std::size_t q = kBlock * k; q < kBlock * k + kBlock; ++q)
      if (s.element_entry[q] >= 0) s.weight[static_cast<std::size_t>(s.element_entry[q])] += s.tau[k];
  const double eps = s.options.relaxation;
  if (s.exchange) {  // S_0 of a shared vertex: its parts' sums added
    for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
      double sum = 0.0;
      for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) sum += s.weight[static_cast<std::size_t>(e)];
      s.row_sum[static_cast<std::size_t>(t.unknown2vertex[r])] = sum;
    }
    s.exchange->sum_shared(s.row_sum.data(), t.n_vertices, 1);
  }
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double sum = 0.0;  // S_0
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) sum += s.weight[static_cast<std::size_t>(e)];
    if (s.exchange) sum = s.row_sum[static_cast<std::size_t>(t.unknown2vertex[r])];
    const double factor = eps / sum;
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) s.weight[static_cast<std::size_t>(e)] *= factor;
  }
}

template <int Dim>
JacobiMotionReport JacobiMotion<Dim>::solve(std::vector<Point3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology<Dim>& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  JacobiMotionReport report;
  double scale = 0.0;
  for (int v : t.boundary_vertices)
    for (int c = 0; c < Dim; ++c) scale = std::max(scale, std::abs(displacement[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)]));
  if (s.exchange) scale = s.exchange->max(scale);
  report.scale = scale;
  if (scale == 0.0) {  // the exact solution is zero
    for (int v : t.unknown2vertex) displacement[static_cast<std::size_t>(v)] = {0, 0, 0};
    return report;
  }
  if (s.multigrid()) {
    s.solve_system(displacement, report);
    return report;
  }
  double* values = s.values.data();
  for (const std::vector<int>* list : {&t.boundary_vertices, &t.unknown2vertex})
    for (int v : *list)
      for (int c = 0; c < Dim; ++c) values[Dim * v + c] = displacement[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)];
  if (s.exchange) {
    s.solve_shared(scale, report);
  } else {
    const JacobiRows rows = jacobi_rows(s.row_start, s.neighbour, s.weight, t.unknown2vertex, t.vertex2unknown);
    solve_jacobi_rows<Dim>(rows, t.boundary_vertices, s.options, scale, values, s.moving, s.workspace, report);
  }
  for (int v : t.unknown2vertex) {
    Point3& d = displacement[static_cast<std::size_t>(v)];
    d = {0, 0, 0};
    for (int c = 0; c < Dim; ++c) d[static_cast<std::size_t>(c)] = values[Dim * v + c];
  }
  return report;
}

template class JacobiMotion<2>;
template class JacobiMotion<3>;

}  // namespace evomesh
