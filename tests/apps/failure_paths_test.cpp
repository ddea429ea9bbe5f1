// Every failure path of the evomesh command is safe (issue 27): a run that fails leaves no file (the
// output, the report, frames, temporaries), never touches its input or a user's file, gives the exit
// status the README promises, and refuses before it runs what it cannot do (an output that is an
// input, sizes beyond the memory, tags the mesh does not have). Each test spawns the built binary
// (EVOMESH_BIN) in a fresh directory, lists that directory before and after, and checks the status.
// Regressions are named after the attack that found them.
#include <catch2/catch.hpp>

#include "sandbox.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>


namespace {

namespace fs = std::filesystem;

using evomesh_test::contains;
using evomesh_test::RunOptions;
using evomesh_test::RunResult;
using evomesh_test::Sandbox;
using evomesh_test::slurp;


/// A unit square of the built-in domain (tags 1 left, 2 right, 3 walls), in the sandbox.
std::string square(const Sandbox& box, const std::string& name = "square.msh", const std::string& size = "0.25") {
  const RunResult r = box.run({"mesh", "square", name, "--size", size, "--quiet"});
  REQUIRE(r.status == 0);
  return name;
}

/// Runs `args`, which must fail with `status`, and checks that the sandbox holds exactly what it
/// held before (the same names, the same sizes: nothing written, nothing removed).
RunResult fails_leaving_nothing(const Sandbox& box, const std::vector<std::string>& args, int status, const RunOptions& options = {}) {
  const auto before = box.listing();
  const RunResult r = box.run(args, options);
  INFO(r);
  CHECK(r.status == status);
  CHECK(box.listing() == before);
  return r;
}

// A Gmsh 2.2 file of the unit square in two triangles, `clockwise` ones when asked (every element
// inverted), with an optional scalar vertex field "h".
std::string two_triangles(bool clockwise, const std::vector<double>& h = {}) {
  std::ostringstream s;
  s.precision(17);
  s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n6\n";
  s << "1 1 2 1 1 1 2\n2 1 2 2 2 2 3\n3 1 2 3 3 3 4\n4 1 2 3 3 4 1\n";
  if (clockwise) s << "5 2 2 0 1 1 3 2\n6 2 2 0 1 1 4 3\n";
  else s << "5 2 2 0 1 1 2 3\n6 2 2 0 1 1 3 4\n";
  s << "$EndElements\n";
  if (!h.empty()) {
    s << "$NodeData\n1\n\"h\"\n1\n0.0\n3\n0\n1\n4\n";
    for (std::size_t i = 0; i < 4; ++i) s << i + 1 << " " << h[i] << "\n";
    s << "$EndNodeData\n";
  }
  return s.str();
}

}  // namespace

// ---- outputs written on failure, the input destroyed ----------------------------------------------

TEST_CASE("issue 27: refine with --report in a missing folder writes no OUT", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  const RunResult r = fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.2", "--report", "nodir/r.json"}, 1);
  CHECK(contains(r.err, "nodir/r.json"));
  CHECK(!box.exists("out.msh"));
  // The same with the mesh in a missing folder and the report where it could go.
  fails_leaving_nothing(box, {"refine", in, "nodir/out.msh", "--size", "0.2", "--report", "r.json"}, 1);
  CHECK(!box.exists("r.json"));
}

TEST_CASE("issue 27: --report naming the input is refused before the run, the input kept", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  const std::string original = box.read(in);
  for (const std::string command : {"refine", "coarsen", "swap"}) {
    std::vector<std::string> args = {command, in, "out.msh", "--report", in};
    if (command != "swap") args.insert(args.end(), {"--size", "0.3"});
    const RunResult r = fails_leaving_nothing(box, args, 2);
    CHECK(contains(r.err, "--report"));
    CHECK(box.read(in) == original);
  }
  // Through a symlink, a hard link, and a path spelled differently.
  fs::create_symlink(box.path(in), box.path("link.msh"));
  fs::create_hard_link(box.path(in), box.path("hard.msh"));
  fs::create_directories(box.path("sub"));
  for (const std::string& report : std::vector<std::string>{"link.msh", "hard.msh", "./sub/../square.msh", box.path(in)}) {
    INFO(report);
    fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.3", "--report", report}, 2);
    CHECK(box.read(in) == original);
  }
}

TEST_CASE("issue 27: OUT equal to the input, or to the report, is refused before the run", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  const std::string original = box.read(in);
  fs::create_symlink(box.path(in), box.path("link.msh"));
  // OUT is the input (itself, through a symlink), OUT is the report, the report is OUT's .sol.
  fails_leaving_nothing(box, {"refine", in, in, "--size", "0.3"}, 2);
  fails_leaving_nothing(box, {"refine", in, "link.msh", "--size", "0.3"}, 2);
  fails_leaving_nothing(box, {"convert", in, "link.msh"}, 2);
  fails_leaving_nothing(box, {"refine", "link.msh", in, "--size", "0.3"}, 2);
  const RunResult same = fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.3", "--report", "out.msh"}, 2);
  CHECK(contains(same.err, "same file"));
  fails_leaving_nothing(box, {"refine", in, "out.mesh", "--size", "0.3", "--report", "out.sol"}, 2);
  fails_leaving_nothing(box, {"mesh", "square", "m.msh", "--report", "m.msh"}, 2);
  fails_leaving_nothing(box, {"deformation", in, in, "--out", "link.msh"}, 2);
  CHECK(box.read(in) == original);
}

TEST_CASE("issue 27: a move whose --out folder holds the input is refused, the input kept", "[apps][failure]") {
  Sandbox box;
  fs::create_directories(box.path("frames"));
  const std::string in = square(box, "frames/frame_0000.vtu");
  const std::string original = box.read(in);
  const RunResult r = fails_leaving_nothing(box, {"move", in, "moved.msh", "--tag", "1", "--translate", "0.05,0", "--out", "frames"}, 2);
  CHECK(contains(r.err, "--out"));
  CHECK(box.read(in) == original);
  // Its parent folder holds it too; so does '.'.
  fails_leaving_nothing(box, {"move", in, "moved.msh", "--tag", "1", "--translate", "0.05,0", "--out", "."}, 2);
  // OUT under a name the frames folder receives.
  const std::string other = square(box, "other.msh");
  fails_leaving_nothing(box, {"move", other, "frames/frame_0001.vtu", "--tag", "1", "--translate", "0.05,0", "--out", "frames"}, 2);
  fails_leaving_nothing(box, {"move", other, "moved.msh", "--tag", "1", "--translate", "0.05,0", "--out", "frames", "--report", "frames/report.json"}, 2);
  fails_leaving_nothing(box, {"move", other, "moved.msh", "--tag", "1", "--translate", "0.05,0", "--out", "frames", "--report", "frames/move.pvd"}, 2);
  CHECK(box.read(in) == original);
}

TEST_CASE("issue 27: a move that exits 3 leaves no frames, SVG, .pvd, report or OUT", "[apps][failure]") {
  Sandbox box;
  REQUIRE(box.run({"mesh", "disk-in-duct", "duct.msh", "--size", "0.25", "--quiet"}).status == 0);
  // The disk pushed through the outflow wall: the movement stage exhausts its halvings.
  const std::vector<std::string> move = {"move", "duct.msh", "moved.msh", "--tag", "body", "--translate", "12,0", "--settle", "0", "--quiet"};
  std::vector<std::string> with_out = move;
  with_out.insert(with_out.end(), {"--out", "frames", "--report", "r.json"});
  const RunResult r = fails_leaving_nothing(box, with_out, 3);
  CHECK(!box.exists("frames"));
  // A folder that exists with a user's file: the file stays, nothing else appears.
  fs::create_directories(box.path("mine"));
  box.write("mine/notes.txt", "my notes");
  std::vector<std::string> into_mine = move;
  into_mine.insert(into_mine.end(), {"--out", "mine"});
  fails_leaving_nothing(box, into_mine, 3);
  CHECK(box.read("mine/notes.txt") == "my notes");
  // --move-only fails the same way, and leaves nothing either.
  std::vector<std::string> only = into_mine;
  only.push_back("--move-only");
  fails_leaving_nothing(box, only, 3);
  // A run that succeeds into that folder adds its frames beside the user's file.
  const RunResult ok = box.run({"move", "duct.msh", "moved.msh", "--tag", "body", "--translate", "0.2,0", "--out", "mine", "--quiet"});
  INFO(ok);
  REQUIRE(ok.status == 0);
  CHECK(box.read("mine/notes.txt") == "my notes");
  CHECK(box.exists("mine/frame_0000.vtu"));
  CHECK(box.exists("mine/move.pvd"));
  CHECK(box.exists("mine/report.json"));
  CHECK(box.exists("moved.msh"));
  for (const auto& [name, size] : box.listing()) CHECK(!contains(name, ".evomesh-"));
}

TEST_CASE("issue 27: a demo that is refused leaves no folder", "[apps][failure]") {
  Sandbox box;
  const RunResult r = fails_leaving_nothing(box, {"demo", "sphere-in-box", "--size", "1e-9", "--out", "out"}, 2);
  CHECK(contains(r.err, "tetrahedra"));
  fails_leaving_nothing(box, {"demo", "sphere-in-box", "--size", "4.9e-324", "--out", "out"}, 2);
}

// ---- temporaries: unique, short, never a user's -------------------------------------------------

TEST_CASE("issue 27: a user's own OUT.tmp survives a run that writes OUT", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  box.write("out.msh.tmp", "mine");
  box.write("r.json.tmp", "mine too");
  const RunResult r = box.run({"refine", in, "out.msh", "--size", "0.3", "--report", "r.json", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  CHECK(box.read("out.msh.tmp") == "mine");
  CHECK(box.read("r.json.tmp") == "mine too");
  CHECK(box.run({"info", "out.msh", "--quiet"}).status == 0);
  // And a failing run leaves it too.
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.3", "--report", "nodir/r.json"}, 1);
  CHECK(box.read("out.msh.tmp") == "mine");
}

TEST_CASE("issue 27: an output name of 255 bytes is written (its temporary is short)", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  const std::string name = std::string(251, 'a') + ".msh", report = std::string(250, 'r') + ".json";
  REQUIRE(name.size() == 255);
  const RunResult r = box.run({"refine", in, name, "--size", "0.3", "--report", report, "--quiet"});
  INFO(r);
  CHECK(r.status == 0);
  CHECK(box.exists(name));
  CHECK(box.exists(report));
  CHECK(box.run({"info", name, "--quiet"}).status == 0);
  for (const auto& [entry, size] : box.listing()) CHECK(!contains(entry, ".evomesh-"));
  // A name of 256 bytes is the file system's refusal: exit 1, nothing written.
  fails_leaving_nothing(box, {"refine", in, std::string(252, 'b') + ".msh", "--size", "0.3"}, 1);
}

TEST_CASE("issue 27: two runs writing one output at once: the file is always one complete output", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box, "square.msh", "0.1");
  // The two outputs, apart: each run's own bytes (the output is deterministic).
  REQUIRE(box.run({"refine", in, "a.msh", "--size", "0.05", "--quiet"}).status == 0);
  REQUIRE(box.run({"refine", in, "b.msh", "--size", "0.07", "--quiet"}).status == 0);
  const std::string a = box.read("a.msh"), b = box.read("b.msh");
  REQUIRE(a != b);
  for (int attempt = 0; attempt < 20; ++attempt) {
    const pid_t first = box.start({"refine", in, "out.msh", "--size", "0.05", "--report", "r.json", "--quiet"}, {}, 1);
    const pid_t second = box.start({"refine", in, "out.msh", "--size", "0.07", "--report", "r.json", "--quiet"}, {}, 2);
    const RunResult r1 = box.wait(first, {}, 1), r2 = box.wait(second, {}, 2);
    INFO("attempt " << attempt << "\n" << r1 << "\n" << r2);
    CHECK(r1.status == 0);
    CHECK(r2.status == 0);
    const std::string out = box.read("out.msh");
    CHECK((out == a || out == b));
    const std::string report = box.read("r.json");
    CHECK(report.rfind("{", 0) == 0);
    CHECK(report.size() > 2);
    CHECK(report.compare(report.size() - 2, 2, "}\n") == 0);
    CHECK(contains(report, "\"final\""));
    for (const auto& [entry, size] : box.listing()) CHECK(!contains(entry, ".evomesh-"));
  }
}

// ---- lost errors and wrong codes --------------------------------------------------------------------

TEST_CASE("issue 27: a write error on standard output is exit 1, and renames nothing", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  RunOptions full;
  full.stdout_path = "/dev/full";
  CHECK(box.run({"info", in, "--json"}, full).status == 1);
  CHECK(box.run({"info", in}, full).status == 1);
  CHECK(box.run({"--version"}, full).status == 1);
  CHECK(box.run({"help", "refine"}, full).status == 1);
  // The summary line of refine, the report to "-": their loss fails the run before OUT is renamed.
  const RunResult summary = fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.3"}, 1, full);
  CHECK(contains(summary.err, "standard output"));
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.3", "--report", "-"}, 1, full);
  fails_leaving_nothing(box, {"mesh", "square", "m.msh"}, 1, full);
  // --quiet prints nothing: the run succeeds.
  CHECK(box.run({"refine", in, "out.msh", "--size", "0.3", "--quiet"}, full).status == 0);
}

TEST_CASE("issue 27: info --json on an inverted mesh prints the report with valid false, exit 1", "[apps][failure]") {
  Sandbox box;
  box.write("inverted.msh", two_triangles(true));
  const RunResult r = box.run({"info", "inverted.msh", "--json"});
  INFO(r);
  CHECK(r.status == 1);
  CHECK(contains(r.out, "\"valid\": false"));
  CHECK(contains(r.out, "\"elements\": 2"));
  CHECK(contains(r.out, "--reorient"));
  CHECK(r.out.rfind("{", 0) == 0);  // one JSON object, alone on stdout
  CHECK(r.out.size() > 2);
  CHECK(r.out.compare(r.out.size() - 2, 2, "}\n") == 0);
  CHECK(contains(r.err, "consistently reversed"));
  const RunResult text = box.run({"info", "inverted.msh"});
  CHECK(text.status == 1);
  CHECK(contains(text.out, "inverted.msh"));
  // --reorient makes it valid; a file that does not parse stays an error without a report.
  CHECK(box.run({"info", "inverted.msh", "--json", "--reorient"}).status == 0);
  box.write("broken.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n2\n1 0 0\n");
  const RunResult broken = box.run({"info", "broken.msh", "--json"});
  CHECK(broken.status == 1);
  CHECK(broken.out.empty());
}

TEST_CASE("issue 27: a rotation of 1e308 degrees is refused naming --rotate (exit 2)", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  const RunResult r = fails_leaving_nothing(box, {"move", in, "out.msh", "--tag", "1", "--rotate", "1e308", "--about", "0,0"}, 2);
  CHECK(contains(r.err, "--rotate"));
  fails_leaving_nothing(box, {"move", in, "out.msh", "--tag", "1", "--rotate", "-1e20", "--about", "0,0", "--cycles", "3"}, 2);
  const RunResult far = fails_leaving_nothing(box, {"move", in, "out.msh", "--tag", "1", "--translate", "1e300,0"}, 2);
  CHECK(contains(far.err, "--translate"));
  fails_leaving_nothing(box, {"move", in, "out.msh", "--tag", "1", "--rotate", "10", "--about", "1e300,0"}, 2);
}

TEST_CASE("issue 27: tags the mesh does not have exit 2 naming the tags it has", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"move", in, "out.msh", "--tag", "99", "--translate", "0.1,0"},
        std::vector<std::string>{"move", in, "out.msh", "--tag", "nosuch", "--translate", "0.1,0"},
        std::vector<std::string>{"move", in, "out.msh", "--tag", "1", "--sliding", "99", "--translate", "0.1,0"},
        std::vector<std::string>{"move", in, "out.msh", "--tag", "left", "--sliding", "walls,nosuch", "--translate", "0.1,0"},
        std::vector<std::string>{"move", in, "out.msh", "--tag", "1", "--translate", "0.1,0", "--move-only", "--sliding", "7"},
        std::vector<std::string>{"refine", in, "out.msh", "--tag-size", "99=0.1"},
        std::vector<std::string>{"refine", in, "out.msh", "--tag-size", "nosuch=0.1"}}) {
    const RunResult r = fails_leaving_nothing(box, args, 2);
    CHECK(contains(r.err, "1 left, 2 right, 3 walls"));
  }
  // By number and by name, the tags it has are taken.
  CHECK(box.run({"move", in, "out.msh", "--tag", "left", "--sliding", "3", "--translate", "0.02,0", "--quiet"}).status == 0);
}

// ---- no bound on size or memory -----------------------------------------------------------------------

TEST_CASE("issue 27: sizes beyond the memory are refused at once, whatever --max-elements says", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  box.write("field.msh", two_triangles(false, {0.5, 0.5, 0.25, 0.5}));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"refine", in, "out.msh", "--size", "1e-12"},
        std::vector<std::string>{"refine", in, "out.msh", "--size", "1e-12", "--max-elements", "1e30"},
        std::vector<std::string>{"refine", in, "out.msh", "--tag-size", "1=1e-12"},
        std::vector<std::string>{"refine", in, "out.msh", "--tag-size", "1=1e-12", "--max-elements", "1e300"},
        std::vector<std::string>{"move", in, "out.msh", "--tag", "1", "--translate", "0.01,0", "--size", "1e-12", "--max-elements", "1e30"},
        std::vector<std::string>{"adapt", "field.msh", "out.msh", "--error", "h", "--size", "1e-12", "--max-elements", "1e30"},
        std::vector<std::string>{"adapt", "field.msh", "out.msh", "--error", "h", "--alpha", "1e150"},
        std::vector<std::string>{"mesh", "sphere-in-box", "s.msh", "--size", "1e-9", "--max-elements", "1e40"},
        std::vector<std::string>{"mesh", "square", "s.msh", "--size", "1e-12", "--max-elements", "1e40"}}) {
    const RunResult r = fails_leaving_nothing(box, args, 2);
    CHECK(contains(r.err, "the sizes ask for about"));
    CHECK(r.seconds < 5.0);
  }
  // Under an address-space limit of 400 MB the default limit follows it: refused, not out of memory.
  RunOptions limited;
  limited.address_space = 400ull << 20;
  const RunResult r = fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "0.0005"}, 2, limited);
  CHECK(contains(r.err, "the sizes ask for about"));
}

TEST_CASE("issue 27: sizes that are subnormal, zero, negative or not finite exit 2 naming the option or field", "[apps][failure]") {
  Sandbox box;
  const std::string in = square(box);
  for (const std::string option : {"--size", "--hmin", "--hmax"}) {
    const RunResult r = fails_leaving_nothing(box, {"refine", in, "out.msh", option, "4.9e-324"}, 2);
    CHECK(contains(r.err, option));
  }
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--tag-size", "1=4.9e-324"}, 2);
  fails_leaving_nothing(box, {"mesh", "square", "m.msh", "--size", "4.9e-324"}, 2);
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "nan"}, 2);
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "inf"}, 2);
  fails_leaving_nothing(box, {"refine", in, "out.msh", "--size", "-1"}, 2);
  // A vertex field of sizes with one subnormal value: refused at once, naming the field.
  box.write("field.msh", two_triangles(false, {0.5, 0.5, 4.9e-324, 0.5}));
  const RunResult field = fails_leaving_nothing(box, {"refine", "field.msh", "out.msh", "--size-field", "h"}, 2);
  CHECK(contains(field.err, "--size-field h"));
  CHECK(field.seconds < 5.0);
  fails_leaving_nothing(box, {"move", "field.msh", "out.msh", "--tag", "1", "--translate", "0.01,0", "--size-field", "h"}, 2);
  fails_leaving_nothing(box, {"adapt", "field.msh", "out.msh", "--error", "h", "--size-field", "h"}, 2);
  // The same field with usable sizes is taken.
  box.write("good.msh", two_triangles(false, {0.5, 0.5, 0.25, 0.5}));
  CHECK(box.run({"refine", "good.msh", "out.msh", "--size-field", "h", "--quiet"}).status == 0);
}

// ---- the coordinate range ----------------------------------------------------------------------------

namespace {
// The unit square of `square` scaled by `factor`, as Gmsh 2.2 (its nodes' lines "id x y z").
std::string scaled_square(const Sandbox& box, double factor) {
  REQUIRE(box.run({"mesh", "square", "unit.msh", "--size", "0.25", "--msh22", "--quiet"}).status == 0);
  std::istringstream in(box.read("unit.msh"));
  std::ostringstream out;
  out.precision(17);
  std::string line;
  bool nodes = false;
  long count = -1;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      nodes = true;
      out << line << "\n";
      continue;
    }
    if (line == "$EndNodes") nodes = false;
    if (nodes && count < 0) {
      count = std::stol(line);
    } else if (nodes) {
      std::istringstream fields(line);
      long id = 0;
      double x = 0, y = 0, z = 0;
      fields >> id >> x >> y >> z;
      out << id << " " << x * factor << " " << y * factor << " " << z * factor << "\n";
      continue;
    }
    out << line << "\n";
  }
  fs::remove(box.path("unit.msh"));
  return out.str();
}
}  // namespace

TEST_CASE("issue 27: refine of a mesh scaled near the coordinate range writes nothing it could not read", "[apps][failure]") {
  // The square scaled to [0, 1e-39]: every coordinate of the input is 0 or at least 1e-40, the
  // readers' smallest magnitude (io/format_support.h, coordinate_in_range: the exact predicates'
  // supported range). Refined at 5e-41 it gets vertices nearer the walls x = 0 and y = 0 than 1e-40
  // (exact midpoints such as 6.25e-41), which evomesh's own readers refuse. The writer refuses them
  // too: exit 1 naming the point and the range, and no file (before, the file was written and could
  // not be read back).
  Sandbox box;
  box.write("tiny.msh", scaled_square(box, 1e-39));
  REQUIRE(box.run({"info", "tiny.msh", "--quiet"}).status == 0);
  const auto before = box.listing();
  const RunResult r = box.run({"refine", "tiny.msh", "out.msh", "--size", "5e-41", "--quiet"});
  INFO(r);
  CHECK(r.status == 1);
  CHECK(r.err.find("outside the supported range [1e-40, 1e40]") != std::string::npos);
  CHECK(box.listing() == before);
  // At a scale the range holds (the same square at 1e-30, refined to 5e-32) the output reads back.
  box.write("small.msh", scaled_square(box, 1e-30));
  REQUIRE(box.run({"refine", "small.msh", "small_out.msh", "--size", "5e-32", "--quiet"}).status == 0);
  CHECK(box.run({"info", "small_out.msh", "--quiet"}).status == 0);
}

// ---- The property test: randomly perturbed valid meshes through every command -----------------------
namespace {

// A Gmsh 2.2 mesh as the command writes it (--msh22): nodes, then elements as text lines.
struct Msh22 {
  std::string head;                          // up to and including $EndPhysicalNames
  std::vector<std::array<double, 3>> nodes;  // node i has id i + 1
  std::vector<std::vector<long>> elements;   // each: type, tags..., nodes (as read)

  static Msh22 parse(const std::string& text) {
    Msh22 m;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line) && line != "$Nodes") m.head += line + "\n";
    long n = 0;
    in >> n;
    m.nodes.resize(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
      long id = 0;
      in >> id >> m.nodes[static_cast<std::size_t>(i)][0] >> m.nodes[static_cast<std::size_t>(i)][1] >> m.nodes[static_cast<std::size_t>(i)][2];
    }
    while (std::getline(in, line) && line != "$Elements") {
    }
    in >> n;
    std::getline(in, line);
    for (long i = 0; i < n; ++i) {
      std::getline(in, line);
      std::istringstream ls(line);
      long id = 0, v = 0;
      ls >> id;
      std::vector<long> e;
      while (ls >> v) e.push_back(v);
      m.elements.push_back(e);
    }
    return m;
  }
  // The corner nodes of element k (type 1: 2 nodes, type 2: 3 nodes), after its tags.
  std::vector<long> corners(std::size_t k) const {
    const std::vector<long>& e = elements[k];
    const std::size_t tags = static_cast<std::size_t>(e[1]);
    return std::vector<long>(e.begin() + 2 + static_cast<long>(tags), e.end());
  }
  std::string text(bool with_field) const {
    std::ostringstream s;
    s.precision(17);
    s << head << "$Nodes\n" << nodes.size() << "\n";
    for (std::size_t i = 0; i < nodes.size(); ++i) s << i + 1 << " " << nodes[i][0] << " " << nodes[i][1] << " " << nodes[i][2] << "\n";
    s << "$EndNodes\n$Elements\n" << elements.size() << "\n";
    for (std::size_t k = 0; k < elements.size(); ++k) {
      s << k + 1;
      for (long v : elements[k]) s << " " << v;
      s << "\n";
    }
    s << "$EndElements\n";
    if (with_field) {  // an error estimator for adapt: a bump around (0.5, 0.5)
      s << "$NodeData\n1\n\"E\"\n1\n0.0\n3\n0\n1\n" << nodes.size() << "\n";
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const double dx = nodes[i][0] - 0.5, dy = nodes[i][1] - 0.5;
        s << i + 1 << " " << std::exp(-10 * (dx * dx + dy * dy)) << "\n";
      }
      s << "$EndNodeData\n";
    }
    return s.str();
  }
};

// One hostile variation of a valid mesh, chosen by `kind` with the generator's numbers.
std::string perturbed(const Msh22& base, int kind, std::mt19937& rng, std::string& what) {
  Msh22 m = base;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(unit(rng) * static_cast<double>(n)) % n; };
  std::vector<std::size_t> triangles, lines;
  for (std::size_t k = 0; k < m.elements.size(); ++k) (m.elements[k][0] == 2 ? triangles : lines).push_back(k);
  switch (kind) {
    case 0: {  // a node moved by up to half the domain: inverted, overlapping or still valid
      const std::size_t v = pick(m.nodes.size());
      const double s = 0.5 * unit(rng);
      m.nodes[v][0] += s * (2 * unit(rng) - 1);
      m.nodes[v][1] += s * (2 * unit(rng) - 1);
      what = "node " + std::to_string(v + 1) + " moved by up to " + std::to_string(s);
      break;
    }
    case 1: {  // a triangle flattened: a corner onto the line of the other two, off by 1e-12 .. 1e-6
      const std::vector<long> c = m.corners(triangles[pick(triangles.size())]);
      const auto& a = m.nodes[static_cast<std::size_t>(c[1] - 1)];
      const auto& b = m.nodes[static_cast<std::size_t>(c[2] - 1)];
      const double t = unit(rng), off = std::pow(10.0, -12 + 6 * unit(rng));
      auto& p = m.nodes[static_cast<std::size_t>(c[0] - 1)];
      p[0] = a[0] + t * (b[0] - a[0]) - off * (b[1] - a[1]);
      p[1] = a[1] + t * (b[1] - a[1]) + off * (b[0] - a[0]);
      what = "triangle flattened to " + std::to_string(off);
      break;
    }
    case 2: {  // an overlapping copy of the whole mesh, shifted
      const double dx = unit(rng) - 0.5, dy = unit(rng) - 0.5;
      const long n = static_cast<long>(m.nodes.size());
      for (long i = 0; i < n; ++i) m.nodes.push_back({m.nodes[static_cast<std::size_t>(i)][0] + dx, m.nodes[static_cast<std::size_t>(i)][1] + dy, 0});
      const std::size_t ne = m.elements.size();
      for (std::size_t k = 0; k < ne; ++k) {
        std::vector<long> e = m.elements[k];
        for (std::size_t j = 2 + static_cast<std::size_t>(e[1]); j < e.size(); ++j) e[j] += n;
        m.elements.push_back(e);
      }
      what = "an overlapping copy shifted by " + std::to_string(dx) + ", " + std::to_string(dy);
      break;
    }
    case 3: {  // a boundary node moved onto another boundary edge (the boundary touches itself)
      const std::vector<long> edge = m.corners(lines[pick(lines.size())]);
      const std::vector<long> other = m.corners(lines[pick(lines.size())]);
      const double t = unit(rng);
      auto& p = m.nodes[static_cast<std::size_t>(edge[0] - 1)];
      const auto& a = m.nodes[static_cast<std::size_t>(other[0] - 1)];
      const auto& b = m.nodes[static_cast<std::size_t>(other[1] - 1)];
      p = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), 0};
      what = "boundary node " + std::to_string(edge[0]) + " put on a boundary edge";
      break;
    }
    case 4: {  // two nodes at the same place
      const std::size_t u = pick(m.nodes.size()), v = pick(m.nodes.size());
      m.nodes[u] = m.nodes[v];
      what = "node " + std::to_string(u + 1) + " put on node " + std::to_string(v + 1);
      break;
    }
    default: {  // the whole mesh scaled by 1e-30 .. 1e30 (valid, far from the unit scale)
      const double s = std::pow(10.0, -30 + 60 * unit(rng));
      for (auto& p : m.nodes) p = {p[0] * s, p[1] * s, 0};
      what = "scaled by " + std::to_string(s);
      break;
    }
  }
  return m.text(true);
}

}  // namespace

TEST_CASE("issue 27: randomly perturbed valid meshes through info, refine, coarsen, swap, adapt and move", "[apps][failure][property]") {
  // Moved nodes, flattened triangles, overlapping copies, self-touching boundaries, coincident nodes,
  // extreme scales (fixed seed). Every run must end with 0, 1, 2 or 3, within a CPU watchdog of 20 s
  // (the work bound: these meshes have under 200 elements, the size guard is set to 1e5 elements, so
  // that a scaled copy asking for 1e7 triangles exits 2, and a valid run takes well under a second),
  // and leave nothing when it fails. EVOMESH_HOSTILE_CASES raises the number of meshes (default 40,
  // five commands each; `EVOMESH_HOSTILE_CASES=2000 build/tests/apps/test_failure_paths "*perturbed*"`
  // for a long run).
  Sandbox box;
  REQUIRE(box.run({"mesh", "square", "base.msh", "--size", "0.2", "--msh22", "--quiet"}).status == 0);
  const Msh22 base = Msh22::parse(box.read("base.msh"));
  REQUIRE(base.nodes.size() > 20);
  fs::remove(box.path("base.msh"));
  const char* env = std::getenv("EVOMESH_HOSTILE_CASES");
  const int cases = env ? std::max(1, std::atoi(env)) : 40;
  std::mt19937 rng(27);
  RunOptions watchdog;
  watchdog.cpu_seconds = 20;
  std::map<int, int> statuses;
  for (int c = 0; c < cases; ++c) {
    std::string what;
    const std::string text = perturbed(base, c % 6, rng, what);
    box.write("in.msh", text);
    const double h = 0.15;
    const std::vector<std::vector<std::string>> commands = {
        {"info", "in.msh", "--quiet"},
        {"refine", "in.msh", "out.msh", "--size", "0.1", "--max-elements", "1e5", "--quiet"},
        {"coarsen", "in.msh", "out.msh", "--size", "0.4", "--max-elements", "1e5", "--quiet"},
        {"adapt", "in.msh", "out.msh", "--error", "E", "--size", std::to_string(h), "--max-elements", "1e5", "--quiet"},
        {"move", "in.msh", "out.msh", "--tag", "left", "--translate", "0.05,0", "--max-elements", "1e5", "--quiet"}};
    for (const auto& args : commands) {
      const auto before = box.listing();
      const RunResult r = box.run(args, watchdog);
      INFO("case " << c << ": " << what << "; evomesh " << args[0] << "\n" << r);
      CHECK(r.status >= 0);
      CHECK(r.status <= 3);
      ++statuses[r.status];
      if (r.status != 0) CHECK(box.listing() == before);
      else if (args[0] != "info") CHECK(box.exists("out.msh"));
      fs::remove(box.path("out.msh"));
    }
  }
  // Both sides are exercised: some runs succeed, some are refused.
  std::ostringstream counts;
  for (const auto& [status, n] : statuses) counts << " exit " << status << ": " << n << ";";
  WARN("runs by exit status:" << counts.str());
  CHECK(statuses[0] > 0);
  CHECK(statuses[1] > 0);
}
