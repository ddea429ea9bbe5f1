// Mesh movement of tetrahedra by linear elasticity (paper section 6, eqs 6-9): the domain is an
// elastic solid whose boundary is displaced; the interior follows the equilibrium of stresses. The
// three displacement components are coupled (a shear along x is felt by y and z), which makes this
// the robust, expensive scheme. The 3D counterpart of core2d/elastic_motion.h (there: plane strain).
//
// The equations (no body force), i, j = 1, 2, 3
//        eps_ij = 1/2 (du_i/dx_j + du_j/dx_i)                                                    (6)
//        sigma_ij = lambda eps_kk delta_ij + 2 mu eps_ij                                          (7)
//        d sigma_ij / dx_i = 0                                                                    (8)
//  Dividing by the shear modulus mu leaves lambda / mu, given through Poisson's ratio
//        nu = lambda / (2 (lambda + mu))                                                          (9)
//  so lambda / mu = 2 nu / (1 - 2 nu) (lame_ratio): nu = 0 decouples the normal strains, nu -> 1/2 is
//  incompressible. 0 <= nu < 1/2. As the paper suggests, both coefficients are multiplied per element
//  by eq (5)'s tau (laplace_motion.h): small elements are stiff.
//
// The discretisation: P1 tetrahedra. With g_i = grad(lambda_i) (constant per element, laplace_motion.h)
//  the weak form  integral of lambda div(u) div(v) + 2 mu eps(u) : eps(v)  gives, for the 3x3 block
//  coupling component a of vertex i with component c of vertex j,
//        K_(i a)(j c) = tau_e |e| ( lambda g_i[a] g_j[c] + mu g_i[c] g_j[a] + mu delta_ac g_i . g_j )
//  (mu = 1). The unknowns are (u_x, u_y, u_z) of every interior vertex, interleaved; the Dirichlet
//  vertices are eliminated. With constant coefficients (tau = 1) an affine displacement has constant
//  strain and stress, and its discrete forces cancel at every interior vertex: it is reproduced
//  exactly (tested to round-off). The matrix is symmetric positive definite (mu > 0 and a Dirichlet
//  boundary); it is solved with the shared SparseMotionSolver (by default CG with incomplete Cholesky,
//  warm-started: laplace_motion.h has the measurements), prepared once per geometry and reused by
//  every re-attempt of the movement stage.
#pragma once

#include "common/motion_common.h"
#include "core3d/laplace_motion.h"
#include "core3d/tet_mesh.h"

#include <memory>
#include <vector>

namespace evomesh::core3d {

using evomesh::ElasticMotionOptions;  // (common/motion_common.h)
using evomesh::lame_ratio;            // eq (9): lambda / mu for Poisson's ratio nu

/// The elastic scheme for one movement stage (same protocol as LaplaceMotion).
class ElasticMotion {
public:
  explicit ElasticMotion(const TetMesh& mesh, const ElasticMotionOptions& options = {});
  ~ElasticMotion();
  ElasticMotion(ElasticMotion&&) noexcept;
  ElasticMotion& operator=(ElasticMotion&&) noexcept;

  /// Recomputes tau and the stiffness on the current points of `mesh` (same connectivity), factorises.
  void update_geometry(const TetMesh& mesh);
  /// Solves for the interior displacement with the boundary values of `displacement` as Dirichlet
  /// data; the interior entries are the first guess (CG) on entry and the solution on exit.
  LinearMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: ElasticMotion(mesh, options).solve(displacement).
LinearMotionReport solve_elastic_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                        const ElasticMotionOptions& options = {});

}  // namespace evomesh::core3d
