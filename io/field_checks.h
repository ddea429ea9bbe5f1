// The checks both cores make on the fields of a MeshData before they carry them (each core builds its
// own mesh, core2d::TriMesh::from_data and core3d::TetMesh::from_data, and must refuse the same
// things with the same words).
#pragma once

#include "io/mesh_data.h"

#include <cstddef>
#include <string>

namespace evomesh {

/// Throws InputError naming `file` when element field `field` cannot be carried: other than one value
/// (or 2, 3 components) per element, or a value that is not finite (naming the element, 1-based).
void check_element_field(const CellField& field, std::size_t n_elements, const std::string& file);

}  // namespace evomesh
