// Boundary descriptions for `evomesh mesh` (io/boundary_input.h): one case per format on the small
// files of tests/data/io/boundary, then the refusals, each an InputError naming the file and the line.
#include "io_test_helpers.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "io/boundary_input.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

std::string boundary_path(const std::string& name) { return data_path("boundary/" + name); }

BoundaryInput read(const std::string& path, std::vector<std::string>& warnings) { return read_boundary(path, warnings); }

BoundaryInput read(const std::string& path) {
  std::vector<std::string> warnings;
  return read_boundary(path, warnings);
}

void boundary_error(const std::string& path, long line, const std::string& word) {
  require_input_error([&] { read(path); }, path, line, word);
}

// Every facet index names a point; the sizes agree.
void require_consistent(const BoundaryInput& in) {
  const MeshData& m = in.data;
  REQUIRE((m.dim == 2 || m.dim == 3));
  REQUIRE(m.elements.empty());
  REQUIRE(m.element_tags.empty());
  REQUIRE(m.facets.size() == m.facet_tags.size() * static_cast<std::size_t>(m.dim));
  REQUIRE(m.facet_lines.size() == m.facet_tags.size());
  REQUIRE(m.point_lines.size() == m.points.size());
  REQUIRE(m.point_file_ids.size() == m.points.size());
  for (std::int32_t v : m.facets) REQUIRE((v >= 0 && static_cast<std::size_t>(v) < m.points.size()));
  if (m.dim == 2)
    for (const auto& p : m.points) REQUIRE(p[2] == 0);
}

std::array<double, 3> corner(const MeshData& m, std::size_t facet, int k) {
  return m.points[static_cast<std::size_t>(m.facets[facet * static_cast<std::size_t>(m.dim) + static_cast<std::size_t>(k)])];
}

// Twice the area vector of triangle `f`.
std::array<double, 3> area_vector(const MeshData& m, std::size_t f) {
  const auto a = corner(m, f, 0), b = corner(m, f, 1), c = corner(m, f, 2);
  const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

// The unit cube's 12 triangles: each faces outward, each face of the cube has area 1, each tag is
// on one face (tags_per_face) or everywhere.
void require_unit_cube(const BoundaryInput& in, bool one_tag_per_face) {
  require_consistent(in);
  const MeshData& m = in.data;
  REQUIRE(m.dim == 3);
  REQUIRE(m.n_points() == 8);
  REQUIRE(m.n_facets() == 12);
  std::map<int, std::array<double, 3>> area_by_tag;
  for (std::size_t f = 0; f < 12; ++f) {
    const auto n = area_vector(m, f);
    const auto a = corner(m, f, 0), b = corner(m, f, 1), c = corner(m, f, 2);
    const std::array<double, 3> centre{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
    INFO("facet " << f);
    CHECK(n[0] * (centre[0] - 0.5) + n[1] * (centre[1] - 0.5) + n[2] * (centre[2] - 0.5) > 0);  // outward
    for (int k = 0; k < 3; ++k) area_by_tag[m.facet_tags[f]][static_cast<std::size_t>(k)] += std::fabs(n[static_cast<std::size_t>(k)]) / 2;
  }
  if (one_tag_per_face) {
    REQUIRE(area_by_tag.size() == 6);
    for (const auto& [tag, area] : area_by_tag) CHECK(area[0] + area[1] + area[2] == 1.0);
  }
}

}  // namespace

TEST_CASE("boundary: Triangle .poly, a square with a square hole, a hole seed, a region and an isolated vertex", "[io][boundary]") {
  FloatingPointTrap trap;
  const std::string path = boundary_path("square_hole.poly");
  std::vector<std::string> warnings;
  const BoundaryInput in = read(path, warnings);
  require_consistent(in);
  const MeshData& m = in.data;
  CHECK(m.dim == 2);
  CHECK(m.source == path);
  REQUIRE(m.n_points() == 9);  // the isolated vertex 9 is kept
  CHECK(m.points[8] == std::array<double, 3>{0.5, 2.5, 0});
  CHECK(m.point_file_ids == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9});
  CHECK(m.point_lines == std::vector<std::int64_t>{4, 5, 6, 7, 8, 9, 10, 11, 13});
  CHECK(m.facets == std::vector<std::int32_t>{0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4});
  CHECK(m.facet_tags == std::vector<int>{1, 1, 1, 1, 2, 2, 2, 0});
  CHECK(m.facet_lines == std::vector<std::int64_t>{16, 17, 18, 19, 20, 21, 22, 23});
  CHECK(m.tag_names.empty());
  REQUIRE(in.seeds.size() == 2);
  CHECK(in.seeds[0].hole);
  CHECK(in.seeds[0].p == Point3{1.5, 1.5, 0});
  CHECK(in.seeds[0].origin == path + ":25");
  CHECK_FALSE(in.seeds[1].hole);
  CHECK(in.seeds[1].p == Point3{0.5, 0.5, 0});
  CHECK(in.seeds[1].tag == 7);
  CHECK(in.seeds[1].origin == path + ":27");
  CHECK(has_warning(warnings, path + ":27: maximum areas of regions ignored"));
  CHECK(warnings.size() == 1);
}

TEST_CASE("boundary: Triangle .poly with 0 vertices reads them from the .node file beside it", "[io][boundary]") {
  FloatingPointTrap trap;
  const BoundaryInput in = read(boundary_path("ring_nodes.poly"));
  require_consistent(in);
  const MeshData& m = in.data;
  CHECK(m.dim == 2);
  REQUIRE(m.n_points() == 4);
  CHECK(m.points[2] == std::array<double, 3>{2, 2, 0});
  CHECK(m.point_file_ids == std::vector<std::int64_t>{0, 1, 2, 3});  // ids from 0
  CHECK(m.point_lines == std::vector<std::int64_t>{0, 0, 0, 0});    // lines of another file
  CHECK(m.facets == std::vector<std::int32_t>{0, 1, 1, 2, 2, 3, 3, 0});
  CHECK(m.facet_tags == std::vector<int>{0, 0, 0, 0});
  CHECK(m.facet_lines == std::vector<std::int64_t>{4, 5, 6, 7});
  CHECK(in.seeds.empty());

  TempDir dir;
  const std::string lonely = dir.write("lonely.poly", "0 2 0 0\n1 0\n1 1 2\n0\n");
  require_input_error([&] { read(lonely); }, lonely, 1, "lonely.node, which cannot be read");
  const std::string poly = dir.write("bad.poly", "0 2\n1 0\n1 1 2\n0\n");
  const std::string node = dir.write("bad.node", "2 2\n1 0 0\n2 1 nan\n");
  require_input_error([&] { read(poly); }, node, 3, "not a finite number");
  dir.write("bad.node", "2 3\n1 0 0 0\n2 1 0 0\n");
  require_input_error([&] { read(poly); }, node, 1, "dimension 3, but");
}

TEST_CASE("boundary: Gmsh line meshes (4.1, 2.2, binary) are 2D boundaries with their physical curves", "[io][boundary]") {
  FloatingPointTrap trap;
  const BoundaryInput v41 = read(boundary_path("square_hole.msh"));
  for (const std::string name : {"square_hole.msh", "square_hole_22.msh", "square_hole_bin.msh"}) {
    INFO(name);
    std::vector<std::string> warnings;
    const BoundaryInput in = read(boundary_path(name), warnings);
    require_consistent(in);
    const MeshData& m = in.data;
    CHECK(m.dim == 2);
    CHECK(m.n_points() == 16);
    REQUIRE(m.n_facets() == 16);
    CHECK(std::vector<int>(m.facet_tags.begin(), m.facet_tags.begin() + 12) == std::vector<int>(12, 1));
    CHECK(std::vector<int>(m.facet_tags.begin() + 12, m.facet_tags.end()) == std::vector<int>(4, 2));
    CHECK(m.tag_names == std::map<int, std::string>{{1, "outer"}, {2, "inner"}});
    CHECK(in.seeds.empty());
    CHECK(warnings.empty());
    // gmsh writes 16 significant digits in ASCII: the binary file has other last bits.
    CHECK(m.facets == v41.data.facets);
    CHECK(m.point_file_ids == v41.data.point_file_ids);
    for (std::size_t i = 0; i < m.n_points(); ++i)
      for (std::size_t k = 0; k < 3; ++k) CHECK(std::fabs(m.points[i][k] - v41.data.points[i][k]) < 1e-14);
  }
  // read_mesh without the option still refuses the same file.
  std::vector<std::string> warnings;
  require_input_error([&] { read_mesh(boundary_path("square_hole.msh"), warnings); }, boundary_path("square_hole.msh"), 0,
                      "the mesh has boundary elements only (16 lines, 0 points)");
}

TEST_CASE("boundary: an MMG-style Medit file with Edges only is a 2D boundary", "[io][boundary]") {
  FloatingPointTrap trap;
  std::vector<std::string> warnings;
  const BoundaryInput in = read(boundary_path("square_hole_edges.mesh"), warnings);
  require_consistent(in);
  const MeshData& m = in.data;
  CHECK(m.dim == 2);
  CHECK(m.n_points() == 8);
  CHECK(m.facets == std::vector<std::int32_t>{0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4});
  CHECK(m.facet_tags == std::vector<int>{10, 10, 11, 11, 20, 20, 20, 20});
  CHECK(m.facet_lines.front() == 16);
  CHECK(m.point_tags == std::vector<int>{1, 1, 1, 1, 2, 2, 2, 2});
  CHECK(m.point_file_ids == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8});
  CHECK(warnings.empty());
}

TEST_CASE("boundary: a Gmsh surface mesh of a cube with a spherical hole is a 3D boundary", "[io][boundary]") {
  FloatingPointTrap trap;
  std::vector<std::string> warnings;
  const BoundaryInput in = read(boundary_path("cube_sphere.msh"), warnings);
  require_consistent(in);
  const MeshData& m = in.data;
  CHECK(m.dim == 3);
  CHECK(m.n_points() == 149);
  REQUIRE(m.n_facets() == 290);
  std::map<int, int> per_tag;
  for (std::size_t f = 0; f < m.n_facets(); ++f) {
    ++per_tag[m.facet_tags[f]];
    if (m.facet_tags[f] != 2) continue;
    for (int k = 0; k < 3; ++k) {
      const auto p = corner(m, f, k);
      CHECK(std::fabs(std::hypot(p[0] - 0.5, p[1] - 0.5, p[2] - 0.5) - 0.25) < 1e-9);
    }
  }
  CHECK(per_tag == std::map<int, int>{{1, 264}, {2, 26}});
  CHECK(m.tag_names == std::map<int, std::string>{{1, "box"}, {2, "sphere"}});
  CHECK(warnings.empty());
}

TEST_CASE("boundary: ASCII STL with two solids, vertices merged, tags and names per solid", "[io][boundary]") {
  FloatingPointTrap trap;
  const std::string path = boundary_path("cube_ascii.stl");
  const BoundaryInput in = read(path);
  require_unit_cube(in, false);
  const MeshData& m = in.data;
  CHECK(m.facet_tags == std::vector<int>{1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2});
  CHECK(m.tag_names == std::map<int, std::string>{{1, "bottom face"}});  // the second solid has no name
  CHECK(m.facet_lines[0] == 2);
  CHECK(m.facet_lines[2] == 18);
  CHECK(m.point_lines[0] == 4);
  CHECK(m.point_file_ids == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8});
  CHECK(corner(m, 0, 1) == std::array<double, 3>{0, 1, 0});
}

TEST_CASE("boundary: binary STL whose header starts with solid is told by its size", "[io][boundary]") {
  FloatingPointTrap trap;
  const std::string path = boundary_path("cube_binary.stl");
  REQUIRE(slurp(path).compare(0, 5, "solid") == 0);
  REQUIRE(std::filesystem::file_size(path) == 84 + 50 * 12);
  const BoundaryInput in = read(path);
  require_unit_cube(in, false);
  CHECK(in.data.facet_tags == std::vector<int>(12, 1));
  CHECK(in.data.facet_lines == std::vector<std::int64_t>(12, 0));
  CHECK(in.data.tag_names.empty());
  // The same triangles as the ASCII file, corner by corner.
  const BoundaryInput ascii = read(boundary_path("cube_ascii.stl"));
  for (std::size_t f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) CHECK(corner(in.data, f, k) == corner(ascii.data, f, k));
}

TEST_CASE("boundary: TetGen .poly cube with quadrilateral facets, a polygon over two lines, a region", "[io][boundary]") {
  FloatingPointTrap trap;
  const std::string path = boundary_path("cube_quads.poly");
  const BoundaryInput in = read(path);
  require_unit_cube(in, true);
  const MeshData& m = in.data;
  CHECK(m.facet_tags == std::vector<int>{1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6});
  CHECK(m.facet_lines[0] == 14);
  CHECK(m.facet_lines[8] == 22);  // the polygon whose corners run over two lines
  CHECK(m.point_file_ids.front() == 0);
  REQUIRE(in.seeds.size() == 1);
  CHECK_FALSE(in.seeds[0].hole);
  CHECK(in.seeds[0].p == Point3{0.5, 0.5, 0.5});
  CHECK(in.seeds[0].tag == 5);
  CHECK(in.seeds[0].origin == path + ":28");
}

TEST_CASE("boundary: TetGen .smesh cube with its points in the .node file and a hole list", "[io][boundary]") {
  FloatingPointTrap trap;
  const std::string path = boundary_path("cube.smesh");
  const BoundaryInput in = read(path);
  require_unit_cube(in, true);
  CHECK(in.data.facet_tags == std::vector<int>{1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6});
  CHECK(in.data.point_file_ids.front() == 1);
  REQUIRE(in.seeds.size() == 1);
  CHECK(in.seeds[0].hole);
  CHECK(in.seeds[0].p == Point3{2, 2, 2});
  CHECK(in.seeds[0].origin == path + ":12");
}

TEST_CASE("boundary: TetGen polygons are ear-clipped exactly, keeping straight corners", "[io][boundary]") {
  FloatingPointTrap trap;
  TempDir dir;
  // An L-shaped hexagon in z = 0, counter-clockwise, and a pentagon in z = 2 with a corner in the
  // middle of an edge (a subdivided edge), clockwise.
  const std::string nodes =
      "12 3\n"
      "1 0 0 0\n2 2 0 0\n3 2 1 0\n4 1 1 0\n5 1 2 0\n6 0 2 0\n"
      "7 0 0 2\n8 0 2 2\n9 2 2 2\n10 2 0 2\n11 1 0 2\n12 5 5 5\n";
  const std::string path = dir.write("shapes.smesh", nodes +
                                                         "4 1\n"
                                                         "6 1 2 3 4 5 6 7\n"
                                                         "5 7 8 9 10 11 8\n"
                                                         "2 1 12 9\n"
                                                         "1 12\n");
  std::vector<std::string> warnings;
  const BoundaryInput in = read(path, warnings);
  require_consistent(in);
  const MeshData& m = in.data;
  REQUIRE(m.n_facets() == 4 + 3);
  CHECK(m.n_points() == 12);  // vertex 12 is used by no triangle and kept
  double area_l = 0, area_p = 0;
  for (std::size_t f = 0; f < m.n_facets(); ++f) {
    const auto n = area_vector(m, f);
    INFO("triangle " << f);
    if (m.facet_tags[f] == 7) {
      CHECK(n[2] > 0);  // counter-clockwise seen from +z, as the hexagon
      area_l += n[2] / 2;
    } else {
      CHECK(m.facet_tags[f] == 8);
      CHECK(n[2] < 0);  // clockwise, as the pentagon
      area_p -= n[2] / 2;
    }
  }
  CHECK(area_l == 3.0);
  CHECK(area_p == 4.0);
  CHECK(has_warning(warnings, path + ":17: facet 3: 2 corners (a segment) ignored"));
  CHECK(has_warning(warnings, path + ":18: facet 4: 1 corner (a point) ignored"));

  // A comb of 10 teeth (42 corners, 20 reflex) in the tilted plane z = x: 40 triangles, every one
  // facing the polygon's way, their areas summing to the comb's exactly.
  {
    std::vector<std::array<int, 2>> uv{{0, 0}, {20, 0}};
    for (int j = 10; j >= 1; --j) {
      uv.push_back({2 * j, 3});
      uv.push_back({2 * j - 1, 3});
      uv.push_back({2 * j - 1, 1});
      uv.push_back({2 * j - 2, 1});
    }
    std::string text = std::to_string(uv.size()) + " 3\n";
    for (std::size_t i = 0; i < uv.size(); ++i)
      text += std::to_string(i + 1) + " " + std::to_string(uv[i][0]) + " " + std::to_string(uv[i][1]) + " " +
              std::to_string(uv[i][0]) + "\n";
    text += "1 1\n" + std::to_string(uv.size());
    for (std::size_t i = 0; i < uv.size(); ++i) text += " " + std::to_string(i + 1);
    text += " 3\n";
    const BoundaryInput comb = read(dir.write("comb.smesh", text));
    require_consistent(comb);
    REQUIRE(comb.data.n_facets() == 40);
    double sum = 0;
    for (std::size_t f = 0; f < 40; ++f) {
      const auto n = area_vector(comb.data, f);
      CHECK(n[1] == 0);
      CHECK(n[0] == -n[2]);
      CHECK(n[2] > 0);
      sum += n[2] / 2;
    }
    CHECK(sum == 40.0);
    CHECK(comb.data.facet_tags == std::vector<int>(40, 3));
  }

  // Refused polygons: not planar, a bow tie, a repeated corner, collinear corners, a facet with holes.
  const std::string bad = dir.file("bad.smesh");
  dir.write("bad.smesh", nodes + "1 0\n4 1 2 3 12\n");
  require_input_error([&] { read(bad); }, bad, 15, "facet 1: not planar: vertex 1 is 0.379");
  dir.write("bad.smesh", nodes + "1 0\n4 1 3 4 2\n");
  require_input_error([&] { read(bad); }, bad, 15, "facet 1: not simple (two of its edges meet)");
  dir.write("bad.smesh", nodes + "1 0\n4 1 3 2 4\n");  // a bow tie of zero area
  require_input_error([&] { read(bad); }, bad, 15, "facet 1: degenerate polygon");
  dir.write("bad.smesh", nodes + "1 0\n4 1 2 3 2\n");
  require_input_error([&] { read(bad); }, bad, 15, "vertex 2 is a corner twice");
  dir.write("bad.smesh", nodes + "1 0\n3 7 11 10\n");
  require_input_error([&] { read(bad); }, bad, 15, "facet 1: degenerate triangle: its corners are collinear");
  dir.write("bad.smesh", nodes + "1 0\n4 7 10 11 2\n");
  require_input_error([&] { read(bad); }, bad, 15, "facet 1: not simple (two edges overlap)");
  dir.write("bad.smesh", nodes + "1 0\n4 7 11 10 2\n");  // a triangle with a subdivided edge: fine
  CHECK(read(bad).data.n_facets() == 2);
  const std::string holes = dir.write("holes.poly", nodes + "1 0\n2 1\n4 1 2 3 4\n3 7 8 9\n1 0.5 0.5 0.5\n0\n");
  require_input_error([&] { read(holes); }, holes, 15, "holes in a facet are not supported");
}

TEST_CASE("boundary: gmsh and Medit meshes are refused as already meshed, lines off z = 0 too", "[io][boundary]") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string header = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  const std::string planar = dir.write("planar.msh", header +
                                                         "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
                                                         "$Elements\n2\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2 3\n$EndElements\n");
  require_input_error([&] { read(planar); }, planar, 0, "already a triangle mesh (1 triangles): use `evomesh refine`");
  const std::string square = data_path("gmsh41_part_square_whole.msh");
  require_input_error([&] { read(square); }, square, 0, "already a triangle mesh (");
  const std::string tets = data_path("gmsh41_two_tets.msh");
  require_input_error([&] { read(tets); }, tets, 0, "already a tetrahedral mesh (");
  const std::string medit_tets = data_path("medit_tets.mesh");
  require_input_error([&] { read(medit_tets); }, medit_tets, 0, "already a tetrahedral mesh (");

  // A line off the plane: the node and its line.
  const std::string lifted = dir.write("lifted.msh", header +
                                                         "$Nodes\n3\n1 0 0 0\n2 1 0 0.5\n3 0 1 0\n$EndNodes\n"
                                                         "$Elements\n2\n1 1 2 1 1 1 2\n2 1 2 1 1 2 3\n$EndElements\n");
  require_input_error([&] { read(lifted); }, lifted, 7, "node 2: z = 0.5 in a 2D boundary");
  const std::string medit = dir.write("lifted.mesh",
                                      "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n1 0 1e-3 0\n"
                                      "Edges\n1\n1 2 3\nEnd\n");
  require_input_error([&] { read(medit); }, medit, 6, "node 2: z = 0.001");

  // Triangles off the plane with lines beside them: a surface, the lines ignored with a warning;
  // a node no triangle uses is kept with a warning.
  const std::string surface = dir.write("surface.msh", header +
                                                           "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 1\n4 0 0 1\n5 9 9 9\n$EndNodes\n"
                                                           "$Elements\n3\n1 1 2 4 1 1 2\n2 2 2 3 1 1 2 3\n3 2 2 3 1 1 3 4\n$EndElements\n");
  std::vector<std::string> warnings;
  const BoundaryInput in = read(surface, warnings);
  require_consistent(in);
  CHECK(in.data.dim == 3);
  CHECK(in.data.n_points() == 5);
  CHECK(in.data.facets == std::vector<std::int32_t>{0, 1, 2, 0, 2, 3});
  CHECK(in.data.facet_tags == std::vector<int>{3, 3});
  CHECK(has_warning(warnings, surface + ":14: 1 line elements ignored"));
  CHECK(has_warning(warnings, surface + ":10: 1 nodes used by no boundary element are kept as mesh vertices (the first is node 5)"));

  // Points only, a .vtu.
  const std::string points = dir.write("points.msh", header + "$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n1\n1 15 2 1 1 1\n$EndElements\n");
  require_input_error([&] { read(points); }, points, 11, "no boundary elements (no lines or triangles), only points");
  std::vector<std::string> w;
  require_input_error([&] { ReadOptions o; o.boundary_only = true; read_mesh(data_path("paraview_like.vtu"), w, o); },
                      data_path("paraview_like.vtu"), 0, "not .vtu");
}

TEST_CASE("boundary: bad Triangle and TetGen files name the file and the line", "[io][boundary]") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string path = dir.file("bad.poly");
  // Comments after the text leave the lines alone and give the counts room (a count larger than the
  // bytes left can hold is refused before the end of the file is reached).
  const std::string room = "# " + std::string(200, '-') + "\n";
  auto poly_error = [&](const std::string& text, long line, const std::string& word) {
    INFO(text);
    dir.write("bad.poly", text + room);
    boundary_error(path, line, word);
  };
  const std::string square = "4 2 0 1\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n";  // lines 1-5
  const std::string segments = "4 1\n1 1 2 5\n2 2 3\n3 3 4\n4 4 1\n";  // lines 6-10
  poly_error("", 0, "empty file");
  poly_error("# only a comment\n\n", 0, "empty file");
  poly_error("4 2 0 1\n1 0 0\n2 1 0\n", 3, "unexpected end of file (expected vertex 3 of 4)");
  poly_error(square, 5, "unexpected end of file (expected the number of segments)");
  poly_error(square + "4 1\n1 1 2 5\n", 7, "unexpected end of file (expected segment 2 of 4)");
  poly_error(square + segments, 10, "unexpected end of file (expected the number of holes)");
  poly_error(square + segments + "2\n1 0.5 0.5\n", 12, "unexpected end of file (expected hole 2 of 2)");
  poly_error(square + segments + "0\n2\n1 0.5 0.5 3\n", 13, "unexpected end of file (expected region 2 of 2)");
  poly_error("4 2 0 1\n1 0 0\n2 1 nan\n", 3, "vertex y coordinate: 'nan' is not a finite number");
  poly_error("4 2 0 1\n1 0 0\n2 1 1e41\n", 3, "vertex 2: coordinate 1e+41 outside the supported range");
  poly_error("4 2 0 1\n1 0 0\n2 1 0x\n", 3, "trailing characters");
  poly_error("1000000000 2 0 0\n1 0 0\n", 1, "number of vertices 1000000000 is absurd");
  dir.write("bad.poly", square + "4 0\n1 1 2\n");
  boundary_error(path, 6, "number of segments 4 is absurd");
  poly_error("-1 2 0 0\n", 1, "number of vertices -1 is negative");
  poly_error("4 4 0 0\n", 1, "dimension 4 is outside [2, 3]");
  poly_error(square + "99999 0\n1 1 2\n", 6, "number of segments 99999 is absurd");
  poly_error("2 2\n2 0 0\n3 1 0\n", 2, "first vertex id 2: must be 0 or 1");
  poly_error("3 2\n1 0 0\n2 1 0\n2 1 1\n", 4, "duplicate vertex id 2 (first defined on line 3)");
  poly_error("3 2\n1 0 0\n2 1 0\n5 1 1\n", 4, "vertex id 5 out of sequence: expected 3");
  poly_error(square + "1 0\n1 1 12\n0\n", 7, "segment 1: vertex 12 does not exist (the vertices are 1..4)");
  poly_error(square + "1 0\n1 0 1\n0\n", 7, "segment 1: vertex 0 does not exist");
  poly_error(square + "1 0\n1 3 3\n0\n", 7, "segment 1: both ends are vertex 3");
  poly_error(square + "0 0\n0\n", 6, "no segments");
  poly_error(square + segments + "0\n1\n1 0.5 0.5 1.5\n", 13, "regional attribute 1.5 of region 1 is not a 32-bit integer");
  poly_error(square + segments + "0\n1\n1 0.5 0.5 3e9\n", 13, "is not a 32-bit integer");
  poly_error(square + segments + "1\n1 0.5 inf\n", 12, "is not a finite number");
  poly_error(square + "4 1\n1 1 2 2.5\n", 7, "segment boundary marker: trailing characters in integer '2.5'");

  // TetGen: truncation inside the facets, a corner that does not exist, a smesh of dimension 2.
  const std::string cube = slurp(boundary_path("cube_quads.poly"));
  const std::string tpath = dir.file("cube.poly");
  dir.write("cube.poly", cube.substr(0, cube.find("4 0 4\n") + 6) + room);
  require_input_error([&] { read(tpath); }, tpath, 22, "unexpected end of file (expected polygon corner)");
  dir.write("cube.poly", cube.substr(0, cube.find("4 0 4\n") + 6));
  require_input_error([&] { read(tpath); }, tpath, 22, "number of corners 4 is absurd: only 5 bytes remain");
  dir.write("cube.poly", cube.substr(0, cube.find("1 0 2\n")));
  require_input_error([&] { read(tpath); }, tpath, 14, "unexpected end of file (expected facet 2 of 6)");
  std::string missing = cube;
  missing.replace(missing.find("4 0 2 3 1"), 9, "4 0 2 3 8");
  dir.write("cube.poly", missing);
  require_input_error([&] { read(tpath); }, tpath, 14, "facet 1 polygon 1: vertex 8 does not exist (the vertices are 0..7)");
  const std::string smesh = dir.write("flat.smesh", "3 2\n1 0 0\n2 1 0\n3 0 1\n1 0\n3 1 2 3\n");
  require_input_error([&] { read(smesh); }, smesh, 1, "dimension 2 in a TetGen .smesh");

  // Every prefix of every text file is a boundary or an InputError naming the file.
  for (const std::string name : {"square_hole.poly", "cube_quads.poly", "cube.smesh", "cube_ascii.stl"}) {
    const std::string text = slurp(boundary_path(name));
    const std::string cut = dir.file("cut" + std::filesystem::path(name).extension().string());
    std::filesystem::copy_file(boundary_path("cube.node"), dir.file("cut.node"), std::filesystem::copy_options::overwrite_existing);
    for (std::size_t n = 0; n < text.size(); n += 3) {
      dir.write(std::filesystem::path(cut).filename().string(), text.substr(0, n));
      try {
        read(cut);
      } catch (const InputError& e) {
        INFO(name << " cut at " << n << ": " << e.what());
        CHECK(std::string(e.what()).find(cut + ":") == 0);
      }
    }
  }
}

TEST_CASE("boundary: bad STL files name the file and the line, or the facet for binary files", "[io][boundary]") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string binary = slurp(boundary_path("cube_binary.stl"));
  const std::string path = dir.file("bad.stl");
  auto stl_error = [&](const std::string& bytes, long line, const std::string& word) {
    dir.write("bad.stl", bytes);
    boundary_error(path, line, word);
  };
  stl_error("", 0, "empty file");
  stl_error("abcde" + binary.substr(5, 45), 0, "truncated binary STL: 50 bytes");
  stl_error(binary.substr(0, 50), 1, "unexpected end of file (expected facet or endsolid)");  // looks like ASCII
  stl_error(binary.substr(0, binary.size() - 1), 0, "binary STL of 12 triangles: the file should have 84 + 50 * 12 = 684 bytes, it has 683 (truncated)");
  stl_error(binary + "x", 0, "it has 685 (a wrong count or extra bytes)");
  std::string nan = binary;
  const std::uint32_t nan_bits = 0x7FC00000u;
  std::memcpy(&nan[84 + 50 * 2 + 12 + 4], &nan_bits, 4);  // facet 3, vertex 1, y
  stl_error(nan, 0, "facet 3 vertex 1: a coordinate is not a finite number");
  std::string repeated = binary;
  std::memcpy(&repeated[84 + 50 * 4 + 24], &repeated[84 + 50 * 4 + 12], 12);  // facet 5: corner 2 = corner 1
  stl_error(repeated, 0, "facet 5: degenerate triangle: corners 1 and 2 are the same point");
  std::string zero_count = binary.substr(0, 84);
  std::memset(&zero_count[80], 0, 4);
  stl_error(zero_count, 0, "binary STL with no triangles");

  const std::string ascii = slurp(boundary_path("cube_ascii.stl"));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = ascii;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  stl_error(with("vertex 0 1 0", "vertex 0 nan 0"), 5, "vertex coordinate: 'nan' is not a finite number");
  stl_error(with("vertex 0 1 0", "vertex 0 0 0"), 2, "facet 1: degenerate triangle: corners 1 and 2 are the same point");
  stl_error(with("vertex 0 1 0", "vertex 0.5 0.5 0"), 2, "facet 1: degenerate triangle: its corners are collinear");
  stl_error(with("      vertex 1 1 0\n    endloop", "      vertex 1 1 0\n      vertex 1 1 0\n    endloop"), 7,
            "facet 1: more than 3 vertices");
  stl_error(with("    outer loop", "    inner loop"), 3, "expected outer, found 'inner'");
  stl_error(ascii.substr(0, ascii.find("endsolid\n")), 87, "unexpected end of file (expected facet or endsolid)");
  stl_error(ascii + "garbage\n", 89, "expected solid after endsolid");
  stl_error("solid empty\nendsolid empty\n", 2, "no facets");
}

TEST_CASE("boundary: unknown extensions and what is not a regular file are refused", "[io][boundary]") {
  TempDir dir;
  const std::string off = dir.write("shape.off", "OFF\n");
  boundary_error(off, 0, "unknown boundary file type '.off'");
  const std::string vtu = data_path("paraview_like.vtu");
  boundary_error(vtu, 0, "unknown boundary file type '.vtu'");
  std::filesystem::create_directory(dir.file("folder.poly"));
  boundary_error(dir.file("folder.poly"), 0, "is not a regular file (a directory)");
  boundary_error(dir.file("missing.stl"), 0, "cannot open");
  // Upper-case extensions are read by content like lower-case ones.
  std::filesystem::copy_file(boundary_path("cube_binary.stl"), dir.file("CUBE.STL"));
  CHECK(read(dir.file("CUBE.STL")).data.n_facets() == 12);
}

TEST_CASE("boundary: random damage to every format is a boundary or an InputError", "[io][boundary]") {
  FloatingPointTrap trap;
  TempDir dir;
  std::mt19937 random(20261224);
  const std::string damage = "0123456789 \n#.-+eE\x01xX";
  for (const std::string name : {"square_hole.poly", "ring_nodes.poly", "cube_quads.poly", "cube.smesh", "cube_ascii.stl",
                                 "cube_binary.stl", "square_hole_bin.msh", "square_hole_edges.mesh"}) {
    const std::string good = slurp(boundary_path(name));
    const std::string hurt = dir.file("hurt" + std::filesystem::path(name).extension().string());
    std::filesystem::copy_file(boundary_path(name == "ring_nodes.poly" ? "ring_nodes.node" : "cube.node"), dir.file("hurt.node"),
                               std::filesystem::copy_options::overwrite_existing);
    for (int trial = 0; trial < 300; ++trial) {
      std::string text = good;
      const int changes = 1 + static_cast<int>(random() % 4);
      for (int c = 0; c < changes; ++c) {
        const std::size_t at = random() % text.size();
        if (name == "cube_binary.stl" || name == "square_hole_bin.msh")
          text[at] = static_cast<char>(random() % 256);
        else
          text[at] = damage[random() % damage.size()];
      }
      dir.write(std::filesystem::path(hurt).filename().string(), text);
      try {
        const BoundaryInput in = read(hurt);
        require_consistent(in);
      } catch (const InputError& e) {
        INFO(name << " trial " << trial << ": " << e.what());
        CHECK(std::string(e.what()).find(hurt + ":") == 0);
      }
    }
  }
}
