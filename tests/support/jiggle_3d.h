// A structured tetrahedral mesh made unstructured for the tests: every interior vertex moved by up
// to `fraction` of the spacing h, reproducibly (a fixed seed); the Kuhn tetrahedra of a cube of
// side h survive 0.1 h.
#pragma once

#include "core3d/tet_mesh.h"

#include <random>
#include <vector>

namespace evomesh_test {

/// Vertex -> on a boundary face.
inline std::vector<bool> on_boundary(const evomesh::core3d::TetMesh& mesh) {
  std::vector<bool> b(mesh.n_vertices(), false);
  for (const evomesh::core3d::BoundaryFace& f : mesh.boundary_faces())
    for (int v : f.v) b[static_cast<std::size_t>(v)] = true;
  return b;
}

inline void jiggle_interior(evomesh::core3d::TetMesh& mesh, double h, double fraction, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-fraction * h, fraction * h);
  const std::vector<bool> boundary = on_boundary(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (boundary[static_cast<std::size_t>(v)]) continue;
    evomesh::Point3 p = mesh.point(v);
    for (double& c : p) c += offset(random);
    mesh.set_point(v, p);
  }
}

}  // namespace evomesh_test
