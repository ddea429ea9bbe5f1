// A user's boundary description, for `evomesh mesh FILE OUT`: the segments (2D) or surface triangles
// (3D) that enclose the domain to mesh, with the seeds that say which components are holes or regions.
// The triangulators (core2d/boundary_triangulation.h, core3d/surface_tetrahedralization.h) take it
// from here; this reader checks the file, not the geometry (open loops, crossings and
// self-intersections are theirs to find).
//
// Formats, chosen by extension (case-insensitive), then by content:
//  - .msh (Gmsh 2.2 / 4.1, ASCII and binary) and .mesh (Medit), through the mesh readers in their
//    boundary-only mode (ReadOptions::boundary_only, io_detail::assemble_boundary):
//      lines only                         -> dim 2, the lines are the segments; every node in z = 0
//                                            (InputError naming the first node that is not);
//      triangles, some node off z = 0      -> dim 3, the triangles are the surface (lines ignored);
//      triangles all in z = 0              -> InputError "FILE: already a triangle mesh (N triangles):
//                                            use `evomesh refine`";
//      any tetrahedron                     -> the same with "already a tetrahedral mesh (N tetrahedra)".
//    Physical tags become facet tags, $PhysicalNames of the facet dimension tag names.
//  - .poly whose node header says dimension 2: Triangle's planar straight line graph
//    (https://www.cs.cmu.edu/~quake/triangle.poly.html):
//        <#vertices> <dim = 2> [<#attributes> [<#boundary markers 0|1>]]
//        <id> <x> <y> [attributes] [marker]                    one line per vertex
//        <#segments> [<#boundary markers 0|1>]
//        <id> <a> <b> [marker]                                 one line per segment: tag = marker
//        <#holes>                                              required, as in Triangle
//        <id> <x> <y>                                          one hole seed per line
//        [<#regions>                                           optional
//         <id> <x> <y> <attribute> [<maximum area>]]           a region seed, tag = the attribute
//    With 0 vertices, the vertices are read from the .node file beside it (same base name): a node
//    header and vertex lines as above (their point_lines are then 0: they are lines of another file).
//  - .poly whose node header says dimension 3: TetGen's piecewise linear complex
//    (https://wias-berlin.de/software/tetgen/fformats.poly.html):
//        <#points> <dim = 3> [<#attributes> [<#boundary markers>]], then <id> <x> <y> <z> [...]
//        <#facets> [<#boundary markers 0|1>]
//        per facet: <#polygons> [<#holes> [<marker>]], then per polygon <#corners> <c1> ... <ck>
//        [<#holes>, then <id> <x> <y> <z>]                      optional in TetGen's files
//        [<#regions>, then <id> <x> <y> <z> <region number> [<attribute>]]   tag = the region number
//  - .smesh (TetGen): the same, with one polygon per facet on one line: <#corners> <c1> ... <ck>
//    [<marker>]; 0 points means the .node file beside it.
//  - .stl, ASCII (solid NAME / facet normal / outer loop / 3 vertex / endloop / endfacet / endsolid,
//    keywords case-insensitive, free layout) and binary (80-byte header, little-endian uint32 count,
//    50 bytes per triangle; the file must be exactly 84 + 50 count bytes). A file that starts with
//    "solid" is ASCII unless its size obeys the binary rule or it holds a NUL byte (binary writers
//    often start their header with "solid"). Corners with bit-identical coordinates (-0 == +0) are one
//    vertex, numbered in the order they first appear (point_file_ids 1, 2, ...). The k-th solid of
//    an ASCII file gives tag k (from 1), named by the solid's name when it has one; a binary file is
//    tag 1.
//
// Triangle's and TetGen's files are read as they read them: a record is a line once '#' comments are
// cut; blank lines are skipped; fields beyond those a record needs are ignored (vertex attributes and
// markers, segment and seed ids); missing optional fields are 0. Vertex ids are consecutive from the
// first vertex's id, which must be 0 or 1 (the base every index is relative to). A polygon's corners
// may run on over several lines. Facets and polygons are numbered from 1 in messages, in file order.
// TetGen polygons:
//  - 3 corners: a triangle; more: triangulated by ear clipping in the coordinate plane the polygon is
//    most parallel to (its Newell normal's largest component), every decision an exact orient2d on
//    the projected coordinates (which are the file's doubles, unrounded); corners on a straight line
//    (a subdivided edge) are kept as vertices. A polygon that is not planar (a corner farther than
//    1e-9 times its bounding box diagonal from its plane), not simple (a repeated corner, a
//    zero-length edge, two edges that touch or cross), or degenerate (all corners on a line) is an
//    InputError. The triangles keep the polygon's orientation and its facet's marker as tag.
//  - 1 or 2 corners (a point or a segment inside a facet): ignored with a warning.
//  - a facet with holes is refused (InputError: not supported).
//
// Refused, always as InputError naming the file and the line (binary STL: line 0, and the facet
// number in the text): an unknown extension, a file that is not a regular file or cannot be read, a
// truncated file (at any record or byte), a number that is not one, NaN or infinite coordinates or one
// outside the range of the exact predicates (1e-40 <= |x| <= 1e40, or 0), a count that is negative or
// larger than the bytes left in the file can hold (checked before anything is allocated), vertex ids
// that repeat or break the sequence, a segment, polygon or seed naming a missing vertex, a segment with
// equal ends, a degenerate STL or TetGen triangle (a corner repeated after merging, or three collinear
// corners), a regional attribute or region number that is not an integer of 32 bits, a file with no
// segments or triangles.
//
// Warnings ("FILE:LINE: text", appended to `warnings`): polygons of 1 or 2 corners, maximum areas and
// volumes of regions (ignored), records after the last list, nodes of a .msh/.mesh used by no
// boundary element (kept), and those of the mesh readers.
#pragma once

#include <string>
#include <vector>

#include "common/region_seeds.h"
#include "io/mesh_data.h"

namespace evomesh {

struct BoundaryInput {
  MeshData data;       // dim 2: facets are boundary segments (2 indices each); dim 3: facets are boundary triangles (3 each).
                       // NO elements. facet_tags (0 = untagged), facet_lines, point_lines, point_file_ids (the file's own ids), tag_names, source filled.
                       // points not used by any facet are KEPT (Triangle's .poly may hold isolated points meant to be mesh vertices).
  RegionSeeds seeds;   // holes (hole = true) and regional attributes (hole = false, tag = the attribute rounded to int; refuse a non-integer attribute) of .poly files; origin = "FILE:LINE"
};

/// By extension (case-insensitive) and content: .msh (Gmsh 2.2/4.1 ASCII and binary: line elements only -> dim 2; triangles
/// (no tetrahedra) -> dim 3 surface), .mesh (Medit: Edges only -> dim 2; Triangles and no Tetrahedra -> dim 3), .poly (Triangle's
/// 2D .poly when its node header says dimension 2, TetGen's .poly when 3), .smesh (TetGen), .stl (ASCII and binary).
/// Everything the file gets wrong is an InputError naming the file and the line (see above).
BoundaryInput read_boundary(const std::string& path, std::vector<std::string>& warnings);

}  // namespace evomesh
