// libFuzzer target: a user's boundary through `evomesh mesh FILE` up to the refinement (issue 28).
// The first byte picks the file's kind (.poly, .smesh, .stl, .msh, .mesh), the rest is the file,
// written to a private file in /dev/shm (read_boundary takes a path: .poly and .smesh may name a
// .node beside them). Oracles:
//   1. read_boundary refuses with an InputError or returns facets only, of dim 2 or 3, every index
//      in range;
//   2. the triangulator of that dimension (core2d::triangulate_segments with the file's seeds,
//      core3d::tetrahedralize_surface with at most 200 Steiner points: the refusal at the bound is
//      what is tested, not the scale) refuses with an InputError or
//      returns cells that the mesh builder accepts and the command's input check (the full checker
//      with the flatness floor) passes: a boundary accepted is a mesh made, never an internal error.
#include "core2d/boundary_triangulation.h"
#include "core3d/surface_tetrahedralization.h"
#include "io/boundary_input.h"
#include "tests/fuzz/fuzz_mesh_input.h"

#include <fstream>
#include <unistd.h>

namespace {

const char* const kExtensions[] = {".poly", ".smesh", ".stl", ".msh", ".mesh"};

std::string input_path(std::size_t kind) {
  return "/dev/shm/evomesh-fuzz-boundary-" + std::to_string(::getpid()) + kExtensions[kind % 5];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = input_path(data[0]);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  std::vector<std::string> warnings;
  evomesh::BoundaryInput input;
  try {
    input = evomesh::read_boundary(path, warnings);
  } catch (const evomesh::InputError&) {
    ::unlink(path.c_str());
    return 0;
  }
  ::unlink(path.c_str());
  const evomesh::MeshData& b = input.data;
  if ((b.dim != 2 && b.dim != 3) || !b.elements.empty()) evomesh_fuzz::oracle_failed("read_boundary returned elements or dim " + std::to_string(b.dim));
  for (const std::int32_t v : b.facets)
    if (v < 0 || static_cast<std::size_t>(v) >= b.n_points()) evomesh_fuzz::oracle_failed("read_boundary returned a facet index out of range");
  evomesh::MeshData cells;
  try {
    if (b.dim == 2) {
      cells = evomesh::core2d::triangulate_segments(b, input.seeds, warnings);
    } else {
      evomesh::core3d::SurfaceTetrahedralizationOptions options;
      options.max_steiner_points = 200;  // refusal, not scale: a bound of 2487 took 28 s under ASan
      cells = evomesh::core3d::tetrahedralize_surface(b, input.seeds, warnings, options);
    }
  } catch (const evomesh::InputError&) {
    return 0;
  }
  // The mesh builder must accept the cells, and the command's input check (the flatness floor
  // included) must pass: `mesh FILE` hands them to the refine pipeline through it.
  try {
    std::vector<std::string> more;
    if (cells.dim == 2) {
      const auto mesh = evomesh::core2d::TriMesh::from_data(cells, more);
      const auto report = evomesh::core2d::check_mesh(mesh, evomesh::core2d::CheckOptions::input());
      if (!report.ok()) evomesh_fuzz::oracle_failed("a triangulated boundary fails the input check: " + report.to_string());
    } else {
      const auto mesh = evomesh::core3d::TetMesh::from_data(cells, more);
      const auto report = evomesh::core3d::check_mesh(mesh, evomesh::core3d::CheckOptions::input());
      if (!report.ok()) evomesh_fuzz::oracle_failed("a tetrahedralized surface fails the input check: " + report.to_string());
    }
  } catch (const evomesh::InputError& e) {
    evomesh_fuzz::oracle_failed(std::string("the mesh builder refused a triangulated boundary: ") + e.what());
  }
  return 0;
}
