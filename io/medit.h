// Medit .mesh files (the ASCII format of MMG and libMeshb) and MMG's .sol size maps: read and write.
//
// Reading a .mesh: keywords are case-insensitive, '#' starts a comment, layout is free (tokens).
//  - MeshVersionFormatted 1, 2 or 3 (the ASCII layout is the same), then Dimension 2 or 3.
//  - Vertices: n, then per vertex x y (z) ref, with z only when Dimension is 3. The refs (32-bit
//    integers) become MeshData::point_tags, one per point that assemble keeps (in its order); point_tags
//    stays empty when every kept ref is 0.
//  - Edges (v1 v2 ref), Triangles (v1 v2 v3 ref), Tetrahedra (v1..v4 ref): 1-based vertex indices;
//    refs become element tags (the highest dimension) or facet tags (one dimension lower).
//  - Tag names: whole-line comments "# evomesh-name DIM TAG NAME" anywhere in the file (evomesh writes
//    them after Dimension). NAME is the rest of the line after one blank, verbatim, spaces included
//    (a CR before the LF is dropped). DIM is the dimension of the entities the tag is on; names at the
//    element and facet dimensions are kept as for Gmsh (on a clash the facet name wins), others are
//    dropped. A malformed evomesh-name comment is ignored with a warning; other comments are ignored.
//  - Blocks that refer to others are checked and skipped: Corners, RequiredVertices (a vertex),
//    Ridges, RequiredEdges (an edge), RequiredTriangles, RequiredTetrahedra, NormalAtVertices (vertex,
//    normal), TangentAtVertices (vertex, tangent), NormalAtTriangleVertices (triangle, 1 to 3,
//    normal): every index is an integer naming an existing item (checked at End when its block comes
//    later), else an InputError at its line. Normals and Tangents (Dimension reals) are skipped.
//    Each of Vertices, Edges, Triangles, Tetrahedra, Normals, Tangents may appear once.
//  - Quadrilaterals, Hexahedra, Prisms, Pyramids and high-order blocks are InputErrors naming the block;
//    any other keyword is an InputError naming it (its block cannot be skipped safely).
//  - End is required (a file without it is reported as truncated).
//  - Memory: counts are checked against the bytes that remain before anything is reserved; a vertex
//    costs 44 bytes while it is read, so the densest possible file (5e6 vertices "0 0 0") peaks at 9
//    times its size, the text included, and files evomesh writes at about 3.
//  Then the shared rules of format_support.h.
//
// Writing a .mesh: MeshVersionFormatted 2; Dimension 2 (x y ref) for a triangle mesh, 3 for a
// tetrahedral mesh; the tag names as "# evomesh-name DIM TAG NAME" comments, each at the dimension(s)
// where its tag is used (element, facet or both; a name no entity uses at the facet dimension; tag 0
// too); Vertices with point_tags as refs (0 when point_tags is empty; a point_tags whose size is not
// the point count is std::invalid_argument, like the other consistency checks of check_writable, which
// also refuses names with a line break or a quote); facets (Edges in 2D, Triangles in 3D) then elements
// (Triangles in 2D, Tetrahedra in 3D) with their tags as refs; End. Doubles with 17 significant digits
// (they read back bit for bit). Fields have no place in a .mesh and are not written. MMG, Medit and
// meshio skip the comments (meshio 7.0 reads the refs as its "medit:ref" point and cell data).
//
// MMG .sol (ASCII), an isotropic size map at the vertices:
//     MeshVersionFormatted 2 / Dimension 3 / SolAtVertices / N / 1 1 / N sizes / End
//  ("1 1": one solution per vertex, of type 1 = scalar). Reading: keywords case-insensitive, '#'
//  comments, free layout; versions 1 to 3, Dimension 2 or 3 (not returned: the caller matches the
//  sizes to its mesh). Every problem is an InputError naming the file and the line: an empty or
//  truncated file, no SolAtVertices or a second one, a count that disagrees with the values (fewer
//  before End, or numbers left after them), a size that is not a number, not finite or not positive,
//  more than one solution per vertex, solution type 2 (vector), 3 or 4 ("anisotropic metric not
//  supported") or any other type, other SolAt* blocks and unknown keywords, a missing End.
//  Writing: exactly that layout, one size per line with 17 significant digits; a dim other than 2 or 3
//  or a size that is not positive and finite is std::invalid_argument. write_medit_sol writes
//  atomically (a unique temporary beside PATH, created with O_EXCL, renamed over it), like write_medit.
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

/// The sizes of an MMG .sol file, one per vertex in file order; `source` names it in messages.
std::vector<double> read_medit_sol(std::string_view text, const std::string& source);
std::vector<double> read_medit_sol_file(const std::string& path);

/// The text of a .sol file for `values` (one size per point) on a mesh of dimension `dim` (2 or 3).
std::string medit_sol_text(int dim, const std::vector<double>& values);
void write_medit_sol(const std::string& path, int dim, const std::vector<double>& values);

}  // namespace evomesh
