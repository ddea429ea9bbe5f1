// libFuzzer target: the same bytes through both Medit readers.
//  - as a .mesh: read_medit, the mesh builders and a rewrite (see fuzz_mesh_input.h for the oracles);
//  - as an MMG .sol: read_medit_sol either refuses with an InputError or returns sizes that are all
//    positive and finite, and those sizes written back (medit_sol_text) read back bit for bit.
#include <cmath>
#include <cstring>

#include "io/medit.h"
#include "tests/fuzz/fuzz_mesh_input.h"

namespace {

std::string write_medit(const evomesh::MeshData& mesh) { return evomesh::medit_text(mesh); }

void run_sol(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<double> values;
  try {
    values = evomesh::read_medit_sol(text, "fuzz-input.sol");
  } catch (const evomesh::InputError&) {
    return;
  }
  for (double v : values)
    if (!std::isfinite(v) || !(v > 0)) evomesh_fuzz::oracle_failed("read_medit_sol returned a size that is not positive and finite");
  const std::string written = evomesh::medit_sol_text(3, values);
  std::vector<double> again;
  try {
    again = evomesh::read_medit_sol(written, "fuzz-rewritten.sol");
  } catch (const evomesh::InputError& e) {
    evomesh_fuzz::oracle_failed(std::string("a .sol written by evomesh does not read back: ") + e.what());
  }
  if (again.size() != values.size() ||
      (!values.empty() && std::memcmp(again.data(), values.data(), values.size() * sizeof(double)) != 0))
    evomesh_fuzz::oracle_failed("the rewritten .sol has other sizes\n--- written ---\n" + written);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  evomesh_fuzz::run_input(data, size, &evomesh::read_medit, {&write_medit});
  run_sol(data, size);
  return 0;
}
