// The length density function rho of paper section 3: at every vertex, the edge length the mesh
// should have there.
//
// What rho is
//  - Every size in evomesh is an edge length: rho(v) is the target length of the edges around v, in
//    the units of the coordinates. It is always positive and finite. Adaptation compares it with
//    the actual local length scale h of an element (section 3: the circumradius) and refines where
//    rho < h, coarsens where rho is larger; the error estimators of section 4 rescale it.
//  - It lives on vertices (TriMesh::rho, TetMesh::rho) and is linear on each element.
//
// Where it comes from (DensitySource)
//  - Boundary: the paper's default. At a boundary vertex rho is the mean length of the boundary
//    edges incident to it (ref [4]); everywhere else rho solves Laplace's equation with these values
//    as Dirichlet data, so the volume grades smoothly between boundary sizes:
//
//          0.1   0.1   0.1          boundary vertex: mean of its two boundary edges
//         +-----+-----+----+        interior vertex: solves  sum_j K_ij rho_j = 0
//         |  .     .    .  |
//     0.1 +    ~0.15       + 0.2
//         |  .     .    .  |
//         +-----+-----+----+
//
//  - Uniform: one length everywhere.
//  - Analytic: a callback of the position.
//  - Field: a scalar user field of the mesh (read from a file).
//
// The discrete Laplace problem
//  - P1 finite elements on the current mesh: K is the stiffness matrix of linear elements, which in
//    2D is the cotangent matrix, K_ij = -(cot a_ij + cot b_ij) / 2 for the two angles opposite edge ij
//    and K_ii = -sum_j K_ij. Linear functions are exact solutions of the discrete equations (the
//    paper's section 6 argument): linear boundary data is reproduced exactly inside.
//  - Boundary rows are Dirichlet; they are eliminated, so the system solved is the symmetric positive
//    definite block K_II rho_I = -K_IB rho_B over the interior vertices.
//  - On meshes with obtuse angles some weights are negative and the discrete maximum principle is
//    lost: the solution can overshoot the boundary data. A density outside the range of the
//    boundary values is meaningless, so interior values are CLAMPED to [min, max] of the Dirichlet
//    values (LaplaceReport::n_clamped counts them). The same holds in 3D.
//  - Deleted vertices and faces (OpenMesh status) are skipped; a vertex in no live face keeps its
//    rho. A mesh with no interior vertex only gets the boundary means.
//
// The vocabulary shared with core3d (the sources, the options, the report, the sparse solver) is in
// common/length_density.h.
#pragma once

#include "common/length_density.h"
#include "core2d/boundary_curve.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace evomesh::core2d {

class TriMesh;

using evomesh::DensitySource;
using evomesh::LaplaceOptions;
using evomesh::LaplaceReport;
using evomesh::LaplaceSolver;
using evomesh::to_string;

/// Everything that selects and parameterizes a density source, for compute_density().
struct LengthDensityOptions {
  DensitySource source = DensitySource::Boundary;  // where rho comes from
  double uniform_length = 0.0;                     // Uniform: the edge length (> 0, finite)
  std::function<double(const Vec3&)> analytic;     // Analytic: rho of a point (must be set)
  std::string field_name;                          // Field: the scalar user field holding rho
  LaplaceOptions laplace;                          // Boundary: the interior solve
};

/// rho from the boundary (section 3): boundary vertices get the mean length of their incident
/// boundary edges, interior vertices the P1 Laplace solution with those Dirichlet values, clamped to
/// the boundary range. Sets has_rho. When the mesh already has rho, it is the CG initial guess.
LaplaceReport compute_boundary_density(TriMesh& mesh, const LaplaceOptions& options = {});

/// The interior solve alone: the vertices on boundary edges keep the rho they have (the Dirichlet
/// data; any positive values, e.g. a linear function in tests) and every interior vertex gets the P1
/// Laplace solution, clamped to [min, max] of the boundary values. Sets has_rho.
LaplaceReport solve_laplace_interior(TriMesh& mesh, const LaplaceOptions& options = {});

/// rho = h at every live vertex. Precondition (asserted): h > 0 and finite.
void set_uniform_density(TriMesh& mesh, double h);

/// rho = rho_of_point(p) at every live vertex. Throws std::invalid_argument naming the point when the
/// callback returns a non-positive or non-finite value; the mesh is then unchanged.
void set_density(TriMesh& mesh, const std::function<double(const Vec3&)>& rho_of_point);

/// rho = the scalar user field `field_name` at every live vertex. Throws InputError("", 0, "no scalar
/// field 'X'") when there is no such field or it has more than one component, and an InputError
/// naming the vertex (stable id) for a non-positive or non-finite value; the mesh is then unchanged.
void set_density_from_field(TriMesh& mesh, const std::string& field_name);

/// Dispatches on options.source to one of the four functions above. The report is empty (no
/// unknowns) for the sources that solve nothing.
LaplaceReport compute_density(TriMesh& mesh, const LengthDensityOptions& options);

}  // namespace evomesh::core2d
