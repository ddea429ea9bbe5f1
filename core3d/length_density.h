// The length density function rho of paper section 3 on a tetrahedral mesh: at every vertex, the
// edge length the mesh should have there. The same API shape as core2d/length_density.h, whose
// essay (what rho is, the sources, the discrete Laplace problem, the clamping) holds here too; the
// options, the report and the sparse solver are shared with it.
//
// 3D conventions
//  - A boundary vertex is a vertex of a boundary face; a boundary edge is an edge of a boundary face
//    (each is shared by exactly two of them on a valid mesh, and counted once). At a boundary vertex
//    rho is the mean length of the boundary edges incident to it on the boundary surface (ref [4]).
//  - K is the P1 stiffness of linear tetrahedra: with lambda_a the barycentric functions of a
//    tetrahedron T, K_ab += |T| grad lambda_a . grad lambda_b. It has no sign guarantee off the
//    diagonal (dihedral angles above 90 degrees give positive entries), hence the clamping to
//    [min, max] of the boundary values, as in 2D.
//  - Deleted tetrahedra are skipped. A vertex in no live tetrahedron is not touched by any function
//    here (no equation holds it); every other vertex is.
#pragma once

#include "common/length_density.h"
#include "core3d/tet_mesh.h"

#include <functional>
#include <string>

namespace evomesh::core3d {

using evomesh::DensitySource;
using evomesh::LaplaceOptions;
using evomesh::LaplaceReport;
using evomesh::LaplaceSolver;

/// Everything that selects and parameterizes a density source, for compute_density().
struct LengthDensityOptions {
  DensitySource source = DensitySource::Boundary;  // where rho comes from
  double uniform_length = 0.0;                     // Uniform: the edge length (> 0, finite)
  std::function<double(const Point3&)> analytic;   // Analytic: rho of a point (must be set)
  std::string field_name;                          // Field: the scalar user field holding rho
  LaplaceOptions laplace;                          // Boundary: the interior solve
};

/// rho from the boundary (section 3): boundary vertices get the mean length of their incident
/// boundary edges, interior vertices the P1 Laplace solution with those Dirichlet values, clamped to
/// the boundary range. Sets has_rho. When the mesh already has rho, it is the CG initial guess.
LaplaceReport compute_boundary_density(TetMesh& mesh, const LaplaceOptions& options = {});

/// The interior solve alone: boundary vertices keep the rho they have (the Dirichlet data) and every
/// interior vertex gets the P1 Laplace solution, clamped to [min, max] of the boundary values. Sets
/// has_rho.
LaplaceReport solve_laplace_interior(TetMesh& mesh, const LaplaceOptions& options = {});

/// rho = h at every vertex of a live tetrahedron. Precondition (asserted): h > 0 and finite.
void set_uniform_density(TetMesh& mesh, double h);

/// rho = rho_of_point(p) at every vertex of a live tetrahedron. Throws std::invalid_argument naming
/// the point when the callback returns a non-positive or non-finite value; the mesh is then unchanged.
void set_density(TetMesh& mesh, const std::function<double(const Point3&)>& rho_of_point);

/// rho = the scalar user field `field_name` at every vertex of a live tetrahedron. Throws
/// InputError("", 0, "no scalar field 'X'") when there is no such field or it has more than one
/// component, and an InputError naming the vertex (stable id) for a non-positive or non-finite value;
/// the mesh is then unchanged.
void set_density_from_field(TetMesh& mesh, const std::string& field_name);

/// Dispatches on options.source to one of the four functions above. The report is empty (no
/// unknowns) for the sources that solve nothing.
LaplaceReport compute_density(TetMesh& mesh, const LengthDensityOptions& options);

}  // namespace evomesh::core3d
