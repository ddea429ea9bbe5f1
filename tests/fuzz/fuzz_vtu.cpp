// libFuzzer target: VTK XML .vtu text through read_vtu, the mesh builders and a rewrite in every
// encoding (ASCII, inline base64 with and without zlib, appended raw with and without zlib; see
// fuzz_mesh_input.h for the oracles). The seeds should include files in each encoding so that the
// base64, appended and zlib decoders of io/binary_codec.h are reached (vtu.dict has their tokens).
#include "io/vtu.h"
#include "tests/fuzz/fuzz_mesh_input.h"

namespace {

using evomesh::VtuEncoding;

std::string write_ascii(const evomesh::MeshData& mesh) { return evomesh::vtu_text(mesh); }
std::string write_base64(const evomesh::MeshData& mesh) { return evomesh::vtu_text(mesh, {VtuEncoding::Base64, false}); }
std::string write_base64_zlib(const evomesh::MeshData& mesh) { return evomesh::vtu_text(mesh, {VtuEncoding::Base64, true}); }
std::string write_appended(const evomesh::MeshData& mesh) { return evomesh::vtu_text(mesh, {VtuEncoding::Appended, false}); }
std::string write_appended_zlib(const evomesh::MeshData& mesh) {
  return evomesh::vtu_text(mesh, {VtuEncoding::Appended, true});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  evomesh_fuzz::run_input(data, size, &evomesh::read_vtu,
                          {&write_ascii, &write_base64, &write_base64_zlib, &write_appended, &write_appended_zlib});
  return 0;
}
