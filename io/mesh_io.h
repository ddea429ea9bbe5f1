// Mesh file input/output: one entry point that picks the format.
//
//  - format_from_path: by extension, case-insensitive: ".msh" (Gmsh; Msh41, the default version to
//    write), ".vtu" (VTK XML UnstructuredGrid), ".pvtu" (its parallel index of pieces, io/pvtu.h),
//    ".mesh" (Medit); anything else is an InputError.
//  - read_mesh: only regular files (a directory, FIFO, socket or device is an InputError "is not a
//    regular file", refused before it is opened for reading); by extension AND content: a .msh must
//    start with $MeshFormat, a .vtu with an XML
//    <VTKFile type="UnstructuredGrid">, a .mesh with MeshVersionFormatted; a mismatch is an InputError
//    (it says which format the content looks like). The readers and what they accept are described in
//    gmsh.h, vtu.h and medit.h; the rules they share (dimension, planar check, unused nodes,
//    warnings) in format_support.h.
//  - write_mesh: by extension; .msh is written as MSH 4.1 unless WriteOptions::msh22; the encoding
//    by WriteOptions::encoding. Writers build the
//    file in memory and write it atomically (a unique temporary beside PATH, created with O_EXCL, renamed over it); on failure nothing is left
//    behind and an InputError names the path. The same MeshData always gives the same bytes.
//
// Warnings (unused nodes dropped, untagged boundary elements, point elements ignored...) are appended
// to `warnings` as "FILE:LINE: text"; the caller decides where they go.
#pragma once

#include <string>
#include <vector>

#include "io/mesh_data.h"
#include "io/vtu.h"

namespace evomesh {

enum class MeshFormat { Msh22, Msh41, Vtu, Medit, Pvtu };

struct ReadOptions {
  /// false (default): the file is a mesh (triangles or tetrahedra). true: the file is a boundary to be
  /// meshed (io/boundary_input.h): its lines or surface triangles are returned as facets, with no
  /// elements, every node kept (io_detail::assemble_boundary says what is refused); .msh and .mesh
  /// only (a .vtu is an InputError).
  bool boundary_only = false;
};

/// How a file is encoded: Auto is ASCII for .msh and .mesh, and for .vtu ASCII below kBinaryVtuCells
/// cells, appended raw zlib-compressed binary from there on (a tenth of the size: io/vtu.h).
enum class Encoding { Auto, Ascii, Binary };
constexpr std::size_t kBinaryVtuCells = 100000;

struct WriteOptions {
  bool msh22 = false;                 // write .msh as 2.2 instead of 4.1
  Encoding encoding = Encoding::Auto;  // Binary: .msh binary, .vtu appended raw + zlib; .mesh has
                                       // no binary form here (MMG's .meshb): a RequestError
};

/// By extension (.msh -> Msh41, .vtu, .pvtu, .mesh); InputError(path, 0, ...) on an unknown extension.
MeshFormat format_from_path(const std::string& path);

MeshData read_mesh(const std::string& path, std::vector<std::string>& warnings, const ReadOptions& = {});
void write_mesh(const std::string& path, const MeshData& mesh, const WriteOptions& = {});

/// The .vtu encoding WriteOptions give a mesh of `cells` cells (Auto: ASCII below kBinaryVtuCells).
VtuWriteOptions vtu_write_options(const WriteOptions& options, std::size_t cells);

}  // namespace evomesh
