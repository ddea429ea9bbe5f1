#include "core3d/laplace_motion.h"

#include "common/error.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace evomesh::core3d {

// --- the connectivity --------------------------------------------------------------------------------

MotionTopology build_motion_topology(const TetMesh& mesh) {
  MotionTopology t;
  const std::size_t n = mesh.n_vertices();
  t.n_vertices = n;
  t.n_tet_slots = mesh.n_tet_slots();
  t.tets.reserve(mesh.n_tets());
  t.tet2vertex.reserve(4 * mesh.n_tets());
  std::vector<std::uint8_t> in_tet(n, 0), on_boundary(n, 0);
  std::vector<int> tet_start(n + 1, 0);  // vertex -> tets k, compressed rows
  for (int slot = 0; slot < static_cast<int>(mesh.n_tet_slots()); ++slot) {
    if (mesh.is_deleted(slot)) continue;
    t.tets.push_back(slot);
    for (int v : mesh.tet(slot)) {
      t.tet2vertex.push_back(v);
      in_tet[static_cast<std::size_t>(v)] = 1;
      ++tet_start[static_cast<std::size_t>(v) + 1];
    }
  }
  for (const BoundaryFace& face : mesh.boundary_faces())
    for (int v : face.v) on_boundary[static_cast<std::size_t>(v)] = 1;
  t.vertex2unknown.assign(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!in_tet[v]) continue;
    if (on_boundary[v]) {
      t.boundary_vertices.push_back(static_cast<int>(v));
    } else {
      t.vertex2unknown[v] = static_cast<int>(t.unknown2vertex.size());
      t.unknown2vertex.push_back(static_cast<int>(v));
    }
  }
  for (std::size_t v = 0; v < n; ++v) tet_start[v + 1] += tet_start[v];
  std::vector<int> vertex2tet(static_cast<std::size_t>(tet_start[n]));
  {
    std::vector<int> fill(tet_start.begin(), tet_start.end() - 1);
    for (std::size_t k = 0; k < t.tets.size(); ++k)
      for (int i = 0; i < 4; ++i) {
        const int v = t.tet2vertex[4 * k + static_cast<std::size_t>(i)];
        vertex2tet[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(k);
      }
  }

  const std::size_t n_unknowns = t.unknown2vertex.size();
  t.coupled_start.assign(n_unknowns + 1, 0);
  t.dirichlet_start.assign(n_unknowns + 1, 0);
  t.coupled_unknown.reserve(16 * n_unknowns);
  std::vector<int> coupled, dirichlet;
  std::vector<int> stamp(n, -1);  // stamp[w] == r: w already listed in row r
  for (std::size_t r = 0; r < n_unknowns; ++r) {
    coupled.clear();
    dirichlet.clear();
    const int v = t.unknown2vertex[r];
    for (int e = tet_start[static_cast<std::size_t>(v)]; e < tet_start[static_cast<std::size_t>(v) + 1]; ++e) {
      const std::size_t k = static_cast<std::size_t>(vertex2tet[static_cast<std::size_t>(e)]);
      for (int i = 0; i < 4; ++i) {
        const int w = t.tet2vertex[4 * k + static_cast<std::size_t>(i)];
        if (stamp[static_cast<std::size_t>(w)] == static_cast<int>(r)) continue;
        stamp[static_cast<std::size_t>(w)] = static_cast<int>(r);
        const int u = t.vertex2unknown[static_cast<std::size_t>(w)];
        if (u >= 0)
          coupled.push_back(u);  // v itself included
        else
          dirichlet.push_back(w);
      }
    }
    std::sort(coupled.begin(), coupled.end());
    std::sort(dirichlet.begin(), dirichlet.end());
    t.coupled_unknown.insert(t.coupled_unknown.end(), coupled.begin(), coupled.end());
    t.dirichlet_vertex.insert(t.dirichlet_vertex.end(), dirichlet.begin(), dirichlet.end());
    t.coupled_start[r + 1] = static_cast<int>(t.coupled_unknown.size());
    t.dirichlet_start[r + 1] = static_cast<int>(t.dirichlet_vertex.size());
  }

  t.tet2entry.assign(16 * t.tets.size(), -1);
  for (std::size_t k = 0; k < t.tets.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      const int r = t.vertex2unknown[static_cast<std::size_t>(t.tet2vertex[4 * k + static_cast<std::size_t>(i)])];
      if (r < 0) continue;
      for (int j = 0; j < 4; ++j) {
        const int w = t.tet2vertex[4 * k + static_cast<std::size_t>(j)];
        const int u = t.vertex2unknown[static_cast<std::size_t>(w)];
        int entry;
        if (u >= 0) {
          const auto first = t.coupled_unknown.begin() + t.coupled_start[static_cast<std::size_t>(r)];
          const auto last = t.coupled_unknown.begin() + t.coupled_start[static_cast<std::size_t>(r) + 1];
          const auto it = std::lower_bound(first, last, u);
          EVOMESH_ASSERT(it != last && *it == u);
          entry = static_cast<int>(it - t.coupled_unknown.begin());
        } else {
          const auto first = t.dirichlet_vertex.begin() + t.dirichlet_start[static_cast<std::size_t>(r)];
          const auto last = t.dirichlet_vertex.begin() + t.dirichlet_start[static_cast<std::size_t>(r) + 1];
          const auto it = std::lower_bound(first, last, w);
          EVOMESH_ASSERT(it != last && *it == w);
          entry = -2 - static_cast<int>(it - t.dirichlet_vertex.begin());
        }
        t.tet2entry[16 * k + 4 * static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] = entry;
      }
    }
  }
  return t;
}

double barycentric_gradients(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, Point3 gradient[4]) {
  const Point3 e1 = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const Point3 e2 = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const Point3 e3 = {p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2]};
  const auto cross = [](const Point3& a, const Point3& b) {
    return Point3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  gradient[1] = cross(e2, e3);
  gradient[2] = cross(e3, e1);
  gradient[3] = cross(e1, e2);
  const double det = e1[0] * gradient[1][0] + e1[1] * gradient[1][1] + e1[2] * gradient[1][2];
  EVOMESH_ASSERT_MSG(det != 0.0, "degenerate tetrahedron");
  const double inverse = 1.0 / det;
  for (int a = 1; a < 4; ++a)
    for (int c = 0; c < 3; ++c) gradient[a][static_cast<std::size_t>(c)] *= inverse;
  for (std::size_t c = 0; c < 3; ++c) gradient[0][c] = -(gradient[1][c] + gradient[2][c] + gradient[3][c]);
  return det;
}

// --- eq (5) ------------------------------------------------------------------------------------------

void element_diffusivity(const MotionTopology& topology, const std::vector<Point3>& points, std::vector<double>& tau) {
  const std::size_t nt = topology.n_tets();
  tau.resize(nt);
  for (std::size_t k = 0; k < nt; ++k) {
    const Point3& a = points[static_cast<std::size_t>(topology.tet2vertex[4 * k])];
    const Point3& b = points[static_cast<std::size_t>(topology.tet2vertex[4 * k + 1])];
    const Point3& c = points[static_cast<std::size_t>(topology.tet2vertex[4 * k + 2])];
    const Point3& d = points[static_cast<std::size_t>(topology.tet2vertex[4 * k + 3])];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double e3[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    tau[k] = (e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) + e1[1] * (e2[2] * e3[0] - e2[0] * e3[2]) +
              e1[2] * (e2[0] * e3[1] - e2[1] * e3[0])) /
             6.0;  // the signed volume
  }
  diffusivity_from_measures(tau);
}

std::vector<double> element_diffusivity(const TetMesh& mesh) {
  const MotionTopology topology = build_motion_topology(mesh);
  std::vector<double> per_tet;
  element_diffusivity(topology, mesh.points(), per_tet);
  std::vector<double> tau(mesh.n_tet_slots(), 0.0);
  for (std::size_t k = 0; k < topology.n_tets(); ++k) tau[static_cast<std::size_t>(topology.tets[k])] = per_tet[k];
  return tau;
}

MotionLinearSolver resolved_solver(MotionLinearSolver solver) {
  return solver == MotionLinearSolver::Auto ? MotionLinearSolver::ConjugateGradientIncompleteCholesky : solver;
}

// --- the Laplace scheme ------------------------------------------------------------------------------

struct LaplaceMotion::Impl {
  MotionTopology topology;
  LaplaceMotionOptions options;
  SparseMotionSolver solver;
  std::vector<double> dirichlet_value;  // K_IB, by Dirichlet entry
  std::vector<Point3> reference;        // the points of the last update_geometry
  std::vector<Point3> moved;            // reference + displacement (iterations > 1)
  std::vector<double> tau, tau_moved;
  std::vector<double> rhs, x;
  bool factor_is_reference = false;  // the factorisation is that of update_geometry's tau

  // P1 stiffness on `points`, eq (5) tau per element: K_ij = tau |e| grad(lambda_i) . grad(lambda_j).
  void assemble(const std::vector<Point3>& points, const std::vector<double>& element_tau) {
    const MotionTopology& t = topology;
    double* value = solver.values();
    std::fill(value, value + t.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_value.begin(), dirichlet_value.end(), 0.0);
    Point3 g[4];
    for (std::size_t k = 0; k < t.n_tets(); ++k) {
      const int* tv = &t.tet2vertex[4 * k];
      const double det = barycentric_gradients(points[static_cast<std::size_t>(tv[0])], points[static_cast<std::size_t>(tv[1])],
                                               points[static_cast<std::size_t>(tv[2])], points[static_cast<std::size_t>(tv[3])], g);
      EVOMESH_ASSERT_MSG(det > 0.0, "degenerate or inverted tetrahedron " + std::to_string(t.tets[k]));
      const double scale = element_tau[k] * det / 6.0;
      const int* entry = &t.tet2entry[16 * k];
      for (int i = 0; i < 4; ++i) {
        if (entry[4 * i] == -1) continue;  // vertex i is not an unknown
        for (int j = 0; j < 4; ++j) {
          const double kij = scale * (g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2]);
          const int e = entry[4 * i + j];
          if (e >= 0)
            value[e] += kij;
          else
            dirichlet_value[static_cast<std::size_t>(-2 - e)] += kij;
        }
      }
    }
  }

  void reference_tau() {
    if (options.variable_diffusivity)
      element_diffusivity(topology, reference, tau);
    else
      tau.assign(topology.n_tets(), 1.0);
  }
};

LaplaceMotion::LaplaceMotion(const TetMesh& mesh, const LaplaceMotionOptions& options) : impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT(options.iterations >= 1);
  Impl& s = *impl_;
  s.options = options;
  s.topology = build_motion_topology(mesh);
  s.solver.set_pattern(s.topology.n_unknowns(), s.topology.coupled_start, s.topology.coupled_unknown, resolved_solver(options.solver),
                       options.tolerance, options.max_iterations);
  s.dirichlet_value.assign(s.topology.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(s.topology.n_unknowns(), 0.0);
  s.x.assign(s.topology.n_unknowns(), 0.0);
  update_geometry(mesh);
}

LaplaceMotion::~LaplaceMotion() = default;
LaplaceMotion::LaplaceMotion(LaplaceMotion&&) noexcept = default;
LaplaceMotion& LaplaceMotion::operator=(LaplaceMotion&&) noexcept = default;

const MotionTopology& LaplaceMotion::topology() const { return impl_->topology; }

void LaplaceMotion::update_geometry(const TetMesh& mesh) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(mesh.n_vertices() == s.topology.n_vertices);
  s.reference = mesh.points();
  s.reference_tau();
  s.assemble(s.reference, s.tau);
  s.solver.factorize();
  s.factor_is_reference = true;
}

LinearMotionReport LaplaceMotion::solve(std::vector<Point3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = t.n_unknowns();
  report.solver = resolved_solver(s.options.solver);
  if (t.n_unknowns() == 0) return report;
  // With tau = 1 the coefficients do not depend on the moved mesh: one solve is the answer.
  const int iterations = s.options.variable_diffusivity ? s.options.iterations : 1;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (iteration == 0 && !s.factor_is_reference) {
      s.assemble(s.reference, s.tau);
      s.solver.factorize();
      s.factor_is_reference = true;
    }
    report.residual = 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
        double b = 0.0;
        for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e)
          b -= s.dirichlet_value[static_cast<std::size_t>(e)] *
               displacement[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])][c];
        s.rhs[r] = b;
        s.x[r] = displacement[static_cast<std::size_t>(t.unknown2vertex[r])][c];
      }
      s.solver.solve(s.rhs.data(), s.x.data(), report);
      for (std::size_t r = 0; r < t.n_unknowns(); ++r) displacement[static_cast<std::size_t>(t.unknown2vertex[r])][c] = s.x[r];
    }
    report.iterations = iteration + 1;
    if (iteration + 1 < iterations) {
      // Section 6's iteration: tau of eq (5) on the moved mesh, stiffness on the unmoved one.
      s.moved.resize(t.n_vertices);
      for (std::size_t v = 0; v < t.n_vertices; ++v)
        for (std::size_t c = 0; c < 3; ++c) s.moved[v][c] = s.reference[v][c] + displacement[v][c];
      element_diffusivity(t, s.moved, s.tau_moved);
      s.assemble(s.reference, s.tau_moved);
      s.solver.factorize();
      s.factor_is_reference = false;
    }
  }
  return report;
}

LinearMotionReport solve_laplace_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                        const LaplaceMotionOptions& options) {
  LaplaceMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core3d
