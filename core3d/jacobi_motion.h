// Mesh movement of tetrahedra by the Jacobi edge scheme (paper section 6, eqs 10-11): the cheapest
// movement, the one the paper prefers inside the dynamic cycle. The 3D counterpart of
// core2d/jacobi_motion.h (whose essay has the measurements behind the choice of eps = 1).
//
// The scheme
//  div(tau grad phi) = 0 is approximated at a vertex P_0 by summing differences along its m edges:
//        div(tau grad phi)|_0  ~  1/S_0  sum_k sigma_0k (phi_k - phi_0)                          (10)
//  with sigma_0k = sum of tau_j over the tetrahedra incident to the edge P_0 P_k (the whole ring of
//  tetrahedra around the edge in 3D, one to many) and S_0 = sum_k sigma_0k. Point Jacobi with
//  relaxation eps, 0 < eps <= 1:
//        phi_0^{n+1} = phi_0^n + eps/S_0 sum_k sigma_0k (phi_k^n - phi_0^n)                      (11)
//  applied to the three displacement components at every interior vertex; the boundary vertices carry
//  the prescribed displacement (Dirichlet). tau is eq (5)'s (laplace_motion.h) or 1.
//
// What it gives
//  - A constant (a rigid translation of the whole boundary) is a fixed point, exactly.
//  - A linearly varying displacement is NOT a solution of (10) in general (the weights are not the P1
//    stiffness): on the Kuhn box (box_mesh.h) it is, because every edge P_0 P_k has a translate
//    P_0 - (P_k - P_0) -> P_0 with the same ring, so the differences cancel in pairs; on a general mesh
//    it is not, and the monitor of section 8 (mesh_motion.h) catches the breakdown it leads to.
//  - Each sweep moves information one edge: convergence needs O(diameter^2) sweeps; with the sweep
//    cap the displacement spreads over a band around the moving boundary (`converged` false, the
//    field still a valid Jacobi iterate).
//
// Residual: r = max over interior vertices and the three components of |1/S_0 sum_k sigma_0k (phi_k -
//  phi_0)| on the iterate a sweep starts from; the iteration stops after the first sweep whose r is
//  <= tolerance * (largest boundary displacement component).
//
// Performance: the edge graph in compressed rows built once per stage, the weights once per geometry,
//  each solve sweeping only the band of rings around the moving boundary that changes, renumbered
//  by ring (common/jacobi_sweeps.h, shared with 2D; no allocation per sweep or per solve).
#pragma once

#include "common/motion_common.h"
#include "core3d/laplace_motion.h"
#include "core3d/tet_mesh.h"

#include <memory>
#include <vector>

namespace evomesh::core3d {

using evomesh::JacobiMotionOptions;  // (common/motion_common.h)
using evomesh::JacobiMotionReport;

/// The Jacobi scheme for one movement stage: built on the connectivity, `update_geometry` after the
/// mesh moved (recomputes tau and the edge weights), `solve` any number of times.
class JacobiMotion {
public:
  explicit JacobiMotion(const TetMesh& mesh, const JacobiMotionOptions& options = {});
  ~JacobiMotion();
  JacobiMotion(JacobiMotion&&) noexcept;
  JacobiMotion& operator=(JacobiMotion&&) noexcept;

  /// Recomputes tau (eq 5) and sigma_0k / S_0 on the current points of `mesh` (same connectivity).
  void update_geometry(const TetMesh& mesh);
  /// Iterates eq (11) from the interior values of `displacement` (the first guess: pass the previous
  /// displacement) with its boundary values as Dirichlet data, and writes the result inside.
  /// Precondition: displacement.size() == mesh.n_vertices() at construction.
  JacobiMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: JacobiMotion(mesh, options).solve(displacement).
JacobiMotionReport solve_jacobi_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                       const JacobiMotionOptions& options = {});

}  // namespace evomesh::core3d
