// The length density function rho of paper section 3 on a tetrahedral mesh: the functions are
// written once for both dimensions (common/length_density.h, whose essay says what rho is, where it
// comes from and how the Laplace problem is posed and clamped); here is the 3D assembly they call.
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
#include "core3d/mesh_traits.h"
#include "core3d/tet_mesh.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace evomesh::core3d {

/// The Laplace solve of common/length_density.h on a tetrahedral mesh: every vertex of a live
/// tetrahedron that is not `on_boundary` is an unknown; the others keep their rho.
LaplaceReport solve_density_interior(TetMesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options);

/// visit(a, b) for every edge of a boundary face, once, a < b, in increasing (a, b) order.
template <class Visit>
void for_each_boundary_edge(const TetMesh& mesh, Visit&& visit) {
  // Each boundary edge once, as (smaller vertex, larger vertex) packed in 64 bits.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.n_boundary_faces());
  for (const BoundaryFace& face : mesh.boundary_faces())
    for (int i = 0; i < 3; ++i) {
      const auto a = static_cast<std::uint32_t>(face.v[static_cast<std::size_t>(i)]);
      const auto b = static_cast<std::uint32_t>(face.v[static_cast<std::size_t>((i + 1) % 3)]);
      edges.push_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (std::uint64_t key : edges) visit(static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu));
}

}  // namespace evomesh::core3d
