// libFuzzer target: VTK XML .vtu text through read_vtu, the mesh builders and a rewrite (see
// fuzz_mesh_input.h for the oracles).
#include "io/vtu.h"
#include "tests/fuzz/fuzz_mesh_input.h"

namespace {

std::string write_vtu(const evomesh::MeshData& mesh) { return evomesh::vtu_text(mesh); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  evomesh_fuzz::run_input(data, size, &evomesh::read_vtu, {&write_vtu});
  return 0;
}
