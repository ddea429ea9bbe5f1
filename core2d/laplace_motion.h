// Mesh movement by Laplace's equation with variable diffusivity (paper section 6, eq 5), and the
// pieces every movement scheme shares (the flat connectivity, eq 5's diffusivity, the sparse solver).
//
// The problem
//  Given the displacement u on the boundary (boundary_motion.h), find u inside with
//        div(tau grad u_i) = 0,  i = 1, 2,       u_i given on B (Dirichlet),
//  each component separately, and add u to the points. The variable diffusivity
//        tau = 1 + (V_max - V_min) / V                                                      (5)
//  per element (V its area, V_max and V_min over the mesh) makes small elements stiff: they are
//  carried nearly rigidly and the large ones absorb the deformation. tau = 1 on a uniform mesh;
//  tau_max = V_max / V_min on the smallest elements.
//
// The discretisation: P1 finite elements on the current mesh
//        K_ij = sum over the elements e containing i and j of  tau_e |e| grad(phi_i) . grad(phi_j)
//  (the cotangent matrix scaled per element by tau). Linear functions are exact solutions of the
//  discrete equations, so with tau = 1 a linearly varying boundary displacement is reproduced exactly
//  inside (section 6: inaccuracy there leads to premature breakdown); the tests check it to round-off.
//  The Dirichlet rows are eliminated: K_II u_I = -K_IB u_B, symmetric positive definite, one matrix
//  and two right-hand sides (x and y).
//
// Iteration (section 6: "by iterating this procedure it is possible to enhance further the degree of
//  mesh deformation"). With iterations = K > 1, solve k + 1 recomputes tau by eq (5) on the mesh moved by
//  solve k (stiffness still on the unmoved mesh) and solves again with the same boundary data. An
//  element inverted by solve k has no meaningful V: its area is raised to a hundredth of the
//  smallest positive moved area, which makes it the stiffest element of the next solve.
//
// Conventions shared by the schemes (jacobi_motion.h, elastic_motion.h, mesh_motion.h)
//  - A displacement is a std::vector<Vec3> indexed by vertex idx (z = 0), of size mesh.n_vertices().
//    The solvers read the Dirichlet values at the boundary vertices and write the interior vertices
//    (the unknowns); deleted and isolated vertices are neither read nor written.
//  - A scheme object is built once per movement stage from the connectivity (which does not change
//    while the mesh moves), `update_geometry` recomputes the coefficients on the current points
//    (after every accepted sub-step), and `solve` may be called many times on one geometry: the
//    direct solver reuses its factorisation, so a halved re-attempt costs two triangular solves.
//
// Linear solver
//  Auto: SimplicialLDLT with AMD ordering up to 1e5 unknowns: the ordering and the symbolic
//  factorisation are done once per stage, the numeric factorisation once per geometry, and each
//  solve is two triangular solves, so the re-attempts after a refusal are nearly free. Above 1e5
//  unknowns CG preconditioned by a smoothed-aggregation V-cycle (common/multigrid.h; the hierarchy
//  set up once per geometry, every solve warm-started), whose cost grows linearly where the factor's
//  grows like n^1.5: W5 (5.8e5 unknowns, one solve from scratch) 13.6 s with LDLT, 4.8 s with it
//  (setup 3.2 s, solve of both components 1.4 s). CG with incomplete Cholesky or the diagonal is
//  there too (10 s per solve at tolerance 1e-10 on 4.9e5 unknowns). Details in
//  common/sparse_motion_solver.cpp (the solver is shared with core3d).
#pragma once

#include "common/motion_common.h"
#include "common/sparse_motion_solver.h"
#include "core2d/tri_mesh.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace evomesh::core2d {

// --- shared by the movement schemes ------------------------------------------------------------------

/// The flat connectivity of a mesh that the movement schemes use, built once per movement stage.
/// The unknowns are the live vertices on no boundary edge that belong to a face; the others live
/// vertices of faces are Dirichlet (boundary) vertices.
struct MotionTopology {
  std::size_t n_vertices = 0;         // mesh.n_vertices() when built (the index space, deleted included)
  std::size_t n_face_indices = 0;     // mesh.n_faces() when built
  std::vector<int> faces;             // the live faces (face idx), in mesh order; "face k" = faces[k]
  std::vector<int> face2vertex;       // 3 vertex idx per face k, counter-clockwise
  std::vector<int> unknown2vertex;    // the interior vertices, increasing idx
  std::vector<int> vertex2unknown;    // the inverse; -1 for Dirichlet, isolated and deleted vertices
  std::vector<int> boundary_vertices; // the Dirichlet vertices, increasing idx
  // Row r (unknown r) of the edge graph, in compressed rows, split in two parts:
  //  coupled: r itself and its interior neighbours, sorted by unknown (the pattern of K_II);
  std::vector<int> coupled_start;     // n_unknowns() + 1 entries
  std::vector<int> coupled_unknown;   // the column unknown of each entry
  //  Dirichlet: its boundary neighbours, sorted by vertex idx (the pattern of K_IB).
  std::vector<int> dirichlet_start;   // n_unknowns() + 1 entries
  std::vector<int> dirichlet_vertex;  // the vertex idx of each entry
  // face2entry[9 k + 3 i + j] for local vertices i (row) and j (column) of face k: e >= 0 is coupled
  // entry e, -2 - e is Dirichlet entry e, -1 means vertex i is not an unknown.
  std::vector<int> face2entry;

  std::size_t n_unknowns() const { return unknown2vertex.size(); }
  std::size_t n_faces() const { return faces.size(); }
};

/// Builds the connectivity (OpenMesh circulators are used here, once, and never in a solve).
MotionTopology build_motion_topology(const TriMesh& mesh);

/// eq (5) on the faces of `topology` with vertex positions `points` (indexed by vertex idx): tau[k]
/// for face k. A face whose area is not positive gets the area floor of the header essay (on a valid
/// mesh this never happens). `tau` is resized to topology.n_faces().
void element_diffusivity(const MotionTopology& topology, const Vec3* points, std::vector<double>& tau);

/// eq (5) for every face of the mesh, indexed by face idx (0 for deleted faces).
std::vector<double> element_diffusivity(const TriMesh& mesh);

// The dimension-free pieces (common/motion_common.h, sparse_motion_solver.h), named here as
// they were before core3d shared them.
using evomesh::LinearMotionReport;
using evomesh::MotionLinearSolver;
using evomesh::SparseMotionSolver;
using evomesh::to_string;

// --- the Laplace scheme --------------------------------------------------------------------------

using evomesh::LaplaceMotionOptions;  // (common/motion_common.h)

/// The Laplace scheme for one movement stage (see the header essay for the protocol).
class LaplaceMotion {
public:
  /// Builds the connectivity, analyses the pattern and assembles and factorises on the current points.
  explicit LaplaceMotion(const TriMesh& mesh, const LaplaceMotionOptions& options = {});
  ~LaplaceMotion();
  LaplaceMotion(LaplaceMotion&&) noexcept;
  LaplaceMotion& operator=(LaplaceMotion&&) noexcept;

  /// Recomputes tau and K on the current points of `mesh` (same connectivity) and factorises.
  void update_geometry(const TriMesh& mesh);
  /// Solves for the interior displacement with the boundary values of `displacement` as Dirichlet
  /// data; the interior entries are the first guess (CG) on entry and the solution on exit.
  /// Precondition: displacement.size() == mesh.n_vertices() at construction.
  LinearMotionReport solve(std::vector<Vec3>& displacement);
  const MotionTopology& topology() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: LaplaceMotion(mesh, options).solve(displacement).
LinearMotionReport solve_laplace_motion(const TriMesh& mesh, std::vector<Vec3>& displacement,
                                        const LaplaceMotionOptions& options = {});

}  // namespace evomesh::core2d
