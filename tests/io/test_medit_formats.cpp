// Medit .mesh with vertex refs and tag names, MMG .sol size maps, and meshio both ways when installed.
#include "io_test_helpers.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

#include "io/medit.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

// The 2D square with vertex refs, names with spaces and a name no entity uses.
MeshData refs_2d() {
  MeshData m = square_2d();
  m.point_fields.clear();
  m.cell_fields.clear();
  m.point_tags = {1, 2, 3, 4, 0};
  m.tag_names[7] = "left  half ";  // two inner spaces and a trailing one
  m.tag_names[42] = "not used by anything";
  return m;
}

// The two tetrahedra, tag 5 on an element and on a facet, vertex refs, tag 0 named.
MeshData refs_3d() {
  MeshData m = two_tets_3d();
  m.point_fields.clear();
  m.facet_tags[5] = 5;
  m.point_tags = {10, 0, -3, 2147483647, 10};
  m.tag_names[0] = "no tag";
  m.tag_names[9] = "spare name";
  return m;
}

void require_same_medit(const MeshData& a, const MeshData& b) {
  require_same_geometry(a, b);
  REQUIRE(a.point_tags == b.point_tags);
  REQUIRE(a.tag_names == b.tag_names);
}

void sol_error(const std::string& text, long line, const std::string& word) {
  INFO(text);
  require_input_error([&] { read_medit_sol(text, "bad.sol"); }, "bad.sol", line, word);
}

bool have_meshio() { return std::system("/usr/bin/python3 -c 'import meshio' > /dev/null 2>&1") == 0; }

std::string join(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

}  // namespace

TEST_CASE("medit: 2D and 3D round trip with vertex refs, element and facet refs, tag names", "[medit]") {
  FloatingPointTrap trap;
  for (const MeshData& m : {refs_2d(), refs_3d()}) {
    INFO("dim " << m.dim);
    TempDir dir;
    const std::string p = dir.file("a.mesh");
    write_medit(p, m);
    REQUIRE(slurp(p) == medit_text(m, p));
    REQUIRE_FALSE(std::filesystem::exists(p + ".tmp"));
    std::vector<std::string> w;
    const MeshData back = read_medit_file(p, w);
    require_same_medit(m, back);  // coordinates bit for bit after %.17g
    // Written again: the same bytes.
    REQUIRE(medit_text(back, p) == slurp(p));
  }
}

TEST_CASE("medit: tag names are comments at the dimension where the tag is used", "[medit]") {
  FloatingPointTrap trap;
  const std::string t2 = medit_text(refs_2d());
  REQUIRE(t2.find("Dimension 2\n") != std::string::npos);
  REQUIRE(t2.find("# evomesh-name 1 1 wall\n") != std::string::npos);
  REQUIRE(t2.find("# evomesh-name 2 7 left  half \n") != std::string::npos);
  REQUIRE(t2.find("# evomesh-name 1 7 ") == std::string::npos);
  REQUIRE(t2.find("# evomesh-name 1 42 not used by anything\n") != std::string::npos);  // unused: facet dimension
  REQUIRE(t2.find("Vertices\n5\n") != std::string::npos);
  REQUIRE(t2.find("\n-1.0000000000000001e-30 1.3333333333333333 4\n") != std::string::npos);
  REQUIRE(t2.find("# evomesh-name") < t2.find("Vertices"));

  const std::string t3 = medit_text(refs_3d());
  REQUIRE(t3.find("# evomesh-name 3 5 steel\n") != std::string::npos);  // tag 5 on both
  REQUIRE(t3.find("# evomesh-name 2 5 steel\n") != std::string::npos);
  REQUIRE(t3.find("# evomesh-name 2 0 no tag\n") != std::string::npos);  // tag 0 is named too (unused here)
  REQUIRE(t3.find("# evomesh-name 3 0 ") == std::string::npos);
  REQUIRE(t3.find("# evomesh-name 2 9 spare name\n") != std::string::npos);
  REQUIRE(t3.find(" 2147483647\n") != std::string::npos);

  // Without names: no comment at all; without point tags: refs 0.
  MeshData plain = refs_2d();
  plain.tag_names.clear();
  plain.point_tags.clear();
  const std::string tp = medit_text(plain);
  REQUIRE(tp.find('#') == std::string::npos);
  REQUIRE(tp.find("\n0 0 0\n") != std::string::npos);
}

TEST_CASE("medit: vertex refs follow the vertices kept, all 0 gives no point_tags", "[medit]") {
  FloatingPointTrap trap;
  // Vertex 3 is used by no triangle: dropped, and its ref with it.
  const std::string text =
      "MeshVersionFormatted 2\nDimension 2\nVertices\n5\n0 0 7\n1 0 8\n5 5 99\n0 1 0\n1 1 -2\n"
      "Triangles\n2\n1 2 4 1\n2 5 4 1\nEnd\n";
  std::vector<std::string> w;
  MeshData m = read_medit(text, "refs.mesh", w);
  REQUIRE(m.n_points() == 4);
  REQUIRE(m.point_tags == std::vector<int>{7, 8, 0, -2});
  REQUIRE(has_warning(w, "refs.mesh:7: 1 nodes used by no element dropped (the first is node 3)"));
  // Only the dropped vertex has a ref: every kept ref is 0.
  const std::string zero =
      "MeshVersionFormatted 2\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n5 5 3\nTriangles\n1\n1 2 3 0\nEnd\n";
  REQUIRE(read_medit(zero, "zero.mesh", w).point_tags.empty());
  // A ref that does not fit in an int.
  require_input_error(
      [&] {
        read_medit("MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 2147483648\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n",
                   "big.mesh", w);
      },
      "big.mesh", 6, "vertex ref 2147483648 is outside");
  // point_tags of the wrong size cannot be written.
  m.point_tags.pop_back();
  REQUIRE_THROWS_AS(medit_text(m, "x.mesh"), std::invalid_argument);
  try {
    medit_text(m, "x.mesh");
  } catch (const std::invalid_argument& e) {
    REQUIRE(std::string(e.what()).find("x.mesh: cannot write this mesh: point_tags size") == 0);
  }
  // Names with a line break are refused (check_writable).
  MeshData n = refs_2d();
  n.tag_names[1] = "two\nlines";
  REQUIRE_THROWS_AS(medit_text(n), std::invalid_argument);
}

TEST_CASE("medit: reading name comments: CRLF, blanks, other comments, malformed ones", "[medit]") {
  FloatingPointTrap trap;
  const std::string text =
      "# evomesh-name 2 1 first line\r\n"
      "MeshVersionFormatted 2\r\nDimension 2\r\n"
      "   #evomesh-name 1 3 indented, no blank after #\r\n"
      "# evomesh-name 1 4 has # and  spaces\r\n"
      "# evomesh-names 1 5 another comment\r\n"
      "# evomesh-name x 6 bad dim\r\n"
      "# evomesh-name 7\r\n"
      "# evomesh-name 2 8 dimension 2 in 2D\r\n"
      "# evomesh-name 3 9 dimension 3 in 2D: dropped\r\n"
      "# just a comment\r\n"
      "Vertices\r\n3\r\n0 0 0\r\n1 0 0 # evomesh-name 1 11 not a whole-line comment\r\n0 1 0\r\n"
      "Triangles\r\n1\r\n1 2 3 1\r\nEnd\r\n";
  std::vector<std::string> w;
  const MeshData m = read_medit(text, "names.mesh", w);
  const std::map<int, std::string> expected = {
      {1, "first line"}, {3, "indented, no blank after #"}, {4, "has # and  spaces"}, {8, "dimension 2 in 2D"}};
  REQUIRE(m.tag_names == expected);
  REQUIRE(has_warning(w, "names.mesh:7: malformed evomesh-name comment ignored"));
  REQUIRE(has_warning(w, "names.mesh:8: malformed evomesh-name comment ignored"));
  REQUIRE(m.point_tags.empty());
}

TEST_CASE("medit .sol: size maps round trip bit for bit", "[medit]") {
  FloatingPointTrap trap;
  const std::vector<double> values = {0.1 + 0.2, 1.0 / 3.0, 1e-300, 1e300, 2.5, 4.9406564584124654e-324};
  for (int dim : {2, 3}) {
    TempDir dir;
    const std::string p = dir.file("h.sol");
    write_medit_sol(p, dim, values);
    REQUIRE_FALSE(std::filesystem::exists(p + ".tmp"));
    REQUIRE(slurp(p) == medit_sol_text(dim, values));
    const std::vector<double> back = read_medit_sol_file(p);
    REQUIRE(back.size() == values.size());
    for (std::size_t i = 0; i < values.size(); ++i) REQUIRE(same_bits(back[i], values[i]));
  }
  REQUIRE(medit_sol_text(3, {0.5, 2}) ==
          "MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n2\n1 1\n\n0.5\n2\n\nEnd\n");
  // Other layouts MMG accepts: version 1 and 3, case, comments, Dimension on its own line, CRLF.
  REQUIRE(read_medit_sol("meshversionformatted 1\ndimension\n2\n# sizes\nsolatvertices 3 1 1\n1 2 3 # last\nEND", "a.sol") ==
          std::vector<double>{1, 2, 3});
  REQUIRE(read_medit_sol("MeshVersionFormatted 3\r\nDimension 3\r\nSolAtVertices\r\n1\r\n1 1\r\n+0.25\r\nEnd\r\n", "b.sol") ==
          std::vector<double>{0.25});
  REQUIRE(read_medit_sol("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n0\n1 1\nEnd\n", "c.sol").empty());
  // Writing refuses what it could not read back.
  REQUIRE_THROWS_AS(medit_sol_text(4, {1.0}), std::invalid_argument);
  REQUIRE_THROWS_AS(medit_sol_text(3, {1.0, 0.0}), std::invalid_argument);
  REQUIRE_THROWS_AS(medit_sol_text(3, {-1.0}), std::invalid_argument);
  REQUIRE_THROWS_AS(write_medit_sol("/nonexistent-dir/h.sol", 3, {1.0, std::nan("")}), std::invalid_argument);
  require_input_error([&] { write_medit_sol("/nonexistent-dir/h.sol", 3, {1.0}); }, "/nonexistent-dir/h.sol", 0, "cannot create");
}

TEST_CASE("medit .sol: bad files are InputErrors naming the file and the line", "[medit]") {
  FloatingPointTrap trap;
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 1\n";  // values from line 6
  sol_error("", 1, "empty file");
  sol_error("  # only a comment\n", 1, "empty file");
  sol_error("MeshVersionFormatted 2\nDimension 3\nVertices\n", 3, "unknown keyword 'Vertices'");
  sol_error("Dimension 3\n", 1, "not a Medit .sol file: expected MeshVersionFormatted, found 'Dimension'");
  sol_error("MeshVersionFormatted 4\nDimension 3\n", 1, "MeshVersionFormatted 4 is not supported");
  sol_error("MeshVersionFormatted 2\nDimension 1\n", 2, "Dimension 1 is outside [2, 3]");
  sol_error("MeshVersionFormatted 2\n", 1, "missing Dimension");
  sol_error(head + "1\n2\n", 7, "SolAtVertices declares 3 values, the file ends after 2 (truncated?)");
  sol_error(head + "1\n2\n3\n", 8, "missing End");
  sol_error(head + "1\n2\nEnd\n", 8, "SolAtVertices declares 3 values, found 2 before 'End'");
  sol_error(head + "1\n2\n3\n4\nEnd\n", 9, "more values than the 3 that SolAtVertices declares");
  sol_error(head + "1\nnan\n3\nEnd\n", 7, "vertex 2: size 'nan' is not a finite number");
  sol_error(head + "1\n2\n-inf\nEnd\n", 8, "vertex 3: size '-inf' is not a finite number");
  sol_error(head + "1\n2\n1e999\nEnd\n", 8, "vertex 3: expected a size, found '1e999'");
  sol_error(head + "1\n0\n3\nEnd\n", 7, "vertex 2: size 0 is not positive");
  sol_error(head + "1\n-0.5\n3\nEnd\n", 7, "vertex 2: size -0.5 is not positive");
  sol_error(head + "1\n2x\n3\nEnd\n", 7, "vertex 2: expected a size, found '2x'");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 3\n1 0 0 1 0 1\n", 5, "anisotropic metric not supported");
  sol_error("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 4\n", 5, "anisotropic metric not supported");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 2\n", 5, "vector solution (type 2) not supported");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 6\n", 5, "unknown solution type 6");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n2 1 1\n", 5, "2 solutions per vertex");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n999999\n1 1\n1\nEnd\n", 4, "number of vertices 999999 is absurd");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n-1\n1 1\nEnd\n", 4, "number of vertices -1 is negative");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtTetrahedra\n1\n1 1\n1\nEnd\n", 3, "SolAtTetrahedra is not supported");
  sol_error("MeshVersionFormatted 2\nDimension 3\nFrobnicate\n", 3, "unknown keyword 'Frobnicate'");
  sol_error("MeshVersionFormatted 2\nDimension 3\n1.5\nEnd\n", 3, "a number where a keyword was expected");
  sol_error("MeshVersionFormatted 2\nDimension 3\nEnd\n", 3, "no SolAtVertices");
  sol_error(head + "1 2 3\nSolAtVertices\n1\n1 1\n1\nEnd\n", 7, "second SolAtVertices block");
  sol_error("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n", 3, "unexpected end of file");
  // A file that does not exist.
  require_input_error([] { read_medit_sol_file("/nonexistent-dir/h.sol"); }, "/nonexistent-dir/h.sol", 0, "cannot open");
}

TEST_CASE("medit .sol: every prefix and random damage is a value or an InputError", "[medit]") {
  FloatingPointTrap trap;
  const std::string good = medit_sol_text(2, {0.5, 1.0 / 3.0, 2, 1e-3, 7});
  for (std::size_t n = 0; n <= good.size(); ++n) {
    try {
      const std::vector<double> v = read_medit_sol(good.substr(0, n), "cut.sol");
      REQUIRE(n >= good.size() - 1);  // only the final newline may go
      REQUIRE(v.size() == 5);
    } catch (const InputError& e) {
      REQUIRE(std::string(e.what()).find("cut.sol") == 0);
    }
  }
}

TEST_CASE("medit: meshio reads evomesh files and evomesh reads meshio's", "[medit][external]") {
  FloatingPointTrap trap;
  if (!have_meshio()) {
    WARN("/usr/bin/python3 cannot import meshio: skipped");
    return;
  }
  TempDir dir;
  const std::string script = dir.write("medit.py",
                                       "import sys, meshio\n"
                                       "m = meshio.read(sys.argv[1], file_format='medit')\n"
                                       "print('dim', m.points.shape[1])\n"
                                       "for b, r in zip(m.cells, m.cell_data['medit:ref']):\n"
                                       "    print('cells', b.type, len(b.data))\n"
                                       "    print('cellref', b.type, ' '.join(str(int(x)) for x in r))\n"
                                       "print('pointref', ' '.join(str(int(x)) for x in m.point_data['medit:ref']))\n"
                                       "meshio.write(sys.argv[2], m, file_format='medit')\n");
  for (const MeshData& m : {refs_2d(), refs_3d()}) {
    INFO("dim " << m.dim);
    const std::string in = dir.file("in.mesh"), out = dir.file("out.mesh");
    write_medit(in, m);
    std::remove(out.c_str());
    const std::string cmd =
        "/usr/bin/python3 " + script + " " + in + " " + out + " > " + dir.file("out.txt") + " 2> " + dir.file("err.txt");
    const int rc = std::system(cmd.c_str());
    INFO(slurp(dir.file("err.txt")));
    REQUIRE(rc == 0);
    const std::string got = slurp(dir.file("out.txt"));
    INFO(got);
    const std::string elem = m.dim == 2 ? "triangle" : "tetra";
    const std::string facet = m.dim == 2 ? "line" : "triangle";
    REQUIRE(got.find("dim " + std::to_string(m.dim) + "\n") != std::string::npos);
    // evomesh writes the facets first, then the elements: meshio keeps that order.
    REQUIRE(got.find("cells " + facet + " " + std::to_string(m.n_facets()) + "\n") != std::string::npos);
    REQUIRE(got.find("cells " + elem + " " + std::to_string(m.n_elements()) + "\n") != std::string::npos);
    REQUIRE(got.find("cellref " + facet + " " + join(m.facet_tags) + "\n") != std::string::npos);
    REQUIRE(got.find("cellref " + elem + " " + join(m.element_tags) + "\n") != std::string::npos);
    REQUIRE(got.find("pointref " + join(m.point_tags) + "\n") != std::string::npos);

    // meshio's file (%.16e coordinates, no comments): the same mesh, without the names.
    std::vector<std::string> w;
    const MeshData back = read_medit_file(out, w);
    require_same_geometry(m, back);
    REQUIRE(back.point_tags == m.point_tags);
    REQUIRE(back.tag_names.empty());
  }
}
