#include "core3d/elastic_motion.h"

#include "common/error.h"

#include <algorithm>
#include <string>

namespace evomesh::core3d {

struct ElasticMotion::Impl {
  MotionTopology topology;
  ElasticMotionOptions options;
  double lambda = 0.0;  // lambda / mu (mu = 1)
  SparseMotionSolver solver;
  std::vector<double> dirichlet_block;  // 9 per Dirichlet entry: K_IB blocks, row-major (a, c)
  std::vector<double> tau;
  std::vector<double> rhs, x;  // 3 per unknown, interleaved (x, y, z)

  // The value index of K[3r + a][3u + c] for coupled entry e of row r: column 3r + a of the
  // (symmetric) matrix holds, for each coupled entry of row r in order, the rows 3u, 3u + 1, 3u + 2.
  std::size_t value_index(std::size_t r, int e, int a, int c) const {
    const int start = topology.coupled_start[r];
    const int m = topology.coupled_start[r + 1] - start;
    return static_cast<std::size_t>(9 * start + 3 * m * a + 3 * (e - start) + c);
  }

  void assemble(const std::vector<Point3>& points) {
    const MotionTopology& t = topology;
    double* value = solver.values();
    std::fill(value, value + 9 * t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_block.begin(), dirichlet_block.end(), 0.0);
    const double mu = 1.0;
    Point3 g[4];
    for (std::size_t k = 0; k < t.n_tets(); ++k) {
      const int* tv = &t.tet2vertex[4 * k];
      const double det = barycentric_gradients(points[static_cast<std::size_t>(tv[0])], points[static_cast<std::size_t>(tv[1])],
                                               points[static_cast<std::size_t>(tv[2])], points[static_cast<std::size_t>(tv[3])], g);
      EVOMESH_ASSERT_MSG(det > 0.0, "degenerate or inverted tetrahedron " + std::to_string(t.tets[k]));
      const double scale = tau[k] * det / 6.0;  // tau |e|
      const int* entry = &t.tet2entry[16 * k];
      for (int i = 0; i < 4; ++i) {
        if (entry[4 * i] == -1) continue;
        const std::size_t r = static_cast<std::size_t>(t.vertex2unknown[static_cast<std::size_t>(tv[i])]);
        for (int j = 0; j < 4; ++j) {
          const Point3& gi = g[i];
          const Point3& gj = g[j];
          const double shear = mu * (gi[0] * gj[0] + gi[1] * gj[1] + gi[2] * gj[2]);
          double block[9];  // eqs (6)-(7): lambda g_i[a] g_j[c] + mu g_i[c] g_j[a] + mu delta_ac g_i . g_j
          for (std::size_t a = 0; a < 3; ++a)
            for (std::size_t c = 0; c < 3; ++c)
              block[3 * a + c] = scale * (lambda * gi[a] * gj[c] + mu * gi[c] * gj[a] + (a == c ? shear : 0.0));
          const int e = entry[4 * i + j];
          if (e >= 0) {
            for (int a = 0; a < 3; ++a)
              for (int c = 0; c < 3; ++c) value[value_index(r, e, a, c)] += block[3 * a + c];
          } else {
            double* d = &dirichlet_block[9 * static_cast<std::size_t>(-2 - e)];
            for (int q = 0; q < 9; ++q) d[q] += block[q];
          }
        }
      }
    }
  }
};

ElasticMotion::ElasticMotion(const TetMesh& mesh, const ElasticMotionOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  s.lambda = lame_ratio(options.poisson_ratio);
  s.topology = build_motion_topology(mesh);
  const MotionTopology& t = s.topology;
  const std::size_t n = t.n_unknowns();
  std::vector<int> column_start(3 * n + 1, 0), row_index(9 * t.coupled_unknown.size());
  for (std::size_t r = 0; r < n; ++r) {
    const int start = t.coupled_start[r], end = t.coupled_start[r + 1];
    for (int a = 0; a < 3; ++a) {
      std::size_t position = s.value_index(r, start, a, 0);
      for (int e = start; e < end; ++e) {
        const int u = t.coupled_unknown[static_cast<std::size_t>(e)];
        for (int c = 0; c < 3; ++c) row_index[position++] = 3 * u + c;
      }
      column_start[3 * r + static_cast<std::size_t>(a) + 1] = static_cast<int>(position);
    }
  }
  s.solver.set_pattern(3 * n, column_start, row_index, resolved_solver(options.solver), options.tolerance, options.max_iterations);
  s.dirichlet_block.assign(9 * t.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(3 * n, 0.0);
  s.x.assign(3 * n, 0.0);
  update_geometry(mesh);
}

ElasticMotion::~ElasticMotion() = default;
ElasticMotion::ElasticMotion(ElasticMotion&&) noexcept = default;
ElasticMotion& ElasticMotion::operator=(ElasticMotion&&) noexcept = default;

const MotionTopology& ElasticMotion::topology() const { return impl_->topology; }

void ElasticMotion::update_geometry(const TetMesh& mesh) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(mesh.n_vertices() == s.topology.n_vertices);
  if (s.options.variable_diffusivity)
    element_diffusivity(s.topology, mesh.points(), s.tau);
  else
    s.tau.assign(s.topology.n_tets(), 1.0);
  s.assemble(mesh.points());
  s.solver.factorize();
}

LinearMotionReport ElasticMotion::solve(std::vector<Point3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = 3 * t.n_unknowns();
  report.solver = resolved_solver(s.options.solver);
  if (t.n_unknowns() == 0) return report;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
    double b[3] = {0.0, 0.0, 0.0};
    for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e) {
      const Point3& ub = displacement[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])];
      const double* block = &s.dirichlet_block[9 * static_cast<std::size_t>(e)];
      for (int a = 0; a < 3; ++a) b[a] -= block[3 * a] * ub[0] + block[3 * a + 1] * ub[1] + block[3 * a + 2] * ub[2];
    }
    const Point3& guess = displacement[static_cast<std::size_t>(t.unknown2vertex[r])];
    for (std::size_t a = 0; a < 3; ++a) {
      s.rhs[3 * r + a] = b[a];
      s.x[3 * r + a] = guess[a];
    }
  }
  s.solver.solve(s.rhs.data(), s.x.data(), report);
  report.iterations = 1;
  for (std::size_t r = 0; r < t.n_unknowns(); ++r)
    displacement[static_cast<std::size_t>(t.unknown2vertex[r])] = {s.x[3 * r], s.x[3 * r + 1], s.x[3 * r + 2]};
  return report;
}

LinearMotionReport solve_elastic_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                        const ElasticMotionOptions& options) {
  ElasticMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core3d
