// libFuzzer target: Gmsh .msh, ASCII and binary (2.2 and 4.1; the binary decoder is reached through
// "4.1 1 8" / "2.2 1 8" headers, see gmsh.dict) through read_gmsh, the mesh builders and a rewrite in
// both versions (see fuzz_mesh_input.h for the oracles).
#include "io/gmsh.h"
#include "tests/fuzz/fuzz_mesh_input.h"

namespace {

std::string write_v22(const evomesh::MeshData& mesh) { return evomesh::gmsh_text(mesh, evomesh::GmshVersion::V22); }
std::string write_v41(const evomesh::MeshData& mesh) { return evomesh::gmsh_text(mesh, evomesh::GmshVersion::V41); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  evomesh_fuzz::run_input(data, size, &evomesh::read_gmsh, {&write_v22, &write_v41});
  return 0;
}
