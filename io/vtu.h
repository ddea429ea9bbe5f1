// VTK XML UnstructuredGrid files (.vtu): read and write, with data arrays in ASCII, inline base64 or
// appended binary, compressed with zlib or not; ParaView .pvd collections: write; .pvtu: io/pvtu.h.
//
// Reading: a small XML parser (elements, attributes with the five predefined entities and numeric
// character references, comments, processing instructions; no DTD, no CDATA) builds a tree whose data
// arrays stay in the file text. ASCII arrays are tokenized by TextReader, so every error names a line.
//  - Only the elements the reader interprets are kept (VTKFile, UnstructuredGrid, Piece, FieldData,
//    Points, Cells, CellData, PointData, DataArray where they belong) with the attributes it reads;
//    the others are checked to be well-formed and dropped, so the tree stays within a few times the
//    file size whatever it holds (60 MB of "<a/>" took 1.9 GB, now the file's size). An attribute
//    named twice in one element is an InputError; so are a second UnstructuredGrid, Piece, Points,
//    Cells, CellData, PointData or FieldData where one is allowed.
//  - The root must be <VTKFile type="UnstructuredGrid"> with exactly one <Piece>.
//  - DataArray format="ascii" (the default when absent), "binary" (inline base64) or "appended"
//    (offset="N" into the one <AppendedData encoding="raw"> or encoding="base64" element; N counts
//    bytes, or base64 characters, from the character after its leading '_'; raw bytes run to the last
//    "</AppendedData>" of the file). Types Float32, Float64, Int8..Int64, UInt8..UInt64 (Char, UChar).
//  - Binary data as VTK lays it out (io/binary_codec.h): header integers of the root's header_type
//    ("UInt32", the default, or "UInt64"); uncompressed [byte count][bytes], or with the root's
//    compressor="vtkZLibDataCompressor" [blocks, block size, last block size, compressed sizes][zlib
//    blocks]. Base64 may encode the header and the data together (meshio) or apart (VTK). That is what
//    meshio writes (binary + zlib by default; binary=False gives ASCII) and what ParaView writes
//    (appended raw + zlib by default). byte_order="BigEndian" binary data, other compressors (LZ4,
//    LZMA) and other header types are InputErrors saying so.
//  - Every binary array is decoded before the XML counts are trusted. Truncated or surplus data, a
//    size that is not a whole number of values, a header that claims more bytes or blocks than are
//    present, a block that would inflate more than 1032 times its compressed size (zlib's limit) or an
//    array over 16 GiB, a corrupt zlib stream or one that inflates to another size than its header
//    says, an offset past the end, appended arrays that overlap, a character outside the base64
//    alphabet: each is an InputError naming the file, the line of the DataArray and its Name. Before
//    any array is decoded, the decoded sizes all headers declare are added up: more than 32 times
//    the file's size (64 MiB at least; kMaxDecodedRatio in binary_codec.h) is an InputError. Room for
//    an array's values is allocated only once its data is known to hold them (an ASCII array at most
//    one value per two bytes of its text), never from a count in the XML alone. Peak memory is then
//    at most about 5 times the file size plus 3 times the decoded data.
//  - <Points>: one 3-component array. <Cells>: connectivity, offsets, types; cell types VTK_VERTEX (1)
//    and VTK_POLY_VERTEX (2) are ignored like Gmsh points, VTK_LINE (3), VTK_TRIANGLE (5) and VTK_TETRA
//    (10) are read; any other type is an InputError naming it.
//  - <CellData>: the Int array "tag" (or, failing that, "gmsh:physical" as meshio writes it) gives
//    element and facet tags (0 without it); every other cell array becomes a CellField holding the values
//    of the element cells (those of the facet cells are dropped).
//  - <PointData>: every array becomes a PointField with its NumberOfComponents.
//  - <FieldData> (in <UnstructuredGrid> or <Piece>): an integer array of (tag, dimension) pairs, one
//    component or two, dimensions 0 to 3, names the tag(s) after the array's Name (the layout of meshio's
//    field_data for Gmsh names); names of the element and facet dimensions are kept as for Gmsh. Any
//    other field data (ParaView's TimeValue, String arrays) is skipped, as are unknown elements.
//    Numbers must be finite.
//  Then the shared rules of format_support.h: the cells of the highest dimension are the elements, those
//  one dimension lower the facets.
//
// Writing: elements first, then facets, as cells of one grid; points as Float64; in the binary
// encodings connectivity Int32 (point indices are 32-bit) and offsets Int32 (Int64 when the last
// offset exceeds INT32_MAX), in ASCII both Int64 (the ASCII bytes are those of earlier versions);
// types UInt8; cell data "tag" (Int32) for every cell (element tags, then facet tags);
// every CellField as Float64 cell data with 0 on the facet cells (they read back as the same
// CellField, bit for bit); every PointField as Float64 point data, 2-component fields padded to 3
// components (what ParaView wants for vectors; they read back with 3). Tag names go to <FieldData> in
// <UnstructuredGrid>: per distinct name an Int32 array (NumberOfTuples = 2 x tags) of (tag, dimension)
// pairs, the dimension being the mesh's for an element tag (or a tag on nothing), one less for a facet
// tag, both for a tag on both. A CellField may not be called "tag". Encodings (VtuWriteOptions):
//  - Ascii (the default, and what the overloads without options write): version="0.1", numbers with 17
//    significant digits (they read back exactly); `compress` is ignored.
//  - Base64: format="binary", header_type="UInt64", version="1.0"; the header and the data are encoded
//    apart, as VTK does.
//  - Appended: format="appended" arrays, then <AppendedData encoding="raw"> after the grid, the data of
//    the last array first (meshio 7.0 mis-reads some files in document order).
//  `compress` adds compressor="vtkZLibDataCompressor" to the binary encodings (32 KiB blocks, zlib
//  level 1; a block that deflate does not halve, typically Float64 coordinates at ~63%, is written as a
//  stored zlib stream, which every zlib reader inflates as a copy: on a 1.16e6-triangle mesh the file
//  is 19% of the ASCII one instead of 14%, and its coordinates inflate in 4 ms instead of 37). Coordinates and fields are
//  bit-exact through them. meshio 7.0 reads all five (its field_data then holds the names); the binary
//  layouts are VTK's own.
//  Reading them back, the arrays evomesh keeps are inflated straight into their final storage (Float64
//  points, Int32 connectivity and tags) and checked in typed loops; when the elements are the first
//  cells (as written here) their nodes and tags are the start of those arrays, moved, not copied.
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

enum class VtuEncoding {
  Ascii,     ///< format="ascii" data arrays (17 significant digits)
  Base64,    ///< format="binary": inline base64
  Appended,  ///< format="appended": one <AppendedData encoding="raw"> section after the grid
};

struct VtuWriteOptions {
  VtuEncoding encoding = VtuEncoding::Ascii;
  bool compress = false;  ///< vtkZLibDataCompressor; binary encodings only (ignored for Ascii)
};

/// The text of a .vtu file for `mesh` (std::invalid_argument if the MeshData is inconsistent); ASCII.
std::string vtu_text(const MeshData& mesh, const std::string& path_for_messages = "<vtu>");
std::string vtu_text(const MeshData& mesh, const VtuWriteOptions& options, const std::string& path_for_messages = "<vtu>");
void write_vtu(const std::string& path, const MeshData& mesh);
void write_vtu(const std::string& path, const MeshData& mesh, const VtuWriteOptions& options);

/// The name of the point field that holds a piece's global vertex ids: written as VTK's global ids
/// (Int64, <PointData GlobalIds="GlobalNodeId">) when its values are whole numbers, read back as a
/// point field; io/pvtu.h merges the pieces of a .pvtu by it.
inline constexpr const char* kGlobalNodeIds = "GlobalNodeId";

/// The text of a .pvtu index (VTKFile type="PUnstructuredGrid") for pieces written by write_vtu from
/// meshes with the arrays of `layout` (its point and cell fields; the points and cells themselves are
/// not read), one <Piece Source="..."> per entry of `sources` (paths relative to the index).
std::string pvtu_text(const MeshData& layout, const std::vector<std::string>& sources);

namespace io_detail {
/// The Source of every <Piece> of a .pvtu index, with its line; InputError (naming `source` and the
/// line) for anything but a well-formed VTKFile type="PUnstructuredGrid" with at least one piece.
std::vector<std::pair<std::string, std::int64_t>> pvtu_sources(std::string_view text, const std::string& source);
}  // namespace io_detail

/// Writes a ParaView collection: one DataSet per (time, file), files as given (relative to the .pvd).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file);

}  // namespace evomesh
