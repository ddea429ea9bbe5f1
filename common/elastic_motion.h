// Mesh movement by linear elasticity (paper section 6, eqs 6-9): the domain is an elastic solid whose
// boundary is displaced; the interior follows the equilibrium of stresses. Unlike Laplace's equation
// solved per component, the displacement components are coupled, so a shear along x is felt by y
// (and z): the robust, expensive scheme. Dim = 2 (triangles, plane strain) or 3 (tetrahedra).
//
// The equations (no body force)
//        eps_ij = 1/2 (du_i/dx_j + du_j/dx_i)                                                    (6)
//        sigma_ij = lambda eps_kk delta_ij + 2 mu eps_ij                                          (7)
//        d sigma_ij / dx_i = 0                                                                    (8)
//  Dividing by the shear modulus mu leaves one parameter, lambda / mu, given through Poisson's ratio
//        nu = lambda / (2 (lambda + mu))                                                          (9)
//  so lambda / mu = 2 nu / (1 - 2 nu) (lame_ratio): nu = 0 decouples the normal strains, nu -> 1/2
//  is incompressible (lambda / mu -> infinity). 0 <= nu < 1/2. As the paper suggests for the Lamé
//  coefficients ("in much the same manner that variable diffusivity was introduced"), both are
//  multiplied per element by eq (5)'s tau (common/motion_topology.h): small elements are stiff.
//
// The discretisation: P1 elements (common/simplex.h has the element blocks)
//  2D, plane strain (the planar section of a 3D body that does not deform along z: eqs 6-9 with
//  u_3 = 0, d/dz = 0): with the constant gradients (b_i, c_i) of the barycentric functions,
//  B_i = [[b_i, 0], [0, c_i], [c_i, b_i]] maps the nodal displacement to (eps_xx, eps_yy, 2 eps_xy),
//  D = tau_e [[lambda + 2 mu, lambda, 0], [lambda, lambda + 2 mu, 0], [0, 0, mu]] with mu = 1, and
//  the 2x2 block coupling vertices i and j is K_ij = |e| B_i^T D B_j.
//  3D: with g_i = grad(lambda_i), the weak form  integral of lambda div(u) div(v) + 2 mu eps(u) :
//  eps(v)  gives, for component a of vertex i and component c of vertex j,
//        K_(i a)(j c) = tau_e |e| ( lambda g_i[a] g_j[c] + mu g_i[c] g_j[a] + mu delta_ac g_i . g_j ).
//  The unknowns are the Dim components of every interior vertex, interleaved; the Dirichlet vertices
//  are eliminated. With constant coefficients (tau = 1) an affine displacement has constant strain
//  and stress, and its discrete forces cancel at every interior vertex: it is reproduced exactly
//  (tested to round-off). The matrix is symmetric positive definite (mu > 0 and a Dirichlet
//  boundary); it is solved with the shared SparseMotionSolver (Auto: 2D the sparse Cholesky
//  factorisation, 3D CG with incomplete Cholesky, warm-started; laplace_motion.h has the
//  measurements), prepared once per geometry and reused by every re-attempt of the movement stage.
#pragma once

#include "common/motion_common.h"
#include "common/motion_topology.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <memory>
#include <vector>

namespace evomesh {

/// What Auto means for elasticity in dimension Dim with n_unknowns scalar unknowns: 2D SparseCholesky
/// up to 1e5, CG with the rigid-body multigrid above; 3D CG with incomplete Cholesky.
template <int Dim>
MotionLinearSolver resolved_elastic_solver(MotionLinearSolver solver, std::size_t n_unknowns);

/// The elastic scheme for one movement stage (the protocol of laplace_motion.h).
template <int Dim>
class ElasticMotion {
public:
  /// With an exchange (a part of a distributed mesh, common/motion_exchange.h; the topology built
  /// with it): the whole mesh's system, by CG preconditioned by the inverse of each vertex's
  /// Dim x Dim diagonal block across the parts (as LaplaceMotion's, with blocks). Collective then.
  ElasticMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const ElasticMotionOptions& options = {},
                MotionExchange* exchange = nullptr);
  template <class Mesh>
  explicit ElasticMotion(const Mesh& mesh, const ElasticMotionOptions& options = {})
      : ElasticMotion(build_motion_topology(mesh), positions(mesh), options) {}
  ~ElasticMotion();
  ElasticMotion(ElasticMotion&&) noexcept;
  ElasticMotion& operator=(ElasticMotion&&) noexcept;

  /// Recomputes tau and K on `points` (same connectivity) and factorises.
  void update_geometry(const std::vector<Point3>& points);
  template <class Mesh>
  void update_geometry(const Mesh& mesh) { update_geometry(positions(mesh)); }
  /// Solves for the interior displacement (all components at once) with the boundary values of
  /// `displacement` as Dirichlet data; the interior entries are the first guess on entry.
  LinearMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology<Dim>& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The dimension from the mesh: ElasticMotion scheme(mesh) is ElasticMotion<Mesh::dim>.
template <class Mesh>
ElasticMotion(const Mesh&) -> ElasticMotion<Mesh::dim>;
template <class Mesh>
ElasticMotion(const Mesh&, const ElasticMotionOptions&) -> ElasticMotion<Mesh::dim>;

extern template class ElasticMotion<2>;
extern template class ElasticMotion<3>;

/// One-shot convenience: ElasticMotion(mesh, options).solve(displacement).
template <class Mesh>
LinearMotionReport solve_elastic_motion(const Mesh& mesh, std::vector<Point3>& displacement, const ElasticMotionOptions& options = {}) {
  ElasticMotion<Mesh::dim> scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh
