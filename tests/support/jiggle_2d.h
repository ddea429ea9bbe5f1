// A structured triangle mesh made unstructured for the tests: every interior vertex moved by up
// to `fraction` of the spacing h, reproducibly (a fixed seed); the mesh stays valid below 0.25.
#pragma once

#include "core2d/tri_mesh.h"

#include <random>

namespace evomesh_test {

inline void jiggle_interior(evomesh::core2d::TriMesh& mesh, double h, double fraction, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-fraction * h, fraction * h);
  for (evomesh::core2d::VertexHandle v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    evomesh::core2d::Vec3 p = mesh.point(v);
    p[0] += offset(random);
    p[1] += offset(random);
    mesh.set_point(v, p);
  }
}

}  // namespace evomesh_test
