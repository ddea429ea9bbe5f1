#include "physics/elasticity.h"

#include "common/error.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace evomesh::physics {

using core2d::EdgeHandle;
using core2d::FaceHandle;
using core2d::HalfedgeHandle;
using core2d::TriMesh;
using core2d::VertexHandle;

ElasticBoundaryCondition ElasticBoundaryCondition::traction_of(double tx, double ty) {
  ElasticBoundaryCondition c;
  c.kind = ElasticBoundaryKind::Traction;
  c.traction = {tx, ty, 0.0};
  return c;
}

ElasticBoundaryCondition ElasticBoundaryCondition::roller(double g) {
  ElasticBoundaryCondition c;
  c.kind = ElasticBoundaryKind::Roller;
  c.normal_displacement = g;
  return c;
}

ElasticBoundaryCondition ElasticBoundaryCondition::fixed() {
  ElasticBoundaryCondition c;
  c.kind = ElasticBoundaryKind::Displacement;
  return c;
}

ElasticBoundaryCondition ElasticBoundaryCondition::prescribed(VectorField u) {
  ElasticBoundaryCondition c;
  c.kind = ElasticBoundaryKind::Displacement;
  c.displacement = std::move(u);
  return c;
}

Stress plane_strain_stress(const Strain& eps, double young, double poisson) {
  const double lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
  const double mu = young / (2.0 * (1.0 + poisson));
  const double trace = eps[0] + eps[1];
  return {lambda * trace + 2.0 * mu * eps[0], lambda * trace + 2.0 * mu * eps[1], mu * eps[2]};
}

double strain_energy_density(const Strain& eps, double young, double poisson) {
  const Stress s = plane_strain_stress(eps, young, poisson);
  return 0.5 * (s[0] * eps[0] + s[1] * eps[1] + s[2] * eps[2]);
}

const TriangleQuadrature& degree5_quadrature() {
  static const TriangleQuadrature rule = [] {
    TriangleQuadrature q;
    const double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506;
    const double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827;
    q.points = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {a1, b1, b1}, {b1, a1, b1}, {b1, b1, a1}, {a2, b2, b2}, {b2, a2, b2}, {b2, b2, a2}};
    q.weights = {0.225, w1, w1, w1, w2, w2, w2};
    return q;
  }();
  return rule;
}

namespace {

// The degree-2 rule: exact for the stiffness of an affine P2 element (B linear, B^T D B quadratic).
constexpr double kTwoThirds = 2.0 / 3.0, kOneSixth = 1.0 / 6.0;
const std::array<std::array<double, 3>, 3> kDegree2Points{{{kTwoThirds, kOneSixth, kOneSixth},
                                                            {kOneSixth, kTwoThirds, kOneSixth},
                                                            {kOneSixth, kOneSixth, kTwoThirds}}};

// One affine P2 triangle: its six nodes (header essay order), corners and barycentric gradients.
struct P2Element {
  std::array<int, 6> node{};
  std::array<Point3, 3> corner{};
  std::array<std::array<double, 2>, 3> grad_bary{};
  double area = 0.0;

  P2Element(const TriMesh& mesh, FaceHandle f) {
    const int n_vertices = static_cast<int>(mesh.n_vertices());
    const HalfedgeHandle h0 = mesh.halfedge_handle(f);
    const HalfedgeHandle h1 = mesh.next_halfedge_handle(h0);
    const HalfedgeHandle h2 = mesh.next_halfedge_handle(h1);
    const VertexHandle v0 = mesh.to_vertex_handle(h0), v1 = mesh.to_vertex_handle(h1), v2 = mesh.to_vertex_handle(h2);
    node = {v0.idx(), v1.idx(), v2.idx(), n_vertices + mesh.edge_handle(h1).idx(), n_vertices + mesh.edge_handle(h2).idx(),
            n_vertices + mesh.edge_handle(h0).idx()};
    const VertexHandle v[3] = {v0, v1, v2};
    for (int a = 0; a < 3; ++a) {
      const auto& p = mesh.point(v[a]);
      corner[at(a)] = {p[0], p[1], 0.0};
    }
    const double twice_area = (corner[1][0] - corner[0][0]) * (corner[2][1] - corner[0][1]) -
                              (corner[2][0] - corner[0][0]) * (corner[1][1] - corner[0][1]);
    EVOMESH_ASSERT_MSG(twice_area > 0.0, "an inverted or degenerate triangle");
    area = 0.5 * twice_area;
    for (int a = 0; a < 3; ++a) {
      const Point3& p = corner[at((a + 1) % 3)];
      const Point3& q = corner[at((a + 2) % 3)];
      grad_bary[at(a)] = {(p[1] - q[1]) / twice_area, (q[0] - p[0]) / twice_area};
    }
  }

  // The six shape functions at barycentric coordinates L.
  std::array<double, 6> shape(const std::array<double, 3>& L) const {
    return {L[0] * (2 * L[0] - 1), L[1] * (2 * L[1] - 1), L[2] * (2 * L[2] - 1), 4 * L[0] * L[1], 4 * L[1] * L[2], 4 * L[2] * L[0]};
  }
  // Their x and y derivatives at L.
  std::array<std::array<double, 2>, 6> shape_gradient(const std::array<double, 3>& L) const {
    std::array<std::array<double, 2>, 6> g{};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 2; ++c) g[at(a)][at(c)] = (4 * L[at(a)] - 1) * grad_bary[at(a)][at(c)];
    for (int m = 0; m < 3; ++m) {
      const int a = m, b = (m + 1) % 3;
      for (int c = 0; c < 2; ++c)
        g[at(3 + m)][at(c)] = 4 * (L[at(b)] * grad_bary[at(a)][at(c)] + L[at(a)] * grad_bary[at(b)][at(c)]);
    }
    return g;
  }
  Point3 position(const std::array<double, 3>& L) const {
    return {L[0] * corner[0][0] + L[1] * corner[1][0] + L[2] * corner[2][0],
            L[0] * corner[0][1] + L[1] * corner[1][1] + L[2] * corner[2][1], 0.0};
  }
};

// The displacements of an element's six nodes.
std::array<Point3, 6> element_displacements(const ElasticSolution& s, const P2Element& e, int n_vertices) {
  std::array<Point3, 6> u{};
  for (int a = 0; a < 6; ++a) {
    const int n = e.node[at(a)];
    u[at(a)] = n < n_vertices ? s.vertex_displacement[at(n)] : s.edge_displacement[at(n - n_vertices)];
  }
  return u;
}

Strain element_strain_at(const P2Element& e, const std::array<Point3, 6>& u, const std::array<double, 3>& L) {
  const auto g = e.shape_gradient(L);
  Strain eps{0, 0, 0};
  for (int a = 0; a < 6; ++a) {
    eps[0] += u[at(a)][0] * g[at(a)][0];
    eps[1] += u[at(a)][1] * g[at(a)][1];
    eps[2] += u[at(a)][0] * g[at(a)][1] + u[at(a)][1] * g[at(a)][0];
  }
  return eps;
}

// How a node's two components are held (header essay): in the basis Q = [n t] of a roller wall with
// u . n prescribed, or fully prescribed, or free.
enum class NodeHold { Free, Normal, Full };
struct NodeConstraint {
  NodeHold hold = NodeHold::Free;
  Point3 normal{1, 0, 0};   // Normal: the wall's unit outward normal (the first basis vector)
  double normal_value = 0;  // Normal: the prescribed u . n
  Point3 value{0, 0, 0};    // Full: the prescribed displacement
};

// The basis of a node: columns q0 = (Q00, Q10), q1 = (Q01, Q11); u = Q (q0 coefficient, q1 coefficient).
std::array<double, 4> node_basis(const NodeConstraint& c) {
  if (c.hold != NodeHold::Normal) return {1, 0, 0, 1};
  return {c.normal[0], -c.normal[1], c.normal[1], c.normal[0]};  // [n t], t = n turned a quarter
}

// Roller edges meeting at a vertex whose normals differ by more than this make a corner of two walls
// (the default corner angle of core2d::BuildOptions).
constexpr double kCornerAngle = 30.0 * M_PI / 180.0;

}  // namespace

ElasticSolution solve_elasticity(const TriMesh& mesh, const ElasticityOptions& options) {
  const double E = options.young, nu = options.poisson;
  EVOMESH_ASSERT_MSG(E > 0.0 && nu > -1.0 && nu < 0.5, "elastic constants out of range");
  const int n_vertices = static_cast<int>(mesh.n_vertices());
  const int n_nodes = n_vertices + static_cast<int>(mesh.n_edges());

  ElasticSolution out;
  out.young = E;
  out.poisson = nu;
  out.vertex_displacement.assign(mesh.n_vertices(), Point3{0, 0, 0});
  out.edge_displacement.assign(mesh.n_edges(), Point3{0, 0, 0});
  out.element_strain.assign(mesh.n_faces(), Strain{0, 0, 0});
  out.element_stress.assign(mesh.n_faces(), Stress{0, 0, 0});
  out.element_energy_density.assign(mesh.n_faces(), 0.0);
  out.vertex_strain.assign(mesh.n_vertices(), Strain{0, 0, 0});
  out.vertex_stress.assign(mesh.n_vertices(), Stress{0, 0, 0});
  out.vertex_energy_density.assign(mesh.n_vertices(), 0.0);

  // --- boundary conditions: loads in x, y per node, and each node's hold ----------------------------
  std::vector<double> load(2 * at(n_nodes), 0.0);
  std::vector<NodeConstraint> hold(at(n_nodes));
  struct RollerEdge { Point3 normal; double value; };  // normal: the outward normal times the length
  std::vector<std::vector<RollerEdge>> vertex_rollers(at(n_vertices));
  std::vector<int> vertex_displacement_tag(at(n_vertices), 0);
  std::vector<char> vertex_has_displacement(at(n_vertices), 0);
  auto prescribed_value = [](const ElasticBoundaryCondition& c, const Point3& x) {
    return c.displacement ? c.displacement(x) : Point3{0, 0, 0};
  };
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    const auto found = options.boundary.find(mesh.tag(e));
    if (found == options.boundary.end() || found->second.kind == ElasticBoundaryKind::Free) continue;
    const ElasticBoundaryCondition& c = found->second;
    HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    if (!mesh.face_handle(h).is_valid()) h = mesh.opposite_halfedge_handle(h);
    const VertexHandle p = mesh.from_vertex_handle(h), q = mesh.to_vertex_handle(h);
    const auto& xp = mesh.point(p);
    const auto& xq = mesh.point(q);
    // The domain is on the left of p -> q: the outward normal is the edge turned clockwise.
    const Point3 edge_normal_length{xq[1] - xp[1], xp[0] - xq[0], 0.0};
    const double length = norm(edge_normal_length);
    const Point3 edge_normal = times(1.0 / length, edge_normal_length);
    const int mid = n_vertices + e.idx();
    const Point3 midpoint{0.5 * (xp[0] + xq[0]), 0.5 * (xp[1] + xq[1]), 0.0};
    switch (c.kind) {
      case ElasticBoundaryKind::Free: break;
      case ElasticBoundaryKind::Traction:
        for (int k = 0; k < 2; ++k) {  // Simpson: exact for the quadratic shape functions times a constant
          load[2 * at(p.idx()) + at(k)] += length / 6.0 * c.traction[at(k)];
          load[2 * at(q.idx()) + at(k)] += length / 6.0 * c.traction[at(k)];
          load[2 * at(mid) + at(k)] += 2.0 * length / 3.0 * c.traction[at(k)];
        }
        break;
      case ElasticBoundaryKind::Roller:
        if (hold[at(mid)].hold == NodeHold::Free) hold[at(mid)] = {NodeHold::Normal, edge_normal, c.normal_displacement, {0, 0, 0}};
        for (VertexHandle v : {p, q}) vertex_rollers[at(v.idx())].push_back({edge_normal_length, c.normal_displacement});
        break;
      case ElasticBoundaryKind::Displacement:
        hold[at(mid)] = {NodeHold::Full, {1, 0, 0}, 0.0, prescribed_value(c, midpoint)};
        for (VertexHandle v : {p, q}) {
          // The smallest tag's condition at a vertex two Displacement tags share.
          if (vertex_has_displacement[at(v.idx())] && vertex_displacement_tag[at(v.idx())] <= mesh.tag(e)) continue;
          vertex_has_displacement[at(v.idx())] = 1;
          vertex_displacement_tag[at(v.idx())] = mesh.tag(e);
          const auto& x = mesh.point(v);
          hold[at(v.idx())] = {NodeHold::Full, {1, 0, 0}, 0.0, prescribed_value(c, Point3{x[0], x[1], 0.0})};
        }
        break;
    }
  }
  for (int v = 0; v < n_vertices; ++v) {
    if (vertex_has_displacement[at(v)] || vertex_rollers[at(v)].empty()) continue;
    const std::vector<RollerEdge>& walls = vertex_rollers[at(v)];
    // The two most different roller normals at v: a corner of two walls when they differ by more
    // than the mesh's corner angle, else one (possibly curved) wall with the mean normal.
    std::size_t i1 = 0, i2 = 0;
    double least = 2.0;
    for (std::size_t i = 0; i < walls.size(); ++i)
      for (std::size_t j = i + 1; j < walls.size(); ++j) {
        const double c = dot(walls[i].normal, walls[j].normal) / (norm(walls[i].normal) * norm(walls[j].normal));
        if (c < least) { least = c; i1 = i; i2 = j; }
      }
    if (least > std::cos(kCornerAngle)) {
      Point3 sum{0, 0, 0};
      for (const RollerEdge& w : walls) sum = add(sum, w.normal);
      hold[at(v)] = {NodeHold::Normal, times(1.0 / norm(sum), sum), walls[0].value, {0, 0, 0}};
      continue;
    }
    // A corner of two walls: n1 . u = g1 and n2 . u = g2 fix u.
    const Point3 a = times(1.0 / norm(walls[i1].normal), walls[i1].normal);
    const Point3 b = times(1.0 / norm(walls[i2].normal), walls[i2].normal);
    const double g1 = walls[i1].value, g2 = walls[i2].value;
    const double det = a[0] * b[1] - a[1] * b[0];
    hold[at(v)] = {NodeHold::Full, {1, 0, 0}, 0.0, {(g1 * b[1] - g2 * a[1]) / det, (a[0] * g2 - b[0] * g1) / det, 0.0}};
  }

  // --- unknowns: the free components of the nodes that live faces use ---------------------------------
  std::vector<char> used(at(n_nodes), 0);
  for (FaceHandle f : mesh.faces()) {
    const P2Element el(mesh, f);
    for (int n : el.node) used[at(n)] = 1;
  }
  std::vector<int> unknown(2 * at(n_nodes), -1);   // per (node, local component): its unknown, or -1
  std::vector<double> fixed_value(2 * at(n_nodes), 0.0);  // per (node, local component) when held
  int n_unknowns = 0;
  for (int n = 0; n < n_nodes; ++n) {
    if (!used[at(n)]) continue;
    const NodeConstraint& c = hold[at(n)];
    switch (c.hold) {
      case NodeHold::Free:
        unknown[2 * at(n)] = n_unknowns++;
        unknown[2 * at(n) + 1] = n_unknowns++;
        break;
      case NodeHold::Normal:
        fixed_value[2 * at(n)] = c.normal_value;
        unknown[2 * at(n) + 1] = n_unknowns++;
        break;
      case NodeHold::Full:
        fixed_value[2 * at(n)] = c.value[0];
        fixed_value[2 * at(n) + 1] = c.value[1];
        break;
    }
  }
  out.n_unknowns = n_unknowns;

  // --- assembly in the nodes' bases ------------------------------------------------------------------
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = E / (2.0 * (1.0 + nu));
  const Eigen::Matrix3d D = (Eigen::Matrix3d() << lambda + 2 * mu, lambda, 0, lambda, lambda + 2 * mu, 0, 0, 0, mu).finished();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(mesh.n_faces() * 144);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_unknowns);
  const TriangleQuadrature& rule5 = degree5_quadrature();
  for (FaceHandle f : mesh.faces()) {
    const P2Element el(mesh, f);
    Eigen::Matrix<double, 12, 12> K = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> F = Eigen::Matrix<double, 12, 1>::Zero();
    for (const auto& L : kDegree2Points) {
      const auto g = el.shape_gradient(L);
      Eigen::Matrix<double, 3, 12> B = Eigen::Matrix<double, 3, 12>::Zero();
      for (int a = 0; a < 6; ++a) {
        B(0, 2 * a) = g[at(a)][0];
        B(1, 2 * a + 1) = g[at(a)][1];
        B(2, 2 * a) = g[at(a)][1];
        B(2, 2 * a + 1) = g[at(a)][0];
      }
      K += (el.area / 3.0) * B.transpose() * D * B;
    }
    if (options.body_force) {
      for (std::size_t k = 0; k < rule5.points.size(); ++k) {
        const auto N = el.shape(rule5.points[k]);
        const Point3 force = options.body_force(el.position(rule5.points[k]));
        for (int a = 0; a < 6; ++a) {
          F(2 * a) += el.area * rule5.weights[k] * N[at(a)] * force[0];
          F(2 * a + 1) += el.area * rule5.weights[k] * N[at(a)] * force[1];
        }
      }
    }
    // K' = T^T K T, T block-diagonal with each node's basis Q.
    Eigen::Matrix<double, 12, 12> T = Eigen::Matrix<double, 12, 12>::Zero();
    for (int a = 0; a < 6; ++a) {
      const auto Q = node_basis(hold[at(el.node[at(a)])]);
      T(2 * a, 2 * a) = Q[0];
      T(2 * a, 2 * a + 1) = Q[1];
      T(2 * a + 1, 2 * a) = Q[2];
      T(2 * a + 1, 2 * a + 1) = Q[3];
    }
    const Eigen::Matrix<double, 12, 12> Kl = T.transpose() * K * T;
    const Eigen::Matrix<double, 12, 1> Fl = T.transpose() * F;
    for (int i = 0; i < 12; ++i) {
      const std::size_t gi = 2 * at(el.node[at(i / 2)]) + at(i % 2);
      const int I = unknown[gi];
      if (I < 0) continue;
      rhs[I] += Fl(i);
      for (int j = 0; j < 12; ++j) {
        const std::size_t gj = 2 * at(el.node[at(j / 2)]) + at(j % 2);
        const int J = unknown[gj];
        if (J >= 0) triplets.emplace_back(I, J, Kl(i, j));
        else rhs[I] -= Kl(i, j) * fixed_value[gj];
      }
    }
  }
  for (int n = 0; n < n_nodes; ++n) {
    const double lx = load[2 * at(n)], ly = load[2 * at(n) + 1];
    if (lx == 0.0 && ly == 0.0) continue;
    const auto Q = node_basis(hold[at(n)]);
    const double l0 = Q[0] * lx + Q[2] * ly, l1 = Q[1] * lx + Q[3] * ly;  // Q^T (lx, ly)
    if (unknown[2 * at(n)] >= 0) rhs[unknown[2 * at(n)]] += l0;
    if (unknown[2 * at(n) + 1] >= 0) rhs[unknown[2 * at(n) + 1]] += l1;
  }

  // --- the solve ---------------------------------------------------------------------------------------
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_unknowns);
  if (n_unknowns > 0) {
    Eigen::SparseMatrix<double> A(n_unknowns, n_unknowns);
    A.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    bool ok = ldlt.info() == Eigen::Success;
    if (ok) {
      const Eigen::VectorXd& pivots = ldlt.vectorD();
      const double largest = pivots.cwiseAbs().maxCoeff();
      ok = pivots.minCoeff() > options.singular_pivot * largest;
    }
    if (!ok) {
      out.status = ElasticityStatus::Singular;
      return out;
    }
    x = ldlt.solve(rhs);
  }

  // --- the fields --------------------------------------------------------------------------------------
  for (int n = 0; n < n_nodes; ++n) {
    if (!used[at(n)]) continue;
    double q[2];
    for (int k = 0; k < 2; ++k) {
      const int I = unknown[2 * at(n) + at(k)];
      q[k] = I >= 0 ? x[I] : fixed_value[2 * at(n) + at(k)];
    }
    const auto Q = node_basis(hold[at(n)]);
    const Point3 u{Q[0] * q[0] + Q[1] * q[1], Q[2] * q[0] + Q[3] * q[1], 0.0};
    if (n < n_vertices) out.vertex_displacement[at(n)] = u;
    else out.edge_displacement[at(n - n_vertices)] = u;
  }
  std::vector<double> angle_sum(mesh.n_vertices(), 0.0);
  for (FaceHandle f : mesh.faces()) {
    const P2Element el(mesh, f);
    const auto u = element_displacements(out, el, n_vertices);
    const Strain centroid = element_strain_at(el, u, {1.0 / 3, 1.0 / 3, 1.0 / 3});
    out.element_strain[at(f.idx())] = centroid;
    out.element_stress[at(f.idx())] = plane_strain_stress(centroid, E, nu);
    double w = 0.0;
    for (const auto& L : kDegree2Points) w += strain_energy_density(element_strain_at(el, u, L), E, nu) / 3.0;
    out.element_energy_density[at(f.idx())] = w;
    out.strain_energy += w * el.area;
    for (int a = 0; a < 3; ++a) {
      std::array<double, 3> L{0, 0, 0};
      L[at(a)] = 1.0;
      const Strain eps = element_strain_at(el, u, L);
      const Point3 e1 = sub(el.corner[at((a + 1) % 3)], el.corner[at(a)]);
      const Point3 e2 = sub(el.corner[at((a + 2) % 3)], el.corner[at(a)]);
      const double angle = std::atan2(e1[0] * e2[1] - e1[1] * e2[0], dot(e1, e2));
      const int v = el.node[at(a)];
      for (int k = 0; k < 3; ++k) out.vertex_strain[at(v)][at(k)] += angle * eps[at(k)];
      angle_sum[at(v)] += angle;
    }
  }
  for (VertexHandle v : mesh.vertices()) {
    const double weight = angle_sum[at(v.idx())];
    if (weight <= 0.0) continue;
    Strain& eps = out.vertex_strain[at(v.idx())];
    for (double& c : eps) c /= weight;
    out.vertex_stress[at(v.idx())] = plane_strain_stress(eps, E, nu);
    out.vertex_energy_density[at(v.idx())] = strain_energy_density(eps, E, nu);
  }
  return out;
}

Point3 displacement_at(const TriMesh& mesh, const ElasticSolution& solution, FaceHandle f, const std::array<double, 3>& bary) {
  const P2Element el(mesh, f);
  const auto u = element_displacements(solution, el, static_cast<int>(mesh.n_vertices()));
  const auto N = el.shape(bary);
  Point3 out{0, 0, 0};
  for (int a = 0; a < 6; ++a) out = add(out, times(N[at(a)], u[at(a)]));
  return out;
}

Strain strain_at(const TriMesh& mesh, const ElasticSolution& solution, FaceHandle f, const std::array<double, 3>& bary) {
  const P2Element el(mesh, f);
  return element_strain_at(el, element_displacements(solution, el, static_cast<int>(mesh.n_vertices())), bary);
}

}  // namespace evomesh::physics
