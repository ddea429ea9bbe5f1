// The 2D MeshInfo: counts, tags, triangle angles, shape and validity of a TriMesh (see
// io/mesh_info.h for the keys).
#pragma once

#include "io/mesh_info.h"
#include "core2d/tri_mesh.h"

namespace evomesh::core2d {

/// Summarizes the mesh; runs the full validity checker (check_mesh) for `valid` and `problems`.
MeshInfo mesh_info(const TriMesh& mesh);

}  // namespace evomesh::core2d
