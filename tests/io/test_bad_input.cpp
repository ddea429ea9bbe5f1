// Bad input: every case is an InputError "FILE:LINE: problem" naming the line and the culprit.
#include "io_test_helpers.h"

#include <random>

#include "io/gmsh.h"
#include "io/medit.h"
#include "io/vtu.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

const std::string kHeader22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";  // lines 1-3

// A valid 2.2 file: $Nodes on lines 4-9, $Elements on lines 10-14.
std::string msh22(const std::string& nodes, const std::string& elements) {
  return kHeader22 + "$Nodes\n" + nodes + "$EndNodes\n$Elements\n" + elements + "$EndElements\n";
}
const std::string kNodes = "3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n";           // lines 5 (count), 6-8
const std::string kElements = "2\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2 3\n";  // lines 11 (count), 12-13

void gmsh_error(const std::string& text, long line, const std::string& word) {
  require_input_error(
      [&] {
        std::vector<std::string> w;
        read_gmsh(text, "bad.msh", w);
      },
      "bad.msh", line, word);
}

void vtu_error(const std::string& text, long line, const std::string& word) {
  require_input_error(
      [&] {
        std::vector<std::string> w;
        read_vtu(text, "bad.vtu", w);
      },
      "bad.vtu", line, word);
}

void medit_error(const std::string& text, long line, const std::string& word) {
  require_input_error(
      [&] {
        std::vector<std::string> w;
        read_medit(text, "bad.mesh", w);
      },
      "bad.mesh", line, word);
}

// A valid .vtu with one triangle and one line; `points`, `conn`, `types` replace the arrays' text.
std::string vtu(const std::string& points = "0 0 0 1 0 0 0 1 0", const std::string& conn = "0 1 2 0 1",
                const std::string& types = "5 3", const std::string& format = "ascii",
                const std::string& offsets = "3 5") {
  return "<?xml version=\"1.0\"?>\n"                                                         // 1
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"                             // 2
         "<UnstructuredGrid>\n"                                                              // 3
         "<Piece NumberOfPoints=\"3\" NumberOfCells=\"2\">\n"                                // 4
         "<Points>\n"                                                                        // 5
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"" + format + "\">\n"  // 6
         + points + "\n"                                                                     // 7
         "</DataArray>\n"                                                                    // 8
         "</Points>\n"                                                                       // 9
         "<Cells>\n"                                                                         // 10
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n"               // 11
         + conn + "\n"                                                                       // 12
         "</DataArray>\n"                                                                    // 13
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n"                    // 14
         + offsets + "\n"                                                                   // 15
         "</DataArray>\n"                                                                    // 16
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n"                      // 17
         + types + "\n"                                                                      // 18
         "</DataArray>\n"                                                                    // 19
         "</Cells>\n"                                                                        // 20
         "</Piece>\n"                                                                        // 21
         "</UnstructuredGrid>\n"                                                             // 22
         "</VTKFile>\n";
}

// A valid Medit file: vertices on lines 5-7, triangles on line 10.
std::string medit(const std::string& vertices = "0 0 0\n1 0 0\n0 1 0\n", const std::string& tail = "Triangles\n1\n1 2 3 4\nEnd\n") {
  return "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n" + vertices + tail;
}

}  // namespace

TEST_CASE("the helper files are valid") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  REQUIRE(read_gmsh(msh22(kNodes, kElements), "ok.msh", w).n_elements() == 1);
  REQUIRE(read_vtu(vtu(), "ok.vtu", w).n_elements() == 1);
  REQUIRE(read_medit(medit(), "ok.mesh", w).n_elements() == 1);
}

TEST_CASE("bad .msh: truncated files") {
  FloatingPointTrap trap;
  gmsh_error(kHeader22 + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1\n", 8, "unexpected end of file (expected node z coordinate)");
  gmsh_error(kHeader22 + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n", 5, "number of nodes 3 is absurd: only 17 bytes remain");
  gmsh_error(kHeader22 + "$Nodes\n" + kNodes, 8, "missing $EndNodes (the file ends after this line)");
  gmsh_error(kHeader22 + "$Nodes\n" + kNodes + "$EndNodes\n$Elements\n" + kElements, 13, "missing $EndElements");
  gmsh_error(kHeader22 + "$Nodes\n" + kNodes + "$EndNodes\n$Elements\n2\n1 1 2 1 1 1 2\n$EndElements\n", 13,
             "count mismatch: 2 declared, 1 found");
  gmsh_error("$MeshFormat\n2.2 0 8\n", 2, "missing $EndMeshFormat");
  gmsh_error(kHeader22 + "$Nodes\n" + kNodes + "$EndNodes\n", 9, "no $Elements section");
  gmsh_error(kHeader22 + "$Nodes\n" + kNodes + "$EndNodes\n$Elements\n2\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2\n", 13,
             "unexpected end of file");
  gmsh_error(kHeader22 + "$Comments\nhello\n", 4, "section $Comments is not closed (missing $EndComments)");
}

TEST_CASE("bad .msh: wrong or unknown header and version") {
  FloatingPointTrap trap;
  gmsh_error("", 1, "empty file");
  gmsh_error("\n\n$Nodes\n", 3, "not a Gmsh .msh file: expected $MeshFormat, found '$Nodes'");
  gmsh_error("$MeshFormat\n4.0 0 8\n$EndMeshFormat\n", 2, "MSH version 4.0 is not supported");
  gmsh_error("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", 2, "MSH version 3.0 is not supported");
  gmsh_error("$MeshFormat\n2.3 0 8\n$EndMeshFormat\n", 2, "MSH version 2.3 is not supported");
  gmsh_error("$MeshFormat\nfour 0 8\n$EndMeshFormat\n", 2, "bad MSH version 'four'");
  // Binary files are read (tests/io/test_gmsh_formats.cpp); a header without its data is truncated.
  gmsh_error("$MeshFormat\n4.1 1 8\n", 2, "truncated binary data (expected the endianness check integer 1");
  gmsh_error("$MeshFormat\n2.2 1 8\n", 2, "truncated binary data");
  gmsh_error("$MeshFormat\n2.2 2 8\n$EndMeshFormat\n", 2, "unknown MSH file-type 2");
  gmsh_error(kHeader22 + "hello\n", 4, "unexpected 'hello' between sections");
  gmsh_error("$NOD\n3\n", 1, "MSH version 1 ($NOD) is not supported");
  // Version 2.0 and 2.1 read as 2.2.
  std::vector<std::string> w;
  REQUIRE(read_gmsh("$MeshFormat\n2.1 0 8\n$EndMeshFormat\n$Nodes\n" + kNodes + "$EndNodes\n$Elements\n" + kElements +
                        "$EndElements\n", "ok.msh", w).n_elements() == 1);
}

TEST_CASE("bad .msh: an element naming a node that does not exist") {
  FloatingPointTrap trap;
  gmsh_error(msh22(kNodes, "2\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2 30\n"), 13, "element 2 names node 30, which does not exist");
  const std::string v41 =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 4\n$EndElements\n";
  gmsh_error(v41, 17, "element 1 names node 4, which does not exist");
}

TEST_CASE("bad .msh: NaN, Inf, out-of-range coordinates, trailing junk") {
  FloatingPointTrap trap;
  gmsh_error(msh22("3\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n", kElements), 7, "'nan' is not a finite number");
  gmsh_error(msh22("3\n1 0 0 0\n2 1 -inf 0\n3 0 1 0\n", kElements), 7, "'-inf' is not a finite number");
  gmsh_error(msh22("3\n1 0 0 0\n2 1 0 0\n3 0 1e41 0\n", kElements), 8,
             "node 3: coordinate 1e+41 outside the supported range [1e-40, 1e40]");
  gmsh_error(msh22("3\n1 0 0 0\n2 1e-41 0 0\n3 0 1 0\n", kElements), 7, "node 2: coordinate 1e-41 outside");
  gmsh_error(msh22("3\n1 0 0 0\n2 1e999 0 0\n3 0 1 0\n", kElements), 7, "is out of the range of a double");
  gmsh_error(msh22("3\n1 0 0 0\n2 1.0abc 0 0\n3 0 1 0\n", kElements), 7, "trailing characters in number '1.0abc'");
  gmsh_error(msh22("3\n1 0 0 0\n2x 1 0 0\n3 0 1 0\n", kElements), 7, "trailing characters in integer '2x'");
  gmsh_error(msh22("3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n", "2\n1 1 2 1 1 1 2\n2 2 2 7.5 1 1 2 3\n"), 13,
             "trailing characters in integer '7.5'");
}

TEST_CASE("bad .msh: duplicate node ids, an element repeating a node, negative ids") {
  FloatingPointTrap trap;
  gmsh_error(msh22("3\n1 0 0 0\n2 1 0 0\n1 0 1 0\n", kElements), 8, "duplicate node id 1 (first defined on line 6)");
  gmsh_error(msh22(kNodes, "2\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2 1\n"), 13, "element 2 repeats node 1");
  gmsh_error(msh22("3\n1 0 0 0\n-2 1 0 0\n3 0 1 0\n", kElements), 7, "negative node id -2");
}

TEST_CASE("bad .msh: empty mesh, boundary elements only") {
  FloatingPointTrap trap;
  gmsh_error(msh22(kNodes, "0\n"), 12, "no elements");
  gmsh_error(msh22(kNodes, "1\n1 1 2 1 1 1 2\n"), 13, "boundary elements only (1 lines, 0 points)");
  gmsh_error(kHeader22 + "$Elements\n0\n$EndElements\n", 4, "$Elements before $Nodes");
}

TEST_CASE("bad .msh: absurd and negative counts") {
  FloatingPointTrap trap;
  gmsh_error(kHeader22 + "$Nodes\n1000000000000000\n1 0 0 0\n$EndNodes\n", 5, "number of nodes 1000000000000000 is absurd");
  gmsh_error(kHeader22 + "$Nodes\n-3\n$EndNodes\n", 5, "number of nodes -3 is negative");
  gmsh_error(msh22(kNodes, "1\n1 2 999999999999 1 2 3\n"), 12, "number of element tags 999999999999 is absurd");
  gmsh_error(kHeader22 + "$PhysicalNames\n99999999\n$EndPhysicalNames\n", 5, "is absurd");
  gmsh_error(kHeader22 + "$Nodes\n99999999999999999999\n", 5, "out of range");
}

TEST_CASE("bad .msh: node and element count mismatches") {
  FloatingPointTrap trap;
  gmsh_error(kHeader22 + "$Nodes\n2\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n", 8,
             "count mismatch: more records than the 2 declared");
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n";  // lines 1-4
  // Fewer nodes than declared is a warning (gmsh 4.8 writes such headers: tests/io/test_gmsh_formats.cpp).
  gmsh_error(head + "1 2 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n", 6,
             "the blocks hold more than the 2 nodes declared");
  gmsh_error(head + "1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 2 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n",
             15, "$Elements count mismatch: 2 elements declared, the blocks hold 1");
}

TEST_CASE("bad .msh: unsupported element types") {
  FloatingPointTrap trap;
  gmsh_error(msh22("4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n", "1\n7 3 2 1 1 1 2 3 4\n"), 13,
             "element 7: type 3 (4-node quadrangle) is not supported");
  gmsh_error(msh22(kNodes, "1\n8 9 0 1 2 3 1 2 3\n"), 12, "element 8: type 9 (6-node second order triangle) is not supported");
  gmsh_error(msh22(kNodes, "1\n9 5 0 1 2 3 1 2 3 1 2\n"), 12, "type 5 (8-node hexahedron)");
  gmsh_error(msh22(kNodes, "1\n9 77 0 1 2 3\n"), 12, "element 9: unknown element type 77");
  const std::string v41 =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n3 1 6 1\n12 1 2 3 1 2 3\n$EndElements\n";
  gmsh_error(v41, 17, "element 12: type 6 (6-node prism) is not supported");
}

TEST_CASE("bad .msh: a triangle mesh leaving the plane z = 0") {
  FloatingPointTrap trap;
  gmsh_error(msh22("3\n1 0 0 0\n2 1 0 0\n3 0 1 0.5\n", kElements), 8, "node 3: z = 0.5 in a triangle mesh");
}

TEST_CASE("bad .msh: 4.1 element block on an entity that $Entities does not list") {
  FloatingPointTrap trap;
  const std::string v41 =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 1 0\n1 0 0 0 1 1 0 1 5 0\n$EndEntities\n"
      "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 9 2 1\n1 1 2 3\n$EndElements\n";
  gmsh_error(v41, 20, "element block refers to entity (dimension 2, tag 9), which $Entities does not list");
}

TEST_CASE("bad .msh: $NodeData problems") {
  FloatingPointTrap trap;
  const std::string base = msh22(kNodes, kElements);  // lines 1-14
  gmsh_error(base + "$NodeData\n1\n\"u\"\n0\n3\n0\n1\n1\n9 1.0\n$EndNodeData\n", 23, "node data 'u': node 9 does not exist");
  gmsh_error(base + "$NodeData\n1\n\"u\"\n0\n3\n0\n1\n2\n1 1.0\n1 2.0\n$EndNodeData\n", 24, "node 1 listed twice");
  gmsh_error(base + "$NodeData\n1\n\"u\"\n0\n2\n0\n1\n$EndNodeData\n", 19, "needs 3 integer tags");
  gmsh_error(base + "$NodeData\n1\n\"u\"\n0\n3\n0\n12\n1\n$EndNodeData\n", 21, "12 components (1 to 9)");
  gmsh_error(base + "$NodeData\n1\n\"u\"\n0\n3\n0\n1\n1\n1 1.0\n", 23, "missing $EndNodeData");
  gmsh_error(base + "$NodeData\n1\n\"u\n", 17, "unterminated quoted string tag");
  gmsh_error(kHeader22 + "$NodeData\n", 4, "$NodeData before $Nodes");
}

TEST_CASE("bad .vtu input") {
  FloatingPointTrap trap;
  vtu_error("", 1, "empty file");
  vtu_error("hello", 1, "not an XML file");
  vtu_error("<VTKFile type=\"PolyData\"></VTKFile>", 1, "VTKFile type=\"PolyData\" is not supported");
  vtu_error("<?xml version=\"1.0\"?>\n<Other/>", 2, "not a VTK XML file");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 2 0 1", "5 3", "binary"), 6, "inline binary data: ");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 2 0 1", "5 3", "appended"), 6, "format=\"appended\" but the file has no <AppendedData>");
  vtu_error("<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_\x01\x02<\x03",
            3, "<AppendedData> is not closed");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 2 0 1", "9 3"), 12, "cell 0: VTK type 9 (quad) is not supported");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 2 0 1", "5 12"), 12, "VTK type 12 (hexahedron)");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 2 0 1", "5 99"), 12, "cell 1: unknown VTK cell type 99");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 3 0 1"), 12, "cell 0 names point 3, which does not exist");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 1 0 1"), 12, "cell 0 repeats point 1");
  vtu_error(vtu("0 0 0 1 0 0 0 1"), 6, "has 8 values, expected 9");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0 7"), 7, "more than the 9 values expected");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0x"), 7, "trailing characters in number '0x'");
  vtu_error(vtu("0 0 0 1 0 0 0 1 nan"), 7, "'nan' is not a finite number");
  vtu_error(vtu("0 0 0 1 0 0 0 1 1e50"), 7, "node 2: coordinate 1e+50 outside the supported range");
  vtu_error(vtu("0 0 0 1 0 0 0 1 1"), 7, "node 2: z = 1 in a triangle mesh");
  vtu_error(vtu("0 0 0 1 0 0 0 1 0", "0 1 1 2", "3 3", "ascii", "2 4"), 4, "boundary elements only");
  vtu_error(vtu().substr(0, 300), 11, "is not closed");
  vtu_error("<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n</VTKFile>", 3, "</VTKFile> closes <UnstructuredGrid>");
  vtu_error("<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"99999999999\" NumberOfCells=\"1\"/>\n</UnstructuredGrid></VTKFile>",
            3, "NumberOfPoints=\"99999999999\" is absurd");
  vtu_error("<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"-1\" NumberOfCells=\"1\"/>\n</UnstructuredGrid></VTKFile>",
            3, "is not a count");
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "<a>";
  vtu_error("<VTKFile type=\"UnstructuredGrid\">" + deep, 1, "nested too deeply");
}

TEST_CASE("bad .mesh input") {
  FloatingPointTrap trap;
  medit_error("", 1, "empty file");
  medit_error("Vertices\n3\n", 1, "not a Medit .mesh file: expected MeshVersionFormatted, found 'Vertices'");
  medit_error("MeshVersionFormatted 4\nDimension 2\n", 1, "MeshVersionFormatted 4 is not supported");
  medit_error("MeshVersionFormatted 2\nDimension 4\n", 2, "Dimension 4 is outside [2, 3]");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Triangles\n1\n1 2 4 4\nEnd\n"), 10, "triangle 1 names vertex 4, which does not exist (3 vertices)");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Triangles\n1\n1 2 2 4\nEnd\n"), 10, "triangle 1 repeats vertex 2");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Triangles\n1\n1 2 3 4\n"), 10, "missing End");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Triangles\n2\n1 2 3 4\nEdges\n1\n1 2 0\nEnd\n"), 11,
              "expected an integer (vertex index), found 'Edges'");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Triangles\n2\n1 2 3 4\nEnd\n"), 9, "number of items 2 is absurd");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Quadrilaterals\n1\n1 2 3 1 0\nEnd\n"), 8, "Quadrilaterals are not supported");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Frobnicate\n1\n1\nEnd\n"), 8, "unknown keyword 'Frobnicate'");
  medit_error(medit("0 0 0\n1 nan 0\n0 1 0\n"), 6, "'nan' is not a finite number");
  medit_error(medit("0 0 0\n1 0.5.5 0\n0 1 0\n"), 6, "trailing characters in number '0.5.5'");
  medit_error(medit("0 0 0\n1 0 0\n0 1e45 0\n"), 7, "coordinate 1e+45 outside");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "Edges\n1\n1 2 0\nEnd\n"), 11, "boundary elements only");
  medit_error(medit("0 0 0\n1 0 0\n0 1 0\n", "End\n"), 8, "no elements");
  medit_error("MeshVersionFormatted 2\nDimension 2\nVertices\n999999999\n0 0 0\n", 4, "number of vertices 999999999 is absurd");
  medit_error("MeshVersionFormatted 2\nDimension 2\nTriangles\n1\n1 2 3 0\nEnd\n", 3, "Triangles before Vertices");
  medit_error("MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTetrahedra\n0\nEnd\n", 8,
              "Tetrahedra in a Dimension 2 file");
  medit_error("MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 1 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 3 0\nEnd\n", 5,
              "node 1: z = 1 in a triangle mesh");
}

TEST_CASE("read_mesh checks the content against the extension") {
  FloatingPointTrap trap;
  TempDir dir;
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.write("a.msh", vtu()), w); }, dir.file("a.msh"), 1,
                      "the file content is a VTK XML file, not what its extension says");
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.write("a.vtu", medit()), w); }, dir.file("a.vtu"), 1,
                      "the file content is a Medit .mesh file");
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.write("b.mesh", msh22(kNodes, kElements)), w); },
                      dir.file("b.mesh"), 1, "the file content is a Gmsh .msh file");
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.write("c.msh", "solid x\nfacet\n"), w); }, dir.file("c.msh"), 1,
                      "not a Gmsh .msh file");
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.write("c.stl", "solid x\n"), w); }, dir.file("c.stl"), 0,
                      "unknown mesh file type");
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.file("missing.msh"), w); }, dir.file("missing.msh"), 0,
                      "cannot open");
  std::filesystem::create_directories(dir.file("d.msh"));
  require_input_error([&] { std::vector<std::string> w; read_mesh(dir.file("d.msh"), w); }, dir.file("d.msh"), 0,
                      "is not a regular file (a directory)");
}

// Readers must only ever succeed or throw InputError: every prefix and random byte damage of valid files.
TEST_CASE("readers survive truncation and random damage") {
  FloatingPointTrap trap;
  TempDir dir;
  const MeshData m2 = square_2d(), m3 = two_tets_3d();
  std::vector<std::pair<std::string, std::string>> texts = {
      {"msh", gmsh_text(m2, GmshVersion::V41)}, {"msh", gmsh_text(m3, GmshVersion::V22)},
      {"vtu", vtu_text(m2)},                    {"vtu", vtu_text(m3)},
      {"mesh", medit_text(m2)},                 {"mesh", medit_text(m3)},
      {"msh", slurp(data_path("gmsh41_square_parametric.msh"))},
      {"msh", slurp(data_path("gmsh22_sparse_crlf.msh"))},
      {"vtu", slurp(data_path("paraview_like.vtu"))},
      {"mesh", slurp(data_path("medit_square.mesh"))}};
  auto read = [](const std::string& kind, const std::string& text) {
    std::vector<std::string> w;
    try {
      if (kind == "msh") read_gmsh(text, "f.msh", w);
      else if (kind == "vtu") read_vtu(text, "f.vtu", w);
      else read_medit(text, "f.mesh", w);
    } catch (const InputError&) {
    }
  };
  std::mt19937 rng(12345);
  const char junk[] = {'0', '9', '-', '.', 'e', ' ', '\n', '$', '<', '>', '"', '/', 'x', '\0', '\r', '#'};
  std::size_t runs = 0;
  for (const auto& [kind, text] : texts) {
    const std::size_t step = text.size() > 4000 ? text.size() / 1000 : 1;
    for (std::size_t n = 0; n < text.size(); n += step) {
      REQUIRE_NOTHROW(read(kind, text.substr(0, n)));
      ++runs;
    }
    for (int trial = 0; trial < 400; ++trial) {
      std::string t = text;
      const int damages = 1 + static_cast<int>(rng() % 4);
      for (int d = 0; d < damages; ++d) {
        const std::size_t at = rng() % t.size();
        switch (rng() % 3) {
          case 0: t[at] = junk[rng() % sizeof junk]; break;
          case 1: t.erase(at, 1 + rng() % 8); break;
          default: t.insert(at, std::string(1 + rng() % 3, junk[rng() % sizeof junk])); break;
        }
        if (t.empty()) t = "x";
      }
      REQUIRE_NOTHROW(read(kind, t));
      ++runs;
    }
  }
  REQUIRE(runs > 1000);
}
