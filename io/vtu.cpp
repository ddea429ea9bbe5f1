// VTK XML UnstructuredGrid (.vtu, ASCII) reader and writer, .pvd writer: see vtu.h.
#include "io/vtu.h"

#include <climits>
#include <cmath>
#include <stdexcept>

#include "common/error.h"
#include "io/format_support.h"
#include "io/text_reader.h"

namespace evomesh {

using io_detail::RawMesh;

namespace {

// ---- a minimal XML tree ----

struct XmlText {
  std::size_t begin = 0, end = 0;
  std::int64_t line = 0;
};

struct XmlNode {
  std::string name;
  std::int64_t line = 0;
  std::vector<std::pair<std::string, std::string>> attrs;
  std::vector<XmlNode> children;
  std::vector<XmlText> text;  // character data between the children

  const std::string* attr(std::string_view key) const {
    for (const auto& a : attrs)
      if (a.first == key) return &a.second;
    return nullptr;
  }
};

class XmlParser {
public:
  XmlParser(std::string_view text, const std::string& source) : s_(text), source_(source) {}

  XmlNode document() {
    if (s_.size() >= 3 && s_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
    skip_misc();
    if (pos_ >= s_.size()) fail(line_, "empty file (expected an XML VTKFile)");
    if (s_[pos_] != '<') fail(line_, "not an XML file (expected '<')");
    XmlNode root = element(0);
    skip_misc();
    if (pos_ < s_.size()) fail(line_, "unexpected content after the root element </" + root.name + ">");
    return root;
  }

private:
  [[noreturn]] void fail(std::int64_t line, const std::string& problem) const { throw InputError(source_, line, problem); }

  bool starts(std::string_view w) const { return s_.compare(pos_, w.size(), w) == 0; }

  void advance(std::size_t n) {
    for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i, ++pos_)
      if (s_[pos_] == '\n') ++line_;
  }

  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n')) advance(1);
  }

  // Skips up to and including `end`; fails when it never comes.
  void skip_to(std::string_view end, const char* what) {
    const std::int64_t line = line_;
    const std::size_t at = s_.find(end, pos_);
    if (at == std::string_view::npos) fail(line, std::string("unterminated ") + what);
    advance(at + end.size() - pos_);
  }

  // Whitespace, comments, processing instructions and <!DOCTYPE> outside the root.
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts("<?")) skip_to("?>", "processing instruction");
      else if (starts("<!--")) skip_to("-->", "comment");
      else if (starts("<!")) skip_to(">", "declaration");
      else return;
    }
  }

  static bool name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == ':' ||
           c == '-' || c == '.';
  }

  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() && name_char(s_[pos_])) ++pos_;
    if (pos_ == b) fail(line_, "malformed XML: expected a name");
    return std::string(s_.substr(b, pos_ - b));
  }

  std::string decode(std::string_view v, std::int64_t line) const {
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '&') {
        out += v[i];
        continue;
      }
      const std::size_t semi = v.find(';', i);
      if (semi == std::string_view::npos) fail(line, "malformed XML: '&' without ';' in an attribute");
      const std::string_view ent = v.substr(i + 1, semi - i - 1);
      if (ent == "amp") out += '&';
      else if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() >= 2 && ent[0] == '#') {
        std::int64_t code = 0;
        bool ok = false;
        if (ent[1] == 'x' || ent[1] == 'X') {
          ok = ent.size() > 2;
          for (std::size_t k = 2; k < ent.size() && ok && code < 0x110000; ++k) {
            const char c = ent[k];
            const int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
            if (d < 0) ok = false; else code = code * 16 + d;
          }
        } else {
          ok = TextReader::parse_integer(ent.substr(1), code);
        }
        if (!ok || code <= 0 || code >= 128) fail(line, "unsupported XML character reference &" + std::string(ent) + ";");
        out += static_cast<char>(code);
      } else {
        fail(line, "unknown XML entity &" + std::string(ent) + ";");
      }
      i = semi;
    }
    return out;
  }

  XmlNode element(int depth) {
    if (depth > 64) fail(line_, "XML nested too deeply");
    XmlNode n;
    n.line = line_;
    advance(1);  // '<'
    n.name = name();
    if (n.name == "AppendedData")
      fail(n.line, "appended data is not supported; write the .vtu with ASCII data arrays (ParaView: Data Mode Ascii)");
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size()) fail(n.line, "malformed XML: tag <" + n.name + " is not closed");
      if (starts("/>")) {
        advance(2);
        return n;
      }
      if (s_[pos_] == '>') {
        advance(1);
        break;
      }
      const std::string key = name();
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '=') fail(line_, "malformed XML: expected '=' after attribute " + key);
      advance(1);
      skip_ws();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail(line_, "malformed XML: attribute " + key + " is not quoted");
      const char q = s_[pos_];
      const std::int64_t line = line_;
      advance(1);
      const std::size_t b = pos_;
      const std::size_t e = s_.find(q, pos_);
      if (e == std::string_view::npos) fail(line, "malformed XML: unterminated value of attribute " + key);
      const std::string_view raw = s_.substr(b, e - b);
      if (raw.find('<') != std::string_view::npos) fail(line, "malformed XML: '<' in the value of attribute " + key);
      advance(e + 1 - pos_);
      n.attrs.emplace_back(key, decode(raw, line));
    }
    for (;;) {
      const std::size_t b = pos_;
      const std::int64_t line = line_;
      while (pos_ < s_.size() && s_[pos_] != '<') advance(1);
      if (pos_ > b) n.text.push_back({b, pos_, line});
      if (pos_ >= s_.size()) fail(n.line, "malformed XML: <" + n.name + "> is not closed (the file ends)");
      if (starts("</")) {
        const std::int64_t close_line = line_;
        advance(2);
        const std::string end = name();
        if (end != n.name)
          fail(close_line, "malformed XML: </" + end + "> closes <" + n.name + "> of line " + std::to_string(n.line));
        skip_ws();
        if (pos_ >= s_.size() || s_[pos_] != '>') fail(line_, "malformed XML: expected '>' after </" + end);
        advance(1);
        return n;
      }
      if (starts("<!--")) skip_to("-->", "comment");
      else if (starts("<![CDATA[")) fail(line_, "CDATA sections are not supported");
      else if (starts("<?")) skip_to("?>", "processing instruction");
      else n.children.push_back(element(depth + 1));
    }
  }

  std::string_view s_;
  std::string source_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
};

// ---- interpretation ----

class VtuReader {
public:
  VtuReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings)
      : text_(text), source_(source), warnings_(warnings) {
    raw_.source = source;
  }

  MeshData read() {
    if (text_.find_first_not_of(" \t\r\n") == std::string_view::npos) throw InputError(source_, 1, "empty file (expected an XML VTKFile)");
    XmlParser parser(text_, source_);
    const XmlNode root = parser.document();
    if (root.name != "VTKFile") fail(root.line, "not a VTK XML file (root element <" + root.name + ">)");
    const std::string* type = root.attr("type");
    if (!type) fail(root.line, "VTKFile has no type attribute");
    if (*type != "UnstructuredGrid")
      fail(root.line, "VTKFile type=\"" + *type + "\" is not supported (evomesh reads UnstructuredGrid .vtu files)");
    const XmlNode* grid = child(root, "UnstructuredGrid");
    if (!grid) fail(root.line, "VTKFile has no <UnstructuredGrid>");
    const XmlNode* piece = nullptr;
    for (const XmlNode& c : grid->children) {
      if (c.name != "Piece") continue;
      if (piece) fail(c.line, "several <Piece> elements are not supported");
      piece = &c;
    }
    if (!piece) fail(grid->line, "<UnstructuredGrid> has no <Piece>");
    raw_.end_line = piece->line;
    n_points_ = attr_count(*piece, "NumberOfPoints", 3);
    n_cells_ = attr_count(*piece, "NumberOfCells", 2);  // an offset and a type at least

    const XmlNode* points = child(*piece, "Points");
    if (!points) fail(piece->line, "<Piece> has no <Points>");
    read_points(*points);
    const XmlNode* cell_data = child(*piece, "CellData");
    if (cell_data) read_cell_data(*cell_data);
    const XmlNode* cells = child(*piece, "Cells");
    if (!cells) fail(piece->line, "<Piece> has no <Cells>");
    read_cells(*cells);
    const XmlNode* point_data = child(*piece, "PointData");
    if (point_data) read_point_data(*point_data);
    return io_detail::assemble(std::move(raw_), warnings_);
  }

private:
  [[noreturn]] void fail(std::int64_t line, const std::string& problem) const { throw InputError(source_, line, problem); }

  static const XmlNode* child(const XmlNode& n, std::string_view name) {
    for (const XmlNode& c : n.children)
      if (c.name == name) return &c;
    return nullptr;
  }

  std::int64_t attr_count(const XmlNode& n, const char* key, std::int64_t min_tokens) const {
    const std::string* v = n.attr(key);
    if (!v) fail(n.line, "<" + n.name + "> has no " + key + " attribute");
    std::int64_t c = 0;
    if (!TextReader::parse_integer(*v, c) || c < 0) fail(n.line, std::string(key) + "=\"" + *v + "\" is not a count");
    if (c > static_cast<std::int64_t>(text_.size() / 2) / min_tokens)
      fail(n.line, std::string(key) + "=\"" + *v + "\" is absurd for a file of " + std::to_string(text_.size()) + " bytes");
    if (c >= INT_MAX) fail(n.line, std::string(key) + "=\"" + *v + "\" is too large (32-bit indices)");
    return c;
  }

  std::string array_name(const XmlNode& a) const {
    const std::string* n = a.attr("Name");
    if (n && n->find_first_of(std::string("\"\n\r\0", 4)) != std::string::npos)
      throw InputError(source_, a.line, "DataArray Name contains a quote, a line break or a NUL byte");
    return n ? *n : std::string();
  }

  int components(const XmlNode& a) const {
    const std::string* v = a.attr("NumberOfComponents");
    if (!v) return 1;
    std::int64_t c = 0;
    if (!TextReader::parse_integer(*v, c) || c < 1 || c > 9)
      fail(a.line, "DataArray '" + array_name(a) + "': NumberOfComponents=\"" + *v + "\" (1 to 9 supported)");
    return static_cast<int>(c);
  }

  // Checks format and type; true for integer types.
  bool check_array(const XmlNode& a) const {
    if (a.name != "DataArray") fail(a.line, "expected <DataArray>, found <" + a.name + ">");
    const std::string* format = a.attr("format");
    if (format && *format != "ascii") {
      if (*format == "binary")
        fail(a.line, "DataArray '" + array_name(a) +
                         "' is inline binary (base64), which is not supported; write the .vtu with ASCII data arrays");
      if (*format == "appended")
        fail(a.line, "DataArray '" + array_name(a) +
                         "' uses appended data, which is not supported; write the .vtu with ASCII data arrays");
      fail(a.line, "DataArray '" + array_name(a) + "' has unknown format \"" + *format + "\"");
    }
    const std::string* type = a.attr("type");
    if (!type) fail(a.line, "DataArray '" + array_name(a) + "' has no type");
    static const char* ints[] = {"Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Char", "UChar"};
    for (const char* t : ints)
      if (*type == t) return true;
    if (*type == "Float32" || *type == "Float64") return false;
    fail(a.line, "DataArray '" + array_name(a) + "' has unsupported type \"" + *type + "\"");
  }

  // Calls value(k, reader) for each of the `expected` values of array `a`; exactly `expected` must be there.
  template <class F>
  void read_values(const XmlNode& a, std::size_t expected, F&& value) {
    std::size_t k = 0;
    for (const XmlText& t : a.text) {
      TextReader r(source_, text_.substr(t.begin, t.end - t.begin), t.line);
      while (!r.at_end()) {
        if (k >= expected) {
          r.token("a value");
          r.fail("DataArray '" + array_name(a) + "' has more than the " + std::to_string(expected) + " values expected");
        }
        value(k, r);
        ++k;
      }
    }
    if (k < expected)
      fail(a.line, "DataArray '" + array_name(a) + "' has " + std::to_string(k) + " values, expected " + std::to_string(expected));
  }

  void read_points(const XmlNode& points) {
    const XmlNode* a = nullptr;
    for (const XmlNode& c : points.children)
      if (c.name == "DataArray") {
        if (a) fail(c.line, "<Points> has more than one DataArray");
        a = &c;
      }
    if (!a) fail(points.line, "<Points> has no DataArray");
    check_array(*a);
    if (components(*a) != 3) fail(a->line, "the Points DataArray must have NumberOfComponents=\"3\"");
    const auto np = static_cast<std::size_t>(n_points_);
    raw_.coords.reserve(np);
    raw_.id_to_index.reserve(np);
    std::array<double, 3> p{};
    std::int64_t line = 0;
    read_values(*a, np * 3, [&](std::size_t k, TextReader& r) {
      p[k % 3] = r.real("point coordinate");
      if (k % 3 == 0) line = r.line();
      if (k % 3 == 2) raw_.add_node(r, static_cast<std::int64_t>(k / 3), p, line);
    });
  }

  void read_cell_data(const XmlNode& cd) {
    const XmlNode* tag_array = nullptr;
    for (const XmlNode& c : cd.children)
      if (c.name == "DataArray" && array_name(c) == "tag") tag_array = &c;
    if (!tag_array)
      for (const XmlNode& c : cd.children)
        if (c.name == "DataArray" && array_name(c) == "gmsh:physical") tag_array = &c;
    const auto nc = static_cast<std::size_t>(n_cells_);
    for (const XmlNode& c : cd.children) {
      if (c.name != "DataArray") continue;
      const bool is_int = check_array(c);
      const int comps = components(c);
      if (&c == tag_array) {
        if (!is_int) fail(c.line, "cell data '" + array_name(c) + "' must have an integer type");
        if (comps != 1) fail(c.line, "cell data '" + array_name(c) + "' must have one component");
        tags_.resize(nc);
        read_values(c, nc, [&](std::size_t k, TextReader& r) {
          tags_[k] = static_cast<int>(r.integer_in("cell tag", INT_MIN, INT_MAX));
        });
        continue;
      }
      CellField f;
      f.name = array_name(c);
      f.components = comps;
      f.values.resize(nc * static_cast<std::size_t>(comps));
      read_values(c, f.values.size(), [&](std::size_t k, TextReader& r) { f.values[k] = r.real("cell data value"); });
      raw_.cell_fields.push_back(std::move(f));
    }
  }

  const XmlNode& cells_array(const XmlNode& cells, const char* name) const {
    for (const XmlNode& c : cells.children)
      if (c.name == "DataArray" && array_name(c) == name) {
        if (!check_array(c)) fail(c.line, std::string("the ") + name + " DataArray must have an integer type");
        return c;
      }
    fail(cells.line, std::string("<Cells> has no DataArray named ") + name);
  }

  void read_cells(const XmlNode& cells) {
    const auto nc = static_cast<std::size_t>(n_cells_);
    const XmlNode& conn_a = cells_array(cells, "connectivity");
    const XmlNode& off_a = cells_array(cells, "offsets");
    const XmlNode& type_a = cells_array(cells, "types");
    std::vector<std::int64_t> offsets(nc), types(nc);
    read_values(off_a, nc, [&](std::size_t k, TextReader& r) {
      offsets[k] = r.integer("cell offset");
      const std::int64_t prev = k == 0 ? 0 : offsets[k - 1];
      if (offsets[k] < prev) r.fail("cell " + std::to_string(k) + ": offset " + std::to_string(offsets[k]) + " is smaller than the previous one");
    });
    read_values(type_a, nc, [&](std::size_t k, TextReader& r) { types[k] = r.integer("cell type"); });
    const std::int64_t n_conn = nc == 0 ? 0 : offsets.back();
    if (n_conn > static_cast<std::int64_t>(text_.size() / 2))
      fail(off_a.line, "the last offset " + std::to_string(n_conn) + " is absurd for a file of " +
                           std::to_string(text_.size()) + " bytes");
    std::vector<std::int64_t> conn(static_cast<std::size_t>(n_conn));
    std::vector<std::int64_t> lines(nc, conn_a.line);
    std::size_t cell = 0;
    read_values(conn_a, conn.size(), [&](std::size_t k, TextReader& r) {
      conn[k] = r.integer("cell connectivity");
      while (cell < nc && static_cast<std::size_t>(cell == 0 ? 0 : offsets[cell - 1]) <= k) {
        if (static_cast<std::size_t>(cell == 0 ? 0 : offsets[cell - 1]) == k) lines[cell] = r.line();
        ++cell;
      }
    });
    if (!tags_.empty() && tags_.size() != nc) fail(cells.line, "cell tags do not match NumberOfCells");
    for (std::size_t c = 0; c < nc; ++c) {
      const std::int64_t begin = c == 0 ? 0 : offsets[c - 1];
      const std::int64_t n = offsets[c] - begin;
      int dim;
      std::int64_t want;
      switch (types[c]) {
        case 1: dim = 0; want = 1; break;
        case 2: dim = 0; want = -1; break;
        case 3: dim = 1; want = 2; break;
        case 5: dim = 2; want = 3; break;
        case 10: dim = 3; want = 4; break;
        default: unsupported(c, types[c], lines[c]);
      }
      if (want > 0 && n != want)
        fail(lines[c], "cell " + std::to_string(c) + ": a " + (dim == 0 ? "vertex" : io_detail::cell_word(dim)) + " has " +
                           std::to_string(want) + " points, not " + std::to_string(n));
      std::int64_t ids[4] = {0, 0, 0, 0};
      std::int32_t idx[4] = {0, 0, 0, 0};
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t p = conn[static_cast<std::size_t>(begin + k)];
        if (p < 0 || p >= n_points_)
          fail(lines[c], "cell " + std::to_string(c) + " names point " + std::to_string(p) + ", which does not exist (" +
                             std::to_string(n_points_) + " points)");
        if (k < 4) {
          ids[k] = p;
          idx[k] = static_cast<std::int32_t>(p);
        }
      }
      if (dim > 0) {
        const int rep = io_detail::repeated_entry(ids, dim + 1);
        if (rep >= 0) fail(lines[c], "cell " + std::to_string(c) + " repeats point " + std::to_string(ids[rep]));
      }
      raw_.add_cell(dim, idx, tags_.empty() ? 0 : tags_[c], lines[c]);
    }
  }

  [[noreturn]] void unsupported(std::size_t c, std::int64_t type, std::int64_t line) const {
    const char* name = nullptr;
    switch (type) {
      case 4: name = "polyline"; break;
      case 6: name = "triangle strip"; break;
      case 7: name = "polygon"; break;
      case 8: name = "pixel"; break;
      case 9: name = "quad"; break;
      case 11: name = "voxel"; break;
      case 12: name = "hexahedron"; break;
      case 13: name = "wedge"; break;
      case 14: name = "pyramid"; break;
      case 21: name = "quadratic edge"; break;
      case 22: name = "quadratic triangle"; break;
      case 23: name = "quadratic quad"; break;
      case 24: name = "quadratic tetra"; break;
      case 25: name = "quadratic hexahedron"; break;
      case 42: name = "polyhedron"; break;
      default: break;
    }
    if (!name) fail(line, "cell " + std::to_string(c) + ": unknown VTK cell type " + std::to_string(type));
    fail(line, "cell " + std::to_string(c) + ": VTK type " + std::to_string(type) + " (" + name +
                   ") is not supported (evomesh reads lines, triangles and tetrahedra)");
  }

  void read_point_data(const XmlNode& pd) {
    const auto np = static_cast<std::size_t>(n_points_);
    for (const XmlNode& c : pd.children) {
      if (c.name != "DataArray") continue;
      check_array(c);
      io_detail::RawPointField f;
      f.line = c.line;
      f.field.name = array_name(c);
      if (f.field.name.empty()) f.field.name = "field" + std::to_string(raw_.point_fields.size() + 1);
      f.field.components = components(c);
      std::vector<double>& v = f.field.values;
      v.resize(np * static_cast<std::size_t>(f.field.components));
      read_values(c, v.size(), [&](std::size_t k, TextReader& r) { v[k] = r.real("point data value"); });
      raw_.add_point_field(std::move(f), warnings_);
    }
  }

  std::string_view text_;
  std::string source_;
  std::vector<std::string>& warnings_;
  RawMesh raw_;
  std::int64_t n_points_ = 0, n_cells_ = 0;
  std::vector<int> tags_;
};

void append_array_open(std::string& out, const char* type, const std::string& name, int comps) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"" + io_detail::xml_escape(name) + "\"";
  if (comps != 1) {
    out += " NumberOfComponents=\"";
    io_detail::append_int(out, comps);
    out += "\"";
  }
  out += " format=\"ascii\">\n";
}

const char* const array_close = "        </DataArray>\n";

}  // namespace

MeshData read_vtu(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  VtuReader reader(text, source, warnings);
  return reader.read();
}

MeshData read_vtu_file(const std::string& path, std::vector<std::string>& warnings) {
  const std::string text = read_text_file(path);
  return read_vtu(text, path, warnings);
}

std::string vtu_text(const MeshData& m, const std::string& path_for_messages) {
  io_detail::check_writable(m, path_for_messages);
  for (const CellField& f : m.cell_fields)
    if (f.name == "tag")
      throw std::invalid_argument(path_for_messages + ": cannot write this mesh: a cell field may not be called 'tag'");
  const int nv = m.dim + 1, nf = m.dim;
  const std::size_t ne = m.n_elements(), nb = m.n_facets(), np = m.n_points();
  std::string out;
  out.reserve(np * 64 + (ne + nb) * 48 + 1024);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"";
  io_detail::append_int(out, static_cast<std::int64_t>(np));
  out += "\" NumberOfCells=\"";
  io_detail::append_int(out, static_cast<std::int64_t>(ne + nb));
  out += "\">\n";

  out += "      <PointData>\n";
  for (const PointField& f : m.point_fields) {
    const int c = io_detail::padded_components(f.components);
    append_array_open(out, "Float64", f.name, c);
    for (std::size_t i = 0; i < np; ++i) {
      out += "         ";
      for (int k = 0; k < c; ++k) {
        out += ' ';
        io_detail::append_double(
            out, k < f.components ? f.values[i * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(k)] : 0.0);
      }
      out += '\n';
    }
    out += array_close;
  }
  out += "      </PointData>\n";

  out += "      <CellData>\n";
  append_array_open(out, "Int32", "tag", 1);
  for (std::size_t e = 0; e < ne; ++e) {
    out += "          ";
    io_detail::append_int(out, m.element_tags.empty() ? 0 : m.element_tags[e]);
    out += '\n';
  }
  for (std::size_t f = 0; f < nb; ++f) {
    out += "          ";
    io_detail::append_int(out, m.facet_tags.empty() ? 0 : m.facet_tags[f]);
    out += '\n';
  }
  out += array_close;
  for (const CellField& f : m.cell_fields) {
    append_array_open(out, "Float64", f.name, f.components);
    const auto c = static_cast<std::size_t>(f.components);
    for (std::size_t e = 0; e < ne; ++e) {
      out += "         ";
      for (std::size_t k = 0; k < c; ++k) {
        out += ' ';
        io_detail::append_double(out, f.values[e * c + k]);
      }
      out += '\n';
    }
    for (std::size_t b = 0; b < nb; ++b) {
      out += "         ";
      for (std::size_t k = 0; k < c; ++k) out += " 0";
      out += '\n';
    }
    out += array_close;
  }
  out += "      </CellData>\n";

  out += "      <Points>\n";
  append_array_open(out, "Float64", "Points", 3);
  for (const auto& p : m.points) {
    out += "          ";
    io_detail::append_double(out, p[0]);
    out += ' ';
    io_detail::append_double(out, p[1]);
    out += ' ';
    io_detail::append_double(out, p[2]);
    out += '\n';
  }
  out += array_close;
  out += "      </Points>\n";

  out += "      <Cells>\n";
  append_array_open(out, "Int64", "connectivity", 1);
  auto put_cells = [&](const std::vector<std::int32_t>& cells, std::size_t n, int per) {
    for (std::size_t c = 0; c < n; ++c) {
      out += "         ";
      for (int k = 0; k < per; ++k) {
        out += ' ';
        io_detail::append_int(out, cells[c * static_cast<std::size_t>(per) + static_cast<std::size_t>(k)]);
      }
      out += '\n';
    }
  };
  put_cells(m.elements, ne, nv);
  put_cells(m.facets, nb, nf);
  out += array_close;
  append_array_open(out, "Int64", "offsets", 1);
  std::int64_t offset = 0;
  for (std::size_t c = 0; c < ne + nb; ++c) {
    offset += c < ne ? nv : nf;
    out += "          ";
    io_detail::append_int(out, offset);
    out += '\n';
  }
  out += array_close;
  append_array_open(out, "UInt8", "types", 1);
  const char* elem_type = m.dim == 2 ? "          5\n" : "          10\n";
  const char* facet_type = m.dim == 2 ? "          3\n" : "          5\n";
  for (std::size_t e = 0; e < ne; ++e) out += elem_type;
  for (std::size_t b = 0; b < nb; ++b) out += facet_type;
  out += array_close;
  out += "      </Cells>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

void write_vtu(const std::string& path, const MeshData& mesh) {
  io_detail::write_file_atomically(path, vtu_text(mesh, path));
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file) {
  std::string out = "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [t, file] : time_and_file) {
    if (!std::isfinite(t)) throw std::invalid_argument(path + ": cannot write a .pvd with a non-finite time");
    out += "    <DataSet timestep=\"";
    io_detail::append_double(out, t);
    out += "\" group=\"\" part=\"0\" file=\"" + io_detail::xml_escape(file) + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  io_detail::write_file_atomically(path, out);
}

}  // namespace evomesh
