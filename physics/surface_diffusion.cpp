#include "physics/surface_diffusion.h"

#include "common/error.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <map>

namespace evomesh::physics {

using core2d::HalfedgeHandle;
using core2d::TriMesh;
using core2d::VertexHandle;

namespace {

// The quarter turn counter-clockwise: the outward normal of a chain direction.
Point3 quarter_turn(const Point3& v) { return {-v[1], v[0], 0.0}; }
double cross2(const Point3& a, const Point3& b) { return a[0] * b[1] - a[1] * b[0]; }

// X_0 + R (X_1 - X_0), R the reflection across the wall line through X_0 along unit w.
Point3 mirror(const Point3& end, const Point3& neighbour, const Point3& wall) {
  const Point3 v = sub(neighbour, end);
  return add(end, sub(times(2.0 * dot(v, wall), wall), v));
}

// The chain with its two ghost vertices: extended[i + 1] is X_i.
std::vector<Point3> extend(const std::vector<Point3>& chain, const SurfaceDiffusionOptions& o) {
  const std::size_t n = chain.size();
  std::vector<Point3> x(n + 2);
  std::copy(chain.begin(), chain.end(), x.begin() + 1);
  x[0] = mirror(chain[0], chain[1], o.start_wall);
  x[n + 1] = mirror(chain[n - 1], chain[n - 2], o.end_wall);
  return x;
}

double menger_curvature(const Point3& a, const Point3& b, const Point3& c) {
  const Point3 u = sub(b, a), v = sub(c, b);
  return -2.0 * cross2(u, v) / (norm(u) * norm(v) * norm(sub(c, a)));
}

// The solid's area between the chain and two fixed points down its end walls, as a polygon
// (the chain runs with the solid on its right: the polygon is clockwise).
double solid_area(const std::vector<Point3>& chain, const Point3& below_start, const Point3& below_end) {
  std::vector<Point3> polygon(chain);
  polygon.push_back(below_end);
  polygon.push_back(below_start);
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) twice += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  return -0.5 * twice;
}

}  // namespace

std::vector<double> chain_curvature(const std::vector<Point3>& chain, const SurfaceDiffusionOptions& options) {
  EVOMESH_ASSERT(chain.size() >= 2);
  const std::vector<Point3> x = extend(chain, options);
  std::vector<double> kappa(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) kappa[i] = menger_curvature(x[i], x[i + 1], x[i + 2]);
  return kappa;
}

SurfaceDiffusionStep surface_diffusion_step(const std::vector<Point3>& chain, const std::vector<double>& energy_density,
                                            double dt, const SurfaceDiffusionOptions& options) {
  const std::size_t n = chain.size();
  EVOMESH_ASSERT(n >= 2 && energy_density.size() == n && dt >= 0.0);
  EVOMESH_ASSERT(options.mobility > 0.0 && options.surface_energy >= 0.0);
  const double B = options.mobility, gamma = options.surface_energy;
  const std::vector<Point3> x = extend(chain, options);

  SurfaceDiffusionStep step;
  step.normal.resize(n);
  step.dual_length.resize(n);
  step.chemical_potential.resize(n);
  std::vector<double> edge_length(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    edge_length[i] = norm(sub(chain[i + 1], chain[i]));
    EVOMESH_ASSERT_MSG(edge_length[i] > 0.0, "two consecutive chain vertices coincide");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Point3 N = times(0.5, quarter_turn(sub(x[i + 2], x[i])));
    const double length = norm(N);
    EVOMESH_ASSERT_MSG(length > 0.0, "a chain vertex with no normal (its neighbours coincide)");
    step.normal[i] = times(1.0 / length, N);
    step.dual_length[i] = (i == 0 || i + 1 == n) ? 0.5 * length : length;
  }
  step.curvature = chain_curvature(chain, options);
  for (std::size_t i = 0; i < n; ++i) step.chemical_potential[i] = energy_density[i] + gamma * step.curvature[i];

  // S as a symmetric tridiagonal matrix (diagonal and the coupling of i and i + 1): -1/l per edge.
  std::vector<double> s_diag(n, 0.0), s_off(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double c = 1.0 / edge_length[i];
    s_off[i] = c;
    s_diag[i] -= c;
    s_diag[i + 1] -= c;
  }
  auto apply_s = [&](const std::vector<double>& f) {
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) {
      double v = s_diag[i] * f[i];
      if (i > 0) v += s_off[i - 1] * f[i - 1];
      if (i + 1 < n) v += s_off[i] * f[i + 1];
      out[i] = v;
    }
    return out;
  };

  // (M + dt B gamma S M^-1 S) d = dt B S mu. (S M^-1 S)_ij = sum_k S_ik S_kj / m_k: five diagonals.
  std::map<std::pair<int, int>, double> entries;
  auto add_entry = [&](std::size_t i, std::size_t j, double v) { entries[{static_cast<int>(i), static_cast<int>(j)}] += v; };
  auto s_entry = [&](std::size_t i, std::size_t j) {
    if (i == j) return s_diag[i];
    if (i + 1 == j) return s_off[i];
    if (j + 1 == i) return s_off[j];
    return 0.0;
  };
  const double c = dt * B * gamma;
  for (std::size_t k = 0; k < n; ++k) {
    add_entry(k, k, step.dual_length[k]);
    if (c == 0.0) continue;
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = std::min(n - 1, k + 1);
    for (std::size_t i = lo; i <= hi; ++i)
      for (std::size_t j = lo; j <= hi; ++j) add_entry(i, j, c * s_entry(i, k) * s_entry(k, j) / step.dual_length[k]);
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const auto& [ij, v] : entries) triplets.emplace_back(ij.first, ij.second, v);
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  A.setFromTriplets(triplets.begin(), triplets.end());
  const std::vector<double> s_mu = apply_s(step.chemical_potential);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) rhs[static_cast<Eigen::Index>(i)] = dt * B * s_mu[i];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  EVOMESH_ASSERT_MSG(ldlt.info() == Eigen::Success, "the surface diffusion matrix is positive definite");
  const Eigen::VectorXd d = ldlt.solve(rhs);

  step.normal_displacement.resize(n);
  step.displacement.resize(n);
  std::vector<Point3> moved(n);
  for (std::size_t i = 0; i < n; ++i) {
    step.normal_displacement[i] = d[static_cast<Eigen::Index>(i)];
    step.displacement[i] = times(step.normal_displacement[i], step.normal[i]);
    moved[i] = add(chain[i], step.displacement[i]);
    const double shortest = std::min(i > 0 ? edge_length[i - 1] : edge_length[i], i + 1 < n ? edge_length[i] : edge_length[i - 1]);
    step.step_ratio = std::max(step.step_ratio, std::abs(step.normal_displacement[i]) / shortest);
  }
  // Fixed points one chain length down each wall (the end vertices move along the walls).
  double span = 0.0;
  for (double l : edge_length) span += l;
  const Point3 below_start = sub(chain.front(), times(span, options.start_wall));
  const Point3 below_end = sub(chain.back(), times(span, options.end_wall));
  step.area_change = solid_area(moved, below_start, below_end) - solid_area(chain, below_start, below_end);
  return step;
}

std::vector<VertexHandle> boundary_chain(const TriMesh& mesh, int tag) {
  // The boundary halfedges of the tag (face invalid): they run clockwise around the domain, the
  // outward side on their left. A chain has exactly one start (a halfedge whose predecessor along
  // the boundary has another tag).
  std::vector<HalfedgeHandle> tagged;
  for (HalfedgeHandle h : mesh.halfedges())
    if (mesh.is_boundary(h) && mesh.tag(mesh.edge_handle(h)) == tag) tagged.push_back(h);
  if (tagged.empty()) return {};
  HalfedgeHandle start;
  int n_starts = 0;
  for (HalfedgeHandle h : tagged) {
    if (mesh.tag(mesh.edge_handle(mesh.prev_halfedge_handle(h))) != tag) {
      start = h;
      ++n_starts;
    }
  }
  if (n_starts != 1) return {};
  std::vector<VertexHandle> chain{mesh.from_vertex_handle(start)};
  HalfedgeHandle h = start;
  std::size_t n_edges = 0;
  while (mesh.tag(mesh.edge_handle(h)) == tag) {
    chain.push_back(mesh.to_vertex_handle(h));
    ++n_edges;
    h = mesh.next_halfedge_handle(h);
    if (n_edges > tagged.size()) return {};
  }
  if (n_edges != tagged.size()) return {};
  return chain;
}

std::vector<Point3> chain_points(const TriMesh& mesh, const std::vector<VertexHandle>& chain) {
  std::vector<Point3> out;
  out.reserve(chain.size());
  for (VertexHandle v : chain) out.push_back(mesh.position(v.idx()));
  return out;
}

std::vector<double> chain_values(const std::vector<double>& per_vertex, const std::vector<VertexHandle>& chain) {
  std::vector<double> out;
  out.reserve(chain.size());
  for (VertexHandle v : chain) out.push_back(per_vertex[at(v.idx())]);
  return out;
}

int write_chain_displacement(TriMesh& mesh, const std::vector<VertexHandle>& chain, const std::vector<Point3>& displacement,
                             const std::string& name) {
  EVOMESH_ASSERT(chain.size() == displacement.size());
  int field = mesh.find_field(name);
  if (field < 0) field = mesh.add_field(FieldInfo{name, 2, TransferRule::Recompute});
  EVOMESH_ASSERT_MSG(mesh.field_info(field).components >= 2, "a displacement field needs 2 or 3 components");
  for (VertexHandle v : mesh.vertices()) mesh.field(v, field) = core2d::Vec3(0, 0, 0);
  for (std::size_t i = 0; i < chain.size(); ++i)
    mesh.field(chain[i], field) = core2d::Vec3(displacement[i][0], displacement[i][1], 0.0);
  return field;
}

double linear_growth_rate(double k, const SurfaceDiffusionOptions& o, double young, double poisson, double stress) {
  return o.mobility * k * k * k * (2.0 * (1.0 - poisson * poisson) * stress * stress / young - o.surface_energy * k);
}

double critical_wavenumber(const SurfaceDiffusionOptions& o, double young, double poisson, double stress) {
  return 2.0 * (1.0 - poisson * poisson) * stress * stress / (young * o.surface_energy);
}

}  // namespace evomesh::physics
