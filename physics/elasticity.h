// Plane-strain isotropic linear elasticity on a TriMesh with quadratic (P2) triangles: the stress field
// of the crack nucleation example (paper section 9: a solid under lateral tension; static adaptation
// follows its strain energy density, and the same density drives the surface diffusion of
// surface_diffusion.h).
//
// The problem
//   -div sigma = f in the domain, sigma = lambda tr(eps) I + 2 mu eps, eps = (grad u + grad u^T) / 2,
//   lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu))                       (plane strain)
// with, on each boundary tag, one of
//   Free         sigma n = 0
//   Traction     sigma n = t (a constant vector per unit length)
//   Roller       u . n = g (a constant), and the tangential traction is zero: the wall slides freely
//   Displacement u = u_D(x) (a callback; Fixed is u = 0)
// n is the outward unit normal. The strain energy density is w = sigma : eps / 2; the out-of-plane
// stress is sigma_zz = nu (sigma_xx + sigma_yy) (it does work on no strain, so it is not in w).
//
// The discretisation
//  - Nodes: every live vertex and the midpoint of every live edge ("straight P2": the mid-edge node is
//    on the chord, also on a curved boundary, so every element is affine and the domain is the mesh's
//    polygon). On an exact curve (a Circle) the chord's O(h^2) distance from it caps the energy-norm
//    order at 3/2 near that boundary, which an isoparametric node on the curve would restore; the
//    crack example does not need it: its moving surface is a polyline, the mesh's own geometry.
//    Node numbering: vertex v is node v.idx(), edge e is node n_vertices() + e.idx(); unused slots
//    (deleted elements) carry no unknown. In a face, the local order is v0 v1 v2 (OpenMesh's face
//    order: v0 the to-vertex of halfedge_handle(f), counter-clockwise) then the edges v0v1, v1v2,
//    v2v0. Shape functions in barycentric coordinates L: N_i = L_i (2 L_i - 1), N_01 = 4 L0 L1, ...
//  - Stiffness K_e = int B^T D B, exactly, by the three-point rule of degree 2 (B is linear on an
//    affine P2 triangle); body force and errors by Dunavant's seven-point rule of degree 5; a
//    constant traction gives the Simpson loads l/6, 2l/3, l/6 to the edge's three nodes.
//  - Constraints: a node on a roller wall works in the basis (n, t) of that wall (for a mid-edge
//    node the normal of its edge; for a vertex the normalised sum of the length-weighted normals of
//    its roller edges), its normal component prescribed and its tangential one free. Where roller
//    edges whose normals differ by more than 30 degrees meet (a corner of two walls, of one tag or
//    two) the vertex is fully prescribed by the two most different ones. A Displacement condition
//    beats a roller at a vertex they share (the smallest tag's, where two Displacement tags meet).
//    The prescribed components are eliminated (moved to the right-hand side), which leaves the
//    matrix symmetric positive definite on the free components when the conditions remove the three
//    rigid motions. One material for every region; interface edges carry no condition.
//  - The solve: Eigen's SimplicialLDLT (AMD ordering) on the reduced SPD matrix. A direct solve has
//    no iteration tolerance, and the surface diffusion is driven by the O(A k) variation of w along
//    the surface, a few percent of w itself, which an iterative tolerance would have to resolve; in
//    2D the fill stays modest (measured, assembly and solve: 8 300 unknowns 0.07 s, 33 000 0.3 s,
//    131 000 1.7 s on a 2-core machine, physics/README.md). LDLT rather than LLT so that a
//    problem whose conditions leave a rigid motion free is told by its pivots (a value, not an
//    exception: ElasticityStatus::Singular).
//
// What comes out
//  - the displacement at every vertex and every mid-edge node;
//  - per element the strain and stress at the centroid (the element mean: eps is linear on the
//    element) and the mean of w over the element (int w / area, exact: w is quadratic);
//  - per vertex the recovered strain, stress and w: the strains of the elements around the vertex,
//    each evaluated AT the vertex from its P2 field, averaged with the elements' angles at the vertex
//    as weights, then sigma = D eps and w = sigma : eps / 2. Error O(h^2) like the P2 stress itself,
//    also at a boundary vertex (no extrapolation from the interior is needed: a P2 element's strain
//    at its own corner is already second-order accurate). physics/README.md has the measured
//    accuracy at a free surface.
#pragma once

#include "common/point.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <functional>
#include <map>
#include <vector>

namespace evomesh::physics {

/// A function of position (z = 0) giving a vector (z ignored): a prescribed displacement, a body force.
using VectorField = std::function<Point3(const Point3& position)>;

enum class ElasticBoundaryKind {
  Free,          // sigma n = 0
  Traction,      // sigma n = traction
  Roller,        // u . n = normal_displacement, zero tangential traction
  Displacement,  // u = displacement(x) (zero when the callback is empty: fixed)
};

/// The condition on the boundary edges of one tag.
struct ElasticBoundaryCondition {
  ElasticBoundaryKind kind = ElasticBoundaryKind::Free;
  Point3 traction{0, 0, 0};        // Traction: force per unit length (x, y)
  double normal_displacement = 0;  // Roller: the prescribed u . n, n the outward normal
  VectorField displacement;        // Displacement: u(x); empty = fixed (u = 0)

  static ElasticBoundaryCondition free() { return {}; }
  static ElasticBoundaryCondition traction_of(double tx, double ty);
  /// u . n = g with n the outward normal (g > 0 pulls the wall outwards).
  static ElasticBoundaryCondition roller(double g = 0.0);
  static ElasticBoundaryCondition fixed();
  static ElasticBoundaryCondition prescribed(VectorField u);
};

struct ElasticityOptions {
  double young = 1.0;    // Young's modulus E (> 0)
  double poisson = 0.3;  // Poisson's ratio nu (-1 < nu < 0.5: plane strain needs 1 - 2 nu > 0)
  std::map<int, ElasticBoundaryCondition> boundary;  // per boundary tag; a tag not named is free
  VectorField body_force;  // f per unit area; empty = none (the crack example has none)
  double singular_pivot = 1e-12;  // an LDLT pivot below this times the largest one means the
                                  // conditions leave a rigid motion free (Singular)
};

enum class ElasticityStatus {
  Solved,
  Singular,  // the constraints leave a rigid motion (or a mechanism) free: no unique solution
};

/// Plane strain: (eps_xx, eps_yy, gamma_xy = 2 eps_xy) and (sigma_xx, sigma_yy, sigma_xy).
using Strain = std::array<double, 3>;
using Stress = std::array<double, 3>;

/// The P2 solution and what is derived from it; every vector is indexed by slot (vertex idx, edge
/// idx, face idx) and holds zeros at deleted slots.
struct ElasticSolution {
  ElasticityStatus status = ElasticityStatus::Solved;
  double young = 1.0, poisson = 0.3;      // the material, for the evaluations below
  std::vector<Point3> vertex_displacement;  // per vertex slot
  std::vector<Point3> edge_displacement;    // per edge slot: the mid-edge node
  std::vector<Strain> element_strain;       // per face slot: at the centroid (the element mean)
  std::vector<Stress> element_stress;       // per face slot: at the centroid
  std::vector<double> element_energy_density;  // per face slot: int_e w / |e|
  std::vector<Strain> vertex_strain;        // per vertex slot: recovered (header essay)
  std::vector<Stress> vertex_stress;        // per vertex slot: D vertex_strain
  std::vector<double> vertex_energy_density;   // per vertex slot: w of the recovered strain
  double strain_energy = 0.0;               // int w over the domain
  int n_unknowns = 0;                       // free components after eliminating the constrained ones
};

/// Assembles and solves (header essay). Preconditions: E > 0, -1 < nu < 0.5 (asserted), a valid
/// counter-clockwise mesh. Tags not named in options.boundary are free. Status Singular when the
/// conditions do not remove the rigid motions (the fields are then left zero).
ElasticSolution solve_elasticity(const core2d::TriMesh& mesh, const ElasticityOptions& options);

/// The plane-strain stress of a strain: sigma = D eps.
Stress plane_strain_stress(const Strain& eps, double young, double poisson);
/// w = sigma : eps / 2 for that stress.
double strain_energy_density(const Strain& eps, double young, double poisson);

/// The P2 displacement in face f at barycentric coordinates `bary` of its vertices in OpenMesh's
/// face order (the order of mesh.element_vertices(f)).
Point3 displacement_at(const core2d::TriMesh& mesh, const ElasticSolution& solution, core2d::FaceHandle f,
                       const std::array<double, 3>& bary);
/// The P2 strain there.
Strain strain_at(const core2d::TriMesh& mesh, const ElasticSolution& solution, core2d::FaceHandle f,
                 const std::array<double, 3>& bary);

/// A quadrature rule on the reference triangle: barycentric points and weights summing to 1 (multiply
/// by the area). Dunavant's seven-point rule, exact for degree 5: what the tests integrate errors with.
struct TriangleQuadrature {
  std::vector<std::array<double, 3>> points;
  std::vector<double> weights;
};
const TriangleQuadrature& degree5_quadrature();

}  // namespace evomesh::physics
