// The 3D MeshInfo: counts, tags, dihedral angles, shape and validity of a TetMesh (see
// io/mesh_info.h for the keys).
#pragma once

#include "io/mesh_info.h"
#include "core3d/tet_mesh.h"

namespace evomesh::core3d {

/// Summarizes the mesh; runs the full validity checker for `valid` and `problems`.
MeshInfo mesh_info(const TetMesh& mesh);

}  // namespace evomesh::core3d
