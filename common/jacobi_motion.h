// Mesh movement by the Jacobi edge scheme (paper section 6, eqs 10-11): the cheapest movement, the
// one the paper prefers inside the dynamic cycle, where coarsening and enrichment repair what a small
// movement spoils.
//
// The scheme
//  Laplace's equation div(tau grad phi) = 0 is approximated at a vertex P_0 by summing differences
//  along its m edges P_0 P_k:
//        div(tau grad phi)|_0  ~  1/S_0  sum_k sigma_0k (phi_k - phi_0)                          (10)
//  with sigma_0k = sum of tau_j over the (one or two) elements incident to the edge P_0 P_k and
//  S_0 = sum_k sigma_0k. Point Jacobi with relaxation eps, 0 < eps <= 1:
//        phi_0^{n+1} = phi_0^n + eps/S_0 sum_k sigma_0k (phi_k^n - phi_0^n)                      (11)
//  applied to every displacement component at every interior vertex; the boundary vertices carry the
//  prescribed displacement (Dirichlet). In 3D sigma_0k sums the whole ring of tetrahedra around the
//  edge (one to many). tau is eq (5)'s variable diffusivity (common/motion_topology.h) or 1.
//
//           P_3 ------ P_2            sigma_01 = tau(A) + tau(B)  (the two triangles at edge P_0 P_1)
//           /  \   B  /   \           S_0 = sigma_01 + ... + sigma_06
//          /    \    /  A  \          phi_0 <- phi_0 + eps/S_0 sum_k sigma_0k (phi_k - phi_0)
//        P_4 --- P_0 ------ P_1
//          \    /    \     /
//           \  /      \   /
//           P_5 ------ P_6
//
// What it gives
//  - A constant (a rigid translation of the whole boundary) is a fixed point, exactly: every
//    difference phi_k - phi_0 is 0, so a vertex that has the translation keeps it bit for bit.
//  - A linearly varying displacement is NOT a solution of (10) in general (the weights are not the
//    P1 stiffness, section 6): on a symmetric grid it happens to be (on the Kuhn box every edge
//    P_0 P_k has a translate P_0 - (P_k - P_0) -> P_0 with the same ring, so the differences cancel
//    in pairs), on a general mesh it is not, and the scheme "will permit only a limited deformation
//    of the mesh before element inversion occurs". The monitor of section 8 (mesh_motion.h) catches
//    that.
//  - Each sweep moves information one edge: convergence needs O(diameter^2) sweeps. With the sweep
//    cap, a displacement on a large mesh is spread over a band of about sqrt(max_sweeps) elements
//    around the moving boundary and is zero beyond: a cheap, local movement, which is what the
//    dynamic cycle wants. `converged` is then false, but the field is still a valid Jacobi iterate.
//
// The multigrid solver (JacobiSolver::Multigrid; Auto above kJacobiSweepsLimit interior vertices)
//  The sweeps' reach grows as the square root of their number, so on a large mesh a move of one body
//  diameter needs many rounds of the dynamic cycle (W4, 1.1e6 triangles: six rounds, 66 s). The
//  fixed point of (11) does not depend on eps: it is (10) = 0 at every interior vertex,
//        S_0 phi_0 - sum_k sigma_0k phi_k = 0,
//  a linear system whose matrix is the sigma-weighted graph Laplacian of the edges (each element adds
//  Dim tau to the diagonal of each corner and -tau between two corners), symmetric and diagonally
//  dominant: an M-matrix, which smoothed aggregation multigrid (common/multigrid.h) was made for.
//  CG with its V-cycle, warm-started from the previous sub-step's displacement, solves every
//  component to cg_tolerance in about seven iterations at any size, so the whole mesh takes the
//  boundary's displacement in one solve, as the fully converged Jacobi iteration would: the same
//  scheme (the same weights, the same answer), not its capped band. The set-up is kept across the
//  sub-steps of a stage (common/sparse_motion_solver.h), the matrix refreshed on each geometry.
//
// Residual: r = max over interior vertices and every component of |1/S_0 sum_k sigma_0k (phi_k -
//  phi_0)| (eq 10, in length units) on the iterate a sweep starts from; the iteration stops after the
//  first sweep whose r is <= tolerance * (largest boundary displacement component).
//
// Choice of eps: 1 (pure point Jacobi). The error modes decay per sweep by |1 - eps (1 - mu)|, mu an
//  eigenvalue of the weighted averaging operator (sum_k sigma_0k phi_k / S_0, in [-1, 1]). The smooth
//  modes (mu near 1) decide the number of sweeps and decay fastest at eps = 1: sweeps grow like
//  1/eps (to tolerance 1e-6 from a zero guess: 971 sweeps at eps = 1, 1079 at 0.9, 1387 at 0.7 on
//  disk-in-duct at size 0.1; 3895 / 4328 / 5565 on a jiggled 60 x 60 grid). Under-relaxation would
//  only pay if some mu were near -1 (a near-bipartite graph, where pure Jacobi oscillates), but a
//  triangulation is full of odd cycles: the most negative mu measured is -0.476 (disk-in-duct,
//  cylinder-channel), -0.498 (union-jack grid), -0.497 (a grid graded like x^4 in both directions,
//  where eq 5's tau spans ten orders of magnitude), so at eps = 1 the oscillating modes still lose
//  half their size every sweep. Within the movement stage eps made no difference to the reach
//  (s = 0.4524 of a 1.0 translation of the disk with eps = 0.7, 0.9 and 1).
//
// Performance: the edge graph is stored in compressed rows built once per stage (no circulator in a
// sweep), the coefficients once per geometry. Each solve sweeps only the band of
// rings around the moving boundary that changes (common/jacobi_sweeps.h: bit for bit point Jacobi
// with active_drop = 0; the default drops updates below 1e-2 of the stopping threshold), renumbered
// by ring so the band is contiguous in memory; no allocation per sweep or per solve. On a
// 1e6-triangle mesh (4.9e5 vertices, 2 shared cores): construction 0.6-1 s, update_geometry 10-20
// ms, one full sweep 3-6 ms; in the W4 cycle the band is 7-33% of the unknowns. 3D Kuhn boxes: 20^3
// and 32^3 cells, construction 0.09 s and 0.46 s, 500 sweeps 0.10 s and 0.69 s.
#pragma once

#include "common/motion_common.h"
#include "common/motion_topology.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <memory>
#include <vector>

namespace evomesh {

/// The Jacobi scheme for one movement stage, Dim = 2 (triangles) or 3 (tetrahedra): built on the
/// connectivity, `update_geometry` after the mesh moved (recomputes tau and the edge weights),
/// `solve` any number of times.
template <int Dim>
class JacobiMotion {
public:
  /// With an exchange (a part of a distributed mesh, common/motion_exchange.h; the topology built
  /// with it) the scheme is the serial one across the parts: S_0 and the updates of eq (11) at the
  /// shared vertices are summed over the parts, every sweep is a full sweep (the sweeps form; the
  /// multigrid solver is serial), and the scale and residual are reduced. Collective then.
  JacobiMotion(MotionTopology<Dim> topology, const std::vector<Point3>& points, const JacobiMotionOptions& options = {},
               MotionExchange* exchange = nullptr);
  /// On the connectivity and points of `mesh` (any mesh of common/simplex_mesh.h of dimension Dim).
  template <class Mesh>
  explicit JacobiMotion(const Mesh& mesh, const JacobiMotionOptions& options = {})
      : JacobiMotion(build_motion_topology(mesh), positions(mesh), options) {}
  ~JacobiMotion();
  JacobiMotion(JacobiMotion&&) noexcept;
  JacobiMotion& operator=(JacobiMotion&&) noexcept;

  /// Recomputes tau (eq 5) and sigma_0k / S_0 on `points` (indexed by vertex; same connectivity).
  void update_geometry(const std::vector<Point3>& points);
  template <class Mesh>
  void update_geometry(const Mesh& mesh) { update_geometry(positions(mesh)); }
  /// Iterates eq (11) from the interior values of `displacement` (the first guess: pass the previous
  /// displacement) with its boundary values as Dirichlet data, and writes the result inside.
  /// Precondition: displacement.size() == the mesh's vertex slots at construction.
  JacobiMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology<Dim>& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The dimension from the mesh: JacobiMotion scheme(mesh) is JacobiMotion<Mesh::dim>.
template <class Mesh>
JacobiMotion(const Mesh&) -> JacobiMotion<Mesh::dim>;
template <class Mesh>
JacobiMotion(const Mesh&, const JacobiMotionOptions&) -> JacobiMotion<Mesh::dim>;

extern template class JacobiMotion<2>;
extern template class JacobiMotion<3>;

/// One-shot convenience: JacobiMotion(mesh, options).solve(displacement).
template <class Mesh>
JacobiMotionReport solve_jacobi_motion(const Mesh& mesh, std::vector<Point3>& displacement, const JacobiMotionOptions& options = {}) {
  JacobiMotion<Mesh::dim> scheme(mesh, options);
  return scheme.solve(displacement);
}

}  // namespace evomesh
