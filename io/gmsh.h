// Gmsh .msh files, ASCII only, versions 2.2 and 4.1: read and write.
//
// Reading (both versions):
//  - $MeshFormat: version 2, 2.0, 2.1 or 2.2 (read as 2.2) or 4.1; any other version (3.0, 4.0...) is an
//    InputError naming it; file-type 1 (binary) is refused ("binary .msh is not supported; ...").
//  - $PhysicalNames: "dim tag "name"" entries; names of the element and facet dimensions are kept
//    (on a clash between the two, the facet name wins, with a warning).
//  - $Nodes: 2.2 "id x y z" lines; 4.1 entity blocks (tags first, then coordinates; the parametric
//    coordinates of parametric=1 blocks are read and discarded). Node ids may be sparse and in any order
//    (they are looked up through a hash map); duplicates are refused. 4.1 counts are cross-checked.
//  - $Elements: 2-node lines (1), 3-node triangles (2), 4-node tetrahedra (4) and points (15, ignored);
//    every other type (quadrangles, hexahedra, prisms, pyramids, high order) is an InputError naming it.
//    Physical tag: 2.2 takes the first tag (0 without tags); 4.1 takes the first physical tag of the
//    block's entity in $Entities (0 when the entity has none, or when the file has no $Entities).
//  - $Entities (4.1): entity (dim, tag) -> physical tags; bounding boxes and bounding entities skipped.
//  - $NodeData: the first string tag is the name, integer tags are (time step, components, count);
//    1 to 9 components are accepted (Gmsh writes 1, 3 or 9; a 3-vector stays a 3-vector in 2D).
//    Nodes without a value get 0 (with a warning); a name seen twice (time steps) keeps the last.
//  - Every other section ($Comments, $Periodic, $ElementData, $PartitionedEntities...) is skipped up to
//    its $EndXxx. 2.x files that gmsh wrote once per physical group repeat elements; they are not merged.
//  Then the shared rules of format_support.h (dimension, planar check, unused nodes...).
//
// Writing: nodes numbered 1..n in MeshData order, facets then elements numbered from 1. Physical
// names are written for the dimension(s) where each tag is used (unused names at the facet dimension;
// tag 0 has no name in Gmsh and is skipped). 4.1: $Entities holds one entity per (dimension, tag),
// numbered 1.. in increasing tag order, with its physical tag (none for tag 0) and bounding box; all
// nodes go in one block on the first element entity; elements are written in MeshData order, a new
// block starting whenever the tag changes. 2.2: elements carry two tags (physical, entity).
// Point fields become $NodeData (time 0, step 0); 2-component fields are padded to 3 components.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_data.h"

namespace evomesh {

enum class GmshVersion { V22, V41 };

/// Parses the text of a .msh file; `source` names it in messages.
MeshData read_gmsh(std::string_view text, const std::string& source, std::vector<std::string>& warnings);
/// Reads a .msh file.
MeshData read_gmsh_file(const std::string& path, std::vector<std::string>& warnings);

/// The text of a .msh file for `mesh` (std::invalid_argument if the MeshData is inconsistent).
std::string gmsh_text(const MeshData& mesh, GmshVersion version, const std::string& path_for_messages = "<gmsh>");
/// Writes `path` atomically (through path + ".tmp").
void write_gmsh(const std::string& path, const MeshData& mesh, GmshVersion version);

}  // namespace evomesh
