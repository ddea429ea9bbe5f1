// Mesh movement by Laplace's equation with variable diffusivity (paper section 6, eq 5), for
// triangles (Dim = 2) and tetrahedra (Dim = 3).
//
// The problem
//  Given the displacement u on the boundary (common/boundary_motion.h), find u inside with
//        div(tau grad u_i) = 0,  i = 1, ..., Dim,       u_i given on B (Dirichlet),
//  each component separately, and add u to the points. The variable diffusivity
//        tau = 1 + (V_max - V_min) / V                                                      (5)
//  per element (V its area or volume, V_max and V_min over the mesh) makes small elements stiff:
//  they are carried nearly rigidly and the large ones absorb the deformation. tau = 1 on a uniform
//  mesh; tau_max = V_max / V_min on the smallest elements.
//
// The discretisation: P1 finite elements on the current mesh
//        K_ij = sum over the elements e containing i and j of  tau_e |e| grad(lambda_i) . grad(lambda_j)
//  (in 2D the cotangent matrix scaled per element by tau). Linear functions are exact solutions of
//  the discrete equations: for an affine u, row i of K u is the sum over the star of i of tau |e|
//  grad(lambda_i) . grad(u), and with tau constant that is grad(u) dotted with the integral of
//  grad(lambda_i) over the star, which vanishes at an interior vertex. So with tau = 1 a linearly
//  varying boundary displacement is reproduced exactly inside (section 6: inaccuracy there leads to
//  premature breakdown); the tests check it to round-off. The Dirichlet rows are eliminated:
//  K_II u_I = -K_IB u_B, symmetric positive definite, one matrix and Dim right-hand sides.
//
// Iteration (section 6: "by iterating this procedure it is possible to enhance further the degree of
//  mesh deformation"). With iterations = K > 1, solve k + 1 recomputes tau by eq (5) on the mesh moved by
//  solve k (stiffness still on the unmoved mesh) and solves again with the same boundary data. An
//  element inverted by solve k has no meaningful V: its measure is raised to a hundredth of the
//  smallest positive moved measure, which makes it the stiffest element of the next solve.
//
// Conventions shared by the schemes (jacobi_motion.h, elastic_motion.h, mesh_motion.h)
//  - A displacement is a std::vector<Point3> indexed by vertex (z = 0 in 2D), of size the mesh's
//    vertex slots. The solvers read the Dirichlet values at the boundary vertices and write the
//    interior vertices (the unknowns); deleted and isolated vertices are neither read nor written.
//  - A scheme object is built once per movement stage from the connectivity (which does not change
//    while the mesh moves), `update_geometry` recomputes the coefficients on the current points
//    (after every accepted sub-step), and `solve` may be called many times on one geometry: the
//    direct solver reuses its factorisation, so a halved re-attempt costs two triangular solves.
//
// Linear solver (common/sparse_motion_solver.h)
//  2D, Auto: SimplicialLDLT with AMD ordering up to 1e5 unknowns: the ordering and the symbolic
//  factorisation are done once per stage, the numeric factorisation once per geometry, and each
//  solve is two triangular solves, so the re-attempts after a refusal are nearly free. Above 1e5
//  unknowns CG preconditioned by a smoothed-aggregation V-cycle (common/multigrid.h; the hierarchy
//  set up once per geometry, every solve warm-started), whose cost grows linearly where the factor's
//  grows like n^1.5: W5 (5.8e5 unknowns, one solve from scratch) 13.6 s with LDLT, 4.8 s with it
//  (setup 3.2 s, solve of both components 1.4 s). CG with incomplete Cholesky or the diagonal is
//  there too (10 s per solve at tolerance 1e-10 on 4.9e5 unknowns).
//  3D, Auto: CG with incomplete Cholesky, warm-started, to the relative residual `tolerance`
//  (1e-10): in 3D the Cholesky factor fills in far more. Measured on Kuhn boxes (Release, 2 shared
//  cores):
//        n^3 cells, tets / vertices    Laplace (setup + first solve)         elasticity
//        20^3,  48,000 /  9,261        LDLT 0.94 + 0.03 s, CG-IC 0.13 + 0.07   LDLT 25.4 + 0.09 s, CG-IC 0.59 + 0.20
//        32^3, 196,608 / 35,937        LDLT 34.0 + 0.32 s, CG-IC 0.44 + 0.44   CG-IC 2.6 + 1.3 (62 iterations)
//        40^3, 384,000 / 68,921        CG-IC 0.91 + 0.93 (74 iterations)     CG-IC 2.9 + 1.8 (80 iterations)
//    (diagonal CG: setup cheaper, about twice the iterations). SparseCholesky stays available: it is
//    exact to round-off (the tests of affine reproduction use it) and cheap to re-solve once factorised.
#pragma once

#include "common/motion_common.h"
#include "common/motion_topology.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <memory>
#include <vector>

namespace evomesh {

/// What Auto means for a Laplace solve of `n_unknowns` unknowns in dimension Dim (see above).
template <int Dim>
MotionLinearSolver resolved_laplace_solver(MotionLinearSolver solver, std::size_t n_unknowns);

/// The Laplace scheme for one movement stage (see the header essay for the protocol).
template <int Dim>
class LaplaceMotion {
public:
  /// Analyses the pattern of `topology`, assembles and factorises on `points` (indexed by vertex).
  /// With an exchange (a part of a distributed mesh, common/motion_exchange.h; the topology built
  /// with it): the system is the whole mesh's, solved by CG preconditioned by its diagonal across
  /// the parts (the matrix-vector product and the diagonal summed at the shared vertices, the dot
  /// products over the parts with each shared vertex counted once), to options.tolerance.
  /// Collective then.
  LaplaceMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const LaplaceMotionOptions& options = {},
                MotionExchange* exchange = nullptr);
  template <class Mesh>
  explicit LaplaceMotion(const Mesh& mesh, const LaplaceMotionOptions& options = {})
      : LaplaceMotion(build_motion_topology(mesh), positions(mesh), options) {}
  ~LaplaceMotion();
  LaplaceMotion(LaplaceMotion&&) noexcept;
  LaplaceMotion& operator=(LaplaceMotion&&) noexcept;

  /// Recomputes tau and K on `points` (same connectivity) and factorises.
  void update_geometry(const std::vector<Point3>& points);
  template <class Mesh>
  void update_geometry(const Mesh& mesh) { update_geometry(positions(mesh)); }
  /// Solves for the interior displacement with the boundary values of `displacement` as Dirichlet
  /// data; the interior entries are the first guess (CG) on entry and the solution on exit.
  /// Precondition: displacement.size() == the mesh's vertex slots at construction.
  LinearMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology<Dim>& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The dimension from the mesh: LaplaceMotion scheme(mesh) is LaplaceMotion<Mesh::dim>.
template <class Mesh>
LaplaceMotion(const Mesh&) -> LaplaceMotion<Mesh::dim>;
template <class Mesh>
LaplaceMotion(const Mesh&, const LaplaceMotionOptions&) -> LaplaceMotion<Mesh::dim>;

extern template class LaplaceMotion<2>;
extern template class LaplaceMotion<3>;

/// One-shot convenience: LaplaceMotion(mesh, options).solve(displacement).
template <class Mesh>
LinearMotionReport solve_laplace_motion(const Mesh& mesh, std::vector<Point3>& displacement, const LaplaceMotionOptions& options = {}) {
  LaplaceMotion<Mesh::dim> scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh
