// Gmsh ASCII .msh 2.2 / 4.1 reader and writer: see gmsh.h for the supported subset.
#include "io/gmsh.h"

#include <algorithm>
#include <climits>
#include <map>
#include <set>
#include <utility>

#include "common/error.h"
#include "io/format_support.h"
#include "io/text_reader.h"

namespace evomesh {

using io_detail::RawMesh;

namespace {

struct GmshType {
  int dim;            // -1: not supported by evomesh
  const char* name;
};

// The Gmsh element types, for reading (1, 2, 4, 15) and for naming the others in messages.
GmshType gmsh_type(std::int64_t type) {
  switch (type) {
    case 1: return {1, "2-node line"};
    case 2: return {2, "3-node triangle"};
    case 3: return {-1, "4-node quadrangle"};
    case 4: return {3, "4-node tetrahedron"};
    case 5: return {-1, "8-node hexahedron"};
    case 6: return {-1, "6-node prism"};
    case 7: return {-1, "5-node pyramid"};
    case 8: return {-1, "3-node second order line"};
    case 9: return {-1, "6-node second order triangle"};
    case 10: return {-1, "9-node second order quadrangle"};
    case 11: return {-1, "10-node second order tetrahedron"};
    case 12: return {-1, "27-node second order hexahedron"};
    case 13: return {-1, "18-node second order prism"};
    case 14: return {-1, "14-node second order pyramid"};
    case 15: return {0, "1-node point"};
    case 16: return {-1, "8-node second order quadrangle"};
    case 17: return {-1, "20-node second order hexahedron"};
    case 18: return {-1, "15-node second order prism"};
    case 19: return {-1, "13-node second order pyramid"};
    case 20: return {-1, "9-node third order incomplete triangle"};
    case 21: return {-1, "10-node third order triangle"};
    case 22: return {-1, "12-node fourth order incomplete triangle"};
    case 23: return {-1, "15-node fourth order triangle"};
    case 24: return {-1, "15-node fifth order incomplete triangle"};
    case 25: return {-1, "21-node fifth order triangle"};
    case 26: return {-1, "4-node third order line"};
    case 27: return {-1, "5-node fourth order line"};
    case 28: return {-1, "6-node fifth order line"};
    case 29: return {-1, "20-node third order tetrahedron"};
    case 30: return {-1, "35-node fourth order tetrahedron"};
    case 31: return {-1, "56-node fifth order tetrahedron"};
    case 92: return {-1, "64-node third order hexahedron"};
    case 93: return {-1, "125-node fourth order hexahedron"};
    default: return {-1, nullptr};
  }
}

[[noreturn]] void unsupported_type(const TextReader& r, std::int64_t line, std::int64_t element, std::int64_t type) {
  const GmshType t = gmsh_type(type);
  if (t.name == nullptr)
    r.fail_at(line, "element " + std::to_string(element) + ": unknown element type " + std::to_string(type));
  r.fail_at(line, "element " + std::to_string(element) + ": type " + std::to_string(type) + " (" + t.name +
                      ") is not supported (evomesh reads lines, triangles and tetrahedra)");
}

class GmshReader {
public:
  GmshReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings)
      : r_(source, text), warnings_(warnings) {
    raw_.source = source;
  }

  MeshData read() {
    header();
    while (!r_.at_end()) {
      const std::string_view t = r_.token("a section");
      if (t == "$PhysicalNames") {
        physical_names();
      } else if (t == "$Entities" && v41_) {
        entities();
      } else if (t == "$Nodes") {
        if (have_nodes_) r_.fail("second $Nodes section");
        have_nodes_ = true;
        if (v41_) nodes41(); else nodes22();
      } else if (t == "$Elements") {
        if (!have_nodes_) r_.fail("$Elements before $Nodes");
        if (have_elements_) r_.fail("second $Elements section");
        have_elements_ = true;
        if (v41_) elements41(); else elements22();
        raw_.end_line = r_.line();
      } else if (t == "$NodeData") {
        node_data();
      } else if (t.size() > 1 && t[0] == '$' && t.compare(0, 4, "$End") != 0) {
        skip_section(t);
      } else {
        r_.fail("unexpected " + quote_token(t) + " between sections");
      }
    }
    if (!have_nodes_) r_.fail("no $Nodes section");
    if (!have_elements_) r_.fail("no $Elements section");
    return io_detail::assemble(std::move(raw_), warnings_);
  }

private:
  void header() {
    if (r_.at_end()) r_.fail_at(1, "empty file (expected $MeshFormat)");
    const std::string_view first = r_.token("$MeshFormat");
    if (first == "$NOD" || first == "$NOE")
      r_.fail("MSH version 1 ($NOD) is not supported (evomesh reads 2.2 and 4.1; convert with gmsh -format msh41)");
    if (first != "$MeshFormat")
      r_.fail("not a Gmsh .msh file: expected $MeshFormat, found " + quote_token(first));
    const std::string_view version = r_.token("the MSH version");
    double v = 0;
    if (!TextReader::parse_real(version, v)) r_.fail("bad MSH version " + quote_token(version));
    if (v == 2.0 || v == 2.1 || v == 2.2) {
      v41_ = false;
    } else if (v == 4.1) {
      v41_ = true;
    } else {
      r_.fail("MSH version " + std::string(version) +
              " is not supported (evomesh reads 2.2 and 4.1; convert with gmsh -format msh41 or msh22)");
    }
    const std::int64_t file_type = r_.integer("the MSH file-type");
    if (file_type == 1) r_.fail("binary .msh is not supported; write ASCII (gmsh -format msh41 or -bin 0)");
    if (file_type != 0) r_.fail("unknown MSH file-type " + std::to_string(file_type) + " (0 is ASCII)");
    r_.integer("the MSH data-size");
    r_.expect("$EndMeshFormat");
  }

  // Fails on a '$' token where a record was expected (a count larger than the records).
  void no_section_end(const char* section, std::int64_t declared, std::int64_t found) {
    const std::string_view p = r_.peek();
    if (!p.empty() && p[0] == '$') {
      r_.token("a record");
      r_.fail(std::string(section) + " count mismatch: " + std::to_string(declared) + " declared, " +
              std::to_string(found) + " found before " + std::string(p));
    }
  }

  void end_of(const char* end_word, const char* section, std::int64_t declared) {
    const std::string_view p = r_.peek();
    if (!p.empty() && p != end_word && p[0] != '$') {
      r_.token("a record");
      r_.fail(std::string(section) + " count mismatch: more records than the " + std::to_string(declared) +
              " declared (expected " + end_word + ")");
    }
    r_.expect(end_word);
  }

  int tag_value(const char* what) {
    return static_cast<int>(r_.integer_in(what, INT_MIN, INT_MAX));
  }

  void skip_section(std::string_view name) {
    const std::int64_t line = r_.line();
    const std::string end = "$End" + std::string(name.substr(1));
    if (!r_.skip_past(end))
      r_.fail_at(line, "section " + std::string(name) + " is not closed (missing " + end + ")");
  }

  void physical_names() {
    const std::int64_t n = r_.count("number of physical names", 3);
    for (std::int64_t i = 0; i < n; ++i) {
      no_section_end("$PhysicalNames", n, i);
      io_detail::RawName name;
      name.dim = static_cast<int>(r_.integer_in("physical dimension", 0, 3));
      name.line = r_.line();
      name.tag = tag_value("physical tag");
      name.name = r_.quoted("physical name");
      if (name.name.find_first_of(std::string("\"\n\r\0", 4)) != std::string::npos)
        r_.fail("physical name contains a quote, a line break or a NUL byte");
      raw_.names.push_back(std::move(name));
    }
    end_of("$EndPhysicalNames", "$PhysicalNames", n);
  }

  void entities() {
    have_entities_ = true;
    std::int64_t n[4];
    n[0] = r_.count("number of point entities", 5);
    n[1] = r_.count("number of curve entities", 9);
    n[2] = r_.count("number of surface entities", 9);
    n[3] = r_.count("number of volume entities", 9);
    std::int64_t found = 0;
    for (int dim = 0; dim < 4; ++dim) {
      for (std::int64_t i = 0; i < n[dim]; ++i, ++found) {
        no_section_end("$Entities", n[0] + n[1] + n[2] + n[3], found);
        const std::int64_t tag = r_.integer("entity tag");
        const int n_box = dim == 0 ? 3 : 6;  // a point has X Y Z, the others a bounding box
        for (int k = 0; k < n_box; ++k) {
          const std::string_view t = r_.token("entity bounding box");
          double x;
          if (!TextReader::parse_real(t, x)) r_.fail("bad entity bounding box value " + quote_token(t));
        }
        const std::int64_t n_phys = r_.count("number of physical tags", 1);
        int physical = 0;
        for (std::int64_t k = 0; k < n_phys; ++k) {
          const int p = tag_value("physical tag");
          if (k == 0) physical = p;
        }
        if (dim > 0) {
          const std::int64_t n_bound = r_.count("number of bounding entities", 1);
          for (std::int64_t k = 0; k < n_bound; ++k) r_.integer("bounding entity tag");
        }
        if (!entity_tags_.emplace(std::make_pair(dim, tag), physical).second)
          r_.fail("entity (dimension " + std::to_string(dim) + ", tag " + std::to_string(tag) + ") listed twice");
      }
    }
    end_of("$EndEntities", "$Entities", n[0] + n[1] + n[2] + n[3]);
  }

  std::int64_t node_id() {
    const std::int64_t id = r_.integer("node id");
    if (id < 0) r_.fail("negative node id " + std::to_string(id));
    return id;
  }

  std::array<double, 3> xyz() {
    std::array<double, 3> p;
    p[0] = r_.real("node x coordinate");
    p[1] = r_.real("node y coordinate");
    p[2] = r_.real("node z coordinate");
    return p;
  }

  void nodes22() {
    const std::int64_t n = r_.count("number of nodes", 4);
    raw_.coords.reserve(static_cast<std::size_t>(n));
    raw_.id_to_index.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      no_section_end("$Nodes", n, i);
      const std::int64_t id = node_id();
      const std::int64_t line = r_.line();
      raw_.add_node(r_, id, xyz(), line);
    }
    end_of("$EndNodes", "$Nodes", n);
  }

  void nodes41() {
    const std::int64_t n_blocks = r_.count("number of node blocks", 4);
    const std::int64_t total = r_.count("number of nodes", 4);
    const std::int64_t header_line = r_.line();
    r_.integer("minimum node tag");
    r_.integer("maximum node tag");
    raw_.coords.reserve(static_cast<std::size_t>(total));
    raw_.id_to_index.reserve(static_cast<std::size_t>(total));
    std::int64_t seen = 0;
    std::vector<std::int64_t> ids;
    for (std::int64_t b = 0; b < n_blocks; ++b) {
      no_section_end("$Nodes block", n_blocks, b);
      const int dim = static_cast<int>(r_.integer_in("node block entity dimension", 0, 3));
      r_.integer("node block entity tag");
      const int parametric = static_cast<int>(r_.integer_in("node block parametric flag", 0, 1));
      const int n_param = parametric ? dim : 0;
      const std::int64_t n = r_.count("number of nodes in block", 4 + n_param);
      if (seen + n > total)
        r_.fail("$Nodes count mismatch: the blocks hold more than the " + std::to_string(total) + " nodes declared");
      ids.resize(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) {
        no_section_end("$Nodes block", n, i);
        ids[static_cast<std::size_t>(i)] = node_id();
      }
      for (std::int64_t i = 0; i < n; ++i) {
        no_section_end("$Nodes block coordinates", n, i);
        const std::array<double, 3> p = xyz();
        const std::int64_t line = r_.line();
        for (int k = 0; k < n_param; ++k) r_.real("parametric coordinate");
        raw_.add_node(r_, ids[static_cast<std::size_t>(i)], p, line);
      }
      seen += n;
    }
    if (seen != total)
      r_.fail_at(header_line, "$Nodes count mismatch: " + std::to_string(total) + " nodes declared, the blocks hold " +
              std::to_string(seen));
    end_of("$EndNodes", "$Nodes", n_blocks);
  }

  // Reads the dim+1 node ids of element `element` and adds it.
  void element_nodes(int dim, std::int64_t element, int tag, std::int64_t line) {
    std::int64_t ids[4];
    std::int32_t idx[4];
    for (int k = 0; k <= dim; ++k) {
      ids[k] = r_.integer("element node id");
      idx[k] = raw_.find_node(ids[k]);
      if (idx[k] < 0)
        r_.fail("element " + std::to_string(element) + " names node " + std::to_string(ids[k]) +
                ", which does not exist");
    }
    const int rep = io_detail::repeated_entry(ids, dim + 1);
    if (rep >= 0)
      r_.fail("element " + std::to_string(element) + " repeats node " + std::to_string(ids[rep]));
    raw_.add_cell(dim, idx, tag, line);
  }

  void elements22() {
    const std::int64_t n = r_.count("number of elements", 4);
    for (std::int64_t i = 0; i < n; ++i) {
      no_section_end("$Elements", n, i);
      const std::int64_t id = r_.integer("element id");
      const std::int64_t line = r_.line();
      const std::int64_t type = r_.integer("element type");
      const GmshType t = gmsh_type(type);
      if (t.dim < 0) unsupported_type(r_, line, id, type);
      const std::int64_t n_tags = r_.count("number of element tags", 1);
      int tag = 0;
      for (std::int64_t k = 0; k < n_tags; ++k) {
        const int v = tag_value("element tag");
        if (k == 0) tag = v;
      }
      element_nodes(t.dim, id, tag, line);
    }
    end_of("$EndElements", "$Elements", n);
  }

  void elements41() {
    const std::int64_t n_blocks = r_.count("number of element blocks", 4);
    const std::int64_t total = r_.count("number of elements", 2);
    const std::int64_t header_line = r_.line();
    r_.integer("minimum element tag");
    r_.integer("maximum element tag");
    std::int64_t seen = 0;
    for (std::int64_t b = 0; b < n_blocks; ++b) {
      no_section_end("$Elements block", n_blocks, b);
      const int entity_dim = static_cast<int>(r_.integer_in("element block entity dimension", 0, 3));
      const std::int64_t block_line = r_.line();
      const std::int64_t entity = r_.integer("element block entity tag");
      const std::int64_t type = r_.integer("element type");
      const GmshType t = gmsh_type(type);
      const std::int64_t n = r_.count("number of elements in block", t.dim < 0 ? 2 : t.dim + 2);
      if (seen + n > total)
        r_.fail("$Elements count mismatch: the blocks hold more than the " + std::to_string(total) +
                " elements declared");
      if (t.dim < 0 && n > 0) {
        const std::int64_t id = r_.integer("element id");
        unsupported_type(r_, r_.line(), id, type);
      }
      int tag = 0;
      if (have_entities_) {
        const auto it = entity_tags_.find(std::make_pair(entity_dim, entity));
        if (it == entity_tags_.end())
          r_.fail_at(block_line, "element block refers to entity (dimension " + std::to_string(entity_dim) + ", tag " +
                                     std::to_string(entity) + "), which $Entities does not list");
        tag = it->second;
      }
      for (std::int64_t i = 0; i < n; ++i) {
        no_section_end("$Elements block", n, i);
        const std::int64_t id = r_.integer("element id");
        element_nodes(t.dim, id, tag, r_.line());
      }
      seen += n;
    }
    if (seen != total)
      r_.fail_at(header_line, "$Elements count mismatch: " + std::to_string(total) + " elements declared, the blocks hold " +
              std::to_string(seen));
    end_of("$EndElements", "$Elements", n_blocks);
  }

  void node_data() {
    const std::int64_t start = r_.line();
    if (!have_nodes_) r_.fail("$NodeData before $Nodes");
    const std::int64_t n_strings = r_.count("number of string tags", 1);
    std::string name;
    for (std::int64_t k = 0; k < n_strings; ++k) {
      std::string s = r_.quoted("string tag");
      if (k == 0 && s.find_first_of(std::string("\"\n\r\0", 4)) != std::string::npos)
        r_.fail("$NodeData field name contains a quote, a line break or a NUL byte");
      if (k == 0) name = std::move(s);
    }
    if (n_strings == 0) name = "field" + std::to_string(raw_.point_fields.size() + 1);
    const std::int64_t n_reals = r_.count("number of real tags", 1);
    for (std::int64_t k = 0; k < n_reals; ++k) r_.real("real tag");
    const std::int64_t n_ints = r_.count("number of integer tags", 1);
    if (n_ints < 3) r_.fail("$NodeData needs 3 integer tags (time step, components, count), found " + std::to_string(n_ints));
    std::int64_t ints[3] = {0, 0, 0};
    for (std::int64_t k = 0; k < n_ints; ++k) {
      const std::int64_t v = r_.integer("integer tag");
      if (k < 3) ints[k] = v;
      if (k == 1 && (v < 1 || v > 9)) r_.fail("node data '" + name + "': " + std::to_string(v) + " components (1 to 9)");
    }
    const int comps = static_cast<int>(ints[1]);
    const std::int64_t n = ints[2];
    r_.check_count("node data count", n, 1 + comps);
    io_detail::RawPointField f;
    f.field.name = name;
    f.field.components = comps;
    f.sparse = true;
    f.line = start;
    f.nodes.reserve(static_cast<std::size_t>(n));
    f.field.values.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(comps));
    seen_.resize(raw_.coords.size(), 0);
    for (std::int64_t i = 0; i < n; ++i) {
      no_section_end("$NodeData", n, i);
      const std::int64_t id = r_.integer("node id");
      const std::int32_t idx = raw_.find_node(id);
      if (idx < 0) r_.fail("node data '" + name + "': node " + std::to_string(id) + " does not exist");
      if (seen_[static_cast<std::size_t>(idx)]) r_.fail("node data '" + name + "': node " + std::to_string(id) + " listed twice");
      seen_[static_cast<std::size_t>(idx)] = 1;
      f.nodes.push_back(idx);
      for (int c = 0; c < comps; ++c) f.field.values.push_back(r_.real("node data value"));
    }
    for (std::int32_t idx : f.nodes) seen_[static_cast<std::size_t>(idx)] = 0;
    end_of("$EndNodeData", "$NodeData", n);
    raw_.add_point_field(std::move(f), warnings_);
  }

  TextReader r_;
  std::vector<std::string>& warnings_;
  RawMesh raw_;
  bool v41_ = false;
  bool have_nodes_ = false, have_elements_ = false, have_entities_ = false;
  std::map<std::pair<int, std::int64_t>, int> entity_tags_;  // (dim, entity) -> first physical tag
  std::vector<char> seen_;  // $NodeData: nodes listed in the current section
};

// ---- writing ----

struct EntityInfo {
  int tag = 0;                   // the physical tag
  std::array<double, 6> box{};   // min xyz, max xyz
};

// Distinct tags of `tags` in increasing order, with the bounding box of the cells that carry them.
std::vector<EntityInfo> entities_of(const MeshData& m, const std::vector<std::int32_t>& cells, const std::vector<int>& tags,
                                    int per_cell) {
  std::map<int, EntityInfo> by_tag;
  const std::size_t n = per_cell > 0 ? cells.size() / static_cast<std::size_t>(per_cell) : 0;
  for (std::size_t c = 0; c < n; ++c) {
    const int tag = tags.empty() ? 0 : tags[c];
    auto ins = by_tag.emplace(tag, EntityInfo{});
    EntityInfo& e = ins.first->second;
    for (int k = 0; k < per_cell; ++k) {
      const auto& p = m.points[static_cast<std::size_t>(cells[c * static_cast<std::size_t>(per_cell) + static_cast<std::size_t>(k)])];
      for (int d = 0; d < 3; ++d) {
        if (ins.second && k == 0) {
          e.box[d] = p[d];
          e.box[d + 3] = p[d];
        }
        e.box[d] = std::min(e.box[d], p[d]);
        e.box[d + 3] = std::max(e.box[d + 3], p[d]);
      }
    }
    e.tag = tag;
  }
  std::vector<EntityInfo> out;
  for (auto& kv : by_tag) out.push_back(kv.second);
  return out;
}

int entity_number(const std::vector<EntityInfo>& ents, int tag) {
  for (std::size_t i = 0; i < ents.size(); ++i)
    if (ents[i].tag == tag) return static_cast<int>(i) + 1;
  return 0;
}

void append_physical_names(std::string& out, const MeshData& m) {
  const int dim = m.dim;
  std::set<int> elem_tags(m.element_tags.begin(), m.element_tags.end());
  std::set<int> facet_tags(m.facet_tags.begin(), m.facet_tags.end());
  std::vector<std::pair<int, std::pair<int, const std::string*>>> entries;  // (dim, (tag, name))
  for (const auto& [tag, name] : m.tag_names) {
    if (tag == 0) continue;
    const bool in_elems = elem_tags.count(tag) > 0, in_facets = facet_tags.count(tag) > 0;
    if (in_facets || !in_elems) entries.push_back({dim - 1, {tag, &name}});
    if (in_elems) entries.push_back({dim, {tag, &name}});
  }
  if (entries.empty()) return;
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.first < b.second.first;
  });
  out += "$PhysicalNames\n";
  io_detail::append_int(out, static_cast<std::int64_t>(entries.size()));
  out += '\n';
  for (const auto& e : entries) {
    io_detail::append_int(out, e.first);
    out += ' ';
    io_detail::append_int(out, e.second.first);
    out += " \"" + *e.second.second + "\"\n";
  }
  out += "$EndPhysicalNames\n";
}

void append_node_data(std::string& out, const MeshData& m) {
  for (const PointField& f : m.point_fields) {
    const int c = io_detail::padded_components(f.components);
    out += "$NodeData\n1\n\"" + f.name + "\"\n1\n0\n3\n0\n";
    io_detail::append_int(out, c);
    out += '\n';
    io_detail::append_int(out, static_cast<std::int64_t>(m.n_points()));
    out += '\n';
    for (std::size_t i = 0; i < m.n_points(); ++i) {
      io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
      for (int k = 0; k < c; ++k) {
        out += ' ';
        io_detail::append_double(
            out, k < f.components ? f.values[i * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(k)] : 0.0);
      }
      out += '\n';
    }
    out += "$EndNodeData\n";
  }
}

void append_xyz(std::string& out, const std::array<double, 3>& p) {
  io_detail::append_double(out, p[0]);
  out += ' ';
  io_detail::append_double(out, p[1]);
  out += ' ';
  io_detail::append_double(out, p[2]);
}

}  // namespace

MeshData read_gmsh(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  GmshReader reader(text, source, warnings);
  return reader.read();
}

MeshData read_gmsh_file(const std::string& path, std::vector<std::string>& warnings) {
  const std::string text = read_text_file(path);
  return read_gmsh(text, path, warnings);
}

std::string gmsh_text(const MeshData& m, GmshVersion version, const std::string& path_for_messages) {
  io_detail::check_writable(m, path_for_messages);
  const int dim = m.dim;
  const int nv = dim + 1, nf = dim;
  const std::size_t ne = m.n_elements(), nb = m.n_facets(), np = m.n_points();
  auto elem_tag = [&](std::size_t e) { return m.element_tags.empty() ? 0 : m.element_tags[e]; };
  auto facet_tag = [&](std::size_t f) { return m.facet_tags.empty() ? 0 : m.facet_tags[f]; };
  const std::vector<EntityInfo> elem_ents = entities_of(m, m.elements, m.element_tags, nv);
  const std::vector<EntityInfo> facet_ents = entities_of(m, m.facets, m.facet_tags, nf);
  const int elem_type = dim == 2 ? 2 : 4;
  const int facet_type = dim == 2 ? 1 : 2;

  std::string out;
  out.reserve(np * 64 + (ne + nb) * 40 + 256);
  out += version == GmshVersion::V41 ? "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" : "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  append_physical_names(out, m);

  if (version == GmshVersion::V22) {
    out += "$Nodes\n";
    io_detail::append_int(out, static_cast<std::int64_t>(np));
    out += '\n';
    for (std::size_t i = 0; i < np; ++i) {
      io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
      out += ' ';
      append_xyz(out, m.points[i]);
      out += '\n';
    }
    out += "$EndNodes\n$Elements\n";
    io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
    out += '\n';
    std::int64_t id = 1;
    auto put = [&](int type, int tag, int entity, const std::int32_t* v, int n) {
      io_detail::append_int(out, id++);
      out += ' ';
      io_detail::append_int(out, type);
      out += " 2 ";
      io_detail::append_int(out, tag);
      out += ' ';
      io_detail::append_int(out, entity);
      for (int k = 0; k < n; ++k) {
        out += ' ';
        io_detail::append_int(out, static_cast<std::int64_t>(v[k]) + 1);
      }
      out += '\n';
    };
    for (std::size_t f = 0; f < nb; ++f)
      put(facet_type, facet_tag(f), entity_number(facet_ents, facet_tag(f)), &m.facets[f * static_cast<std::size_t>(nf)], nf);
    for (std::size_t e = 0; e < ne; ++e)
      put(elem_type, elem_tag(e), entity_number(elem_ents, elem_tag(e)), &m.elements[e * static_cast<std::size_t>(nv)], nv);
    out += "$EndElements\n";
  } else {
    // $Entities: counts of points, curves, surfaces, volumes.
    out += "$Entities\n0 ";
    const std::size_t counts[3] = {dim == 2 ? facet_ents.size() : 0,
                                   dim == 2 ? elem_ents.size() : facet_ents.size(),
                                   dim == 2 ? 0 : elem_ents.size()};
    io_detail::append_int(out, static_cast<std::int64_t>(counts[0]));
    out += ' ';
    io_detail::append_int(out, static_cast<std::int64_t>(counts[1]));
    out += ' ';
    io_detail::append_int(out, static_cast<std::int64_t>(counts[2]));
    out += '\n';
    for (const std::vector<EntityInfo>* ents : {&facet_ents, &elem_ents}) {
      for (std::size_t i = 0; i < ents->size(); ++i) {
        const EntityInfo& e = (*ents)[i];
        io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
        for (double x : e.box) {
          out += ' ';
          io_detail::append_double(out, x);
        }
        out += e.tag == 0 ? " 0" : " 1 ";
        if (e.tag != 0) io_detail::append_int(out, e.tag);
        out += " 0\n";
      }
    }
    out += "$EndEntities\n$Nodes\n1 ";
    io_detail::append_int(out, static_cast<std::int64_t>(np));
    out += " 1 ";
    io_detail::append_int(out, static_cast<std::int64_t>(np));
    out += '\n';
    io_detail::append_int(out, dim);
    out += " 1 0 ";
    io_detail::append_int(out, static_cast<std::int64_t>(np));
    out += '\n';
    for (std::size_t i = 0; i < np; ++i) {
      io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
      out += '\n';
    }
    for (std::size_t i = 0; i < np; ++i) {
      append_xyz(out, m.points[i]);
      out += '\n';
    }
    out += "$EndNodes\n";

    // Element blocks: runs of equal tags, facets first.
    struct Block { int entity_dim, entity, type; std::size_t first, count; bool facets; };
    std::vector<Block> blocks;
    for (std::size_t f = 0; f < nb; ++f) {
      if (f == 0 || facet_tag(f) != facet_tag(f - 1))
        blocks.push_back({dim - 1, entity_number(facet_ents, facet_tag(f)), facet_type, f, 0, true});
      ++blocks.back().count;
    }
    for (std::size_t e = 0; e < ne; ++e) {
      if (e == 0 || elem_tag(e) != elem_tag(e - 1))
        blocks.push_back({dim, entity_number(elem_ents, elem_tag(e)), elem_type, e, 0, false});
      ++blocks.back().count;
    }
    out += "$Elements\n";
    io_detail::append_int(out, static_cast<std::int64_t>(blocks.size()));
    out += ' ';
    io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
    out += " 1 ";
    io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
    out += '\n';
    for (const Block& b : blocks) {
      io_detail::append_int(out, b.entity_dim);
      out += ' ';
      io_detail::append_int(out, b.entity);
      out += ' ';
      io_detail::append_int(out, b.type);
      out += ' ';
      io_detail::append_int(out, static_cast<std::int64_t>(b.count));
      out += '\n';
      const int n = b.facets ? nf : nv;
      const std::vector<std::int32_t>& cells = b.facets ? m.facets : m.elements;
      const std::size_t id0 = b.facets ? 1 : nb + 1;
      for (std::size_t c = b.first; c < b.first + b.count; ++c) {
        io_detail::append_int(out, static_cast<std::int64_t>(id0 + c));
        for (int k = 0; k < n; ++k) {
          out += ' ';
          io_detail::append_int(out, static_cast<std::int64_t>(cells[c * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)]) + 1);
        }
        out += '\n';
      }
    }
    out += "$EndElements\n";
  }
  append_node_data(out, m);
  return out;
}

void write_gmsh(const std::string& path, const MeshData& mesh, GmshVersion version) {
  io_detail::write_file_atomically(path, gmsh_text(mesh, version, path));
}

}  // namespace evomesh
