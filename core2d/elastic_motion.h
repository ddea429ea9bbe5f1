// Mesh movement by linear elasticity (paper section 6, eqs 6-9): the domain is an elastic solid whose
// boundary is displaced; the interior follows the equilibrium of stresses. Unlike Laplace's equation
// solved per component, the two displacement components are coupled, so a shear along x is felt by
// y: the robust, expensive scheme.
//
// The equations (no body force)
//        eps_ij = 1/2 (du_i/dx_j + du_j/dx_i)                                                    (6)
//        sigma_ij = lambda eps_kk delta_ij + 2 mu eps_ij                                          (7)
//        d sigma_ij / dx_i = 0                                                                    (8)
//  Dividing by the shear modulus mu leaves one parameter, lambda / mu, given through Poisson's ratio
//        nu = lambda / (2 (lambda + mu))                                                          (9)
//  so lambda / mu = 2 nu / (1 - 2 nu): nu = 0 decouples the normal strains, nu -> 1/2 is
//  incompressible (areas preserved, lambda / mu -> infinity). 0 <= nu < 1/2.
//  As the paper suggests for the Lamé coefficients ("in much the same manner that variable
//  diffusivity was introduced"), both are multiplied per element by eq (5)'s tau
//  (laplace_motion.h): small elements are stiff.
//
// The discretisation: P1 plane strain (the planar section of a 3D body that does not deform along z;
//  the 3D eqs 6-9 restricted to u_3 = 0, d/dz = 0). Per element e, with the constant gradients
//  (b_i, c_i) of the barycentric functions, B_i = [[b_i, 0], [0, c_i], [c_i, b_i]] maps the nodal
//  displacement to (eps_xx, eps_yy, 2 eps_xy), D = tau_e [[lambda + 2 mu, lambda, 0], [lambda,
//  lambda + 2 mu, 0], [0, 0, mu]] with mu = 1, and the 2x2 block coupling vertices i and j is
//        K_ij = |e| B_i^T D B_j.
//  The unknowns are (u_x, u_y) of every interior vertex, interleaved; the Dirichlet vertices are
//  eliminated. With constant coefficients (tau = 1) a linearly varying displacement has constant
//  strain and stress, and its discrete forces cancel at every interior vertex: it is reproduced
//  exactly (tested to round-off). The matrix is symmetric positive definite (mu > 0 and a Dirichlet
//  boundary); it is solved with the shared SparseMotionSolver (laplace_motion.h), factorised once per
//  geometry and reused by every re-attempt.
#pragma once

#include "core2d/laplace_motion.h"
#include "core2d/tri_mesh.h"

#include <memory>
#include <vector>

namespace evomesh::core2d {

using evomesh::ElasticMotionOptions;  // (common/motion_common.h)
using evomesh::lame_ratio;            // eq (9): lambda / mu for Poisson's ratio nu

/// The elastic scheme for one movement stage (same protocol as LaplaceMotion).
class ElasticMotion {
public:
  explicit ElasticMotion(const TriMesh& mesh, const ElasticMotionOptions& options = {});
  ~ElasticMotion();
  ElasticMotion(ElasticMotion&&) noexcept;
  ElasticMotion& operator=(ElasticMotion&&) noexcept;

  /// Recomputes tau and the stiffness on the current points of `mesh` (same connectivity), factorises.
  void update_geometry(const TriMesh& mesh);
  /// Solves for the interior displacement with the boundary values of `displacement` as Dirichlet
  /// data; the interior entries are the first guess (CG) on entry and the solution on exit.
  LinearMotionReport solve(std::vector<Vec3>& displacement);
  const MotionTopology& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: ElasticMotion(mesh, options).solve(displacement).
LinearMotionReport solve_elastic_motion(const TriMesh& mesh, std::vector<Vec3>& displacement,
                                        const ElasticMotionOptions& options = {});

}  // namespace evomesh::core2d
