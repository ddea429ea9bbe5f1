// Writers: atomic replacement, nothing left behind on failure, refusal of inconsistent MeshData.
#include "io_test_helpers.h"

#include "io/gmsh.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

TEST_CASE("a failed write leaves no file") {
  FloatingPointTrap trap;
  TempDir dir;
  const MeshData m = square_2d();
  for (const char* name : {"x.msh", "x.vtu", "x.mesh"}) {
    const std::string p = dir.file(std::string("no_such_dir/") + name);
    REQUIRE_THROWS_AS(write_mesh(p, m), InputError);
    try {
      write_mesh(p, m);
    } catch (const InputError& e) {
      REQUIRE(std::string(e.what()).find(p) == 0);
      REQUIRE(std::string(e.what()).find("cannot create") != std::string::npos);
    }
    REQUIRE_FALSE(std::filesystem::exists(p));
    REQUIRE_FALSE(std::filesystem::exists(p + ".tmp"));
  }
  // Renaming over a directory fails: the temporary is removed, the directory stays.
  std::filesystem::create_directories(dir.file("busy.msh/inner"));
  REQUIRE_THROWS_AS(write_mesh(dir.file("busy.msh"), m), InputError);
  REQUIRE_FALSE(std::filesystem::exists(dir.file("busy.msh.tmp")));
  REQUIRE(std::filesystem::is_directory(dir.file("busy.msh")));
}

TEST_CASE("writing replaces an existing file, an inconsistent mesh leaves it untouched") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string p = dir.write("old.msh", "old content");
  write_mesh(p, square_2d());
  REQUIRE(slurp(p).rfind("$MeshFormat\n4.1 0 8\n", 0) == 0);
  write_mesh(p, square_2d(), WriteOptions{true});
  REQUIRE(slurp(p).rfind("$MeshFormat\n2.2 0 8\n", 0) == 0);

  MeshData bad = square_2d();
  bad.elements.push_back(99);
  const std::string before = slurp(p);
  REQUIRE_THROWS_AS(write_mesh(p, bad), std::invalid_argument);
  REQUIRE(slurp(p) == before);
  REQUIRE_FALSE(std::filesystem::exists(p + ".tmp"));
}

TEST_CASE("writers refuse inconsistent MeshData") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string p = dir.file("x.vtu");
  auto refuses = [&](MeshData m, const std::string& word) {
    try {
      write_mesh(p, m);
      FAIL("no exception");
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      REQUIRE(std::string(e.what()).find(word) != std::string::npos);
    }
    REQUIRE_FALSE(std::filesystem::exists(p));
  };
  MeshData m = square_2d();
  m.dim = 4;
  refuses(m, "dim is 4");
  m = square_2d();
  m.elements[3] = 5;
  refuses(m, "an element names point 5");
  m = square_2d();
  m.points[2][2] = 1;
  refuses(m, "has z != 0");
  m = square_2d();
  m.points[0][0] = std::nan("");
  refuses(m, "non-finite coordinate");
  m = square_2d();
  m.point_fields[0].values.pop_back();
  refuses(m, "wrong size");
  m = square_2d();
  m.cell_fields[0].name = "tag";
  refuses(m, "may not be called 'tag'");
  m = square_2d();
  m.tag_names[1] = "say \"hi\"";
  refuses(m, "contains a quote");
  m = square_2d();
  m.elements.clear();
  m.element_tags.clear();
  m.cell_fields.clear();
  refuses(m, "no elements");
}

TEST_CASE("empty tag vectors mean tag 0") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  m.element_tags.clear();
  m.facet_tags.clear();
  m.cell_fields.clear();
  std::vector<std::string> w;
  const MeshData back = read_gmsh(gmsh_text(m, GmshVersion::V41), "x.msh", w);
  REQUIRE(back.element_tags == std::vector<int>(4, 0));
  REQUIRE(back.facet_tags == std::vector<int>(4, 0));
}
