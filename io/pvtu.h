// ParaView's parallel UnstructuredGrid (.pvtu): an index naming one .vtu piece per part of a mesh.
//
// Layout (what ParaView 5.x writes): DIR/NAME.pvtu names its pieces NAME/NAME_0.vtu, NAME/NAME_1.vtu,
// ... (Source paths relative to the index's folder). Every piece is a whole .vtu (io/vtu.h, in any of
// its encodings) with the same arrays; a vertex on the cut between two parts is in both pieces, with
// the same global id in the point array GlobalNodeId (kGlobalNodeIds: Int64, VTK's global ids) and the
// same coordinates.
//
// Reading (read_pvtu_file) merges the pieces into one MeshData:
//  - the index must be a VTKFile type="PUnstructuredGrid" with at least one <Piece Source="...">;
//    a piece that cannot be read is the reader's InputError for that file, with "(piece K of INDEX)";
//  - vertices are merged by GlobalNodeId when the pieces have it (all of them, or none: an
//    InputError otherwise); an id met twice must come with the same coordinates bit for bit (an
//    InputError naming both pieces). Without ids (pieces from another writer), vertices of different
//    pieces at exactly the same coordinates are one vertex; duplicates within one piece stay apart;
//  - elements are appended piece after piece (element numbers in messages count in that order), with
//    their tags and element fields; a facet with the same tag in several pieces (a tagged interface
//    on the cut) is kept once (a piece's own facets are kept as it has them);
//  - every piece must have the same dimension and the same point and element fields (name and
//    components); at a shared vertex the first piece's values are kept, and a field whose values
//    differ there is named in a warning with the count of such vertices;
//  - tag names are the union of the pieces' (one tag with two names is an InputError).
// The global ids are not kept as a field of the merged mesh.
//
// Writing (write_pvtu, for one piece; a distributed run writes one per rank, apps/distributed_run.h):
// the piece with GlobalNodeId 0..n-1, then the index (pvtu_text), each written atomically.
#pragma once

#include "io/mesh_data.h"
#include "io/vtu.h"

#include <string>
#include <vector>

namespace evomesh {

/// The folder of the pieces of the index `pvtu_path` ("DIR/NAME.pvtu" -> "DIR/NAME").
std::string pvtu_piece_folder(const std::string& pvtu_path);
/// The file name of piece k ("NAME_k.vtu") in that folder.
std::string pvtu_piece_file_name(const std::string& pvtu_path, int k);
/// Piece k as the index names it, relative to the index's folder ("NAME/NAME_k.vtu").
std::string pvtu_piece_source(const std::string& pvtu_path, int k);

/// `mesh` with the point field GlobalNodeId set to `ids` (one per point; replaced if present).
void set_global_node_ids(MeshData& mesh, const std::vector<std::int64_t>& ids);

/// The pieces of the .pvtu index at `path`, merged (above). Warnings are appended.
MeshData read_pvtu_file(const std::string& path, std::vector<std::string>& warnings);
/// The same for an index whose text is already read.
MeshData read_pvtu(std::string_view text, const std::string& path, std::vector<std::string>& warnings);

/// `mesh` as a .pvtu of one piece: NAME/NAME_0.vtu (the folder made when missing), then the index.
void write_pvtu(const std::string& path, const MeshData& mesh, const VtuWriteOptions& options);
/// The same into files named apart from the .pvtu `path` they make (a caller staging its outputs):
/// the index into `index_file`, the piece into folder `piece_folder` under its name, the index
/// naming it as `path` would.
void write_pvtu_staged(const std::string& index_file, const std::string& piece_folder, const std::string& path, const MeshData& mesh,
                       const VtuWriteOptions& options);

}  // namespace evomesh
