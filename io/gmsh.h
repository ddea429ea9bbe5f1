// Gmsh .msh files, versions 2.2 and 4.1, ASCII and binary: read and write.
//
// Reading (both versions, both file types):
//  - $MeshFormat: version 2, 2.0, 2.1 or 2.2 (read as 2.2) or 4.1; any other version (3.0, 4.0...) is an
//    InputError naming it. File-type 0 is ASCII, 1 binary: binary needs data-size 8 and the int 1
//    right after the line (a big-endian file or another value is an InputError).
//  - Binary: $Entities, $Nodes, $Elements (4.1) and the values of $NodeData/$ElementData are read from
//    the bytes with bounds checks; every count is checked against the bytes that remain before any
//    allocation; truncated data, lying counts and non-finite doubles are InputErrors at the line of
//    the section header ("FILE:LINE: $Nodes: truncated binary data ..."). Unknown sections of a
//    binary file are skipped up to a line that starts with their $EndXxx.
//  - $PhysicalNames: "dim tag "name"" entries; names of the element and facet dimensions are kept
//    (on a clash between the two, the facet name wins, with a warning).
//  - $Nodes: 2.2 "id x y z" records; 4.1 entity blocks (tags first, then coordinates; the parametric
//    coordinates of parametric=1 blocks are read and discarded). Node ids may be sparse; duplicates are
//    refused. 4.1: the nodes are put in the order of their tags (gmsh regroups evomesh's node blocks by
//    entity when it re-saves a file; the tags bring back evomesh's order). A 4.1 header that declares
//    more nodes than the blocks hold is a warning (gmsh 4.8 writes such headers when it saves only
//    physical groups); more nodes than declared is an InputError.
//  - $Elements: 2-node lines (1), 3-node triangles (2), 4-node tetrahedra (4) and points (15, ignored);
//    every other type is an InputError naming it. Physical tag: 2.2 takes the first tag (0 without
//    tags); 4.1 takes the first physical tag of the block's entity in $Entities (0 when the entity has
//    none, or when the file has no $Entities; an entity missing from $Entities is an InputError). 4.1:
//    the cells of each dimension are put in the order of their element tags (this restores evomesh's
//    element order, see Writing). 2.x files that gmsh wrote once per physical group repeat elements
//    under new ids; they are not merged. Element ids are unique across the file, every dimension
//    included (a repeated id is an InputError naming both lines).
//  - $PartitionedEntities (4.1, what `gmsh -part N` writes in one file, ASCII or binary): the
//    partitions are merged back into one mesh. A block on a partitioned entity whose parent has its
//    dimension takes the parent's first physical tag from $Entities; a block on a partitioned entity
//    whose parent has a higher dimension holds the partitioner's boundary between partitions (lines,
//    triangles, points that the unpartitioned mesh does not have) and is skipped, as is a block on a
//    ghost entity. Nodes are listed once in such files, so nodes shared by partitions are one node.
//    $GhostElements and the partitions' $PhysicalNames additions need nothing. (-part_split files,
//    one per partition, are each read as their own mesh.)
//  - $NodeData -> point_fields: the first string tag is the name, integer tags are (time step,
//    components, count); 1 to 9 components. Nodes without a value get 0 (with a warning); a name seen
//    twice (time steps) keeps the last.
//  - $ElementData -> cell_fields, the same way: values of the elements of the mesh's element dimension
//    (tetrahedra in 3D, triangles in 2D) are kept, values of facets/lines/points are ignored; an
//    element tag that names no element is an InputError; elements without a value get 0 (warning),
//    a field with values at fewer than half of the elements is ignored (warning).
//  - Every other section ($Comments, $Periodic, $GhostElements...) is skipped.
//  - Memory: every count is checked against the bytes that remain before anything is reserved;
//    nodes numbered consecutively need no id map. Nodes and elements peak at about 6 times the file
//    size, the text included (2e6 shuffled nodes "id 0 0 0": 5.5; 2e6 triangles in reverse id
//    order: 5.6; files gmsh and evomesh write: 2.6-3.5); a field adds at most 8 bytes per value.
//  Then the shared rules of format_support.h (dimension, planar check, unused nodes...).
//
// Writing (GmshWriteOptions: version, binary): nodes are tagged 1..n in MeshData order; facets are
// tagged 1..nf and elements nf+1..nf+ne in MeshData order. Physical names are written at the
// dimension(s) where each tag is used (unused names at the facet dimension; tag 0 gets no name).
// ASCII doubles have 17 significant digits; binary doubles are the exact bits (little-endian hosts).
//  - 4.1: $Entities holds one entity per (dimension, tag): curves and surfaces in 2D, surfaces and
//    volumes in 3D, numbered 1.. in increasing tag order per dimension, with a bounding box. An entity
//    of tag t != 0 has the physical tag t. An entity of tag 0 has no physical tag when no cell of the
//    mesh has a tag; otherwise it gets the physical tag 0, because meshio 7.0 builds its
//    'gmsh:physical' cell data only from entities that have one and refuses a file where some blocks
//    have none ("Incompatible cell data"); gmsh keeps such cells when it re-saves. $Elements has one
//    block per entity, facets first, cells in MeshData order inside a block (so element tags are not
//    increasing through the file when tags interleave; the 4.1 reader sorts them back). $Nodes holds
//    the nodes in MeshData order, cut into blocks: each block is on an element entity that uses all of
//    its nodes (the previous block's entity while possible), so each node is written once, in an
//    entity it belongs to, and node tags increase through the file.
//  - 2.2: cells in MeshData order, facets first, each with two tags (physical, entity). Binary 2.2
//    writes one element block for the facets and one for the elements.
//  - Point fields become $NodeData, cell fields $ElementData (time 0, step 0); 2-component fields are
//    padded to 3 components. $ElementData lists every cell in file order, facets with the value 0, so
//    that readers that split the values by cell block (meshio) find one value per cell. Known limit:
//    meshio 7.0's binary reader wants the tags of $ElementData to be 1..N in file order, which a 4.1
//    file has only when the facet tags and the element tags are each sorted in the MeshData.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_data.h"

namespace evomesh {

enum class GmshVersion { V22, V41 };

/// How write_gmsh and gmsh_text write: MSH version, ASCII (default) or binary (little-endian).
struct GmshWriteOptions {
  GmshVersion version = GmshVersion::V41;
  bool binary = false;
};

/// Parses the text of a .msh file; `source` names it in messages.
MeshData read_gmsh(std::string_view text, const std::string& source, std::vector<std::string>& warnings);
/// Reads a .msh file.
MeshData read_gmsh_file(const std::string& path, std::vector<std::string>& warnings);

/// The text of a .msh file for `mesh` (std::invalid_argument if the MeshData is inconsistent).
std::string gmsh_text(const MeshData& mesh, GmshVersion version, const std::string& path_for_messages = "<gmsh>");
/// Writes `path` atomically (through path + ".tmp"), ASCII.
void write_gmsh(const std::string& path, const MeshData& mesh, GmshVersion version);

/// The bytes of a .msh file for `mesh` (binary when options.binary; a std::string holds them).
std::string gmsh_text(const MeshData& mesh, const GmshWriteOptions& options,
                      const std::string& path_for_messages = "<gmsh>");
/// Writes `path` atomically (through path + ".tmp").
void write_gmsh(const std::string& path, const MeshData& mesh, const GmshWriteOptions& options);

}  // namespace evomesh
