// Issue 27: the readers accept valid files and refuse invalid ones, with bounded memory.
//  - gmsh -part files (one file, $PartitionedEntities, ghost cells) read as the whole mesh;
//  - accepted but invalid: duplicate ids, references to missing items, duplicate XML attributes;
//  - non-regular files (FIFO, device, directory) refused before they are opened for reading;
//  - declared counts bounded by the file's size before anything is allocated;
//  - tiny coordinates: what the supported range accepts round-trips, what it refuses is named.
#include "io_test_helpers.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/gmsh.h"
#include "io/medit.h"
#include "io/mesh_io.h"
#include "io/binary_codec.h"
#include "io/text_reader.h"
#include "io/vtu.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

MeshData read_file(const std::string& path, std::vector<std::string>* warnings = nullptr) {
  std::vector<std::string> w;
  MeshData m = read_mesh(path, w);
  if (warnings) *warnings = w;
  return m;
}

// A cell as the sorted coordinates of its corners, with its tag: independent of node and element
// numbering (a partitioned file numbers neither like the whole one). Coordinates are rounded to
// 1e-12: gmsh writes 16 significant digits in ASCII, the exact bits in binary.
using CellKey = std::pair<std::vector<std::array<double, 3>>, int>;

std::array<double, 3> rounded(const std::array<double, 3>& p) {
  return {std::round(p[0] * 1e12), std::round(p[1] * 1e12), std::round(p[2] * 1e12)};
}

std::vector<CellKey> cell_keys(const MeshData& m, const std::vector<std::int32_t>& cells, const std::vector<int>& tags, int per) {
  std::vector<CellKey> out;
  const std::size_t n = cells.size() / static_cast<std::size_t>(per);
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<std::array<double, 3>> corners;
    for (int k = 0; k < per; ++k) corners.push_back(rounded(m.points[static_cast<std::size_t>(cells[c * static_cast<std::size_t>(per) + static_cast<std::size_t>(k)])]));
    std::sort(corners.begin(), corners.end());
    out.emplace_back(corners, tags.empty() ? 0 : tags[c]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void require_same_mesh(const MeshData& part, const MeshData& whole) {
  REQUIRE(part.dim == whole.dim);
  CHECK(part.n_points() == whole.n_points());
  CHECK(part.n_elements() == whole.n_elements());
  CHECK(part.n_facets() == whole.n_facets());
  std::vector<std::array<double, 3>> a, b;
  for (const auto& p : part.points) a.push_back(rounded(p));
  for (const auto& p : whole.points) b.push_back(rounded(p));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  CHECK(a == b);
  CHECK(cell_keys(part, part.elements, part.element_tags, part.dim + 1) ==
        cell_keys(whole, whole.elements, whole.element_tags, whole.dim + 1));
  CHECK(cell_keys(part, part.facets, part.facet_tags, part.dim) == cell_keys(whole, whole.facets, whole.facet_tags, whole.dim));
  CHECK(part.tag_names == whole.tag_names);
}

void require_error(const std::function<void()>& f, const std::string& file, long line, const std::string& word) {
  require_input_error(f, file, line, word);
}

void gmsh_error(const std::string& text, long line, const std::string& word) {
  require_error([&] { std::vector<std::string> w; read_gmsh(text, "bad.msh", w); }, "bad.msh", line, word);
}
void vtu_error(const std::string& text, long line, const std::string& word) {
  require_error([&] { std::vector<std::string> w; read_vtu(text, "bad.vtu", w); }, "bad.vtu", line, word);
}
void medit_error(const std::string& text, long line, const std::string& word) {
  require_error([&] { std::vector<std::string> w; read_medit(text, "bad.mesh", w); }, "bad.mesh", line, word);
}

const std::string kHeader22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";  // lines 1-3
// 2.2: $Nodes on lines 4-9, $Elements from line 10 (count on 11, records from 12).
std::string msh22(const std::string& elements, const std::string& nodes = "3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n") {
  return kHeader22 + "$Nodes\n" + nodes + "$EndNodes\n$Elements\n" + elements + "$EndElements\n";
}
// 4.1 without $Entities: $Nodes on lines 4-13, $Elements on line 14 (its header 15, blocks from 16).
std::string msh41(const std::string& elements) {
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
         "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n"  // lines 4-9: header, block, tags
         "0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"      // lines 10-13
         "$Elements\n" +
         elements + "$EndElements\n";
}

// A .vtu with one triangle; `piece_extra` goes inside <Piece> after the cells (line 9).
std::string vtu(const std::string& array_attrs = "", const std::string& piece_extra = "", const std::string& conn = "0 1 2") {
  return "<?xml version=\"1.0\"?>\n"                                                                         // 1
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"                                             // 2
         "<UnstructuredGrid>\n"                                                                              // 3
         "<Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"                                                // 4
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\"" + array_attrs + " format=\"ascii\">"  // 5
         "0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
         "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">" + conn + "</DataArray>\n"  // 6
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray>\n"                       // 7
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">5</DataArray></Cells>\n" +               // 8
         piece_extra +                                                                                       // 9
         "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

const std::string kMeditHead = "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n";  // lines 1-7
// Lines 8-10: Edges (1), lines 11-13: Triangles (1); `tail` from line 14, then End.
std::string medit(const std::string& tail) {
  return kMeditHead + "Edges\n1\n1 2 5\nTriangles\n1\n1 2 3 7\n" + tail + "End\n";
}

template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- gmsh -part --------------------------------------------------------------------------------

TEST_CASE("issue 27: gmsh -part files read as the whole mesh (2D and 3D, ASCII and binary, ghosts)", "[io][gmsh][partition]") {
  FloatingPointTrap trap;
  const MeshData square = read_file(data_path("gmsh41_part_square_whole.msh"));
  const MeshData cube = read_file(data_path("gmsh41_part_cube_whole.msh"));
  REQUIRE(square.dim == 2);
  REQUIRE(cube.dim == 3);
  CHECK(square.n_elements() == 14);
  CHECK(cube.n_elements() == 101);
  for (const char* name : {"gmsh41_part_square.msh", "gmsh41_part_square_bin.msh", "gmsh41_part_square_ghosts.msh",
                           "gmsh41_part_square_notopo.msh", "gmsh41_part_square_ghosts_bin.msh"}) {
    INFO(name);
    std::vector<std::string> w;
    const MeshData m = read_file(data_path(name), &w);
    require_same_mesh(m, square);
    CHECK(w.empty());  // no stray partition-boundary lines, no unused nodes
  }
  for (const char* name : {"gmsh41_part_cube.msh", "gmsh41_part_cube_ghosts_bin.msh", "gmsh41_part_cube_physicals.msh"}) {
    INFO(name);
    std::vector<std::string> w;
    const MeshData m = read_file(data_path(name), &w);
    require_same_mesh(m, cube);
    CHECK(w.empty());
  }
}

TEST_CASE("issue 27: partitioned entities that refer to nothing are refused", "[io][gmsh][partition]") {
  FloatingPointTrap trap;
  std::string t = slurp(data_path("gmsh41_part_square.msh"));
  // Partitioned surface 2 (line 39) made a child of surface 5, which $Entities does not list.
  const std::string surface2 = "\n2 2 1 1 2 ";
  const std::size_t at = t.find(surface2);
  REQUIRE(at != std::string::npos);
  std::string bad = t;
  bad.replace(at, surface2.size(), "\n2 2 5 1 2 ");
  require_error([&] { std::vector<std::string> w; read_gmsh(bad, "part.msh", w); }, "part.msh", 0,
                "whose parent entity (dimension 2, tag 5) $Entities does not list");
  // A partitioned entity with the tag of a model entity.
  bad = t;
  bad.replace(at, surface2.size(), "\n1 2 1 1 2 ");
  require_error([&] { std::vector<std::string> w; read_gmsh(bad, "part.msh", w); }, "part.msh", 39,
                "listed in both $Entities and $PartitionedEntities");
  // A parent of lower dimension than the piece.
  bad = t;
  bad.replace(at, surface2.size(), "\n2 1 1 1 2 ");
  require_error([&] { std::vector<std::string> w; read_gmsh(bad, "part.msh", w); }, "part.msh", 39, "parent of lower dimension");
}

// ---- duplicate ids and references to missing items ----------------------------------------------

TEST_CASE("issue 27: duplicate element ids are refused in every Gmsh encoding", "[io][gmsh]") {
  FloatingPointTrap trap;
  // 2.2 ASCII: element 1 twice (lines 12 and 14).
  gmsh_error(msh22("3\n1 1 2 1 1 1 2\n2 2 2 7 1 1 2 3\n1 1 2 1 1 2 3\n"), 14, "duplicate element id 1 (first used on line 12)");
  // The same id in two dimensions, out of order.
  gmsh_error(msh22("3\n5 2 2 7 1 1 2 3\n2 1 2 1 1 2 3\n5 1 2 1 1 1 2\n"), 14, "duplicate element id 5 (first used on line 12)");
  // A point element with a line's id.
  gmsh_error(msh22("3\n1 15 2 0 1 1\n1 1 2 1 1 1 2\n3 2 2 7 1 1 2 3\n"), 13, "duplicate element id 1 (first used on line 12)");
  // 4.1 ASCII, within a block and across blocks.
  gmsh_error(msh41("2 3 1 3\n1 1 1 1\n2 1 2\n2 1 2 2\n1 1 2 3\n2 1 2 3\n"), 20, "duplicate element id 2 (first used on line 17)");
  gmsh_error(msh41("1 2 1 2\n2 1 2 2\n1 1 2 3\n1 1 2 3\n"), 18, "duplicate element id 1 (first used on line 17)");
  // Binary 4.1 and 2.2, from evomesh's own files with one id patched.
  const MeshData m = square_2d();
  for (GmshVersion v : {GmshVersion::V41, GmshVersion::V22}) {
    GmshWriteOptions o;
    o.version = v;
    o.binary = true;
    std::string t = gmsh_text(m, o);
    std::vector<std::string> w;
    REQUIRE_NOTHROW(read_gmsh(t, "ok.msh", w));
    const std::size_t e = t.find("$Elements\n");
    REQUIRE(e != std::string::npos);
    if (v == GmshVersion::V41) {
      // Header: 4 size_t; the facets' block: 3 ints and a size_t, then (id, 2 nodes) size_t each.
      const std::size_t block = e + 10 + 4 * 8 + 3 * 4 + 8;
      std::uint64_t id1 = 0;
      std::memcpy(&id1, &t[block], 8);
      std::memcpy(&t[block + 3 * 8], &id1, 8);  // the second facet gets the first's id
    } else {
      const std::size_t nl = t.find('\n', e + 10);  // the count line
      const std::size_t block = nl + 1 + 3 * 4;     // type, count, tags
      const std::size_t record = 4 * (1 + 2 + 2);   // id, 2 tags, 2 nodes
      std::int32_t id1 = 0;
      std::memcpy(&id1, &t[block], 4);
      std::memcpy(&t[block + record], &id1, 4);
    }
    require_error([&] { read_gmsh(t, "dup.msh", w); }, "dup.msh", 0, "duplicate element id 1");
  }
}

TEST_CASE("issue 27: duplicate node ids and missing nodes are refused in every format", "[io]") {
  FloatingPointTrap trap;
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 3\n", "3\n1 0 0 0\n2 1 0 0\n1 0 1 0\n"), 8, "duplicate node id 1 (first defined on line 6)");
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 4\n"), 12, "element 1 names node 4, which does not exist");
  // 4.1: node 2 twice (ids on lines 6-8), and a triangle naming node 9.
  const std::string dup41 =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n2\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  gmsh_error(dup41, 12, "duplicate node id 2 (first defined on line 11)");
  gmsh_error(msh41("1 1 1 1\n2 1 2 1\n1 1 2 9\n"), 17, "element 1 names node 9, which does not exist");
  vtu_error(vtu("", "", "0 1 3"), 6, "names point 3, which does not exist");
  medit_error(kMeditHead + "Triangles\n1\n1 2 4 0\nEnd\n", 10, "triangle 1 names vertex 4, which does not exist");
}

TEST_CASE("issue 27: Medit blocks that name a missing vertex, edge, triangle or normal are refused", "[io][medit]") {
  FloatingPointTrap trap;
  const MeshData ok = [] {
    std::vector<std::string> w;
    return read_medit(medit("Corners\n3\n1 2 3\nRidges\n1\n1\nRequiredVertices\n1\n3\nRequiredTriangles\n1\n1\n"
                            "RequiredEdges\n1\n1\nNormals\n1\n0 1\nNormalAtVertices\n1\n2 1\n"
                            "NormalAtTriangleVertices\n1\n1 3 1\nTangents\n1\n1 0\nTangentAtVertices\n1\n1 1\n"),
                      "ok.mesh", w);
  }();
  CHECK(ok.n_elements() == 1);
  medit_error(medit("Corners\n2\n1\n4\n"), 17, "Corners 2 names vertex 4, which does not exist (3 in Vertices)");
  medit_error(medit("Corners\n1\n0\n"), 16, "Corners 1 names vertex 0");
  medit_error(medit("RequiredVertices\n1\n9\n"), 16, "RequiredVertices 1 names vertex 9");
  medit_error(medit("Ridges\n1\n2\n"), 16, "Ridges 1 names edge 2, which does not exist (1 in Edges)");
  medit_error(medit("RequiredEdges\n1\n3\n"), 16, "names edge 3");
  medit_error(medit("RequiredTriangles\n1\n2\n"), 16, "names triangle 2");
  medit_error(medit("NormalAtVertices\n1\n1 1\n"), 16, "names normal 1, which does not exist (0 in Normals)");
  medit_error(medit("Normals\n1\n0 1\nNormalAtVertices\n1\n5 1\n"), 19, "NormalAtVertices 1 names vertex 5");
  medit_error(medit("Normals\n1\n0 1\nNormalAtTriangleVertices\n1\n1 4 1\n"), 19, "triangle vertex 4 (1 to 3)");
  medit_error(medit("Corners\n1\n1.5\n"), 16, "trailing characters in integer '1.5'");
  // A block named before the block it refers to: checked at End, at the line of the largest index.
  medit_error(kMeditHead + "Ridges\n2\n1\n2\nEdges\n1\n1 2 5\nTriangles\n1\n1 2 3 7\nEnd\n", 11,
              "Ridges 2 names edge 2, which does not exist (1 in Edges)");
  medit_error(kMeditHead + "RequiredTriangles\n1\n1\nEnd\n", 10, "names triangle 1, which does not exist (0 in Triangles)");
  // One block of each kind.
  medit_error(medit("Triangles\n1\n1 2 3 7\n"), 14, "second Triangles block");
  medit_error(medit("Edges\n1\n1 2 5\n"), 14, "second Edges block");
}

TEST_CASE("issue 27: duplicate XML attributes and repeated VTU sections are refused", "[io][vtu]") {
  FloatingPointTrap trap;
  std::vector<std::string> w;
  REQUIRE_NOTHROW(read_vtu(vtu(), "ok.vtu", w));
  vtu_error(vtu(" type=\"Float32\""), 5, "attribute type appears twice in <DataArray>");
  vtu_error(vtu(" Name=\"a\" Name=\"b\""), 5, "attribute Name appears twice");
  // In an element the reader does not interpret, and among many attributes (the sorted check).
  vtu_error(vtu("", "<Extra a=\"1\" b=\"2\"\n a=\"3\"/>\n"), 10, "attribute a appears twice in <Extra>");
  std::string many;
  for (int i = 0; i < 40; ++i) many += " k" + std::to_string(i) + "=\"" + std::to_string(i) + "\"";
  vtu_error(vtu("", "<Extra" + many + " k17=\"x\"/>\n"), 9, "attribute k17 appears twice");
  std::string root = vtu();
  root.replace(root.find("version=\"0.1\""), 13, "version=\"0.1\" type=\"PolyData\"");
  vtu_error(root, 2, "attribute type appears twice in <VTKFile>");
  // Sections that may appear once.
  vtu_error(vtu("", "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"),
            9, "a second <Points> in <Piece> (the first is on line 5)");
  vtu_error(vtu("", "<CellData/>\n<CellData/>\n"), 10, "a second <CellData>");
  std::string two = vtu();
  two.replace(two.find("</UnstructuredGrid>"), 0, "<Piece NumberOfPoints=\"0\" NumberOfCells=\"0\"/>\n");
  vtu_error(two, 10, "several <Piece> elements are not supported");
  // An unknown entity is still refused in an element the reader drops.
  vtu_error(vtu("", "<Extra a=\"&bogus;\"/>\n"), 9, "unknown XML entity &bogus;");
}

// ---- files that are not regular ----------------------------------------------------------------

TEST_CASE("issue 27: FIFOs, devices and directories are refused before they are opened", "[io][files]") {
  FloatingPointTrap trap;
  TempDir dir;
  const std::string fifo = dir.file("pipe.msh");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Should the reader ever open the FIFO, a watchdog opens its write end and closes it: the reader
  // then sees an empty file and the test fails instead of hanging.
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(mu);
    if (cv.wait_for(lock, std::chrono::seconds(10), [&] { return done; })) return;
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  });
  const double s = seconds([&] {
    for (const std::string ext : {".msh", ".vtu", ".mesh"}) {
      const std::string p = dir.file("pipe" + ext);
      if (ext != ".msh") REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
      require_error([&] { read_file(p); }, p, 0, "is not a regular file (a FIFO)");
    }
    require_error([&] { std::vector<std::string> w; read_gmsh_file(fifo, w); }, fifo, 0, "is not a regular file (a FIFO)");
    require_error([&] { std::vector<std::string> w; read_vtu_file(dir.file("pipe.vtu"), w); }, dir.file("pipe.vtu"), 0, "a FIFO");
    require_error([&] { std::vector<std::string> w; read_medit_file(dir.file("pipe.mesh"), w); }, dir.file("pipe.mesh"), 0, "a FIFO");
    require_error([&] { read_medit_sol_file(dir.file("pipe.mesh")); }, dir.file("pipe.mesh"), 0, "a FIFO");
  });
  {
    std::lock_guard<std::mutex> lock(mu);
    done = true;
  }
  cv.notify_one();
  watchdog.join();
  CHECK(s < 5);
  // /dev/zero would never end; through a link with a mesh extension, and directly.
  const std::string zero = dir.file("zero.vtu");
  REQUIRE(::symlink("/dev/zero", zero.c_str()) == 0);
  require_error([&] { read_file(zero); }, zero, 0, "is not a regular file (a character device)");
  require_error([&] { std::vector<std::string> w; read_gmsh_file("/dev/zero", w); }, "/dev/zero", 0, "a character device");
  require_error([&] { std::vector<std::string> w; read_vtu_file("/dev/null", w); }, "/dev/null", 0, "a character device");
  std::filesystem::create_directories(dir.file("dir.mesh"));
  require_error([&] { read_file(dir.file("dir.mesh")); }, dir.file("dir.mesh"), 0, "is not a regular file (a directory)");
  require_error([&] { read_text_file(dir.file("dir.mesh")); }, dir.file("dir.mesh"), 0, "a directory");
  // A regular file through a symbolic link reads.
  const std::string target = dir.write("real.msh", msh22("1\n1 2 2 7 1 1 2 3\n"));
  REQUIRE(::symlink(target.c_str(), dir.file("link.msh").c_str()) == 0);
  CHECK(read_file(dir.file("link.msh")).n_elements() == 1);
}

// ---- counts against the file's size -------------------------------------------------------------

TEST_CASE("issue 27: a file that claims 1e9 items in a small body is refused at once", "[io][limits]") {
  FloatingPointTrap trap;
  const double s = seconds([&] {
    gmsh_error(msh22("1000000000\n1 2 2 7 1 1 2 3\n"), 11, "is absurd");
    gmsh_error(kHeader22 + "$Nodes\n1000000000\n1 0 0 0\n$EndNodes\n", 5, "is absurd");
    gmsh_error(msh41("1 1000000000 1 1000000000\n2 1 2 1000000000\n1 1 2 3\n"), 15, "is absurd");
    gmsh_error(msh41("1 1 1 1\n2 1 2 1000000000\n1 1 2 3\n"), 16, "is absurd");
    vtu_error(vtu().replace(vtu().find("NumberOfCells=\"1\""), 17, "NumberOfCells=\"1000000000\""), 4, "is absurd");
    vtu_error(vtu().replace(vtu().find("NumberOfPoints=\"3\""), 18, "NumberOfPoints=\"1000000000\""), 4, "is absurd");
    medit_error(kMeditHead + "Triangles\n1000000000\n1 2 3 0\nEnd\n", 9, "is absurd");
    medit_error("MeshVersionFormatted 2\nDimension 2\nVertices\n1000000000\n0 0 0\nEnd\n", 4, "is absurd");
    medit_error(medit("Corners\n1000000000\n1\n"), 15, "is absurd");
    // Binary Gmsh: a node count of 1e9 before 3 nodes' bytes.
    MeshData m = square_2d();
    GmshWriteOptions o;
    o.binary = true;
    std::string t = gmsh_text(m, o);
    const std::size_t nodes = t.find("$Nodes\n") + 7;
    const std::uint64_t big = 1000000000;
    std::memcpy(&t[nodes + 8], &big, 8);  // numNodes after numEntityBlocks
    require_error([&] { std::vector<std::string> w; read_gmsh(t, "big.msh", w); }, "big.msh", 0, "is absurd");
  });
  CHECK(s < 1);
}

TEST_CASE("issue 27: compressed VTU arrays may not declare more than 32 times the file's size (64 MiB at least)", "[io][vtu][limits]") {
  FloatingPointTrap trap;
  // The connectivity as 128 zlib blocks of 1 MiB of zeros, ~1 kB each: zlib's ratio allows it, the
  // file's size does not (128 MiB declared by a ~150 kB file); refused before anything is inflated.
  const std::vector<unsigned char> zeros(std::size_t(1) << 20, 0);
  const std::string stream = io_detail::zlib_compress(zeros.data(), zeros.size(), 9);
  auto u64 = [](std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); };
  auto file = [&](int blocks) {
    std::string data;
    u64(data, static_cast<std::uint64_t>(blocks));
    u64(data, zeros.size());
    u64(data, 0);
    for (int b = 0; b < blocks; ++b) u64(data, stream.size());
    for (int b = 0; b < blocks; ++b) data += stream;
    std::string t = vtu();
    t.replace(t.find("version=\"0.1\""), 13, "version=\"1.0\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"");
    const std::string conn = "Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>";
    t.replace(t.find(conn), conn.size(), "Name=\"connectivity\" format=\"appended\" offset=\"0\"/>");
    t.replace(t.find("</VTKFile>"), 0, "<AppendedData encoding=\"raw\">_" + data + "</AppendedData>\n");
    return t;
  };
  const std::string big = file(128);
  INFO("file of " << big.size() << " bytes");
  const double s = seconds([&] { vtu_error(big, 4, "the binary arrays declare 134217728 bytes of data, more than evomesh accepts"); });
  CHECK(s < 1);
  // Within the limit the array is decoded, and then its size is what is wrong.
  vtu_error(file(1), 6, "has 262144 values, expected 3");
}

TEST_CASE("issue 27: a 1e6-element XML file of elements the reader does not use is refused fast", "[io][vtu][limits]") {
  FloatingPointTrap trap;
  std::string t = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n";
  t.reserve(t.size() + 4000100);
  for (int i = 0; i < 1000000; ++i) t += "<a/>";
  t += "\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  const double s = seconds([&] { vtu_error(t, 4, "<Piece> has no <Points>"); });
  CHECK(s < 2);
}

// ---- coordinates at the ends of the supported range ---------------------------------------------

TEST_CASE("issue 27: tiny and huge coordinates: the supported range round-trips, outside it is named", "[io][coordinates]") {
  FloatingPointTrap trap;
  TempDir dir;
  // The ends of the range [1e-40, 1e40] (kMinCoordinate is the double nearest 1e-40,
  // 9.9999999999999993e-41) and values inside it, in every format and encoding.
  MeshData m;
  m.dim = 2;
  const double lo = 1e-40;
  m.points = {{0, 0, 0}, {lo, -lo, 0}, {1e40, std::nextafter(lo, 1.0), 0}, {-1e40, 2.5e-40, 0}};
  m.elements = {0, 1, 2, 0, 2, 3};
  for (const char* name : {"t.msh", "t.vtu", "t.mesh"}) {
    for (Encoding e : {Encoding::Ascii, Encoding::Binary}) {
      if (std::string(name) == "t.mesh" && e == Encoding::Binary) continue;
      for (bool msh22 : {false, true}) {
        if (msh22 && std::string(name) != "t.msh") continue;
        INFO(name << " binary " << (e == Encoding::Binary) << " msh22 " << msh22);
        WriteOptions o;
        o.encoding = e;
        o.msh22 = msh22;
        write_mesh(dir.file(name), m, o);
        const MeshData back = read_file(dir.file(name));
        REQUIRE(back.n_points() == m.n_points());
        for (std::size_t i = 0; i < m.points.size(); ++i)
          for (int k = 0; k < 3; ++k) CHECK(same_bits(back.points[i][k], m.points[i][k]));
      }
    }
  }
  // 9.999999999999997e-41 is a normal double (the smallest normal is 2.2e-308) that parses exactly;
  // it is refused because it lies below the range the exact predicates support, and the message
  // says so (not "out of the range of a double").
  double x = 0;
  REQUIRE(TextReader::parse_real("9.999999999999997e-41", x));
  CHECK(x < lo);
  CHECK(std::isnormal(x));
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 3\n", "3\n1 0 0 0\n2 9.999999999999997e-41 0 0\n3 0 1 0\n"), 7,
             "node 2: coordinate 9.999999999999997e-41 outside the supported range [1e-40, 1e40]");
  // True subnormals parse exactly too (std::from_chars has no ERANGE for them), and are refused by
  // the same range check; only what underflows to zero or overflows is out of the range of a double.
  REQUIRE(TextReader::parse_real("4.9406564584124654e-324", x));
  CHECK(x == std::numeric_limits<double>::denorm_min());
  REQUIRE(TextReader::parse_real("1e-310", x));
  CHECK(x == 1e-310);
  medit_error(kMeditHead.substr(0, kMeditHead.find("1 0 0")) + "1e-310 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n", 6,
              "coordinate 1e-310 outside the supported range");
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 3\n", "3\n1 0 0 0\n2 1e309 0 0\n3 0 1 0\n"), 7, "out of the range of a double");
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 3\n", "3\n1 0 0 0\n2 1e-400 0 0\n3 0 1 0\n"), 7, "out of the range of a double");
  gmsh_error(msh22("1\n1 2 2 7 1 1 2 3\n", "3\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n"), 7, "nan");
  vtu_error(vtu().replace(vtu().find("0 0 0 1 0 0"), 11, "0 0 0 inf 0 0"), 5, "inf");
}
