// libFuzzer target: Medit .mesh text through read_medit, the mesh builders and a rewrite (see
// fuzz_mesh_input.h for the oracles).
#include "io/medit.h"
#include "tests/fuzz/fuzz_mesh_input.h"

namespace {

std::string write_medit(const evomesh::MeshData& mesh) { return evomesh::medit_text(mesh); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  evomesh_fuzz::run_input(data, size, &evomesh::read_medit, {&write_medit});
  return 0;
}
