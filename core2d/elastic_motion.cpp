#include "core2d/elastic_motion.h"

#include "common/error.h"

#include <algorithm>
#include <string>

namespace evomesh::core2d {

struct ElasticMotion::Impl {
  MotionTopology topology;
  ElasticMotionOptions options;
  double lambda = 0.0;  // lambda / mu (mu = 1)
  SparseMotionSolver solver;
  std::vector<double> dirichlet_block;  // 4 per Dirichlet entry: K_IB blocks, row-major (a, c)
  std::vector<double> tau;
  std::vector<double> rhs, x;  // 2 per unknown, interleaved (x, y)

  // The value index of K[2r + a][2u + c] for coupled entry e of row r: column 2r + a of the
  // (symmetric) matrix holds, for each coupled entry of row r in order, the rows 2u and 2u + 1.
  std::size_t value_index(std::size_t r, int e, int a, int c) const {
    const int start = topology.coupled_start[r];
    const int m = topology.coupled_start[r + 1] - start;
    return static_cast<std::size_t>(4 * start + 2 * m * a + 2 * (e - start) + c);
  }

  void assemble(const Vec3* points) {
    const MotionTopology& t = topology;
    double* value = solver.values();
    std::fill(value, value + 4 * t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_block.begin(), dirichlet_block.end(), 0.0);
    const double mu = 1.0;
    const double normal = lambda + 2.0 * mu;
    for (std::size_t k = 0; k < t.n_faces(); ++k) {
      const Vec3* p[3] = {&points[t.face2vertex[3 * k]], &points[t.face2vertex[3 * k + 1]],
                          &points[t.face2vertex[3 * k + 2]]};
      double beta[3], gamma[3];  // twice the area times grad(phi_i)
      for (int i = 0; i < 3; ++i) {
        const Vec3& pj = *p[(i + 1) % 3];
        const Vec3& pk = *p[(i + 2) % 3];
        beta[i] = pj[1] - pk[1];
        gamma[i] = pk[0] - pj[0];
      }
      const double twice_area = gamma[2] * beta[1] - gamma[1] * beta[2];
      EVOMESH_ASSERT_MSG(twice_area > 0.0, "degenerate or inverted triangle " + std::to_string(t.faces[k]));
      const double scale = tau[k] / (2.0 * twice_area);  // |e| / (2|e|)^2, times tau
      const int* entry = &t.face2entry[9 * k];
      for (int i = 0; i < 3; ++i) {
        if (entry[3 * i] == -1) continue;
        const std::size_t r = static_cast<std::size_t>(
            t.vertex2unknown[static_cast<std::size_t>(t.face2vertex[3 * k + static_cast<std::size_t>(i)])]);
        for (int j = 0; j < 3; ++j) {
          // |e| B_i^T D B_j (eqs 6-7, plane strain)
          const double block[4] = {scale * (normal * beta[i] * beta[j] + mu * gamma[i] * gamma[j]),
                                   scale * (lambda * beta[i] * gamma[j] + mu * gamma[i] * beta[j]),
                                   scale * (lambda * gamma[i] * beta[j] + mu * beta[i] * gamma[j]),
                                   scale * (normal * gamma[i] * gamma[j] + mu * beta[i] * beta[j])};
          const int e = entry[3 * i + j];
          if (e >= 0) {
            for (int a = 0; a < 2; ++a)
              for (int c = 0; c < 2; ++c) value[value_index(r, e, a, c)] += block[2 * a + c];
          } else {
            double* d = &dirichlet_block[4 * static_cast<std::size_t>(-2 - e)];
            for (int q = 0; q < 4; ++q) d[q] += block[q];
          }
        }
      }
    }
  }
};

ElasticMotion::ElasticMotion(const TriMesh& mesh, const ElasticMotionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  s.lambda = lame_ratio(options.poisson_ratio);
  s.topology = build_motion_topology(mesh);
  const MotionTopology& t = s.topology;
  const std::size_t n = t.n_unknowns();
  std::vector<int> column_start(2 * n + 1, 0), row_index(4 * t.coupled_unknown.size());
  for (std::size_t r = 0; r < n; ++r) {
    const int start = t.coupled_start[r], end = t.coupled_start[r + 1];
    for (int a = 0; a < 2; ++a) {
      std::size_t position = s.value_index(r, start, a, 0);
      for (int e = start; e < end; ++e) {
        const int u = t.coupled_unknown[static_cast<std::size_t>(e)];
        row_index[position++] = 2 * u;
        row_index[position++] = 2 * u + 1;
      }
      column_start[2 * r + static_cast<std::size_t>(a) + 1] = static_cast<int>(position);
    }
  }
  s.solver.set_pattern(2 * n, column_start, row_index, options.solver, options.tolerance, options.max_iterations);
  s.dirichlet_block.assign(4 * t.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(2 * n, 0.0);
  s.x.assign(2 * n, 0.0);
  update_geometry(mesh);
}

ElasticMotion::~ElasticMotion() = default;
ElasticMotion::ElasticMotion(ElasticMotion&&) noexcept = default;
ElasticMotion& ElasticMotion::operator=(ElasticMotion&&) noexcept = default;

const MotionTopology& ElasticMotion::topology() const { return impl_->topology; }

void ElasticMotion::update_geometry(const TriMesh& mesh) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(mesh.n_vertices() == s.topology.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(s.topology, mesh.points(), s.tau);
  else
    s.tau.assign(s.topology.n_faces(), 1.0);
  s.assemble(mesh.points());
  s.solver.factorize();
}

LinearMotionReport ElasticMotion::solve(std::vector<Vec3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = 2 * t.n_unknowns();
  report.solver = s.options.solver == MotionLinearSolver::Auto ? MotionLinearSolver::SparseCholesky : s.options.solver;
  if (t.n_unknowns() == 0) return report;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double b[2] = {0.0, 0.0};
    for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e) {
      const Vec3& ub = displacement[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])];
      const double* block = &s.dirichlet_block[4 * static_cast<std::size_t>(e)];
      b[0] -= block[0] * ub[0] + block[1] * ub[1];
      b[1] -= block[2] * ub[0] + block[3] * ub[1];
    }
    const Vec3& guess = displacement[static_cast<std::size_t>(t.unknown2vertex[r])];
    s.rhs[2 * r] = b[0];
    s.rhs[2 * r + 1] = b[1];
    s.x[2 * r] = guess[0];
    s.x[2 * r + 1] = guess[1];
  }
  s.solver.solve(s.rhs.data(), s.x.data(), report);
  report.iterations = 1;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r)
    displacement[static_cast<std::size_t>(t.unknown2vertex[r])] = Vec3(s.x[2 * r], s.x[2 * r + 1], 0.0);
  return report;
}

LinearMotionReport solve_elastic_motion(const TriMesh& mesh, std::vector<Vec3>& displacement,
                                        const ElasticMotionOptions& options) {
  ElasticMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core2d
