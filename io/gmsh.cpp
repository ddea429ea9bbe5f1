// Gmsh .msh 2.2 / 4.1 reader and writer, ASCII and binary: see gmsh.h for the supported subset.
#include "io/gmsh.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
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

// A cursor over the binary part of a section. Every read checks the bytes that remain; every error is
// an InputError at the line of the section header, prefixed with the section name.
class Bytes {
public:
  Bytes(const TextReader& r, std::string_view all, std::size_t pos, std::int64_t line, int size_bytes, const char* section)
      : r_(r), all_(all), pos_(pos), line_(line), size_bytes_(size_bytes), section_(section) {}

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return all_.size() - pos_; }

  [[noreturn]] void fail(const std::string& problem) const { r_.fail_at(line_, std::string(section_) + ": " + problem); }

  void need(std::size_t n, const char* what) const {
    if (remaining() < n)
      fail(std::string("truncated binary data (expected ") + what + ", " + std::to_string(n) + " bytes; " +
           std::to_string(remaining()) + " remain)");
  }
  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  std::int32_t i32(const char* what) {
    need(4, what);
    std::int32_t v;
    std::memcpy(&v, all_.data() + pos_, 4);
    pos_ += 4;
    return v;
  }
  /// A finite double: NaN and infinities are refused from their bits (no floating-point operation
  /// touches a signalling NaN).
  double f64(const char* what) {
    need(8, what);
    std::uint64_t bits;
    std::memcpy(&bits, all_.data() + pos_, 8);
    if (((bits >> 52) & 0x7FF) == 0x7FF) fail(std::string(what) + ": not a finite number");
    double v;
    std::memcpy(&v, &bits, 8);
    pos_ += 8;
    return v;
  }
  /// An unsigned size_t of the file's data-size (4 or 8 bytes).
  std::uint64_t size(const char* what) {
    need(static_cast<std::size_t>(size_bytes_), what);
    std::uint64_t v = 0;
    if (size_bytes_ == 8) {
      std::memcpy(&v, all_.data() + pos_, 8);
    } else {
      std::uint32_t w;
      std::memcpy(&w, all_.data() + pos_, 4);
      v = w;
    }
    pos_ += static_cast<std::size_t>(size_bytes_);
    return v;
  }
  /// A size_t that must be a valid (non-negative, 63-bit) tag.
  std::int64_t tag(const char* what) {
    const std::uint64_t v = size(what);
    if (v > static_cast<std::uint64_t>(INT64_MAX)) fail(std::string(what) + " " + std::to_string(v) + " is out of range");
    return static_cast<std::int64_t>(v);
  }
  /// A count of items of at least `min_bytes` bytes each, checked against the bytes that remain.
  std::int64_t count(const char* what, std::size_t min_bytes) {
    const std::uint64_t n = size(what);
    check_count(what, n, min_bytes);
    return static_cast<std::int64_t>(n);
  }
  void check_count(const char* what, std::uint64_t n, std::size_t min_bytes) const {
    if (min_bytes == 0) min_bytes = 1;
    if (n > remaining() / min_bytes)
      fail(std::string(what) + " " + std::to_string(n) + " is absurd: only " + std::to_string(remaining()) +
           " bytes remain");
  }
  int size_bytes() const { return size_bytes_; }
  std::int64_t line() const { return line_; }

private:
  const TextReader& r_;
  std::string_view all_;
  std::size_t pos_;
  std::int64_t line_;
  int size_bytes_;
  const char* section_;
};

class GmshReader {
public:
  GmshReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
             io_detail::Assembly assembly)
      : text_(text), source_(source), r_(source, text), warnings_(warnings), assembly_(assembly) {
    raw_.source = source;
  }

  MeshData read() {
    header();
    while (!r_.at_end()) {
      const std::string_view t = r_.token("a section");
      if (t == "$PhysicalNames") {
        physical_names();
      } else if (t == "$Entities" && v41_) {
        if (have_entities_) r_.fail("second $Entities section");
        if (binary_) entities41_bin(); else entities();
      } else if (t == "$PartitionedEntities" && v41_) {
        if (have_partitions_) r_.fail("second $PartitionedEntities section");
        if (binary_) partitioned_entities_bin(); else partitioned_entities();
      } else if (t == "$Nodes") {
        if (have_nodes_) r_.fail("second $Nodes section");
        have_nodes_ = true;
        if (v41_) {
          if (binary_) nodes41_bin(); else nodes41();
          sort_nodes_by_id();
        } else {
          if (binary_) nodes22_bin(); else nodes22();
        }
      } else if (t == "$Elements") {
        if (!have_nodes_) r_.fail("$Elements before $Nodes");
        if (have_elements_) r_.fail("second $Elements section");
        have_elements_ = true;
        if (v41_) {
          if (binary_) elements41_bin(); else elements41();
          sort_elements_by_id();
        } else {
          if (binary_) elements22_bin(); else elements22();
        }
        check_element_ids();
        raw_.end_line = r_.line();
      } else if (t == "$NodeData") {
        data_section(false);
      } else if (t == "$ElementData") {
        data_section(true);
      } else if (t.size() > 1 && t[0] == '$' && t.compare(0, 4, "$End") != 0) {
        skip_section(t);
      } else {
        r_.fail("unexpected " + quote_token(t) + " between sections");
      }
    }
    if (!have_nodes_) r_.fail("no $Nodes section");
    if (!have_elements_) r_.fail("no $Elements section");
    if (assembly_ == io_detail::Assembly::Boundary) return io_detail::assemble_boundary(std::move(raw_), warnings_);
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
    if (file_type != 0 && file_type != 1)
      r_.fail("unknown MSH file-type " + std::to_string(file_type) + " (0 is ASCII, 1 binary)");
    binary_ = file_type == 1;
    const std::int64_t data_size = r_.integer("the MSH data-size");
    if (binary_) {
      if (data_size != 8) r_.fail("binary .msh with data-size " + std::to_string(data_size) + " is not supported (8)");
      size_bytes_ = static_cast<int>(data_size);
      const std::int64_t line = r_.line();
      const std::size_t start = binary_start("$MeshFormat");
      Bytes b(r_, text_, start, line, size_bytes_, "$MeshFormat");
      b.need(4, "the endianness check integer 1");
      const unsigned char* p = reinterpret_cast<const unsigned char*>(text_.data() + start);
      if (p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 1)
        b.fail("big-endian binary .msh is not supported (evomesh reads little-endian files)");
      const std::int32_t one = b.i32("the endianness check integer 1");
      if (one != 1) b.fail("bad endianness check: expected the integer 1, found " + std::to_string(one));
      resume_text(start, b.pos());
    }
    r_.expect("$EndMeshFormat");
  }

  // ---- switching between text and binary ----

  // Position just after the line break that ends the current line (the binary data starts there).
  std::size_t binary_start(const char* section) {
    std::size_t p = base_ + r_.position();
    while (p < text_.size() && (text_[p] == ' ' || text_[p] == '\t')) ++p;
    if (p < text_.size() && text_[p] == '\r') ++p;
    if (p >= text_.size() || text_[p] != '\n')
      r_.fail(std::string(section) + ": expected a line break before the binary data");
    binary_line_ = r_.position_line() + 1;
    return p + 1;
  }

  // Continues as text at `pos`, the end of the binary data that started at `start`.
  void resume_text(std::size_t start, std::size_t pos) {
    const std::int64_t line = binary_line_ + std::count(text_.begin() + static_cast<std::ptrdiff_t>(start),
                                                        text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
    r_ = TextReader(source_, text_.substr(pos), line);
    base_ = pos;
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
    if (binary_) {
      // Binary data may contain anything: look for the end word at the start of a line.
      const std::size_t from = base_ + r_.position();
      std::size_t at = from;
      for (;;) {
        at = text_.find(end, at);
        if (at == std::string_view::npos)
          r_.fail_at(line, "section " + std::string(name) + " is not closed (missing " + end + ")");
        if (at > 0 && text_[at - 1] == '\n') break;
        at += end.size();
      }
      binary_line_ = r_.position_line();
      resume_text(from, at);
      r_.expect(end);
      return;
    }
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

  static std::string entity_text(int dim, std::int64_t tag) {
    return "entity (dimension " + std::to_string(dim) + ", tag " + std::to_string(tag) + ")";
  }

  void add_entity(int dim, std::int64_t tag, int physical, std::int64_t line) {
    if (!entity_tags_.emplace(std::make_pair(dim, tag), physical).second)
      r_.fail_at(line, entity_text(dim, tag) + " listed twice");
    if (partitioned_.count(std::make_pair(dim, tag)))
      r_.fail_at(line, entity_text(dim, tag) + " is listed in both $Entities and $PartitionedEntities");
  }

  // A partitioned entity (gmsh -part): a piece of its parent entity in one partition, or, when the
  // parent's dimension is higher, a piece of the boundary between partitions.
  void add_partitioned(int dim, std::int64_t tag, int parent_dim, std::int64_t parent_tag, std::int64_t line) {
    if (parent_dim < dim)
      r_.fail_at(line, "partitioned " + entity_text(dim, tag) + " has a parent of lower dimension " + std::to_string(parent_dim));
    if (!partitioned_.emplace(std::make_pair(dim, tag), std::make_pair(parent_dim, parent_tag)).second)
      r_.fail_at(line, "partitioned " + entity_text(dim, tag) + " listed twice");
    if (entity_tags_.count(std::make_pair(dim, tag)))
      r_.fail_at(line, entity_text(dim, tag) + " is listed in both $Entities and $PartitionedEntities");
  }

  // $PartitionedEntities (MSH 4.1, what gmsh -part writes in one file): ghost entities, then per
  // dimension "tag parentDim parentTag numPartitions partitionTags... box numPhysicals physicals...
  // [numBounding bounding...]".
  void partitioned_entities() {
    have_partitions_ = true;
    const std::int64_t line = r_.line();
    const std::int64_t n_parts = r_.integer("number of partitions");
    if (n_parts < 0) r_.fail("number of partitions " + std::to_string(n_parts) + " is negative");
    const std::int64_t n_ghosts = r_.count("number of ghost entities", 2);
    for (std::int64_t i = 0; i < n_ghosts; ++i) {
      no_section_end("$PartitionedEntities ghost entities", n_ghosts, i);
      ghost_tags_.push_back(r_.integer("ghost entity tag"));
      r_.integer("ghost entity partition");
    }
    std::int64_t n[4];
    n[0] = r_.count("number of partitioned point entities", 8);
    n[1] = r_.count("number of partitioned curve entities", 13);
    n[2] = r_.count("number of partitioned surface entities", 13);
    n[3] = r_.count("number of partitioned volume entities", 13);
    const std::int64_t all = n[0] + n[1] + n[2] + n[3];
    std::int64_t found = 0;
    for (int dim = 0; dim < 4; ++dim) {
      for (std::int64_t i = 0; i < n[dim]; ++i, ++found) {
        no_section_end("$PartitionedEntities", all, found);
        const std::int64_t tag = r_.integer("entity tag");
        const std::int64_t entity_line = r_.line();
        const int parent_dim = static_cast<int>(r_.integer_in("parent dimension", 0, 3));
        const std::int64_t parent_tag = r_.integer("parent tag");
        const std::int64_t n_in = r_.count("number of partitions of the entity", 1);
        for (std::int64_t k = 0; k < n_in; ++k) r_.integer("partition tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) {
          const std::string_view t = r_.token("entity bounding box");
          double x;
          if (!TextReader::parse_real(t, x)) r_.fail("bad entity bounding box value " + quote_token(t));
        }
        const std::int64_t n_phys = r_.count("number of physical tags", 1);
        for (std::int64_t k = 0; k < n_phys; ++k) tag_value("physical tag");
        if (dim > 0) {
          const std::int64_t n_bound = r_.count("number of bounding entities", 1);
          for (std::int64_t k = 0; k < n_bound; ++k) r_.integer("bounding entity tag");
        }
        add_partitioned(dim, tag, parent_dim, parent_tag, entity_line);
      }
    }
    (void)line;
    end_of("$EndPartitionedEntities", "$PartitionedEntities", all);
    std::sort(ghost_tags_.begin(), ghost_tags_.end());
  }

  void partitioned_entities_bin() {
    have_partitions_ = true;
    const std::int64_t line = r_.line();
    const std::size_t start = binary_start("$PartitionedEntities");
    Bytes b(r_, text_, start, line, size_bytes_, "$PartitionedEntities");
    const std::size_t S = static_cast<std::size_t>(size_bytes_);
    b.size("number of partitions");
    const std::int64_t n_ghosts = b.count("number of ghost entities", 8);
    for (std::int64_t i = 0; i < n_ghosts; ++i) {
      ghost_tags_.push_back(b.i32("ghost entity tag"));
      b.i32("ghost entity partition");
    }
    std::int64_t n[4];
    n[0] = b.count("number of partitioned point entities", 12 + 24 + 2 * S);
    n[1] = b.count("number of partitioned curve entities", 12 + 48 + 3 * S);
    n[2] = b.count("number of partitioned surface entities", 12 + 48 + 3 * S);
    n[3] = b.count("number of partitioned volume entities", 12 + 48 + 3 * S);
    for (int dim = 0; dim < 4; ++dim) {
      for (std::int64_t i = 0; i < n[dim]; ++i) {
        const std::int32_t tag = b.i32("entity tag");
        const std::int32_t parent_dim = b.i32("parent dimension");
        if (parent_dim < 0 || parent_dim > 3) b.fail("parent dimension " + std::to_string(parent_dim) + " (0 to 3)");
        const std::int32_t parent_tag = b.i32("parent tag");
        const std::int64_t n_in = b.count("number of partitions of the entity", 4);
        b.skip(static_cast<std::size_t>(n_in) * 4, "partition tags");
        b.skip(dim == 0 ? 24 : 48, "entity bounding box");
        const std::int64_t n_phys = b.count("number of physical tags", 4);
        b.skip(static_cast<std::size_t>(n_phys) * 4, "physical tags");
        if (dim > 0) {
          const std::int64_t n_bound = b.count("number of bounding entities", 4);
          b.skip(static_cast<std::size_t>(n_bound) * 4, "bounding entity tags");
        }
        add_partitioned(dim, tag, parent_dim, parent_tag, line);
      }
    }
    resume_text(start, b.pos());
    r_.expect("$EndPartitionedEntities");
    std::sort(ghost_tags_.begin(), ghost_tags_.end());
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
        add_entity(dim, tag, physical, r_.line());
      }
    }
    end_of("$EndEntities", "$Entities", n[0] + n[1] + n[2] + n[3]);
  }

  void entities41_bin() {
    have_entities_ = true;
    const std::int64_t line = r_.line();
    const std::size_t start = binary_start("$Entities");
    Bytes b(r_, text_, start, line, size_bytes_, "$Entities");
    const std::size_t S = static_cast<std::size_t>(size_bytes_);
    std::int64_t n[4];
    n[0] = b.count("number of point entities", 4 + 24 + S);
    n[1] = b.count("number of curve entities", 4 + 48 + 2 * S);
    n[2] = b.count("number of surface entities", 4 + 48 + 2 * S);
    n[3] = b.count("number of volume entities", 4 + 48 + 2 * S);
    for (int dim = 0; dim < 4; ++dim) {
      for (std::int64_t i = 0; i < n[dim]; ++i) {
        const std::int32_t tag = b.i32("entity tag");
        b.skip(dim == 0 ? 24 : 48, "entity bounding box");
        const std::int64_t n_phys = b.count("number of physical tags", 4);
        int physical = 0;
        for (std::int64_t k = 0; k < n_phys; ++k) {
          const std::int32_t p = b.i32("physical tag");
          if (k == 0) physical = p;
        }
        if (dim > 0) {
          const std::int64_t n_bound = b.count("number of bounding entities", 4);
          b.skip(static_cast<std::size_t>(n_bound) * 4, "bounding entity tags");
        }
        add_entity(dim, tag, physical, line);
      }
    }
    resume_text(start, b.pos());
    r_.expect("$EndEntities");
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
    start_nodes(n);
    for (std::int64_t i = 0; i < n; ++i) {
      no_section_end("$Nodes", n, i);
      const std::int64_t id = node_id();
      const std::int64_t line = r_.line();
      add_node(id, xyz(), line);
    }
    end_of("$EndNodes", "$Nodes", n);
  }

  void nodes22_bin() {
    const std::int64_t line = r_.line();
    const std::int64_t n = r_.integer("number of nodes");
    if (n < 0) r_.fail("number of nodes " + std::to_string(n) + " is negative");
    const std::size_t start = binary_start("$Nodes");
    Bytes b(r_, text_, start, line, size_bytes_, "$Nodes");
    b.check_count("number of nodes", static_cast<std::uint64_t>(n), 28);
    start_nodes(n);
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int32_t id = b.i32("node id");
      if (id < 0) b.fail("negative node id " + std::to_string(id));
      std::array<double, 3> p;
      for (double& x : p) x = b.f64("node coordinates");
      add_node(id, p, line);
    }
    resume_text(start, b.pos());
    end_of("$EndNodes", "$Nodes", n);
  }

  // Node ids numbered consecutively in file order (what gmsh and evomesh write) need no id map:
  // RawMesh's dense numbering from the first id, which builds the map at the first node out of
  // sequence. `n` has been checked against the bytes that remain.
  void start_nodes(std::int64_t n) {
    raw_.dense_ids = true;
    raw_.reserve_nodes(static_cast<std::size_t>(n));
  }
  void add_node(std::int64_t id, const std::array<double, 3>& p, std::int64_t line) {
    if (raw_.dense_ids && raw_.coords.empty()) raw_.dense_first_id = id;
    raw_.add_node(r_, id, p, line);
  }

  // Gmsh 4.8 declares more nodes than its blocks hold when it saves only physical groups: a warning.
  void node_total(std::int64_t declared, std::int64_t seen, std::int64_t line) {
    if (seen == declared) return;
    warnings_.push_back(io_detail::warning_text(
        source_, line,
        "$Nodes declares " + std::to_string(declared) + " nodes, the blocks hold " + std::to_string(seen) +
            " (gmsh miscounts when it saves only physical groups); reading the " + std::to_string(seen)));
  }

  void nodes41() {
    const std::int64_t n_blocks = r_.count("number of node blocks", 4);
    const std::int64_t total = r_.count("number of nodes", 4);
    const std::int64_t header_line = r_.line();
    r_.integer("minimum node tag");
    r_.integer("maximum node tag");
    start_nodes(total);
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
        add_node(ids[static_cast<std::size_t>(i)], p, line);
      }
      seen += n;
    }
    node_total(total, seen, header_line);
    end_of("$EndNodes", "$Nodes", n_blocks);
  }

  void nodes41_bin() {
    const std::int64_t line = r_.line();
    const std::size_t start = binary_start("$Nodes");
    Bytes b(r_, text_, start, line, size_bytes_, "$Nodes");
    const std::size_t S = static_cast<std::size_t>(size_bytes_);
    const std::int64_t n_blocks = b.count("number of node blocks", 12 + S);
    const std::int64_t total = b.count("number of nodes", S + 24);
    b.size("minimum node tag");
    b.size("maximum node tag");
    start_nodes(total);
    std::int64_t seen = 0;
    std::vector<std::int64_t> ids;
    for (std::int64_t k = 0; k < n_blocks; ++k) {
      const std::int32_t dim = b.i32("node block entity dimension");
      if (dim < 0 || dim > 3) b.fail("node block entity dimension " + std::to_string(dim) + " (0 to 3)");
      b.i32("node block entity tag");
      const std::int32_t parametric = b.i32("node block parametric flag");
      if (parametric != 0 && parametric != 1) b.fail("node block parametric flag " + std::to_string(parametric) + " (0 or 1)");
      const int n_param = parametric ? dim : 0;
      const std::int64_t n = b.count("number of nodes in block", S + 8 * static_cast<std::size_t>(3 + n_param));
      if (seen + n > total)
        b.fail("count mismatch: the blocks hold more than the " + std::to_string(total) + " nodes declared");
      ids.resize(static_cast<std::size_t>(n));
      for (std::int64_t& id : ids) id = b.tag("node tag");
      for (std::int64_t i = 0; i < n; ++i) {
        std::array<double, 3> p;
        for (double& x : p) x = b.f64("node coordinates");
        b.skip(8 * static_cast<std::size_t>(n_param), "parametric coordinates");
        add_node(ids[static_cast<std::size_t>(i)], p, line);
      }
      seen += n;
    }
    node_total(total, seen, line);
    resume_text(start, b.pos());
    end_of("$EndNodes", "$Nodes", n_blocks);
  }

  // 4.1: nodes in the order of their tags (evomesh writes node blocks per entity, gmsh regroups them).
  void sort_nodes_by_id() {
    const std::size_t n = raw_.node_ids.size();
    if (std::is_sorted(raw_.node_ids.begin(), raw_.node_ids.end())) return;
    std::vector<std::size_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = i;
    std::sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t c) { return raw_.node_ids[a] < raw_.node_ids[c]; });
    std::vector<std::array<double, 3>> coords(n);
    std::vector<std::int64_t> ids(n), lines(n);
    for (std::size_t i = 0; i < n; ++i) {
      coords[i] = raw_.coords[perm[i]];
      ids[i] = raw_.node_ids[perm[i]];
      lines[i] = raw_.node_lines[perm[i]];
      raw_.id_to_index[ids[i]] = static_cast<std::int32_t>(i);
    }
    raw_.coords = std::move(coords);
    raw_.node_ids = std::move(ids);
    raw_.node_lines = std::move(lines);
  }

  // Adds element `element` of dimension `dim` with node ids `ids`; errors at `line`, or at the last
  // token when `line` is 0.
  void add_element(int dim, std::int64_t element, const std::int64_t* ids, int tag, std::int64_t line, bool at_token) {
    std::int32_t idx[4];
    for (int k = 0; k <= dim; ++k) {
      idx[k] = raw_.find_node(ids[k]);
      if (idx[k] < 0) {
        const std::string p = missing_node(element, ids[k]);
        if (at_token) r_.fail(p);
        r_.fail_at(line, p);
      }
    }
    const int rep = io_detail::repeated_entry(ids, dim + 1);
    if (rep >= 0) {
      const std::string p = "element " + std::to_string(element) + " repeats node " + std::to_string(ids[rep]);
      if (at_token) r_.fail(p);
      r_.fail_at(line, p);
    }
    if (dim == 0) {
      point_ranks_.push_back(raw_.n_cells);
      point_lines_.push_back(line);
    }
    raw_.add_cell(dim, idx, tag, line);
    elem_ids_[dim].push_back(element);
  }

  static std::string missing_node(std::int64_t element, std::int64_t node) {
    return "element " + std::to_string(element) + " names node " + std::to_string(node) + ", which does not exist";
  }

  // Room for n more cells of dimension dim (n checked against the bytes that remain), growing
  // geometrically so that many small blocks do not copy the arrays again and again.
  template <class T>
  static void reserve_more(std::vector<T>& v, std::size_t n) {
    if (v.capacity() - v.size() < n) v.reserve(std::max(v.size() + n, v.size() + v.size() / 2));
  }
  void reserve_cells(int dim, std::int64_t n) {
    if (n <= 0) return;
    const auto k = static_cast<std::size_t>(n);
    reserve_more(elem_ids_[dim], k);
    if (dim == 0) return;
    io_detail::RawCells& c = raw_.cells[dim];
    reserve_more(c.nodes, k * static_cast<std::size_t>(dim + 1));
    reserve_more(c.tags, k);
    reserve_more(c.lines, k);
    reserve_more(c.order, k);
  }

  // Element ids are unique across the file (every dimension). Cheap when, as gmsh and evomesh write
  // them, the ids of each dimension increase and the dimensions' ranges do not overlap; otherwise a
  // sorted copy finds the first repeated id, reported at its second appearance in the file.
  void check_element_ids() {
    bool simple = true;
    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;
    std::size_t total = 0;
    for (int d = 0; d <= 3; ++d) {
      const std::vector<std::int64_t>& ids = elem_ids_[d];
      total += ids.size();
      if (ids.empty()) continue;
      for (std::size_t i = 1; i < ids.size() && simple; ++i) simple = ids[i] > ids[i - 1];
      ranges.emplace_back(ids.front(), ids.back());
    }
    std::sort(ranges.begin(), ranges.end());
    for (std::size_t i = 1; i < ranges.size() && simple; ++i) simple = ranges[i].first > ranges[i - 1].second;
    if (simple) return;
    std::vector<std::int64_t> all;
    all.reserve(total);
    for (int d = 0; d <= 3; ++d) all.insert(all.end(), elem_ids_[d].begin(), elem_ids_[d].end());
    std::sort(all.begin(), all.end());
    const auto dup = std::adjacent_find(all.begin(), all.end());
    if (dup == all.end()) return;
    const std::int64_t id = *dup;
    all = std::vector<std::int64_t>();
    // The first two appearances in file order (rank), with their lines.
    std::int64_t rank[2] = {INT64_MAX, INT64_MAX}, line[2] = {0, 0};
    for (int d = 0; d <= 3; ++d) {
      const std::vector<std::int64_t>& ids = elem_ids_[d];
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != id) continue;
        const std::int64_t r = d == 0 ? point_ranks_[i] : raw_.cells[d].order[i];
        const std::int64_t l = d == 0 ? point_lines_[i] : raw_.cells[d].lines[i];
        if (r < rank[0]) {
          rank[1] = rank[0];
          line[1] = line[0];
          rank[0] = r;
          line[0] = l;
        } else if (r < rank[1]) {
          rank[1] = r;
          line[1] = l;
        }
      }
    }
    r_.fail_at(line[1], "duplicate element id " + std::to_string(id) + " (first used on line " + std::to_string(line[0]) + ")");
  }

  // Reads the dim+1 node ids of element `element` and adds it.
  void element_nodes(int dim, std::int64_t element, int tag, std::int64_t line) {
    std::int64_t ids[4];
    for (int k = 0; k <= dim; ++k) {
      ids[k] = r_.integer("element node id");
      if (raw_.find_node(ids[k]) < 0) r_.fail(missing_node(element, ids[k]));
    }
    add_element(dim, element, ids, tag, line, true);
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

  void elements22_bin() {
    const std::int64_t line = r_.line();
    const std::int64_t n = r_.integer("number of elements");
    if (n < 0) r_.fail("number of elements " + std::to_string(n) + " is negative");
    const std::size_t start = binary_start("$Elements");
    Bytes b(r_, text_, start, line, size_bytes_, "$Elements");
    b.check_count("number of elements", static_cast<std::uint64_t>(n), 8);
    std::int64_t seen = 0;
    while (seen < n) {
      const std::int32_t type = b.i32("element block type");
      const std::int32_t count = b.i32("element block count");
      const std::int32_t n_tags = b.i32("element block number of tags");
      const GmshType t = gmsh_type(type);
      if (t.dim < 0) unsupported_type(r_, line, b.remaining() >= 4 ? b.i32("element id") : 0, type);
      if (count <= 0 || count > n - seen)
        b.fail("element block of " + std::to_string(count) + " elements (" + std::to_string(n - seen) +
               " remain of the " + std::to_string(n) + " declared)");
      if (n_tags < 0) b.fail("element block with " + std::to_string(n_tags) + " tags");
      b.check_count("element block count", static_cast<std::uint64_t>(count),
                    4 * (1 + static_cast<std::size_t>(n_tags) + static_cast<std::size_t>(t.dim + 1)));
      for (std::int32_t i = 0; i < count; ++i) {
        const std::int32_t id = b.i32("element id");
        int tag = 0;
        for (std::int32_t k = 0; k < n_tags; ++k) {
          const std::int32_t v = b.i32("element tag");
          if (k == 0) tag = v;
        }
        std::int64_t ids[4];
        for (int k = 0; k <= t.dim; ++k) ids[k] = b.i32("element node id");
        add_element(t.dim, id, ids, tag, line, false);
      }
      seen += count;
    }
    resume_text(start, b.pos());
    end_of("$EndElements", "$Elements", n);
  }

  // The physical tag of the cells of a block on `entity` (the first physical tag of the entity, of
  // its parent for a partitioned entity); false when the cells are not part of the mesh: a block on
  // a boundary between partitions (the partitioner's lines, triangles or points, whose parent has a
  // higher dimension) or on a ghost entity (copies of cells of another partition).
  bool block_tag(int entity_dim, std::int64_t entity, std::int64_t block_line, int& tag) {
    tag = 0;
    const auto p = partitioned_.find(std::make_pair(entity_dim, entity));
    if (p != partitioned_.end()) {
      if (p->second.first != entity_dim) return false;
      if (!have_entities_) return true;
      const auto it = entity_tags_.find(p->second);
      if (it == entity_tags_.end())
        r_.fail_at(block_line, "element block refers to partitioned " + entity_text(entity_dim, entity) +
                                   ", whose parent " + entity_text(p->second.first, p->second.second) +
                                   " $Entities does not list");
      tag = it->second;
      return true;
    }
    const bool ghost = have_partitions_ && std::binary_search(ghost_tags_.begin(), ghost_tags_.end(), entity);
    if (!have_entities_) return !ghost;
    const auto it = entity_tags_.find(std::make_pair(entity_dim, entity));
    if (it == entity_tags_.end()) {
      if (ghost) return false;
      r_.fail_at(block_line, "element block refers to " + entity_text(entity_dim, entity) + ", which $Entities " +
                                 (have_partitions_ ? "and $PartitionedEntities do" : "does") + " not list");
    }
    tag = it->second;
    return true;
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
      const bool keep = block_tag(entity_dim, entity, block_line, tag);
      if (keep) reserve_cells(t.dim, n);
      for (std::int64_t i = 0; i < n; ++i) {
        no_section_end("$Elements block", n, i);
        const std::int64_t id = r_.integer("element id");
        if (keep) {
          element_nodes(t.dim, id, tag, r_.line());
        } else {
          for (int k = 0; k <= t.dim; ++k) {
            const std::int64_t node = r_.integer("element node id");
            if (raw_.find_node(node) < 0) r_.fail(missing_node(id, node));
          }
        }
      }
      seen += n;
    }
    if (seen != total)
      r_.fail_at(header_line, "$Elements count mismatch: " + std::to_string(total) + " elements declared, the blocks hold " +
              std::to_string(seen));
    end_of("$EndElements", "$Elements", n_blocks);
  }

  void elements41_bin() {
    const std::int64_t line = r_.line();
    const std::size_t start = binary_start("$Elements");
    Bytes b(r_, text_, start, line, size_bytes_, "$Elements");
    const std::size_t S = static_cast<std::size_t>(size_bytes_);
    const std::int64_t n_blocks = b.count("number of element blocks", 12 + S);
    const std::int64_t total = b.count("number of elements", 2 * S);
    b.size("minimum element tag");
    b.size("maximum element tag");
    std::int64_t seen = 0;
    for (std::int64_t k = 0; k < n_blocks; ++k) {
      const std::int32_t entity_dim = b.i32("element block entity dimension");
      if (entity_dim < 0 || entity_dim > 3)
        b.fail("element block entity dimension " + std::to_string(entity_dim) + " (0 to 3)");
      const std::int32_t entity = b.i32("element block entity tag");
      const std::int32_t type = b.i32("element type");
      const GmshType t = gmsh_type(type);
      const std::int64_t n =
          b.count("number of elements in block", t.dim < 0 ? S : S * static_cast<std::size_t>(t.dim + 2));
      if (seen + n > total)
        b.fail("count mismatch: the blocks hold more than the " + std::to_string(total) + " elements declared");
      if (t.dim < 0 && n > 0) unsupported_type(r_, line, b.tag("element id"), type);
      int tag = 0;
      const bool keep = block_tag(entity_dim, entity, line, tag);
      if (keep) reserve_cells(t.dim, n);
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t id = b.tag("element id");
        std::int64_t ids[4];
        for (int j = 0; j <= t.dim; ++j) ids[j] = b.tag("element node tag");
        if (keep) {
          add_element(t.dim, id, ids, tag, line, false);
        } else {
          for (int j = 0; j <= t.dim; ++j)
            if (raw_.find_node(ids[j]) < 0) r_.fail_at(line, missing_node(id, ids[j]));
        }
      }
      seen += n;
    }
    if (seen != total)
      b.fail("count mismatch: " + std::to_string(total) + " elements declared, the blocks hold " + std::to_string(seen));
    resume_text(start, b.pos());
    end_of("$EndElements", "$Elements", n_blocks);
  }

  // 4.1: cells of each dimension in the order of their element tags (evomesh writes one block per
  // entity, numbering elements in its own order).
  void sort_elements_by_id() {
    for (int d = 1; d <= 3; ++d) {
      std::vector<std::int64_t>& ids = elem_ids_[d];
      if (std::is_sorted(ids.begin(), ids.end())) continue;
      io_detail::RawCells& c = raw_.cells[d];
      const std::size_t n = ids.size();
      std::vector<std::size_t> perm(n);
      for (std::size_t i = 0; i < n; ++i) perm[i] = i;
      std::stable_sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
      // One array at a time: the peak is one copy of the largest, not of all.
      const auto nv = static_cast<std::size_t>(d + 1);
      {
        std::vector<std::int32_t> nodes(c.nodes.size());
        for (std::size_t i = 0; i < n; ++i)
          std::copy_n(c.nodes.begin() + static_cast<std::ptrdiff_t>(perm[i] * nv), nv,
                      nodes.begin() + static_cast<std::ptrdiff_t>(i * nv));
        c.nodes = std::move(nodes);
      }
      permute(c.tags, perm);
      permute(c.lines, perm);
      permute(c.order, perm);
      permute(ids, perm);
    }
  }

  template <class T>
  static void permute(std::vector<T>& v, const std::vector<std::size_t>& perm) {
    std::vector<T> out(v.size());
    for (std::size_t i = 0; i < perm.size(); ++i) out[i] = v[perm[i]];
    v = std::move(out);
  }

  // $NodeData (node tags) or $ElementData (element tags of the element dimension; others are ignored).
  void data_section(bool elements) {
    const char* section = elements ? "$ElementData" : "$NodeData";
    const char* end_word = elements ? "$EndElementData" : "$EndNodeData";
    const std::string what = elements ? "element data" : "node data";
    const std::int64_t start = r_.line();
    if (!have_nodes_) r_.fail(std::string(section) + " before $Nodes");
    if (elements && !have_elements_) r_.fail("$ElementData before $Elements");
    const std::int64_t n_strings = r_.count("number of string tags", 1);
    std::string name;
    for (std::int64_t k = 0; k < n_strings; ++k) {
      std::string s = r_.quoted("string tag");
      if (k == 0 && s.find_first_of(std::string("\"\n\r\0", 4)) != std::string::npos)
        r_.fail(std::string(section) + " field name contains a quote, a line break or a NUL byte");
      if (k == 0) name = std::move(s);
    }
    if (n_strings == 0)
      name = "field" + std::to_string(elements ? raw_.cell_fields.size() + 1 : raw_.point_fields.size() + 1);
    const std::int64_t n_reals = r_.count("number of real tags", 1);
    for (std::int64_t k = 0; k < n_reals; ++k) r_.real("real tag");
    const std::int64_t n_ints = r_.count("number of integer tags", 1);
    if (n_ints < 3)
      r_.fail(std::string(section) + " needs 3 integer tags (time step, components, count), found " + std::to_string(n_ints));
    std::int64_t ints[3] = {0, 0, 0};
    for (std::int64_t k = 0; k < n_ints; ++k) {
      const std::int64_t v = r_.integer("integer tag");
      if (k < 3) ints[k] = v;
      if (k == 1 && (v < 1 || v > 9)) r_.fail(what + " '" + name + "': " + std::to_string(v) + " components (1 to 9)");
    }
    const int comps = static_cast<int>(ints[1]);
    const std::int64_t n = ints[2];
    std::vector<std::int64_t> ids;
    std::vector<double> values;
    seen_.resize(raw_.coords.size(), 0);
    if (binary_) {
      const std::int64_t line = r_.line();
      if (n < 0) r_.fail(what + " count " + std::to_string(n) + " is negative");
      const std::size_t from = binary_start(section);
      Bytes b(r_, text_, from, line, size_bytes_, section);
      b.check_count((what + " count").c_str(), static_cast<std::uint64_t>(n), 4 + 8 * static_cast<std::size_t>(comps));
      ids.reserve(static_cast<std::size_t>(n));
      values.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(comps));
      for (std::int64_t i = 0; i < n; ++i) {
        ids.push_back(b.i32(elements ? "element tag" : "node tag"));
        if (!elements) node_entry(ids.back(), name, [&](const std::string& p) { b.fail(p); });
        for (int c = 0; c < comps; ++c) values.push_back(b.f64("data value"));
      }
      resume_text(from, b.pos());
    } else {
      r_.check_count((what + " count").c_str(), n, 1 + comps);
      ids.reserve(static_cast<std::size_t>(n));
      values.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(comps));
      for (std::int64_t i = 0; i < n; ++i) {
        no_section_end(section, n, i);
        ids.push_back(r_.integer(elements ? "element id" : "node id"));
        if (!elements) node_entry(ids.back(), name, [&](const std::string& p) { r_.fail(p); });
        for (int c = 0; c < comps; ++c) values.push_back(r_.real(elements ? "element data value" : "node data value"));
      }
    }
    const std::int64_t data_line = r_.line();
    end_of(end_word, section, n);
    if (elements) {
      element_field(name, comps, ids, values, start, data_line);
      return;
    }
    io_detail::RawPointField f;
    f.field.name = name;
    f.field.components = comps;
    f.sparse = true;
    f.line = start;
    f.nodes.reserve(ids.size());
    for (std::int64_t id : ids) f.nodes.push_back(raw_.find_node(id));
    for (std::int32_t idx : f.nodes) seen_[static_cast<std::size_t>(idx)] = 0;
    f.field.values = std::move(values);
    raw_.add_point_field(std::move(f), warnings_);
  }

  // Checks a $NodeData entry (node exists, not listed twice in this section); `fail` throws.
  template <class Fail>
  void node_entry(std::int64_t id, const std::string& name, const Fail& fail) {
    const std::int32_t idx = raw_.find_node(id);
    if (idx < 0) fail("node data '" + name + "': node " + std::to_string(id) + " does not exist");
    if (seen_[static_cast<std::size_t>(idx)]) fail("node data '" + name + "': node " + std::to_string(id) + " listed twice");
    seen_[static_cast<std::size_t>(idx)] = 1;
  }

  void element_field(const std::string& name, int comps, const std::vector<std::int64_t>& ids,
                     const std::vector<double>& values, std::int64_t start, std::int64_t line) {
    const int dim = !raw_.cells[3].tags.empty() ? 3 : 2;
    if (cell_index_dim_ != dim) {
      cell_index_.clear();
      cell_index_dim_ = dim;
      for (int d = 1; d <= 3; ++d)
        for (std::size_t i = 0; i < elem_ids_[d].size(); ++i)
          cell_index_.emplace(elem_ids_[d][i], std::make_pair(d, i));
    }
    const io_detail::RawCells& E = raw_.cells[dim];
    const std::size_t ne = E.tags.size();
    const auto c = static_cast<std::size_t>(comps);
    std::vector<std::int64_t> slot(ne, -1);  // entry of each element
    std::size_t covered = 0;
    for (std::size_t t = 0; t < ids.size(); ++t) {
      const auto it = cell_index_.find(ids[t]);
      if (it == cell_index_.end())
        r_.fail_at(line, "element data '" + name + "': element " + std::to_string(ids[t]) + " does not exist");
      if (it->second.first != dim) continue;  // facets, lines, points: no element field there
      std::int64_t& s = slot[it->second.second];
      if (s >= 0) r_.fail_at(line, "element data '" + name + "': element " + std::to_string(ids[t]) + " listed twice");
      s = static_cast<std::int64_t>(t);
      ++covered;
    }
    if (covered * 2 < ne) {
      warnings_.push_back(io_detail::warning_text(source_, start, "element field '" + name + "' has values at only " +
                                                                      std::to_string(covered) + " of the " +
                                                                      std::to_string(ne) + " elements; ignored"));
      return;
    }
    if (covered < ne)
      warnings_.push_back(io_detail::warning_text(source_, start, "element field '" + name + "' has no value at " +
                                                                      std::to_string(ne - covered) + " elements (set to 0)"));
    CellField f;
    f.name = name;
    f.components = comps;
    f.values.assign(static_cast<std::size_t>(raw_.n_cells) * c, 0.0);  // indexed by RawCells::order
    for (std::size_t i = 0; i < ne; ++i) {
      if (slot[i] < 0) continue;
      const auto rank = static_cast<std::size_t>(E.order[i]);
      for (std::size_t k = 0; k < c; ++k) f.values[rank * c + k] = values[static_cast<std::size_t>(slot[i]) * c + k];
    }
    for (CellField& g : raw_.cell_fields) {
      if (g.name != name) continue;
      warnings_.push_back(io_detail::warning_text(source_, start, "element field '" + name +
                                                                      "' appears more than once (time steps?); keeping the last"));
      g = std::move(f);
      return;
    }
    raw_.cell_fields.push_back(std::move(f));
  }

  std::string_view text_;
  std::string source_;
  TextReader r_;
  std::size_t base_ = 0;           // offset of r_'s text in text_
  std::int64_t binary_line_ = 1;   // line where the current binary data starts
  std::vector<std::string>& warnings_;
  io_detail::Assembly assembly_;
  RawMesh raw_;
  bool v41_ = false, binary_ = false;
  int size_bytes_ = 8;
  bool have_nodes_ = false, have_elements_ = false, have_entities_ = false, have_partitions_ = false;
  std::map<std::pair<int, std::int64_t>, int> entity_tags_;  // (dim, entity) -> first physical tag
  std::map<std::pair<int, std::int64_t>, std::pair<int, std::int64_t>> partitioned_;  // (dim, entity) -> parent
  std::vector<std::int64_t> ghost_tags_;                    // ghost entities of $PartitionedEntities, sorted
  std::vector<std::int64_t> elem_ids_[4];                   // file element id of each raw cell, per dimension
  std::vector<std::int64_t> point_ranks_, point_lines_;     // rank and line of each point element
  std::unordered_map<std::int64_t, std::pair<int, std::size_t>> cell_index_;  // $ElementData: id -> (dim, index)
  int cell_index_dim_ = -1;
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

void append_xyz(std::string& out, const std::array<double, 3>& p) {
  io_detail::append_double(out, p[0]);
  out += ' ';
  io_detail::append_double(out, p[1]);
  out += ' ';
  io_detail::append_double(out, p[2]);
}

// Raw little-endian bytes (the writer refuses big-endian hosts).
template <class T>
void put(std::string& out, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}
void put_i32(std::string& out, std::int64_t v) { put(out, static_cast<std::int32_t>(v)); }
void put_size(std::string& out, std::size_t v) { put(out, static_cast<std::uint64_t>(v)); }

bool little_endian_host() {
  const std::uint32_t one = 1;
  unsigned char b[4];
  std::memcpy(b, &one, 4);
  return b[0] == 1;
}

// One of the writer's cells: facet f (id f+1) or element e (id nb+e+1).
struct CellRef {
  bool facet;
  std::size_t index;
};

// A $NodeData or $ElementData section: entries (id, values) in the order given.
template <class Values>
void append_data(std::string& out, bool binary, bool elements, const std::string& name, int components, std::size_t n,
                 const Values& entry) {
  const int c = io_detail::padded_components(components);
  out += elements ? "$ElementData\n" : "$NodeData\n";
  out += "1\n\"" + name + "\"\n1\n0\n3\n0\n";
  io_detail::append_int(out, c);
  out += '\n';
  io_detail::append_int(out, static_cast<std::int64_t>(n));
  out += '\n';
  double v[9];
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = entry(i, v);
    for (int k = components; k < c; ++k) v[k] = 0.0;
    if (binary) {
      put_i32(out, id);
      for (int k = 0; k < c; ++k) put(out, v[k]);
    } else {
      io_detail::append_int(out, id);
      for (int k = 0; k < c; ++k) {
        out += ' ';
        io_detail::append_double(out, v[k]);
      }
      out += '\n';
    }
  }
  if (binary) out += '\n';
  out += elements ? "$EndElementData\n" : "$EndNodeData\n";
}

std::string gmsh_bytes(const MeshData& m, const GmshWriteOptions& opt, const std::string& path) {
  io_detail::check_writable(m, path);
  const bool bin = opt.binary;
  if (bin && !little_endian_host()) throw std::invalid_argument(path + ": binary .msh is written on little-endian hosts only");
  const int dim = m.dim;
  const int nv = dim + 1, nf = dim;
  const std::size_t ne = m.n_elements(), nb = m.n_facets(), np = m.n_points();
  if (bin && nb + ne >= static_cast<std::size_t>(INT32_MAX))
    throw std::invalid_argument(path + ": too many cells for binary .msh (32-bit element tags in data sections)");
  auto elem_tag = [&](std::size_t e) { return m.element_tags.empty() ? 0 : m.element_tags[e]; };
  auto facet_tag = [&](std::size_t f) { return m.facet_tags.empty() ? 0 : m.facet_tags[f]; };
  const std::vector<EntityInfo> elem_ents = entities_of(m, m.elements, m.element_tags, nv);
  const std::vector<EntityInfo> facet_ents = entities_of(m, m.facets, m.facet_tags, nf);
  std::map<int, int> elem_ent_of, facet_ent_of;  // tag -> entity number (1..)
  for (std::size_t i = 0; i < elem_ents.size(); ++i) elem_ent_of[elem_ents[i].tag] = static_cast<int>(i) + 1;
  for (std::size_t i = 0; i < facet_ents.size(); ++i) facet_ent_of[facet_ents[i].tag] = static_cast<int>(i) + 1;
  const int elem_type = dim == 2 ? 2 : 4;
  const int facet_type = dim == 2 ? 1 : 2;
  auto cell_nodes = [&](const CellRef& c) {
    return c.facet ? &m.facets[c.index * static_cast<std::size_t>(nf)] : &m.elements[c.index * static_cast<std::size_t>(nv)];
  };
  auto cell_id = [&](const CellRef& c) { return static_cast<std::int64_t>(c.facet ? c.index + 1 : nb + c.index + 1); };

  // Cells in file order: facets, then elements, grouped by entity (increasing tag), MeshData order within.
  std::vector<CellRef> order;
  std::vector<std::pair<std::size_t, std::size_t>> facet_runs(facet_ents.size()), elem_runs(elem_ents.size());  // [first, count)
  order.reserve(nb + ne);
  if (opt.version == GmshVersion::V41) {
    std::vector<std::vector<std::size_t>> fm(facet_ents.size()), em(elem_ents.size());
    for (std::size_t f = 0; f < nb; ++f) fm[static_cast<std::size_t>(facet_ent_of[facet_tag(f)] - 1)].push_back(f);
    for (std::size_t e = 0; e < ne; ++e) em[static_cast<std::size_t>(elem_ent_of[elem_tag(e)] - 1)].push_back(e);
    for (std::size_t k = 0; k < fm.size(); ++k) {
      facet_runs[k] = {order.size(), fm[k].size()};
      for (std::size_t f : fm[k]) order.push_back({true, f});
    }
    for (std::size_t k = 0; k < em.size(); ++k) {
      elem_runs[k] = {order.size(), em[k].size()};
      for (std::size_t e : em[k]) order.push_back({false, e});
    }
  } else {
    for (std::size_t f = 0; f < nb; ++f) order.push_back({true, f});
    for (std::size_t e = 0; e < ne; ++e) order.push_back({false, e});
  }

  std::string out;
  out.reserve(np * 64 + (ne + nb) * 40 + 256);
  out += opt.version == GmshVersion::V41 ? "$MeshFormat\n4.1 " : "$MeshFormat\n2.2 ";
  out += bin ? "1 8\n" : "0 8\n";
  if (bin) {
    put_i32(out, 1);
    out += '\n';
  }
  out += "$EndMeshFormat\n";
  append_physical_names(out, m);

  if (opt.version == GmshVersion::V22) {
    out += "$Nodes\n";
    io_detail::append_int(out, static_cast<std::int64_t>(np));
    out += '\n';
    for (std::size_t i = 0; i < np; ++i) {
      if (bin) {
        put_i32(out, static_cast<std::int64_t>(i) + 1);
        for (double x : m.points[i]) put(out, x);
      } else {
        io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
        out += ' ';
        append_xyz(out, m.points[i]);
        out += '\n';
      }
    }
    out += bin ? "\n$EndNodes\n$Elements\n" : "$EndNodes\n$Elements\n";
    io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
    out += '\n';
    auto put_cell = [&](const CellRef& c) {
      const int tag = c.facet ? facet_tag(c.index) : elem_tag(c.index);
      const int entity = c.facet ? facet_ent_of[tag] : elem_ent_of[tag];
      const std::int32_t* v = cell_nodes(c);
      const int n = c.facet ? nf : nv;
      if (bin) {
        put_i32(out, cell_id(c));
        put_i32(out, tag);
        put_i32(out, entity);
        for (int k = 0; k < n; ++k) put_i32(out, static_cast<std::int64_t>(v[k]) + 1);
        return;
      }
      io_detail::append_int(out, cell_id(c));
      out += ' ';
      io_detail::append_int(out, c.facet ? facet_type : elem_type);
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
    if (bin && nb > 0) {
      put_i32(out, facet_type);
      put_i32(out, static_cast<std::int64_t>(nb));
      put_i32(out, 2);
    }
    for (std::size_t i = 0; i < nb; ++i) put_cell(order[i]);
    if (bin) {
      put_i32(out, elem_type);
      put_i32(out, static_cast<std::int64_t>(ne));
      put_i32(out, 2);
    }
    for (std::size_t i = nb; i < nb + ne; ++i) put_cell(order[i]);
    out += bin ? "\n$EndElements\n" : "$EndElements\n";
  } else {
    // $Entities. Entities of tag 0 have no physical tag when no cell has one; otherwise they get the
    // physical tag 0 (meshio needs a physical tag on every block once one block has one).
    bool any_tagged = false;
    for (const EntityInfo& e : elem_ents) any_tagged |= e.tag != 0;
    for (const EntityInfo& e : facet_ents) any_tagged |= e.tag != 0;
    const std::size_t counts[4] = {0, dim == 2 ? facet_ents.size() : 0, dim == 2 ? elem_ents.size() : facet_ents.size(),
                                   dim == 2 ? 0 : elem_ents.size()};
    out += "$Entities\n";
    if (bin) {
      for (std::size_t c : counts) put_size(out, c);
    } else {
      for (int k = 0; k < 4; ++k) {
        io_detail::append_int(out, static_cast<std::int64_t>(counts[k]));
        out += k < 3 ? ' ' : '\n';
      }
    }
    for (const std::vector<EntityInfo>* ents : {&facet_ents, &elem_ents}) {
      for (std::size_t i = 0; i < ents->size(); ++i) {
        const EntityInfo& e = (*ents)[i];
        const bool has_physical = e.tag != 0 || any_tagged;
        if (bin) {
          put_i32(out, static_cast<std::int64_t>(i) + 1);
          for (double x : e.box) put(out, x);
          put_size(out, has_physical ? 1 : 0);
          if (has_physical) put_i32(out, e.tag);
          put_size(out, 0);
          continue;
        }
        io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
        for (double x : e.box) {
          out += ' ';
          io_detail::append_double(out, x);
        }
        out += has_physical ? " 1 " : " 0";
        if (has_physical) io_detail::append_int(out, e.tag);
        out += " 0\n";
      }
    }
    out += bin ? "\n$EndEntities\n$Nodes\n" : "$EndEntities\n$Nodes\n";

    // Node blocks: nodes in MeshData order (tags 1..n increasing through the file, as meshio's binary
    // $NodeData reader requires), cut into runs; each run goes to an element entity that uses all its
    // nodes (the entity of the previous run while possible).
    std::vector<std::pair<std::int32_t, int>> uses;  // (node, element entity)
    uses.reserve(m.elements.size());
    for (std::size_t e = 0; e < ne; ++e) {
      const int ent = elem_ent_of[elem_tag(e)];
      for (int k = 0; k < nv; ++k) uses.push_back({m.elements[e * static_cast<std::size_t>(nv) + static_cast<std::size_t>(k)], ent});
    }
    std::sort(uses.begin(), uses.end());
    uses.erase(std::unique(uses.begin(), uses.end()), uses.end());
    struct NodeBlock { int entity; std::size_t first, count; };
    std::vector<NodeBlock> nblocks;
    std::size_t u = 0;
    for (std::size_t i = 0; i < np; ++i) {
      const std::size_t u0 = u;
      while (u < uses.size() && static_cast<std::size_t>(uses[u].first) == i) ++u;
      int ent = nblocks.empty() ? 1 : nblocks.back().entity;
      bool keep = u0 == u;  // a node no element uses stays in the current block
      for (std::size_t k = u0; k < u && !keep; ++k) keep = uses[k].second == ent;
      if (!keep) ent = uses[u0].second;
      if (nblocks.empty() || nblocks.back().entity != ent) nblocks.push_back({ent, i, 0});
      ++nblocks.back().count;
    }
    if (bin) {
      put_size(out, nblocks.size());
      put_size(out, np);
      put_size(out, 1);
      put_size(out, np);
    } else {
      io_detail::append_int(out, static_cast<std::int64_t>(nblocks.size()));
      out += ' ';
      io_detail::append_int(out, static_cast<std::int64_t>(np));
      out += " 1 ";
      io_detail::append_int(out, static_cast<std::int64_t>(np));
      out += '\n';
    }
    for (const NodeBlock& b : nblocks) {
      if (bin) {
        put_i32(out, dim);
        put_i32(out, b.entity);
        put_i32(out, 0);
        put_size(out, b.count);
        for (std::size_t i = b.first; i < b.first + b.count; ++i) put_size(out, i + 1);
        for (std::size_t i = b.first; i < b.first + b.count; ++i)
          for (double x : m.points[i]) put(out, x);
        continue;
      }
      io_detail::append_int(out, dim);
      out += ' ';
      io_detail::append_int(out, b.entity);
      out += " 0 ";
      io_detail::append_int(out, static_cast<std::int64_t>(b.count));
      out += '\n';
      for (std::size_t i = b.first; i < b.first + b.count; ++i) {
        io_detail::append_int(out, static_cast<std::int64_t>(i) + 1);
        out += '\n';
      }
      for (std::size_t i = b.first; i < b.first + b.count; ++i) {
        append_xyz(out, m.points[i]);
        out += '\n';
      }
    }
    out += bin ? "\n$EndNodes\n$Elements\n" : "$EndNodes\n$Elements\n";

    // Element blocks: one per entity, facets first.
    const std::size_t n_blocks = facet_ents.size() + elem_ents.size();
    if (bin) {
      put_size(out, n_blocks);
      put_size(out, nb + ne);
      put_size(out, 1);
      put_size(out, nb + ne);
    } else {
      io_detail::append_int(out, static_cast<std::int64_t>(n_blocks));
      out += ' ';
      io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
      out += " 1 ";
      io_detail::append_int(out, static_cast<std::int64_t>(nb + ne));
      out += '\n';
    }
    auto put_block = [&](int entity_dim, int entity, int type, const std::pair<std::size_t, std::size_t>& run) {
      if (bin) {
        put_i32(out, entity_dim);
        put_i32(out, entity);
        put_i32(out, type);
        put_size(out, run.second);
      } else {
        io_detail::append_int(out, entity_dim);
        out += ' ';
        io_detail::append_int(out, entity);
        out += ' ';
        io_detail::append_int(out, type);
        out += ' ';
        io_detail::append_int(out, static_cast<std::int64_t>(run.second));
        out += '\n';
      }
      for (std::size_t i = run.first; i < run.first + run.second; ++i) {
        const CellRef& c = order[i];
        const std::int32_t* v = cell_nodes(c);
        const int n = c.facet ? nf : nv;
        if (bin) {
          put_size(out, static_cast<std::size_t>(cell_id(c)));
          for (int k = 0; k < n; ++k) put_size(out, static_cast<std::size_t>(v[k]) + 1);
          continue;
        }
        io_detail::append_int(out, cell_id(c));
        for (int k = 0; k < n; ++k) {
          out += ' ';
          io_detail::append_int(out, static_cast<std::int64_t>(v[k]) + 1);
        }
        out += '\n';
      }
    };
    for (std::size_t k = 0; k < facet_ents.size(); ++k) put_block(dim - 1, static_cast<int>(k) + 1, facet_type, facet_runs[k]);
    for (std::size_t k = 0; k < elem_ents.size(); ++k) put_block(dim, static_cast<int>(k) + 1, elem_type, elem_runs[k]);
    out += bin ? "\n$EndElements\n" : "$EndElements\n";
  }

  for (const PointField& f : m.point_fields)
    append_data(out, bin, false, f.name, f.components, np, [&](std::size_t i, double* v) {
      for (int k = 0; k < f.components; ++k) v[k] = f.values[i * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(k)];
      return static_cast<std::int64_t>(i) + 1;
    });
  // Element fields: every cell in file order (facets get 0), so that readers that split the values by
  // cell block (meshio) find one value per cell.
  for (const CellField& f : m.cell_fields)
    append_data(out, bin, true, f.name, f.components, order.size(), [&](std::size_t i, double* v) {
      const CellRef& c = order[i];
      for (int k = 0; k < f.components; ++k)
        v[k] = c.facet ? 0.0 : f.values[c.index * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(k)];
      return cell_id(c);
    });
  return out;
}

}  // namespace

MeshData io_detail::read_gmsh_as(std::string_view text, const std::string& source, std::vector<std::string>& warnings,
                                 io_detail::Assembly assembly) {
  GmshReader reader(text, source, warnings, assembly);
  return reader.read();
}

MeshData read_gmsh(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  return io_detail::read_gmsh_as(text, source, warnings, io_detail::Assembly::Mesh);
}

MeshData read_gmsh_file(const std::string& path, std::vector<std::string>& warnings) {
  const FileText text = read_file_text(path);
  return read_gmsh(text.view(), path, warnings);
}

std::string gmsh_text(const MeshData& mesh, const GmshWriteOptions& options, const std::string& path_for_messages) {
  return gmsh_bytes(mesh, options, path_for_messages);
}

std::string gmsh_text(const MeshData& mesh, GmshVersion version, const std::string& path_for_messages) {
  GmshWriteOptions options;
  options.version = version;
  return gmsh_bytes(mesh, options, path_for_messages);
}

void write_gmsh(const std::string& path, const MeshData& mesh, const GmshWriteOptions& options) {
  io_detail::write_file_atomically(path, gmsh_bytes(mesh, options, path));
}

void write_gmsh(const std::string& path, const MeshData& mesh, GmshVersion version) {
  GmshWriteOptions options;
  options.version = version;
  write_gmsh(path, mesh, options);
}

}  // namespace evomesh
