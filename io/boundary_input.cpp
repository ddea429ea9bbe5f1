// Boundary descriptions for `evomesh mesh`: see boundary_input.h.
#include "io/boundary_input.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "common/error.h"
#include "common/predicates.h"
#include "io/format_support.h"
#include "io/mesh_io.h"
#include "io/text_reader.h"

namespace evomesh {

namespace {

using io_detail::lower_case;

// ---- line records (Triangle, TetGen) and ASCII STL --------------------------------------------------

// The text cut into records: a record is a line with at least one field once the comment (from
// `comment` to the end of the line) is removed; other lines are skipped. Each record is read with its
// own TextReader, so every number error names the record's line. Counts are checked against the
// bytes after the current record.
class RecordReader {
public:
  RecordReader(std::string source, std::string_view text, char comment)
      : source_(std::move(source)), text_(text), comment_(comment) {}

  const std::string& source() const { return source_; }
  /// Line of the current record (of the last one at the end of the text; 1 before the first).
  std::int64_t line() const { return line_; }

  /// True when no record remains.
  bool at_end() { return !find_record(); }
  /// The next record; at the end of the text "unexpected end of file (expected WHAT)".
  TextReader& next(const char* what) {
    if (!find_record()) fail(std::string("unexpected end of file (expected ") + what + ")");
    found_ = false;
    current_.emplace(source_, record_text_, line_);
    current_->set_comment_char(comment_);
    return *current_;
  }
  /// The fields of the current record while it has some, then the next record's (a list that runs on
  /// over several lines: a TetGen polygon's corners, STL's free layout).
  TextReader& more(const char* what) {
    if (current_ && !current_->at_end()) return *current_;
    return next(what);
  }
  /// The fields left in the current record (none once drop_current() has been called).
  TextReader& current() {
    if (!current_) current_.emplace(source_, std::string_view(), line_);
    return *current_;
  }
  /// Forgets what is left of the current record (more() then starts at the next one).
  void drop_current() { current_.reset(); }
  /// The text of the current record after its first field, without surrounding blanks (an STL
  /// solid's name).
  std::string rest_after_first_field() const {
    std::string_view s = record_text_;
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
    std::size_t i = 0;
    while (i < s.size() && blank(s[i])) ++i;
    while (i < s.size() && !blank(s[i])) ++i;
    while (i < s.size() && blank(s[i])) ++i;
    std::size_t e = s.size();
    while (e > i && blank(s[e - 1])) --e;
    return std::string(s.substr(i, e - i));
  }

  /// A count of items of at least `min_bytes` bytes each: refused when negative or when the bytes
  /// from the current record on cannot hold them.
  void check_count(const char* what, std::int64_t n, std::int64_t min_bytes) const {
    if (n < 0) fail(std::string(what) + " " + std::to_string(n) + " is negative");
    const std::size_t left = text_.size() - pos_ + record_text_.size();
    if (n > static_cast<std::int64_t>(left) / std::max<std::int64_t>(min_bytes, 1))
      fail(std::string(what) + " " + std::to_string(n) + " is absurd: only " + std::to_string(left) +
           " bytes remain in the file");
  }

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(source_, line_, problem); }

private:
  // Moves to the next line with a field (once); false at the end of the text.
  bool find_record() {
    while (!found_) {
      if (pos_ >= text_.size()) return false;
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view l = text_.substr(pos_, end - pos_);
      const std::int64_t number = next_line_++;
      pos_ = end + 1 > text_.size() ? text_.size() : end + 1;
      if (number == 1 && l.size() >= 3 && l.compare(0, 3, "\xEF\xBB\xBF") == 0) l.remove_prefix(3);
      if (comment_ != '\0') l = l.substr(0, l.find(comment_));
      if (l.find_first_not_of(" \t\r\f\v") == std::string_view::npos) continue;
      record_text_ = l;
      line_ = number;
      found_ = true;
    }
    return true;
  }

  std::string source_;
  std::string_view text_;
  char comment_;
  std::size_t pos_ = 0;         // start of the first line not yet looked at
  std::int64_t next_line_ = 1;  // its number
  std::int64_t line_ = 1;
  bool found_ = false;          // record_text_ is a record not yet returned by next()
  std::string_view record_text_;
  std::optional<TextReader> current_;
};

std::string origin(const std::string& source, std::int64_t line) { return source + ":" + std::to_string(line); }

void check_coordinates(const RecordReader& rr, const std::string& item, const Point3& p) {
  for (double x : p)
    if (!io_detail::coordinate_in_range(x)) rr.fail(item + ": " + io_detail::coordinate_range_problem(x));
}

int tag_value(TextReader& f, const char* what) { return static_cast<int>(f.integer_in(what, INT_MIN, INT_MAX)); }

// ---- Triangle's and TetGen's vertices ---------------------------------------------------------------

struct NodeHeader {
  std::int64_t count = 0;
  int dim = 0;
};

// `<#vertices> <dim> [<#attributes> [<#markers>]]`; the count is checked by read_vertices.
NodeHeader read_node_header(RecordReader& rr) {
  TextReader& f = rr.next("the vertex count and dimension");
  NodeHeader h;
  h.count = f.integer("number of vertices");
  if (h.count < 0) rr.fail("number of vertices " + std::to_string(h.count) + " is negative");
  h.dim = static_cast<int>(f.integer_in("dimension", 2, 3));
  if (!f.at_end()) f.integer_in("number of vertex attributes", 0, INT_MAX);
  if (!f.at_end()) f.integer_in("number of vertex boundary markers", 0, 1);
  return h;
}

// The vertex ids of a file: `base` is the first one's (0 or 1), the others follow it.
struct VertexIds {
  std::int64_t base = 0;
  std::int64_t count = 0;
  /// The 0-based index of vertex `id`, or an InputError "WHAT: vertex ID does not exist".
  std::int32_t index(const RecordReader& rr, std::int64_t id, const std::string& what) const {
    if (id < base || id - base >= count)
      rr.fail(what + ": vertex " + std::to_string(id) + " does not exist (the vertices are " + std::to_string(base) +
              ".." + std::to_string(base + count - 1) + ")");
    return static_cast<std::int32_t>(id - base);
  }
};

// `h.count` lines `<id> <x> <y> [<z>] ...` into m.points; `keep_lines` false for a .node file beside
// the boundary file (its lines are another file's).
VertexIds read_vertices(RecordReader& rr, const NodeHeader& h, MeshData& m, bool keep_lines) {
  rr.check_count("number of vertices", h.count, 2 * (h.dim + 1));
  if (h.count >= INT32_MAX) rr.fail("too many vertices (evomesh indexes vertices with 32-bit integers)");
  VertexIds ids;
  ids.count = h.count;
  const auto n = static_cast<std::size_t>(h.count);
  m.points.reserve(n);
  m.point_lines.reserve(n);
  m.point_file_ids.reserve(n);
  std::vector<std::int64_t> lines;
  lines.reserve(n);
  for (std::int64_t i = 0; i < h.count; ++i) {
    TextReader& f = rr.next(("vertex " + std::to_string(i + 1) + " of " + std::to_string(h.count)).c_str());
    const std::int64_t id = f.integer("vertex id");
    if (i == 0) {
      if (id != 0 && id != 1) rr.fail("first vertex id " + std::to_string(id) + ": must be 0 or 1");
      ids.base = id;
    } else if (id != ids.base + i) {
      if (id >= ids.base && id < ids.base + i)
        rr.fail("duplicate vertex id " + std::to_string(id) + " (first defined on line " +
                std::to_string(lines[static_cast<std::size_t>(id - ids.base)]) + ")");
      rr.fail("vertex id " + std::to_string(id) + " out of sequence: expected " + std::to_string(ids.base + i) +
              " (vertices are numbered consecutively from the first one's id)");
    }
    Point3 p{0, 0, 0};
    p[0] = f.real("vertex x coordinate");
    p[1] = f.real("vertex y coordinate");
    if (h.dim == 3) p[2] = f.real("vertex z coordinate");
    check_coordinates(rr, "vertex " + std::to_string(id), p);
    m.points.push_back(p);
    m.point_file_ids.push_back(id);
    lines.push_back(rr.line());
    m.point_lines.push_back(keep_lines ? rr.line() : 0);
  }
  return ids;
}

// The node list of a .poly or .smesh (header already read): in the file, or with 0 vertices in the
// .node file beside it.
VertexIds read_node_list(RecordReader& rr, const NodeHeader& h, const std::string& path, MeshData& m) {
  if (h.count > 0) return read_vertices(rr, h, m, true);
  const std::string node_path = std::filesystem::path(path).replace_extension(".node").string();
  FileText node_text;
  try {
    node_text = read_file_text(node_path);
  } catch (const InputError& e) {
    rr.fail("0 vertices here, so they should be in " + node_path + ", which cannot be read: " + e.problem());
  }
  RecordReader nodes(node_path, node_text.view(), '#');
  const NodeHeader nh = read_node_header(nodes);
  if (nh.dim != h.dim)
    nodes.fail("dimension " + std::to_string(nh.dim) + ", but " + path + " says " + std::to_string(h.dim));
  if (nh.count == 0) nodes.fail("no vertices");
  return read_vertices(nodes, nh, m, false);
}

// ---- seeds ------------------------------------------------------------------------------------------

// `<#holes>` and its lines `<id> <x> <y> [<z>]`.
void read_holes(RecordReader& rr, int dim, BoundaryInput& in) {
  TextReader& f = rr.next("the number of holes");
  const std::int64_t n = f.integer("number of holes");
  rr.check_count("number of holes", n, 2 * (dim + 1));
  for (std::int64_t i = 0; i < n; ++i) {
    TextReader& h = rr.next(("hole " + std::to_string(i + 1) + " of " + std::to_string(n)).c_str());
    h.integer("hole id");
    RegionSeed s;
    s.hole = true;
    for (int k = 0; k < dim; ++k) s.p[static_cast<std::size_t>(k)] = h.real("hole coordinate");
    check_coordinates(rr, "hole " + std::to_string(i + 1), s.p);
    s.origin = origin(rr.source(), rr.line());
    in.seeds.push_back(s);
  }
}

// `<#regions>` and its lines `<id> <x> <y> [<z>] <attribute> [<maximum area or volume>]`.
void read_regions(RecordReader& rr, int dim, BoundaryInput& in, std::vector<std::string>& warnings) {
  TextReader& f = rr.next("the number of regions");
  const std::int64_t n = f.integer("number of regions");
  rr.check_count("number of regions", n, 2 * (dim + 2));
  const char* attribute = dim == 2 ? "regional attribute" : "region number";
  std::int64_t first_constraint = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    TextReader& g = rr.next(("region " + std::to_string(i + 1) + " of " + std::to_string(n)).c_str());
    g.integer("region id");
    RegionSeed s;
    for (int k = 0; k < dim; ++k) s.p[static_cast<std::size_t>(k)] = g.real("region coordinate");
    check_coordinates(rr, "region " + std::to_string(i + 1), s.p);
    const double a = g.real(attribute);
    if (a != std::floor(a) || a < INT_MIN || a > INT_MAX)
      rr.fail(std::string(attribute) + " " + number_text(a) + " of region " + std::to_string(i + 1) +
              " is not a 32-bit integer (evomesh uses it as the region's tag)");
    s.tag = static_cast<int>(a);
    if (!g.at_end() && first_constraint == 0) first_constraint = rr.line();
    s.origin = origin(rr.source(), rr.line());
    in.seeds.push_back(s);
  }
  if (first_constraint > 0)
    warnings.push_back(io_detail::warning_text(rr.source(), first_constraint,
                                               dim == 2 ? "maximum areas of regions ignored" : "maximum volumes of regions ignored"));
}

// The optional region list, then nothing but a warning for what follows.
void read_optional_regions(RecordReader& rr, int dim, BoundaryInput& in, std::vector<std::string>& warnings) {
  if (rr.at_end()) return;
  read_regions(rr, dim, in, warnings);
  if (!rr.at_end()) {
    rr.next("");
    warnings.push_back(io_detail::warning_text(rr.source(), rr.line(), "records after the region list ignored"));
  }
}

// ---- Triangle's .poly -------------------------------------------------------------------------------

void read_triangle_segments(RecordReader& rr, const VertexIds& ids, MeshData& m) {
  TextReader& f = rr.next("the number of segments");
  const std::int64_t n = f.integer("number of segments");
  const bool markers = !f.at_end() && f.integer_in("number of segment boundary markers", 0, 1) == 1;
  rr.check_count("number of segments", n, 6);
  if (n == 0) rr.fail("no segments (evomesh meshes the domain a boundary encloses)");
  const auto count = static_cast<std::size_t>(n);
  m.facets.reserve(2 * count);
  m.facet_tags.reserve(count);
  m.facet_lines.reserve(count);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::string what = "segment " + std::to_string(i + 1);
    TextReader& s = rr.next((what + " of " + std::to_string(n)).c_str());
    s.integer("segment id");
    const std::int64_t a = s.integer("segment endpoint"), b = s.integer("segment endpoint");
    if (a == b) rr.fail(what + ": both ends are vertex " + std::to_string(a));
    m.facets.push_back(ids.index(rr, a, what));
    m.facets.push_back(ids.index(rr, b, what));
    m.facet_tags.push_back(markers && !s.at_end() ? tag_value(s, "segment boundary marker") : 0);
    m.facet_lines.push_back(rr.line());
  }
}

void read_triangle_poly(RecordReader& rr, const NodeHeader& h, const std::string& path, BoundaryInput& in,
                        std::vector<std::string>& warnings) {
  const VertexIds ids = read_node_list(rr, h, path, in.data);
  read_triangle_segments(rr, ids, in.data);
  read_holes(rr, 2, in);
  read_optional_regions(rr, 2, in, warnings);
}

// ---- polygons (TetGen) ------------------------------------------------------------------------------

// Exact tests on the corners of a polygon projected to a coordinate plane.
using Point2 = std::array<double, 2>;

Orientation orient(const Point2& a, const Point2& b, const Point2& c) { return orient2d(a.data(), b.data(), c.data()); }

// c on the closed segment ab, given a, b, c collinear.
bool between(const Point2& a, const Point2& b, const Point2& c) {
  return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
         c[1] <= std::max(a[1], b[1]);
}

// The closed segments ab and cd share a point.
bool segments_meet(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const Orientation o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != Orientation::Zero && o2 != Orientation::Zero && o3 != Orientation::Zero &&
      o4 != Orientation::Zero)
    return true;
  return (o1 == Orientation::Zero && between(a, b, c)) || (o2 == Orientation::Zero && between(a, b, d)) ||
         (o3 == Orientation::Zero && between(c, d, a)) || (o4 == Orientation::Zero && between(c, d, b));
}

// Three points on a line (or two equal), exactly: every coordinate projection is collinear.
bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  for (int drop = 0; drop < 3; ++drop) {
    const auto u = static_cast<std::size_t>((drop + 1) % 3), v = static_cast<std::size_t>((drop + 2) % 3);
    if (orient(Point2{a[u], a[v]}, Point2{b[u], b[v]}, Point2{c[u], c[v]}) != Orientation::Zero) return false;
  }
  return true;
}

// What a triangle's corners make wrong ("" when nothing): a repeated corner, collinear corners.
std::string degenerate_triangle(const MeshData& m, const std::int32_t* t) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == t[(k + 1) % 3])
      return "degenerate triangle: corners " + std::to_string(k + 1) + " and " + std::to_string((k + 1) % 3 + 1) +
             " are the same point";
  if (collinear(m.points[static_cast<std::size_t>(t[0])], m.points[static_cast<std::size_t>(t[1])],
                m.points[static_cast<std::size_t>(t[2])]))
    return "degenerate triangle: its corners are collinear (zero area)";
  return std::string();
}

// One polygon of a facet, its corners as 0-based point indices: appended to m as triangles (ear
// clipping in its best projection plane; see boundary_input.h). `what` names it in messages.
void add_polygon(const RecordReader& rr, const std::vector<std::int32_t>& corners, int tag, std::int64_t line,
                 const std::string& what, MeshData& m) {
  auto fail = [&](const std::string& problem) -> void { throw InputError(rr.source(), line, what + ": " + problem); };
  const std::size_t k = corners.size();
  std::vector<std::int32_t> sorted = corners;
  std::sort(sorted.begin(), sorted.end());
  const auto repeat = std::adjacent_find(sorted.begin(), sorted.end());
  if (repeat != sorted.end())
    fail("vertex " + std::to_string(m.point_file_ids[static_cast<std::size_t>(*repeat)]) +
         " is a corner twice (the polygon is not simple)");
  auto point = [&](std::size_t i) -> const Point3& { return m.points[static_cast<std::size_t>(corners[i])]; };
  auto emit = [&](std::int32_t a, std::int32_t b, std::int32_t c) {
    const std::int32_t t[3] = {a, b, c};
    const std::string problem = degenerate_triangle(m, t);
    if (!problem.empty()) fail(problem);
    m.facets.insert(m.facets.end(), t, t + 3);
    m.facet_tags.push_back(tag);
    m.facet_lines.push_back(line);
  };
  if (k == 3) {
    emit(corners[0], corners[1], corners[2]);
    return;
  }

  // Newell's normal about the centroid, the plane's tolerance, the projection.
  Point3 c{0, 0, 0};
  Point3 lo = point(0), hi = point(0);
  for (std::size_t i = 0; i < k; ++i) {
    c = add(c, point(i));
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], point(i)[a]);
      hi[a] = std::max(hi[a], point(i)[a]);
    }
  }
  c = times(1.0 / static_cast<double>(k), c);
  Point3 normal{0, 0, 0};
  for (std::size_t i = 0; i < k; ++i) normal = add(normal, cross(sub(point(i), c), sub(point((i + 1) % k), c)));
  const double length = norm(normal), size = norm(sub(hi, lo));
  if (!(length > 0) || !(size > 0)) fail("degenerate polygon (zero area: its corners are collinear or its edges cross)");
  const Point3 unit = times(1.0 / length, normal);
  for (std::size_t i = 0; i < k; ++i) {
    const double distance = std::fabs(dot(sub(point(i), c), unit));
    if (distance > 1e-9 * size)
      fail("not planar: vertex " + std::to_string(m.point_file_ids[static_cast<std::size_t>(corners[i])]) + " is " +
           number_text(distance) + " from the polygon's plane (more than 1e-9 of its size " + number_text(size) + ")");
  }
  std::size_t drop = 0;
  for (std::size_t a = 1; a < 3; ++a)
    if (std::fabs(normal[a]) > std::fabs(normal[drop])) drop = a;
  const std::size_t u = (drop + 1) % 3, v = (drop + 2) % 3;
  std::vector<Point2> q(k);
  for (std::size_t i = 0; i < k; ++i) q[i] = {point(i)[u], point(i)[v]};

  // Simple: no zero-length edge, adjacent edges do not fold back, other edges do not meet.
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = (i + 1) % k, l = (i + 2) % k;
    if (q[i] == q[j]) fail("not simple (an edge of zero length in its plane)");
    if (orient(q[i], q[j], q[l]) == Orientation::Zero && between(q[i], q[j], q[l])) fail("not simple (two edges overlap)");
    if (orient(q[i], q[j], q[l]) == Orientation::Zero && between(q[j], q[l], q[i])) fail("not simple (two edges overlap)");
    for (std::size_t e = i + 2; e < k; ++e) {
      if ((e + 1) % k == i) continue;
      if (segments_meet(q[i], q[j], q[e], q[(e + 1) % k])) fail("not simple (two of its edges meet)");
    }
  }
  // Its orientation: the turn at the lowest corner (strictly convex in a simple polygon).
  std::size_t lowest = 0;
  for (std::size_t i = 1; i < k; ++i)
    if (q[i] < q[lowest]) lowest = i;
  const Orientation turn = orient(q[(lowest + k - 1) % k], q[lowest], q[(lowest + 1) % k]);
  if (turn == Orientation::Zero) fail("degenerate polygon");

  // Ear clipping: an ear is a strictly convex corner whose closed triangle holds no other corner.
  std::vector<std::size_t> prev(k), next(k);
  for (std::size_t i = 0; i < k; ++i) {
    prev[i] = (i + k - 1) % k;
    next[i] = (i + 1) % k;
  }
  std::size_t left = k, at = 0, tried = 0;
  while (left > 3) {
    const std::size_t a = prev[at], b = next[at];
    bool ear = orient(q[a], q[at], q[b]) == turn;
    for (std::size_t w = next[b]; ear && w != a; w = next[w])
      ear = orient(q[a], q[at], q[w]) == -turn || orient(q[at], q[b], q[w]) == -turn || orient(q[b], q[a], q[w]) == -turn;
    if (ear) {
      emit(corners[a], corners[at], corners[b]);
      next[a] = b;
      prev[b] = a;
      --left;
      tried = 0;
      at = b;
    } else {
      if (++tried > left) fail("cannot be triangulated (it is not simple)");
      at = b;
    }
  }
  emit(corners[prev[at]], corners[at], corners[next[at]]);
}

// ---- TetGen's .poly and .smesh ----------------------------------------------------------------------

// The corners of a polygon, `<#corners> <c1> ... <ck>`, the count in the current record's fields.
std::vector<std::int32_t> read_corners(RecordReader& rr, TextReader& f, const VertexIds& ids, const std::string& what) {
  const std::int64_t n = f.integer("number of corners");
  if (n < 1) rr.fail(what + ": " + std::to_string(n) + " corners");
  rr.check_count("number of corners", n, 2);
  std::vector<std::int32_t> corners;
  corners.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) corners.push_back(ids.index(rr, rr.more("polygon corner").integer("polygon corner"), what));
  return corners;
}

void add_tetgen_polygon(RecordReader& rr, const std::vector<std::int32_t>& corners, int tag, std::int64_t line,
                        const std::string& what, MeshData& m, std::vector<std::string>& warnings) {
  if (corners.size() < 3) {
    warnings.push_back(io_detail::warning_text(rr.source(), line,
                                               what + ": " + std::to_string(corners.size()) +
                                                   (corners.size() == 1 ? " corner (a point)" : " corners (a segment)") +
                                                   " ignored"));
    return;
  }
  add_polygon(rr, corners, tag, line, what, m);
}

void read_tetgen_facets(RecordReader& rr, bool smesh, const VertexIds& ids, MeshData& m,
                        std::vector<std::string>& warnings) {
  TextReader& f = rr.next("the number of facets");
  const std::int64_t n = f.integer("number of facets");
  const bool markers = !f.at_end() && f.integer_in("number of facet boundary markers", 0, 1) == 1;
  rr.check_count("number of facets", n, smesh ? 4 : 2);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::string facet = "facet " + std::to_string(i + 1);
    TextReader& r = rr.next((facet + " of " + std::to_string(n)).c_str());
    const std::int64_t line = rr.line();
    if (smesh) {
      const std::vector<std::int32_t> corners = read_corners(rr, r, ids, facet);
      TextReader& rest = rr.current();
      const int tag = markers && !rest.at_end() ? tag_value(rest, "facet boundary marker") : 0;
      add_tetgen_polygon(rr, corners, tag, line, facet, m, warnings);
      continue;
    }
    const std::int64_t n_polygons = r.integer("number of polygons");
    rr.check_count("number of polygons", n_polygons, 4);
    const std::int64_t n_holes = r.at_end() ? 0 : r.integer("number of facet holes");
    const int tag = markers && !r.at_end() ? tag_value(r, "facet boundary marker") : 0;
    if (n_holes != 0)
      rr.fail(facet + ": " + std::to_string(n_holes) +
              " holes in a facet are not supported (split the facet into polygons without holes)");
    if (n_polygons == 0)
      warnings.push_back(io_detail::warning_text(rr.source(), line, facet + " has no polygon"));
    for (std::int64_t p = 0; p < n_polygons; ++p) {
      const std::string what = facet + " polygon " + std::to_string(p + 1);
      TextReader& c = rr.next((what + " of " + std::to_string(n_polygons)).c_str());
      const std::int64_t polygon_line = rr.line();
      const std::vector<std::int32_t> corners = read_corners(rr, c, ids, what);
      add_tetgen_polygon(rr, corners, tag, polygon_line, what, m, warnings);
    }
  }
  if (m.facets.empty()) rr.fail("no triangles in the facets (evomesh meshes the volume a surface encloses)");
}

void read_tetgen(RecordReader& rr, bool smesh, const NodeHeader& h, const std::string& path, BoundaryInput& in,
                 std::vector<std::string>& warnings) {
  if (h.dim != 3) rr.fail("dimension " + std::to_string(h.dim) + " in a TetGen .smesh (must be 3)");
  const VertexIds ids = read_node_list(rr, h, path, in.data);
  read_tetgen_facets(rr, smesh, ids, in.data, warnings);
  if (rr.at_end()) return;
  read_holes(rr, 3, in);
  read_optional_regions(rr, 3, in, warnings);
}

// ---- STL ------------------------------------------------------------------------------------------

// Merges corners with bit-identical coordinates (-0 and +0 are one).
class StlVertices {
public:
  explicit StlVertices(MeshData& m) : m_(m) {}
  std::int32_t add(Point3 p, std::int64_t line) {
    std::array<std::uint64_t, 3> key;
    for (std::size_t k = 0; k < 3; ++k) {
      if (p[k] == 0) p[k] = 0;  // -0 -> +0
      std::memcpy(&key[k], &p[k], 8);
    }
    const auto ins = index_.emplace(key, static_cast<std::int32_t>(m_.points.size()));
    if (ins.second) {
      m_.points.push_back(p);
      m_.point_lines.push_back(line);
      m_.point_file_ids.push_back(static_cast<std::int64_t>(m_.points.size()));
    }
    return ins.first->second;
  }

private:
  struct KeyHash {
    std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
      std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
      h ^= (k[1] + 0x7F4A7C15ull + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ull;
      h ^= (k[2] + 0x94D049BBull + (h << 6) + (h >> 2)) * 0x94D049BB133111EBull;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  MeshData& m_;
  std::unordered_map<std::array<std::uint64_t, 3>, std::int32_t, KeyHash> index_;
};

void add_stl_triangle(const std::string& path, std::int64_t line, std::int64_t facet, const std::int32_t* t, int tag,
                      MeshData& m) {
  const std::string problem = degenerate_triangle(m, t);
  if (!problem.empty()) throw InputError(path, line, "facet " + std::to_string(facet) + ": " + problem);
  m.facets.insert(m.facets.end(), t, t + 3);
  m.facet_tags.push_back(tag);
  m.facet_lines.push_back(line);
}

// A little-endian 32-bit word.
std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (int b = 3; b >= 0; --b) v = v << 8 | static_cast<unsigned char>(p[b]);
  return v;
}

// The size a binary STL must have for the count in its header (the header is there: >= 84 bytes).
std::uint64_t binary_stl_size(std::string_view bytes) { return 84 + 50 * static_cast<std::uint64_t>(le32(bytes.data() + 80)); }

// "solid" after blanks (and a byte-order mark), in any case.
bool starts_with_solid(std::string_view text) {
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return lower_case(text.substr(i, 5)) == "solid";
}

void read_binary_stl(std::string_view bytes, const std::string& path, MeshData& m) {
  if (bytes.empty()) throw InputError(path, 0, "empty file");
  if (bytes.size() < 84)
    throw InputError(path, 0, "truncated binary STL: " + std::to_string(bytes.size()) +
                                  " bytes (the header and the triangle count take 84)");
  const std::uint32_t count = le32(bytes.data() + 80);
  const std::uint64_t expected = binary_stl_size(bytes);
  if (expected != bytes.size())
    throw InputError(path, 0, "binary STL of " + std::to_string(count) + " triangles: the file should have 84 + 50 * " +
                                  std::to_string(count) + " = " + std::to_string(expected) + " bytes, it has " +
                                  std::to_string(bytes.size()) +
                                  (expected > bytes.size() ? " (truncated)" : " (a wrong count or extra bytes)"));
  if (count == 0) throw InputError(path, 0, "binary STL with no triangles");
  m.facets.reserve(3 * static_cast<std::size_t>(count));
  m.facet_tags.reserve(count);
  m.facet_lines.reserve(count);
  StlVertices vertices(m);
  for (std::uint32_t f = 0; f < count; ++f) {
    const char* record = bytes.data() + 84 + 50 * static_cast<std::size_t>(f);
    std::int32_t t[3];
    for (std::size_t c = 0; c < 3; ++c) {
      Point3 p;
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t bits = le32(record + 12 + 12 * c + 4 * k);
        auto where = [&] { return "facet " + std::to_string(f + 1) + " vertex " + std::to_string(c + 1) + ": "; };
        if (((bits >> 23) & 0xFF) == 0xFF) throw InputError(path, 0, where() + "a coordinate is not a finite number");
        float x;
        std::memcpy(&x, &bits, 4);
        p[k] = static_cast<double>(x);
        if (!io_detail::coordinate_in_range(p[k])) throw InputError(path, 0, where() + io_detail::coordinate_range_problem(p[k]));
      }
      t[c] = vertices.add(p, 0);
    }
    add_stl_triangle(path, 0, static_cast<std::int64_t>(f) + 1, t, 1, m);
  }
}

void read_ascii_stl(std::string_view text, const std::string& path, MeshData& m) {
  RecordReader rr(path, text, '\0');
  StlVertices vertices(m);
  auto keyword = [&](const char* what) { return lower_case(rr.more(what).token(what)); };
  auto expect = [&](const char* word) {
    const std::string k = keyword(word);
    if (k != word) rr.fail(std::string("expected ") + word + ", found " + quote_token(k));
  };
  int solid = 0;
  std::int64_t facet = 0;
  while (!rr.at_end()) {
    if (keyword("solid") != "solid") rr.fail("expected solid after endsolid");
    ++solid;
    const std::string name = rr.rest_after_first_field();  // the rest of the line
    if (!name.empty()) m.tag_names[solid] = name;
    rr.drop_current();
    for (;;) {
      const std::string k = keyword("facet or endsolid");
      if (k == "endsolid") break;
      if (k != "facet") rr.fail("expected facet or endsolid, found " + quote_token(k));
      const std::int64_t line = rr.line();
      ++facet;
      expect("normal");
      for (int i = 0; i < 3; ++i) {
        double ignored;  // normals are recomputed from the corners by whoever needs them
        const std::string_view n = rr.more("normal component").token("normal component");
        if (!TextReader::parse_real(n, ignored)) rr.fail("expected a number (normal component), found " + quote_token(n));
      }
      expect("outer");
      expect("loop");
      std::int32_t t[3];
      for (int c = 0; c < 3; ++c) {
        const std::string v = keyword("vertex");
        if (v == "endloop") rr.fail("facet " + std::to_string(facet) + ": " + std::to_string(c) + " vertices (a triangle has 3)");
        if (v != "vertex") rr.fail("expected vertex, found " + quote_token(v));
        Point3 p;
        for (double& x : p) x = rr.more("vertex coordinate").real("vertex coordinate");
        check_coordinates(rr, "facet " + std::to_string(facet) + " vertex " + std::to_string(c + 1), p);
        t[c] = vertices.add(p, rr.line());
      }
      const std::string end = keyword("endloop");
      if (end == "vertex") rr.fail("facet " + std::to_string(facet) + ": more than 3 vertices (evomesh reads triangles)");
      if (end != "endloop") rr.fail("expected endloop, found " + quote_token(end));
      expect("endfacet");
      add_stl_triangle(path, line, facet, t, solid, m);
    }
    rr.drop_current();  // endsolid's name
  }
  if (facet == 0) rr.fail("no facets");
}

void read_stl(const std::string& path, BoundaryInput& in) {
  const FileText file = read_file_text(path);
  const std::string_view bytes = file.view();
  const bool binary_size = bytes.size() >= 84 && binary_stl_size(bytes) == bytes.size();
  const bool ascii = !binary_size && starts_with_solid(bytes) && std::memchr(bytes.data(), '\0', bytes.size()) == nullptr;
  in.data.dim = 3;
  if (ascii)
    read_ascii_stl(bytes, path, in.data);
  else
    read_binary_stl(bytes, path, in.data);
}

// ---- Triangle and TetGen ----------------------------------------------------------------------------

void read_poly(const std::string& path, bool smesh, BoundaryInput& in, std::vector<std::string>& warnings) {
  const FileText file = read_file_text(path);
  RecordReader rr(path, file.view(), '#');
  if (rr.at_end()) throw InputError(path, 0, "empty file (expected the vertex count and dimension)");
  const NodeHeader h = read_node_header(rr);
  in.data.dim = h.dim;
  if (h.dim == 2 && !smesh)
    read_triangle_poly(rr, h, path, in, warnings);
  else
    read_tetgen(rr, smesh, h, path, in, warnings);
}

}  // namespace

BoundaryInput read_boundary(const std::string& path, std::vector<std::string>& warnings) {
  const std::string ext = lower_case(std::filesystem::path(path).extension().string());
  BoundaryInput in;
  if (ext == ".msh" || ext == ".mesh") {
    ReadOptions options;
    options.boundary_only = true;
    in.data = read_mesh(path, warnings, options);
    return in;
  }
  in.data.source = path;
  if (ext == ".poly" || ext == ".smesh") {
    read_poly(path, ext == ".smesh", in, warnings);
  } else if (ext == ".stl") {
    read_stl(path, in);
  } else {
    throw InputError(path, 0, "unknown boundary file type '" + ext +
                                  "' (evomesh reads boundaries from .msh, .mesh, .poly, .smesh and .stl)");
  }
  return in;
}

}  // namespace evomesh
