// Helpers shared by the tests/io tests: small meshes, temporary files, error checks.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/error.h"
#include "io/mesh_data.h"

#ifndef EVOMESH_TEST_DATA
#define EVOMESH_TEST_DATA "tests/data"
#endif

namespace evomesh_test {

using evomesh::MeshData;

inline std::string data_path(const std::string& name) { return std::string(EVOMESH_TEST_DATA) + "/io/" + name; }

/// A fresh directory under the system temporary directory, removed at the end of the test.
class TempDir {
public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("evomesh_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = file(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// A 2D mesh: a square with a center node, 4 triangles, 4 boundary edges; awkward doubles; tags,
/// names, a scalar and a 3-vector point field, a cell field.
inline MeshData square_2d() {
  MeshData m;
  m.dim = 2;
  const double a = 0.1 + 0.2, b = 1.0 / 3.0, c = std::acos(-1.0) / 7.0;
  m.points = {{0, 0, 0}, {1.0 + a, -0.0, 0}, {1.0 + a, 1.0 + b, 0}, {-1e-30, 1.0 + b, 0}, {c, 2.5e-7, 0}};
  m.elements = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  m.element_tags = {7, 7, 8, 8};
  m.facets = {0, 1, 1, 2, 2, 3, 3, 0};
  m.facet_tags = {1, 2, 1, 3};
  m.tag_names = {{1, "wall"}, {2, "inlet"}, {3, "outlet"}, {7, "left half"}, {8, "right_half"}};
  evomesh::PointField s;
  s.name = "temperature";
  s.components = 1;
  s.values = {1.5, -2.25, 1e-300, 123456789.123456789, b};
  evomesh::PointField v;
  v.name = "velocity";
  v.components = 3;
  v.values = {1, 2, 0, a, b, 0, c, -c, 0, 0, 0, 0, 1e20, -1e-20, 0};
  m.point_fields = {s, v};
  evomesh::CellField q;
  q.name = "quality";
  q.components = 1;
  q.values = {0.5, b, a, 1.0};
  m.cell_fields = {q};
  return m;
}

/// A 3D mesh: two tetrahedra sharing a face, 6 boundary triangles with tags.
inline MeshData two_tets_3d() {
  MeshData m;
  m.dim = 3;
  const double a = 0.1 + 0.2, b = 1.0 / 3.0;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1 + a, 0}, {0, 0, 1 + b}, {1 - a, 1 + b, 1e-17}};
  m.elements = {0, 1, 2, 3, 1, 2, 4, 3};
  m.element_tags = {5, 6};
  m.facets = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 4, 2, 1, 3, 4, 2, 4, 3};
  m.facet_tags = {1, 1, 2, 3, 3, 0};
  m.tag_names = {{1, "bottom"}, {2, "side"}, {5, "steel"}, {6, "copper"}};
  evomesh::PointField s;
  s.name = "distance";
  s.components = 1;
  s.values = {0, 1, a, b, -a * b};
  m.point_fields = {s};
  return m;
}

inline void require_same_geometry(const MeshData& a, const MeshData& b) {
  REQUIRE(a.dim == b.dim);
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      INFO("point " << i << " coordinate " << k << ": " << a.points[i][k] << " vs " << b.points[i][k]);
      REQUIRE(same_bits(a.points[i][k], b.points[i][k]));
    }
  REQUIRE(a.elements == b.elements);
  REQUIRE(a.element_tags == b.element_tags);
  REQUIRE(a.facets == b.facets);
  REQUIRE(a.facet_tags == b.facet_tags);
}

inline void require_same_point_fields(const MeshData& a, const MeshData& b) {
  REQUIRE(a.point_fields.size() == b.point_fields.size());
  for (std::size_t f = 0; f < a.point_fields.size(); ++f) {
    REQUIRE(a.point_fields[f].name == b.point_fields[f].name);
    REQUIRE(a.point_fields[f].components == b.point_fields[f].components);
    REQUIRE(a.point_fields[f].values.size() == b.point_fields[f].values.size());
    for (std::size_t i = 0; i < a.point_fields[f].values.size(); ++i)
      REQUIRE(same_bits(a.point_fields[f].values[i], b.point_fields[f].values[i]));
  }
}

inline void require_same_cell_fields(const MeshData& a, const MeshData& b) {
  REQUIRE(a.cell_fields.size() == b.cell_fields.size());
  for (std::size_t f = 0; f < a.cell_fields.size(); ++f) {
    REQUIRE(a.cell_fields[f].name == b.cell_fields[f].name);
    REQUIRE(a.cell_fields[f].components == b.cell_fields[f].components);
    REQUIRE(a.cell_fields[f].values.size() == b.cell_fields[f].values.size());
    for (std::size_t i = 0; i < a.cell_fields[f].values.size(); ++i)
      REQUIRE(same_bits(a.cell_fields[f].values[i], b.cell_fields[f].values[i]));
  }
}

/// Runs `f`, which must throw an InputError whose message contains "FILE:LINE:" and `word`.
inline void require_input_error(const std::function<void()>& f, const std::string& file, long line,
                                const std::string& word) {
  try {
    f();
  } catch (const evomesh::InputError& e) {
    const std::string what = e.what();
    INFO("message: " << what);
    const std::string where = line > 0 ? file + ":" + std::to_string(line) + ":" : file + ":";
    CHECK(what.find(where) == 0);
    CHECK(what.find(word) != std::string::npos);
    if (line > 0) CHECK(e.line() == line);
    return;
  }
  FAIL("no InputError thrown (expected '" << word << "' at line " << line << ")");
}

inline bool has_warning(const std::vector<std::string>& warnings, const std::string& needle) {
  for (const std::string& w : warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace evomesh_test
