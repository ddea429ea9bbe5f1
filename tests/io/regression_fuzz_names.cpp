// Regressions found by the fuzzers (scripts/fuzz.sh): names that no writer can write back (a quote,
// a line break or a NUL byte) were accepted by the readers, and the failure surfaced only at write
// time without the input's file and line. The readers now refuse them, naming the line.
#include "common/error.h"
#include "io/gmsh.h"
#include "io/medit.h"
#include "io/vtu.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

using namespace evomesh;

namespace {

const char* const kSquare22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n1\n1 1 right\"\n$EndPhysicalNames\n"
    "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
    "$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("fuzz regression: a quote in a Gmsh physical name is refused with its line", "[io][regression]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  const std::string e = error_of([&] { read_gmsh(kSquare22, "names.msh", warnings); });
  INFO(e);
  CHECK(e.find("names.msh:6:") != std::string::npos);
  CHECK(e.find("quote") != std::string::npos);
}

TEST_CASE("fuzz regression: a quote in a $NodeData name is refused", "[io][regression]") {
  evomesh_test::FloatingPointTrap trap;
  const std::string text = std::string(
                               "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
                               "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
                               "$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n") +
                           "$NodeData\n1\n\"ab\"velocity\"\n1\n0.0\n3\n0\n1\n3\n1 1\n2 2\n3 3\n$EndNodeData\n";
  std::vector<std::string> warnings;
  const std::string e = error_of([&] { read_gmsh(text, "field.msh", warnings); });
  CHECK(e.find("field.msh:") != std::string::npos);
}

TEST_CASE("fuzz regression: a line break in a VTU DataArray name is refused", "[io][regression]") {
  evomesh_test::FloatingPointTrap trap;
  const std::string text =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
      "<Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
      "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray>\n"
      "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">5</DataArray></Cells>\n"
      "<PointData><DataArray type=\"Float64\" Name=\"p\nq\" format=\"ascii\">1 2 3</DataArray></PointData>\n"
      "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  std::vector<std::string> warnings;
  const std::string e = error_of([&] { read_vtu(text, "names.vtu", warnings); });
  CHECK(e.find("names.vtu:") != std::string::npos);
  CHECK(e.find("Name") != std::string::npos);
}

// A Medit file whose evomesh-name comment (line 3) names tag 1 with `name`: the reader ignores the
// name with a warning on that line that says `why`, and the mesh writes back.
void check_medit_name_ignored(const std::string& name, const std::string& why) {
  const std::string text = "MeshVersionFormatted 2\nDimension 2\n# evomesh-name 2 1 " + name +
                           "\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 1\nEnd\n";
  std::vector<std::string> warnings;
  const MeshData m = read_medit(text, "names.mesh", warnings);
  CHECK(m.tag_names.count(1) == 0);
  bool warned = false;
  for (const std::string& w : warnings) warned = warned || (w.find("names.mesh:3:") != std::string::npos && w.find(why) != std::string::npos);
  CHECK(warned);
  CHECK_NOTHROW(medit_text(m));
}

TEST_CASE("fuzz regression: a quote in a Medit evomesh-name comment is ignored with a warning, and the mesh writes back", "[io][regression]") {
  evomesh_test::FloatingPointTrap trap;
  // Found by scripts/fuzz.sh medit: the name was read, and no writer could write the result.
  check_medit_name_ignored("a\"b", "quote");
}

TEST_CASE("fuzz regression: a carriage return inside a Medit evomesh-name comment is ignored with a warning, and the mesh writes back", "[io][regression]") {
  evomesh_test::FloatingPointTrap trap;
  // Found by scripts/fuzz.sh medit (2026-12-24): a CR in the middle of the line (only a trailing one
  // is a Windows line end) went into the name, and no writer could write the result.
  check_medit_name_ignored("a\rb", "line break");
}
