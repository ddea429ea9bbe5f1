#include "physics/navier_stokes.h"

#include "common/error.h"
#include "core2d/point_location.h"
#include "physics/elasticity.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace evomesh::physics {

using core2d::CurveKind;
using core2d::EdgeHandle;
using core2d::FaceHandle;
using core2d::HalfedgeHandle;
using core2d::TriMesh;
using core2d::VertexHandle;

FlowBoundaryCondition FlowBoundaryCondition::no_slip() {
  FlowBoundaryCondition c;
  c.kind = FlowBoundaryKind::Velocity;
  return c;
}

FlowBoundaryCondition FlowBoundaryCondition::prescribed(FlowVectorField u) {
  FlowBoundaryCondition c;
  c.kind = FlowBoundaryKind::Velocity;
  c.velocity = std::move(u);
  return c;
}

FlowBoundaryCondition FlowBoundaryCondition::do_nothing() { return {}; }

FlowBoundaryCondition FlowBoundaryCondition::traction_of(FlowVectorField g) {
  FlowBoundaryCondition c;
  c.kind = FlowBoundaryKind::Traction;
  c.traction = std::move(g);
  return c;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The six P2 shape functions at reference coordinates (xi, eta) (L0 = 1 - xi - eta, L1 = xi,
// L2 = eta), and their xi and eta derivatives; local order v0 v1 v2, v0v1, v1v2, v2v0.
struct ReferenceShape {
  std::array<double, 6> value{}, dxi{}, deta{};
  std::array<double, 3> linear{};  // the P1 pressure shape functions L0, L1, L2

  ReferenceShape(double xi, double eta) {
    const double L0 = 1.0 - xi - eta, L1 = xi, L2 = eta;
    value = {L0 * (2 * L0 - 1), L1 * (2 * L1 - 1), L2 * (2 * L2 - 1), 4 * L0 * L1, 4 * L1 * L2, 4 * L2 * L0};
    dxi = {-(4 * L0 - 1), 4 * L1 - 1, 0.0, 4 * (L0 - L1), 4 * L2, -4 * L2};
    deta = {-(4 * L0 - 1), 0.0, 4 * L2 - 1, -4 * L1, 4 * L1, 4 * (L0 - L2)};
    linear = {L0, L1, L2};
  }
};

// The cell map's Jacobian at a reference point, its determinant and the physical gradients of the
// six shape functions.
struct CellJacobian {
  double jxx = 0, jxy = 0, jyx = 0, jyy = 0, det = 0;
  std::array<std::array<double, 2>, 6> gradient{};

  CellJacobian(const std::array<Point3, 6>& x, const ReferenceShape& s) {
    for (int a = 0; a < 6; ++a) {
      jxx += x[at(a)][0] * s.dxi[at(a)];
      jxy += x[at(a)][0] * s.deta[at(a)];
      jyx += x[at(a)][1] * s.dxi[at(a)];
      jyy += x[at(a)][1] * s.deta[at(a)];
    }
    det = jxx * jyy - jxy * jyx;
    for (int a = 0; a < 6; ++a) {
      gradient[at(a)][0] = (jyy * s.dxi[at(a)] - jyx * s.deta[at(a)]) / det;
      gradient[at(a)][1] = (-jxy * s.dxi[at(a)] + jxx * s.deta[at(a)]) / det;
    }
  }
};

Point3 map_point(const std::array<Point3, 6>& x, const ReferenceShape& s) {
  Point3 p{0, 0, 0};
  for (int a = 0; a < 6; ++a) p = add(p, times(s.value[at(a)], x[at(a)]));
  return p;
}

// The mid-edge node of e: on the circle for an edge of a Circle curve (when curved), else the
// chord's midpoint.
Point3 edge_node_position(const TriMesh& mesh, EdgeHandle e, bool curved) {
  const auto m = mesh.calc_edge_midpoint(e);
  const int c = mesh.curve(e);
  if (curved && c >= 0 && c < static_cast<int>(mesh.curves().size()) && mesh.curves()[at(c)].kind == CurveKind::Circle) {
    const auto p = core2d::project_to_curve(mesh.curves()[at(c)], m);
    return {p[0], p[1], 0.0};
  }
  return {m[0], m[1], 0.0};
}

bool is_curved_edge(const TriMesh& mesh, EdgeHandle e) {
  const int c = mesh.curve(e);
  return c >= 0 && c < static_cast<int>(mesh.curves().size()) && mesh.curves()[at(c)].kind == CurveKind::Circle;
}

// How far reference coordinates are outside the reference triangle (0 inside).
double violation(const CellPoint& c) { return std::max({-c.xi, -c.eta, c.xi + c.eta - 1.0, 0.0}); }

constexpr int kLocal = 15;  // 6 velocity nodes x 2 components, then 3 pressures
constexpr int kPoints = 7;  // Dunavant's degree-5 rule

using LocalMatrix = Eigen::Matrix<double, kLocal, kLocal>;
using LocalVector = Eigen::Matrix<double, kLocal, 1>;

}  // namespace

std::vector<Point3> velocity_node_positions(const TriMesh& mesh, bool curved) {
  const int n_vertices = static_cast<int>(mesh.n_vertices());
  std::vector<Point3> out(mesh.n_vertices() + mesh.n_edges(), Point3{0, 0, 0});
  for (VertexHandle v : mesh.vertices()) out[at(v.idx())] = mesh.position(v.idx());
  for (EdgeHandle e : mesh.edges()) out[at(n_vertices + e.idx())] = edge_node_position(mesh, e, curved);
  return out;
}

// --- the solver's mesh-dependent structure ------------------------------------------------------------
struct NavierStokes::Impl {
  // One live cell: its nodes, its geometry, its quadrature data, its unknowns and their places in A.
  struct Cell {
    FaceHandle face;
    std::array<int, 6> node{};    // velocity nodes (local order of the essay)
    std::array<int, 3> vertex{};  // pressure vertices (= node[0..2])
    std::array<Point3, 6> x{};    // geometric nodes
    bool curved = false;
    std::array<double, kPoints> dx{};                                      // weight * |cell| measure
    std::array<std::array<std::array<double, 2>, 6>, kPoints> gradient{};  // physical shape gradients
    std::array<int, kLocal> unknown{};                                     // -1: prescribed or pinned
  };
  // A natural edge with a traction to integrate.
  struct TractionEdge {
    int tag = 0;
    std::array<int, 3> node{};  // from, to, mid
    std::array<Point3, 3> x{};
  };

  int n_vertices = 0, n_edges = 0, n_nodes = 0;
  std::vector<Cell> cells;
  std::vector<int> face2cell;             // per face slot: index in cells, or -1
  std::vector<Point3> node_position;      // per node
  std::vector<char> node_used;            // per node
  std::vector<int> node_velocity_tag;     // per node: the Velocity tag that prescribes it, or -1
  std::vector<int> velocity_unknown;      // per (node, component): unknown or -1
  std::vector<int> pressure_unknown;      // per vertex: unknown or -1
  std::vector<double> pressure_weight;    // per vertex: int L_v (for the zero mean)
  int pinned_vertex = -1;                 // a pinned pressure when no boundary is natural
  std::vector<TractionEdge> traction_edges;
  std::array<ReferenceShape, kPoints> shape_at_point{
      ReferenceShape(0, 0), ReferenceShape(0, 0), ReferenceShape(0, 0), ReferenceShape(0, 0),
      ReferenceShape(0, 0), ReferenceShape(0, 0), ReferenceShape(0, 0)};
  std::array<double, kPoints> weight{};
  double area = 0.0;

  Eigen::SparseMatrix<double> matrix;     // the saddle matrix (pattern fixed)
  std::vector<int> value_position;        // per cell, kLocal x kLocal: the entry's index in the values
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  bool analyzed = false;
  std::vector<double> residual;           // full: 2 per node, then 1 per vertex
  bool has_residual = false;
  mutable FaceHandle last_face;           // the start of the next walk
  // A bucket grid of the cells' bounding boxes, built on the first walk that fails (the walk stops
  // at the boundary: behind the cylinder, seen from the front, it cannot reach the point).
  mutable std::vector<std::vector<int>> bucket;
  mutable double grid_x0 = 0, grid_y0 = 0, grid_step = 1;
  mutable int grid_nx = 0, grid_ny = 0;
  CellPoint search_grid(const Point3& p) const;

  // What an assembly needs besides the state.
  struct Terms {
    double mass = 0.0;                    // sigma: the coefficient of u^{n+1} in du/dt
    const std::vector<Point3>* history = nullptr;   // h per node: du/dt = sigma u - h
    bool convection = false;
    bool newton = false;                  // linearise (u.grad)u fully; else convect with `convecting`
    const std::vector<Point3>* convecting = nullptr;  // per node, when not newton
    double time = 0.0;
    bool viscosity = true;                // false: no viscous term (the L2 projection)
    bool loads = true;                    // false: no body force, no traction (the L2 projection)
  };

  Point3 node_value(const FlowState& s, int n) const {
    return n < n_vertices ? s.vertex_velocity[at(n)] : s.edge_velocity[at(n - n_vertices)];
  }
  Point3& node_value(FlowState& s, int n) const {
    return n < n_vertices ? s.vertex_velocity[at(n)] : s.edge_velocity[at(n - n_vertices)];
  }
  std::vector<Point3> node_values(const FlowState& s) const {
    std::vector<Point3> out(at(n_nodes), Point3{0, 0, 0});
    for (int n = 0; n < n_nodes; ++n) out[at(n)] = node_value(s, n);
    return out;
  }

  void build(const TriMesh& mesh, const NavierStokesOptions& options);
  void impose_velocity(FlowState& s, const NavierStokesOptions& options, double time) const;
  void assemble(const FlowState& s, const NavierStokesOptions& options, const Terms& terms, bool with_matrix);
  void shift_pressure(FlowState& s) const;
  CellPoint invert(const Cell& c, const Point3& p) const;
  CellPoint locate(const TriMesh& mesh, const Point3& p) const;
  void evaluate(const FlowState& s, const CellPoint& where, Point3* u, double* p) const;
  // Assembles, factorises and applies the correction of the free unknowns to s, repeatedly until the
  // correction is below the tolerance (once when `linear`); then the residual of the final state.
  NewtonReport iterate(FlowState& s, const NavierStokesOptions& options, const Terms& terms, bool linear, SolverCost& cost, bool reuse_factorization = false);
  double free_residual() const;
};

void NavierStokes::Impl::build(const TriMesh& mesh, const NavierStokesOptions& options) {
  n_vertices = static_cast<int>(mesh.n_vertices());
  n_edges = static_cast<int>(mesh.n_edges());
  n_nodes = n_vertices + n_edges;
  node_position = velocity_node_positions(mesh, options.curved_boundary);
  node_used.assign(at(n_nodes), 0);
  const TriangleQuadrature& rule = degree5_quadrature();
  for (int q = 0; q < kPoints; ++q) {
    shape_at_point[at(q)] = ReferenceShape(rule.points[at(q)][1], rule.points[at(q)][2]);
    weight[at(q)] = rule.weights[at(q)];
  }

  // Cells and their geometry.
  face2cell.assign(mesh.n_faces(), -1);
  for (FaceHandle f : mesh.faces()) {
    Cell c;
    c.face = f;
    const HalfedgeHandle h0 = mesh.halfedge_handle(f);
    const HalfedgeHandle h1 = mesh.next_halfedge_handle(h0);
    const HalfedgeHandle h2 = mesh.next_halfedge_handle(h1);
    const EdgeHandle e[3] = {mesh.edge_handle(h1), mesh.edge_handle(h2), mesh.edge_handle(h0)};
    c.node = {mesh.to_vertex_handle(h0).idx(), mesh.to_vertex_handle(h1).idx(), mesh.to_vertex_handle(h2).idx(),
              n_vertices + e[0].idx(), n_vertices + e[1].idx(), n_vertices + e[2].idx()};
    c.vertex = {c.node[0], c.node[1], c.node[2]};
    for (int a = 0; a < 6; ++a) {
      c.x[at(a)] = node_position[at(c.node[at(a)])];
      node_used[at(c.node[at(a)])] = 1;
    }
    for (int m = 0; m < 3; ++m) c.curved = c.curved || (options.curved_boundary && is_curved_edge(mesh, e[m]));
    for (int q = 0; q < kPoints; ++q) {
      const CellJacobian J(c.x, shape_at_point[at(q)]);
      EVOMESH_ASSERT_MSG(J.det > 0.0, "an inverted or degenerate (curved) cell");
      c.dx[at(q)] = 0.5 * weight[at(q)] * J.det;
      c.gradient[at(q)] = J.gradient;
      area += c.dx[at(q)];
    }
    face2cell[at(f.idx())] = static_cast<int>(cells.size());
    cells.push_back(c);
  }
  if (!cells.empty()) last_face = cells.front().face;

  // Boundary conditions: which nodes are prescribed, which edges carry a traction.
  node_velocity_tag.assign(at(n_nodes), -1);
  bool any_natural = false;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e)) continue;
    const int tag = mesh.tag(e);
    const auto found = options.boundary.find(tag);
    HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    if (!mesh.face_handle(h).is_valid()) h = mesh.opposite_halfedge_handle(h);
    const int from = mesh.from_vertex_handle(h).idx(), to = mesh.to_vertex_handle(h).idx(), mid = n_vertices + e.idx();
    if (found != options.boundary.end() && found->second.kind == FlowBoundaryKind::Velocity) {
      node_velocity_tag[at(mid)] = tag;
      for (int v : {from, to}) {
        // The smallest tag's value at a vertex two Velocity tags share.
        if (node_velocity_tag[at(v)] < 0 || tag < node_velocity_tag[at(v)]) node_velocity_tag[at(v)] = tag;
      }
      continue;
    }
    any_natural = true;
    if (found != options.boundary.end() && found->second.traction) {
      TractionEdge t;
      t.tag = tag;
      t.node = {from, to, mid};
      for (int k = 0; k < 3; ++k) t.x[at(k)] = node_position[at(t.node[at(k)])];
      traction_edges.push_back(t);
    }
  }

  // Unknowns: the free velocity components, then the pressures (one pinned when none is natural).
  velocity_unknown.assign(2 * at(n_nodes), -1);
  pressure_unknown.assign(at(n_vertices), -1);
  int n_unknowns = 0;
  for (int n = 0; n < n_nodes; ++n) {
    if (!node_used[at(n)] || node_velocity_tag[at(n)] >= 0) continue;
    velocity_unknown[2 * at(n)] = n_unknowns++;
    velocity_unknown[2 * at(n) + 1] = n_unknowns++;
  }
  for (int v = 0; v < n_vertices; ++v) {
    if (!node_used[at(v)]) continue;
    if (!any_natural && pinned_vertex < 0) {
      pinned_vertex = v;
      continue;
    }
    pressure_unknown[at(v)] = n_unknowns++;
  }
  pressure_weight.assign(at(n_vertices), 0.0);
  for (Cell& c : cells) {
    for (int a = 0; a < 6; ++a)
      for (int k = 0; k < 2; ++k) c.unknown[at(2 * a + k)] = velocity_unknown[2 * at(c.node[at(a)]) + at(k)];
    for (int b = 0; b < 3; ++b) c.unknown[at(12 + b)] = pressure_unknown[at(c.vertex[at(b)])];
    for (int q = 0; q < kPoints; ++q)
      for (int b = 0; b < 3; ++b) pressure_weight[at(c.vertex[at(b)])] += c.dx[at(q)] * shape_at_point[at(q)].linear[at(b)];
  }

  // The pattern, and every cell's places in the value array.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(cells.size() * (12 * 12 + 2 * 12 * 3));
  for (const Cell& c : cells)
    for (int i = 0; i < kLocal; ++i) {
      if (c.unknown[at(i)] < 0) continue;
      for (int j = 0; j < kLocal; ++j)
        if (c.unknown[at(j)] >= 0 && (i < 12 || j < 12)) triplets.emplace_back(c.unknown[at(i)], c.unknown[at(j)], 1.0);
    }
  matrix.resize(n_unknowns, n_unknowns);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  matrix.makeCompressed();
  value_position.assign(cells.size() * kLocal * kLocal, -1);
  const int* outer = matrix.outerIndexPtr();
  const int* inner = matrix.innerIndexPtr();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const Cell& c = cells[k];
    for (int j = 0; j < kLocal; ++j) {
      const int J = c.unknown[at(j)];
      if (J < 0) continue;
      for (int i = 0; i < kLocal; ++i) {
        const int I = c.unknown[at(i)];
        if (I < 0 || (i >= 12 && j >= 12)) continue;
        const int* begin = inner + outer[J];
        const int* end = inner + outer[J + 1];
        const int* found = std::lower_bound(begin, end, I);
        EVOMESH_ASSERT(found != end && *found == I);
        value_position[k * kLocal * kLocal + at(i * kLocal + j)] = static_cast<int>(found - inner);
      }
    }
  }
  residual.assign(2 * at(n_nodes) + at(n_vertices), 0.0);
}

void NavierStokes::Impl::impose_velocity(FlowState& s, const NavierStokesOptions& options, double time) const {
  for (int n = 0; n < n_nodes; ++n) {
    const int tag = node_velocity_tag[at(n)];
    if (tag < 0) continue;
    const FlowBoundaryCondition& c = options.boundary.at(tag);
    Point3 u = c.velocity ? c.velocity(node_position[at(n)], time) : Point3{0, 0, 0};
    u[2] = 0.0;
    node_value(s, n) = u;
  }
}

void NavierStokes::Impl::assemble(const FlowState& s, const NavierStokesOptions& options, const Terms& terms, bool with_matrix) {
  const double nu = terms.viscosity ? options.viscosity : 0.0;
  std::fill(residual.begin(), residual.end(), 0.0);
  double* values = matrix.valuePtr();
  if (with_matrix) std::fill(values, values + matrix.nonZeros(), 0.0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const Cell& c = cells[k];
    std::array<Point3, 6> u{}, w{}, h{};
    std::array<double, 3> p{};
    for (int a = 0; a < 6; ++a) {
      u[at(a)] = node_value(s, c.node[at(a)]);
      if (terms.convecting) w[at(a)] = (*terms.convecting)[at(c.node[at(a)])];
      if (terms.history) h[at(a)] = (*terms.history)[at(c.node[at(a)])];
    }
    for (int b = 0; b < 3; ++b) p[at(b)] = s.vertex_pressure[at(c.vertex[at(b)])];
    LocalMatrix K = LocalMatrix::Zero();
    LocalVector R = LocalVector::Zero();
    for (int q = 0; q < kPoints; ++q) {
      const ReferenceShape& S = shape_at_point[at(q)];
      const auto& G = c.gradient[at(q)];
      const double dx = c.dx[at(q)];
      // u, grad u (Du[i][j] = du_i/dx_j), p, the convecting velocity, the history, the force.
      double uq[2] = {0, 0}, Du[2][2] = {{0, 0}, {0, 0}}, wq[2] = {0, 0}, hq[2] = {0, 0}, pq = 0;
      for (int a = 0; a < 6; ++a) {
        for (int i = 0; i < 2; ++i) {
          uq[i] += S.value[at(a)] * u[at(a)][at(i)];
          wq[i] += S.value[at(a)] * w[at(a)][at(i)];
          hq[i] += S.value[at(a)] * h[at(a)][at(i)];
          for (int j = 0; j < 2; ++j) Du[i][j] += u[at(a)][at(i)] * G[at(a)][at(j)];
        }
      }
      for (int b = 0; b < 3; ++b) pq += S.linear[at(b)] * p[at(b)];
      if (terms.newton) { wq[0] = uq[0]; wq[1] = uq[1]; }
      double fq[2] = {0, 0};
      if (terms.loads && options.body_force) {
        const Point3 f = options.body_force(map_point(c.x, S), terms.time);
        fq[0] = f[0];
        fq[1] = f[1];
      }
      const double divergence = Du[0][0] + Du[1][1];
      double momentum[2];  // the terms tested with N_a
      for (int i = 0; i < 2; ++i) {
        momentum[i] = terms.mass * uq[i] - hq[i] - fq[i];
        if (terms.convection) momentum[i] += wq[0] * Du[i][0] + wq[1] * Du[i][1];
      }
      for (int a = 0; a < 6; ++a)
        for (int i = 0; i < 2; ++i)
          R(2 * a + i) += dx * (S.value[at(a)] * momentum[i] + nu * (Du[i][0] * G[at(a)][0] + Du[i][1] * G[at(a)][1]) -
                                pq * G[at(a)][at(i)]);
      for (int b = 0; b < 3; ++b) R(12 + b) -= dx * S.linear[at(b)] * divergence;
      if (!with_matrix) continue;
      for (int a = 0; a < 6; ++a) {
        const double Na = S.value[at(a)];
        for (int b = 0; b < 6; ++b) {
          const double Nb = S.value[at(b)];
          double diagonal = terms.mass * Na * Nb + nu * (G[at(a)][0] * G[at(b)][0] + G[at(a)][1] * G[at(b)][1]);
          if (terms.convection) diagonal += Na * (wq[0] * G[at(b)][0] + wq[1] * G[at(b)][1]);
          K(2 * a, 2 * b) += dx * diagonal;
          K(2 * a + 1, 2 * b + 1) += dx * diagonal;
          if (terms.convection && terms.newton)  // (du . grad) u
            for (int i = 0; i < 2; ++i)
              for (int j = 0; j < 2; ++j) K(2 * a + i, 2 * b + j) += dx * Na * Nb * Du[i][j];
        }
        for (int b = 0; b < 3; ++b)
          for (int i = 0; i < 2; ++i) {
            const double coupling = -dx * S.linear[at(b)] * G[at(a)][at(i)];
            K(2 * a + i, 12 + b) += coupling;
            K(12 + b, 2 * a + i) += coupling;
          }
      }
    }
    for (int a = 0; a < 6; ++a)
      for (int i = 0; i < 2; ++i) residual[2 * at(c.node[at(a)]) + at(i)] += R(2 * a + i);
    for (int b = 0; b < 3; ++b) residual[2 * at(n_nodes) + at(c.vertex[at(b)])] += R(12 + b);
    if (!with_matrix) continue;
    const int* place = value_position.data() + k * kLocal * kLocal;
    for (int i = 0; i < kLocal; ++i)
      for (int j = 0; j < kLocal; ++j) {
        const int at_ij = place[i * kLocal + j];
        if (at_ij >= 0) values[at_ij] += K(i, j);
      }
  }
  // Natural loads: -<g, v> on the traction edges, three-point Gauss along the (possibly curved) edge.
  static const double gauss_s[3] = {0.5 - std::sqrt(0.15), 0.5, 0.5 + std::sqrt(0.15)};
  static const double gauss_w[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  for (const TractionEdge& t : traction_edges) {
    if (!terms.loads) break;
    const FlowBoundaryCondition& c = options.boundary.at(t.tag);
    for (int g = 0; g < 3; ++g) {
      const double sg = gauss_s[g];
      const double phi[3] = {(1 - sg) * (1 - 2 * sg), sg * (2 * sg - 1), 4 * sg * (1 - sg)};
      const double dphi[3] = {4 * sg - 3, 4 * sg - 1, 4 - 8 * sg};
      Point3 x{0, 0, 0}, dxds{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        x = add(x, times(phi[k], t.x[at(k)]));
        dxds = add(dxds, times(dphi[k], t.x[at(k)]));
      }
      const Point3 traction = c.traction(x, terms.time);
      const double ds = gauss_w[g] * norm(dxds);
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 2; ++i) residual[2 * at(t.node[at(k)]) + at(i)] -= ds * phi[k] * traction[at(i)];
    }
  }
}

void NavierStokes::Impl::shift_pressure(FlowState& s) const {
  if (pinned_vertex < 0) return;
  double integral = 0.0, total = 0.0;
  for (int v = 0; v < n_vertices; ++v) {
    integral += pressure_weight[at(v)] * s.vertex_pressure[at(v)];
    total += pressure_weight[at(v)];
  }
  const double mean = total > 0 ? integral / total : 0.0;
  for (int v = 0; v < n_vertices; ++v)
    if (node_used[at(v)]) s.vertex_pressure[at(v)] -= mean;
}

CellPoint NavierStokes::Impl::invert(const Cell& c, const Point3& p) const {
  // Start from the affine map of the corners, then Newton on the quadratic map.
  const Point3 &a = c.x[0], &b = c.x[1], &d = c.x[2];
  const double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
  double xi = ((p[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (p[1] - a[1])) / det;
  double eta = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
  if (c.curved) {
    // Newton converges from the affine start for a point in or near the cell. For a point far from
    // it the quadratic map's extension may have no preimage there, and the iterates wander: one of
    // them can land inside the reference triangle. Only an iterate that maps to p counts; otherwise
    // the affine coordinates say how far outside the point is.
    const double affine_xi = xi, affine_eta = eta;
    for (int iteration = 0; iteration < 20; ++iteration) {
      const ReferenceShape S(xi, eta);
      const CellJacobian J(c.x, S);
      const Point3 r = sub(p, map_point(c.x, S));
      const double dxi = (J.jyy * r[0] - J.jxy * r[1]) / J.det;
      const double deta = (-J.jyx * r[0] + J.jxx * r[1]) / J.det;
      xi += dxi;
      eta += deta;
      if (std::abs(dxi) + std::abs(deta) < 1e-14) break;
    }
    const double size = std::sqrt(std::abs(det));
    if (!(norm(sub(p, map_point(c.x, ReferenceShape(xi, eta)))) <= 1e-9 * size)) {
      xi = affine_xi;
      eta = affine_eta;
    }
  }
  CellPoint out;
  out.face = c.face;
  out.xi = xi;
  out.eta = eta;
  constexpr double slack = -1e-10;
  out.inside = xi >= slack && eta >= slack && 1.0 - xi - eta >= slack;
  return out;
}

CellPoint NavierStokes::Impl::locate(const TriMesh& mesh, const Point3& p) const {
  EVOMESH_ASSERT(!cells.empty());
  if (!last_face.is_valid() || mesh.status(last_face).deleted()) last_face = cells.front().face;
  const core2d::Location found = core2d::locate_point(mesh, core2d::Vec3(p[0], p[1], 0.0), last_face);
  FaceHandle f = found.face;
  if (found.kind == core2d::LocationKind::OnVertex) {
    f = FaceHandle();
    for (FaceHandle g : mesh.vf_range(found.vertex)) { f = g; break; }
  }
  if (!f.is_valid() || face2cell[at(f.idx())] < 0) f = cells.front().face;
  CellPoint best = invert(cells[at(face2cell[at(f.idx())])], p);
  if (!best.inside) {
    // The curved cells differ from their straight triangles near the circle: try the cells around.
    const FaceHandle start = f;
    for (VertexHandle v : mesh.fv_range(start))
      for (FaceHandle g : mesh.vf_range(v)) {
        const CellPoint c = invert(cells[at(face2cell[at(g.idx())])], p);
        if (c.inside || violation(c) < violation(best)) best = c;
        if (best.inside) break;
      }
  }
  if (!best.inside) {
    // The walk was stopped by the boundary (a hole between the start and the point), or the point
    // is outside the domain: the grid finds the cell, or the nearest one.
    const CellPoint found_in_grid = search_grid(p);
    if (found_in_grid.inside || violation(found_in_grid) < violation(best)) best = found_in_grid;
  }
  last_face = best.face;
  return best;
}

CellPoint NavierStokes::Impl::search_grid(const Point3& p) const {
  if (bucket.empty()) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const Cell& c : cells)
      for (const Point3& x : c.x)
        for (int k = 0; k < 2; ++k) {
          lo[k] = std::min(lo[k], x[at(k)]);
          hi[k] = std::max(hi[k], x[at(k)]);
        }
    const double width = std::max(hi[0] - lo[0], 1e-300), height = std::max(hi[1] - lo[1], 1e-300);
    grid_step = std::sqrt(width * height / static_cast<double>(std::max<std::size_t>(cells.size(), 1)));
    grid_nx = std::max(1, static_cast<int>(std::ceil(width / grid_step)));
    grid_ny = std::max(1, static_cast<int>(std::ceil(height / grid_step)));
    grid_x0 = lo[0];
    grid_y0 = lo[1];
    bucket.assign(at(grid_nx * grid_ny), {});
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double clo[2] = {1e300, 1e300}, chi[2] = {-1e300, -1e300};
      for (const Point3& x : cells[k].x)
        for (int d = 0; d < 2; ++d) {
          clo[d] = std::min(clo[d], x[at(d)]);
          chi[d] = std::max(chi[d], x[at(d)]);
        }
      const int i0 = std::clamp(static_cast<int>((clo[0] - grid_x0) / grid_step), 0, grid_nx - 1);
      const int i1 = std::clamp(static_cast<int>((chi[0] - grid_x0) / grid_step), 0, grid_nx - 1);
      const int j0 = std::clamp(static_cast<int>((clo[1] - grid_y0) / grid_step), 0, grid_ny - 1);
      const int j1 = std::clamp(static_cast<int>((chi[1] - grid_y0) / grid_step), 0, grid_ny - 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) bucket[at(j * grid_nx + i)].push_back(static_cast<int>(k));
    }
  }
  const int pi = std::clamp(static_cast<int>((p[0] - grid_x0) / grid_step), 0, grid_nx - 1);
  const int pj = std::clamp(static_cast<int>((p[1] - grid_y0) / grid_step), 0, grid_ny - 1);
  CellPoint best;
  double least = 1e300;
  // The point's bucket, then rings around it until a cell holds the point or a ring was searched
  // after the nearest candidate.
  for (int ring = 0; ring <= std::max(grid_nx, grid_ny); ++ring) {
    for (int j = pj - ring; j <= pj + ring; ++j)
      for (int i = pi - ring; i <= pi + ring; ++i) {
        if (i < 0 || j < 0 || i >= grid_nx || j >= grid_ny) continue;
        if (std::max(std::abs(i - pi), std::abs(j - pj)) != ring) continue;
        for (int k : bucket[at(j * grid_nx + i)]) {
          const CellPoint c = invert(cells[at(k)], p);
          if (c.inside) return c;
          if (violation(c) < least) {
            least = violation(c);
            best = c;
          }
        }
      }
    if (best.face.is_valid() && ring >= 1) break;
  }
  return best;
}

void NavierStokes::Impl::evaluate(const FlowState& s, const CellPoint& where, Point3* u, double* p) const {
  const Cell& c = cells[at(face2cell[at(where.face.idx())])];
  const ReferenceShape S(where.xi, where.eta);
  if (u) {
    *u = {0, 0, 0};
    for (int a = 0; a < 6; ++a) *u = add(*u, times(S.value[at(a)], node_value(s, c.node[at(a)])));
  }
  if (p) {
    *p = 0.0;
    for (int b = 0; b < 3; ++b) *p += S.linear[at(b)] * s.vertex_pressure[at(c.vertex[at(b)])];
  }
}

// --- the solver ---------------------------------------------------------------------------------------
NavierStokes::NavierStokes(const TriMesh& mesh, NavierStokesOptions options)
    : mesh_(mesh), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  EVOMESH_ASSERT_MSG(options_.viscosity > 0.0, "the viscosity must be positive");
  impl_->build(mesh_, options_);
  cost_.n_unknowns = static_cast<int>(impl_->matrix.rows());
  cost_.n_nonzeros = static_cast<std::size_t>(impl_->matrix.nonZeros());
  state_.vertex_velocity.assign(mesh_.n_vertices(), Point3{0, 0, 0});
  state_.edge_velocity.assign(mesh_.n_edges(), Point3{0, 0, 0});
  state_.vertex_pressure.assign(mesh_.n_vertices(), 0.0);
  impl_->impose_velocity(state_, options_, 0.0);
}

NavierStokes::~NavierStokes() = default;

void NavierStokes::set_state(const FlowState& state, const FlowState* previous, double previous_dt) {
  EVOMESH_ASSERT(state.vertex_velocity.size() == mesh_.n_vertices() && state.edge_velocity.size() == mesh_.n_edges() &&
                 state.vertex_pressure.size() == mesh_.n_vertices());
  state_ = state;
  has_previous_ = previous != nullptr;
  if (previous) {
    EVOMESH_ASSERT(previous->vertex_velocity.size() == mesh_.n_vertices() && previous->edge_velocity.size() == mesh_.n_edges());
    EVOMESH_ASSERT(previous_dt > 0.0);
    previous_ = *previous;
    previous_dt_ = previous_dt;
  }
  impl_->has_residual = false;
}


NewtonReport NavierStokes::Impl::iterate(FlowState& s, const NavierStokesOptions& options, const Terms& terms, bool linear,
                                         SolverCost& cost, bool reuse_factorization) {
  NewtonReport report;
  const int n_unknowns = static_cast<int>(matrix.rows());
  const int iterations = linear ? 1 : std::max(1, options.max_newton_iterations);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    auto start = std::chrono::steady_clock::now();
    assemble(s, options, terms, !reuse_factorization);
    cost.assemble_seconds += seconds_since(start);
    Eigen::VectorXd rhs(n_unknowns);
    for (int n = 0; n < n_nodes; ++n)
      for (int i = 0; i < 2; ++i) {
        const int I = velocity_unknown[2 * at(n) + at(i)];
        if (I >= 0) rhs[I] = -residual[2 * at(n) + at(i)];
      }
    for (int v = 0; v < n_vertices; ++v)
      if (pressure_unknown[at(v)] >= 0) rhs[pressure_unknown[at(v)]] = -residual[2 * at(n_nodes) + at(v)];
    start = std::chrono::steady_clock::now();
    if (!analyzed) {
      lu.setPivotThreshold(options.pivot_threshold);
      lu.analyzePattern(matrix);
      analyzed = true;
      cost.analyze_seconds += seconds_since(start);
      start = std::chrono::steady_clock::now();
    }
    if (!reuse_factorization) {  // (reuse: the caller knows the matrix is the last one factorised)
      lu.factorize(matrix);
      cost.factorize_seconds += seconds_since(start);
      ++cost.n_factorizations;
      EVOMESH_ASSERT_MSG(lu.info() == Eigen::Success, "the saddle matrix is singular: is every cell's pressure held?");
    }
    start = std::chrono::steady_clock::now();
    const Eigen::VectorXd delta = lu.solve(rhs);
    cost.solve_seconds += seconds_since(start);
    double largest_du = 0, largest_u = 0, largest_dp = 0, largest_p = 0;
    for (int n = 0; n < n_nodes; ++n) {
      Point3& u = node_value(s, n);
      for (int i = 0; i < 2; ++i) {
        const int I = velocity_unknown[2 * at(n) + at(i)];
        if (I >= 0) {
          u[at(i)] += delta[I];
          largest_du = std::max(largest_du, std::abs(delta[I]));
        }
        largest_u = std::max(largest_u, std::abs(u[at(i)]));
      }
    }
    for (int v = 0; v < n_vertices; ++v) {
      const int I = pressure_unknown[at(v)];
      if (I >= 0) {
        s.vertex_pressure[at(v)] += delta[I];
        largest_dp = std::max(largest_dp, std::abs(delta[I]));
      }
    }
    shift_pressure(s);
    for (int v = 0; v < n_vertices; ++v) largest_p = std::max(largest_p, std::abs(s.vertex_pressure[at(v)]));
    const double correction = std::max(largest_u > 0 ? largest_du / largest_u : largest_du, largest_p > 0 ? largest_dp / largest_p : largest_dp);
    report.corrections.push_back(correction);
    report.iterations = iteration + 1;
    if (linear || correction < options.newton_tolerance) {
      report.converged = true;
      break;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  assemble(s, options, terms, false);
  cost.assemble_seconds += seconds_since(start);
  has_residual = true;
  report.residual = free_residual();
  return report;
}

double NavierStokes::Impl::free_residual() const {
  double largest = 0.0;
  for (int n = 0; n < n_nodes; ++n)
    for (int i = 0; i < 2; ++i)
      if (velocity_unknown[2 * at(n) + at(i)] >= 0) largest = std::max(largest, std::abs(residual[2 * at(n) + at(i)]));
  for (int v = 0; v < n_vertices; ++v)
    if (pressure_unknown[at(v)] >= 0) largest = std::max(largest, std::abs(residual[2 * at(n_nodes) + at(v)]));
  return largest;
}

NewtonReport NavierStokes::solve_steady() {
  impl_->impose_velocity(state_, options_, state_.time);
  Impl::Terms terms;
  terms.convection = options_.convection;
  terms.newton = options_.convection;
  terms.time = state_.time;
  const NewtonReport report = impl_->iterate(state_, options_, terms, !options_.convection, cost_);
  has_previous_ = false;
  return report;
}

FlowState NavierStokes::project_divergence_free(const FlowState& state) { return project(state, false); }

std::pair<FlowState, FlowState> NavierStokes::project_divergence_free(const FlowState& a, const FlowState& b) {
  FlowState pa = project(a, false);
  return {std::move(pa), project(b, true)};  // the same matrix: factorised once
}

FlowState NavierStokes::project(const FlowState& state, bool reuse) {
  EVOMESH_ASSERT(state.vertex_velocity.size() == mesh_.n_vertices() && state.edge_velocity.size() == mesh_.n_edges() &&
                 state.vertex_pressure.size() == mesh_.n_vertices());
  // min ||u - u*||_L2 subject to (q, div u) = 0 for every P1 q and u = u_D on the Velocity tags:
  // the saddle system [M -B^T; -B 0] [u; lambda] = [M u*; 0], one linear "step" with the mass term
  // alone (sigma = 1, h = u*), no viscosity, no convection, no loads.
  FlowState out = state;
  impl_->impose_velocity(out, options_, out.time);
  const std::vector<Point3> target = impl_->node_values(state);
  Impl::Terms terms;
  terms.mass = 1.0;
  terms.history = &target;
  terms.viscosity = false;
  terms.loads = false;
  terms.time = out.time;
  impl_->iterate(out, options_, terms, true, cost_, reuse);
  out.vertex_pressure = state.vertex_pressure;  // lambda is no pressure: the state's is kept
  impl_->has_residual = false;
  return out;
}

FlowStepReport NavierStokes::step(double dt) {
  EVOMESH_ASSERT_MSG(dt > 0.0, "the time step must be positive");
  FlowStepReport report;
  report.dt = dt;
  report.order = has_previous_ ? 2 : 1;
  const std::vector<Point3> now = impl_->node_values(state_);
  std::vector<Point3> history(now.size()), extrapolated;
  Impl::Terms terms;
  if (report.order == 2) {
    const double omega = dt / previous_dt_;
    const std::vector<Point3> before = impl_->node_values(previous_);
    terms.mass = (1 + 2 * omega) / (1 + omega) / dt;
    const double c1 = (1 + omega) / dt, c2 = omega * omega / (1 + omega) / dt;
    for (std::size_t n = 0; n < now.size(); ++n) history[n] = sub(times(c1, now[n]), times(c2, before[n]));
    if (options_.time_convection == ConvectionTreatment::Extrapolated) {
      extrapolated.resize(now.size());
      for (std::size_t n = 0; n < now.size(); ++n) extrapolated[n] = sub(times(1 + omega, now[n]), times(omega, before[n]));
    }
  } else {
    terms.mass = 1.0 / dt;
    for (std::size_t n = 0; n < now.size(); ++n) history[n] = times(1.0 / dt, now[n]);
    if (options_.time_convection == ConvectionTreatment::Extrapolated) extrapolated = now;
  }
  terms.history = &history;
  terms.convection = options_.convection;
  const bool newton = options_.convection && options_.time_convection == ConvectionTreatment::Newton;
  terms.newton = newton;
  if (options_.convection && !newton) terms.convecting = &extrapolated;
  previous_ = state_;
  previous_dt_ = dt;
  has_previous_ = true;
  state_.time += dt;
  terms.time = state_.time;
  report.time = state_.time;
  impl_->impose_velocity(state_, options_, state_.time);
  report.newton = impl_->iterate(state_, options_, terms, !newton, cost_);
  return report;
}

FlowForce NavierStokes::force(int tag) const {
  FlowForce out;
  if (!impl_->has_residual) return out;
  std::vector<char> on_tag(at(impl_->n_nodes), 0);
  for (EdgeHandle e : mesh_.edges()) {
    if (!mesh_.is_boundary(e) || mesh_.tag(e) != tag) continue;
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    on_tag[at(mesh_.from_vertex_handle(h).idx())] = 1;
    on_tag[at(mesh_.to_vertex_handle(h).idx())] = 1;
    on_tag[at(impl_->n_vertices + e.idx())] = 1;
  }
  for (int n = 0; n < impl_->n_nodes; ++n) {
    if (!on_tag[at(n)]) continue;
    out.x -= impl_->residual[2 * at(n)];
    out.y -= impl_->residual[2 * at(n) + 1];
  }
  return out;
}

CellPoint NavierStokes::locate(const Point3& x) const { return impl_->locate(mesh_, x); }

Point3 NavierStokes::velocity_at(const Point3& x) const {
  Point3 u{0, 0, 0};
  impl_->evaluate(state_, impl_->locate(mesh_, x), &u, nullptr);
  return u;
}

double NavierStokes::pressure_at(const Point3& x) const {
  double p = 0.0;
  impl_->evaluate(state_, impl_->locate(mesh_, x), nullptr, &p);
  return p;
}

std::vector<double> NavierStokes::vertex_vorticity() const {
  std::vector<double> omega(mesh_.n_vertices(), 0.0), angle_sum(mesh_.n_vertices(), 0.0);
  const double corners[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  for (const Impl::Cell& c : impl_->cells) {
    for (int a = 0; a < 3; ++a) {
      const CellJacobian J(c.x, ReferenceShape(corners[a][0], corners[a][1]));
      double value = 0.0;
      for (int b = 0; b < 6; ++b) {
        const Point3 u = impl_->node_value(state_, c.node[at(b)]);
        value += u[1] * J.gradient[at(b)][0] - u[0] * J.gradient[at(b)][1];
      }
      const Point3 e1 = sub(c.x[at((a + 1) % 3)], c.x[at(a)]);
      const Point3 e2 = sub(c.x[at((a + 2) % 3)], c.x[at(a)]);
      const double angle = std::atan2(e1[0] * e2[1] - e1[1] * e2[0], dot(e1, e2));
      omega[at(c.vertex[at(a)])] += angle * value;
      angle_sum[at(c.vertex[at(a)])] += angle;
    }
  }
  for (std::size_t v = 0; v < omega.size(); ++v)
    if (angle_sum[v] > 0) omega[v] /= angle_sum[v];
  return omega;
}

NavierStokes::Errors NavierStokes::errors(const std::function<Point3(const Point3&)>& velocity,
                                          const std::function<std::array<double, 4>(const Point3&)>& velocity_gradient,
                                          const std::function<double(const Point3&)>& pressure) const {
  Errors out;
  for (const Impl::Cell& c : impl_->cells) {
    for (int q = 0; q < kPoints; ++q) {
      const ReferenceShape& S = impl_->shape_at_point[at(q)];
      const auto& G = c.gradient[at(q)];
      const Point3 x = map_point(c.x, S);
      double u[2] = {0, 0}, Du[4] = {0, 0, 0, 0}, p = 0;
      for (int a = 0; a < 6; ++a) {
        const Point3 ua = impl_->node_value(state_, c.node[at(a)]);
        for (int i = 0; i < 2; ++i) {
          u[i] += S.value[at(a)] * ua[at(i)];
          for (int j = 0; j < 2; ++j) Du[2 * i + j] += ua[at(i)] * G[at(a)][at(j)];
        }
      }
      for (int b = 0; b < 3; ++b) p += S.linear[at(b)] * state_.vertex_pressure[at(c.vertex[at(b)])];
      const double dx = c.dx[at(q)];
      out.divergence_l2 += dx * (Du[0] + Du[3]) * (Du[0] + Du[3]);
      if (velocity) {
        const Point3 e = velocity(x);
        u[0] -= e[0];
        u[1] -= e[1];
      }
      if (velocity_gradient) {
        const std::array<double, 4> e = velocity_gradient(x);
        for (int k = 0; k < 4; ++k) Du[k] -= e[at(k)];
      }
      if (pressure) p -= pressure(x);
      out.velocity_l2 += dx * (u[0] * u[0] + u[1] * u[1]);
      out.velocity_h1 += dx * (Du[0] * Du[0] + Du[1] * Du[1] + Du[2] * Du[2] + Du[3] * Du[3]);
      out.pressure_l2 += dx * p * p;
    }
  }
  out.velocity_l2 = std::sqrt(out.velocity_l2);
  out.velocity_h1 = std::sqrt(out.velocity_h1);
  out.pressure_l2 = std::sqrt(out.pressure_l2);
  out.divergence_l2 = std::sqrt(out.divergence_l2);
  return out;
}

double NavierStokes::domain_area() const { return impl_->area; }

FlowState transfer(const NavierStokes& old_solver, const FlowState& old_state, const TriMesh& new_mesh, bool curved,
                   TransferReport* report) {
  FlowState out;
  out.time = old_state.time;
  out.vertex_velocity.assign(new_mesh.n_vertices(), Point3{0, 0, 0});
  out.edge_velocity.assign(new_mesh.n_edges(), Point3{0, 0, 0});
  out.vertex_pressure.assign(new_mesh.n_vertices(), 0.0);
  const std::vector<Point3> position = velocity_node_positions(new_mesh, curved);
  const int n_vertices = static_cast<int>(new_mesh.n_vertices());
  TransferReport counts;
  for (VertexHandle v : new_mesh.vertices()) {
    if (new_mesh.is_isolated(v)) continue;
    const CellPoint where = old_solver.locate(position[at(v.idx())]);
    old_solver.impl_->evaluate(old_state, where, &out.vertex_velocity[at(v.idx())], &out.vertex_pressure[at(v.idx())]);
    ++counts.n_nodes;
    if (!where.inside) ++counts.n_outside;
  }
  for (EdgeHandle e : new_mesh.edges()) {
    const CellPoint where = old_solver.locate(position[at(n_vertices + e.idx())]);
    old_solver.impl_->evaluate(old_state, where, &out.edge_velocity[at(e.idx())], nullptr);
    ++counts.n_nodes;
    if (!where.inside) ++counts.n_outside;
  }
  if (report) *report = counts;
  return out;
}

}  // namespace evomesh::physics
