// The length density function rho of paper section 3 on a triangle mesh: the functions are written
// once for both dimensions (common/length_density.h, whose essay says what rho is, where it comes
// from and how the Laplace problem is posed and clamped); here is the planar assembly they call.
//
// 2D conventions
//  - A boundary vertex is a vertex of a boundary edge; its boundary edges are its two (the mean of
//    their lengths is its rho from the boundary).
//  - K is the cotangent matrix: K_ij = -(cot a_ij + cot b_ij) / 2 for the two angles opposite edge ij
//    (one at the boundary) and K_ii = -sum_j K_ij, assembled around each interior vertex.
//  - Deleted vertices and faces (OpenMesh status) are skipped; a vertex in no live face keeps its rho.
#pragma once

#include "common/length_density.h"
#include "core2d/mesh_traits.h"
#include "core2d/tri_mesh.h"

#include <cstdint>
#include <vector>

namespace evomesh::core2d {

/// The Laplace solve of common/length_density.h on a triangle mesh: every live, non-isolated vertex
/// that is not `on_boundary` is an unknown; the others keep their rho (the Dirichlet data).
LaplaceReport solve_density_interior(TriMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options);

}  // namespace evomesh::core2d
