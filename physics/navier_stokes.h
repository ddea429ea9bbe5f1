// Incompressible Navier-Stokes flow on a TriMesh with Taylor-Hood P2-P1 triangles, isoparametric at
// exact circles: the flow of the vortex shedding example (paper section 4: flow past a cylinder, the
// mesh adapted statically to the vorticity). Validated on the Schäfer-Turek benchmarks
// (schaefer_turek.h).
//
// The problem (density 1, kinematic viscosity nu)
//   du/dt + (u . grad) u - nu lap u + grad p = f,   div u = 0
// in the weak form of the GRADIENT ("Laplace") form of the viscous term:
//   (du/dt, v) + ((u . grad) u, v) + nu (grad u, grad v) - (p, div v) = (f, v) + <g, v>_Gamma_N
//   -(q, div u) = 0
// with, on each boundary tag, one of
//   Velocity   u = u_D(x, t) (a callback; empty: no-slip, u = 0)
//   Traction   nu (grad u) n - p n = g(x, t) (a callback; empty: g = 0, the "do-nothing" outflow)
// n the outward unit normal; a tag not named is do-nothing. The do-nothing condition is the natural
// condition of the gradient form, as in the Schäfer-Turek references: a Poiseuille profile leaves
// through it unchanged, with p = 0 there, while the symmetric (stress) form would ask for the
// traction nu du/dy on the outflow and bend the profile (the test "Poiseuille" proves the first).
// Where no boundary edge is natural (every tag Velocity), p is fixed up to a constant: one
// pressure unknown is pinned and the pressure is shifted to zero mean after each solve.
//
// The discretisation
//  - Nodes. Velocity P2: every live vertex and every live edge (node numbering as elasticity.h:
//    vertex v is node v.idx(), edge e is node n_vertices() + e.idx(); per face the local order
//    v0 v1 v2 of OpenMesh's face order, then the edges v0v1, v1v2, v2v0). Pressure P1 at the
//    vertices. Taylor-Hood is inf-sup stable on any mesh in which no triangle has all three of its
//    vertices on the boundary.
//  - Curved cells. A boundary edge whose curve (TriMesh::curves()) is an exact Circle gets its
//    mid-edge node ON the circle (the radial projection of the chord's midpoint); the cell is then
//    the image of the reference triangle under the quadratic map x(xi) = sum_a N_a(xi) x_a of its
//    six nodes (isoparametric P2), with straight interior edges. Every other cell is affine (its
//    mid-edge nodes at the chords' midpoints). The geometry error of the boundary drops from
//    O(h^2) (the chord) to O(h^3) per point and O(h^4) in area, so that the P2 velocity keeps its
//    order 3 in L2 near the cylinder. Segment and Polyline curves stay straight.
//  - Quadrature. Dunavant's seven-point rule of degree 5 on every cell: exact on affine cells for
//    the mass (degree 4), the viscous and pressure terms (2) and the convection (5); on a curved
//    cell the integrands are rational and the rule is as accurate as the geometry. Natural
//    boundary loads: three-point Gauss on each edge.
//  - Time. BDF2 with variable steps (the first step, or the first after set_state without a
//    previous state, is BDF1): with omega = dt_n / dt_{n-1},
//      du/dt ~ [(1 + 2 omega)/(1 + omega) u^{n+1} - (1 + omega) u^n + omega^2/(1 + omega) u^{n-1}] / dt_n.
//    The convection either extrapolated, (u* . grad) u^{n+1} with u* = (1 + omega) u^n - omega
//    u^{n-1} (u^n at a BDF1 step): second order, linear, one factorisation and one solve per step
//    (the default); or fully implicit, by Newton iterations per step.
//  - Steady state (Schäfer-Turek 2D-1): Newton's method on the full nonlinear residual. The first
//    iterate from u = 0 is the Stokes solution; at Re = 20 Newton then converges quadratically
//    (relative corrections 1, 0.53, 0.12, 8e-3, 3e-5, 3e-10: six factorisations in all).
//  - The solve. Every iteration and every time step solves the saddle system for a correction,
//        [ A   -B^T ] [du]     [R_u]        A: mass/dt + viscosity + (linearised) convection,
//        [ -B   0   ] [dp] = - [R_p]        B: (q, div v)
//    with the Velocity nodes eliminated (their values are set before, their corrections are 0).
//    A is not symmetric (convection), the pressure block is zero: Eigen's SparseLU (supernodal, COLAMD
//    column order, partial pivoting) factorises it. The pattern depends only on the mesh: it is built
//    once, with every element's positions in the value array, and SparseLU's analyzePattern (the
//    ordering and the elimination tree) runs once per solver, factorize at every step, with a
//    diagonal pivot threshold of 0.1 (threshold partial pivoting, as UMFPACK's default; Eigen's
//    AMD ordering of A + A^T instead of COLAMD fills far more on this saddle matrix). The costs are
//    measured and reported (SolverCost; physics/README.md has the table).
//
// What comes out
//  - FlowState: the velocity at every vertex and mid-edge node, the pressure at every vertex.
//  - The force on a tag by the volume (weak) formulation: F . e_k = -R_u(u, p; v_k), the momentum
//    residual of the discrete solution tested with v_k, the P2 function equal to e_k at every node
//    of the tag and 0 at every other node. It equals -int (nu (grad u) n - p n) . e_k over the tag's
//    boundary (n out of the fluid), the force of the fluid on the body, and converges at the rate of
//    the energy norm squared, where differentiating the P2 field on the surface loses an order.
//    The gradient and symmetric forms agree on a no-slip wall (div u = 0 there).
//  - The vorticity omega = dv/dx - du/dy per vertex, recovered as elasticity.h recovers strain:
//    the P2 gradient of each cell at the vertex, averaged with the cells' angles as weights.
//  - Point values by location (a walk, then Newton on the cell's map): pressure_at, velocity_at.
//  - transfer(): the P2 (velocity) and P1 (pressure) interpolation of a state from an old mesh onto
//    the nodes of a new one: what the adaptation of section 4 does between solves.
#pragma once

#include "common/point.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace evomesh::physics {

/// A vector function of position (z = 0) and time: a prescribed velocity, a traction, a body force.
using FlowVectorField = std::function<Point3(const Point3& position, double time)>;

enum class FlowBoundaryKind {
  Velocity,  // u = velocity(x, t); empty: no-slip
  Traction,  // nu (grad u) n - p n = traction(x, t); empty: do-nothing
};

/// The condition on the boundary edges of one tag.
struct FlowBoundaryCondition {
  FlowBoundaryKind kind = FlowBoundaryKind::Traction;
  FlowVectorField velocity;  // Velocity: u_D; empty = no-slip
  FlowVectorField traction;  // Traction: g; empty = do-nothing

  static FlowBoundaryCondition no_slip();
  static FlowBoundaryCondition prescribed(FlowVectorField u);
  static FlowBoundaryCondition do_nothing();
  static FlowBoundaryCondition traction_of(FlowVectorField g);
};

/// How a time step treats (u . grad) u.
enum class ConvectionTreatment {
  Extrapolated,  // (u* . grad) u^{n+1}, u* extrapolated from u^n, u^{n-1}: linear, one solve per step
  Newton,        // fully implicit, Newton iterations per step
};

struct NavierStokesOptions {
  double viscosity = 1e-3;  // nu (kinematic; the density is 1)
  std::map<int, FlowBoundaryCondition> boundary;  // per boundary tag; a tag not named is do-nothing
  FlowVectorField body_force;                      // f per unit mass; empty = none
  bool convection = true;                          // false: the Stokes (or unsteady Stokes) equations
  bool curved_boundary = true;                     // isoparametric cells at Circle curves (essay)
  ConvectionTreatment time_convection = ConvectionTreatment::Extrapolated;  // in step()
  int max_newton_iterations = 25;                  // solve_steady, and step() with Newton
  double pivot_threshold = 0.1;  // SparseLU's diagonal pivot threshold: a diagonal entry is kept as
                                 // the pivot when it is at least this fraction of its column's
                                 // largest (1: plain partial pivoting). 0.1 keeps more of COLAMD's
                                 // order: on 2D-1 (17 577 unknowns) 30% less fill and 1.5 times
                                 // faster factorisations than 1, with the same Newton iterates
  double newton_tolerance = 1e-8;   // converged when the largest velocity correction is below this
                                    // times the largest velocity (and the pressure's likewise)
};

/// The discrete flow: every vector is indexed by slot (vertex idx, edge idx) and holds zeros at
/// deleted slots.
struct FlowState {
  std::vector<Point3> vertex_velocity;  // per vertex slot (z = 0)
  std::vector<Point3> edge_velocity;    // per edge slot: the mid-edge node (on the circle at a curved edge)
  std::vector<double> vertex_pressure;  // per vertex slot: P1
  double time = 0.0;
};

/// The measured cost of the linear algebra, cumulated over the solver's life.
struct SolverCost {
  int n_unknowns = 0;            // velocity components not prescribed + pressure unknowns
  std::size_t n_nonzeros = 0;    // of the saddle matrix
  double analyze_seconds = 0.0;  // SparseLU::analyzePattern (once)
  double factorize_seconds = 0.0;  // all factorisations
  double solve_seconds = 0.0;      // all triangular solves
  double assemble_seconds = 0.0;   // all assemblies (matrix and residual)
  int n_factorizations = 0;
};

struct NewtonReport {
  bool converged = false;
  int iterations = 0;                 // linear solves
  std::vector<double> corrections;    // per iteration: max |du| / max |u|
  double residual = 0.0;              // max |R| over the free equations at the end
};

struct FlowStepReport {
  double time = 0.0;  // t^{n+1}
  double dt = 0.0;
  int order = 1;      // 1: BDF1, 2: BDF2
  NewtonReport newton;  // one iteration with extrapolated convection
};

/// The force of the fluid on the boundary edges of one tag (x, y), per unit depth.
struct FlowForce {
  double x = 0.0, y = 0.0;
};

/// Where a point lies in the P2 geometry: a face and the reference coordinates (xi, eta) of its
/// cell map (barycentrics L0 = 1 - xi - eta, L1 = xi, L2 = eta in OpenMesh's face order).
struct CellPoint {
  core2d::FaceHandle face;
  double xi = 0.0, eta = 0.0;
  bool inside = false;  // false: outside every cell near where the walk stopped (clamped, extrapolated)
};

struct TransferReport;

/// The solver on one mesh: the node numbering, the curved geometry, the matrix pattern with its
/// symbolic factorisation (kept while the solver lives: build a new solver for a new mesh), the
/// state and, for BDF2, the previous state. The mesh is copied.
class NavierStokes {
public:
  /// Preconditions (asserted): nu > 0, a valid counter-clockwise mesh. The state starts at rest
  /// (u = 0, p = 0) at t = 0, with the Velocity values of t = 0 at their nodes.
  NavierStokes(const core2d::TriMesh& mesh, NavierStokesOptions options);
  ~NavierStokes();
  NavierStokes(const NavierStokes&) = delete;
  NavierStokes& operator=(const NavierStokes&) = delete;

  const core2d::TriMesh& mesh() const { return mesh_; }
  const NavierStokesOptions& options() const { return options_; }
  const FlowState& state() const { return state_; }
  /// Replaces the state (sizes must match the mesh's slots), e.g. from transfer(). With `previous`
  /// and its step `previous_dt` the next step is BDF2; without, BDF1.
  void set_state(const FlowState& state, const FlowState* previous = nullptr, double previous_dt = 0.0);
  /// The state before the last step and that step's length (for BDF2 on a new mesh: transfer both
  /// and pass them to set_state); null before a step.
  const FlowState* previous_state() const { return has_previous_ ? &previous_ : nullptr; }
  double previous_dt() const { return previous_dt_; }

  /// The L2 projection of a state's velocity onto the discretely divergence-free fields of this
  /// mesh ((q, div u) = 0 for every P1 q) with the Velocity values at state.time: what a velocity
  /// interpolated from another mesh (transfer()) needs before it enters BDF's time derivative, whose
  /// 1/dt would otherwise turn the interpolation's divergence into a pressure (and force) spike at the
  /// next step. One factorisation; the pressure is kept; the forces are cleared until the next solve.
  FlowState project_divergence_free(const FlowState& state);
  /// Two states (the current and the previous, for BDF2) with one factorisation.
  std::pair<FlowState, FlowState> project_divergence_free(const FlowState& a, const FlowState& b);
  /// The steady equations by Newton's method from the current state (with the Velocity values at
  /// state().time). Dirichlet values are imposed first; the state holds the last iterate.
  NewtonReport solve_steady();
  /// One BDF step from state().time to state().time + dt (essay).
  FlowStepReport step(double dt);

  /// The force on tag's edges from the momentum residual of the last solve (essay). Zero before one.
  FlowForce force(int tag) const;
  /// The P2 velocity and the P1 pressure at a point of the domain: a walk from the face of the last
  /// location (cached in the solver: these are not safe to call from two threads at once), Newton
  /// on the cell's map, and a bucket grid of the cells when the boundary stops the walk. A point
  /// outside the domain gets the value extrapolated from the nearest cell.
  Point3 velocity_at(const Point3& x) const;
  double pressure_at(const Point3& x) const;
  CellPoint locate(const Point3& x) const;
  /// The recovered vorticity per vertex slot (essay).
  std::vector<double> vertex_vorticity() const;
  /// The integrals of |u - u_exact|^2, |grad(u - u_exact)|^2, |p - p_exact|^2 and (div u)^2 over
  /// the (curved) domain, each square-rooted; an empty callback gives the norm of the field itself.
  struct Errors { double velocity_l2 = 0, velocity_h1 = 0, pressure_l2 = 0, divergence_l2 = 0; };
  Errors errors(const std::function<Point3(const Point3&)>& velocity,
                const std::function<std::array<double, 4>(const Point3&)>& velocity_gradient,
                const std::function<double(const Point3&)>& pressure) const;
  /// The area of the P2 geometry (the sum of the cells' integrals of det J).
  double domain_area() const;

  const SolverCost& cost() const { return cost_; }
  int n_unknowns() const { return cost_.n_unknowns; }

private:
  FlowState project(const FlowState& state, bool reuse_factorization);
  friend FlowState transfer(const NavierStokes&, const FlowState&, const core2d::TriMesh&, bool, TransferReport*);
  struct Impl;
  core2d::TriMesh mesh_;
  NavierStokesOptions options_;
  FlowState state_;
  FlowState previous_;
  bool has_previous_ = false;
  double previous_dt_ = 0.0;
  SolverCost cost_;
  std::unique_ptr<Impl> impl_;
};

/// The position of every velocity node of a mesh: vertices by slot, then the mid-edge node of every
/// edge (on the circle at a curved edge when `curved`): index n_vertices() + e.idx().
std::vector<Point3> velocity_node_positions(const core2d::TriMesh& mesh, bool curved = true);

/// What transfer() did.
struct TransferReport {
  std::size_t n_nodes = 0;      // velocity nodes interpolated (vertices and mid-edge nodes)
  std::size_t n_outside = 0;    // of them, found outside every old cell (extrapolated)
};

/// The interpolation of `old_state` (a state of the solver `old_solver`, on its mesh) onto the
/// nodes of `new_mesh`: the P2 velocity evaluated at every vertex and mid-edge node of the new mesh
/// (mid-edge nodes on the circles at curved edges when `curved`), the P1 pressure at every vertex.
/// Exact for a velocity quadratic (and a pressure linear) in x where the old cells are affine. The
/// time is kept. Nothing is re-projected: the result is discretely divergence-free only to the
/// interpolation error, which the next step's solve removes.
FlowState transfer(const NavierStokes& old_solver, const FlowState& old_state, const core2d::TriMesh& new_mesh,
                   bool curved = true, TransferReport* report = nullptr);

}  // namespace evomesh::physics
