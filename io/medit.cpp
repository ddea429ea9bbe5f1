// Medit .mesh (ASCII) reader and writer: see medit.h.
#include "io/medit.h"

#include <cctype>
#include <climits>
#include <initializer_list>
#include <cmath>
#include <set>
#include <stdexcept>

#include "common/error.h"
#include "io/format_support.h"
#include "io/text_reader.h"

namespace evomesh {

namespace {

using io_detail::lower_case;

class MeditReader {
public:
  MeditReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
              io_detail::Assembly assembly)
      : r_(source, text), warnings_(warnings), assembly_(assembly) {
    raw_.source = source;
    r_.set_comment_char('#');
  }

  MeshData read(std::string_view text) {
    if (r_.at_end()) r_.fail_at(1, "empty file (expected MeshVersionFormatted)");
    const std::string_view first = r_.token("MeshVersionFormatted");
    if (lower_case(first) != "meshversionformatted")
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
      const std::string k = lower_case(kw);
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
      } else if (k == "corners" || k == "requiredvertices") {
        reference_block(kw, {Target::Vertex});
      } else if (k == "ridges" || k == "requirededges") {
        reference_block(kw, {Target::Edge});
      } else if (k == "requiredtriangles") {
        reference_block(kw, {Target::Triangle});
      } else if (k == "requiredtetrahedra") {
        reference_block(kw, {Target::Tetrahedron});
      } else if (k == "normalatvertices") {
        reference_block(kw, {Target::Vertex, Target::Normal});
      } else if (k == "tangentatvertices") {
        reference_block(kw, {Target::Vertex, Target::Tangent});
      } else if (k == "normalattrianglevertices") {
        reference_block(kw, {Target::Triangle, Target::Corner, Target::Normal});
      } else if (k == "normals" || k == "tangents") {
        const Target t = k == "normals" ? Target::Normal : Target::Tangent;
        once(t, kw);
        count_[static_cast<int>(t)] = skip_block(kw, dim_);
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
    check_deferred_references();
    read_name_comments(text);
    MeshData m = assembly_ == io_detail::Assembly::Boundary ? io_detail::assemble_boundary(std::move(raw_), warnings_)
                                                            : io_detail::assemble(std::move(raw_), warnings_);
    // Vertex refs follow the points that assemble kept: a Medit vertex's file id is its 1-based rank.
    bool any = false;
    for (std::int64_t id : m.point_file_ids)
      if (vertex_refs_[static_cast<std::size_t>(id - 1)] != 0) any = true;
    if (any) {
      m.point_tags.reserve(m.n_points());
      for (std::int64_t id : m.point_file_ids) m.point_tags.push_back(vertex_refs_[static_cast<std::size_t>(id - 1)]);
    }
    return m;
  }

private:
  void vertices() {
    if (have_vertices_) r_.fail("second Vertices block");
    have_vertices_ = true;
    seen_[static_cast<int>(Target::Vertex)] = true;
    const std::int64_t n = r_.count("number of vertices", dim_ + 1);
    raw_.dense_ids = true;  // vertex i has id i + 1: no id map
    raw_.dense_first_id = 1;
    raw_.reserve_nodes(static_cast<std::size_t>(n));
    vertex_refs_.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      std::array<double, 3> p{0, 0, 0};
      p[0] = r_.real("vertex x coordinate");
      const std::int64_t line = r_.line();
      p[1] = r_.real("vertex y coordinate");
      if (dim_ == 3) p[2] = r_.real("vertex z coordinate");
      vertex_refs_.push_back(static_cast<int>(r_.integer_in("vertex ref", INT_MIN, INT_MAX)));
      raw_.add_node(r_, i + 1, p, line);
    }
    count_[static_cast<int>(Target::Vertex)] = n;
  }

  void cells(int dim, const char* what, std::int64_t keyword_line) {
    if (!have_vertices_) r_.fail_at(keyword_line, std::string(what) + " before Vertices");
    const Target target = dim == 1 ? Target::Edge : dim == 2 ? Target::Triangle : Target::Tetrahedron;
    once(target, what);
    const std::int64_t n = r_.count("number of items", dim + 2);
    count_[static_cast<int>(target)] = n;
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

  // Blocks that other blocks refer to by 1-based index; Corner is a vertex of a triangle (1 to 3).
  enum class Target { Vertex, Edge, Triangle, Tetrahedron, Normal, Tangent, Corner };
  static const char* target_word(Target t) {
    switch (t) {
      case Target::Vertex: return "vertex";
      case Target::Edge: return "edge";
      case Target::Triangle: return "triangle";
      case Target::Tetrahedron: return "tetrahedron";
      case Target::Normal: return "normal";
      case Target::Tangent: return "tangent";
      default: return "triangle vertex";
    }
  }
  static const char* target_block(Target t) {
    switch (t) {
      case Target::Vertex: return "Vertices";
      case Target::Edge: return "Edges";
      case Target::Triangle: return "Triangles";
      case Target::Tetrahedron: return "Tetrahedra";
      case Target::Normal: return "Normals";
      default: return "Tangents";
    }
  }

  // Each block at most once (a second one would be a second numbering).
  void once(Target t, std::string_view kw) {
    bool& seen = seen_[static_cast<int>(t)];
    if (seen) r_.fail("second " + std::string(kw) + " block");
    seen = true;
  }

  std::int64_t skip_block(std::string_view kw, int tokens_per_item) {
    const std::int64_t n = r_.count((std::string("number of ") + std::string(kw)).c_str(), tokens_per_item);
    for (std::int64_t i = 0; i < n * tokens_per_item; ++i) {
      const std::string_view t = r_.token(std::string(kw).c_str());
      double x;
      if (!TextReader::parse_real(t, x)) r_.fail(std::string(kw) + ": expected a number, found " + quote_token(t));
    }
    return n;
  }

  // Corners, Ridges, Required*, NormalAt*, TangentAtVertices: items of 1-based indices into other
  // blocks. An index is checked at once when its block has been read, else at End against the
  // largest index seen (blocks may come in any order).
  void reference_block(std::string_view kw, std::initializer_list<Target> fields) {
    const std::string what = std::string(kw);
    const std::int64_t n = r_.count(("number of " + what).c_str(), static_cast<std::int64_t>(fields.size()));
    for (std::int64_t i = 0; i < n; ++i) {
      for (const Target f : fields) {
        const std::int64_t v = r_.integer((what + " index").c_str());
        if (f == Target::Corner) {
          if (v < 1 || v > 3)
            r_.fail(what + " " + std::to_string(i + 1) + ": triangle vertex " + std::to_string(v) + " (1 to 3)");
          continue;
        }
        const int t = static_cast<int>(f);
        if (v < 1 || (seen_[t] && v > count_[t]))
          r_.fail(what + " " + std::to_string(i + 1) + " names " + target_word(f) + " " + std::to_string(v) +
                  ", which does not exist (" + std::to_string(seen_[t] ? count_[t] : 0) + " in " + target_block(f) + ")");
        if (!seen_[t] && v > deferred_[t].index) deferred_[t] = {v, r_.line(), i + 1, what};
      }
    }
  }

  void check_deferred_references() {
    for (int t = 0; t < 6; ++t) {
      const Deferred& d = deferred_[t];
      if (d.index == 0) continue;
      const std::int64_t have = seen_[t] ? count_[t] : 0;
      if (d.index > have)
        r_.fail_at(d.line, d.block + " " + std::to_string(d.item) + " names " + target_word(static_cast<Target>(t)) + " " +
                               std::to_string(d.index) + ", which does not exist (" + std::to_string(have) + " in " +
                               target_block(static_cast<Target>(t)) + ")");
    }
  }

  // Tag names: whole-line comments "# evomesh-name DIM TAG NAME" anywhere in the file (the tokenizer
  // skips them as comments, so they are found by a scan of the lines). NAME is the rest of the line
  // after one blank, verbatim (a CR before the LF excepted).
  void read_name_comments(std::string_view text) {
    std::size_t pos = text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    std::int64_t line = 1;
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      name_comment(text.substr(pos, eol - pos), line);
      pos = eol + 1;
      ++line;
    }
  }

  void name_comment(std::string_view l, std::int64_t line) {
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
    std::size_t i = 0;
    while (i < l.size() && blank(l[i])) ++i;
    if (i >= l.size() || l[i] != '#') return;
    ++i;
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    constexpr std::string_view key = "evomesh-name";
    if (l.substr(i, key.size()) != key) return;
    i += key.size();
    if (i < l.size() && !blank(l[i])) return;  // "# evomesh-names ..." is some other comment
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    auto word = [&](std::string_view& out) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
      const std::size_t b = i;
      while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
      out = l.substr(b, i - b);
      return !out.empty();
    };
    std::string_view d, t;
    std::int64_t dim = -1, tag = 0;
    if (!word(d) || !word(t) || !TextReader::parse_integer(d, dim) || dim < 0 || dim > 3 ||
        !TextReader::parse_integer(t, tag) || tag < INT_MIN || tag > INT_MAX) {
      warnings_.push_back(io_detail::warning_text(raw_.source, line,
                                                  "malformed evomesh-name comment ignored (expected '# evomesh-name DIM TAG NAME')"));
      return;
    }
    if (i < l.size()) ++i;  // the one blank between TAG and NAME
    if (l.substr(i).find_first_of("\"\r\n") != std::string_view::npos) {  // no format evomesh writes can hold it (fuzz_medit: a bare CR)
      warnings_.push_back(io_detail::warning_text(raw_.source, line,
                                                  "evomesh-name comment ignored: a tag name may not contain a quote or a line break"));
      return;
    }
    io_detail::RawName n;
    n.dim = static_cast<int>(dim);
    n.tag = static_cast<int>(tag);
    n.name = std::string(l.substr(i));
    n.line = line;
    raw_.names.push_back(std::move(n));
  }

  TextReader r_;
  std::vector<std::string>& warnings_;
  io_detail::Assembly assembly_;
  io_detail::RawMesh raw_;
  std::vector<int> vertex_refs_;  // one per vertex of the file
  bool seen_[6] = {false, false, false, false, false, false};  // per Target: the block was read
  std::int64_t count_[6] = {0, 0, 0, 0, 0, 0};                 // its item count
  struct Deferred {
    std::int64_t index = 0, line = 0, item = 0;  // the largest index into a block not yet read
    std::string block;
  } deferred_[6];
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

// "# evomesh-name DIM TAG NAME" per name, at the dimension(s) where the tag is used: the element
// dimension, the facet dimension, both, or the facet dimension for a tag nothing uses. check_writable
// has refused names with a line break.
void append_name_comments(std::string& out, const MeshData& m) {
  if (m.tag_names.empty()) return;
  const std::set<int> elem_tags(m.element_tags.begin(), m.element_tags.end());
  const std::set<int> facet_tags(m.facet_tags.begin(), m.facet_tags.end());
  out += "\n# Tag names (evomesh): DIM TAG NAME; MMG and Medit skip comments.\n";
  for (const auto& [tag, name] : m.tag_names) {
    const bool in_elems = elem_tags.count(tag) > 0, in_facets = facet_tags.count(tag) > 0;
    for (int d : {m.dim, m.dim - 1}) {
      if (d == m.dim ? !in_elems : (in_elems && !in_facets)) continue;
      out += "# evomesh-name ";
      io_detail::append_int(out, d);
      out += ' ';
      io_detail::append_int(out, tag);
      out += ' ';
      out += name;
      out += '\n';
    }
  }
}

}  // namespace

MeshData io_detail::read_medit_as(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
                                  io_detail::Assembly assembly) {
  MeditReader reader(text, source, warnings, assembly);
  return reader.read(text);
}

MeshData read_medit(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  return io_detail::read_medit_as(text, source, warnings, io_detail::Assembly::Mesh);
}

MeshData read_medit_file(const std::string& path, std::vector<std::string>& warnings) {
  const FileText text = read_file_text(path);
  return read_medit(text.view(), path, warnings);
}

std::string medit_text(const MeshData& m, const std::string& path_for_messages) {
  io_detail::check_writable(m, path_for_messages);
  if (!m.point_tags.empty() && m.point_tags.size() != m.n_points())
    throw std::invalid_argument(path_for_messages + ": cannot write this mesh: point_tags size differs from the point count");
  std::string out;
  out.reserve(m.n_points() * 64 + (m.n_elements() + m.n_facets()) * 32 + 128);
  out += "MeshVersionFormatted 2\n\nDimension ";
  io_detail::append_int(out, m.dim);
  out += '\n';
  append_name_comments(out, m);
  out += "\nVertices\n";
  io_detail::append_int(out, static_cast<std::int64_t>(m.n_points()));
  out += '\n';
  for (std::size_t i = 0; i < m.n_points(); ++i) {
    const auto& p = m.points[i];
    io_detail::append_double(out, p[0]);
    out += ' ';
    io_detail::append_double(out, p[1]);
    out += ' ';
    if (m.dim == 3) {
      io_detail::append_double(out, p[2]);
      out += ' ';
    }
    io_detail::append_int(out, m.point_tags.empty() ? 0 : m.point_tags[i]);
    out += '\n';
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

// ---- MMG .sol: an isotropic size map ----

namespace evomesh {

namespace {

bool is_keyword_like(std::string_view t) {
  return !t.empty() && std::isalpha(static_cast<unsigned char>(t[0]));
}

class SolReader {
public:
  SolReader(std::string_view text, const std::string& source) : r_(source, text) { r_.set_comment_char('#'); }

  std::vector<double> read() {
    if (r_.at_end()) r_.fail_at(1, "empty file (expected MeshVersionFormatted)");
    const std::string_view first = r_.token("MeshVersionFormatted");
    if (lower_case(first) != "meshversionformatted")
      r_.fail("not a Medit .sol file: expected MeshVersionFormatted, found " + quote_token(first));
    const std::string_view version = r_.token("the file version");
    std::int64_t v = 0;
    if (!TextReader::parse_integer(version, v) || v < 1 || v > 3)
      r_.fail("MeshVersionFormatted " + std::string(version) + " is not supported (1, 2 or 3)");
    r_.expect("Dimension", true);
    r_.integer_in("Dimension", 2, 3);
    bool ended = false, have_sol = false;
    std::int64_t end_line = 0;
    while (!r_.at_end()) {
      const std::string_view kw = r_.token("a keyword");
      const std::string k = lower_case(kw);
      if (k == "end") {
        ended = true;
        end_line = r_.line();
        break;
      }
      if (k == "solatvertices") {
        if (have_sol) r_.fail("second SolAtVertices block");
        have_sol = true;
        sol_at_vertices();
      } else if (k.compare(0, 5, "solat") == 0) {
        r_.fail(std::string(kw) + " is not supported (evomesh reads a size map at the vertices: SolAtVertices)");
      } else if (double x; TextReader::parse_real(kw, x)) {
        if (have_sol)
          r_.fail("more values than the " + std::to_string(values_.size()) + " that SolAtVertices declares");
        r_.fail("a number where a keyword was expected: " + quote_token(kw));
      } else {
        r_.fail("unknown keyword " + quote_token(kw) + " (a size map has SolAtVertices and End)");
      }
    }
    if (!ended) r_.fail("missing End (the file is truncated?)");
    if (!have_sol) r_.fail_at(end_line, "no SolAtVertices");
    return std::move(values_);
  }

private:
  void sol_at_vertices() {
    const std::int64_t n = r_.count("number of vertices", 1);
    const std::int64_t n_sol = r_.integer("number of solutions per vertex");
    if (n_sol != 1)
      r_.fail(std::to_string(n_sol) + " solutions per vertex: evomesh reads one, an isotropic size (1 1)");
    const std::int64_t type = r_.integer("solution type");
    if (type == 3 || type == 4)
      r_.fail("anisotropic metric not supported (solution type " + std::to_string(type) +
              "): evomesh reads an isotropic size map (type 1, one scalar per vertex)");
    if (type == 2)
      r_.fail("vector solution (type 2) not supported: evomesh reads an isotropic size map (type 1)");
    if (type != 1)
      r_.fail("unknown solution type " + std::to_string(type) + " (1 scalar, 2 vector, 3 symmetric tensor)");
    values_.reserve(static_cast<std::size_t>(n));
    auto declared = [n] { return "SolAtVertices declares " + std::to_string(n) + " values, "; };
    for (std::int64_t i = 0; i < n; ++i) {
      if (r_.at_end()) r_.fail(declared() + "the file ends after " + std::to_string(i) + " (truncated?)");
      const std::string_view t = r_.token("a size");
      double x = 0;
      if (!TextReader::parse_real(t, x)) {
        if (is_keyword_like(t) && lower_case(t) != "nan" && lower_case(t) != "inf" && lower_case(t) != "infinity")
          r_.fail(declared() + "found " + std::to_string(i) + " before " + quote_token(t));
        r_.fail("vertex " + std::to_string(i + 1) + ": expected a size, found " + quote_token(t));
      }
      if (!std::isfinite(x))
        r_.fail("vertex " + std::to_string(i + 1) + ": size " + quote_token(t) + " is not a finite number");
      if (!(x > 0)) r_.fail("vertex " + std::to_string(i + 1) + ": size " + number_text(x) + " is not positive");
      values_.push_back(x);
    }
  }

  TextReader r_;
  std::vector<double> values_;
};

std::string sol_text(int dim, const std::vector<double>& values, const std::string& path) {
  auto bad = [&](const std::string& problem) {
    throw std::invalid_argument(path + ": cannot write this size map: " + problem);
  };
  if (dim != 2 && dim != 3) bad("dim is " + std::to_string(dim) + " (must be 2 or 3)");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]) || !(values[i] > 0))
      bad("the size at point " + std::to_string(i) + " is " + number_text(values[i]) + " (must be positive and finite)");
  std::string out;
  out.reserve(values.size() * 24 + 96);
  out += "MeshVersionFormatted 2\n\nDimension ";
  io_detail::append_int(out, dim);
  out += "\n\nSolAtVertices\n";
  io_detail::append_int(out, static_cast<std::int64_t>(values.size()));
  out += "\n1 1\n\n";
  for (double v : values) {
    io_detail::append_double(out, v);
    out += '\n';
  }
  out += "\nEnd\n";
  return out;
}

}  // namespace

std::vector<double> read_medit_sol(std::string_view text, const std::string& source) {
  SolReader reader(text, source);
  return reader.read();
}

std::vector<double> read_medit_sol_file(const std::string& path) {
  const FileText text = read_file_text(path);
  return read_medit_sol(text.view(), path);
}

std::string medit_sol_text(int dim, const std::vector<double>& values) { return sol_text(dim, values, "<medit sol>"); }

void write_medit_sol(const std::string& path, int dim, const std::vector<double>& values) {
  io_detail::write_file_atomically(path, sol_text(dim, values, path));
}

}  // namespace evomesh
