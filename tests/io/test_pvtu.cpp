// .pvtu: a mesh cut into pieces, written in every .vtu encoding with an index, read back as the one
// mesh it was (vertices merged by GlobalNodeId, or by coordinates without it; facets on the cut kept
// once; fields and tags); the index and the pieces damaged or inconsistent give an InputError naming
// the file; write_mesh's one-piece .pvtu reads back as the .vtu does.
#include "io_test_helpers.h"

#include <algorithm>
#include <map>
#include <set>

#include "io/mesh_io.h"
#include "io/pvtu.h"
#include "io/vtu.h"
#include "tests/support/floating_point_trap.h"

using namespace evomesh;
using namespace evomesh_test;

namespace {

// The pieces of `m`: element e in piece piece_of[e]; each piece with the points its elements use
// (their global ids the original indices, when `ids`), every facet whose vertices one of its elements
// holds (a facet on the cut goes to both), the fields restricted.
std::vector<MeshData> split(const MeshData& m, const std::vector<int>& piece_of, int pieces, bool ids) {
  const auto nv = static_cast<std::size_t>(m.dim + 1), nf = static_cast<std::size_t>(m.dim);
  std::vector<MeshData> out(static_cast<std::size_t>(pieces));
  for (int k = 0; k < pieces; ++k) {
    MeshData& p = out[static_cast<std::size_t>(k)];
    p.dim = m.dim;
    p.tag_names = m.tag_names;
    std::map<std::int32_t, std::int32_t> local;
    std::vector<std::int64_t> global;
    const auto use = [&](std::int32_t v) {
      const auto [it, fresh] = local.emplace(v, static_cast<std::int32_t>(p.points.size()));
      if (fresh) {
        p.points.push_back(m.points[static_cast<std::size_t>(v)]);
        global.push_back(v);
      }
      return it->second;
    };
    for (const CellField& f : m.cell_fields) p.cell_fields.push_back(CellField{f.name, f.components, {}});
    std::vector<std::set<std::int32_t>> mine;
    for (std::size_t e = 0; e < m.n_elements(); ++e) {
      if (piece_of[e] != k) continue;
      std::set<std::int32_t> s;
      for (std::size_t j = 0; j < nv; ++j) {
        s.insert(m.elements[e * nv + j]);
        p.elements.push_back(use(m.elements[e * nv + j]));
      }
      mine.push_back(s);
      p.element_tags.push_back(m.element_tags[e]);
      for (std::size_t f = 0; f < m.cell_fields.size(); ++f) {
        const auto c = static_cast<std::size_t>(m.cell_fields[f].components);
        for (std::size_t j = 0; j < c; ++j) p.cell_fields[f].values.push_back(m.cell_fields[f].values[e * c + j]);
      }
    }
    for (std::size_t f = 0; f < m.n_facets(); ++f) {
      bool held = false;
      for (const auto& s : mine) {
        bool all = true;
        for (std::size_t j = 0; j < nf; ++j) all = all && s.count(m.facets[f * nf + j]) > 0;
        held = held || all;
      }
      if (!held) continue;
      for (std::size_t j = 0; j < nf; ++j) p.facets.push_back(use(m.facets[f * nf + j]));
      p.facet_tags.push_back(m.facet_tags[f]);
    }
    for (const PointField& f : m.point_fields) {
      PointField g{f.name, f.components, {}};
      const auto c = static_cast<std::size_t>(f.components);
      for (std::int64_t v : global)
        for (std::size_t j = 0; j < c; ++j) g.values.push_back(f.values[static_cast<std::size_t>(v) * c + j]);
      p.point_fields.push_back(g);
    }
    if (ids) set_global_node_ids(p, global);
  }
  return out;
}

// `pieces` written as DIR/NAME.pvtu with NAME/NAME_k.vtu; returns the index's path.
std::string write_pieces(const TempDir& dir, const std::string& name, const std::vector<MeshData>& pieces, const VtuWriteOptions& o) {
  const std::string index = dir.file(name + ".pvtu");
  std::filesystem::create_directories(pvtu_piece_folder(index));
  std::vector<std::string> sources;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    write_vtu(pvtu_piece_folder(index) + "/" + pvtu_piece_file_name(index, static_cast<int>(k)), pieces[k], o);
    sources.push_back(pvtu_piece_source(index, static_cast<int>(k)));
  }
  std::ofstream(index) << pvtu_text(pieces[0], sources);
  return index;
}

// `merged` is `original` up to the numbering of points, elements and facets: every point at the
// same coordinates with the same field values (2-component fields read back with 3), the same
// elements with their tags and cell fields, the same facets with their tags.
void require_same_mesh(const MeshData& original, const MeshData& merged) {
  REQUIRE(merged.dim == original.dim);
  REQUIRE(merged.n_points() == original.n_points());
  REQUIRE(merged.n_elements() == original.n_elements());
  REQUIRE(merged.n_facets() == original.n_facets());
  REQUIRE(merged.tag_names == original.tag_names);
  std::map<std::array<double, 3>, std::int32_t> at;
  for (std::size_t i = 0; i < original.n_points(); ++i) at[original.points[i]] = static_cast<std::int32_t>(i);
  std::vector<std::int32_t> to_original(merged.n_points());
  for (std::size_t i = 0; i < merged.n_points(); ++i) {
    const auto it = at.find(merged.points[i]);
    REQUIRE(it != at.end());
    to_original[i] = it->second;
  }
  REQUIRE(merged.point_fields.size() == original.point_fields.size());
  for (std::size_t f = 0; f < original.point_fields.size(); ++f) {
    const PointField& a = original.point_fields[f];
    const PointField& b = merged.point_fields[f];
    REQUIRE(b.name == a.name);
    const auto ca = static_cast<std::size_t>(a.components), cb = static_cast<std::size_t>(b.components);
    for (std::size_t i = 0; i < merged.n_points(); ++i)
      for (std::size_t j = 0; j < ca; ++j) REQUIRE(same_bits(b.values[i * cb + j], a.values[static_cast<std::size_t>(to_original[i]) * ca + j]));
  }
  const auto cells = [&](const MeshData& m, bool elements, const std::vector<std::int32_t>* map) {
    const auto n = static_cast<std::size_t>(elements ? m.dim + 1 : m.dim);
    const auto& list = elements ? m.elements : m.facets;
    const auto& tags = elements ? m.element_tags : m.facet_tags;
    std::multiset<std::vector<double>> s;
    for (std::size_t c = 0; c * n < list.size(); ++c) {
      std::vector<std::int32_t> v;
      for (std::size_t j = 0; j < n; ++j) v.push_back(map ? (*map)[static_cast<std::size_t>(list[c * n + j])] : list[c * n + j]);
      std::sort(v.begin(), v.end());
      std::vector<double> key(v.begin(), v.end());
      key.push_back(tags[c]);
      if (elements)
        for (const CellField& f : m.cell_fields)
          for (int j = 0; j < f.components; ++j) key.push_back(f.values[c * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(j)]);
      s.insert(key);
    }
    return s;
  };
  REQUIRE(cells(merged, true, &to_original) == cells(original, true, nullptr));
  REQUIRE(cells(merged, false, &to_original) == cells(original, false, nullptr));
}

const VtuWriteOptions kEncodings[] = {{VtuEncoding::Ascii, false}, {VtuEncoding::Base64, false}, {VtuEncoding::Base64, true},
                                      {VtuEncoding::Appended, false}, {VtuEncoding::Appended, true}};

// The square's two halves meet along the edge (2, 4)... and share the center: a region interface
// facet there (tag 9) is in both pieces.
MeshData square_with_interface() {
  MeshData m = square_2d();
  m.facets.insert(m.facets.end(), {2, 4});
  m.facet_tags.push_back(9);
  m.tag_names[9] = "interface";
  return m;
}

}  // namespace

TEST_CASE(".pvtu: pieces in every encoding merge into the mesh they were cut from, by GlobalNodeId or by coordinates", "[pvtu]") {
  FloatingPointTrap trap;
  TempDir dir;
  const MeshData square = square_with_interface();
  const MeshData tets = two_tets_3d();
  for (bool ids : {true, false})
    for (const VtuWriteOptions& o : kEncodings) {
      INFO("ids " << ids << ", encoding " << static_cast<int>(o.encoding) << (o.compress ? " zlib" : ""));
      std::vector<std::string> warnings;
      const std::string a = write_pieces(dir, "square", split(square, {0, 0, 1, 1}, 2, ids), o);
      const MeshData merged = read_mesh(a, warnings);
      CHECK(warnings == std::vector<std::string>{});
      require_same_mesh(square, merged);  // (the interface facet of both pieces once)
      const std::string b = write_pieces(dir, "tets", split(tets, {0, 1}, 2, ids), o);
      std::vector<std::string> tet_warnings;  // (its untagged boundary triangle, as for the .vtu)
      require_same_mesh(tets, read_mesh(b, tet_warnings));
      // Three pieces, one of them a single triangle.
      const std::string c = write_pieces(dir, "three", split(square, {0, 1, 2, 2}, 3, ids), o);
      require_same_mesh(square, read_mesh(c, warnings));
      CHECK(warnings == std::vector<std::string>{});
    }
}

TEST_CASE(".pvtu: the index declares the pieces' arrays, global ids as Int64 VTK GlobalIds", "[pvtu]") {
  TempDir dir;
  std::vector<MeshData> pieces = split(square_2d(), {0, 0, 1, 1}, 2, true);
  const std::string index = write_pieces(dir, "square", pieces, {VtuEncoding::Ascii, false});
  const std::string text = slurp(index);
  CHECK(text.find("<VTKFile type=\"PUnstructuredGrid\"") != std::string::npos);
  CHECK(text.find("<PPointData GlobalIds=\"GlobalNodeId\">") != std::string::npos);
  CHECK(text.find("<PDataArray type=\"Int64\" Name=\"GlobalNodeId\"/>") != std::string::npos);
  CHECK(text.find("<PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>") != std::string::npos);
  CHECK(text.find("<PDataArray type=\"Int32\" Name=\"tag\"/>") != std::string::npos);
  CHECK(text.find("<PDataArray type=\"Float64\" Name=\"quality\"/>") != std::string::npos);
  CHECK(text.find("<Piece Source=\"square/square_1.vtu\"/>") != std::string::npos);
  const std::string piece = slurp(pvtu_piece_folder(index) + "/square_0.vtu");
  CHECK(piece.find("<PointData GlobalIds=\"GlobalNodeId\">") != std::string::npos);
  CHECK(piece.find("<DataArray type=\"Int64\" Name=\"GlobalNodeId\" format=\"ascii\">") != std::string::npos);
  // A piece read alone keeps its ids as a point field (build_mesh in the command drops them).
  std::vector<std::string> warnings;
  const MeshData alone = read_mesh(pvtu_piece_folder(index) + "/square_0.vtu", warnings);
  REQUIRE(alone.point_fields.back().name == "GlobalNodeId");
  CHECK(alone.point_fields.back().values == std::vector<double>{0, 1, 4, 2});
  // Ids that are not whole numbers are an ordinary Float64 field.
  MeshData odd = pieces[0];
  odd.point_fields.back().values[0] = 0.5;
  CHECK(vtu_text(odd).find("<DataArray type=\"Float64\" Name=\"GlobalNodeId\"") != std::string::npos);
}

TEST_CASE(".pvtu: write_mesh writes one piece that reads back as the .vtu of the same mesh", "[pvtu]") {
  FloatingPointTrap trap;
  TempDir dir;
  for (const MeshData& m : {square_2d(), two_tets_3d()}) {
    std::vector<std::string> warnings, vtu_warnings;
    write_mesh(dir.file("one.pvtu"), m);
    write_mesh(dir.file("one.vtu"), m);
    CHECK(std::filesystem::is_regular_file(dir.file("one/one_0.vtu")));
    const MeshData a = read_mesh(dir.file("one.pvtu"), warnings), b = read_mesh(dir.file("one.vtu"), vtu_warnings);
    require_same_geometry(a, b);
    require_same_point_fields(a, b);
    require_same_cell_fields(a, b);
    CHECK(a.tag_names == b.tag_names);
    CHECK(warnings.size() == vtu_warnings.size());
  }
}

TEST_CASE(".pvtu: damaged or inconsistent pieces are InputErrors naming the file", "[pvtu]") {
  TempDir dir;
  const MeshData square = square_with_interface();
  const VtuWriteOptions ascii{VtuEncoding::Ascii, false};
  std::vector<std::string> warnings;
  const auto read = [&](const std::string& path) { return [path, &warnings] { read_mesh(path, warnings); }; };
  {  // a piece missing
    const std::string index = write_pieces(dir, "missing", split(square, {0, 0, 1, 1}, 2, true), ascii);
    std::filesystem::remove(pvtu_piece_folder(index) + "/missing_1.vtu");
    require_input_error(read(index), pvtu_piece_folder(index) + "/missing_1.vtu", 0, "(piece 1 of " + index + ", line ");
  }
  {  // one id at two places
    std::vector<MeshData> p = split(square, {0, 0, 1, 1}, 2, true);
    p[1].points[0][0] += 1e-12;
    const std::string index = write_pieces(dir, "moved", p, ascii);
    require_input_error(read(index), pvtu_piece_folder(index) + "/moved_1.vtu", 0, "but at");
  }
  {  // ids in one piece only
    std::vector<MeshData> p = split(square, {0, 0, 1, 1}, 2, true);
    p[1].point_fields.pop_back();
    const std::string index = write_pieces(dir, "noids", p, ascii);
    require_input_error(read(index), pvtu_piece_folder(index) + "/noids_1.vtu", 0, "no GlobalNodeId");
  }
  {  // a field missing from a piece
    std::vector<MeshData> p = split(square, {0, 0, 1, 1}, 2, true);
    p[1].point_fields.erase(p[1].point_fields.begin());
    const std::string index = write_pieces(dir, "nofield", p, ascii);
    require_input_error(read(index), pvtu_piece_folder(index) + "/nofield_1.vtu", 0, "no point array 'temperature'");
  }
  {  // a tag named differently
    std::vector<MeshData> p = split(square, {0, 0, 1, 1}, 2, true);
    p[1].tag_names[9] = "other";
    const std::string index = write_pieces(dir, "names", p, ascii);
    require_input_error(read(index), pvtu_piece_folder(index) + "/names_1.vtu", 0, "tag 9 named 'other'");
  }
  {  // a triangle piece among tetrahedra
    std::vector<MeshData> p = split(two_tets_3d(), {0, 1}, 2, true);
    p[1] = split(square, {0, 0, 1, 1}, 2, true)[1];
    const std::string index = write_pieces(dir, "dims", p, ascii);
    require_input_error(read(index), pvtu_piece_folder(index) + "/dims_1.vtu", 0, "dimension 2 among pieces of dimension 3");
  }
  {  // a shared vertex with two values: the first kept, a warning
    std::vector<MeshData> p = split(square, {0, 0, 1, 1}, 2, true);
    p[1].point_fields[0].values[0] += 1.0;
    const std::string index = write_pieces(dir, "values", p, ascii);
    warnings.clear();
    read_mesh(index, warnings);
    CHECK(has_warning(warnings, "'temperature' differs between pieces at 1 shared vertices"));
  }
  // The index itself.
  require_input_error(read(dir.write("empty.pvtu", "")), dir.file("empty.pvtu"), 1, "empty file");
  require_input_error(read(dir.write("nopiece.pvtu", "<VTKFile type=\"PUnstructuredGrid\">\n<PUnstructuredGrid>\n</PUnstructuredGrid></VTKFile>\n")),
                      dir.file("nopiece.pvtu"), 2, "has no <Piece>");
  require_input_error(read(dir.write("nosource.pvtu", "<VTKFile type=\"PUnstructuredGrid\">\n<PUnstructuredGrid>\n<Piece/>\n</PUnstructuredGrid></VTKFile>\n")),
                      dir.file("nosource.pvtu"), 3, "no Source attribute");
  require_input_error(read(dir.write("serial.pvtu", vtu_text(square))), dir.file("serial.pvtu"), 2, "is not a parallel UnstructuredGrid");
  require_input_error(read(dir.write("index.vtu", "<VTKFile type=\"PUnstructuredGrid\">\n<PUnstructuredGrid>\n<Piece Source=\"a.vtu\"/>\n</PUnstructuredGrid></VTKFile>\n")),
                      dir.file("index.vtu"), 1, "give it a .pvtu name");
  require_input_error(read(dir.write("broken.pvtu", "<VTKFile type=\"PUnstructuredGrid\">\n<PUnstructuredGrid>\n<Piece Source=\"a.vtu\">\n</VTKFile>\n")),
                      dir.file("broken.pvtu"), 0, "malformed XML");
}
