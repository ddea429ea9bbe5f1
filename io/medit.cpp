// Medit .mesh (ASCII) reader and writer: see medit.h.
#include "io/medit.h"

#include <cctype>
#include <climits>

#include "common/error.h"
#include "io/format_support.h"
#include "io/text_reader.h"

namespace evomesh {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

class MeditReader {
public:
  MeditReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings)
      : r_(source, text), warnings_(warnings) {
    raw_.source = source;
    r_.set_comment_char('#');
  }

  MeshData read() {
    if (r_.at_end()) r_.fail_at(1, "empty file (expected MeshVersionFormatted)");
    const std::string_view first = r_.token("MeshVersionFormatted");
    if (lower(first) != "meshversionformatted")
      r_.fail("not a Medit .mesh file: expected MeshVersionFormatted, found " + quote_token(first));
    const std::string_view version = r_.token("the mesh version");
    std::int64_t v = 0;
    if (!TextReader::parse_integer(version, v) || v < 1 || v > 3)
      r_.fail("MeshVersionFormatted " + std::string(version) + " is not supported (1, 2 or 3)");
    r_.expect("Dimension", true);
    dim_ = static_cast<int>(r_.integer_in("Dimension", 2, 3));
    bool ended = false;
    while (!r_.at_end()) {
      const std::string_view kw = r_.token("a keyword");
      const std::string k = lower(kw);
      const std::int64_t line = r_.line();
      if (k == "end") {
        ended = true;
        raw_.end_line = line;
        break;
      }
      if (k == "vertices") {
        vertices();
      } else if (k == "edges") {
        cells(1, "Edges", line);
      } else if (k == "triangles") {
        cells(2, "Triangles", line);
      } else if (k == "tetrahedra") {
        if (dim_ != 3) r_.fail("Tetrahedra in a Dimension 2 file");
        cells(3, "Tetrahedra", line);
      } else if (k == "corners" || k == "requiredvertices" || k == "ridges" || k == "requirededges" ||
                 k == "requiredtriangles" || k == "requiredtetrahedra") {
        skip_block(kw, 1);
      } else if (k == "normalatvertices" || k == "tangentatvertices") {
        skip_block(kw, 2);
      } else if (k == "normalattrianglevertices") {
        skip_block(kw, 3);
      } else if (k == "normals" || k == "tangents") {
        skip_block(kw, dim_);
      } else if (k == "quadrilaterals" || k == "hexahedra" || k == "prisms" || k == "pyramids" ||
                 k == "edgesp2" || k == "trianglesp2" || k == "tetrahedrap2" || k == "quadrilateralsq2" ||
                 k == "hexahedraq2") {
        r_.fail(std::string(kw) + " are not supported (evomesh reads edges, triangles and tetrahedra)");
      } else {
        r_.fail("unknown keyword " + quote_token(kw) + " (evomesh cannot skip its block)");
      }
    }
    if (!ended) r_.fail("missing End (the file is truncated?)");
    if (!have_vertices_) r_.fail_at(raw_.end_line, "no Vertices");
    return io_detail::assemble(std::move(raw_), warnings_);
  }

private:
  void vertices() {
    if (have_vertices_) r_.fail("second Vertices block");
    have_vertices_ = true;
    const std::int64_t n = r_.count("number of vertices", dim_ + 1);
    raw_.coords.reserve(static_cast<std::size_t>(n));
    raw_.id_to_index.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      std::array<double, 3> p{0, 0, 0};
      p[0] = r_.real("vertex x coordinate");
      const std::int64_t line = r_.line();
      p[1] = r_.real("vertex y coordinate");
      if (dim_ == 3) p[2] = r_.real("vertex z coordinate");
      r_.integer("vertex ref");
      raw_.add_node(r_, i + 1, p, line);
    }
  }

  void cells(int dim, const char* what, std::int64_t keyword_line) {
    if (!have_vertices_) r_.fail_at(keyword_line, std::string(what) + " before Vertices");
    const std::int64_t n = r_.count("number of items", dim + 2);
    const char* word = io_detail::cell_word(dim);
    const auto nv = static_cast<std::int64_t>(raw_.coords.size());
    for (std::int64_t i = 0; i < n; ++i) {
      std::int64_t ids[4];
      std::int32_t idx[4];
      std::int64_t line = 0;
      for (int k = 0; k <= dim; ++k) {
        ids[k] = r_.integer("vertex index");
        if (k == 0) line = r_.line();
        if (ids[k] < 1 || ids[k] > nv)
          r_.fail(std::string(word) + " " + std::to_string(i + 1) + " names vertex " + std::to_string(ids[k]) +
                  ", which does not exist (" + std::to_string(nv) + " vertices)");
        idx[k] = static_cast<std::int32_t>(ids[k] - 1);
      }
      const int tag = static_cast<int>(r_.integer_in("ref", INT_MIN, INT_MAX));
      const int rep = io_detail::repeated_entry(ids, dim + 1);
      if (rep >= 0)
        r_.fail_at(line, std::string(word) + " " + std::to_string(i + 1) + " repeats vertex " + std::to_string(ids[rep]));
      raw_.add_cell(dim, idx, tag, line);
    }
  }

  void skip_block(std::string_view kw, int tokens_per_item) {
    const std::int64_t n = r_.count((std::string("number of ") + std::string(kw)).c_str(), tokens_per_item);
    for (std::int64_t i = 0; i < n * tokens_per_item; ++i) {
      const std::string_view t = r_.token(std::string(kw).c_str());
      double x;
      if (!TextReader::parse_real(t, x)) r_.fail(std::string(kw) + ": expected a number, found " + quote_token(t));
    }
  }

  TextReader r_;
  std::vector<std::string>& warnings_;
  io_detail::RawMesh raw_;
  int dim_ = 3;
  bool have_vertices_ = false;
};

void append_block(std::string& out, const char* keyword, const std::vector<std::int32_t>& cells, const std::vector<int>& tags,
                  int per) {
  const std::size_t n = cells.size() / static_cast<std::size_t>(per);
  if (n == 0) return;
  out += "\n";
  out += keyword;
  out += '\n';
  io_detail::append_int(out, static_cast<std::int64_t>(n));
  out += '\n';
  for (std::size_t c = 0; c < n; ++c) {
    for (int k = 0; k < per; ++k) {
      io_detail::append_int(out, static_cast<std::int64_t>(cells[c * static_cast<std::size_t>(per) + static_cast<std::size_t>(k)]) + 1);
      out += ' ';
    }
    io_detail::append_int(out, tags.empty() ? 0 : tags[c]);
    out += '\n';
  }
}

}  // namespace

MeshData read_medit(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  MeditReader reader(text, source, warnings);
  return reader.read();
}

MeshData read_medit_file(const std::string& path, std::vector<std::string>& warnings) {
  const std::string text = read_text_file(path);
  return read_medit(text, path, warnings);
}

std::string medit_text(const MeshData& m, const std::string& path_for_messages) {
  io_detail::check_writable(m, path_for_messages);
  std::string out;
  out.reserve(m.n_points() * 64 + (m.n_elements() + m.n_facets()) * 32 + 128);
  out += "MeshVersionFormatted 2\n\nDimension ";
  io_detail::append_int(out, m.dim);
  out += "\n\nVertices\n";
  io_detail::append_int(out, static_cast<std::int64_t>(m.n_points()));
  out += '\n';
  for (const auto& p : m.points) {
    io_detail::append_double(out, p[0]);
    out += ' ';
    io_detail::append_double(out, p[1]);
    out += ' ';
    if (m.dim == 3) {
      io_detail::append_double(out, p[2]);
      out += ' ';
    }
    out += "0\n";
  }
  if (m.dim == 2) {
    append_block(out, "Edges", m.facets, m.facet_tags, 2);
    append_block(out, "Triangles", m.elements, m.element_tags, 3);
  } else {
    append_block(out, "Triangles", m.facets, m.facet_tags, 3);
    append_block(out, "Tetrahedra", m.elements, m.element_tags, 4);
  }
  out += "\nEnd\n";
  return out;
}

void write_medit(const std::string& path, const MeshData& mesh) {
  io_detail::write_file_atomically(path, medit_text(mesh, path));
}

}  // namespace evomesh
