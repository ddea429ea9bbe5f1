// Gmsh .msh in every flavour evomesh writes (2.2 / 4.1, ASCII / binary), through gmsh and meshio when
// they are installed, and binary files that lie.
#include "io_test_helpers.h"

#include <cstdio>
#include <cstdlib>
#include <set>

#include "io/gmsh.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

struct Flavour {
  const char* name;
  GmshWriteOptions options;
};

const Flavour flavours[] = {
    {"41_ascii", {GmshVersion::V41, false}},
    {"41_binary", {GmshVersion::V41, true}},
    {"22_ascii", {GmshVersion::V22, false}},
    {"22_binary", {GmshVersion::V22, true}},
};

// The 2D square with regions that interleave and one of tag 0, a 2-component cell field too.
MeshData regions_2d() {
  MeshData m = square_2d();
  m.element_tags = {7, 0, 8, 7};
  m.facet_tags = {1, 0, 2, 1};
  CellField q2;
  q2.name = "gradient";
  q2.components = 3;
  q2.values = {1, 2, 0, -1, 0.25, 0, 1e-300, 3, 0, 0.1 + 0.2, 1.0 / 3.0, 0};
  m.cell_fields.push_back(q2);
  return m;
}

MeshData regions_3d() {
  MeshData m = two_tets_3d();
  m.element_tags = {0, 6};
  CellField q;
  q.name = "volume";
  q.components = 1;
  q.values = {1.0 / 6.0, 0.1 + 0.2};
  m.cell_fields = {q};
  return m;
}

void require_same_ascii(double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", a);
  REQUIRE(same_bits(std::strtod(buf, nullptr), b));
}

void require_same(const MeshData& a, const MeshData& b, bool binary) {
  REQUIRE(a.dim == b.dim);
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      if (binary) REQUIRE(same_bits(a.points[i][k], b.points[i][k]));
      else require_same_ascii(a.points[i][k], b.points[i][k]);
    }
  REQUIRE(a.elements == b.elements);
  REQUIRE(a.element_tags == b.element_tags);
  REQUIRE(a.facets == b.facets);
  REQUIRE(a.facet_tags == b.facet_tags);
  REQUIRE(a.tag_names == b.tag_names);
  require_same_point_fields(a, b);
  REQUIRE(a.cell_fields.size() == b.cell_fields.size());
  for (std::size_t f = 0; f < a.cell_fields.size(); ++f) {
    REQUIRE(a.cell_fields[f].name == b.cell_fields[f].name);
    REQUIRE(a.cell_fields[f].components == b.cell_fields[f].components);
    REQUIRE(a.cell_fields[f].values == b.cell_fields[f].values);
  }
}

bool have_gmsh() { return std::system("gmsh --version > /dev/null 2>&1") == 0; }
bool have_meshio() { return std::system("/usr/bin/python3 -c 'import meshio' > /dev/null 2>&1") == 0; }

MeshData read_back(const std::string& path, std::vector<std::string>& w) { return read_gmsh_file(path, w); }

}  // namespace

TEST_CASE("gmsh: 2D and 3D meshes round trip through 2.2 and 4.1, ASCII and binary", "[gmsh]") {
  FloatingPointTrap trap;
  for (const MeshData& m : {regions_2d(), regions_3d()}) {
    for (const Flavour& f : flavours) {
      INFO(f.name << " dim " << m.dim);
      TempDir dir;
      const std::string p = dir.file(std::string(f.name) + ".msh");
      write_gmsh(p, m, f.options);
      REQUIRE(slurp(p) == gmsh_text(m, f.options, p));
      std::vector<std::string> w;
      const MeshData back = read_back(p, w);
      require_same(m, back, f.options.binary);
      // Written again: the same bytes.
      REQUIRE(gmsh_text(back, f.options, p) == slurp(p));
    }
  }
}

TEST_CASE("gmsh 4.1 writer: one entity and one element block per (dimension, tag)", "[gmsh]") {
  FloatingPointTrap trap;
  const std::string text = gmsh_text(regions_2d(), GmshWriteOptions{});
  // 3 facet tags (0, 1, 2) and 3 element tags (0, 7, 8): 6 blocks for 8 cells.
  REQUIRE(text.find("$Entities\n0 3 3 0\n") != std::string::npos);
  REQUIRE(text.find("$Elements\n6 8 1 8\n") != std::string::npos);
  // Tag 0 gets the physical tag 0 once another entity has one (meshio needs it).
  REQUIRE(text.find("1 0 0\n") != std::string::npos);
  // Names at the dimension where the tag is used.
  REQUIRE(text.find("1 1 \"wall\"") != std::string::npos);
  REQUIRE(text.find("2 7 \"left half\"") != std::string::npos);
  MeshData untagged = regions_2d();
  untagged.element_tags.assign(4, 0);
  untagged.facet_tags.assign(4, 0);
  untagged.tag_names.clear();
  const std::string t0 = gmsh_text(untagged, GmshWriteOptions{});
  REQUIRE(t0.find("$Entities\n0 1 1 0\n") != std::string::npos);
  REQUIRE(t0.find(" 0 0\n$EndEntities") != std::string::npos);  // no physical tag
}

TEST_CASE("gmsh: a 2-component cell field is written with 3 components", "[gmsh]") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  m.cell_fields[0].components = 2;
  m.cell_fields[0].values = {1, 2, 3, 4, 5, 6, 7, 8};
  for (const Flavour& f : flavours) {
    std::vector<std::string> w;
    const MeshData back = read_gmsh(gmsh_text(m, f.options), "x.msh", w);
    REQUIRE(back.cell_fields.size() == 1);
    REQUIRE(back.cell_fields[0].components == 3);
    REQUIRE(back.cell_fields[0].values == std::vector<double>{1, 2, 0, 3, 4, 0, 5, 6, 0, 7, 8, 0});
  }
}

TEST_CASE("gmsh: $Nodes declaring more nodes than its blocks hold (gmsh 4.8) is a warning", "[gmsh]") {
  FloatingPointTrap trap;
  MeshData m = square_2d();
  m.element_tags.assign(4, 7);  // one element entity: one node block
  std::string text = gmsh_text(m, GmshVersion::V41);
  const std::string from = "$Nodes\n1 5 1 5\n", to = "$Nodes\n1 10 1 5\n";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), to);
  std::vector<std::string> w;
  REQUIRE(read_gmsh(text, "x.msh", w).n_points() == 5);
  REQUIRE(has_warning(w, "$Nodes declares 10 nodes, the blocks hold 5"));
}

TEST_CASE("gmsh: files re-saved by gmsh read back", "[gmsh][external]") {
  FloatingPointTrap trap;
  if (!have_gmsh()) {
    WARN("gmsh is not on PATH: skipped");
    return;
  }
  for (const MeshData& m : {regions_2d(), regions_3d()}) {
    for (const Flavour& f : flavours) {
      for (const char* target : {"-format msh41", "-format msh41 -bin", "-format msh22", "-format msh22 -bin"}) {
        INFO(f.name << " -> " << target << " dim " << m.dim);
        TempDir dir;
        const std::string in = dir.file("in.msh"), out = dir.file("out.msh");
        write_gmsh(in, m, f.options);
        // 2.2 has no physical tag 0: gmsh drops cells of tag 0 unless told to save all.
        const std::string all = f.options.version == GmshVersion::V22 ? " -save_all" : "";
        const std::string cmd = "gmsh " + in + " -0 -o " + out + " " + target + all + " > " + dir.file("log") + " 2>&1";
        REQUIRE(std::system(cmd.c_str()) == 0);
        std::vector<std::string> w;
        const MeshData back = read_back(out, w);
        REQUIRE(back.n_points() == m.n_points());
        REQUIRE(back.n_elements() == m.n_elements());
        REQUIRE(back.n_facets() == m.n_facets());
        if (!all.empty()) continue;  // gmsh -save_all drops the physical tags
        REQUIRE(std::multiset<int>(back.element_tags.begin(), back.element_tags.end()) ==
                std::multiset<int>(m.element_tags.begin(), m.element_tags.end()));
        REQUIRE(std::multiset<int>(back.facet_tags.begin(), back.facet_tags.end()) ==
                std::multiset<int>(m.facet_tags.begin(), m.facet_tags.end()));
        REQUIRE(back.tag_names == m.tag_names);
        if (std::string(target).find("msh41") != std::string::npos) {
          // gmsh keeps the node and element tags: the 4.1 reader restores evomesh's order.
          REQUIRE(back.elements == m.elements);
          REQUIRE(back.element_tags == m.element_tags);
        }
      }
    }
  }
}

TEST_CASE("gmsh: meshio reads evomesh files and evomesh reads meshio's", "[gmsh][external]") {
  FloatingPointTrap trap;
  if (!have_meshio()) {
    WARN("/usr/bin/python3 cannot import meshio: skipped");
    return;
  }
  TempDir dir;
  const std::string script = dir.write("count.py",
                                       "import sys, meshio\n"
                                       "m = meshio.read(sys.argv[1])\n"
                                       "for b in m.cells: print(b.type, len(b.data))\n"
                                       "s = set()\n"
                                       "for a in m.cell_data.get('gmsh:physical', []): s.update(int(x) for x in a)\n"
                                       "print('physical', ' '.join(str(x) for x in sorted(s)))\n"
                                       "for k, v in m.cell_data.items():\n"
                                       "    if not k.startswith('gmsh:'): print('celldata', k, sum(len(a) for a in v))\n"
                                       "for k, v in m.point_data.items():\n"
                                       "    if not k.startswith('gmsh:'): print('pointdata', k, len(v), float(v.flat[1]))\n"
                                       "try: meshio.write(sys.argv[2], m, file_format='gmsh', binary=True)\n"
                                       "except Exception: pass  # 4.1 needs gmsh:dim_tags, which a 2.2 file lacks\n"
                                       "meshio.write(sys.argv[3], m, file_format='gmsh22', binary=True)\n");
  for (const MeshData& mesh : {regions_2d(), regions_3d()}) {
    for (const Flavour& f : flavours) {
      INFO(f.name << " dim " << mesh.dim);
      // meshio 7.0's binary $ElementData reader wants element tags 1..N in file order, which evomesh's
      // 4.1 files have only when the tags of the facets and of the elements are sorted (see gmsh.h).
      MeshData m = mesh;
      // meshio 7.0's 2.2 reader fails on $ElementData with facets ("Incompatible cell data"): not tried.
      if (f.options.binary || f.options.version == GmshVersion::V22) m.cell_fields.clear();
      const std::string in = dir.file("in.msh"), out41 = dir.file("m41.msh"), out22 = dir.file("m22.msh");
      write_gmsh(in, m, f.options);
      std::remove(out41.c_str());
      const std::string cmd = "/usr/bin/python3 " + script + " " + in + " " + out41 + " " + out22 + " > " +
                              dir.file("out.txt") + " 2> " + dir.file("err.txt");
      const int rc = std::system(cmd.c_str());
      INFO(slurp(dir.file("err.txt")));
      REQUIRE(rc == 0);
      const std::string got = slurp(dir.file("out.txt"));
      INFO(got);
      std::map<std::string, std::size_t> counts;
      std::istringstream lines(got);
      std::string word;
      std::string physical;
      for (std::string line; std::getline(lines, line);) {
        std::istringstream ls(line);
        ls >> word;
        if (word == "physical") {
          physical = line;
        } else if (word != "celldata" && word != "pointdata") {
          std::size_t n;
          ls >> n;
          counts[word] += n;
        }
      }
      const char* elem = m.dim == 2 ? "triangle" : "tetra";
      const char* facet = m.dim == 2 ? "line" : "triangle";
      REQUIRE(counts[elem] == m.n_elements());
      REQUIRE(counts[facet] == m.n_facets());
      std::set<int> tags(m.element_tags.begin(), m.element_tags.end());
      tags.insert(m.facet_tags.begin(), m.facet_tags.end());
      std::string expected = "physical";
      for (int t : tags) expected += " " + std::to_string(t);
      REQUIRE(physical == expected);
      for (const CellField& c : m.cell_fields)
        REQUIRE(got.find("celldata " + c.name + " " + std::to_string(m.n_elements() + m.n_facets())) != std::string::npos);
      for (const PointField& p : m.point_fields) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", p.values[static_cast<std::size_t>(p.components)]);
        INFO(p.name << " " << buf);
        CHECK(got.find("pointdata " + p.name + " " + std::to_string(m.n_points()) + " ") != std::string::npos);
      }
      // meshio's own binary files.
      for (const std::string& p : {out41, out22}) {
        INFO(p);
        if (p == out41 && f.options.version == GmshVersion::V22) continue;
        std::vector<std::string> w;
        MeshData back;
        try {
          back = read_back(p, w);
        } catch (const InputError& e) {
          // meshio 7.0 writes $Entities from the node blocks only, so the facet entities of an evomesh
          // file (whose nodes sit in element entities) are missing: evomesh refuses such a file.
          REQUIRE(p == out41);
          REQUIRE(std::string(e.what()).find("which $Entities does not list") != std::string::npos);
          continue;
        }
        REQUIRE(back.n_points() == m.n_points());
        REQUIRE(back.n_elements() == m.n_elements());
        REQUIRE(back.n_facets() == m.n_facets());
        REQUIRE(std::multiset<int>(back.element_tags.begin(), back.element_tags.end()) ==
                std::multiset<int>(m.element_tags.begin(), m.element_tags.end()));
        REQUIRE(back.point_fields.size() == m.point_fields.size());
      }
    }
  }
}

TEST_CASE("gmsh: truncated and corrupted binary files are InputErrors", "[gmsh]") {
  FloatingPointTrap trap;
  for (const Flavour& f : flavours) {
    if (!f.options.binary) continue;
    for (const MeshData& m : {regions_2d(), regions_3d()}) {
      const std::string good = gmsh_text(m, f.options);
      INFO(f.name << " size " << good.size());
      for (std::size_t n = 0; n < good.size(); n += 7) {
        INFO("truncated at " << n);
        std::vector<std::string> w;
        const std::string_view cut = std::string_view(good).substr(0, n);
        try {
          read_gmsh(cut, "cut.msh", w);
          // Only a cut just after a whole section leaves a valid file.
          const std::size_t last = cut.rfind("\n$");
          REQUIRE(last != std::string_view::npos);
          REQUIRE(cut.substr(last + 1, 4) == "$End");
          REQUIRE(cut.back() != '$');
        } catch (const InputError& e) {
          REQUIRE(std::string(e.what()).rfind("cut.msh", 0) == 0);
        }
      }
      // Every 4-byte word replaced by a huge or a negative count, or one byte flipped: an InputError or a
      // mesh, never a crash.
      for (std::size_t at = 20; at + 4 <= good.size(); at += 3) {
        for (std::uint32_t v : {0xFFFFFFFFu, 0x7FFFFFFFu, 0u, 3u}) {
          std::string bad = good;
          std::memcpy(&bad[at], &v, 4);
          std::vector<std::string> w;
          try {
            read_gmsh(bad, "bad.msh", w);
          } catch (const InputError& e) {
            REQUIRE(std::string(e.what()).rfind("bad.msh", 0) == 0);
          }
        }
      }
    }
    // A wrong endianness check.
    const std::string good = gmsh_text(square_2d(), f.options);
    const std::size_t at = good.find("1 8\n") + 4;
    std::string big = good, wrong = good;
    const unsigned char be[4] = {0, 0, 0, 1}, two[4] = {2, 0, 0, 0};
    std::memcpy(&big[at], be, 4);
    std::memcpy(&wrong[at], two, 4);
    std::vector<std::string> w;
    require_input_error([&] { read_gmsh(big, "be.msh", w); }, "be.msh", 2, "big-endian binary .msh is not supported");
    require_input_error([&] { read_gmsh(wrong, "w.msh", w); }, "w.msh", 2, "bad endianness check");
  }
  // A lying node count in a 4.1 binary $Nodes header.
  std::string text = gmsh_text(square_2d(), GmshWriteOptions{GmshVersion::V41, true});
  const std::size_t at = text.find("$Nodes\n") + 7 + 8;
  const std::uint64_t huge = 1ull << 40;
  std::memcpy(&text[at], &huge, 8);
  std::vector<std::string> w;
  try {
    read_gmsh(text, "lie.msh", w);
    FAIL("no error");
  } catch (const InputError& e) {
    INFO(e.what());
    REQUIRE(std::string(e.what()).find("number of nodes 1099511627776 is absurd") != std::string::npos);
  }
}
