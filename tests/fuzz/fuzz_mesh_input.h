// The shared body of the file-format fuzz targets (fuzz_gmsh.cpp, fuzz_vtu.cpp, fuzz_medit.cpp).
//
// One input is run through everything a file meets in `evomesh convert`, with an oracle at each step:
//   1. the in-memory reader parses the bytes; an InputError is the expected refusal of bad input;
//   2. what it returns must be a consistent MeshData (io_detail::check_writable: sizes, indices in
//      range, finite numbers), or the reader broke its own postcondition;
//   3. the core of its dimension builds the mesh (TriMesh / TetMesh ::from_data); InputError again
//      is a refusal;
//   4. a mesh that was built must pass the full validity checker (from_data promises to refuse
//      anything that is not a valid mesh);
//   5. the mesh written back in the same format must read and build again with the same counts.
// Anything else (another exception, a failed oracle, a sanitizer report) aborts: that is a bug.
#pragma once

#include "core2d/check.h"
#include "common/error.h"
#include "io/format_support.h"
#include "io/mesh_data.h"
#include "core2d/tri_mesh.h"
#include "core3d/check.h"
#include "core3d/tet_mesh.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace evomesh_fuzz {

using Reader = evomesh::MeshData (*)(std::string_view, const std::string&, std::vector<std::string>&);
using Writer = std::string (*)(const evomesh::MeshData&);

[[noreturn]] inline void oracle_failed(const std::string& what) {
  std::fprintf(stderr, "fuzz oracle failed: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Builds the mesh of data.dim and returns its neutral data (throws InputError as from_data does);
/// aborts when a mesh that was built fails the validity checker.
inline evomesh::MeshData build_and_check(const evomesh::MeshData& data) {
  std::vector<std::string> warnings;
  if (data.dim == 2) {
    const evomesh::core2d::TriMesh mesh = evomesh::core2d::TriMesh::from_data(data, warnings);
    // from_data promises a valid mesh with exactly positive elements; the floor on flatness
    // (kMinNormalizedArea) is the commands' input rule (CheckOptions::input, apps/mesh_file.h), not
    // the builder's: `info` reads such a mesh and reports it invalid.
    const evomesh::core2d::CheckReport report = evomesh::core2d::check_mesh(mesh, evomesh::core2d::CheckOptions{-1.0});
    if (!report.ok()) oracle_failed("TriMesh::from_data accepted an invalid mesh: " + report.to_string());
    return mesh.to_data();
  }
  if (data.dim == 3) {
    const evomesh::core3d::TetMesh mesh = evomesh::core3d::TetMesh::from_data(data, warnings);
    const evomesh::core3d::CheckReport report = evomesh::core3d::check_mesh(mesh);
    if (!report.ok()) oracle_failed("TetMesh::from_data accepted an invalid mesh: " + report.to_string());
    return mesh.to_data();
  }
  oracle_failed("the reader returned dim " + std::to_string(data.dim));
}

inline void run_input(const std::uint8_t* bytes, std::size_t size, Reader read, const std::vector<Writer>& writers) {
  const std::string_view text(reinterpret_cast<const char*>(bytes), size);
  std::vector<std::string> warnings;
  evomesh::MeshData data;
  try {
    data = read(text, "fuzz-input", warnings);
  } catch (const evomesh::InputError&) {
    return;
  }
  try {
    evomesh::io_detail::check_writable(data, "reader output");
  } catch (const std::invalid_argument& e) {
    oracle_failed(std::string("the reader returned a MeshData that no writer accepts: ") + e.what());
  }
  evomesh::MeshData built;
  try {
    built = build_and_check(data);
  } catch (const evomesh::InputError&) {
    return;
  }
  for (Writer write : writers) {
    const std::string written = write(built);
    std::vector<std::string> again_warnings;
    evomesh::MeshData again;
    try {
      again = build_and_check(read(written, "fuzz-rewritten", again_warnings));
    } catch (const evomesh::InputError& e) {
      oracle_failed(std::string("a mesh written by evomesh does not read back: ") + e.what() + "\n--- written ---\n" + written);
    }
    if (again.dim != built.dim || again.n_points() != built.n_points() || again.n_elements() != built.n_elements() ||
        again.n_facets() != built.n_facets())
      oracle_failed("the rewritten mesh has other counts\n--- written ---\n" + written);
  }
}

}  // namespace evomesh_fuzz
