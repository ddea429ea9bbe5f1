// Medit .mesh files (the ASCII format of MMG and libMeshb): read and write.
//
// Reading: keywords are case-insensitive, '#' starts a comment, layout is free (tokens).
//  - MeshVersionFormatted 1, 2 or 3 (the ASCII layout is the same), then Dimension 2 or 3.
//  - Vertices: n, then per vertex x y (z) ref, with z only when Dimension is 3; vertex refs are ignored.
//  - Edges (v1 v2 ref), Triangles (v1 v2 v3 ref), Tetrahedra (v1..v4 ref): 1-based vertex indices;
//    refs become element tags (the highest dimension) or facet tags (one dimension lower).
//  - Blocks whose item size is known are skipped: Corners, RequiredVertices, Ridges, RequiredEdges,
//    RequiredTriangles, RequiredTetrahedra (1 integer each), NormalAtVertices, TangentAtVertices (2),
//    NormalAtTriangleVertices (3), Normals, Tangents (Dimension reals).
//  - Quadrilaterals, Hexahedra, Prisms, Pyramids and high-order blocks are InputErrors naming the block;
//    any other keyword is an InputError naming it (its block cannot be skipped safely).
//  - End is required (a file without it is reported as truncated).
//  Then the shared rules of format_support.h.
//
// Writing: MeshVersionFormatted 2; Dimension 2 (x y ref) for a triangle mesh, 3 for a tetrahedral
// mesh; Vertices with ref 0; facets (Edges in 2D, Triangles in 3D) then elements (Triangles in 2D,
// Tetrahedra in 3D) with their tags as refs; End. Doubles with 17 significant digits. Fields and tag
// names have no place in a .mesh and are not written.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_data.h"

namespace evomesh {

MeshData read_medit(std::string_view text, const std::string& source, std::vector<std::string>& warnings);
MeshData read_medit_file(const std::string& path, std::vector<std::string>& warnings);

std::string medit_text(const MeshData& mesh, const std::string& path_for_messages = "<medit>");
void write_medit(const std::string& path, const MeshData& mesh);

}  // namespace evomesh
