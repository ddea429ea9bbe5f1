// VTK XML UnstructuredGrid files (.vtu) with ASCII data arrays: read and write; ParaView .pvd
// collections: write.
//
// Reading: a small XML parser (elements, attributes with the five predefined entities and numeric
// character references, comments, processing instructions; no DTD, no CDATA) builds a tree whose data
// arrays stay in the file text and are tokenized by TextReader, so every error names a line.
//  - The root must be <VTKFile type="UnstructuredGrid"> with exactly one <Piece>.
//  - Every DataArray must have format="ascii" (the default when absent); "binary" (inline base64) and
//    "appended" data (and any <AppendedData> element) are InputErrors saying so.
//  - <Points>: one 3-component array. <Cells>: connectivity, offsets, types; cell types VTK_VERTEX (1)
//    and VTK_POLY_VERTEX (2) are ignored like Gmsh points, VTK_LINE (3), VTK_TRIANGLE (5) and VTK_TETRA
//    (10) are read; any other type is an InputError naming it.
//  - <CellData>: the Int array "tag" (or, failing that, "gmsh:physical" as meshio writes it) gives
//    element and facet tags (0 without it); every other cell array becomes a CellField holding the values
//    of the element cells (those of the facet cells are dropped).
//  - <PointData>: every array becomes a PointField with its NumberOfComponents.
//  - <FieldData> and unknown elements are skipped. Numbers must be finite.
//  Then the shared rules of format_support.h: the cells of the highest dimension are the elements, those
//  one dimension lower the facets.
//
// Writing: elements first, then facets, as cells of one grid; points as Float64 with 17 significant
// digits; connectivity and offsets Int64, types UInt8; cell data "tag" (Int32) for every cell (element
// tags, then facet tags); every CellField as Float64 cell data with 0 on the facet cells; every PointField
// as Float64 point data, 2-component fields padded to 3 components (what ParaView wants for vectors; they
// read back with 3). Tag names have no place in a .vtu and are not written. A CellField may not be
// called "tag".
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/mesh_data.h"

namespace evomesh {

/// Parses the text of a .vtu file; `source` names it in messages.
MeshData read_vtu(std::string_view text, const std::string& source, std::vector<std::string>& warnings);
MeshData read_vtu_file(const std::string& path, std::vector<std::string>& warnings);

/// The text of a .vtu file for `mesh` (std::invalid_argument if the MeshData is inconsistent).
std::string vtu_text(const MeshData& mesh, const std::string& path_for_messages = "<vtu>");
void write_vtu(const std::string& path, const MeshData& mesh);

/// Writes a ParaView collection: one DataSet per (time, file), files as given (relative to the .pvd).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file);

}  // namespace evomesh
