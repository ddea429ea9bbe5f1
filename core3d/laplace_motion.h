// Mesh movement of tetrahedra by Laplace's equation with variable diffusivity (paper section 6,
// eq 5), and the pieces every 3D movement scheme shares (the flat connectivity, eq 5's diffusivity,
// the P1 gradients). The 3D counterpart of core2d/laplace_motion.h: same options, same protocol.
//
// The problem
//  Given the displacement u on the boundary (boundary_motion.h), find u inside with
//        div(tau grad u_i) = 0,  i = 1, 2, 3,       u_i given on B (Dirichlet),
//  each component separately, and add u to the points. The variable diffusivity
//        tau = 1 + (V_max - V_min) / V                                                      (5)
//  per tetrahedron (V its volume, V_max and V_min over the mesh) makes small elements stiff: they are
//  carried nearly rigidly and the large ones absorb the deformation.
//
// The discretisation: P1 finite elements on the current mesh
//        K_ij = sum over the tetrahedra e containing i and j of  tau_e |e| grad(lambda_i) . grad(lambda_j)
//  with lambda_i the barycentric functions (constant gradients per tetrahedron). Linear functions are
//  exact solutions of the discrete equations: for an affine u, row i of K u is the sum over the star
//  of i of tau |e| grad(lambda_i) . grad(u), and with tau constant that is grad(u) dotted with the
//  integral of grad(lambda_i) over the star, which vanishes at an interior vertex. So with tau = 1 an
//  affine boundary displacement is reproduced exactly inside, to round-off (section 6: inaccuracy
//  there leads to premature breakdown). The Dirichlet rows
//  are eliminated: K_II u_I = -K_IB u_B, symmetric positive definite, one matrix and three
//  right-hand sides.
//
// Iteration (section 6: "by iterating this procedure it is possible to enhance further the degree of
//  mesh deformation"): with iterations = K > 1, solve k + 1 recomputes tau by eq (5) on the mesh moved
//  by solve k (stiffness still on the unmoved mesh) and solves again with the same boundary data; an
//  element inverted by solve k gets a hundredth of the smallest positive moved volume.
//
// Conventions shared by the 3D schemes (jacobi_motion.h, elastic_motion.h, mesh_motion.h)
//  - A displacement is a std::vector<Point3> indexed by vertex, of size mesh.n_vertices(). The
//    solvers read the Dirichlet values at the boundary vertices (the vertices of boundary faces) and
//    write the interior vertices (the unknowns); vertices of no live tetrahedron are neither read nor
//    written.
//  - A scheme object is built once per movement stage from the connectivity (which does not change
//    while the mesh moves), `update_geometry` recomputes the coefficients on the current points
//    (after every accepted sub-step), and `solve` may be called many times on one geometry (the
//    preconditioner or factorisation is kept; CG starts from the previous displacement).
//  - The linear solver is the one 2D uses (common/sparse_motion_solver.h), but Auto means CG
//    with incomplete Cholesky, warm-started, to the relative residual `tolerance` (1e-10): in 3D the
//    Cholesky factor fills in far more than in 2D. Measured on Kuhn boxes (Release, 2 shared cores):
//        n^3 cells, tets / vertices    Laplace (setup + first solve)         elasticity
//        20^3,  48,000 /  9,261        LDLT 0.94 + 0.03 s, CG-IC 0.13 + 0.07   LDLT 25.4 + 0.09 s, CG-IC 0.59 + 0.20
//        32^3, 196,608 / 35,937        LDLT 34.0 + 0.32 s, CG-IC 0.44 + 0.44   CG-IC 2.6 + 1.3 (62 iterations)
//        40^3, 384,000 / 68,921        CG-IC 0.91 + 0.93 (74 iterations)     CG-IC 2.9 + 1.8 (80 iterations)
//    (diagonal CG: setup cheaper, about twice the iterations). SparseCholesky stays available: it is
//    exact to round-off (the tests of affine reproduction use it) and cheap to re-solve once factorised.
//  - Jacobi (jacobi_motion.h) on the same boxes: construction 0.09 s and 0.46 s, 500 sweeps 0.10 s and
//    0.69 s (20^3, 32^3).
#pragma once

#include "common/motion_common.h"
#include "common/sparse_motion_solver.h"
#include "core3d/tet_mesh.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace evomesh::core3d {

using evomesh::LaplaceMotionOptions;  // (common/motion_common.h)
using evomesh::LinearMotionReport;
using evomesh::MotionLinearSolver;
using evomesh::SparseMotionSolver;

// --- shared by the movement schemes ------------------------------------------------------------------

/// The flat connectivity of a tetrahedral mesh that the movement schemes use, built once per stage.
/// The unknowns are the vertices of live tetrahedra that lie on no boundary face; the vertices of
/// boundary faces are the Dirichlet (boundary) vertices.
struct MotionTopology {
  std::size_t n_vertices = 0;         // mesh.n_vertices() when built
  std::size_t n_tet_slots = 0;        // mesh.n_tet_slots() when built (deleted included)
  std::vector<int> tets;              // the live tetrahedra (slot index), in mesh order; "tet k" = tets[k]
  std::vector<int> tet2vertex;        // 4 vertices per tet k, positively oriented as in the mesh
  std::vector<int> unknown2vertex;    // the interior vertices, increasing index
  std::vector<int> vertex2unknown;    // the inverse; -1 for boundary vertices and vertices of no tetrahedron
  std::vector<int> boundary_vertices; // the Dirichlet vertices, increasing index
  // Row r (unknown r) of the edge graph, in compressed rows, split in two parts:
  //  coupled: r itself and its interior neighbours, sorted by unknown (the pattern of K_II);
  std::vector<int> coupled_start;     // n_unknowns() + 1 entries
  std::vector<int> coupled_unknown;   // the column unknown of each entry
  //  Dirichlet: its boundary neighbours, sorted by vertex index (the pattern of K_IB).
  std::vector<int> dirichlet_start;   // n_unknowns() + 1 entries
  std::vector<int> dirichlet_vertex;  // the vertex index of each entry
  // tet2entry[16 k + 4 i + j] for local vertices i (row) and j (column) of tet k: e >= 0 is coupled
  // entry e, -2 - e is Dirichlet entry e, -1 means vertex i is not an unknown.
  std::vector<int> tet2entry;

  std::size_t n_unknowns() const { return unknown2vertex.size(); }
  std::size_t n_tets() const { return tets.size(); }
};

/// Builds the connectivity (time and memory linear in the mesh size).
MotionTopology build_motion_topology(const TetMesh& mesh);

/// The gradients of the four barycentric functions of the tetrahedron (p0, p1, p2, p3) and
/// det[p1 - p0, p2 - p0, p3 - p0] (six times the signed volume), which is returned. With e_k the
/// edges from p0, the gradients of lambda_1..3 are (e2 x e3, e3 x e1, e1 x e2) / det and
/// grad lambda_0 is minus their sum. Precondition: det != 0 (asserted).
double barycentric_gradients(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, Point3 gradient[4]);

/// eq (5) on the tetrahedra of `topology` with vertex positions `points` (indexed by vertex): tau[k]
/// for tet k (a non-positive volume gets the floor of the header essay). `tau` is resized to
/// topology.n_tets().
void element_diffusivity(const MotionTopology& topology, const std::vector<Point3>& points, std::vector<double>& tau);

/// eq (5) for every tetrahedron of the mesh, indexed by slot (0 for deleted slots).
std::vector<double> element_diffusivity(const TetMesh& mesh);

/// The solver the 3D schemes use for `solver`: Auto is ConjugateGradientIncompleteCholesky (see the
/// header essay), any other choice is itself.
MotionLinearSolver resolved_solver(MotionLinearSolver solver);

// --- the Laplace scheme --------------------------------------------------------------------------

/// The Laplace scheme for one movement stage (see the header essay for the protocol).
class LaplaceMotion {
public:
  /// Builds the connectivity, analyses the pattern and assembles and factorises on the current points.
  explicit LaplaceMotion(const TetMesh& mesh, const LaplaceMotionOptions& options = {});
  ~LaplaceMotion();
  LaplaceMotion(LaplaceMotion&&) noexcept;
  LaplaceMotion& operator=(LaplaceMotion&&) noexcept;

  /// Recomputes tau and K on the current points of `mesh` (same connectivity) and factorises.
  void update_geometry(const TetMesh& mesh);
  /// Solves for the interior displacement with the boundary values of `displacement` as Dirichlet
  /// data; the interior entries are the first guess (CG) on entry and the solution on exit.
  /// Precondition: displacement.size() == mesh.n_vertices() at construction.
  LinearMotionReport solve(std::vector<Point3>& displacement);
  const MotionTopology& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: LaplaceMotion(mesh, options).solve(displacement).
LinearMotionReport solve_laplace_motion(const TetMesh& mesh, std::vector<Point3>& displacement,
                                        const LaplaceMotionOptions& options = {});

}  // namespace evomesh::core3d
