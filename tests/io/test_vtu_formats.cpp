// .vtu in every encoding: ASCII, inline base64, appended raw, each with or without zlib; tag names in
// <FieldData>; cell fields; files from and to meshio; damaged binary data.
#include "io_test_helpers.h"

#include <chrono>
#include <cstdlib>
#include <map>
#include <random>
#include <set>

#include "io/binary_codec.h"
#include "io/vtu.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

struct Variant {
  const char* label;
  VtuWriteOptions options;
};

const Variant variants[] = {
    {"ascii", {VtuEncoding::Ascii, false}},
    {"base64", {VtuEncoding::Base64, false}},
    {"base64+zlib", {VtuEncoding::Base64, true}},
    {"appended", {VtuEncoding::Appended, false}},
    {"appended+zlib", {VtuEncoding::Appended, true}},
};

// The helpers' meshes with more: an untagged region (tag 0), a 2-component and a 3D cell field.
MeshData mesh_2d() {
  MeshData m = square_2d();
  m.element_tags = {7, 0, 8, 8};
  CellField g;
  g.name = "gradient";
  g.components = 2;
  g.values = {1.0 / 3.0, -0.0, 1e-300, 2.5, 0.1 + 0.2, 7, -1e300, 4};
  m.cell_fields.push_back(g);
  return m;
}

MeshData mesh_3d() {
  MeshData m = two_tets_3d();
  m.element_tags = {5, 0};
  m.tag_names[9] = "unused name";
  CellField q;
  q.name = "volume";
  q.values = {1.0 / 6.0, 0.1 + 0.2};
  m.cell_fields = {q};
  return m;
}

MeshData read_text(const std::string& text, std::vector<std::string>& w, const std::string& name = "f.vtu") {
  return read_vtu(text, name, w);
}

void require_round_trip(const MeshData& m) {
  for (const Variant& v : variants) {
    SECTION(v.label) {
      const std::string text = vtu_text(m, v.options);
      std::vector<std::string> w;
      const MeshData back = read_text(text, w);
      for (const std::string& s : w) REQUIRE(s.find("boundary elements have no physical tag (tag 0)") != std::string::npos);
      require_same_geometry(m, back);  // bit-equal coordinates (ASCII's 17 digits round-trip too)
      REQUIRE(back.tag_names == m.tag_names);
      require_same_point_fields(m, back);
      require_same_cell_fields(m, back);
      REQUIRE(back.element_lines.size() == back.n_elements());
      // Written again, the same bytes.
      REQUIRE(vtu_text(back, v.options) == text);
      if (v.options.encoding == VtuEncoding::Base64) REQUIRE(text.find("format=\"binary\"") != std::string::npos);
      if (v.options.encoding == VtuEncoding::Appended) {
        REQUIRE(text.find("<AppendedData encoding=\"raw\">") != std::string::npos);
        REQUIRE(text.find("format=\"appended\"") != std::string::npos);
      }
      if (v.options.encoding != VtuEncoding::Ascii) REQUIRE(text.find("header_type=\"UInt64\"") != std::string::npos);
      REQUIRE((text.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos) ==
              (v.options.compress && v.options.encoding != VtuEncoding::Ascii));
      REQUIRE(text.find("<FieldData>") != std::string::npos);
    }
  }
}

// A structured triangle mesh of 2 * n * n triangles with tagged boundary edges and a field.
MeshData big_mesh(int n) {
  MeshData m;
  m.dim = 2;
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.points.push_back({i / double(n) + 0.01 * std::sin(j * 0.7), j / double(n), 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.elements.insert(m.elements.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.element_tags.insert(m.element_tags.end(), {i < n / 2 ? 1 : 2, i < n / 2 ? 1 : 2});
    }
  for (int i = 0; i < n; ++i) {
    m.facets.insert(m.facets.end(), {id(i, 0), id(i + 1, 0), id(n, i), id(n, i + 1), id(i + 1, n), id(i, n), id(0, i + 1), id(0, i)});
    m.facet_tags.insert(m.facet_tags.end(), {3, 4, 3, 4});
  }
  m.tag_names = {{1, "left"}, {2, "right"}, {3, "wall"}, {4, "inlet"}};
  PointField f;
  f.name = "u";
  for (const auto& p : m.points) f.values.push_back(p[0] * p[1]);
  m.point_fields = {f};
  return m;
}

// Runs a read that must throw an InputError naming the file (and containing `word` if not empty).
void require_refused(const std::string& text, const std::string& word = "") {
  std::vector<std::string> w;
  try {
    read_vtu(text, "bad.vtu", w);
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO("message: " << what);
    REQUIRE(what.rfind("bad.vtu:", 0) == 0);
    if (!word.empty()) REQUIRE(what.find(word) != std::string::npos);
    return;
  }
  FAIL("no InputError (expected '" << word << "')");
}

// Position of the first byte after the '_' of the appended data.
std::size_t appended_start(const std::string& text) {
  const std::size_t a = text.find("<AppendedData");
  REQUIRE(a != std::string::npos);
  return text.find('_', a) + 1;
}

bool have_meshio() { return std::system("/usr/bin/python3 -c 'import meshio' > /dev/null 2>&1") == 0; }

int run_python(const TempDir& dir, const std::string& script, const std::string& args, const std::string& out) {
  const std::string py = dir.write("script.py", script);
  return std::system(("/usr/bin/python3 " + py + " " + args + " > " + out + " 2> " + out + ".err").c_str());
}

}  // namespace

TEST_CASE("2D mesh round trips through every .vtu encoding", "[vtu]") {
  FloatingPointTrap trap;
  require_round_trip(mesh_2d());
}

TEST_CASE("3D mesh round trips through every .vtu encoding", "[vtu]") {
  FloatingPointTrap trap;
  require_round_trip(mesh_3d());
}

TEST_CASE("ASCII .vtu output is the old output, names in FieldData only when there are names", "[vtu]") {
  MeshData m = square_2d();
  REQUIRE(vtu_text(m) == vtu_text(m, VtuWriteOptions{}));
  REQUIRE(vtu_text(m) == vtu_text(m, VtuWriteOptions{VtuEncoding::Ascii, true}));
  REQUIRE(vtu_text(m).find("<DataArray type=\"Int32\" Name=\"left half\" NumberOfTuples=\"2\" format=\"ascii\">") !=
          std::string::npos);
  m.tag_names.clear();
  REQUIRE(vtu_text(m).find("FieldData") == std::string::npos);
  REQUIRE(vtu_text(m, {VtuEncoding::Appended, true}).find("FieldData") == std::string::npos);
}

TEST_CASE("tag names: several tags with one name, a tag on elements and facets", "[vtu]") {
  MeshData m = square_2d();
  m.element_tags = {1, 1, 8, 8};
  m.tag_names = {{1, "wall"}, {2, "same"}, {3, "same"}, {8, ""}};
  for (const Variant& v : variants) {
    std::vector<std::string> w;
    const MeshData back = read_text(vtu_text(m, v.options), w);
    REQUIRE(back.tag_names == m.tag_names);
  }
}

TEST_CASE("binary codec: base64 and zlib round trips, VTK layout", "[vtu]") {
  std::mt19937 rng(7);
  for (std::size_t n : {0u, 1u, 2u, 3u, 4u, 5u, 100u, 40000u, 70000u}) {
    std::string data(n, '\0');
    for (char& c : data) c = static_cast<char>(rng() % (n > 1000 ? 7 : 256));
    std::string b64;
    io_detail::append_base64(b64, data.data(), data.size());
    REQUIRE(b64.size() == (n + 2) / 3 * 4);
    io_detail::Base64ByteSource src(b64);
    std::string back(n, '\0');
    src.read(back.data(), n);
    REQUIRE(back == data);
    REQUIRE(src.at_end());
    for (bool z : {false, true})
      for (int hb : {4, 8}) {
        const std::string enc = io_detail::vtk_encode(data.data(), data.size(), z, hb);
        io_detail::RawByteSource rs(enc);
        const std::vector<unsigned char> dec = io_detail::vtk_decode(rs, z, hb);
        REQUIRE(std::string(dec.begin(), dec.end()) == data);
        REQUIRE(rs.remaining_bound() == 0);
      }
  }
  // Separately padded runs decode as one stream (VTK's header, then its data).
  std::string two;
  io_detail::append_base64(two, "ab", 2);
  io_detail::append_base64(two, "cdef", 4);
  two.insert(4, "\n  ");
  io_detail::Base64ByteSource s2(two);
  char buf[6];
  s2.read(buf, 6);
  REQUIRE(std::string(buf, 6) == "abcdef");
  io_detail::Base64ByteSource bad("QU*B");
  REQUIRE_THROWS_AS(bad.read(buf, 3), io_detail::CodecError);
}

TEST_CASE("appended base64 data (ParaView's 'encode appended data'), UInt32 headers", "[vtu]") {
  FloatingPointTrap trap;
  for (bool z : {false, true}) {
    std::string appended;
    auto array = [&](const std::string& xml_head, const std::string& bytes) {
      std::string header, body;
      io_detail::vtk_encode_parts(bytes.data(), bytes.size(), z, 4, header, body);
      const std::string r = xml_head + " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\"/>\n";
      io_detail::append_base64(appended, header.data(), header.size());
      io_detail::append_base64(appended, body.data(), body.size());
      return r;
    };
    auto bytes_of = [](const auto& v) {
      return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
    const std::vector<float> pts = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<std::int32_t> conn = {0, 1, 2, 0, 1}, off = {3, 5}, tag = {4, 9};
    const std::vector<std::uint8_t> types = {5, 3};
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\"";
    if (z) text += " compressor=\"vtkZLibDataCompressor\"";
    text += ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"3\" NumberOfCells=\"2\">\n<Points>\n";
    text += array("<DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\"", bytes_of(pts));
    text += "</Points>\n<Cells>\n";
    text += array("<DataArray type=\"Int32\" Name=\"connectivity\"", bytes_of(conn));
    text += array("<DataArray type=\"Int32\" Name=\"offsets\"", bytes_of(off));
    text += array("<DataArray type=\"UInt8\" Name=\"types\"", bytes_of(types));
    text += "</Cells>\n<CellData>\n";
    text += array("<DataArray type=\"Int32\" Name=\"tag\"", bytes_of(tag));
    text += "</CellData>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"base64\">\n_" + appended +
            "\n</AppendedData>\n</VTKFile>\n";
    std::vector<std::string> w;
    const MeshData m = read_vtu(text, "b64.vtu", w);
    REQUIRE(m.n_elements() == 1);
    REQUIRE(m.element_tags == std::vector<int>{4});
    REQUIRE(m.facet_tags == std::vector<int>{9});
    REQUIRE(m.points[2] == std::array<double, 3>{0, 1, 0});
    std::string bad = text;
    bad[bad.find('_', bad.find("<AppendedData")) + 3] = '!';
    require_input_error([&] { read_vtu(bad, "b64.vtu", w); }, "b64.vtu", 6, "invalid base64");
  }
}

TEST_CASE("damaged binary .vtu files are refused with an InputError naming the file", "[vtu]") {
  FloatingPointTrap trap;
  const MeshData m = mesh_2d();
  // Truncation at many offsets, every binary variant.
  for (const Variant& v : variants) {
    if (v.options.encoding == VtuEncoding::Ascii) continue;
    INFO(v.label);
    const std::string text = vtu_text(m, v.options);
    for (std::size_t n = 0; n + 1 < text.size(); n += 1 + n / 50) require_refused(text.substr(0, n));
  }
  SECTION("appended raw, uncompressed") {
    const std::string text = vtu_text(m, {VtuEncoding::Appended, false});
    const std::size_t d = appended_start(text);
    std::string t = text;
    t[d + 5] = '\x7f';  // the first array's header claims far more bytes than present
    require_refused(t, "claims");
    require_refused(t, "DataArray 'types'");
    t = text;
    const std::size_t off = t.find("offset=\"0\"");
    t.replace(off, 10, "offset=\"99999999\"");
    require_refused(t, "past the end of the appended data");
    t = text;
    // The offsets array placed on the connectivity's data: overlapping extents.
    const std::size_t c = t.find("Name=\"connectivity\" format=\"appended\" offset=\"");
    const std::size_t cv = c + std::strlen("Name=\"connectivity\" format=\"appended\" offset=\"");
    const std::string conn_off = t.substr(cv, t.find('"', cv) - cv);
    const std::size_t o = t.find("Name=\"types\" format=\"appended\" offset=\"") + std::strlen("Name=\"types\" format=\"appended\" offset=\"");
    t.replace(o, t.find('"', o) - o, conn_off);
    require_refused(t, "overlaps");
    t = text;
    t.replace(t.find("LittleEndian"), 12, "BigEndian");
    require_refused(t, "BigEndian");
    t = text;
    t.replace(t.find("header_type=\"UInt64\""), 20, "header_type=\"UInt32\"");
    require_refused(t);
  }
  SECTION("appended raw, compressed") {
    const std::string text = vtu_text(m, {VtuEncoding::Appended, true});
    const std::size_t d = appended_start(text);
    std::string t = text;
    t[d + 4 * 8 + 3] ^= 0x55;  // inside the first zlib stream
    require_refused(t, "DataArray 'types'");
    t = text;
    t[d] = 9;  // 9 blocks claimed, 1 present
    require_refused(t);
    t = text;
    t[d + 2 * 8] = 0x70;  // the last block claims 112 bytes; it inflates to 16
    require_refused(t);
    t = text;
    t[d + 8 + 1] = 0;  // block size 0
    require_refused(t);
    t = text;
    t[d + 3 * 8] = 1;  // one compressed byte: a truncated stream
    require_refused(t, "zlib");
    t = text;
    t[d + 8 + 2] = 0x7f;  // 8 MB from a few compressed bytes
    t[d + 2 * 8 + 2] = 0x7f;
    require_refused(t, "more than zlib can produce");
    t = text;
    t.replace(t.find("vtkZLibDataCompressor"), 21, "vtkLZ4DataCompressor");
    require_refused(t, "vtkLZ4DataCompressor");
  }
  SECTION("base64") {
    for (bool z : {false, true}) {
      const std::string text = vtu_text(m, {VtuEncoding::Base64, z});
      const std::size_t p = text.find("Name=\"Points\"");
      const std::size_t data = text.find('>', p) + 1;
      const std::size_t first = text.find_first_not_of(" \n", data);
      std::string t = text;
      t[first + 20] = '*';
      require_refused(t, "invalid base64: '*'");
      require_refused(t, "DataArray 'Points'");
      t = text;
      t.erase(first + 16, 4);  // four characters fewer: truncated data
      require_refused(t, "DataArray 'Points'");
      t = text;
      t.insert(first + 8, "AAAA");  // more characters: a lying size
      require_refused(t, "DataArray 'Points'");
    }
  }
  SECTION("random damage never crashes") {
    std::mt19937 rng(99);
    for (const Variant& v : variants) {
      const std::string text = vtu_text(m, v.options);
      for (int trial = 0; trial < 300; ++trial) {
        std::string t = text;
        for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n; ++k) {
          const std::size_t at = rng() % t.size();
          if (rng() % 2) t[at] = static_cast<char>(rng());
          else t.erase(at, 1 + rng() % 8);
        }
        std::vector<std::string> w;
        try {
          read_vtu(t, "f.vtu", w);
        } catch (const InputError&) {
        }
      }
    }
  }
}

TEST_CASE("a 1e5-triangle mesh written appended + zlib takes at most a quarter of the ASCII size", "[vtu]") {
  const MeshData m = big_mesh(224);  // 100352 triangles
  const std::string ascii = vtu_text(m);
  const std::string b64 = vtu_text(m, {VtuEncoding::Base64, false});
  const std::string b64z = vtu_text(m, {VtuEncoding::Base64, true});
  const std::string app = vtu_text(m, {VtuEncoding::Appended, false});
  const std::string appz = vtu_text(m, {VtuEncoding::Appended, true});
  WARN("1e5 triangles: ascii " << ascii.size() << " B, base64 " << b64.size() << ", base64+zlib " << b64z.size()
                               << ", appended " << app.size() << ", appended+zlib " << appz.size());
  REQUIRE(appz.size() * 4 <= ascii.size());
  for (const std::string* t : {&ascii, &b64z, &appz}) {
    std::vector<std::string> w;
    const auto t0 = std::chrono::steady_clock::now();
    const MeshData back = read_vtu(*t, "big.vtu", w);
    const auto t1 = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    WARN("read " << t->size() << " B in " << ms << " ms");
    REQUIRE(back.n_elements() == m.n_elements());
    require_same_geometry(m, back);
  }
}

TEST_CASE("meshio reads every evomesh encoding", "[vtu][meshio]") {
  if (!have_meshio()) {
    WARN("/usr/bin/python3 cannot import meshio: skipped");
    return;
  }
  const std::string script = R"(import sys, warnings
warnings.simplefilter("ignore")
import meshio
m = meshio.read(sys.argv[1])
for c in m.cells:
    print("cells", c.type, len(c.data))
print("points", len(m.points))
print("point_data", *sorted(m.point_data))
print("cell_data", *sorted(m.cell_data))
print("field_data", *sorted(k.replace(" ", "_") for k in m.field_data))
)";
  TempDir dir;
  for (const MeshData& m : {mesh_2d(), mesh_3d()}) {
    for (const Variant& v : variants) {
      INFO(v.label << ", dim " << m.dim);
      const std::string p = dir.file(std::string(v.label) + ".vtu");
      write_vtu(p, m, v.options);
      const std::string out = dir.file("out.txt");
      const int rc = run_python(dir, script, p, out);
      INFO("meshio said:\n" << slurp(out) << slurp(out + ".err"));
      REQUIRE(rc == 0);
      std::map<std::string, std::size_t> cells;
      std::istringstream in(slurp(out));
      std::string line, points_line, pd_line, cd_line, fd_line;
      while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "cells") {
          std::string type;
          std::size_t n = 0;
          ls >> type >> n;
          cells[type] += n;
        } else if (key == "points") points_line = line;
        else if (key == "point_data") pd_line = line;
        else if (key == "cell_data") cd_line = line;
        else if (key == "field_data") fd_line = line;
      }
      const char* elem = m.dim == 2 ? "triangle" : "tetra";
      const char* facet = m.dim == 2 ? "line" : "triangle";
      REQUIRE(cells[elem] == m.n_elements());
      REQUIRE(cells[facet] == m.n_facets());
      REQUIRE(points_line == "points " + std::to_string(m.n_points()));
      std::set<std::string> pd, cd, fd;
      for (const auto& f : m.point_fields) pd.insert(f.name);
      cd.insert("tag");
      for (const auto& f : m.cell_fields) cd.insert(f.name);
      std::set<std::string> names;
      for (const auto& [tag, name] : m.tag_names) {
        std::string n = name;
        for (char& c : n)
          if (c == ' ') c = '_';
        names.insert(n);
      }
      auto join = [](const char* key, const std::set<std::string>& s) {
        std::string r = key;
        for (const std::string& x : s) r += " " + x;
        return r;
      };
      REQUIRE(pd_line == join("point_data", pd));
      REQUIRE(cd_line == join("cell_data", cd));
      REQUIRE(fd_line == join("field_data", names));
    }
  }
}

TEST_CASE("evomesh reads what meshio writes: binary + zlib, ascii, binary uncompressed", "[vtu][meshio]") {
  if (!have_meshio()) {
    WARN("/usr/bin/python3 cannot import meshio: skipped");
    return;
  }
  const std::string script = R"(import sys, warnings
warnings.simplefilter("ignore")
import numpy as np
import meshio
points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 0.0]])
tri = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
lines = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
m = meshio.Mesh(points, [("triangle", tri), ("line", lines)],
                point_data={"temperature": np.array([0.5, 1.0 / 3.0, 2.0, -1.0, 0.1 + 0.2])},
                cell_data={"gmsh:physical": [np.array([7, 7, 8, 8], dtype=np.int32), np.array([1, 2, 1, 2], dtype=np.int32)],
                           "quality": [np.array([0.25, 0.5, 0.75, 1.0]), np.zeros(4)]},
                field_data={"body": np.array([7, 2]), "wall": np.array([1, 1])})
d = sys.argv[1]
meshio.write(d + "/default.vtu", m)
meshio.write(d + "/ascii.vtu", m, binary=False)
meshio.write(d + "/raw.vtu", m, compression=None)
meshio.write(d + "/u64.vtu", m, header_type="UInt64")
)";
  TempDir dir;
  const std::string out = dir.file("out.txt");
  const int rc = run_python(dir, script, dir.file(""), out);
  INFO(slurp(out) << slurp(out + ".err"));
  REQUIRE(rc == 0);
  for (const char* name : {"default.vtu", "ascii.vtu", "raw.vtu", "u64.vtu"}) {
    INFO(name);
    const std::string text = slurp(dir.file(name));
    if (std::string(name) == "default.vtu") REQUIRE(text.find("vtkZLibDataCompressor") != std::string::npos);
    if (std::string(name) == "raw.vtu") REQUIRE(text.find("format=\"binary\"") != std::string::npos);
    std::vector<std::string> w;
    const MeshData m = read_vtu(text, name, w);
    REQUIRE(m.dim == 2);
    REQUIRE(m.n_points() == 5);
    REQUIRE(m.n_elements() == 4);
    REQUIRE(m.n_facets() == 4);
    REQUIRE(m.element_tags == std::vector<int>{7, 7, 8, 8});
    REQUIRE(m.facet_tags == std::vector<int>{1, 2, 1, 2});
    REQUIRE(m.tag_names.empty());  // meshio 7.0's .vtu writer drops field_data
    REQUIRE(m.point_fields.size() == 1);
    REQUIRE(m.point_fields[0].name == "temperature");
    REQUIRE(m.cell_fields.size() == 1);
    REQUIRE(m.cell_fields[0].name == "quality");
    REQUIRE(m.cell_fields[0].values == std::vector<double>{0.25, 0.5, 0.75, 1.0});
    const std::vector<double> t = {0.5, 1.0 / 3.0, 2.0, -1.0, 0.1 + 0.2};
    for (std::size_t i = 0; i < 5; ++i) {
      if (std::string(name) == "ascii.vtu") REQUIRE(m.point_fields[0].values[i] == Approx(t[i]).epsilon(1e-10));
      else REQUIRE(same_bits(m.point_fields[0].values[i], t[i]));
    }
    REQUIRE(m.points[4] == std::array<double, 3>{0.5, 0.5, 0});
  }
}
