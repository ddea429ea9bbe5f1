// Shared reader/writer support: see format_support.h.
#include "io/format_support.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <random>

#include <fcntl.h>
#include <unistd.h>

#include "common/error.h"

namespace evomesh::io_detail {

std::string warning_text(const std::string& file, std::int64_t line, const std::string& text) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  return s + ": " + text;
}

bool coordinate_in_range(double x) {
  if (!std::isfinite(x)) return false;
  if (x == 0) return true;
  const double a = std::fabs(x);
  return a >= 1e-40 && a <= 1e40;
}

std::string coordinate_range_problem(double x) {
  return "coordinate " + number_text(x) + " outside the supported range [1e-40, 1e40]";
}

int repeated_entry(const std::int64_t* ids, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (ids[i] == ids[j]) return i;
  return -1;
}

const char* cell_word(int dim) {
  switch (dim) {
    case 0: return "point";
    case 1: return "line";
    case 2: return "triangle";
    default: return "tetrahedron";
  }
}

std::string lower_case(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::int32_t RawMesh::add_node(const TextReader& r, std::int64_t id, const std::array<double, 3>& xyz,
                               std::int64_t line) {
  for (double x : xyz)
    if (!coordinate_in_range(x)) r.fail_at(line, "node " + std::to_string(id) + ": " + coordinate_range_problem(x));
  if (coords.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    r.fail_at(line, "too many nodes (evomesh indexes nodes with 32-bit integers)");
  const auto index = static_cast<std::int32_t>(coords.size());
  if (dense_ids && id - dense_first_id != static_cast<std::int64_t>(index)) {
    // Leaves the dense numbering: the map of the nodes so far, then the general path.
    dense_ids = false;
    id_to_index.reserve(coords.capacity());
    for (std::size_t i = 0; i < node_ids.size(); ++i) id_to_index.emplace(node_ids[i], static_cast<std::int32_t>(i));
  }
  if (!dense_ids) {
    const auto ins = id_to_index.emplace(id, index);
    if (!ins.second)
      r.fail_at(line, "duplicate node id " + std::to_string(id) + " (first defined on line " +
                          std::to_string(node_lines[static_cast<std::size_t>(ins.first->second)]) + ")");
  }
  coords.push_back(xyz);
  node_ids.push_back(id);
  node_lines.push_back(line);
  return index;
}

std::int32_t RawMesh::find_node(std::int64_t id) const {
  if (dense_ids) {
    const std::int64_t i = id - dense_first_id;
    return i >= 0 && i < static_cast<std::int64_t>(coords.size()) ? static_cast<std::int32_t>(i) : -1;
  }
  const auto it = id_to_index.find(id);
  return it == id_to_index.end() ? -1 : it->second;
}

void RawMesh::reserve_nodes(std::size_t n) {
  coords.reserve(coords.size() + n);
  node_ids.reserve(node_ids.size() + n);
  node_lines.reserve(node_lines.size() + n);
  if (!dense_ids) id_to_index.reserve(id_to_index.size() + n);
}

void RawMesh::add_cell(int dim, const std::int32_t* nodes, int tag, std::int64_t line) {
  const std::int64_t rank = n_cells++;
  if (dim == 0) {
    if (n_points++ == 0) first_point_line = line;
    return;
  }
  RawCells& c = cells[dim];
  c.nodes.insert(c.nodes.end(), nodes, nodes + dim + 1);
  c.tags.push_back(tag);
  c.lines.push_back(line);
  c.order.push_back(rank);
}

void RawMesh::add_point_field(RawPointField f, std::vector<std::string>& warnings) {
  const auto ins = point_field_index.emplace(f.field.name, point_fields.size());
  if (!ins.second) {
    warnings.push_back(warning_text(source, f.line, "node field '" + f.field.name +
                                                        "' appears more than once (time steps?); keeping the last"));
    point_fields[ins.first->second] = std::move(f);
    return;
  }
  point_fields.push_back(std::move(f));
}

namespace {

// Names tag n.tag n.name; on a clash the later name wins, with a warning.
void keep_name(MeshData& m, const RawName& n, std::vector<std::string>& warnings) {
  const auto it = m.tag_names.find(n.tag);
  if (it != m.tag_names.end() && it->second != n.name)
    warnings.push_back(warning_text(m.source, n.line,
                                    "physical tag " + std::to_string(n.tag) + " is named both '" + it->second +
                                        "' and '" + n.name + "'; keeping '" + n.name + "'"));
  m.tag_names[n.tag] = n.name;
}

void warn_untagged(const std::string& src, std::size_t n_untagged, std::int64_t first_line,
                   std::vector<std::string>& warnings) {
  if (n_untagged > 0)
    warnings.push_back(warning_text(src, first_line,
                                    std::to_string(n_untagged) + " boundary elements have no physical tag (tag 0)"));
}

void warn_ignored_points(const RawMesh& raw, std::vector<std::string>& warnings) {
  if (raw.n_points > 0)
    warnings.push_back(warning_text(raw.source, raw.first_point_line, std::to_string(raw.n_points) + " point elements ignored"));
}

}  // namespace

MeshData assemble(RawMesh&& raw, std::vector<std::string>& warnings) {
  const std::string& src = raw.source;
  const int dim = !raw.cells[3].tags.empty() ? 3 : !raw.cells[2].tags.empty() ? 2 : 0;
  if (dim == 0) {
    const std::size_t n_lines = raw.cells[1].tags.size();
    if (n_lines == 0 && raw.n_points == 0)
      throw InputError(src, raw.end_line, "the mesh has no elements (no triangles or tetrahedra)");
    throw InputError(src, raw.end_line,
                     "the mesh has boundary elements only (" + std::to_string(n_lines) + " lines, " +
                         std::to_string(raw.n_points) + " points) and no triangles or tetrahedra");
  }
  warn_ignored_points(raw, warnings);
  if (dim == 3 && !raw.cells[1].tags.empty())
    warnings.push_back(warning_text(src, raw.cells[1].lines.front(),
                                    std::to_string(raw.cells[1].tags.size()) +
                                        " line elements ignored (a tetrahedral mesh keeps triangles as boundary elements)"));

  RawCells& E = raw.cells[dim];
  const RawCells& F = raw.cells[dim - 1];
  const std::size_t n_nodes = raw.coords.size();
  std::vector<std::int32_t> new_index(n_nodes, -1);
  for (std::int32_t v : E.nodes) new_index[static_cast<std::size_t>(v)] = 0;

  // Facets: keep those whose nodes all belong to elements.
  std::vector<std::size_t> kept_facets;
  kept_facets.reserve(F.tags.size());
  std::size_t n_stray = 0;
  std::int64_t first_stray_line = 0;
  for (std::size_t f = 0; f < F.tags.size(); ++f) {
    bool ok = true;
    for (int k = 0; k < dim; ++k)
      if (new_index[static_cast<std::size_t>(F.nodes[f * static_cast<std::size_t>(dim) + static_cast<std::size_t>(k)])] < 0) ok = false;
    if (ok) {
      kept_facets.push_back(f);
    } else if (n_stray++ == 0) {
      first_stray_line = F.lines[f];
    }
  }
  if (n_stray > 0)
    warnings.push_back(warning_text(src, first_stray_line,
                                    std::to_string(n_stray) + " boundary elements use nodes of no " + cell_word(dim) +
                                        " and are ignored"));

  // Planar check, then renumbering in file order.
  MeshData m;
  m.dim = dim;
  m.source = src;
  std::size_t n_unused = 0;
  std::int64_t first_unused_line = 0, first_unused_id = 0;
  std::int32_t next = 0;
  for (std::size_t i = 0; i < n_nodes; ++i) {
    if (new_index[i] < 0) {
      if (n_unused++ == 0) {
        first_unused_line = raw.node_lines[i];
        first_unused_id = raw.node_ids[i];
      }
      continue;
    }
    if (dim == 2 && raw.coords[i][2] != 0)
      throw InputError(src, raw.node_lines[i],
                       "node " + std::to_string(raw.node_ids[i]) + ": z = " + number_text(raw.coords[i][2]) +
                           " in a triangle mesh (a 2D mesh must lie in the plane z = 0; evomesh never drops z)");
    new_index[i] = next++;
  }
  if (n_unused > 0)
    warnings.push_back(warning_text(src, first_unused_line,
                                    std::to_string(n_unused) + " nodes used by no element dropped (the first is node " +
                                        std::to_string(first_unused_id) + ")"));

  const auto n_used = static_cast<std::size_t>(next);
  if (n_used == n_nodes) {
    // Every node used: the numbering is the identity, the arrays move as they are.
    m.points = std::move(raw.coords);
    m.point_lines = std::move(raw.node_lines);
    m.point_file_ids = std::move(raw.node_ids);
    m.elements = std::move(E.nodes);
  } else {
    m.points.reserve(n_used);
    m.point_lines.reserve(n_used);
    m.point_file_ids.reserve(n_used);
    for (std::size_t i = 0; i < n_nodes; ++i) {
      if (new_index[i] < 0) continue;
      m.points.push_back(raw.coords[i]);
      m.point_lines.push_back(raw.node_lines[i]);
      m.point_file_ids.push_back(raw.node_ids[i]);
    }
    m.elements.reserve(E.nodes.size());
    for (std::int32_t v : E.nodes) m.elements.push_back(new_index[static_cast<std::size_t>(v)]);
  }
  m.element_tags = std::move(E.tags);
  m.element_lines = std::move(E.lines);

  std::size_t n_untagged = 0;
  std::int64_t first_untagged_line = 0;
  m.facets.reserve(kept_facets.size() * static_cast<std::size_t>(dim));
  m.facet_tags.reserve(kept_facets.size());
  m.facet_lines.reserve(kept_facets.size());
  for (std::size_t f : kept_facets) {
    for (int k = 0; k < dim; ++k)
      m.facets.push_back(new_index[static_cast<std::size_t>(F.nodes[f * static_cast<std::size_t>(dim) + static_cast<std::size_t>(k)])]);
    m.facet_tags.push_back(F.tags[f]);
    m.facet_lines.push_back(F.lines[f]);
    if (F.tags[f] == 0 && n_untagged++ == 0) first_untagged_line = F.lines[f];
  }
  warn_untagged(src, n_untagged, first_untagged_line, warnings);

  // Names: those of the element and facet dimensions; on a clash the facet name wins.
  for (int pass = 0; pass < 2; ++pass) {
    for (const RawName& n : raw.names) {
      const bool facet_dim = n.dim == dim - 1;
      const bool wanted = pass == 0 ? (n.dim == dim || n.dim == -1) : facet_dim;
      if (wanted) keep_name(m, n, warnings);
    }
  }

  for (RawPointField& rf : raw.point_fields) {
    PointField& f = rf.field;
    const auto c = static_cast<std::size_t>(f.components);
    PointField g;
    g.name = std::move(f.name);
    g.components = f.components;
    if (!rf.sparse && n_used == n_nodes && f.values.size() == n_nodes * c) {
      g.values = std::move(f.values);  // every node used: the values as they are
    } else if (!rf.sparse) {
      g.values.resize(n_used * c);
      for (std::size_t i = 0; i < n_nodes; ++i)
        if (new_index[i] >= 0)
          std::copy(f.values.begin() + static_cast<std::ptrdiff_t>(i * c), f.values.begin() + static_cast<std::ptrdiff_t>((i + 1) * c),
                    g.values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(new_index[i]) * c));
    } else {
      std::size_t covered = 0;
      for (std::int32_t v : rf.nodes)
        if (new_index[static_cast<std::size_t>(v)] >= 0) ++covered;
      if (covered * 2 < n_used) {
        warnings.push_back(warning_text(src, rf.line, "node field '" + g.name + "' has values at only " +
                                                          std::to_string(covered) + " of the " + std::to_string(n_used) +
                                                          " nodes; ignored"));
        continue;
      }
      if (covered < n_used)
        warnings.push_back(warning_text(src, rf.line, "node field '" + g.name + "' has no value at " +
                                                          std::to_string(n_used - covered) + " nodes (set to 0)"));
      g.values.assign(n_used * c, 0.0);
      for (std::size_t t = 0; t < rf.nodes.size(); ++t) {
        const std::int32_t ni = new_index[static_cast<std::size_t>(rf.nodes[t])];
        if (ni < 0) continue;
        for (std::size_t k = 0; k < c; ++k) g.values[static_cast<std::size_t>(ni) * c + k] = f.values[t * c + k];
      }
    }
    m.point_fields.push_back(std::move(g));
  }
  for (CellField& f : raw.cell_fields) {
    CellField g;
    g.name = std::move(f.name);
    g.components = f.components;
    const auto c = static_cast<std::size_t>(f.components);
    // Elements that are the first cells of the file, in order (what evomesh writes): a prefix.
    bool prefix = true;
    for (std::size_t e = 0; e < E.order.size() && prefix; ++e) prefix = E.order[e] == static_cast<std::int64_t>(e);
    if (prefix && f.values.size() >= E.order.size() * c) {
      g.values = std::move(f.values);
      g.values.resize(E.order.size() * c);  // drops the facets' values (the capacity stays)
    } else {
      g.values.resize(E.order.size() * c);
      for (std::size_t e = 0; e < E.order.size(); ++e) {
        const auto at = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(E.order[e]) * c);
        std::copy(f.values.begin() + at, f.values.begin() + at + static_cast<std::ptrdiff_t>(c),
                  g.values.begin() + static_cast<std::ptrdiff_t>(e * c));
      }
    }
    m.cell_fields.push_back(std::move(g));
  }
  return m;
}

MeshData assemble_boundary(RawMesh&& raw, std::vector<std::string>& warnings) {
  const std::string& src = raw.source;
  const std::size_t n_tets = raw.cells[3].tags.size(), n_triangles = raw.cells[2].tags.size();
  const std::string refine = ": use `evomesh refine`";
  if (n_tets > 0) throw InputError(src, 0, "already a tetrahedral mesh (" + std::to_string(n_tets) + " tetrahedra)" + refine);
  bool planar = true;
  for (std::int32_t v : raw.cells[2].nodes)
    if (raw.coords[static_cast<std::size_t>(v)][2] != 0) planar = false;
  if (n_triangles > 0 && planar)
    throw InputError(src, 0, "already a triangle mesh (" + std::to_string(n_triangles) + " triangles)" + refine);
  const int cell_dim = n_triangles > 0 ? 2 : 1;
  RawCells& F = raw.cells[cell_dim];
  if (F.tags.empty())
    throw InputError(src, raw.end_line, "no boundary elements (no lines or triangles)" +
                                            std::string(raw.n_points > 0 ? ", only points" : ""));
  warn_ignored_points(raw, warnings);
  if (cell_dim == 2 && !raw.cells[1].tags.empty())
    warnings.push_back(warning_text(src, raw.cells[1].lines.front(),
                                    std::to_string(raw.cells[1].tags.size()) +
                                        " line elements ignored (a 3D boundary is made of triangles)"));
  if (!raw.point_fields.empty() || !raw.cell_fields.empty())
    warnings.push_back(warning_text(src, 0, "fields ignored (a boundary carries none)"));

  const std::size_t n_nodes = raw.coords.size();
  std::vector<char> used(n_nodes, 0);
  for (std::int32_t v : F.nodes) used[static_cast<std::size_t>(v)] = 1;
  std::size_t n_unused = 0, first_unused = 0;
  for (std::size_t i = 0; i < n_nodes; ++i) {
    if (cell_dim == 1 && raw.coords[i][2] != 0)
      throw InputError(src, raw.node_lines[i],
                       "node " + std::to_string(raw.node_ids[i]) + ": z = " + number_text(raw.coords[i][2]) +
                           " in a 2D boundary (a file of lines only must lie in the plane z = 0)");
    if (!used[i] && n_unused++ == 0) first_unused = i;
  }
  if (n_unused > 0)
    warnings.push_back(warning_text(src, raw.node_lines[first_unused],
                                    std::to_string(n_unused) + " nodes used by no boundary element are kept as mesh vertices "
                                    "(the first is node " + std::to_string(raw.node_ids[first_unused]) + ")"));

  MeshData m;
  m.dim = cell_dim + 1;
  m.source = src;
  m.points = std::move(raw.coords);
  m.point_lines = std::move(raw.node_lines);
  m.point_file_ids = std::move(raw.node_ids);
  m.facets = std::move(F.nodes);
  m.facet_tags = std::move(F.tags);
  m.facet_lines = std::move(F.lines);
  std::size_t n_untagged = 0;
  std::int64_t first_untagged_line = 0;
  for (std::size_t f = 0; f < m.facet_tags.size(); ++f)
    if (m.facet_tags[f] == 0 && n_untagged++ == 0) first_untagged_line = m.facet_lines[f];
  warn_untagged(src, n_untagged, first_untagged_line, warnings);
  for (const RawName& n : raw.names)
    if (n.dim == cell_dim || n.dim == -1) keep_name(m, n, warnings);
  return m;
}

// ---- writing ----

void check_writable(const MeshData& mesh, const std::string& path) {
  auto bad = [&](const std::string& problem) {
    throw std::invalid_argument(path + ": cannot write this mesh: " + problem);
  };
  if (mesh.dim != 2 && mesh.dim != 3) bad("dim is " + std::to_string(mesh.dim) + " (must be 2 or 3)");
  const auto nv = static_cast<std::size_t>(mesh.dim + 1);
  const auto nf = static_cast<std::size_t>(mesh.dim);
  if (mesh.elements.size() % nv != 0) bad("elements size is not a multiple of " + std::to_string(nv));
  if (mesh.facets.size() % nf != 0) bad("facets size is not a multiple of " + std::to_string(nf));
  const std::size_t ne = mesh.n_elements(), nb = mesh.n_facets(), np = mesh.n_points();
  if (ne == 0) bad("it has no elements");
  if (!mesh.element_tags.empty() && mesh.element_tags.size() != ne) bad("element_tags size differs from the element count");
  if (!mesh.facet_tags.empty() && mesh.facet_tags.size() != nb) bad("facet_tags size differs from the facet count");
  for (std::int32_t v : mesh.elements)
    if (v < 0 || static_cast<std::size_t>(v) >= np) bad("an element names point " + std::to_string(v));
  for (std::int32_t v : mesh.facets)
    if (v < 0 || static_cast<std::size_t>(v) >= np) bad("a facet names point " + std::to_string(v));
  for (std::size_t i = 0; i < np; ++i) {
    for (double x : mesh.points[i]) {
      if (!std::isfinite(x)) bad("point " + std::to_string(i) + " has a non-finite coordinate");
      // What the readers refuse is never written: a coordinate below 1e-40 in magnitude (a construction
      // near an axis of a mesh at the scale of 1e-39) would make a file evomesh itself cannot read.
      if (!coordinate_in_range(x))
        bad("point " + std::to_string(i) + " has a " + coordinate_range_problem(x) + " (0 is allowed; scale the mesh)");
    }
    if (mesh.dim == 2 && mesh.points[i][2] != 0) bad("point " + std::to_string(i) + " of a 2D mesh has z != 0");
  }
  for (const PointField& f : mesh.point_fields) {
    if (f.components < 1 || f.components > 9) bad("point field '" + f.name + "' has " + std::to_string(f.components) + " components (1 to 9)");
    if (f.values.size() != np * static_cast<std::size_t>(f.components)) bad("point field '" + f.name + "' has the wrong size");
    for (double x : f.values)
      if (!std::isfinite(x)) bad("point field '" + f.name + "' has a non-finite value");
  }
  for (const CellField& f : mesh.cell_fields) {
    if (f.components < 1 || f.components > 9) bad("cell field '" + f.name + "' has " + std::to_string(f.components) + " components (1 to 9)");
    if (f.values.size() != ne * static_cast<std::size_t>(f.components)) bad("cell field '" + f.name + "' has the wrong size");
    for (double x : f.values)
      if (!std::isfinite(x)) bad("cell field '" + f.name + "' has a non-finite value");
  }
  for (const auto& [tag, name] : mesh.tag_names)
    if (name.find_first_of("\"\n\r") != std::string::npos)
      bad("the name of tag " + std::to_string(tag) + " contains a quote or a line break");
  for (const PointField& f : mesh.point_fields)
    if (f.name.find_first_of("\"\n\r") != std::string::npos) bad("point field name '" + f.name + "' contains a quote or a line break");
  for (const CellField& f : mesh.cell_fields)
    if (f.name.find_first_of("\"\n\r") != std::string::npos) bad("cell field name '" + f.name + "' contains a quote or a line break");
}

void append_double(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

void append_int(std::string& out, std::int64_t v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      case '\t': out += "&#9;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// The folder of `path` ("." when it names none), with its trailing slash.
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Writes all of `content` to `fd`; errno on failure.
bool write_all(int fd, const std::string& content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::string create_unique_file(const std::string& folder, const std::string& suffix, int& fd) {
  // mkstemp's method with the mode of an ordinary file (0666 less the umask; mkstemp's is 0600): a
  // random name, created with O_EXCL so that no two processes ever share it, retried on a clash.
  static const char letters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::random_device device;
  std::uint64_t state = (static_cast<std::uint64_t>(device()) << 32) ^ device() ^ static_cast<std::uint64_t>(::getpid()) << 16;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = folder + ".evomesh-";
    for (int k = 0; k < 8; ++k) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      name += letters[(state >> 33) % (sizeof letters - 1)];
    }
    name += suffix;
    fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return name;
    if (errno != EEXIST) return std::string();
  }
  errno = EEXIST;
  return std::string();
}

void write_file_atomically(const std::string& path, const std::string& content) {
  // A temporary of its own in the target's folder (so that the rename is atomic and no other run
  // shares it), with a short name (so that a target name of 255 bytes still has a temporary).
  int fd = -1;
  const std::string tmp = create_unique_file(folder_of(path), "", fd);
  if (tmp.empty()) throw InputError(path, 0, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  bool ok = write_all(fd, content);
  int err = ok ? 0 : errno;
  if (::close(fd) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    throw InputError(path, 0, std::string("cannot write: ") + std::strerror(err));
  }
}

int padded_components(int components) { return components == 2 ? 3 : components; }

}  // namespace evomesh::io_detail
