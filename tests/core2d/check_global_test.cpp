// The validity checker's global items (core2d/check.h, items 4 and 6-8): meshes whose every
// triangle is fine but which overlap themselves, nest one part in another, touch their own
// boundary, meet themselves along a slit, or hold a triangle too flat for double precision; and
// the valid meshes (built-in domains, the test data with regions and interfaces) that must pass.
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/planar_domain.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// Appends the triangles of an nx x ny grid of square cells of side h with its lower left corner at
// (x0, y0), each cell split by its rising diagonal, counter-clockwise.
void add_grid(MeshData& d, double x0, double y0, double h, int nx, int ny, const std::vector<std::array<int, 2>>& skip = {}) {
  const int base = static_cast<int>(d.points.size());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) d.points.push_back({x0 + h * i, y0 + h * j, 0.0});
  auto id = [&](int i, int j) { return base + j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      bool skipped = false;
      for (const auto& s : skip) skipped = skipped || (s[0] == i && s[1] == j);
      if (skipped) continue;
      for (int v : {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)}) d.elements.push_back(v);
      d.element_tags.push_back(1);
      d.element_tags.push_back(1);
    }
}

// Appends a disk: a fan of n triangles around its centre.
void add_disk(MeshData& d, double cx, double cy, double r, int n) {
  const int centre = static_cast<int>(d.points.size());
  d.points.push_back({cx, cy, 0.0});
  const double pi = std::acos(-1.0);
  for (int k = 0; k < n; ++k) d.points.push_back({cx + r * std::cos(2 * pi * k / n), cy + r * std::sin(2 * pi * k / n), 0.0});
  for (int k = 0; k < n; ++k) {
    for (int v : {centre, centre + 1 + k, centre + 1 + (k + 1) % n}) d.elements.push_back(v);
    d.element_tags.push_back(2);
  }
}

// Removes the nodes no triangle uses (the grid's nodes inside skipped cells).
void drop_unused(MeshData& d) {
  std::vector<int> used(d.points.size(), 0), old2new(d.points.size(), -1);
  for (int v : d.elements) used[static_cast<std::size_t>(v)] = 1;
  std::vector<std::array<double, 3>> kept;
  for (std::size_t v = 0; v < d.points.size(); ++v)
    if (used[v]) {
      old2new[v] = static_cast<int>(kept.size());
      kept.push_back(d.points[v]);
    }
  for (int& v : d.elements) v = old2new[static_cast<std::size_t>(v)];
  d.points = kept;
}

MeshData empty_2d() {
  MeshData d;
  d.dim = 2;
  return d;
}

TriMesh build(const MeshData& d) {
  std::vector<std::string> warnings;
  return TriMesh::from_data(d, warnings);
}

bool reports(const CheckReport& report, const std::string& text) {
  for (const std::string& p : report.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("two components that overlap are refused: their boundaries cross", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = empty_2d();
  add_grid(d, 0.0, 0.0, 1.0, 2, 2);
  add_grid(d, 1.5, 1.5, 1.0, 2, 2);
  const CheckReport report = check_mesh(build(d));
  INFO(report.to_string());
  CHECK_FALSE(report.ok());
  CHECK(reports(report, "boundary edges"));
  CHECK(reports(report, " cross: the mesh overlaps itself"));
}

TEST_CASE("a strip wound over itself is refused although every triangle is positive", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  // An annular strip turning 1.5 times about the origin, its radius growing by 0.4 a turn while it
  // is 1 wide: the second turn covers the first.
  MeshData d = empty_2d();
  const int n = 60;
  const double pi = std::acos(-1.0);
  for (int k = 0; k <= n; ++k) {
    const double angle = 3.0 * pi * k / n, r = 1.0 + 0.4 * angle / (2.0 * pi);
    d.points.push_back({r * std::cos(angle), r * std::sin(angle), 0.0});
    d.points.push_back({(r + 1.0) * std::cos(angle), (r + 1.0) * std::sin(angle), 0.0});
  }
  for (int k = 0; k < n; ++k) {
    const int in0 = 2 * k, out0 = 2 * k + 1, in1 = 2 * k + 2, out1 = 2 * k + 3;
    for (int v : {in0, out0, out1, in0, out1, in1}) d.elements.push_back(v);
    d.element_tags.push_back(0);
    d.element_tags.push_back(0);
  }
  const TriMesh mesh = build(d);
  for (FaceHandle f : mesh.faces()) CHECK(mesh.element_measure(f.idx()) > 0.0);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  CHECK(reports(report, " cross: the mesh overlaps itself"));
}

TEST_CASE("a disk component inside a square component is refused, inside a hole it is valid", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("nested: covered twice") {
    MeshData d = empty_2d();
    add_grid(d, 0.0, 0.0, 1.0, 4, 4);
    add_disk(d, 2.3, 2.3, 0.5, 8);
    const CheckReport report = check_mesh(build(d));
    INFO(report.to_string());
    REQUIRE(report.problems.size() == 1);
    CHECK(reports(report, "(8 edges) lies inside the boundary loop through"));
    CHECK(reports(report, "covered 2 times, not once"));
  }
  SECTION("in a hole of the square: each part covered once") {
    MeshData d = empty_2d();
    add_grid(d, 0.0, 0.0, 1.0, 6, 6, {{2, 2}, {2, 3}, {3, 2}, {3, 3}});
    drop_unused(d);
    add_disk(d, 3.0, 3.0, 0.5, 8);
    const CheckReport report = check_mesh(build(d));
    CHECK(report.ok());
    INFO(report.to_string());
  }
  SECTION("a frame and, in its hole, a block of cells on the same grid: valid") {
    MeshData d = empty_2d();
    std::vector<std::array<int, 2>> ring;
    for (int k = 1; k <= 6; ++k)
      for (const std::array<int, 2>& c : {std::array<int, 2>{k, 1}, {k, 6}, {1, k}, {6, k}}) ring.push_back(c);
    add_grid(d, 0.0, 0.0, 1.0, 8, 8, ring);
    drop_unused(d);
    const TriMesh mesh = build(d);
    const CheckReport report = check_mesh(mesh);
    INFO(report.to_string());
    CHECK(report.ok());
  }
}

TEST_CASE("a boundary vertex lying on another boundary edge is refused as touching", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = empty_2d();
  add_grid(d, 0.0, 0.0, 1.0, 2, 2);
  const int a = static_cast<int>(d.points.size());
  d.points.push_back({2.0, 0.5, 0.0});  // on the edge (2, 0)-(2, 1) of the square
  d.points.push_back({3.0, 0.0, 0.0});
  d.points.push_back({3.0, 1.0, 0.0});
  for (int v : {a, a + 1, a + 2}) d.elements.push_back(v);
  d.element_tags.push_back(0);
  const CheckReport report = check_mesh(build(d));
  INFO(report.to_string());
  CHECK(reports(report, " touch (a vertex of one lies on the other)"));
}

TEST_CASE("a slit (duplicated nodes along a crack) is refused as such, pointing to interfaces", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  // A 4 x 2 grid of unit cells cut along y = 1 from x = 0 to its tip at x = 2: the cells above the
  // crack use their own copies of (0, 1) and (1, 1), built 0.25 higher (the file readers refuse
  // duplicated nodes) and then moved onto the originals.
  MeshData d = empty_2d();
  add_grid(d, 0.0, 0.0, 1.0, 4, 2);
  auto id = [](int i, int j) { return j * 5 + i; };
  const int copy0 = static_cast<int>(d.points.size());
  d.points.push_back({0.0, 1.25, 0.0});
  d.points.push_back({1.0, 1.25, 0.0});
  for (std::size_t k = 0; k < d.elements.size(); k += 3) {
    const bool above = d.points[static_cast<std::size_t>(d.elements[k])][1] + d.points[static_cast<std::size_t>(d.elements[k + 1])][1] +
                           d.points[static_cast<std::size_t>(d.elements[k + 2])][1] > 3.0 + 1e-9;
    const bool left = d.points[static_cast<std::size_t>(d.elements[k])][0] + d.points[static_cast<std::size_t>(d.elements[k + 1])][0] +
                          d.points[static_cast<std::size_t>(d.elements[k + 2])][0] < 6.0;
    if (!above || !left) continue;
    for (std::size_t i = k; i < k + 3; ++i) {
      if (d.elements[i] == id(0, 1)) d.elements[i] = copy0;
      if (d.elements[i] == id(1, 1)) d.elements[i] = copy0 + 1;
    }
  }
  TriMesh mesh = build(d);
  REQUIRE(check_mesh(mesh).ok());  // with the crack open it is a valid mesh
  mesh.set_point(VertexHandle(copy0), Vec3(0.0, 1.0, 0.0));
  mesh.set_point(VertexHandle(copy0 + 1), Vec3(1.0, 1.0, 0.0));
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.problems.size() == 2);
  CHECK(reports(report, "and both lie on the boundary: a slit (a zero-width crack"));
  CHECK(reports(report, "mesh the crack path as an interface instead"));
}

TEST_CASE("a triangle flat to 1e-12 is refused by check_mesh (the floor), not by check_local", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  for (double h : {1e-12, 1e-11}) {
    MeshData d = empty_2d();
    d.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, h, 0}};
    d.elements = {0, 1, 4, 0, 4, 3, 4, 1, 2, 4, 2, 3};
    d.element_tags = {0, 0, 0, 0};
    const TriMesh mesh = build(d);
    CHECK(check_mesh(mesh, CheckOptions{-1.0}).ok());  // relaxed: every other item holds
    const CheckReport report = check_mesh(mesh);
    INFO(report.to_string());
    REQUIRE(report.problems.size() == 1);
    CHECK(reports(report, ": is degenerate: 2A / l_max^2 = " + std::string(h == 1e-12 ? "1e-12" : "1e-11") + ", below the floor 1e-10"));
    std::vector<FaceHandle> all;
    for (FaceHandle f : mesh.faces()) all.push_back(f);
    CHECK(check_local(mesh, all).ok());
  }
  // Positive exactly (by 2^-54), 0 in double precision from its first corner: 3 * (1/3) rounds to 1.
  MeshData d = empty_2d();
  d.points = {{0, 0, 0}, {1, 1.0 / 3.0, 0}, {3, 1, 0}};
  d.elements = {0, 1, 2};
  d.element_tags = {0};
  const CheckReport rounded = check_mesh(build(d), CheckOptions{0.0});
  INFO(rounded.to_string());
  CHECK(reports(rounded, ": its area is positive (exactly) but 0 in double precision (from vertex #0): too flat for the operators' arithmetic"));
  // A boundary layer of aspect ratio 1e6 passes.
  RectangleOptions layer;
  layer.x1 = 1.0;
  layer.y1 = 1e-5;
  layer.nx = 100;
  layer.ny = 10;
  const TriMesh thin = make_rectangle_mesh(layer);
  CHECK(check_mesh(thin, CheckOptions::input()).ok());
}

TEST_CASE("valid meshes pass the global items: built-in domains and the test data", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  for (const std::string& name : builtin_domain_names()) {
    INFO(name);
    const TriMesh mesh = mesh_domain(builtin_domain(name));
    const CheckReport report = check_mesh(mesh, CheckOptions::input());
    INFO(report.to_string());
    CHECK(report.ok());
  }
  for (const char* file : {"graded.msh", "inclusion.msh", "two_regions.msh", "two_squares.msh"}) {
    INFO(file);
    std::vector<std::string> warnings;
    const TriMesh mesh = TriMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core2d/" + file, warnings), warnings);
    const CheckReport report = check_mesh(mesh, CheckOptions::input());
    INFO(report.to_string());
    CHECK(report.ok());
  }
  RectangleOptions fine;
  fine.nx = fine.ny = 40;
  CHECK(check_mesh(make_rectangle_mesh(fine)).ok());
}
