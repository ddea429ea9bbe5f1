#include "core2d/length_density.h"

#include "core2d/common/error.h"
#include "core2d/common/multigrid.h"
#include "core2d/tri_mesh.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace evomesh::core2d {

const char* to_string(LaplaceSolver solver) {
  switch (solver) {
    case LaplaceSolver::Auto: return "auto";
    case LaplaceSolver::SparseCholesky: return "sparse-cholesky";
    case LaplaceSolver::ConjugateGradientIncompleteCholesky: return "cg-incomplete-cholesky";
    case LaplaceSolver::ConjugateGradientDiagonal: return "cg-diagonal";
    case LaplaceSolver::ConjugateGradientMultigrid: return "cg-multigrid";
  }
  return "?";
}

// --- the shared solver -----------------------------------------------------------------------------

namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Auto, from measurements on 2 shared cores (Release; the whole compute_boundary_density call,
// assembly included; tolerance 1e-10; cold start):
//   2D rectangle 1e5 vertices: LDLT 0.5-0.9 s, CG+IC 0.8 s (282 it), CG+diagonal 0.65 s (1134 it)
//                5e5 vertices: LDLT 5.2 s, CG+IC 19 s (618 it), CG+diagonal 10.6 s (2498 it)
//                1e6 vertices: LDLT 13.6 s (1.3 GB peak), CG+diagonal 34 s (3496 it)
//   2D disk-in-duct (bench_evomesh rho-duct, CPU seconds):
//                1.2e4 unknowns: LDLT 0.07 s, CG+multigrid 0.06 s (12 it)
//                5.1e4 unknowns: LDLT 0.19 s, CG+multigrid 0.24 s (14 it)
//                1.4e5 unknowns: LDLT 1.17 s, CG+multigrid 0.86 s (12 it)
//                5.7e5 unknowns: LDLT 7.4-8.4 s, CG+multigrid 3.2-3.5 s (14 it)
//   3D box       1e5 vertices: LDLT 181 s, CG+IC 0.42 s (67 it), CG+diagonal 0.16 s (117 it)
//                1e6 vertices: CG+IC 8.2 s (134 it), CG+diagonal 5.0 s (241 it; 1.5 s assembly)
// In 2D the AMD-ordered factorization wins up to about 1e5 unknowns; beyond, its fill (n log n) and
// time (n^1.5) grow faster than multigrid's linear cost, whose iteration count stays flat. In 3D the
// fill grows like n^(4/3) and the diagonal preconditioner wins: Eigen's incomplete Cholesky halves the
// iterations, but its two triangular solves cost more than the iterations they save. It keeps the
// natural ordering (the mesh's own): with AMD ordering it was five times slower in 2D.
constexpr std::size_t kDirectLimit2d = 100000;  // unknowns: LDLT up to this, CG+multigrid above

LaplaceSolver choose_solver(LaplaceSolver asked, int dimension, std::size_t n) {
  if (asked != LaplaceSolver::Auto) return asked;
  if (dimension == 3) return LaplaceSolver::ConjugateGradientDiagonal;
  return n <= kDirectLimit2d ? LaplaceSolver::SparseCholesky : LaplaceSolver::ConjugateGradientMultigrid;
}

// The hierarchy, then preconditioned CG (core2d/common/multigrid.h).
bool run_multigrid_cg(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, const LaplaceOptions& options,
                      LaplaceReport& report) {
  MultigridPreconditioner m;
  if (!m.setup(a)) return false;
  const MultigridCgResult r = multigrid_cg(m, a, b, x, options.tolerance, options.max_iterations);
  report.iterations = r.iterations;
  report.converged = r.converged;
  return true;
}

template <class Solver>
bool run_cg(Solver& cg, const SparseMatrix& matrix, const Eigen::VectorXd& b, Eigen::VectorXd& x,
            const LaplaceOptions& options, LaplaceReport& report) {
  cg.setTolerance(options.tolerance);
  if (options.max_iterations > 0) cg.setMaxIterations(options.max_iterations);
  cg.compute(matrix);
  if (cg.info() != Eigen::Success) return false;
  x = cg.solveWithGuess(b, x);
  report.iterations = static_cast<int>(cg.iterations());
  report.converged = cg.info() == Eigen::Success;
  return true;
}

}  // namespace

LaplaceReport solve_laplace_system(const LaplaceSystem& system, std::vector<double>& x, double low, double high,
                                   const LaplaceOptions& options, int dimension) {
  EVOMESH_ASSERT(dimension == 2 || dimension == 3);
  EVOMESH_ASSERT(low <= high);
  EVOMESH_ASSERT(system.column_start.size() == system.n + 1 && system.rhs.size() == system.n && x.size() == system.n);
  EVOMESH_ASSERT(options.tolerance > 0.0);
  LaplaceReport report;
  report.n_unknowns = system.n;
  if (system.n == 0) return report;
  report.solver = choose_solver(options.solver, dimension, system.n);

  const Eigen::Index n = static_cast<Eigen::Index>(system.n);
  const Eigen::Index nnz = static_cast<Eigen::Index>(system.row_index.size());
  SparseMatrix matrix(n, n);
  matrix.resizeNonZeros(nnz);
  std::copy(system.column_start.begin(), system.column_start.end(), matrix.outerIndexPtr());
  std::copy(system.row_index.begin(), system.row_index.end(), matrix.innerIndexPtr());
  std::copy(system.value.begin(), system.value.end(), matrix.valuePtr());

  const Eigen::Map<const Eigen::VectorXd> b(system.rhs.data(), n);
  Eigen::VectorXd solution = Eigen::Map<const Eigen::VectorXd>(x.data(), n);

  if (report.solver == LaplaceSolver::SparseCholesky) {
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(matrix);
    if (ldlt.info() == Eigen::Success) solution = ldlt.solve(b);
    else report.solver = LaplaceSolver::ConjugateGradientDiagonal;  // not SPD: a degenerate mesh
  }
  if (report.solver == LaplaceSolver::ConjugateGradientMultigrid) {
    // A hierarchy that cannot be built (a zero diagonal, a singular coarse matrix): fall back.
    if (!run_multigrid_cg(matrix, b, solution, options, report)) report.solver = LaplaceSolver::ConjugateGradientDiagonal;
  }
  if (report.solver == LaplaceSolver::ConjugateGradientIncompleteCholesky) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
        cg;
    // An incomplete factorization can break down where the complete one would not: fall back.
    if (!run_cg(cg, matrix, b, solution, options, report)) report.solver = LaplaceSolver::ConjugateGradientDiagonal;
  }
  if (report.solver == LaplaceSolver::ConjugateGradientDiagonal) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
    if (!run_cg(cg, matrix, b, solution, options, report)) report.converged = false;
  }

  const double b_norm = b.norm();
  const double r_norm = (b - matrix * solution).norm();
  report.residual = b_norm > 0.0 ? r_norm / b_norm : r_norm;
  if (!std::isfinite(report.residual)) report.converged = false;
  // Values within roundoff of the range are clamped silently; only real overshoots are counted.
  const double roundoff = 1e-12 * std::max(std::abs(low), std::abs(high));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = solution[i];
    const double clamped = std::isnan(r) ? 0.5 * (low + high) : std::clamp(r, low, high);
    if (std::isnan(r) || std::abs(r - clamped) > roundoff) ++report.n_clamped;
    x[static_cast<std::size_t>(i)] = clamped;
  }
  return report;
}

// --- 2D --------------------------------------------------------------------------------------------

namespace {

constexpr int kNotUnknown = -1;

bool live_face(const TriMesh& mesh, FaceHandle f) { return f.is_valid() && !mesh.status(f).deleted(); }

// Half the cotangent of the angle opposite halfedge h in its face (0 without a live face): the
// face's share of -K_ij for the edge of h.
double half_cotangent(const TriMesh& mesh, HalfedgeHandle h) {
  const FaceHandle f = mesh.face_handle(h);
  if (!live_face(mesh, f)) return 0.0;
  const Vec3& k = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  const Vec3 u = mesh.point(mesh.from_vertex_handle(h)) - k;
  const Vec3 w = mesh.point(mesh.to_vertex_handle(h)) - k;
  const double twice_area = std::abs(u[0] * w[1] - u[1] * w[0]);
  EVOMESH_ASSERT_MSG(twice_area > 0.0, "degenerate triangle " + std::to_string(f.idx()));
  return 0.5 * (u[0] * w[0] + u[1] * w[1]) / twice_area;
}

// Vertex index -> 1 for a vertex on a live boundary edge.
std::vector<std::uint8_t> boundary_vertices(const TriMesh& mesh) {
  std::vector<std::uint8_t> on_boundary(mesh.n_vertices(), 0);
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    on_boundary[static_cast<std::size_t>(mesh.from_vertex_handle(h).idx())] = 1;
    on_boundary[static_cast<std::size_t>(mesh.to_vertex_handle(h).idx())] = 1;
  }
  return on_boundary;
}

// Solves for every live vertex not on the boundary, with the rho of the boundary vertices as
// Dirichlet data, and writes the clamped result.
LaplaceReport solve_interior(TriMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  double sum = 0.0;
  std::size_t n_boundary = 0;
  std::vector<int> vertex2unknown(mesh.n_vertices(), kNotUnknown);
  std::vector<VertexHandle> unknown2vertex;
  for (VertexHandle v : mesh.vertices()) {
    if (on_boundary[static_cast<std::size_t>(v.idx())]) {
      const double r = mesh.rho(v);
      EVOMESH_ASSERT_MSG(r > 0.0 && std::isfinite(r), "boundary rho must be positive and finite");
      low = std::min(low, r);
      high = std::max(high, r);
      sum += r;
      ++n_boundary;
    } else if (!mesh.is_isolated(v)) {
      vertex2unknown[static_cast<std::size_t>(v.idx())] = static_cast<int>(unknown2vertex.size());
      unknown2vertex.push_back(v);
    }
  }
  mesh.set_has_rho(true);
  LaplaceSystem system;
  system.n = unknown2vertex.size();
  if (system.n == 0) return LaplaceReport{};
  EVOMESH_ASSERT_MSG(n_boundary > 0, "interior vertices without a boundary");

  // Exact column sizes first, so the arrays are allocated once.
  system.column_start.assign(system.n + 1, 0);
  for (std::size_t c = 0; c < system.n; ++c) {
    int size = 1;
    for (VertexHandle w : mesh.vv_range(unknown2vertex[c]))
      if (vertex2unknown[static_cast<std::size_t>(w.idx())] != kNotUnknown) ++size;
    system.column_start[c + 1] = system.column_start[c] + size;
  }
  const std::size_t nnz = static_cast<std::size_t>(system.column_start[system.n]);
  system.row_index.resize(nnz);
  system.value.resize(nnz);
  system.rhs.assign(system.n, 0.0);

  std::vector<std::pair<int, double>> column;
  for (std::size_t c = 0; c < system.n; ++c) {
    column.clear();
    double diagonal = 0.0;
    double rhs = 0.0;
    for (HalfedgeHandle h : mesh.voh_range(unknown2vertex[c])) {
      const double weight = half_cotangent(mesh, h) + half_cotangent(mesh, mesh.opposite_halfedge_handle(h));
      const VertexHandle w = mesh.to_vertex_handle(h);
      diagonal += weight;
      const int row = vertex2unknown[static_cast<std::size_t>(w.idx())];
      if (row != kNotUnknown) column.emplace_back(row, -weight);
      else rhs += weight * mesh.rho(w);
    }
    column.emplace_back(static_cast<int>(c), diagonal);
    std::sort(column.begin(), column.end());
    std::size_t k = static_cast<std::size_t>(system.column_start[c]);
    for (const auto& [row, value] : column) {
      system.row_index[k] = row;
      system.value[k] = value;
      ++k;
    }
    system.rhs[c] = rhs;
  }

  // Initial guess for CG: the current rho when there is one, else the boundary mean.
  const bool warm = mesh.has_rho();
  std::vector<double> x(system.n);
  for (std::size_t c = 0; c < system.n; ++c) {
    const double r = mesh.rho(unknown2vertex[c]);
    x[c] = warm && std::isfinite(r) ? std::clamp(r, low, high) : sum / static_cast<double>(n_boundary);
  }
  const LaplaceReport report = solve_laplace_system(system, x, low, high, options, 2);
  for (std::size_t c = 0; c < system.n; ++c) mesh.set_rho(unknown2vertex[c], x[c]);
  return report;
}

std::string format_point(const Vec3& p) {
  std::ostringstream s;
  s.precision(10);
  s << "(" << p[0] << ", " << p[1] << ")";
  return s.str();
}

std::string format_value(double value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

}  // namespace

LaplaceReport compute_boundary_density(TriMesh& mesh, const LaplaceOptions& options) {
  std::vector<double> length_sum(mesh.n_vertices(), 0.0);
  std::vector<int> n_edges(mesh.n_vertices(), 0);
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    const double length = mesh.calc_edge_length(e);
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    for (VertexHandle v : {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h)}) {
      length_sum[static_cast<std::size_t>(v.idx())] += length;
      ++n_edges[static_cast<std::size_t>(v.idx())];
    }
  }
  std::vector<std::uint8_t> on_boundary(mesh.n_vertices(), 0);
  for (VertexHandle v : mesh.vertices()) {
    const std::size_t i = static_cast<std::size_t>(v.idx());
    if (n_edges[i] == 0) continue;
    on_boundary[i] = 1;
    mesh.set_rho(v, length_sum[i] / n_edges[i]);
  }
  return solve_interior(mesh, on_boundary, options);
}

LaplaceReport solve_laplace_interior(TriMesh& mesh, const LaplaceOptions& options) {
  return solve_interior(mesh, boundary_vertices(mesh), options);
}

void set_uniform_density(TriMesh& mesh, double h) {
  EVOMESH_ASSERT_MSG(h > 0.0 && std::isfinite(h), "a uniform length density must be positive and finite");
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, h);
  mesh.set_has_rho(true);
}

void set_density(TriMesh& mesh, const std::function<double(const Vec3&)>& rho_of_point) {
  EVOMESH_ASSERT(static_cast<bool>(rho_of_point));
  std::vector<double> values;
  values.reserve(mesh.n_vertices());
  for (VertexHandle v : mesh.vertices()) {
    const double r = rho_of_point(mesh.point(v));
    if (!(r > 0.0 && std::isfinite(r)))
      throw std::invalid_argument("length density at " + format_point(mesh.point(v)) + " is " + format_value(r) +
                                  ": it must be positive and finite");
    values.push_back(r);
  }
  std::size_t k = 0;
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, values[k++]);
  mesh.set_has_rho(true);
}

void set_density_from_field(TriMesh& mesh, const std::string& field_name) {
  const int field = mesh.find_field(field_name);
  if (field < 0 || mesh.field_info(field).components != 1)
    throw InputError("", 0, "no scalar field '" + field_name + "'");
  for (VertexHandle v : mesh.vertices()) {
    const double r = mesh.field(v, field)[0];
    if (!(r > 0.0 && std::isfinite(r)))
      throw InputError("", 0, "field '" + field_name + "' is " + format_value(r) + " at vertex " +
                                  std::to_string(mesh.id(v)) + ": a length density must be positive and finite");
  }
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, mesh.field(v, field)[0]);
  mesh.set_has_rho(true);
}

LaplaceReport compute_density(TriMesh& mesh, const LengthDensityOptions& options) {
  switch (options.source) {
    case DensitySource::Boundary: return compute_boundary_density(mesh, options.laplace);
    case DensitySource::Uniform: set_uniform_density(mesh, options.uniform_length); break;
    case DensitySource::Analytic: set_density(mesh, options.analytic); break;
    case DensitySource::Field: set_density_from_field(mesh, options.field_name); break;
  }
  return LaplaceReport{};
}

}  // namespace evomesh::core2d
