// VTK XML UnstructuredGrid (.vtu: ASCII, base64, appended) reader and writer, .pvd writer: see vtu.h.
#include "io/vtu.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <type_traits>
#include <stdexcept>

#include "common/error.h"
#include "io/binary_codec.h"
#include "io/format_support.h"
#include "io/text_reader.h"

namespace evomesh {

using io_detail::RawMesh;

namespace {

// '\n' in [b, e): blocks of 255 bytes counted in one byte each, which compilers vectorize (the
// appended data of a large file and its ASCII arrays are hundreds of megabytes).
std::int64_t count_newlines(const char* b, const char* e) {
  std::int64_t n = 0;
  while (e - b >= 255) {
    unsigned char c = 0;
    for (int k = 0; k < 255; ++k) c = static_cast<unsigned char>(c + (b[k] == '\n'));
    n += c;
    b += 255;
  }
  for (; b < e; ++b) n += *b == '\n';
  return n;
}

// ---- a minimal XML tree ----
//
// Only the elements the reader interprets are stored (VTKFile > UnstructuredGrid > Piece / FieldData
// > Points, Cells, CellData, PointData, FieldData > DataArray), with only the attributes it reads and,
// for a DataArray, the ranges of its character data; every other element is parsed (so that the
// file is checked to be well-formed) and dropped. Nodes, attributes and text ranges live in three
// deques (stable addresses, no reallocation peak), linked by index: a stored node costs about 64
// bytes and an attribute 48, against at least 12 bytes of text ("<DataArray/>"), so the tree is
// bounded by a few times the file size whatever the file holds.

struct XmlStore;

struct XmlText {
  std::size_t begin = 0, end = 0;
  std::int64_t line = 0;
  std::int32_t next = -1;
};

struct XmlAttr {
  std::string_view key;  // in the file text
  std::string value;     // entities decoded
};

template <class T>
class XmlRange {
public:
  class iterator {
  public:
    iterator(const std::deque<T>* store, std::int32_t i) : store_(store), i_(i) {}
    const T& operator*() const { return (*store_)[static_cast<std::size_t>(i_)]; }
    const T* operator->() const { return &**this; }
    iterator& operator++() {
      i_ = (**this).next;
      return *this;
    }
    bool operator!=(const iterator& o) const { return i_ != o.i_; }

  private:
    const std::deque<T>* store_;
    std::int32_t i_;
  };
  XmlRange(const std::deque<T>* store, std::int32_t first) : store_(store), first_(first) {}
  iterator begin() const { return iterator(store_, first_); }
  iterator end() const { return iterator(store_, -1); }

private:
  const std::deque<T>* store_;
  std::int32_t first_;
};

struct XmlNode {
  std::string_view name;  // in the file text
  std::int64_t line = 0;
  const XmlStore* store = nullptr;
  std::uint32_t attr_first = 0, attr_count = 0;
  std::int32_t first_child = -1, last_child = -1, next = -1;  // next: the next sibling
  std::int32_t text_first = -1, text_last = -1;

  inline const std::string* attr(std::string_view key) const;
  inline XmlRange<XmlNode> children() const;
  inline XmlRange<XmlText> text() const;
};

struct XmlStore {
  std::deque<XmlNode> nodes;
  std::deque<XmlAttr> attrs;
  std::deque<XmlText> texts;
};

const std::string* XmlNode::attr(std::string_view key) const {
  for (std::uint32_t i = 0; i < attr_count; ++i) {
    const XmlAttr& a = store->attrs[attr_first + i];
    if (a.key == key) return &a.value;
  }
  return nullptr;
}
XmlRange<XmlNode> XmlNode::children() const { return XmlRange<XmlNode>(&store->nodes, first_child); }
XmlRange<XmlText> XmlNode::text() const { return XmlRange<XmlText>(&store->texts, text_first); }

// Whether an element named `name` under `parent` (nullptr for the root) is stored, and whether
// its parent may hold only one of it.
bool stored_element(const XmlNode* parent, std::string_view name, bool& single) {
  single = false;
  if (!parent) return true;
  const std::string_view p = parent->name;
  if (p == "VTKFile") return single = name == "UnstructuredGrid" || name == "PUnstructuredGrid";
  if (p == "PUnstructuredGrid") return name == "Piece";  // a .pvtu's pieces: only their Source is read
  if (p == "UnstructuredGrid") {
    single = true;
    return name == "Piece" || name == "FieldData";
  }
  if (p == "Piece") {
    single = true;
    return name == "Points" || name == "Cells" || name == "CellData" || name == "PointData" || name == "FieldData";
  }
  if (p == "Points" || p == "Cells" || p == "CellData" || p == "PointData" || p == "FieldData") return name == "DataArray";
  return false;
}

// The attributes the reader reads; the others are checked and dropped.
bool stored_attribute(std::string_view key) {
  static constexpr std::string_view kKeys[] = {"type", "Name", "NumberOfComponents", "format", "offset",
                                               "NumberOfTuples", "NumberOfPoints", "NumberOfCells", "header_type",
                                               "compressor", "byte_order", "encoding", "Source"};
  for (std::string_view k : kKeys)
    if (k == key) return true;
  return false;
}

class XmlParser {
public:
  XmlParser(std::string_view text, const std::string& source) : s_(text), source_(source) {}

  const XmlNode& document() {
    if (s_.size() >= 3 && s_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
    skip_misc();
    if (pos_ >= s_.size()) fail(line_, "empty file (expected an XML VTKFile)");
    if (s_[pos_] != '<') fail(line_, "not an XML file (expected '<')");
    const std::int32_t root = element(0, -1);
    const XmlNode& r = store_.nodes[static_cast<std::size_t>(root)];
    skip_misc();
    if (pos_ < s_.size()) fail(line_, "unexpected content after the root element </" + std::string(r.name) + ">");
    return r;
  }

private:
  [[noreturn]] void fail(std::int64_t line, const std::string& problem) const { throw InputError(source_, line, problem); }

  bool starts(std::string_view w) const { return s_.compare(pos_, w.size(), w) == 0; }

  void advance(std::size_t n) {
    const std::size_t end = std::min(s_.size(), pos_ + n);
    line_ += count_newlines(s_.data() + pos_, s_.data() + end);
    pos_ = end;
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

  std::string_view name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() && name_char(s_[pos_])) ++pos_;
    if (pos_ == b) fail(line_, "malformed XML: expected a name");
    return s_.substr(b, pos_ - b);
  }

  // The attribute value `v` with its entities decoded, into `out`.
  void decode(std::string_view v, std::int64_t line, std::string& out) const {
    out.clear();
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
  }

  // An attribute name used twice in one element (not well-formed XML).
  [[noreturn]] void repeated_attribute(std::string_view element, std::string_view key, std::int64_t line) const {
    fail(line, "malformed XML: attribute " + std::string(key) + " appears twice in <" + std::string(element) + ">");
  }

  // Attributes up to '>' or "/>" (stored in `n` when `keep`); true when the element is self-closing.
  // The names are checked to be distinct: pairwise for a few, sorted for many.
  bool attributes(XmlNode& n, bool keep) {
    keys_.clear();
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size()) fail(n.line, "malformed XML: tag <" + std::string(n.name) + " is not closed");
      if (starts("/>") || s_[pos_] == '>') {
        const bool closed = s_[pos_] == '/';
        advance(closed ? 2 : 1);
        if (keys_.size() > 8) {
          std::sort(keys_.begin(), keys_.end());
          for (std::size_t i = 1; i < keys_.size(); ++i)
            if (keys_[i].first == keys_[i - 1].first) repeated_attribute(n.name, keys_[i].first, keys_[i].second);
        }
        return closed;
      }
      const std::int64_t key_line = line_;
      const std::string_view key = name();
      if (keys_.size() < 8) {
        for (const auto& k : keys_)
          if (k.first == key) repeated_attribute(n.name, key, key_line);
      }
      keys_.emplace_back(key, key_line);
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '=') fail(line_, "malformed XML: expected '=' after attribute " + std::string(key));
      advance(1);
      skip_ws();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\''))
        fail(line_, "malformed XML: attribute " + std::string(key) + " is not quoted");
      const char q = s_[pos_];
      const std::int64_t line = line_;
      advance(1);
      const std::size_t b = pos_;
      const std::size_t e = s_.find(q, pos_);
      if (e == std::string_view::npos) fail(line, "malformed XML: unterminated value of attribute " + std::string(key));
      const std::string_view raw = s_.substr(b, e - b);
      if (raw.find('<') != std::string_view::npos) fail(line, "malformed XML: '<' in the value of attribute " + std::string(key));
      advance(e + 1 - pos_);
      const bool appended_encoding = n.name == "AppendedData" && key == "encoding";
      if ((keep && stored_attribute(key)) || appended_encoding) {
        decode(raw, line, value_);
        if (appended_encoding) appended_.encoding = value_;
        if (keep) {
          if (n.attr_count == 0) n.attr_first = static_cast<std::uint32_t>(store_.attrs.size());
          store_.attrs.push_back({key, value_});
          ++n.attr_count;
        }
      } else if (raw.find('&') != std::string_view::npos) {
        decode(raw, line, value_);  // checks the entities
      }
    }
  }

  // <AppendedData>: after its '_' come bytes that need not be XML (encoding="raw"); they run to the
  // last "</AppendedData>" of the file.
  void appended_data(const XmlNode& n) {
    appended_.line = n.line;
    skip_ws();
    if (pos_ >= s_.size() || s_[pos_] != '_')
      fail(line_, "the content of <AppendedData> must start with '_'");
    appended_.begin = pos_ + 1;
    const std::size_t close = s_.rfind("</AppendedData");
    if (close == std::string_view::npos || close < appended_.begin)
      fail(n.line, "malformed XML: <AppendedData> is not closed (the file ends)");
    appended_.end = close;
    advance(close + 2 - pos_);
    const std::string_view end = name();
    if (end != "AppendedData") fail(line_, "malformed XML: <AppendedData> is not closed");
    skip_ws();
    if (pos_ >= s_.size() || s_[pos_] != '>') fail(line_, "malformed XML: expected '>' after </AppendedData");
    advance(1);
  }

  std::int32_t new_index(std::size_t size) const {
    if (size >= static_cast<std::size_t>(INT32_MAX)) fail(line_, "too many XML elements");
    return static_cast<std::int32_t>(size);
  }

  // Parses the element at '<'; returns its index in the store when it is stored (under `parent`,
  // -1 for the root), -1 when it is dropped (parent -2: an ancestor was dropped).
  std::int32_t element(int depth, std::int32_t parent) {
    if (depth > 64) fail(line_, "XML nested too deeply");
    XmlNode scratch;
    scratch.line = line_;
    advance(1);  // '<'
    scratch.name = name();
    XmlNode* parent_node = parent >= 0 ? &store_.nodes[static_cast<std::size_t>(parent)] : nullptr;
    bool single = false;
    const bool keep = parent != -2 && stored_element(parent_node, scratch.name, single);
    std::int32_t self = -1;
    XmlNode* n = &scratch;
    if (keep) {
      if (parent_node && single) {
        for (const XmlNode& c : parent_node->children())
          if (c.name == scratch.name) {
            if (scratch.name == "Piece") fail(scratch.line, "several <Piece> elements are not supported");
            fail(scratch.line, "a second <" + std::string(scratch.name) + "> in <" + std::string(parent_node->name) +
                                   "> (the first is on line " + std::to_string(c.line) + ")");
          }
      }
      self = new_index(store_.nodes.size());
      scratch.store = &store_;
      store_.nodes.push_back(scratch);
      n = &store_.nodes.back();
      if (parent_node) {
        if (parent_node->last_child < 0) parent_node->first_child = self;
        else store_.nodes[static_cast<std::size_t>(parent_node->last_child)].next = self;
        parent_node->last_child = self;
      }
    }
    const bool is_appended = n->name == "AppendedData";
    if (is_appended) {
      if (appended_.found) fail(n->line, "more than one <AppendedData> element");
      appended_.found = true;
      appended_.line = n->line;
      appended_.encoding.clear();
    }
    if (attributes(*n, keep)) return self;
    if (is_appended) {
      appended_data(*n);
      return self;
    }
    const bool keep_text = keep && n->name == "DataArray";
    const std::int32_t child_parent = keep ? self : -2;
    for (;;) {
      const std::size_t b = pos_;
      const std::int64_t line = line_;
      {
        const void* lt = pos_ < s_.size() ? std::memchr(s_.data() + pos_, '<', s_.size() - pos_) : nullptr;
        advance(lt ? static_cast<std::size_t>(static_cast<const char*>(lt) - s_.data()) - pos_ : s_.size() - pos_);
      }
      if (keep_text && pos_ > b) {
        // Character data that is not only whitespace (n may have moved: the deque keeps it in place).
        std::size_t k = b;
        while (k < pos_ && (s_[k] == ' ' || s_[k] == '\t' || s_[k] == '\r' || s_[k] == '\n')) ++k;
        if (k < pos_) {
          const std::int32_t t = new_index(store_.texts.size());
          store_.texts.push_back({b, pos_, line, -1});
          if (n->text_last < 0) n->text_first = t;
          else store_.texts[static_cast<std::size_t>(n->text_last)].next = t;
          n->text_last = t;
        }
      }
      if (pos_ >= s_.size()) fail(n->line, "malformed XML: <" + std::string(n->name) + "> is not closed (the file ends)");
      if (starts("</")) {
        const std::int64_t close_line = line_;
        advance(2);
        const std::string_view end = name();
        if (end != n->name)
          fail(close_line, "malformed XML: </" + std::string(end) + "> closes <" + std::string(n->name) + "> of line " +
                               std::to_string(n->line));
        skip_ws();
        if (pos_ >= s_.size() || s_[pos_] != '>') fail(line_, "malformed XML: expected '>' after </" + std::string(end));
        advance(1);
        return self;
      }
      if (starts("<!--")) skip_to("-->", "comment");
      else if (starts("<![CDATA[")) fail(line_, "CDATA sections are not supported");
      else if (starts("<?")) skip_to("?>", "processing instruction");
      else element(depth + 1, child_parent);
    }
  }

  std::string_view s_;
  std::string source_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  XmlStore store_;
  std::vector<std::pair<std::string_view, std::int64_t>> keys_;  // the attribute names of one element
  std::string value_;                                            // one decoded attribute value

public:
  struct Appended {
    bool found = false;
    std::size_t begin = 0, end = 0;  // the bytes after '_' up to "</AppendedData"
    std::int64_t line = 0;
    std::string encoding;
  } appended_;
};

// ---- interpretation ----

// A binary DataArray, decoded: little-endian values of one type.
struct TypeInfo {
  int size = 0;  // bytes per value; 0 = unknown type
  bool is_signed = false, is_float = false;
};

TypeInfo type_info(const std::string& t) {
  if (t == "Float32") return {4, true, true};
  if (t == "Float64") return {8, true, true};
  if (t == "Int8" || t == "Char") return {1, true, false};
  if (t == "UInt8" || t == "UChar") return {1, false, false};
  if (t == "Int16") return {2, true, false};
  if (t == "UInt16") return {2, false, false};
  if (t == "Int32") return {4, true, false};
  if (t == "UInt32") return {4, false, false};
  if (t == "Int64") return {8, true, false};
  if (t == "UInt64") return {8, false, false};
  return {};
}

struct Decoded {
  TypeInfo type;
  io_detail::DecodedBytes bytes;  // in place in the file text (raw uncompressed), in one of the
                                  // vectors below, or owned
  // The typed arrays the reader keeps, decoded straight into (bytes.data is theirs; the reader may
  // move them out, after which the bytes are not read again): the Points array when Float64 with 3
  // components, connectivity and the tag array when Int32.
  enum class Into { bytes, points, int32 } into = Into::bytes;
  std::vector<std::array<double, 3>> points;
  std::vector<std::int32_t> int32;
  static unsigned char* allocate(void* context, std::size_t n) {
    auto* d = static_cast<Decoded*>(context);
    if (d->into == Into::points) {
      d->points.resize((n + 23) / 24);
      return reinterpret_cast<unsigned char*>(d->points.data());
    }
    d->int32.resize((n + 3) / 4);
    return reinterpret_cast<unsigned char*>(d->int32.data());
  }
  /// The values when they are in `int32` (Int32 data not in place); nullptr otherwise.
  const std::int32_t* int32_values() const {
    return into == Into::int32 && !int32.empty() && bytes.data == reinterpret_cast<const unsigned char*>(int32.data())
               ? int32.data() : nullptr;
  }
  bool points_in_vector() const {
    return into == Into::points && !points.empty() && bytes.data == reinterpret_cast<const unsigned char*>(points.data());
  }
  std::size_t count() const { return bytes.size / static_cast<std::size_t>(type.size); }
  std::uint64_t bits(std::size_t k) const {
    const unsigned char* p = bytes.data + k * static_cast<std::size_t>(type.size);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    switch (type.size) {
      case 8: { std::uint64_t v; std::memcpy(&v, p, 8); return v; }
      case 4: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      case 2: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      default: return p[0];
    }
#else
    std::uint64_t v = 0;
    for (int i = type.size - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
#endif
  }
  /// Value k of an integer array already checked by BinValue::integer (no UInt64 above INT64_MAX).
  std::int64_t as_int(std::size_t k) const {
    const std::uint64_t b = bits(k);
    return type.is_signed ? as_signed(b) : static_cast<std::int64_t>(b);
  }
  double as_double(std::size_t k) const {
    const std::uint64_t b = bits(k);
    if (type.is_float) {
      if (type.size == 8) {
        double d;
        std::memcpy(&d, &b, 8);
        return d;
      }
      const auto b32 = static_cast<std::uint32_t>(b);
      float f;
      std::memcpy(&f, &b32, 4);
      return static_cast<double>(f);
    }
    if (!type.is_signed) return static_cast<double>(b);
    return static_cast<double>(as_signed(b));
  }
  std::int64_t as_signed(std::uint64_t b) const {
    const int shift = 64 - 8 * type.size;
    return static_cast<std::int64_t>(b << shift) >> shift;
  }
};

// The value k of a decoded array, with the interface of TextReader that the array callbacks use.
class BinValue {
public:
  BinValue(const Decoded& d, const std::string& source, const std::string& array, std::int64_t line)
      : d_(d), array_(array), reader_(source, std::string_view(), line), line_(line) {}
  std::size_t k = 0;

  double real(const char* what) const {
    const double x = d_.as_double(k);
    if (!std::isfinite(x)) fail(std::string(what) + " " + std::to_string(k) + " is " + number_text(x) + ", not a finite number");
    return x;
  }
  std::int64_t integer(const char* what) const {
    if (d_.type.is_float) fail(std::string(what) + " " + std::to_string(k) + " is not an integer");
    const std::uint64_t b = d_.bits(k);
    if (d_.type.is_signed) return d_.as_signed(b);
    if (b > static_cast<std::uint64_t>(INT64_MAX)) fail(std::string(what) + " " + std::to_string(b) + " is too large");
    return static_cast<std::int64_t>(b);
  }
  std::int64_t integer_in(const char* what, std::int64_t lo, std::int64_t hi) const {
    const std::int64_t v = integer(what);
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    reader_.fail_at(line_, "DataArray '" + array_ + "' (binary): " + problem);
  }
  std::int64_t line() const { return line_; }
  const TextReader& reader() const { return reader_; }

private:
  const Decoded& d_;
  const std::string& array_;
  TextReader reader_;
  std::int64_t line_;
};

const TextReader& as_reader(const TextReader& r) { return r; }
const TextReader& as_reader(const BinValue& v) { return v.reader(); }

class VtuReader {
public:
  VtuReader(std::string_view text, const std::string& source, std::vector<std::string>& warnings)
      : text_(text), source_(source), warnings_(warnings) {
    raw_.source = source;
  }

  MeshData read() {
    if (text_.find_first_not_of(" \t\r\n") == std::string_view::npos) throw InputError(source_, 1, "empty file (expected an XML VTKFile)");
    XmlParser parser(text_, source_);
    const XmlNode& root = parser.document();
    appended_ = parser.appended_;
    if (root.name != "VTKFile") fail(root.line, "not a VTK XML file (root element <" + std::string(root.name) + ">)");
    const std::string* type = root.attr("type");
    if (!type) fail(root.line, "VTKFile has no type attribute");
    if (*type == "PUnstructuredGrid")
      fail(root.line, "VTKFile type=\"PUnstructuredGrid\" is a parallel index of .vtu pieces: give it a .pvtu name to read its pieces");
    if (*type != "UnstructuredGrid")
      fail(root.line, "VTKFile type=\"" + *type + "\" is not supported (evomesh reads UnstructuredGrid .vtu files)");
    root_ = &root;
    const XmlNode* grid = child(root, "UnstructuredGrid");
    if (!grid) fail(root.line, "VTKFile has no <UnstructuredGrid>");
    const XmlNode* piece = nullptr;
    for (const XmlNode& c : grid->children()) {
      if (c.name != "Piece") continue;
      if (piece) fail(c.line, "several <Piece> elements are not supported");
      piece = &c;
    }
    if (!piece) fail(grid->line, "<UnstructuredGrid> has no <Piece>");
    raw_.end_line = piece->line;

    // Decode every binary array first: the counts in the XML are then checked against data present.
    // Before anything is inflated, the sizes the headers declare are bounded against the file's.
    for (bool scan : {true, false}) {
      for (const XmlNode& c : grid->children())
        if (c.name == "FieldData") decode_all(c, true, scan);
      for (const XmlNode& c : piece->children()) decode_all(c, c.name == "FieldData", scan);
      if (scan) check_declared_bytes(*piece);
    }
    check_extents();
    budget_ = decoded_.empty() ? text_.size() / 2 : text_.size() + decoded_bytes_;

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
    for (const XmlNode& c : grid->children())
      if (c.name == "FieldData") read_field_data(c);
    const XmlNode* piece_fd = child(*piece, "FieldData");
    if (piece_fd) read_field_data(*piece_fd);
    return io_detail::assemble(std::move(raw_), warnings_);
  }

private:
  [[noreturn]] void fail(std::int64_t line, const std::string& problem) const { throw InputError(source_, line, problem); }

  static const XmlNode* child(const XmlNode& n, std::string_view name) {
    for (const XmlNode& c : n.children())
      if (c.name == name) return &c;
    return nullptr;
  }

  std::int64_t attr_count(const XmlNode& n, const char* key, std::int64_t min_tokens) const {
    const std::string* v = n.attr(key);
    if (!v) fail(n.line, "<" + std::string(n.name) + "> has no " + key + " attribute");
    std::int64_t c = 0;
    if (!TextReader::parse_integer(*v, c) || c < 0) fail(n.line, std::string(key) + "=\"" + *v + "\" is not a count");
    if (c > static_cast<std::int64_t>(budget_) / min_tokens)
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

  static bool is_ascii(const XmlNode& a) {
    const std::string* format = a.attr("format");
    return !format || *format == "ascii";
  }

  // Checks format and type; true for integer types.
  bool check_array(const XmlNode& a) const {
    if (a.name != "DataArray") fail(a.line, "expected <DataArray>, found <" + std::string(a.name) + ">");
    const std::string* format = a.attr("format");
    if (format && *format != "ascii" && *format != "binary" && *format != "appended")
      fail(a.line, "DataArray '" + array_name(a) + "' has unknown format \"" + *format + "\"");
    const std::string* type = a.attr("type");
    if (!type) fail(a.line, "DataArray '" + array_name(a) + "' has no type");
    const TypeInfo t = type_info(*type);
    if (t.size == 0) fail(a.line, "DataArray '" + array_name(a) + "' has unsupported type \"" + *type + "\"");
    return !t.is_float;
  }

  // ---- binary arrays ----

  [[noreturn]] void fail_array(const XmlNode& a, const std::string& problem) const {
    fail(a.line, "DataArray '" + array_name(a) + "': " + problem);
  }

  int header_bytes(const XmlNode& a) const {
    const std::string* h = root_->attr("header_type");
    if (!h || *h == "UInt32") return 4;
    if (*h == "UInt64") return 8;
    fail_array(a, "header_type=\"" + *h + "\" is not supported (UInt32 or UInt64)");
  }

  bool compressed(const XmlNode& a) const {
    const std::string* c = root_->attr("compressor");
    if (!c || c->empty()) return false;
    if (*c == "vtkZLibDataCompressor") return true;
    fail_array(a, "compressor=\"" + *c + "\" is not supported (evomesh reads vtkZLibDataCompressor or uncompressed data)");
  }

  // scan: only the headers, adding the decoded sizes they declare to declared_bytes_.
  void decode_all(const XmlNode& section, bool field_data, bool scan) {
    for (const XmlNode& a : section.children()) {
      if (a.name != "DataArray" || is_ascii(a)) continue;
      if (field_data) {
        const std::string* type = a.attr("type");
        if (!type || type_info(*type).size == 0) continue;  // e.g. String field data: skipped
      }
      // The arrays the reader keeps as they are: decoded straight into their final storage.
      Decoded::Into into = Decoded::Into::bytes;
      const std::string* type = a.attr("type");
      const std::string* nc = a.attr("NumberOfComponents");
      const std::string* name = a.attr("Name");
      if (type && *type == "Float64" && section.name == "Points" && nc && *nc == "3") into = Decoded::Into::points;
      if (type && *type == "Int32" && name && (!nc || *nc == "1") &&
          ((section.name == "Cells" && *name == "connectivity") ||
           (section.name == "CellData" && (*name == "tag" || *name == "gmsh:physical"))))
        into = Decoded::Into::int32;
      decode(a, into, scan);
    }
  }

  void decode(const XmlNode& a, Decoded::Into into, bool scan) {
    check_array(a);
    const std::string* bo = root_->attr("byte_order");
    if (bo && *bo == "BigEndian")
      fail_array(a, "byte_order=\"BigEndian\" binary data is not supported (evomesh reads LittleEndian data; "
                    "rewrite the file on a little-endian machine or with ASCII data arrays)");
    if (bo && *bo != "LittleEndian") fail_array(a, "unknown byte_order=\"" + *bo + "\"");
    const int hb = header_bytes(a);
    const bool z = compressed(a);
    Decoded d;
    d.type = type_info(*a.attr("type"));
    d.into = into;
    const io_detail::DecodeAllocator alloc = into == Decoded::Into::bytes ? nullptr : &Decoded::allocate;
    const std::string& format = *a.attr("format");
    // Decodes from src, or (scan) reads the header only; false when scanned.
    auto run = [&](io_detail::ByteSource& src) {
      if (scan) {
        declared_bytes_ += io_detail::vtk_declared_bytes(src, z, hb);
        return false;
      }
      d.bytes = io_detail::vtk_decode_bytes(src, z, hb, alloc, &d);
      return true;
    };
    try {
      if (format == "binary") {
        // One range of text (the usual case) is decoded in place; several are joined.
        std::string joined;
        std::string_view text;
        for (const XmlText& t : a.text()) {
          if (text.empty() && joined.empty()) {
            text = text_.substr(t.begin, t.end - t.begin);
            continue;
          }
          if (joined.empty()) joined.assign(text);
          joined.append(text_.substr(t.begin, t.end - t.begin));
        }
        if (!joined.empty()) text = joined;
        io_detail::Base64ByteSource src(text);
        if (!run(src)) return;
        if (!src.at_end()) fail_array(a, "inline base64 data continues after the end of the array");
      } else {
        if (!appended_.found) fail_array(a, "format=\"appended\" but the file has no <AppendedData>");
        const std::string* off = a.attr("offset");
        if (!off) fail_array(a, "format=\"appended\" without an offset attribute");
        std::int64_t o = 0;
        if (!TextReader::parse_integer(*off, o) || o < 0) fail_array(a, "offset=\"" + *off + "\" is not an offset");
        const std::size_t size = appended_.end - appended_.begin;
        if (static_cast<std::uint64_t>(o) >= size)
          fail_array(a, "offset " + *off + " is past the end of the appended data (" + std::to_string(size) + " bytes)");
        const std::string_view data = text_.substr(appended_.begin + static_cast<std::size_t>(o), size - static_cast<std::size_t>(o));
        std::size_t used = 0;
        if (appended_.encoding == "raw") {
          io_detail::RawByteSource src(data);
          if (!run(src)) return;
          used = src.position();
        } else if (appended_.encoding == "base64") {
          io_detail::Base64ByteSource src(data);
          if (!run(src)) return;
          used = src.position();
        } else {
          fail(appended_.line, "<AppendedData> encoding=\"" + appended_.encoding + "\" is not supported (raw or base64)");
        }
        extents_.push_back({static_cast<std::size_t>(o), static_cast<std::size_t>(o) + used, &a});
      }
    } catch (const io_detail::CodecError& e) {
      fail_array(a, std::string(format == "binary" ? "inline binary data: " : "appended data: ") + e.what());
    }
    if (d.bytes.size % static_cast<std::size_t>(d.type.size) != 0)
      fail_array(a, std::to_string(d.bytes.size) + " bytes of data is not a whole number of " + *a.attr("type") + " values");
    decoded_bytes_ += d.bytes.size;
    decoded_.emplace(&a, std::move(d));
  }

  // The decoded data a file may hold: kMaxDecodedRatio times its size (compressed arrays of a mesh
  // inflate far less; zlib alone would allow 1032), and kMinDecodedLimit for any file.
  void check_declared_bytes(const XmlNode& piece) const {
    const std::uint64_t limit = std::max<std::uint64_t>(io_detail::kMinDecodedLimit,
                                                        io_detail::kMaxDecodedRatio * static_cast<std::uint64_t>(text_.size()));
    if (declared_bytes_ > limit)
      fail(piece.line, "the binary arrays declare " + std::to_string(declared_bytes_) +
                           " bytes of data, more than evomesh accepts from a file of " + std::to_string(text_.size()) +
                           " bytes (" + std::to_string(io_detail::kMaxDecodedRatio) + " times its size, at least " +
                           std::to_string(io_detail::kMinDecodedLimit >> 20) + " MiB)");
  }

  // Appended arrays may not overlap.
  void check_extents() {
    std::sort(extents_.begin(), extents_.end(), [](const Extent& x, const Extent& y) { return x.begin < y.begin; });
    for (std::size_t i = 1; i < extents_.size(); ++i)
      if (extents_[i].begin < extents_[i - 1].end)
        fail_array(*extents_[i].node, "its appended data (offset " + std::to_string(extents_[i].begin) +
                                          ") overlaps that of DataArray '" + array_name(*extents_[i - 1].node) +
                                          "' (offsets " + std::to_string(extents_[i - 1].begin) + " to " +
                                          std::to_string(extents_[i - 1].end) + ")");
  }

  // Calls value(k, reader) for each of the `expected` values of array `a`; exactly `expected` must be there.
  template <class F>
  void read_values(const XmlNode& a, std::size_t expected, F&& value) {
    if (!is_ascii(a)) {
      const auto it = decoded_.find(&a);
      if (it == decoded_.end()) fail_array(a, "binary data in an unexpected place");
      const Decoded& d = it->second;
      if (d.count() != expected)
        fail(a.line, "DataArray '" + array_name(a) + "' has " + std::to_string(d.count()) + " values, expected " +
                         std::to_string(expected));
      const std::string name = array_name(a);
      BinValue v(d, source_, name, a.line);
      for (std::size_t k = 0; k < expected; ++k) {
        v.k = k;
        value(k, v);
      }
      return;
    }
    std::size_t k = 0;
    for (const XmlText& t : a.text()) {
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

  // Called before room for `expected` values of array `a` is allocated, so that what is allocated is
  // in proportion to the array's data, not to a count in the XML: a binary array holds exactly its
  // decoded count, an ASCII one at most one value per two bytes of its text. Fails with
  // read_values' message otherwise.
  void require_values(const XmlNode& a, std::size_t expected) const {
    if (!is_ascii(a)) {
      const auto it = decoded_.find(&a);
      if (it != decoded_.end()) check_count(a, it->second, expected);
      return;
    }
    std::size_t bytes = 0;
    for (const XmlText& t : a.text()) bytes += t.end - t.begin;
    if (expected > (bytes + 1) / 2)
      fail(a.line, "DataArray '" + array_name(a) + "' has " + std::to_string(value_count(a)) + " values, expected " +
                       std::to_string(expected));
  }

  // The number of values of an array whose size the XML does not give.
  std::size_t value_count(const XmlNode& a) const {
    if (!is_ascii(a)) return decoded_.at(&a).count();
    std::size_t k = 0;
    for (const XmlText& t : a.text()) {
      TextReader r(source_, text_.substr(t.begin, t.end - t.begin), t.line);
      while (!r.at_end()) {
        r.token("a value");
        ++k;
      }
    }
    return k;
  }

  void read_points(const XmlNode& points) {
    const XmlNode* a = nullptr;
    for (const XmlNode& c : points.children())
      if (c.name == "DataArray") {
        if (a) fail(c.line, "<Points> has more than one DataArray");
        a = &c;
      }
    if (!a) fail(points.line, "<Points> has no DataArray");
    check_array(*a);
    if (components(*a) != 3) fail(a->line, "the Points DataArray must have NumberOfComponents=\"3\"");
    const auto np = static_cast<std::size_t>(n_points_);
    raw_.dense_ids = true;  // node k has id k: no id map
    raw_.dense_first_id = 0;
    if (read_points_binary(*a, np)) return;
    require_values(*a, np * 3);
    raw_.reserve_nodes(np);
    std::array<double, 3> p{};
    std::int64_t line = 0;
    read_values(*a, np * 3, [&](std::size_t k, auto& r) {
      p[k % 3] = r.real("point coordinate");
      if (k % 3 == 0) line = r.line();
      if (k % 3 == 2) raw_.add_node(as_reader(r), static_cast<std::int64_t>(k / 3), p, line);
    });
  }

  // Binary Float64 points: one pass checks every coordinate (what add_node checks), then the array
  // is kept as it is (moved when it was inflated into its vector). False when the generic path must
  // run (another type, a wrong count, a bad coordinate: its message is the generic path's).
  bool read_points_binary(const XmlNode& a, std::size_t np) {
    if (is_ascii(a)) return false;
    const auto it = decoded_.find(&a);
    if (it == decoded_.end()) return false;
    Decoded& d = it->second;
    if (!d.type.is_float || d.type.size != 8 || d.count() != np * 3) return false;
    const unsigned char* bytes = d.bytes.data;
    bool ok = true;
    for (std::size_t i = 0; i < np * 3; ++i) {
      double x;
      std::memcpy(&x, bytes + i * 8, 8);
      const double ax = std::fabs(x);
      ok &= (ax >= 1e-40 && ax <= 1e40) || x == 0;  // io_detail::coordinate_in_range (false for NaN)
    }
    if (!ok) return false;
    if (d.points_in_vector() && d.points.size() == np) {
      raw_.coords = std::move(d.points);
      d.bytes.data = nullptr;
    } else {
      raw_.coords.resize(np);
      if (np > 0) std::memcpy(raw_.coords.data(), bytes, np * 24);
    }
    raw_.node_ids.reserve(np);
    for (std::size_t i = 0; i < np; ++i) raw_.node_ids.push_back(static_cast<std::int64_t>(i));
    raw_.node_lines.assign(np, a.line);
    return true;
  }

  void read_cell_data(const XmlNode& cd) {
    const XmlNode* tag_array = nullptr;
    for (const XmlNode& c : cd.children())
      if (c.name == "DataArray" && array_name(c) == "tag") tag_array = &c;
    if (!tag_array)
      for (const XmlNode& c : cd.children())
        if (c.name == "DataArray" && array_name(c) == "gmsh:physical") tag_array = &c;
    const auto nc = static_cast<std::size_t>(n_cells_);
    for (const XmlNode& c : cd.children()) {
      if (c.name != "DataArray") continue;
      const bool is_int = check_array(c);
      const int comps = components(c);
      if (&c == tag_array) {
        if (!is_int) fail(c.line, "cell data '" + array_name(c) + "' must have an integer type");
        if (comps != 1) fail(c.line, "cell data '" + array_name(c) + "' must have one component");
        if (!is_ascii(c)) {
          // Int32 tags inflated into their vector: kept as they are (every value is an int).
          const auto it = decoded_.find(&c);
          if (it != decoded_.end() && it->second.int32_values() && it->second.count() == nc) {
            tags_ = std::move(it->second.int32);
            it->second.bytes.data = nullptr;
            tags_.resize(nc);
            continue;
          }
        }
        require_values(c, nc);
        tags_.resize(nc);
        read_values(c, nc, [&](std::size_t k, auto& r) {
          tags_[k] = static_cast<int>(r.integer_in("cell tag", INT_MIN, INT_MAX));
        });
        continue;
      }
      CellField f;
      f.name = array_name(c);
      f.components = comps;
      require_values(c, nc * static_cast<std::size_t>(comps));
      f.values.resize(nc * static_cast<std::size_t>(comps));
      read_values(c, f.values.size(), [&](std::size_t k, auto& r) { f.values[k] = r.real("cell data value"); });
      raw_.cell_fields.push_back(std::move(f));
    }
  }

  const XmlNode& cells_array(const XmlNode& cells, const char* name) const {
    for (const XmlNode& c : cells.children())
      if (c.name == "DataArray" && array_name(c) == name) {
        if (!check_array(c)) fail(c.line, std::string("the ") + name + " DataArray must have an integer type");
        return c;
      }
    fail(cells.line, std::string("<Cells> has no DataArray named ") + name);
  }

  // An integer array of <Cells>: the values in memory (ASCII), or read in place from the decoded
  // bytes (binary, once read_values has checked every value).
  struct IntValues {
    std::vector<std::int64_t> vec;
    const Decoded* d = nullptr;
    std::int64_t operator[](std::size_t k) const { return d ? d->as_int(k) : vec[k]; }
  };

  // read_values' check of the number of values of a binary array.
  void check_count(const XmlNode& a, const Decoded& d, std::size_t expected) const {
    if (d.count() != expected)
      fail(a.line, "DataArray '" + array_name(a) + "' has " + std::to_string(d.count()) + " values, expected " +
                       std::to_string(expected));
  }

  template <class T>
  static std::int64_t load(const unsigned char* p, std::size_t k) {
    T v;
    std::memcpy(&v, p + k * sizeof(T), sizeof(T));
    return static_cast<std::int64_t>(v);
  }

  // Binary cells with Int32 or Int64 offsets and connectivity and UInt8 types (what evomesh, VTK,
  // ParaView and meshio write): read_cells' checks, messages and result, in typed loops that read
  // each value once (the offsets twice). False when the generic path must run.
  bool read_cells_binary(const XmlNode& cells, const XmlNode& conn_a, const XmlNode& off_a, const XmlNode& type_a) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (is_ascii(conn_a) || is_ascii(off_a) || is_ascii(type_a)) return false;
    auto find = [&](const XmlNode& a) -> Decoded* {
      const auto it = decoded_.find(&a);
      return it == decoded_.end() ? nullptr : &it->second;
    };
    Decoded* cd = find(conn_a);
    const Decoded* od = find(off_a);
    const Decoded* td = find(type_a);
    if (!cd || !od || !td) return false;
    auto signed_int = [](const TypeInfo& t) { return !t.is_float && t.is_signed && (t.size == 4 || t.size == 8); };
    if (!signed_int(cd->type) || !signed_int(od->type) || td->type.is_float || td->type.is_signed || td->type.size != 1)
      return false;
    if (od->type.size == 4) {
      if (cd->type.size == 4) cells_typed<std::int32_t, std::int32_t>(cells, conn_a, off_a, type_a, *cd, *od, *td);
      else cells_typed<std::int32_t, std::int64_t>(cells, conn_a, off_a, type_a, *cd, *od, *td);
    } else {
      if (cd->type.size == 4) cells_typed<std::int64_t, std::int32_t>(cells, conn_a, off_a, type_a, *cd, *od, *td);
      else cells_typed<std::int64_t, std::int64_t>(cells, conn_a, off_a, type_a, *cd, *od, *td);
    }
    return true;
#else
    (void)cells, (void)conn_a, (void)off_a, (void)type_a;
    return false;
#endif
  }

  // O: the offsets' type, C: the connectivity's. When every cell of the highest dimension comes
  // first in the file (as evomesh writes them), those cells are not added one by one: their nodes are
  // the start of the connectivity (the Int32 array inflated for it is moved, not copied), their tags
  // the start of the tag array, their lines that of the connectivity DataArray.
  template <class O, class C>
  void cells_typed(const XmlNode& cells, const XmlNode& conn_a, const XmlNode& off_a, const XmlNode& type_a,
                   Decoded& cd, const Decoded& od, const Decoded& td) {
    const auto nc = static_cast<std::size_t>(n_cells_);
    check_count(off_a, od, nc);
    const unsigned char* ob = od.bytes.data;
    const unsigned char* tb = td.bytes.data;
    const unsigned char* cb = cd.bytes.data;
    {
      bool monotone = true;
      for (std::size_t k = 1; k < nc; ++k) monotone &= load<O>(ob, k) >= load<O>(ob, k - 1);
      if (nc > 0) monotone &= load<O>(ob, 0) >= 0;
      if (!monotone) {
        const std::string name = array_name(off_a);
        const BinValue v(od, source_, name, off_a.line);
        std::int64_t prev = 0;
        for (std::size_t k = 0; k < nc; ++k) {
          const std::int64_t o = load<O>(ob, k);
          if (o < prev)
            v.fail("cell " + std::to_string(k) + ": offset " + std::to_string(o) + " is smaller than the previous one");
          prev = o;
        }
      }
    }
    check_count(type_a, td, nc);
    const std::int64_t n_conn = nc == 0 ? 0 : load<O>(ob, nc - 1);
    if (n_conn > static_cast<std::int64_t>(budget_))
      fail(off_a.line, "the last offset " + std::to_string(n_conn) + " is absurd for a file of " +
                           std::to_string(text_.size()) + " bytes");
    check_count(conn_a, cd, static_cast<std::size_t>(n_conn));
    if (!tags_.empty() && tags_.size() != nc) fail(cells.line, "cell tags do not match NumberOfCells");
    std::size_t per_dim[4] = {0, 0, 0, 0};
    for (std::size_t c = 0; c < nc; ++c) {
      const unsigned char t = tb[c];
      per_dim[1] += t == 3;
      per_dim[2] += t == 5;
      per_dim[3] += t == 10;
    }
    const int top = per_dim[3] > 0 ? 3 : per_dim[2] > 0 ? 2 : 0;
    std::size_t prefix = 0;
    if (top > 0) {
      const unsigned char code = top == 3 ? 10 : 5;
      while (prefix < nc && tb[prefix] == code) ++prefix;
      if (prefix != per_dim[top]) prefix = 0;
    }
    for (int d = 1; d <= 3; ++d) {
      if (d == top && prefix > 0) continue;
      io_detail::RawCells& rc = raw_.cells[d];
      rc.nodes.reserve(rc.nodes.size() + per_dim[d] * static_cast<std::size_t>(d + 1));
      rc.tags.reserve(rc.tags.size() + per_dim[d]);
      rc.lines.reserve(rc.lines.size() + per_dim[d]);
      rc.order.reserve(rc.order.size() + per_dim[d]);
    }
    const std::int64_t line = conn_a.line;
    const std::int64_t first_rank = raw_.n_cells;
    raw_.n_cells += static_cast<std::int64_t>(prefix);  // the prefix's ranks; add_cell numbers the others
    const auto n_points = static_cast<std::uint64_t>(n_points_);
    std::int64_t begin = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const std::int64_t end = load<O>(ob, c);
      const std::int64_t n = end - begin;
      const int type = tb[c];
      int dim;
      std::int64_t want;
      switch (type) {
        case 1: dim = 0; want = 1; break;
        case 2: dim = 0; want = -1; break;
        case 3: dim = 1; want = 2; break;
        case 5: dim = 2; want = 3; break;
        case 10: dim = 3; want = 4; break;
        default: unsupported(c, type, line);
      }
      if (want > 0 && n != want)
        fail(line, "cell " + std::to_string(c) + ": a " + (dim == 0 ? "vertex" : io_detail::cell_word(dim)) + " has " +
                       std::to_string(want) + " points, not " + std::to_string(n));
      std::int64_t ids[4] = {0, 0, 0, 0};
      std::int32_t idx[4] = {0, 0, 0, 0};
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t p = load<C>(cb, static_cast<std::size_t>(begin + k));
        if (static_cast<std::uint64_t>(p) >= n_points)
          fail(line, "cell " + std::to_string(c) + " names point " + std::to_string(p) + ", which does not exist (" +
                         std::to_string(n_points_) + " points)");
        if (k < 4) {
          ids[k] = p;
          idx[k] = static_cast<std::int32_t>(p);
        }
      }
      if (dim > 0) {
        bool repeated = false;
        for (int i = 1; i <= dim; ++i)
          for (int j = 0; j < i; ++j) repeated |= ids[i] == ids[j];
        if (repeated) {
          const int rep = io_detail::repeated_entry(ids, dim + 1);
          fail(line, "cell " + std::to_string(c) + " repeats point " + std::to_string(ids[rep]));
        }
      }
      if (c >= prefix) raw_.add_cell(dim, idx, tags_.empty() ? 0 : tags_[c], line);
      begin = end;
    }
    if (prefix == 0) return;
    io_detail::RawCells& rc = raw_.cells[top];
    const std::size_t nn = prefix * static_cast<std::size_t>(top + 1);
    if (sizeof(C) == 4 && cd.int32_values()) {
      rc.nodes = std::move(cd.int32);  // inflated into this vector: no copy
      cd.bytes.data = nullptr;
      rc.nodes.resize(nn);
    } else {
      rc.nodes.resize(nn);
      for (std::size_t i = 0; i < nn; ++i) rc.nodes[i] = static_cast<std::int32_t>(load<C>(cb, i));
    }
    if (tags_.empty()) {
      rc.tags.assign(prefix, 0);
    } else {
      rc.tags = std::move(tags_);
      rc.tags.resize(prefix);
      tags_.clear();
    }
    rc.lines.assign(prefix, line);
    rc.order.resize(prefix);
    for (std::size_t i = 0; i < prefix; ++i) rc.order[i] = first_rank + static_cast<std::int64_t>(i);
  }

  void read_cells(const XmlNode& cells) {
    const auto nc = static_cast<std::size_t>(n_cells_);
    const XmlNode& conn_a = cells_array(cells, "connectivity");
    const XmlNode& off_a = cells_array(cells, "offsets");
    const XmlNode& type_a = cells_array(cells, "types");
    if (read_cells_binary(cells, conn_a, off_a, type_a)) return;
    IntValues offsets, types, conn;
    const bool off_bin = !is_ascii(off_a), type_bin = !is_ascii(type_a), conn_bin = !is_ascii(conn_a);
    require_values(off_a, nc);
    require_values(type_a, nc);
    if (!off_bin) offsets.vec.resize(nc);
    if (!type_bin) types.vec.resize(nc);
    std::int64_t prev = 0;
    read_values(off_a, nc, [&](std::size_t k, auto& r) {
      const std::int64_t o = r.integer("cell offset");
      if (o < prev) r.fail("cell " + std::to_string(k) + ": offset " + std::to_string(o) + " is smaller than the previous one");
      prev = o;
      if (!off_bin) offsets.vec[k] = o;
    });
    if (off_bin) offsets.d = &decoded_.at(&off_a);
    read_values(type_a, nc, [&](std::size_t k, auto& r) {
      const std::int64_t t = r.integer("cell type");
      if (!type_bin) types.vec[k] = t;
    });
    if (type_bin) types.d = &decoded_.at(&type_a);
    const std::int64_t n_conn = nc == 0 ? 0 : offsets[nc - 1];
    if (n_conn > static_cast<std::int64_t>(budget_))
      fail(off_a.line, "the last offset " + std::to_string(n_conn) + " is absurd for a file of " +
                           std::to_string(text_.size()) + " bytes");
    // Lines: binary data has the line of its DataArray; ASCII cells the line of their first point.
    std::vector<std::int64_t> lines;
    require_values(conn_a, static_cast<std::size_t>(n_conn));
    if (!conn_bin) {
      conn.vec.resize(static_cast<std::size_t>(n_conn));
      lines.assign(nc, conn_a.line);
    }
    std::size_t cell = 0;
    read_values(conn_a, static_cast<std::size_t>(n_conn), [&](std::size_t k, auto& r) {
      const std::int64_t p = r.integer("cell connectivity");
      if (conn_bin) return;
      conn.vec[k] = p;
      while (cell < nc && static_cast<std::size_t>(cell == 0 ? 0 : offsets[cell - 1]) <= k) {
        if (static_cast<std::size_t>(cell == 0 ? 0 : offsets[cell - 1]) == k) lines[cell] = r.line();
        ++cell;
      }
    });
    if (conn_bin) conn.d = &decoded_.at(&conn_a);
    auto line_of = [&](std::size_t c) { return conn_bin ? conn_a.line : lines[c]; };
    if (!tags_.empty() && tags_.size() != nc) fail(cells.line, "cell tags do not match NumberOfCells");
    {
      std::size_t per_dim[4] = {0, 0, 0, 0};
      for (std::size_t c = 0; c < nc; ++c) {
        const std::int64_t t = types[c];
        if (t == 3) ++per_dim[1];
        else if (t == 5) ++per_dim[2];
        else if (t == 10) ++per_dim[3];
      }
      for (int d = 1; d <= 3; ++d) {
        io_detail::RawCells& rc = raw_.cells[d];
        rc.nodes.reserve(rc.nodes.size() + per_dim[d] * static_cast<std::size_t>(d + 1));
        rc.tags.reserve(rc.tags.size() + per_dim[d]);
        rc.lines.reserve(rc.lines.size() + per_dim[d]);
        rc.order.reserve(rc.order.size() + per_dim[d]);
      }
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const std::int64_t begin = c == 0 ? 0 : offsets[c - 1];
      const std::int64_t n = offsets[c] - begin;
      const std::int64_t type = types[c];
      int dim;
      std::int64_t want;
      switch (type) {
        case 1: dim = 0; want = 1; break;
        case 2: dim = 0; want = -1; break;
        case 3: dim = 1; want = 2; break;
        case 5: dim = 2; want = 3; break;
        case 10: dim = 3; want = 4; break;
        default: unsupported(c, type, line_of(c));
      }
      if (want > 0 && n != want)
        fail(line_of(c), "cell " + std::to_string(c) + ": a " + (dim == 0 ? "vertex" : io_detail::cell_word(dim)) + " has " +
                           std::to_string(want) + " points, not " + std::to_string(n));
      std::int64_t ids[4] = {0, 0, 0, 0};
      std::int32_t idx[4] = {0, 0, 0, 0};
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t p = conn[static_cast<std::size_t>(begin + k)];
        if (p < 0 || p >= n_points_)
          fail(line_of(c), "cell " + std::to_string(c) + " names point " + std::to_string(p) + ", which does not exist (" +
                             std::to_string(n_points_) + " points)");
        if (k < 4) {
          ids[k] = p;
          idx[k] = static_cast<std::int32_t>(p);
        }
      }
      if (dim > 0) {
        const int rep = io_detail::repeated_entry(ids, dim + 1);
        if (rep >= 0) fail(line_of(c), "cell " + std::to_string(c) + " repeats point " + std::to_string(ids[rep]));
      }
      raw_.add_cell(dim, idx, tags_.empty() ? 0 : tags_[c], line_of(c));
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
    for (const XmlNode& c : pd.children()) {
      if (c.name != "DataArray") continue;
      check_array(c);
      io_detail::RawPointField f;
      f.line = c.line;
      f.field.name = array_name(c);
      if (f.field.name.empty()) f.field.name = "field" + std::to_string(raw_.point_fields.size() + 1);
      f.field.components = components(c);
      std::vector<double>& v = f.field.values;
      require_values(c, np * static_cast<std::size_t>(f.field.components));
      v.resize(np * static_cast<std::size_t>(f.field.components));
      read_values(c, v.size(), [&](std::size_t k, auto& r) { v[k] = r.real("point data value"); });
      raw_.add_point_field(std::move(f), warnings_);
    }
  }

  // Tag names: an integer array named after the tag, holding (tag, dimension) pairs, one component
  // (meshio's field_data) or two; any other field data is skipped.
  void read_field_data(const XmlNode& fd) {
    for (const XmlNode& c : fd.children()) {
      if (c.name != "DataArray") continue;
      const std::string* type = c.attr("type");
      if (!type) continue;
      const TypeInfo t = type_info(*type);
      if (t.size == 0 || t.is_float) continue;
      const std::string* nc = c.attr("NumberOfComponents");
      std::int64_t comps = 1;
      if (nc && (!TextReader::parse_integer(*nc, comps) || (comps != 1 && comps != 2))) continue;
      const std::size_t n = value_count(c);
      if (n == 0 || n % 2 != 0 || (comps == 1 && n != 2 && !c.attr("NumberOfTuples"))) continue;
      std::vector<std::int64_t> v;
      v.reserve(n);
      read_values(c, n, [&](std::size_t, auto& r) { v.push_back(r.integer("field data value")); });
      bool names = true;
      for (std::size_t i = 0; i < n; i += 2)
        if (v[i] < INT_MIN || v[i] > INT_MAX || v[i + 1] < 0 || v[i + 1] > 3) names = false;
      if (!names) continue;
      const std::string name = array_name(c);
      for (std::size_t i = 0; i < n; i += 2)
        raw_.names.push_back({static_cast<int>(v[i + 1]), static_cast<int>(v[i]), name, c.line});
    }
  }

  std::string_view text_;
  std::string source_;
  std::vector<std::string>& warnings_;
  RawMesh raw_;
  std::int64_t n_points_ = 0, n_cells_ = 0;
  std::vector<int> tags_;
  static_assert(std::is_same_v<int, std::int32_t>, "tags are decoded as Int32 straight into tags_");
  const XmlNode* root_ = nullptr;
  XmlParser::Appended appended_;
  std::map<const XmlNode*, Decoded> decoded_;
  std::size_t decoded_bytes_ = 0;
  std::uint64_t declared_bytes_ = 0;  // the decoded sizes the binary headers declare
  std::size_t budget_ = 0;  // bytes that bound every count (see attr_count)
  struct Extent {
    std::size_t begin, end;
    const XmlNode* node;
  };
  std::vector<Extent> extents_;
};

// `<ELEMENT type="TYPE" Name="NAME"` and NumberOfComponents when not 1; the tag left open.
void append_array_head(std::string& out, const char* element, const char* type, const std::string& name, int comps) {
  out += element;
  out += " type=\"";
  out += type;
  out += "\" Name=\"" + io_detail::xml_escape(name) + "\"";
  if (comps != 1) {
    out += " NumberOfComponents=\"";
    io_detail::append_int(out, comps);
    out += "\"";
  }
}

void append_array_open(std::string& out, const char* type, const std::string& name, int comps) {
  append_array_head(out, "        <DataArray", type, name, comps);
  out += " format=\"ascii\">\n";
}

const char* const array_close = "        </DataArray>\n";

// A point field named GlobalNodeId (kGlobalNodeIds) of whole numbers, one component: a piece's global
// vertex ids, written as VTK's global ids (Int64, named by <PointData GlobalIds="...">, which
// ParaView's ghost-cell and redistribution filters read). Any other field is written as Float64.
bool is_global_ids(const PointField& f) {
  if (f.name != kGlobalNodeIds || f.components != 1) return false;
  for (double v : f.values)
    if (!(v == std::floor(v) && std::fabs(v) <= 9007199254740992.0)) return false;  // (2^53: exact as a double)
  return true;
}

std::string point_data_open(const MeshData& m) {
  for (const PointField& f : m.point_fields)
    if (is_global_ids(f)) return std::string("      <PointData GlobalIds=\"") + kGlobalNodeIds + "\">\n";
  return "      <PointData>\n";
}

// Tag names as field data: one Int32 array per distinct name holding (tag, dimension) pairs.
std::vector<std::pair<std::string, std::vector<std::int32_t>>> name_arrays(const MeshData& m) {
  std::vector<std::pair<std::string, std::vector<std::int32_t>>> out;
  if (m.tag_names.empty()) return out;
  std::set<int> elem(m.element_tags.begin(), m.element_tags.end()), facet(m.facet_tags.begin(), m.facet_tags.end());
  if (m.element_tags.empty() && m.n_elements() > 0) elem.insert(0);
  if (m.facet_tags.empty() && m.n_facets() > 0) facet.insert(0);
  for (const auto& [tag, name] : m.tag_names) {
    std::vector<std::int32_t>* v = nullptr;
    for (auto& p : out)
      if (p.first == name) v = &p.second;
    if (!v) {
      out.emplace_back(name, std::vector<std::int32_t>());
      v = &out.back().second;
    }
    const bool e = elem.count(tag) > 0, f = facet.count(tag) > 0;
    if (e || !f) v->insert(v->end(), {tag, m.dim});
    if (f) v->insert(v->end(), {tag, m.dim - 1});
  }
  return out;
}

void append_field_data_ascii(std::string& out, const MeshData& m) {
  const auto arrays = name_arrays(m);
  if (arrays.empty()) return;
  out += "    <FieldData>\n";
  for (const auto& [name, v] : arrays) {
    out += "      <DataArray type=\"Int32\" Name=\"" + io_detail::xml_escape(name) + "\" NumberOfTuples=\"";
    io_detail::append_int(out, static_cast<std::int64_t>(v.size()));
    out += "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < v.size(); i += 2) {
      out += "          ";
      io_detail::append_int(out, v[i]);
      out += ' ';
      io_detail::append_int(out, v[i + 1]);
      out += '\n';
    }
    out += "        </DataArray>\n";
  }
  out += "    </FieldData>\n";
}

// Little-endian bytes of a value (whatever the host's byte order).
template <class T>
void put_le(std::string& out, T v) {
  static_assert(std::is_trivially_copyable_v<T> && (sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8));
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t,
                                                  std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
  U u;
  std::memcpy(&u, &v, sizeof u);
  for (std::size_t i = 0; i < sizeof u; ++i) out += static_cast<char>((static_cast<std::uint64_t>(u) >> (8 * i)) & 0xff);
}

class BinaryVtuWriter {
public:
  BinaryVtuWriter(const MeshData& m, const VtuWriteOptions& o) : m_(m), o_(o) {}

  std::string text() {
    const int nv = m_.dim + 1, nf = m_.dim;
    const std::size_t ne = m_.n_elements(), nb = m_.n_facets(), np = m_.n_points();
    out_ += "<?xml version=\"1.0\"?>\n";
    out_ += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"";
    if (o_.compress) out_ += " compressor=\"vtkZLibDataCompressor\"";
    out_ += ">\n  <UnstructuredGrid>\n";
    const auto arrays = name_arrays(m_);
    if (!arrays.empty()) {
      out_ += "    <FieldData>\n";
      for (const auto& [name, v] : arrays) {
        std::string b;
        for (std::int32_t x : v) put_le(b, x);
        array("      ", "Int32", name, 1, static_cast<std::int64_t>(v.size()), b);
      }
      out_ += "    </FieldData>\n";
    }
    out_ += "    <Piece NumberOfPoints=\"";
    io_detail::append_int(out_, static_cast<std::int64_t>(np));
    out_ += "\" NumberOfCells=\"";
    io_detail::append_int(out_, static_cast<std::int64_t>(ne + nb));
    out_ += "\">\n";

    out_ += point_data_open(m_);
    for (const PointField& f : m_.point_fields) {
      if (is_global_ids(f)) {
        std::string b;
        b.reserve(np * 8);
        for (double v : f.values) put_le(b, static_cast<std::int64_t>(v));
        array("        ", "Int64", f.name, 1, -1, b);
        continue;
      }
      const int c = io_detail::padded_components(f.components);
      std::string b;
      b.reserve(np * static_cast<std::size_t>(c) * 8);
      for (std::size_t i = 0; i < np; ++i)
        for (int k = 0; k < c; ++k)
          put_le(b, k < f.components ? f.values[i * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(k)] : 0.0);
      array("        ", "Float64", f.name, c, -1, b);
    }
    out_ += "      </PointData>\n";

    out_ += "      <CellData>\n";
    {
      std::string b;
      b.reserve((ne + nb) * 4);
      for (std::size_t e = 0; e < ne; ++e) put_le<std::int32_t>(b, m_.element_tags.empty() ? 0 : m_.element_tags[e]);
      for (std::size_t f = 0; f < nb; ++f) put_le<std::int32_t>(b, m_.facet_tags.empty() ? 0 : m_.facet_tags[f]);
      array("        ", "Int32", "tag", 1, -1, b);
    }
    for (const CellField& f : m_.cell_fields) {
      const auto c = static_cast<std::size_t>(f.components);
      std::string b;
      b.reserve((ne + nb) * c * 8);
      for (std::size_t i = 0; i < ne * c; ++i) put_le(b, f.values[i]);
      for (std::size_t i = 0; i < nb * c; ++i) put_le(b, 0.0);
      array("        ", "Float64", f.name, f.components, -1, b);
    }
    out_ += "      </CellData>\n";

    out_ += "      <Points>\n";
    {
      std::string b;
      b.reserve(np * 24);
      for (const auto& p : m_.points)
        for (double x : p) put_le(b, x);
      array("        ", "Float64", "Points", 3, -1, b);
    }
    out_ += "      </Points>\n";

    out_ += "      <Cells>\n";
    {
      // Point indices are 32-bit: Int32 connectivity (half the bytes to inflate of Int64); Int32
      // offsets while the last one fits, else Int64.
      std::string b;
      b.reserve((m_.elements.size() + m_.facets.size()) * 4);
      for (std::int32_t v : m_.elements) put_le<std::int32_t>(b, v);
      for (std::int32_t v : m_.facets) put_le<std::int32_t>(b, v);
      array("        ", "Int32", "connectivity", 1, -1, b);
      b.clear();
      const std::uint64_t n_conn = m_.elements.size() + m_.facets.size();
      const bool off32 = n_conn <= static_cast<std::uint64_t>(INT32_MAX);
      b.reserve((ne + nb) * (off32 ? 4 : 8));
      std::int64_t offset = 0;
      for (std::size_t c = 0; c < ne + nb; ++c) {
        offset += c < ne ? nv : nf;
        if (off32) put_le(b, static_cast<std::int32_t>(offset));
        else put_le(b, offset);
      }
      array("        ", off32 ? "Int32" : "Int64", "offsets", 1, -1, b);
      b.assign(ne, static_cast<char>(m_.dim == 2 ? 5 : 10));
      b.append(nb, static_cast<char>(m_.dim == 2 ? 3 : 5));
      array("        ", "UInt8", "types", 1, -1, b);
    }
    out_ += "      </Cells>\n";
    out_ += "    </Piece>\n  </UnstructuredGrid>\n";
    if (o_.encoding == VtuEncoding::Appended) {
      // The data of the last array first: meshio 7.0 looks arrays up by offset while it renumbers
      // them, and finds a renumbered earlier array when its new offset equals a later raw one; in
      // reverse order the array it wants always comes first in the document.
      std::string appended;
      std::vector<std::size_t> offsets(blobs_.size());
      for (std::size_t k = blobs_.size(); k-- > 0;) {
        offsets[k] = appended.size();
        appended += blobs_[k].second;
      }
      for (std::size_t k = blobs_.size(); k-- > 0;) {
        std::string digits;
        io_detail::append_int(digits, static_cast<std::int64_t>(offsets[k]));
        out_.insert(blobs_[k].first, digits);
      }
      out_ += "  <AppendedData encoding=\"raw\">\n   _";
      out_ += appended;
      out_ += "\n  </AppendedData>\n";
    }
    out_ += "</VTKFile>\n";
    return std::move(out_);
  }

private:
  void array(const char* indent, const char* type, const std::string& name, int comps, std::int64_t tuples,
             const std::string& bytes) {
    out_ += indent;
    append_array_head(out_, "<DataArray", type, name, comps);
    if (tuples >= 0) {
      out_ += " NumberOfTuples=\"";
      io_detail::append_int(out_, tuples);
      out_ += "\"";
    }
    std::string header, body;
    io_detail::vtk_encode_parts(bytes.data(), bytes.size(), o_.compress, 8, header, body, 32768, io_detail::kZlibWriteLevel,
                                true);
    if (o_.encoding == VtuEncoding::Appended) {
      out_ += " format=\"appended\" offset=\"";
      blobs_.push_back({out_.size(), header + body});
      out_ += "\"/>\n";
      return;
    }
    out_ += " format=\"binary\">\n";
    out_ += indent;
    out_ += "  ";
    io_detail::append_base64(out_, header.data(), header.size());
    io_detail::append_base64(out_, body.data(), body.size());
    out_ += '\n';
    out_ += indent;
    out_ += "</DataArray>\n";
  }

  const MeshData& m_;
  const VtuWriteOptions& o_;
  std::string out_;
  std::vector<std::pair<std::size_t, std::string>> blobs_;  // appended: where the offset goes, the bytes
};


}  // namespace

MeshData read_vtu(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  VtuReader reader(text, source, warnings);
  return reader.read();
}

MeshData read_vtu_file(const std::string& path, std::vector<std::string>& warnings) {
  const FileText text = read_file_text(path);
  return read_vtu(text.view(), path, warnings);
}

std::string vtu_text(const MeshData& m, const std::string& path_for_messages) {
  return vtu_text(m, VtuWriteOptions{}, path_for_messages);
}

std::string vtu_text(const MeshData& m, const VtuWriteOptions& options, const std::string& path_for_messages) {
  io_detail::check_writable(m, path_for_messages);
  for (const CellField& f : m.cell_fields)
    if (f.name == "tag")
      throw std::invalid_argument(path_for_messages + ": cannot write this mesh: a cell field may not be called 'tag'");
  if (options.encoding != VtuEncoding::Ascii) return BinaryVtuWriter(m, options).text();
  const int nv = m.dim + 1, nf = m.dim;
  const std::size_t ne = m.n_elements(), nb = m.n_facets(), np = m.n_points();
  std::string out;
  out.reserve(np * 64 + (ne + nb) * 48 + 1024);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n";
  append_field_data_ascii(out, m);
  out += "    <Piece NumberOfPoints=\"";
  io_detail::append_int(out, static_cast<std::int64_t>(np));
  out += "\" NumberOfCells=\"";
  io_detail::append_int(out, static_cast<std::int64_t>(ne + nb));
  out += "\">\n";

  out += point_data_open(m);
  for (const PointField& f : m.point_fields) {
    if (is_global_ids(f)) {
      append_array_open(out, "Int64", f.name, 1);
      for (double v : f.values) {
        out += "          ";
        io_detail::append_int(out, static_cast<std::int64_t>(v));
        out += '\n';
      }
      out += array_close;
      continue;
    }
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

void write_vtu(const std::string& path, const MeshData& mesh, const VtuWriteOptions& options) {
  io_detail::write_file_atomically(path, vtu_text(mesh, options, path));
}

std::string pvtu_text(const MeshData& layout, const std::vector<std::string>& sources) {
  std::string out = "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <PUnstructuredGrid GhostLevel=\"0\">\n";
  const auto declare = [&](const char* type, const std::string& name, int comps) {
    append_array_head(out, "      <PDataArray", type, name, comps);
    out += "/>\n";
  };
  // The arrays of the pieces, as the writers above write them.
  std::string open = point_data_open(layout);
  out += "    <PPointData" + open.substr(open.find("<PointData") + 10);
  for (const PointField& f : layout.point_fields) {
    if (is_global_ids(f)) declare("Int64", f.name, 1);
    else declare("Float64", f.name, io_detail::padded_components(f.components));
  }
  out += "    </PPointData>\n    <PCellData>\n";
  declare("Int32", "tag", 1);
  for (const CellField& f : layout.cell_fields) declare("Float64", f.name, f.components);
  out += "    </PCellData>\n    <PPoints>\n";
  declare("Float64", "Points", 3);
  out += "    </PPoints>\n";
  for (const std::string& source : sources) out += "    <Piece Source=\"" + io_detail::xml_escape(source) + "\"/>\n";
  out += "  </PUnstructuredGrid>\n</VTKFile>\n";
  return out;
}

namespace io_detail {

std::vector<std::pair<std::string, std::int64_t>> pvtu_sources(std::string_view text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) throw InputError(source, 1, "empty file (expected an XML VTKFile)");
  XmlParser parser(text, source);
  const XmlNode& root = parser.document();
  if (root.name != "VTKFile") throw InputError(source, root.line, "not a VTK XML file (root element <" + std::string(root.name) + ">)");
  const std::string* type = root.attr("type");
  if (!type) throw InputError(source, root.line, "VTKFile has no type attribute");
  if (*type != "PUnstructuredGrid")
    throw InputError(source, root.line, "VTKFile type=\"" + *type + "\" is not a parallel UnstructuredGrid (a .pvtu index has type=\"PUnstructuredGrid\")");
  const XmlNode* grid = nullptr;
  for (const XmlNode& c : root.children())
    if (c.name == "PUnstructuredGrid") grid = &c;
  if (!grid) throw InputError(source, root.line, "VTKFile has no <PUnstructuredGrid>");
  std::vector<std::pair<std::string, std::int64_t>> sources;
  for (const XmlNode& c : grid->children()) {
    const std::string* file = c.attr("Source");
    if (!file || file->empty()) throw InputError(source, c.line, "<Piece> has no Source attribute (the file of the piece)");
    sources.emplace_back(*file, c.line);
  }
  if (sources.empty()) throw InputError(source, grid->line, "<PUnstructuredGrid> has no <Piece>");
  return sources;
}

}  // namespace io_detail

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
