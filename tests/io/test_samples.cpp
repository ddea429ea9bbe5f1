// Files as other tools write them (hand-written samples in tests/data/io/).
#include "io_test_helpers.h"

#include "io/gmsh.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

TEST_CASE("gmsh 4.1: $Entities, parametric node blocks, point elements, unused node") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("gmsh41_square_parametric.msh");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 2);
  REQUIRE(m.n_points() == 9);  // node 10 is unused
  REQUIRE(m.n_elements() == 8);
  REQUIRE(m.n_facets() == 8);
  REQUIRE(m.element_tags == std::vector<int>(8, 100));
  REQUIRE(m.facet_tags == std::vector<int>{11, 11, 12, 12, 13, 13, 0, 0});
  REQUIRE(m.tag_names == std::map<int, std::string>{{11, "bottom"}, {12, "right"}, {13, "top"}, {100, "domain"}});
  // Parametric coordinates are skipped: node 5 is (0.5, 0, 0), node 9 (0.5, 0.5, 0).
  REQUIRE(m.points[4] == std::array<double, 3>{0.5, 0, 0});
  REQUIRE(m.points[8] == std::array<double, 3>{0.5, 0.5, 0});
  REQUIRE(m.point_file_ids == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9});
  // Element 10 = (1 5 9) on line 73.
  REQUIRE(std::vector<std::int32_t>(m.elements.begin(), m.elements.begin() + 3) == std::vector<std::int32_t>{0, 4, 8});
  REQUIRE(m.element_lines[0] == 73);
  REQUIRE(m.facet_lines[0] == 61);
  REQUIRE(m.point_lines[8] == 53);
  REQUIRE(w.size() == 3);
  REQUIRE(has_warning(w, path + ":59: 1 point elements ignored"));
  REQUIRE(has_warning(w, path + ":54: 1 nodes used by no element dropped (the first is node 10)"));
  REQUIRE(has_warning(w, path + ":70: 2 boundary elements have no physical tag (tag 0)"));
}

TEST_CASE("gmsh 2.2: sparse shuffled 64-bit ids, CRLF, unknown section, $NodeData, point element") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("gmsh22_sparse_crlf.msh");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 2);
  // Used nodes in file order: 42, 1000, 123456789012, 7 (node 5 is unused).
  REQUIRE(m.point_file_ids == std::vector<std::int64_t>{42, 1000, 123456789012, 7});
  REQUIRE(m.points[0] == std::array<double, 3>{0, 1, 0});
  REQUIRE(m.points[2] == std::array<double, 3>{1, 1, 0});
  REQUIRE(m.elements == std::vector<std::int32_t>{1, 3, 2, 1, 2, 0});
  REQUIRE(m.element_tags == std::vector<int>{3, 3});
  REQUIRE(m.facets == std::vector<std::int32_t>{1, 3, 3, 2, 2, 0, 0, 1});
  REQUIRE(m.facet_tags == std::vector<int>{1, 2, 0, 1});
  REQUIRE(m.tag_names == std::map<int, std::string>{{1, "wall"}, {2, "inlet"}, {3, "fluid region"}});
  REQUIRE(m.point_fields.size() == 2);
  REQUIRE(m.point_fields[0].name == "temperature");
  REQUIRE(m.point_fields[0].values == std::vector<double>{4.5, 1.5, 3.5, 2.5});
  REQUIRE(m.point_fields[1].name == "velocity");
  REQUIRE(m.point_fields[1].components == 3);  // a 3-vector stays a 3-vector in 2D
  REQUIRE(m.point_fields[1].values == std::vector<double>{4, 0.5, 0, 1, 0, 0, 3, 0, 0, 2, 0, 0});
  REQUIRE(m.element_lines == std::vector<std::int64_t>{28, 29});
  REQUIRE(w.size() == 3);
  REQUIRE(has_warning(w, path + ":23: 1 point elements ignored"));
  REQUIRE(has_warning(w, path + ":17: 1 nodes used by no element dropped"));
  REQUIRE(has_warning(w, path + ":26: 1 boundary elements have no physical tag (tag 0)"));
}

TEST_CASE("gmsh 4.1 tetrahedra: triangles are facets, lines ignored") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("gmsh41_two_tets.msh");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 3);
  REQUIRE(m.n_points() == 5);
  REQUIRE(m.n_elements() == 2);
  REQUIRE(m.element_tags == std::vector<int>{7, 7});
  REQUIRE(m.n_facets() == 6);
  REQUIRE(m.facet_tags == std::vector<int>{1, 1, 1, 0, 0, 0});
  REQUIRE(m.tag_names == std::map<int, std::string>{{1, "outer"}, {7, "solid"}});
  REQUIRE(m.points[4] == std::array<double, 3>{1, 1, 1});
  REQUIRE(has_warning(w, path + ":33: 1 line elements ignored"));
  REQUIRE(has_warning(w, "3 boundary elements have no physical tag (tag 0)"));
}

TEST_CASE("medit 2D with comments and skippable blocks") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("medit_square.mesh");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 2);
  REQUIRE(m.n_points() == 5);
  REQUIRE(m.points[4] == std::array<double, 3>{0.5, 0.5, 0});
  REQUIRE(m.elements == std::vector<std::int32_t>{0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4});
  REQUIRE(m.element_tags == std::vector<int>{3, 3, 4, 4});
  REQUIRE(m.facet_tags == std::vector<int>{10, 20, 10, 0});
  REQUIRE(m.element_lines[0] == 35);
  REQUIRE(m.facet_lines[3] == 27);
  REQUIRE(m.point_lines[0] == 8);
  REQUIRE(w.size() == 1);
  REQUIRE(has_warning(w, path + ":27: 1 boundary elements have no physical tag"));
}

TEST_CASE("medit 3D: Dimension on its own line, version 1, edges ignored, unused vertex dropped") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("medit_tets.mesh");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 3);
  REQUIRE(m.n_points() == 5);
  REQUIRE(m.element_tags == std::vector<int>{1, 2});
  REQUIRE(m.facet_tags == std::vector<int>{1, 1, 2, 2, 2, 2});
  REQUIRE(m.elements == std::vector<std::int32_t>{0, 1, 2, 3, 1, 2, 4, 3});
  REQUIRE(has_warning(w, path + ":14: 1 line elements ignored"));
  REQUIRE(has_warning(w, path + ":11: 1 nodes used by no element dropped (the first is node 6)"));
}

TEST_CASE("vtu in ParaView's style: InformationKey, Float32, comments, FieldData, vertices") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  const std::string path = data_path("paraview_like.vtu");
  const MeshData m = read_mesh(path, w);
  REQUIRE(m.dim == 2);
  REQUIRE(m.n_points() == 4);  // point 3 is used only by a line and a vertex
  REQUIRE(m.elements == std::vector<std::int32_t>{0, 1, 3, 1, 2, 3});
  REQUIRE(m.element_tags == std::vector<int>{1, 1});
  REQUIRE(m.facets == std::vector<std::int32_t>{0, 1, 1, 2});
  REQUIRE(m.facet_tags == std::vector<int>{2, 2});
  REQUIRE(m.points[3] == std::array<double, 3>{0.5, 0.25, 0});
  REQUIRE(m.point_fields.size() == 1);
  REQUIRE(m.point_fields[0].name == "pressure");
  REQUIRE(m.point_fields[0].values == std::vector<double>{0, 1, 2, 4});
  REQUIRE(m.cell_fields.size() == 1);
  REQUIRE(m.cell_fields[0].name == "quality");
  REQUIRE(m.cell_fields[0].values == std::vector<double>{0.5, 0.25});
  REQUIRE(m.element_lines == std::vector<std::int64_t>{41, 41});
  REQUIRE(m.point_lines == std::vector<std::int64_t>{34, 34, 35, 36});
  REQUIRE(has_warning(w, "2 point elements ignored"));
  REQUIRE(has_warning(w, path + ":42: 1 boundary elements use nodes of no triangle and are ignored"));
  REQUIRE(has_warning(w, "1 nodes used by no element dropped (the first is node 3)"));
}

TEST_CASE("meshio-style .vtu: gmsh:physical cell data gives the tags") {
  FloatingPointTrap trap;
  const std::string text = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
<UnstructuredGrid>
<Piece NumberOfPoints="3" NumberOfCells="2">
<Points>
<DataArray type="Float64" NumberOfComponents="3" format="ascii">
0.0 0.0 0.0
1.0 0.0 0.0
0.0 1.0 0.0
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">
0 1 0 1 2
</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">
2 5
</DataArray>
<DataArray type="Int64" Name="types" format="ascii">
3 5
</DataArray>
</Cells>
<CellData>
<DataArray type="Int32" Name="gmsh:physical" format="ascii">
4 9
</DataArray>
</CellData>
</Piece>
</UnstructuredGrid>
</VTKFile>
)";
  TempDir dir;
  std::vector<std::string> w;
  const MeshData m = read_mesh(dir.write("meshio.vtu", text), w);
  REQUIRE(m.element_tags == std::vector<int>{9});
  REQUIRE(m.facet_tags == std::vector<int>{4});
  REQUIRE(m.cell_fields.empty());
  REQUIRE(w.empty());
}

TEST_CASE("gmsh 4.1 without $Entities: tags are 0") {
  FloatingPointTrap trap;
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  std::vector<std::string> w;
  const MeshData m = read_gmsh(text, "noent.msh", w);
  REQUIRE(m.element_tags == std::vector<int>{0});
  REQUIRE(w.empty());
}

TEST_CASE("a physical tag named in both the element and the facet dimension keeps the facet name") {
  FloatingPointTrap trap;
  const std::string text =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 1 \"domain\"\n1 1 \"wall\"\n$EndPhysicalNames\n"
      "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n2\n1 1 2 1 1 1 2\n2 2 2 1 1 1 2 3\n$EndElements\n";
  std::vector<std::string> w;
  const MeshData m = read_gmsh(text, "clash.msh", w);
  REQUIRE(m.tag_names == std::map<int, std::string>{{1, "wall"}});
  REQUIRE(has_warning(w, "clash.msh:7: physical tag 1 is named both 'domain' and 'wall'; keeping 'wall'"));
}

TEST_CASE("$NodeData seen twice keeps the last, missing nodes get 0 with a warning") {
  FloatingPointTrap trap;
  const std::string text =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
      "$Elements\n1\n1 2 0 1 2 3\n$EndElements\n"
      "$NodeData\n1\n\"u\"\n1\n0.0\n3\n0\n1\n3\n1 1\n2 2\n3 3\n$EndNodeData\n"
      "$NodeData\n1\n\"u\"\n1\n1.0\n3\n1\n1\n2\n1 10\n3 30\n$EndNodeData\n";
  std::vector<std::string> w;
  const MeshData m = read_gmsh(text, "nd.msh", w);
  REQUIRE(m.point_fields.size() == 1);
  REQUIRE(m.point_fields[0].values == std::vector<double>{10, 0, 30});
  REQUIRE(has_warning(w, "nd.msh:27: node field 'u' has no value at 1 nodes (set to 0)"));
  REQUIRE(has_warning(w, "nd.msh:27: node field 'u' appears more than once"));
}

TEST_CASE("$NodeData listing fewer than half of the used nodes is ignored") {
  FloatingPointTrap trap;
  const std::string text =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
      "$Elements\n1\n1 2 0 1 2 3\n$EndElements\n"
      "$NodeData\n1\n\"u\"\n1\n0.0\n3\n0\n1\n1\n2 5\n$EndNodeData\n";
  std::vector<std::string> w;
  const MeshData m = read_gmsh(text, "nd.msh", w);
  REQUIRE(m.point_fields.empty());
  REQUIRE(has_warning(w, "nd.msh:14: node field 'u' has values at only 1 of the 3 nodes; ignored"));
}

TEST_CASE("huge sparse node ids do not allocate by the largest id") {
  FloatingPointTrap trap;
  const std::string text =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n9000000000000000000 0 0 0\n3 1 0 0\n77 0 1 0\n$EndNodes\n"
      "$Elements\n1\n5 2 1 4 77 9000000000000000000 3\n$EndElements\n";
  std::vector<std::string> w;
  const MeshData m = read_gmsh(text, "sparse.msh", w);
  REQUIRE(m.elements == std::vector<std::int32_t>{2, 0, 1});
  REQUIRE(m.point_file_ids[0] == 9000000000000000000LL);
}

TEST_CASE("CRLF line endings and a UTF-8 byte-order mark read like LF files in every format") {
  FloatingPointTrap trap;
  TempDir dir;
  for (const char* name : {"gmsh41_square_parametric.msh", "gmsh41_two_tets.msh", "medit_square.mesh", "medit_tets.mesh",
                           "paraview_like.vtu"}) {
    const std::string lf = slurp(data_path(name));
    std::string crlf = "\xEF\xBB\xBF";
    for (char c : lf) {
      if (c == '\n') crlf += '\r';
      crlf += c;
    }
    std::vector<std::string> w1, w2;
    const MeshData a = read_mesh(data_path(name), w1);
    const MeshData b = read_mesh(dir.write(name, crlf), w2);
    INFO(name);
    require_same_geometry(a, b);
    require_same_point_fields(a, b);
    require_same_cell_fields(a, b);
    REQUIRE(a.tag_names == b.tag_names);
    REQUIRE(a.element_lines == b.element_lines);
    REQUIRE(a.point_lines == b.point_lines);
    REQUIRE(w1.size() == w2.size());
  }
}
