#include "core2d/laplace_motion.h"

#include "common/error.h"

#include <algorithm>
#include <string>

namespace evomesh::core2d {

namespace {
// Auto: LDLT up to 1e5 unknowns, CG with the multigrid V-cycle above (W5, 5.8e5 unknowns: the
// direct solve's analysis and factorisation took 20 s; bench/README.md has the measurement).
constexpr std::size_t kDirectLimit = 100000;
MotionLinearSolver resolved_solver(MotionLinearSolver solver, std::size_t n_unknowns) {
  if (solver != MotionLinearSolver::Auto) return solver;
  return n_unknowns <= kDirectLimit ? MotionLinearSolver::SparseCholesky : MotionLinearSolver::ConjugateGradientMultigrid;
}
}  // namespace


// --- the connectivity --------------------------------------------------------------------------------

MotionTopology build_motion_topology(const TriMesh& mesh) {
  MotionTopology t;
  const std::size_t n = mesh.n_vertices();
  t.n_vertices = n;
  t.n_face_indices = mesh.n_faces();
  t.faces.reserve(mesh.n_faces());
  t.face2vertex.reserve(3 * mesh.n_faces());
  std::vector<std::uint8_t> in_face(n, 0), on_boundary(n, 0);
  for (FaceHandle f : mesh.faces()) {
    t.faces.push_back(f.idx());
    for (VertexHandle v : mesh.fv_range(f)) {
      t.face2vertex.push_back(v.idx());
      in_face[static_cast<std::size_t>(v.idx())] = 1;
    }
  }
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    on_boundary[static_cast<std::size_t>(mesh.from_vertex_handle(h).idx())] = 1;
    on_boundary[static_cast<std::size_t>(mesh.to_vertex_handle(h).idx())] = 1;
  }
  t.vertex2unknown.assign(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!in_face[v] || mesh.status(VertexHandle(static_cast<int>(v))).deleted()) continue;
    if (on_boundary[v]) {
      t.boundary_vertices.push_back(static_cast<int>(v));
    } else {
      t.vertex2unknown[v] = static_cast<int>(t.unknown2vertex.size());
      t.unknown2vertex.push_back(static_cast<int>(v));
    }
  }

  const std::size_t n_unknowns = t.unknown2vertex.size();
  t.coupled_start.assign(n_unknowns + 1, 0);
  t.dirichlet_start.assign(n_unknowns + 1, 0);
  t.coupled_unknown.reserve(7 * n_unknowns);
  t.dirichlet_vertex.reserve(t.boundary_vertices.size() * 2);
  std::vector<int> coupled, dirichlet;
  for (std::size_t r = 0; r < n_unknowns; ++r) {
    coupled.clear();
    dirichlet.clear();
    coupled.push_back(static_cast<int>(r));
    for (VertexHandle w : mesh.vv_range(VertexHandle(t.unknown2vertex[r]))) {
      const int u = t.vertex2unknown[static_cast<std::size_t>(w.idx())];
      if (u >= 0)
        coupled.push_back(u);
      else
        dirichlet.push_back(w.idx());
    }
    std::sort(coupled.begin(), coupled.end());
    std::sort(dirichlet.begin(), dirichlet.end());
    t.coupled_unknown.insert(t.coupled_unknown.end(), coupled.begin(), coupled.end());
    t.dirichlet_vertex.insert(t.dirichlet_vertex.end(), dirichlet.begin(), dirichlet.end());
    t.coupled_start[r + 1] = static_cast<int>(t.coupled_unknown.size());
    t.dirichlet_start[r + 1] = static_cast<int>(t.dirichlet_vertex.size());
  }

  t.face2entry.assign(9 * t.faces.size(), -1);
  for (std::size_t k = 0; k < t.faces.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const int r = t.vertex2unknown[static_cast<std::size_t>(t.face2vertex[3 * k + static_cast<std::size_t>(i)])];
      if (r < 0) continue;
      for (int j = 0; j < 3; ++j) {
        const int w = t.face2vertex[3 * k + static_cast<std::size_t>(j)];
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
        t.face2entry[9 * k + 3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(j)] = entry;
      }
    }
  }
  return t;
}

// --- eq (5) ------------------------------------------------------------------------------------------

void element_diffusivity(const MotionTopology& topology, const Vec3* points, std::vector<double>& tau) {
  const std::size_t nf = topology.n_faces();
  tau.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    const Vec3& a = points[topology.face2vertex[3 * k]];
    const Vec3& b = points[topology.face2vertex[3 * k + 1]];
    const Vec3& c = points[topology.face2vertex[3 * k + 2]];
    tau[k] = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));  // the area
  }
  diffusivity_from_measures(tau);
}

std::vector<double> element_diffusivity(const TriMesh& mesh) {
  const MotionTopology topology = build_motion_topology(mesh);
  std::vector<double> per_face;
  element_diffusivity(topology, mesh.points(), per_face);
  std::vector<double> tau(mesh.n_faces(), 0.0);
  for (std::size_t k = 0; k < topology.n_faces(); ++k) tau[static_cast<std::size_t>(topology.faces[k])] = per_face[k];
  return tau;
}

// --- the Laplace scheme ------------------------------------------------------------------------------

struct LaplaceMotion::Impl {
  MotionTopology topology;
  LaplaceMotionOptions options;
  SparseMotionSolver solver;
  std::vector<double> dirichlet_value;  // K_IB, by Dirichlet entry
  std::vector<Vec3> reference;          // the points of the last update_geometry
  std::vector<Vec3> moved;              // reference + displacement (iterations > 1)
  std::vector<double> tau, tau_moved;
  std::vector<double> rhs, x;
  bool factor_is_reference = false;  // the factorisation is that of update_geometry's tau

  // P1 stiffness, eq (5) tau per element, on `points`: K_ij = tau (beta_i beta_j + gamma_i gamma_j) / (2 D)
  // with D = twice the area and (beta_i, gamma_i) = D grad(phi_i).
  void assemble(const Vec3* points, const std::vector<double>& element_tau) {
    double* value = solver.values();
    std::fill(value, value + topology.coupled_unknown.size(), 0.0);
    std::fill(dirichlet_value.begin(), dirichlet_value.end(), 0.0);
    for (std::size_t k = 0; k < topology.n_faces(); ++k) {
      const Vec3* p[3] = {&points[topology.face2vertex[3 * k]], &points[topology.face2vertex[3 * k + 1]],
                          &points[topology.face2vertex[3 * k + 2]]};
      double beta[3], gamma[3];
      for (int i = 0; i < 3; ++i) {
        const Vec3& pj = *p[(i + 1) % 3];
        const Vec3& pk = *p[(i + 2) % 3];
        beta[i] = pj[1] - pk[1];
        gamma[i] = pk[0] - pj[0];
      }
      const double twice_area = gamma[2] * beta[1] - gamma[1] * beta[2];  // (p1 - p0) x (p2 - p0)
      EVOMESH_ASSERT_MSG(twice_area > 0.0, "degenerate or inverted triangle " + std::to_string(topology.faces[k]));
      const double scale = element_tau[k] / (2.0 * twice_area);
      const int* entry = &topology.face2entry[9 * k];
      for (int i = 0; i < 3; ++i) {
        if (entry[3 * i] == -1) continue;  // vertex i is not an unknown
        for (int j = 0; j < 3; ++j) {
          const double kij = scale * (beta[i] * beta[j] + gamma[i] * gamma[j]);
          const int e = entry[3 * i + j];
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
      element_diffusivity(topology, reference.data(), tau);
    else
      tau.assign(topology.n_faces(), 1.0);
  }
};

LaplaceMotion::LaplaceMotion(const TriMesh& mesh, const LaplaceMotionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT(options.iterations >= 1);
  Impl& s = *impl_;
  s.options = options;
  s.topology = build_motion_topology(mesh);
  s.solver.set_pattern(s.topology.n_unknowns(), s.topology.coupled_start, s.topology.coupled_unknown,
                       resolved_solver(options.solver, s.topology.n_unknowns()), options.tolerance, options.max_iterations);
  s.dirichlet_value.assign(s.topology.dirichlet_vertex.size(), 0.0);
  s.rhs.assign(s.topology.n_unknowns(), 0.0);
  s.x.assign(s.topology.n_unknowns(), 0.0);
  update_geometry(mesh);
}

LaplaceMotion::~LaplaceMotion() = default;
LaplaceMotion::LaplaceMotion(LaplaceMotion&&) noexcept = default;
LaplaceMotion& LaplaceMotion::operator=(LaplaceMotion&&) noexcept = default;

const MotionTopology& LaplaceMotion::topology() const { return impl_->topology; }

void LaplaceMotion::update_geometry(const TriMesh& mesh) {
  Impl& s = *impl_;
  EVOMESH_ASSERT(mesh.n_vertices() == s.topology.n_vertices);
  s.reference.assign(mesh.points(), mesh.points() + mesh.n_vertices());
  s.reference_tau();
  s.assemble(s.reference.data(), s.tau);
  s.solver.factorize();
  s.factor_is_reference = true;
}

LinearMotionReport LaplaceMotion::solve(std::vector<Vec3>& displacement) {
  Impl& s = *impl_;
  const MotionTopology& t = s.topology;
  EVOMESH_ASSERT(displacement.size() == t.n_vertices);
  LinearMotionReport report;
  report.n_unknowns = t.n_unknowns();
  report.solver = resolved_solver(s.options.solver, t.n_unknowns());
  if (t.n_unknowns() == 0) return report;
  // With tau = 1 the coefficients do not depend on the moved mesh: one solve is the answer.
  const int iterations = s.options.variable_diffusivity ? s.options.iterations : 1;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (iteration == 0 && !s.factor_is_reference) {
      s.assemble(s.reference.data(), s.tau);
      s.solver.factorize();
      s.factor_is_reference = true;
    }
    report.residual = 0.0;
    for (int c = 0; c < 2; ++c) {
      for (std::size_t r = 0; r < t.n_unknowns(); ++r) {
        double b = 0.0;
        for (int e = t.dirichlet_start[r]; e < t.dirichlet_start[r + 1]; ++e)
          b -= s.dirichlet_value[static_cast<std::size_t>(e)] *
               displacement[static_cast<std::size_t>(t.dirichlet_vertex[static_cast<std::size_t>(e)])][c];
        s.rhs[r] = b;
        s.x[r] = displacement[static_cast<std::size_t>(t.unknown2vertex[r])][c];
      }
      s.solver.solve(s.rhs.data(), s.x.data(), report);
      for (std::size_t r = 0; r < t.n_unknowns(); ++r)
        displacement[static_cast<std::size_t>(t.unknown2vertex[r])][c] = s.x[r];
    }
    report.iterations = iteration + 1;
    if (iteration + 1 < iterations) {
      // Section 6's iteration: tau of eq (5) on the moved mesh, stiffness on the unmoved one.
      s.moved.resize(t.n_vertices);
      for (std::size_t v = 0; v < t.n_vertices; ++v) s.moved[v] = s.reference[v] + displacement[v];
      element_diffusivity(t, s.moved.data(), s.tau_moved);
      s.assemble(s.reference.data(), s.tau_moved);
      s.solver.factorize();
      s.factor_is_reference = false;
    }
  }
  return report;
}

LinearMotionReport solve_laplace_motion(const TriMesh& mesh, std::vector<Vec3>& displacement,
                                        const LaplaceMotionOptions& options) {
  LaplaceMotion scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh::core2d
