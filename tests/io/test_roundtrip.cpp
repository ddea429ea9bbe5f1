// Round trips through every format: exact doubles, tags, names, fields; write(read(write(x))) == write(x).
#include "io_test_helpers.h"

#include "io/gmsh.h"
#include "io/medit.h"
#include "io/vtu.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

struct Case {
  const char* file;
  WriteOptions options;
  bool names, point_fields, cell_fields;
};

const Case cases[] = {
    {"m41.msh", WriteOptions{}, true, true, true},
    {"m22.msh", WriteOptions{true}, true, true, true},
    {"b41.msh", WriteOptions{false, Encoding::Binary}, true, true, true},
    {"b22.msh", WriteOptions{true, Encoding::Binary}, true, true, true},
    {"m.vtu", WriteOptions{}, true, true, true},
    {"b.vtu", WriteOptions{false, Encoding::Binary}, true, true, true},
    {"m.mesh", WriteOptions{}, true, false, false},
};

void round_trip(const MeshData& original) {
  TempDir dir;
  for (const Case& c : cases) {
    SECTION(c.file) {
      const std::string p1 = dir.file(c.file);
      write_mesh(p1, original, c.options);
      std::vector<std::string> warnings;
      const MeshData back = read_mesh(p1, warnings, {});
      INFO("file:\n" << slurp(p1));
      // The only warning allowed: the untagged facet of the 3D mesh.
      for (const std::string& w : warnings) REQUIRE(w.find("1 boundary elements have no physical tag (tag 0)") != std::string::npos);
      require_same_geometry(original, back);
      if (c.names) REQUIRE(back.tag_names == original.tag_names);
      if (c.point_fields) require_same_point_fields(original, back);
      if (c.cell_fields) require_same_cell_fields(original, back);
      REQUIRE(back.element_lines.size() == back.n_elements());
      REQUIRE(back.facet_lines.size() == back.n_facets());
      REQUIRE(back.point_lines.size() == back.n_points());
      REQUIRE(back.source == p1);

      const std::string p2 = dir.file(std::string("again_") + c.file);
      write_mesh(p2, back, c.options);
      REQUIRE(slurp(p1) == slurp(p2));
      // No temporary left behind.
      REQUIRE_FALSE(std::filesystem::exists(p1 + ".tmp"));
    }
  }
}

}  // namespace

TEST_CASE("2D mesh round trips exactly through .msh 4.1, .msh 2.2, .vtu and .mesh") {
  FloatingPointTrap trap;
  round_trip(square_2d());
}

TEST_CASE("3D mesh round trips exactly through .msh 4.1, .msh 2.2, .vtu and .mesh") {
  FloatingPointTrap trap;
  round_trip(two_tets_3d());
}

TEST_CASE("interleaved tags keep the element order (4.1 blocks are runs of equal tags)") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  m.element_tags = {7, 8, 7, 0};
  m.facet_tags = {0, 2, 0, 2};
  m.tag_names.erase(3);
  MeshData q = two_tets_3d();
  q.element_tags = {0, 0};
  for (const MeshData& mesh : {m, q}) {
    for (const Case& c : cases) {
      TempDir dir;
      const std::string p = dir.file(c.file);
      write_mesh(p, mesh, c.options);
      std::vector<std::string> warnings;
      const MeshData back = read_mesh(p, warnings);
      require_same_geometry(mesh, back);
      REQUIRE(has_warning(warnings, "boundary elements have no physical tag (tag 0)"));
    }
  }
}

TEST_CASE("writers are deterministic and in-memory text equals the written file") {
  FloatingPointTrap trap;
  const MeshData m = square_2d();
  REQUIRE(gmsh_text(m, GmshVersion::V41) == gmsh_text(m, GmshVersion::V41));
  REQUIRE(vtu_text(m) == vtu_text(m));
  TempDir dir;
  write_mesh(dir.file("a.msh"), m);
  REQUIRE(slurp(dir.file("a.msh")) == gmsh_text(m, GmshVersion::V41));
  write_mesh(dir.file("a.mesh"), m);
  REQUIRE(slurp(dir.file("a.mesh")) == medit_text(m));
}

TEST_CASE("numbers are written with 17 significant digits") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  const std::string text = medit_text(m);
  REQUIRE(text.find("0.44879895051282759") != std::string::npos);  // pi / 7
  REQUIRE(text.find("1.3333333333333333") != std::string::npos);
  REQUIRE(text.find("Dimension 2") != std::string::npos);
  REQUIRE(vtu_text(m).find(" 0.30000000000000004 ") != std::string::npos);  // 0.1 + 0.2 in a field
  REQUIRE(gmsh_text(m, GmshVersion::V22).find("-1.0000000000000001e-30") != std::string::npos);
}

TEST_CASE("a 2-component point field is written with 3 components and reads back with 3") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  PointField f;
  f.name = "uv";
  f.components = 2;
  for (std::size_t i = 0; i < m.n_points(); ++i) {
    f.values.push_back(double(i) + 0.5);
    f.values.push_back(-double(i));
  }
  m.point_fields = {f};
  for (const char* name : {"f.vtu", "f.msh"}) {
    TempDir dir;
    write_mesh(dir.file(name), m);
    std::vector<std::string> w;
    const MeshData back = read_mesh(dir.file(name), w);
    REQUIRE(back.point_fields.size() == 1);
    REQUIRE(back.point_fields[0].components == 3);
    for (std::size_t i = 0; i < m.n_points(); ++i) {
      REQUIRE(back.point_fields[0].values[3 * i] == f.values[2 * i]);
      REQUIRE(back.point_fields[0].values[3 * i + 1] == f.values[2 * i + 1]);
      REQUIRE(back.point_fields[0].values[3 * i + 2] == 0.0);
    }
  }
}

TEST_CASE("the .vtu writer gives facet cells 0 for cell fields and a tag for every cell") {
  FloatingPointTrap trap;
  const MeshData m = square_2d();
  const std::string text = vtu_text(m);
  REQUIRE(text.find("Name=\"tag\"") != std::string::npos);
  REQUIRE(text.find("NumberOfCells=\"8\"") != std::string::npos);
  std::vector<std::string> w;
  const MeshData back = read_vtu(text, "x.vtu", w);
  REQUIRE(back.cell_fields.size() == 1);
  REQUIRE(back.cell_fields[0].values.size() == 4);
}

TEST_CASE("format_from_path") {
  FloatingPointTrap trap;
  REQUIRE(format_from_path("a/b.msh") == MeshFormat::Msh41);
  REQUIRE(format_from_path("B.MSH") == MeshFormat::Msh41);
  REQUIRE(format_from_path("x.vtu") == MeshFormat::Vtu);
  REQUIRE(format_from_path("x.mesh") == MeshFormat::Medit);
  require_input_error([] { format_from_path("x.stl"); }, "x.stl", 0, "unknown mesh file type '.stl'");
  require_input_error([] { format_from_path("dir.msh/x"); }, "dir.msh/x", 0, "unknown mesh file type");
}

TEST_CASE("write_pvd writes a ParaView collection") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string p = dir.file("series.pvd");
  write_pvd(p, {{0.0, "step_0.vtu"}, {0.1, "step_1.vtu"}, {0.25, "a&b.vtu"}});
  const std::string text = slurp(p);
  REQUIRE(text.find("type=\"Collection\"") != std::string::npos);
  REQUIRE(text.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"step_0.vtu\"/>") != std::string::npos);
  REQUIRE(text.find("timestep=\"0.10000000000000001\"") != std::string::npos);
  REQUIRE(text.find("file=\"a&amp;b.vtu\"") != std::string::npos);
  REQUIRE_THROWS(write_pvd(dir.file("bad.pvd"), {{std::nan(""), "x.vtu"}}));
  REQUIRE_FALSE(std::filesystem::exists(dir.file("bad.pvd")));
}
