// The evomesh command, run as a user runs it: every test spawns the built binary (EVOMESH_BIN) in a
// fresh temporary directory and checks its exit status (0 ok, 1 bad input, 2 bad usage, 3 incomplete),
// its stdout and stderr (captured to files), and the files it leaves behind. Meshes are the samples
// of tests/data/io and small Gmsh 2.2 files written here, so that a moved copy (scaled, rotated,
// mirrored) of a mesh is one line of arithmetic.
#include <catch2/catch.hpp>

#include "sandbox.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef EVOMESH_BIN
#error "EVOMESH_BIN must name the evomesh executable"
#endif
#ifndef EVOMESH_TEST_DATA
#error "EVOMESH_TEST_DATA must name tests/data"
#endif

extern char** environ;

namespace {

namespace fs = std::filesystem;

std::string data_file(const std::string& name) { return std::string(EVOMESH_TEST_DATA) + "/io/" + name; }

// ---- a minimal JSON reader: enough to prove that stdout is exactly one object ----------------------

struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;
  std::vector<std::pair<std::string, JsonValue>> members;

  const JsonValue* find(const std::string& key) const {
    for (const auto& [k, v] : members)
      if (k == key) return &v;
    return nullptr;
  }
  const JsonValue& at(const std::string& key) const {
    const JsonValue* v = find(key);
    if (!v) throw std::runtime_error("JSON object has no key '" + key + "'");
    return *v;
  }
  double num(const std::string& key) const {
    const JsonValue& v = at(key);
    if (v.kind != Kind::Number) throw std::runtime_error("JSON key '" + key + "' is not a number");
    return v.number;
  }
};

class JsonParser {
public:
  explicit JsonParser(const std::string& s) : s_(s) {}

  /// The one value of the whole text (whitespace around it allowed); throws on anything else.
  JsonValue parse_document() {
    JsonValue v = value();
    skip_space();
    if (pos_ != s_.size()) fail("text after the JSON value");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(pos_));
  }
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\r' || s_[pos_] == '\t')) ++pos_;
  }
  char peek() {
    skip_space();
    if (pos_ >= s_.size()) fail("unexpected end");
    return s_[pos_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(pos_, w.size(), w) != 0) return false;
    pos_ += w.size();
    return true;
  }
  JsonValue value() {
    JsonValue v;
    const char c = peek();
    if (c == '{') {
      v.kind = JsonValue::Kind::Object;
      ++pos_;
      if (peek() == '}') {
        ++pos_;
        return v;
      }
      for (;;) {
        if (peek() != '"') fail("expected a key");
        std::string key = string();
        if (v.find(key)) fail("duplicate key '" + key + "'");
        expect(':');
        v.members.emplace_back(std::move(key), value());
        if (peek() == ',') {
          ++pos_;
          continue;
        }
        expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.kind = JsonValue::Kind::Array;
      ++pos_;
      if (peek() == ']') {
        ++pos_;
        return v;
      }
      for (;;) {
        v.items.push_back(value());
        if (peek() == ',') {
          ++pos_;
          continue;
        }
        expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.kind = JsonValue::Kind::String;
      v.text = string();
      return v;
    }
    if (literal("true")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = true;
      return v;
    }
    if (literal("false")) {
      v.kind = JsonValue::Kind::Bool;
      return v;
    }
    if (literal("null")) return v;
    static const std::regex number_syntax(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
    std::size_t end = pos_;
    while (end < s_.size() && std::string("+-.eE0123456789").find(s_[end]) != std::string::npos) ++end;
    const std::string token = s_.substr(pos_, end - pos_);
    if (token.empty() || !std::regex_match(token, number_syntax)) fail("not a JSON value");
    v.kind = JsonValue::Kind::Number;
    v.number = std::strtod(token.c_str(), nullptr);
    pos_ = end;
    return v;
  }
  std::string string() {
    expect('"');
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) fail("unterminated escape");
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (pos_ + 4 > s_.size()) fail("short \\u escape");
          const unsigned code = static_cast<unsigned>(std::stoul(s_.substr(pos_, 4), nullptr, 16));
          pos_ += 4;
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: fail("bad escape");
      }
    }
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

JsonValue parse_json(const std::string& text) { return JsonParser(text).parse_document(); }

// ---- running the command -------------------------------------------------------------------------

using evomesh_test::RunResult;

/// A fresh directory for one test (tests/apps/sandbox.h).
struct Sandbox : evomesh_test::Sandbox {
  Sandbox() : evomesh_test::Sandbox("evomesh_cli_test_") {}
};

using evomesh_test::contains;

/// Every line of stderr is a warning ("evomesh: warning: ...").
bool only_warnings(const std::string& err) {
  std::istringstream lines(err);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("evomesh: warning: ", 0) != 0) return false;
  return true;
}

/// stderr holds "FILE:LINE: problem" for `file` (its basename is enough: the path is as given).
bool names_file_and_line(const std::string& err, const std::string& file) {
  const std::string name = fs::path(file).filename().string();
  const std::regex pattern(std::regex_replace(name, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") + ":[0-9]+: .+");
  return std::regex_search(err, pattern);
}

// ---- small meshes --------------------------------------------------------------------------------

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

using Map2 = std::function<std::array<double, 2>(double, double)>;

struct GridOptions {
  int nx = 4, ny = 3;           // cells of the unit square
  bool clockwise = false;       // every triangle reversed
  bool other_diagonal = false;  // split each cell by the other diagonal (same nodes, other connectivity)
};

/// The unit square, nx by ny cells split by diagonals, as Gmsh 2.2: boundary lines tagged 1 left,
/// 2 right, 3 bottom and top (named), triangles tagged 10; `map` moves every node.
std::string grid_msh(const GridOptions& o, const Map2& map = [](double x, double y) { return std::array<double, 2>{x, y}; }) {
  auto id = [&](int i, int j) { return j * (o.nx + 1) + i + 1; };
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n4\n1 1 \"left\"\n1 2 \"right\"\n1 3 \"walls\"\n2 10 \"plate\"\n$EndPhysicalNames\n";
  s += "$Nodes\n" + std::to_string((o.nx + 1) * (o.ny + 1)) + "\n";
  for (int j = 0; j <= o.ny; ++j)
    for (int i = 0; i <= o.nx; ++i) {
      const auto p = map(static_cast<double>(i) / o.nx, static_cast<double>(j) / o.ny);
      s += std::to_string(id(i, j)) + " " + number(p[0]) + " " + number(p[1]) + " 0\n";
    }
  s += "$EndNodes\n";
  std::vector<std::string> elements;
  auto line = [&](int tag, int a, int b) { elements.push_back("1 2 " + std::to_string(tag) + " 1 " + std::to_string(a) + " " + std::to_string(b)); };
  for (int i = 0; i < o.nx; ++i) line(3, id(i, 0), id(i + 1, 0));
  for (int j = 0; j < o.ny; ++j) line(2, id(o.nx, j), id(o.nx, j + 1));
  for (int i = o.nx; i > 0; --i) line(3, id(i, o.ny), id(i - 1, o.ny));
  for (int j = o.ny; j > 0; --j) line(1, id(0, j), id(0, j - 1));
  auto triangle = [&](int a, int b, int c) {
    if (o.clockwise) std::swap(b, c);
    elements.push_back("2 2 10 2 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c));
  };
  for (int j = 0; j < o.ny; ++j)
    for (int i = 0; i < o.nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (o.other_diagonal) {
        triangle(a, b, d);
        triangle(b, c, d);
      } else {
        triangle(a, b, c);
        triangle(a, c, d);
      }
    }
  s += "$Elements\n" + std::to_string(elements.size()) + "\n";
  for (std::size_t e = 0; e < elements.size(); ++e) s += std::to_string(e + 1) + " " + elements[e] + "\n";
  return s + "$EndElements\n";
}

/// Two tetrahedra sharing a face, boundary triangles tagged 1 ("skin"), tetrahedra 7 ("solid"),
/// every coordinate multiplied by `scale`. With `invert_second`, the second tetrahedron (line 26) is
/// negative.
std::string two_tets_msh(double scale = 1.0, bool invert_second = false) {
  const double p[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 1 \"skin\"\n3 7 \"solid\"\n$EndPhysicalNames\n$Nodes\n5\n";
  for (int v = 0; v < 5; ++v)
    s += std::to_string(v + 1) + " " + number(scale * p[v][0]) + " " + number(scale * p[v][1]) + " " + number(scale * p[v][2]) + "\n";
  return s + "$EndNodes\n$Elements\n8\n1 2 2 1 1 1 3 2\n2 2 2 1 1 1 2 4\n3 2 2 1 1 1 4 3\n4 2 2 1 1 2 3 5\n5 2 2 1 1 2 5 4\n"
             "6 2 2 1 1 3 4 5\n7 4 2 7 1 1 2 3 4\n" + (invert_second ? "8 4 2 7 1 2 3 5 4\n" : "8 4 2 7 1 2 3 4 5\n") + "$EndElements\n";
}

/// Two triangles on the unit square with untagged boundary, as Gmsh 2.2. Line 8 is node 3 (whose x
/// is `x3`), line 14 the second triangle (nodes `second`).
std::string square_msh(const std::string& x3 = "1", const std::string& second = "1 3 4") {
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 " + x3 + " 1 0\n4 0 1 0\n$EndNodes\n$Elements\n2\n"
         "1 2 0 1 2 3\n2 2 0 " + second + "\n$EndElements\n";
}

// ---- info --json -------------------------------------------------------------------------------

/// What a conversion must keep: dimension, counts, boundary facets per tag.
struct Counts {
  int dim = 0;
  long vertices = 0, elements = 0, boundary_facets = 0;
  std::map<std::string, long> tags;
  bool operator==(const Counts& o) const {
    return dim == o.dim && vertices == o.vertices && elements == o.elements && boundary_facets == o.boundary_facets && tags == o.tags;
  }
};

std::ostream& operator<<(std::ostream& os, const Counts& c) {
  os << "dim " << c.dim << ", " << c.vertices << " vertices, " << c.elements << " elements, " << c.boundary_facets << " facets, tags";
  for (const auto& [tag, n] : c.tags) os << " " << tag << ":" << n;
  return os;
}

Counts counts_of(const JsonValue& j) {
  Counts c;
  c.dim = static_cast<int>(j.num("dim"));
  c.vertices = static_cast<long>(j.num("vertices"));
  c.elements = static_cast<long>(j.num("elements"));
  c.boundary_facets = static_cast<long>(j.num("boundary_facets"));
  for (const auto& [tag, n] : j.at("tags").members) c.tags[tag] = static_cast<long>(n.number);
  return c;
}

/// `evomesh info FILE --json --quiet`, which must succeed with one JSON object on stdout.
JsonValue info_json(const Sandbox& box, const std::string& file) {
  const RunResult r = box.run({"info", file, "--json", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  REQUIRE(r.err.empty());
  const JsonValue j = parse_json(r.out);
  REQUIRE(j.kind == JsonValue::Kind::Object);
  return j;
}

}  // namespace

TEST_CASE("the command and every subcommand answer --help and --version", "[apps][cli]") {
  Sandbox box;
  RunResult r = box.run({"--help"});
  INFO(r);
  CHECK(r.status == 0);
  CHECK(contains(r.out, "usage: evomesh COMMAND"));
  for (const char* command : {"info", "convert", "deformation", "mesh", "demo"}) CHECK(contains(r.out, std::string("  ") + command));
  CHECK(r.err.empty());

  r = box.run({"--version"});
  CHECK(r.status == 0);
  CHECK(std::regex_match(r.out, std::regex("evomesh [0-9]+\\.[0-9]+\\.[0-9]+\n")));

  for (const std::string command : {"info", "convert", "deformation", "mesh", "demo"}) {
    for (const std::string flag : {"--help", "-h"}) {
      const RunResult h = box.run({command, flag});
      INFO(command << " " << flag << "\n" << h);
      CHECK(h.status == 0);
      CHECK(h.out.rfind("usage: evomesh " + command, 0) == 0);
      CHECK(contains(h.out, "--help"));
      CHECK(h.err.empty());
    }
    const RunResult v = box.run({command, "--version"});
    CHECK(v.status == 0);
    CHECK(v.out.rfind("evomesh ", 0) == 0);
  }
  CHECK(box.files().empty());
}

TEST_CASE("bad usage exits 2 with a message and writes nothing", "[apps][cli]") {
  Sandbox box;
  const std::string mesh = box.write("square.msh", grid_msh({}));
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"nosuchcommand"},
      {"--nosuchoption"},
      {"info"},
      {"info", mesh, "extra"},
      {"info", mesh, "--nosuchoption"},
      {"info", mesh, "--json=yes"},
      {"convert", mesh},
      {"convert", mesh, "out.vtu", "--frobnicate"},
      {"deformation", mesh},
      {"deformation", mesh, mesh, "--out"},
      {"deformation", mesh, mesh, "--out", "sigma.msh"},
      {"deformation", mesh, mesh, "--threshold", "abc"},
      {"mesh"},
      {"mesh", "square"},
      {"mesh", "nosuchdomain", "x.vtu"},
      {"mesh", "square", "out.vtu", "--size"},
      {"mesh", "square", "out.vtu", "--size", "0"},
      {"mesh", "square", "out.vtu", "--size", "-1"},
      {"mesh", "square", "out.vtu", "--size", "nan"},
      {"mesh", "square", "out.vtu", "--size", "0.1x"},
      {"demo", "nosuchdemo"},
  };
  for (const auto& args : cases) {
    const RunResult r = box.run(args);
    std::string line;
    for (const std::string& a : args) line += " " + a;
    INFO("evomesh" << line << "\n" << r);
    CHECK(r.status == 2);
    CHECK(!r.err.empty());
    CHECK(r.out.empty());
    CHECK(box.files() == std::vector<std::string>{"square.msh"});
  }
  const RunResult unknown = box.run({"nosuchcommand"});
  CHECK(contains(unknown.err, "unknown command"));
  const RunResult option = box.run({"info", mesh, "--nosuchoption"});
  CHECK(contains(option.err, "--nosuchoption"));
  const RunResult domain = box.run({"mesh", "nosuchdomain", "x.vtu"});
  CHECK(contains(domain.err, "nosuchdomain"));
  CHECK(contains(domain.err, "square"));  // the known domains are listed
}

TEST_CASE("info --json prints exactly one object with the documented keys and warnings only on stderr", "[apps][cli]") {
  Sandbox box;
  const std::string grid = box.write("grid.msh", grid_msh({}));
  const std::string tets = box.write("tets.msh", two_tets_msh());
  const std::vector<std::string> files = {data_file("gmsh22_sparse_crlf.msh"), data_file("gmsh41_square_parametric.msh"),
                                          data_file("medit_square.mesh"), data_file("paraview_like.vtu"), grid, tets};
  for (const std::string& file : files) {
    const RunResult r = box.run({"info", file, "--json"});
    INFO(file << "\n" << r);
    REQUIRE(r.status == 0);
    CHECK(only_warnings(r.err));
    JsonValue j;
    REQUIRE_NOTHROW(j = parse_json(r.out));
    REQUIRE(j.kind == JsonValue::Kind::Object);
    for (const char* key : {"dim", "vertices", "elements", "boundary_facets", "tags", "valid", "problems"}) CHECK(j.find(key));
    const int dim = static_cast<int>(j.num("dim"));
    const std::string what = dim == 2 ? "angle" : "dihedral", other = dim == 2 ? "dihedral" : "angle";
    CHECK(j.find("min_" + what + "_deg"));
    CHECK(j.find("max_" + what + "_deg"));
    CHECK_FALSE(j.find("min_" + other + "_deg"));
    CHECK(j.at("valid").kind == JsonValue::Kind::Bool);
    CHECK(j.at("valid").boolean);
    CHECK(j.at("problems").kind == JsonValue::Kind::Array);
    CHECK(j.at("problems").items.empty());
    CHECK(j.at("tags").kind == JsonValue::Kind::Object);
    CHECK(j.num("min_" + what + "_deg") > 0);
    CHECK(j.num("min_" + what + "_deg") <= j.num("max_" + what + "_deg"));
    CHECK(j.num("max_" + what + "_deg") < 180);
    long facets = 0;
    for (const auto& [tag, n] : j.at("tags").members) facets += static_cast<long>(n.number);
    CHECK(facets == static_cast<long>(j.num("boundary_facets")));
  }

  // The Gmsh 2.2 sample: CRLF, sparse ids, an unused node, a point element, an untagged line.
  const RunResult sample = box.run({"info", data_file("gmsh22_sparse_crlf.msh"), "--json"});
  const JsonValue j = parse_json(sample.out);
  CHECK(j.num("dim") == 2);
  CHECK(j.num("vertices") == 4);
  CHECK(j.num("elements") == 2);
  CHECK(j.num("boundary_facets") == 4);
  CHECK(!sample.err.empty());
  CHECK(contains(sample.err, "gmsh22_sparse_crlf.msh:"));
  const RunResult quiet = box.run({"info", data_file("gmsh22_sparse_crlf.msh"), "--json", "--quiet"});
  CHECK(quiet.err.empty());
  CHECK(quiet.out == sample.out);

  const JsonValue g = info_json(box, grid);
  CHECK(g.num("vertices") == 20);
  CHECK(g.num("elements") == 24);
  CHECK(g.num("boundary_facets") == 14);
  CHECK(counts_of(g).tags == std::map<std::string, long>{{"1", 3}, {"2", 3}, {"3", 8}});
  CHECK(g.at("tag_names").at("1").text == "left");
  const JsonValue t = info_json(box, tets);
  CHECK(t.num("dim") == 3);
  CHECK(t.num("elements") == 2);
  CHECK(counts_of(t).tags == std::map<std::string, long>{{"1", 6}});

  // Options may come before the positional argument; the text report names the file.
  const RunResult before = box.run({"info", "--json", "--quiet", grid});
  CHECK(before.status == 0);
  CHECK(before.out == box.run({"info", grid, "--json", "--quiet"}).out);
  const RunResult text = box.run({"info", grid});
  CHECK(text.status == 0);
  CHECK(contains(text.out, "grid.msh"));
  CHECK(contains(text.out, "valid"));
  CHECK(box.files() == std::vector<std::string>{"grid.msh", "tets.msh"});
}

TEST_CASE("info on a file that is not a valid mesh exits 1 with FILE:LINE and the report with valid false", "[apps][cli]") {
  Sandbox box;
  const std::string clockwise = box.write("one_clockwise.msh", square_msh("1", "1 4 3"));
  const std::string inverted = box.write("one_inverted.msh", two_tets_msh(1.0, true));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {clockwise, "one_clockwise.msh:14:"},
      {inverted, "one_inverted.msh:26:"},
  };
  for (const auto& [file, where] : cases) {
    for (const bool json : {true, false}) {
      const RunResult r = json ? box.run({"info", file, "--json"}) : box.run({"info", file});
      INFO(file << "\n" << r);
      CHECK(r.status == 1);
      CHECK(contains(r.err, where));
      CHECK(names_file_and_line(r.err, file));
      if (json) {  // the README's promise (issue 27): the report, valid false, its problem
        const JsonValue report = parse_json(r.out);
        CHECK_FALSE(report.at("valid").boolean);
        CHECK(report.num("elements") == 2);
        REQUIRE(report.at("problems").items.size() == 1);
        CHECK(contains(report.at("problems").items[0].text, where));
      }
    }
  }
}

TEST_CASE("convert round-trips between every format", "[apps][cli]") {
  struct Target {
    std::string name, ext;
    bool msh22;
  };
  const std::vector<Target> targets = {{"msh41", ".msh", false}, {"msh22", ".msh", true}, {"vtu", ".vtu", false}, {"medit", ".mesh", false}};
  Sandbox box;
  const std::vector<std::string> sources = {data_file("gmsh22_sparse_crlf.msh"), data_file("gmsh41_square_parametric.msh"),
                                            data_file("medit_square.mesh"), data_file("paraview_like.vtu"),
                                            box.write("grid.msh", grid_msh({})), box.write("tets.msh", two_tets_msh())};
  for (const std::string& source : sources) {
    const JsonValue original = info_json(box, source);
    const Counts expected = counts_of(original);
    const std::string what = expected.dim == 2 ? "angle" : "dihedral";
    for (const Target& first : targets) {
      const std::string a = "a_" + first.name + first.ext;
      std::vector<std::string> args = {"convert", source, a, "--quiet"};
      if (first.msh22) args.push_back("--msh22");
      const RunResult r = box.run(args);
      INFO(source << " -> " << a << "\n" << r);
      REQUIRE(r.status == 0);
      CHECK(r.out.empty());
      const JsonValue converted = info_json(box, a);
      CHECK(counts_of(converted) == expected);
      CHECK(converted.num("min_" + what + "_deg") == Approx(original.num("min_" + what + "_deg")).epsilon(1e-12));
      CHECK(converted.num("max_" + what + "_deg") == Approx(original.num("max_" + what + "_deg")).epsilon(1e-12));
      for (const Target& second : targets) {
        const std::string b = "b_" + second.name + second.ext;
        std::vector<std::string> args2 = {"convert", a, b, "--quiet"};
        if (second.msh22) args2.push_back("--msh22");
        const RunResult r2 = box.run(args2);
        INFO(a << " -> " << b << "\n" << r2);
        REQUIRE(r2.status == 0);
        const JsonValue twice = info_json(box, b);
        CHECK(counts_of(twice) == expected);
        // Tag names travel through Gmsh files (a .vtu or .mesh has no place for them).
        if (first.ext == ".msh" && second.ext == ".msh") {
          std::map<std::string, std::string> names_a, names_b;
          for (const auto& [tag, name] : converted.at("tag_names").members) names_a[tag] = name.text;
          for (const auto& [tag, name] : twice.at("tag_names").members) names_b[tag] = name.text;
          CHECK(names_a == names_b);
          const bool gmsh_source = fs::path(source).extension() == ".msh";
          CHECK(names_b.empty() == !gmsh_source);
        }
      }
    }
    // The same mesh gives the same bytes.
    for (const Target& t : targets) {
      std::vector<std::string> args = {"convert", source, "x" + t.ext, "--quiet"};
      if (t.msh22) args.push_back("--msh22");
      REQUIRE(box.run(args).status == 0);
      const std::string once = box.read("x" + t.ext);
      args[2] = "y" + t.ext;
      REQUIRE(box.run(args).status == 0);
      CHECK(box.read("y" + t.ext) == once);
    }
  }
  for (const std::string& f : box.files()) CHECK(f.find(".tmp") == std::string::npos);
}

TEST_CASE("convert writes Gmsh 4.1 by default and 2.2 with --msh22 and quality cell data into .vtu", "[apps][cli]") {
  Sandbox box;
  const std::string grid = box.write("grid.msh", grid_msh({}));
  REQUIRE(box.run({"convert", grid, "v41.msh", "--quiet"}).status == 0);
  REQUIRE(box.run({"convert", grid, "v22.msh", "--msh22", "--quiet"}).status == 0);
  REQUIRE(box.run({"convert", "--msh22", "--quiet", grid, "before.msh"}).status == 0);
  CHECK(box.read("v41.msh").rfind("$MeshFormat\n4.1 ", 0) == 0);
  CHECK(box.read("v22.msh").rfind("$MeshFormat\n2.2 ", 0) == 0);
  CHECK(box.read("before.msh") == box.read("v22.msh"));
  REQUIRE(box.run({"convert", grid, "q.vtu", "--quiet"}).status == 0);
  const std::string vtu = box.read("q.vtu");
  CHECK(contains(vtu, "<CellData"));
  CHECK(contains(vtu, "Name=\"min_angle_deg\""));
  CHECK(contains(vtu, "Name=\"tag\""));
}

TEST_CASE("bad input exits 1 naming the file and the line and leaves no output file", "[apps][cli]") {
  Sandbox box;
  const std::string good = square_msh();
  struct Bad {
    std::string name, content, where;  // where: the expected "FILE:LINE:" (or "FILE:" without a line)
  };
  const std::vector<Bad> cases = {
      {"truncated.msh", good.substr(0, good.find("2 2 0 1 3 4")), "truncated.msh:"},
      {"nan.msh", square_msh("nan"), "nan.msh:8:"},
      {"inf.msh", square_msh("inf"), "inf.msh:8:"},
      {"huge.msh", square_msh("1e41"), "huge.msh:8:"},
      {"clockwise.msh", square_msh("1", "1 4 3"), "clockwise.msh:14:"},
      {"missing_node.msh", square_msh("1", "1 3 99"), "missing_node.msh:14:"},
      {"looks_like_msh.vtu", good, "looks_like_msh.vtu:1:"},
      {"empty.mesh", "", "empty.mesh"},
  };
  for (const Bad& bad : cases) {
    const std::string in = box.write(bad.name, bad.content);
    for (const std::string out : {"out.vtu", "out.msh", "out.mesh"}) {
      const RunResult r = box.run({"convert", in, out});
      INFO(bad.name << " -> " << out << "\n" << r);
      CHECK(r.status == 1);
      CHECK(contains(r.err, bad.where));
      if (bad.name != "empty.mesh") CHECK(names_file_and_line(r.err, in));
      CHECK(r.out.empty());
      CHECK(box.files() == std::vector<std::string>{bad.name});
    }
    const RunResult info = box.run({"info", in, "--json"});
    INFO(bad.name << "\n" << info);
    CHECK(info.status == 1);
    // A file that does not parse prints nothing on stdout; one that parses but is not a valid mesh
    // (clockwise, overlapping) prints its report with valid false (issue 27, the README's promise).
    if (!info.out.empty()) CHECK_FALSE(parse_json(info.out).at("valid").boolean);
    CHECK(contains(info.err, bad.where));
    fs::remove(in);
  }

  // An unknown extension, read or written: "FILE: problem" (no line applies), nothing written.
  const std::string stl = box.write("square.stl", good);
  RunResult r = box.run({"convert", stl, "out.vtu"});
  INFO(r);
  CHECK(r.status == 1);
  CHECK(contains(r.err, "square.stl: "));
  CHECK(box.files() == std::vector<std::string>{"square.stl"});
  const std::string msh = box.write("square.msh", good);
  r = box.run({"convert", msh, "out.stl", "--quiet"});
  CHECK(r.status == 1);
  CHECK(contains(r.err, "out.stl"));
  CHECK(box.files() == std::vector<std::string>{"square.msh", "square.stl"});
  r = box.run({"info", box.path("nosuchfile.msh")});
  CHECK(r.status == 1);
  CHECK(contains(r.err, "nosuchfile.msh"));

  // A failed conversion leaves an existing output file as it was.
  box.write("keep.vtu", "old content");
  const std::string nan = box.write("nan.msh", square_msh("nan"));
  CHECK(box.run({"convert", nan, "keep.vtu"}).status == 1);
  CHECK(box.read("keep.vtu") == "old content");
  CHECK_FALSE(box.exists("keep.vtu.tmp"));
}

TEST_CASE("info and convert with --reorient reverse a consistently clockwise mesh", "[apps][cli]") {
  Sandbox box;
  GridOptions reversed;
  reversed.clockwise = true;
  const std::string in = box.write("reversed.msh", grid_msh(reversed));
  RunResult r = box.run({"info", in, "--json"});
  INFO(r);
  CHECK(r.status == 1);
  CHECK(names_file_and_line(r.err, in));
  CHECK(contains(r.err, "--reorient"));  // the message suggests the option
  CHECK(contains(r.err, "consistently reversed (--reorient reverses it)"));  // the library's reason, the command's flag
  r = box.run({"convert", in, "out.msh"});
  CHECK(r.status == 1);
  CHECK_FALSE(box.exists("out.msh"));

  r = box.run({"info", in, "--json", "--reorient", "--quiet"});
  REQUIRE(r.status == 0);
  const JsonValue fixed = parse_json(r.out);
  CHECK(fixed.at("valid").boolean);
  CHECK(fixed.num("elements") == 24);
  r = box.run({"convert", in, "out.msh", "--reorient", "--quiet"});
  REQUIRE(r.status == 0);
  const JsonValue converted = info_json(box, "out.msh");  // valid without --reorient now
  CHECK(counts_of(converted) == counts_of(fixed));
  CHECK(counts_of(converted) == counts_of(info_json(box, box.write("forward.msh", grid_msh({})))));

  // A mesh with only some triangles clockwise is refused even with --reorient.
  const std::string mixed = box.write("mixed.msh", square_msh("1", "1 4 3"));
  r = box.run({"convert", mixed, "mixed.vtu", "--reorient"});
  CHECK(r.status == 1);
  CHECK_FALSE(box.exists("mixed.vtu"));
}

TEST_CASE("deformation gives the singular values of scaled and rotated and mirrored copies", "[apps][cli]") {
  Sandbox box;
  const GridOptions grid;
  const std::string ref = box.write("ref.msh", grid_msh(grid));
  const double angle = 0.7;
  struct Moved {
    std::string name;
    Map2 map;
    double sigma_min, sigma_max;
    bool inverted;
  };
  const std::vector<Moved> cases = {
      {"scaled.msh", [](double x, double y) { return std::array<double, 2>{2 * x, 2 * y}; }, 2, 2, false},
      {"rotated.msh",
       [=](double x, double y) {
         return std::array<double, 2>{std::cos(angle) * x - std::sin(angle) * y + 3, std::sin(angle) * x + std::cos(angle) * y - 1};
       },
       1, 1, false},
      {"stretched.msh", [](double x, double y) { return std::array<double, 2>{3 * x, 0.5 * y}; }, 0.5, 3, false},
      {"mirrored.msh", [](double x, double y) { return std::array<double, 2>{-x, y}; }, 1, 1, true},
  };
  for (const Moved& m : cases) {
    const std::string moved = box.write(m.name, grid_msh(grid, m.map));
    const std::string out = m.name.substr(0, m.name.size() - 4) + ".vtu";
    const RunResult r = box.run({"deformation", ref, moved, "--json", "--out", out});
    INFO(m.name << "\n" << r);
    REQUIRE(r.status == 0);
    CHECK(only_warnings(r.err));
    const JsonValue j = parse_json(r.out);
    CHECK(j.num("elements") == 24);
    CHECK(j.num("sigma_min") == Approx(m.sigma_min).epsilon(1e-12));
    CHECK(j.num("sigma_max") == Approx(m.sigma_max).epsilon(1e-12));
    CHECK(j.num("inverted") == (m.inverted ? 24 : 0));
    const std::string vtu = box.read(out);
    const std::size_t cell_data = vtu.find("<CellData"), cell_data_end = vtu.find("</CellData>");
    REQUIRE(cell_data != std::string::npos);
    const std::size_t sigma = vtu.find("Name=\"sigma_min\"");
    CHECK(sigma > cell_data);
    CHECK(sigma < cell_data_end);
    CHECK(contains(vtu, "Name=\"sigma_max\""));
    CHECK(contains(vtu, "Name=\"det_A\""));
  }
  // Without --json: a text summary; without --out: no file.
  const RunResult text = box.run({"deformation", ref, box.path("scaled.msh")});
  CHECK(text.status == 0);
  CHECK(contains(text.out, "sigma_min"));
  CHECK(box.files() == std::vector<std::string>{"mirrored.msh", "mirrored.vtu", "ref.msh", "rotated.msh", "rotated.vtu", "scaled.msh",
                                                "scaled.vtu", "stretched.msh", "stretched.vtu"});

  // In 3D: a tetrahedral mesh scaled by 2.
  const std::string tets = box.write("tets.msh", two_tets_msh()), big = box.write("big.msh", two_tets_msh(2.0));
  const RunResult r3 = box.run({"deformation", tets, big, "--json", "--quiet"});
  INFO(r3);
  REQUIRE(r3.status == 0);
  const JsonValue j3 = parse_json(r3.out);
  CHECK(j3.num("dim") == 3);
  CHECK(j3.num("sigma_min") == Approx(2).epsilon(1e-12));
  CHECK(j3.num("sigma_max") == Approx(2).epsilon(1e-12));
}

TEST_CASE("deformation refuses meshes of other connectivity or dimension", "[apps][cli]") {
  Sandbox box;
  const std::string ref = box.write("ref.msh", grid_msh({}));
  GridOptions other_diagonal;
  other_diagonal.other_diagonal = true;
  GridOptions finer;
  finer.nx = 5;
  const std::vector<std::string> others = {box.write("other_diagonal.msh", grid_msh(other_diagonal)), box.write("finer.msh", grid_msh(finer)),
                                           box.write("tets.msh", two_tets_msh())};
  for (const std::string& other : others) {
    const RunResult r = box.run({"deformation", ref, other, "--json", "--out", "x.vtu"});
    INFO(other << "\n" << r);
    CHECK(r.status == 1);
    CHECK(contains(r.err, fs::path(other).filename().string()));
    CHECK(r.out.empty());
    CHECK_FALSE(box.exists("x.vtu"));
  }
  // The reference must be a valid mesh.
  GridOptions reversed;
  reversed.clockwise = true;
  const RunResult r = box.run({"deformation", box.write("reversed.msh", grid_msh(reversed)), ref, "--json"});
  CHECK(r.status == 1);
  CHECK(r.out.empty());
}

TEST_CASE("mesh meshes a built-in domain into a valid file", "[apps][cli]") {
  Sandbox box;
  RunResult r = box.run({"mesh", "square", "out.vtu", "--size", "0.1", "--report", "report.json"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue j = info_json(box, "out.vtu");
  CHECK(j.num("dim") == 2);
  CHECK(j.at("valid").boolean);
  CHECK(j.num("elements") > 100);
  CHECK(j.num("min_angle_deg") > 20);
  const Counts c = counts_of(j);
  CHECK(c.tags.count("1"));
  CHECK(c.tags.count("2"));
  CHECK(c.tags.count("3"));
  const JsonValue report = parse_json(box.read("report.json"));
  CHECK(report.at("ok").boolean);
  CHECK(report.at("final").num("elements") == j.num("elements"));

  r = box.run({"mesh", "--size=0.2", "square", "out.msh", "--msh22", "--quiet"});
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());
  CHECK(box.read("out.msh").rfind("$MeshFormat\n2.2 ", 0) == 0);
  CHECK(info_json(box, "out.msh").at("tag_names").find("1"));
  // Deterministic: the same command gives the same bytes.
  REQUIRE(box.run({"mesh", "square", "again.msh", "--size", "0.2", "--msh22", "--quiet"}).status == 0);
  CHECK(box.read("again.msh") == box.read("out.msh"));

  r = box.run({"mesh", "nosuchdomain", "x.vtu"});
  CHECK(r.status == 2);  // the library's RequestError, reported like a usage error
  CHECK(contains(r.err, "evomesh: unknown domain 'nosuchdomain' (built-in domains: "));
  CHECK_FALSE(box.exists("x.vtu"));
  r = box.run({"mesh", "square", "x.stl"});
  CHECK(r.status == 1);
  CHECK_FALSE(box.exists("x.stl"));
}

TEST_CASE("demo runs", "[apps][cli]") {
  {
    Sandbox box;
    const RunResult r = box.run({"demo"});
    INFO(r);
    CHECK(r.status == 0);
    CHECK(!r.out.empty());
  }
  Sandbox box;
  const RunResult r = box.run({"demo", "sample", "--json"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue j = parse_json(r.out);
  CHECK(j.at("valid").boolean);
  CHECK(j.num("dim") == 2);
  CHECK(box.files().empty());
}

TEST_CASE("refine and swap work on tetrahedral meshes, and --method voronoi is planar only", "[apps][cli][3d]") {
  Sandbox box;
  const std::string tets = box.write("tets.msh", two_tets_msh());
  RunResult r = box.run({"refine", tets, "fine.vtu", "--size", "0.25", "--report", "refine.json"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue j = info_json(box, "fine.vtu");
  CHECK(j.num("dim") == 3);
  CHECK(j.at("valid").boolean);
  CHECK(j.num("elements") > 100);
  const JsonValue report = parse_json(box.read("refine.json"));
  CHECK(report.at("ok").boolean);
  CHECK(report.at("initial").num("elements") == 2);
  CHECK(report.at("final").num("elements") == j.num("elements"));
  // The sliver counts before and after sliver removal are both in the report; removal never worsens.
  const JsonValue& before = report.at("before_sliver_removal");
  CHECK(report.at("final").num("min_dihedral_deg") >= before.num("min_dihedral_deg"));
  CHECK(report.at("final").num("tets_below_10_deg") <= before.num("tets_below_10_deg"));
  CHECK(report.at("final").num("max_dihedral_deg") < 180.0);
  CHECK(report.at("counts").num("insertions") > 0);
  // The surface keeps its tag.
  CHECK(counts_of(j).tags.count("1"));

  r = box.run({"swap", "fine.vtu", "swapped.vtu", "--report", "swap.json", "--quiet"});
  REQUIRE(r.status == 0);
  const JsonValue s = parse_json(box.read("swap.json"));
  CHECK(s.at("final").num("min_dihedral_deg") >= s.at("initial").num("min_dihedral_deg") - 1e-9);
  CHECK(s.at("final").num("vertices") == s.at("initial").num("vertices"));  // swaps insert nothing
  CHECK(info_json(box, "swapped.vtu").at("valid").boolean);

  r = box.run({"refine", tets, "v.vtu", "--method", "voronoi"});
  CHECK(r.status == 2);
  CHECK(r.err.find("planar only") != std::string::npos);
  CHECK_FALSE(box.exists("v.vtu"));
}

TEST_CASE("mesh meshes the built-in 3D domains, with before and after sliver removal in the report", "[apps][cli][3d]") {
  Sandbox box;
  for (const std::string domain : {"box", "sphere-in-box"}) {
    INFO(domain);
    const RunResult r = box.run({"mesh", domain, domain + ".vtu", "--size", "0.2", "--report", domain + ".json"});
    INFO(r);
    REQUIRE(r.status == 0);
    const JsonValue j = info_json(box, domain + ".vtu");
    CHECK(j.num("dim") == 3);
    CHECK(j.at("valid").boolean);
    const Counts c = counts_of(j);
    CHECK(c.tags.count("1"));
    CHECK(c.tags.count("2"));
    CHECK(c.tags.count("3"));
    CHECK(c.tags.count("4") == (domain == "sphere-in-box" ? 1u : 0u));
    const JsonValue report = parse_json(box.read(domain + ".json"));
    const JsonValue& final_info = report.at("final");
    CHECK(final_info.num("min_dihedral_deg") >= 5.0);
    CHECK(final_info.num("max_dihedral_deg") <= 170.0);
    CHECK(final_info.num("tets_below_10_deg") <= report.at("before_sliver_removal").num("tets_below_10_deg"));
    CHECK(final_info.num("elements") == j.num("elements"));
  }
  const RunResult r = box.run({"mesh", "box", "v.vtu", "--method", "voronoi"});
  CHECK(r.status == 2);
  CHECK_FALSE(box.exists("v.vtu"));
}

/// The unit cube in n^3 Kuhn cells (six tetrahedra each, positive), boundary triangles tagged 1 at x = 0,
/// 2 at x = 1, 3 elsewhere, with the vertex field "err" = exp(-40 |x - c|^2), c the cube's centre, as
/// Gmsh 2.2 $NodeData.
std::string kuhn_box_msh(int n) {
  auto id = [n](int i, int j, int k) { return i * (n + 1) * (n + 1) + j * (n + 1) + k + 1; };
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) p.push_back({double(i) / n, double(j) / n, double(k) / n});
  std::vector<std::array<int, 4>> tets;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& perm : perms) {
          std::array<int, 3> c{i, j, k};
          std::array<int, 4> t{id(c[0], c[1], c[2]), 0, 0, 0};
          for (int s = 0; s < 3; ++s) {
            ++c[static_cast<std::size_t>(perm[s])];
            t[static_cast<std::size_t>(s + 1)] = id(c[0], c[1], c[2]);
          }
          // The sign of the permutation decides the orientation.
          const bool odd = (perm[0] == 0 && perm[1] == 2) || (perm[0] == 1 && perm[1] == 0) || (perm[0] == 2 && perm[1] == 1);
          if (odd) std::swap(t[1], t[2]);
          tets.push_back(t);
        }
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;  // sorted -> (count, oriented)
  const int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (const auto& t : tets)
    for (const auto& f : fv) {
      std::array<int, 3> o{t[static_cast<std::size_t>(f[0])], t[static_cast<std::size_t>(f[1])], t[static_cast<std::size_t>(f[2])]};
      std::array<int, 3> key = o;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      ++e.first;
      e.second = o;
    }
  std::vector<std::string> elements;
  for (const auto& [key, e] : faces) {
    if (e.first != 1) continue;
    double xmin = 1, xmax = 0;
    for (int v : e.second) {
      xmin = std::min(xmin, p[static_cast<std::size_t>(v - 1)][0]);
      xmax = std::max(xmax, p[static_cast<std::size_t>(v - 1)][0]);
    }
    const int tag = xmax == 0 ? 1 : (xmin == 1 ? 2 : 3);
    elements.push_back("2 2 " + std::to_string(tag) + " " + std::to_string(tag) + " " + std::to_string(e.second[0]) + " " +
                       std::to_string(e.second[1]) + " " + std::to_string(e.second[2]));
  }
  for (const auto& t : tets)
    elements.push_back("4 2 10 10 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " + std::to_string(t[3]));
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" + std::to_string(p.size()) + "\n";
  for (std::size_t v = 0; v < p.size(); ++v) s += std::to_string(v + 1) + " " + number(p[v][0]) + " " + number(p[v][1]) + " " + number(p[v][2]) + "\n";
  s += "$EndNodes\n$Elements\n" + std::to_string(elements.size()) + "\n";
  for (std::size_t e = 0; e < elements.size(); ++e) s += std::to_string(e + 1) + " " + elements[e] + "\n";
  s += "$EndElements\n$NodeData\n1\n\"err\"\n1\n0.0\n3\n0\n1\n" + std::to_string(p.size()) + "\n";
  for (std::size_t v = 0; v < p.size(); ++v) {
    const double dx = p[v][0] - 0.5, dy = p[v][1] - 0.5, dz = p[v][2] - 0.5;
    s += std::to_string(v + 1) + " " + number(std::exp(-40.0 * (dx * dx + dy * dy + dz * dz))) + "\n";
  }
  return s + "$EndNodeData\n";
}

TEST_CASE("coarsen and adapt work on tetrahedral meshes", "[apps][cli][3d]") {
  Sandbox box;
  const std::string cube = box.write("cube.msh", kuhn_box_msh(3));
  RunResult r = box.run({"refine", cube, "fine.vtu", "--size", "0.12", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  r = box.run({"coarsen", "fine.vtu", "coarse.vtu", "--size", "0.3", "--report", "coarsen.json", "--quiet"});
  REQUIRE(r.status == 0);
  const JsonValue c = parse_json(box.read("coarsen.json"));
  CHECK(c.at("final").num("elements") < c.at("initial").num("elements") / 4);
  CHECK(c.at("counts").num("collapses") > 0);
  CHECK(c.at("final").at("valid").boolean);
  CHECK(counts_of(c.at("final")).tags == counts_of(info_json(box, "coarse.vtu")).tags);

  // The error field peaks at the centre: adaptation refines there (eqs 1-2).
  r = box.run({"adapt", cube, "adapted.vtu", "--error", "err", "--size", "0.25", "--passes", "2", "--report", "adapt.json", "--quiet"});
  REQUIRE(r.status == 0);
  const JsonValue a = parse_json(box.read("adapt.json"));
  CHECK(a.at("final").at("valid").boolean);
  CHECK(a.at("counts").num("insertions") > 0);
  CHECK(a.at("final").num("min_dihedral_deg") >= 5.0);
  r = box.run({"adapt", cube, "x.vtu", "--error", "nosuch", "--quiet"});
  CHECK(r.status == 1);
  CHECK_FALSE(box.exists("x.vtu"));
}

// ---- move in 3D ----------------------------------------------------------------------------------

namespace {

using Point = std::array<double, 3>;

/// The unit cube of n^3 Kuhn cells (six tetrahedra each) without the cells [lo, hi)^3, as Gmsh 2.2:
/// boundary triangles tagged 1 x0 (x = 0), 2 x1 (x = 1), 3 walls (the other four sides), 4 body (the
/// hole), tetrahedra 10. `nodes` gets the coordinates by node (0-based), `node_tags` a bit per tag
/// of the triangles each node lies on (bit t for tag t).
std::string cube_with_hole_msh(int n, int lo, int hi, std::vector<Point>& nodes, std::vector<int>& node_tags) {
  const auto lattice = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  std::vector<Point> points;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) points.push_back({static_cast<double>(i) / n, static_cast<double>(j) / n, static_cast<double>(k) / n});
  const auto det = [&](const std::array<int, 4>& v) {
    const Point& a = points[static_cast<std::size_t>(v[0])];
    double e[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) e[r][c] = points[static_cast<std::size_t>(v[static_cast<std::size_t>(r + 1)])][static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)];
    return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  };
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<std::array<int, 4>> tets;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (lo <= i && i < hi && lo <= j && j < hi && lo <= k && k < hi) continue;
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          std::array<int, 4> v{};
          v[0] = lattice(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            v[static_cast<std::size_t>(s + 1)] = lattice(c[0], c[1], c[2]);
          }
          if (det(v) < 0) std::swap(v[2], v[3]);
          tets.push_back(v);
        }
      }
  const int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // outward
  std::map<std::array<int, 3>, int> face_count;
  for (const auto& t : tets)
    for (const auto& f : faces) {
      std::array<int, 3> key = {t[static_cast<std::size_t>(f[0])], t[static_cast<std::size_t>(f[1])], t[static_cast<std::size_t>(f[2])]};
      std::sort(key.begin(), key.end());
      ++face_count[key];
    }
  std::vector<int> used(points.size(), 0);
  for (const auto& t : tets)
    for (int v : t) used[static_cast<std::size_t>(v)] = 1;
  std::vector<int> id(points.size(), 0);
  nodes.clear();
  for (std::size_t p = 0; p < points.size(); ++p)
    if (used[p]) {
      id[p] = static_cast<int>(nodes.size()) + 1;
      nodes.push_back(points[p]);
    }
  node_tags.assign(nodes.size(), 0);
  std::vector<std::string> elements;
  for (const auto& t : tets)
    for (const auto& f : faces) {
      const std::array<int, 3> tri = {t[static_cast<std::size_t>(f[0])], t[static_cast<std::size_t>(f[1])], t[static_cast<std::size_t>(f[2])]};
      std::array<int, 3> key = tri;
      std::sort(key.begin(), key.end());
      if (face_count[key] != 1) continue;
      const auto all = [&](int axis, double value) {
        return std::all_of(tri.begin(), tri.end(), [&](int v) { return points[static_cast<std::size_t>(v)][static_cast<std::size_t>(axis)] == value; });
      };
      const int tag = all(0, 0.0) ? 1 : all(0, 1.0) ? 2 : (all(1, 0.0) || all(1, 1.0) || all(2, 0.0) || all(2, 1.0)) ? 3 : 4;
      for (int v : tri) node_tags[static_cast<std::size_t>(id[static_cast<std::size_t>(v)] - 1)] |= 1 << tag;
      elements.push_back("2 2 " + std::to_string(tag) + " 1 " + std::to_string(id[static_cast<std::size_t>(tri[0])]) + " " +
                         std::to_string(id[static_cast<std::size_t>(tri[1])]) + " " + std::to_string(id[static_cast<std::size_t>(tri[2])]));
    }
  for (const auto& t : tets) {
    std::string e = "4 2 10 1";
    for (int v : t) e += " " + std::to_string(id[static_cast<std::size_t>(v)]);
    elements.push_back(e);
  }
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n5\n2 1 \"x0\"\n2 2 \"x1\"\n2 3 \"walls\"\n2 4 \"body\"\n3 10 \"solid\"\n"
                  "$EndPhysicalNames\n$Nodes\n" + std::to_string(nodes.size()) + "\n";
  for (std::size_t v = 0; v < nodes.size(); ++v)
    s += std::to_string(v + 1) + " " + number(nodes[v][0]) + " " + number(nodes[v][1]) + " " + number(nodes[v][2]) + "\n";
  s += "$EndNodes\n$Elements\n" + std::to_string(elements.size()) + "\n";
  for (std::size_t e = 0; e < elements.size(); ++e) s += std::to_string(e + 1) + " " + elements[e] + "\n";
  return s + "$EndElements\n";
}

/// The node coordinates of a Gmsh 2.2 file, in file order.
std::vector<Point> msh22_nodes(const std::string& text) {
  std::istringstream in(text.substr(text.find("$Nodes\n") + 7));
  std::size_t count = 0;
  in >> count;
  std::vector<Point> nodes(count);
  for (Point& p : nodes) {
    long id = 0;
    in >> id >> p[0] >> p[1] >> p[2];
  }
  return nodes;
}

}  // namespace

TEST_CASE("move in 3D: translation, rotation, sliding walls, exit 3 past the wall, bad usage", "[apps][cli]") {
  Sandbox box;
  std::vector<Point> nodes;
  std::vector<int> node_tags;
  const std::string mesh = box.write("cube.msh", cube_with_hole_msh(6, 2, 4, nodes, node_tags));  // hole [1/3, 2/3]^3
  const auto on = [&](std::size_t v, int tag) { return (node_tags[v] & (1 << tag)) != 0; };

  SECTION("the body translated: its nodes exactly, the walls fixed, the mesh valid, the report") {
    const RunResult r = box.run({"move", mesh, "moved.msh", "--msh22", "--tag", "body", "--translate", "0.05,0.02,0", "--scheme", "laplace", "--move-only",
                                 "--report", "report.json", "--quiet"});
    INFO(r);
    REQUIRE(r.status == 0);
    CHECK(r.out.empty());
    const std::vector<Point> moved = msh22_nodes(box.read("moved.msh"));
    REQUIRE(moved.size() == nodes.size());
    std::size_t n_body = 0;
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      if (on(v, 4)) {
        CHECK(moved[v] == Point{nodes[v][0] + 0.05, nodes[v][1] + 0.02, nodes[v][2] + 0.0});
        ++n_body;
      } else if (node_tags[v] != 0) {
        CHECK(moved[v] == nodes[v]);
      }
    }
    CHECK(n_body == 26);
    const JsonValue info = info_json(box, "moved.msh");
    CHECK(info.at("valid").boolean);
    CHECK(info.num("dim") == 3);
    CHECK(info.num("elements") == 1248);
    const JsonValue report = parse_json(box.read("report.json"));
    CHECK(report.at("ok").boolean);
    const JsonValue& cycle = report.at("cycles").items.at(0);
    CHECK(cycle.num("reached") == 1.0);
    CHECK(cycle.num("sigma_min") >= 0.1);
    CHECK(cycle.at("counts").num("substeps") >= 1);
  }

  SECTION("the body turned about an axis over 3 cycles, with frames") {
    const RunResult r = box.run({"move", mesh, "turned.msh", "--msh22", "--tag", "4", "--rotate", "10", "--about", "0.5,0.5,0.5", "--axis", "1,1,1",
                                 "--cycles", "3", "--out", "frames", "--move-only"});
    INFO(r);
    REQUIRE(r.status == 0);
    CHECK(contains(r.out, "wrote 4 frames"));
    for (const char* file : {"frame_0000.vtu", "frame_0003.vtu", "move.pvd", "report.json"}) CHECK(box.exists(std::string("frames/") + file));
    const std::vector<Point> turned = msh22_nodes(box.read("turned.msh"));
    REQUIRE(turned.size() == nodes.size());
    const double a = 10.0 * M_PI / 180.0, c = std::cos(a), s = std::sin(a), k = 1.0 / std::sqrt(3.0);
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      if (!on(v, 4)) continue;
      // Rodrigues about (1, 1, 1) / sqrt 3 through the centre.
      const Point x = {nodes[v][0] - 0.5, nodes[v][1] - 0.5, nodes[v][2] - 0.5};
      const double along = k * (x[0] + x[1] + x[2]);
      const Point cross = {k * (x[2] - x[1]), k * (x[0] - x[2]), k * (x[1] - x[0])};
      for (std::size_t i = 0; i < 3; ++i)
        CHECK(turned[v][i] == Approx(0.5 + c * x[i] + s * cross[i] + (1 - c) * along * k).margin(1e-12));
    }
    CHECK(info_json(box, "turned.msh").at("valid").boolean);
  }

  SECTION("sliding walls keep the tangential part of the motion, exactly on their planes") {
    const RunResult r = box.run({"move", mesh, "slid.msh", "--msh22", "--tag", "body", "--translate", "0.05,0.02,0.01", "--sliding", "walls", "--quiet", "--move-only"});
    INFO(r);
    REQUIRE(r.status == 0);
    const std::vector<Point> slid = msh22_nodes(box.read("slid.msh"));
    std::size_t n_sliding = 0;
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      const Point& p = nodes[v];
      if (!on(v, 3) || on(v, 1) || on(v, 2)) continue;  // where the walls meet x0 and x1 (fixed) they stay
      const bool y_wall = p[1] == 0.0 || p[1] == 1.0, z_wall = p[2] == 0.0 || p[2] == 1.0;
      const Point expected = {p[0] + 0.05, y_wall ? p[1] : p[1] + 0.02, z_wall ? p[2] : p[2] + 0.01};
      CHECK(slid[v] == expected);
      ++n_sliding;
    }
    CHECK(n_sliding == 5 * 24);  // the lattice points of the four walls with 0 < x < 1: 5 rings of 24
  }

  SECTION("by default the cycle adapts between the moves: coarsen, swap, enrich, the input's sizes kept") {
    const RunResult r = box.run({"move", mesh, "adapted.msh", "--tag", "body", "--translate", "0.2,0,0", "--cycles", "2", "--report", "report.json", "--quiet"});
    INFO(r);
    REQUIRE(r.status == 0);
    const JsonValue info = info_json(box, "adapted.msh");
    CHECK(info.at("valid").boolean);
    // No explosion (the 3D library's old defaults gave 100 times the input in 5 cycles). The Kuhn
    // lattice's edges (h, h sqrt 2, h sqrt 3) read back within [0.7, 1.4] of its own rho (97%), so
    // moved 0.05 a cycle it is left as it is; moved 0.1 (0.6 of its spacing) it is adapted.
    const double before = 1248, after = info.num("elements");
    CHECK(after > 0.5 * before);
    CHECK(after < 1.5 * before);
    CHECK(info.num("min_dihedral_deg") >= 5.0);
    const JsonValue report = parse_json(box.read("report.json"));
    CHECK(report.at("ok").boolean);
    REQUIRE(report.at("cycles").items.size() >= 2);
    double collapses = 0, insertions = 0;
    for (const JsonValue& c : report.at("cycles").items) {
      collapses += c.at("counts").num("collapses");
      insertions += c.at("counts").num("insertions");
    }
    CHECK(collapses > 0);
    CHECK(insertions > 0);
  }

  SECTION("pushed through the outer wall: exit 3, no output mesh, no report; the message says how far it got") {
    const RunResult r = box.run({"move", mesh, "far.msh", "--tag", "body", "--translate", "0.5,0,0", "--report", "report.json", "--move-only"});
    INFO(r);
    CHECK(r.status == 3);
    CHECK(contains(r.err, "movement stage failed"));
    CHECK_FALSE(box.exists("far.msh"));
    CHECK_FALSE(box.exists("report.json"));  // a failed run leaves nothing (issue 27)
    const std::smatch reached_text = [&] {
      std::smatch m;
      std::regex_search(r.err, m, std::regex("having reached ([0-9.eE+-]+) of its motion"));
      return m;
    }();
    REQUIRE(reached_text.size() == 2);
    const double reached = std::stod(reached_text[1].str());
    CHECK(reached > 0.0);
    CHECK(reached < 2.0 / 3.0);  // the gap is 1/3 of the push
  }

  SECTION("bad usage exits 2 and writes nothing") {
    const std::vector<std::vector<std::string>> cases = {
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--axis", "0,0,1"},
        {"move", mesh, "x.msh", "--tag", "body", "--rotate", "5", "--about", "0,0,0", "--axis", "0,0,0"},
        {"move", mesh, "x.msh", "--tag", "body", "--rotate", "5", "--about", "0,0"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--size", "-0.1"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--size-from", "nowhere"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--hgrad", "0.5"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--hmin", "0.2", "--hmax", "0.1"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--tag-size", "body=0"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--tag-size", "nosuchtag=0.1"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--size", "0.1", "--size-from", "input"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--method", "voronoi"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--hausdorff", "-1"},
        {"move", mesh, "x.msh", "--tag", "nosuchtag", "--translate", "0.1,0,0"},
        {"move", mesh, "x.msh", "--tag", "7", "--translate", "0.1,0,0"},
        {"move", mesh, "x.msh", "--tag", "body", "--translate", "0.1,0,0", "--sliding", "body"},
    };
    for (const auto& args : cases) {
      const RunResult r = box.run(args);
      std::string line;
      for (const std::string& a : args) line += " " + a;
      INFO("evomesh" << line << "\n" << r);
      CHECK(r.status == 2);
      CHECK(!r.err.empty());
      CHECK(box.files() == std::vector<std::string>{"cube.msh"});
    }
  }
}

// ---- a user's mesh through chained runs ---------------------------------------------------------

TEST_CASE("a body pitched +-20 degrees by 20 chained move runs of 5 cycles: no drift", "[apps][cli][user]") {
  // tests/data/core2d/graded.msh (gmsh; graded.geo beside it): an ellipse of semi-axes 0.3 and 0.1
  // at (1.5, 1) in the channel [0,4] x [0,2], graded by its author. Each run reads the previous
  // run's output (which carries rho, so the grading is not re-derived from edges run after run).
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/graded.msh";
  const double exact_body = M_PI * 0.3 * 0.1;
  const auto body_error = [&](const JsonValue& info) { return std::fabs(8.0 - info.at("region_measures").num("10") - exact_body) / exact_body; };
  const JsonValue first_info = info_json(box, input);
  const double input_error = body_error(first_info), input_body_edges = first_info.at("tags").num("4");
  std::string previous = input;
  double first_run = 0;
  for (int run = 1; run <= 20; ++run) {
    const std::string out = "pitch_" + std::to_string(run) + ".msh";
    const RunResult r = box.run({"move", previous, out, "--tag", "body", "--rotate", run % 2 == 1 ? "20" : "-20", "--about", "1.5,1", "--cycles", "5", "--quiet"});
    INFO("run " << run << "\n" << r);
    REQUIRE(r.status == 0);
    const JsonValue info = info_json(box, out);
    REQUIRE(info.at("valid").boolean);
    if (run == 1) first_run = info.num("elements");
    CHECK(info.num("elements") >= 0.9 * first_run);
    CHECK(info.num("elements") <= 1.1 * first_run);
    // The body's edges: within 15% of the input's: a split for an encroaching insertion near the
    // tips may stand for some runs before it is coarsened back (with the grading transported with
    // the boundary, which keeps the tips' fine rho: 74 edges at run 20 for the input's 65, rho on
    // the body the same, mean 0.0204 at runs 1 and 20).
    CHECK(info.at("tags").num("4") <= 1.15 * input_body_edges);
    CHECK(info.at("tags").num("4") >= 0.9 * input_body_edges);
    CHECK(body_error(info) <= input_error + 2e-3);
    CHECK(info.num("min_angle_deg") >= 30.0);
    CHECK(info.at("regions").members.size() == 1);  // every triangle still "fluid" (10)
    previous = box.path(out);
  }
}

TEST_CASE("a 3D sphere-in-box read from a file: move adapts and keeps its count", "[apps][cli][user]") {
  // tests/data/core3d/sphere_hole.msh (gmsh; sphere_hole.geo beside it): the box [0,4] x [0,1]^2
  // with a spherical hole of radius 0.25, 0.06 on the sphere growing to 0.25, 5753 tetrahedra.
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core3d/sphere_hole.msh";
  const double n0 = info_json(box, input).num("elements");
  REQUIRE(n0 == 5753);
  for (const char* cycles : {"3", "5"}) {
    INFO(cycles << " cycles");
    const std::string out = std::string("moved_") + cycles + ".msh";
    // Half the sphere's diameter each cycle (0.25), towards x = 4.
    const std::string shift = std::string(cycles) == "3" ? "0.75,0,0" : "1.25,0,0";
    const RunResult r = box.run({"move", input, out, "--tag", "body", "--translate", shift, "--cycles", cycles, "--report", "r.json", "--quiet"});
    INFO(r);
    REQUIRE(r.status == 0);
    const JsonValue info = info_json(box, out);
    CHECK(info.at("valid").boolean);
    CHECK(info.num("min_dihedral_deg") >= 5.0);
    CHECK(info.num("max_dihedral_deg") <= 175.0);
    // 5420 after the first cycle; then the count grows (6399 after 3, 7329 after 5): the grading is
    // transported with the boundary (common/reference_grading.h) and the gap behind the sphere, 0.5
    // wide in the input, keeps its fine rho as it widens.
    CHECK(info.num("elements") >= 0.75 * n0);
    CHECK(info.num("elements") <= (std::string(cycles) == "3" ? 1.25 : 1.35) * n0);
    const JsonValue report = parse_json(box.read("r.json"));
    CHECK(report.at("ok").boolean);
    double collapses = 0, insertions = 0;
    for (const JsonValue& c : report.at("cycles").items) {
      collapses += c.at("counts").num("collapses");
      insertions += c.at("counts").num("insertions");
      CHECK(c.num("min_dihedral_deg") >= 5.0);
    }
    CHECK(collapses > 0);  // it adapted: coarsened and enriched between the moves
    CHECK(insertions > 0);
  }
  // --keep-surfaces: the body keeps its 506 triangles (and its volume), the rest adapts.
  const RunResult kept = box.run({"move", input, "kept.msh", "--tag", "body", "--translate", "0.75,0,0", "--cycles", "3", "--keep-surfaces", "--quiet"});
  INFO(kept);
  REQUIRE(kept.status == 0);
  const JsonValue kept_info = info_json(box, "kept.msh");
  CHECK(kept_info.at("valid").boolean);
  CHECK(kept_info.at("tags").num("4") == info_json(box, input).at("tags").num("4"));
  CHECK(kept_info.num("min_dihedral_deg") >= 5.0);
  CHECK(kept_info.num("elements") != n0);
}

TEST_CASE("a tetrahedral mesh of two volumes through refine, coarsen, swap and move: regions and interface kept", "[apps][cli][3d][user]") {
  // tests/data/core3d/two_volumes.msh (gmsh; two_volumes.geo beside it): a box and a spherical
  // inclusion, regions 10 "matrix" and 11 "inclusion", the sphere tagged 5 "interface" (154
  // triangles). The interface is held like the boundary (tests/core3d/interface_test.cpp).
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core3d/two_volumes.msh";
  const JsonValue info = info_json(box, input);
  CHECK(info.at("regions").num("10") == 6208);
  CHECK(info.at("regions").num("11") == 246);
  CHECK(info.at("region_names").at("11").text == "inclusion");
  CHECK(info.num("interface_facets") == 154);
  CHECK(info.at("interface_tags").num("5") == 154);
  REQUIRE(box.run({"convert", input, "copy.vtu", "--quiet"}).status == 0);
  CHECK(info_json(box, "copy.vtu").at("regions").num("11") == 246);
  const std::vector<std::vector<std::string>> runs = {
      {"refine", input, "out.msh", "--size", "0.1"},
      {"coarsen", input, "out.msh", "--size", "0.3"},
      {"swap", input, "out.msh"},
      {"move", input, "out.msh", "--tag", "interface", "--translate", "0.5,0,0", "--cycles", "5"},
  };
  for (const auto& args : runs) {
    std::vector<std::string> quiet = args;
    quiet.push_back("--quiet");
    const RunResult r = box.run(quiet);
    INFO(args[0] << "\n" << r);
    REQUIRE(r.status == 0);
    const JsonValue out = info_json(box, "out.msh");
    CHECK(out.at("valid").boolean);
    CHECK(out.at("regions").members.size() == 2);
    CHECK(out.at("regions").num("10") > 0);
    CHECK(out.at("regions").num("11") > 0);
    CHECK(out.num("interface_facets") >= 154);  // never coarsened under the default Hausdorff bound
    CHECK(out.at("interface_tags").num("5") == out.num("interface_facets"));
    CHECK(out.num("min_dihedral_deg") >= 5.0);
    CHECK(out.num("max_dihedral_deg") <= 170.0);
    const double inclusion = out.at("region_measures").num("11");
    CHECK(inclusion >= 0.0607);  // the input's 0.06076 (the exact sphere's 0.06545) or closer
    CHECK(inclusion <= 0.06545);
  }
}

TEST_CASE("refine's size options on a graded gmsh mesh: input grading by default, hmax, tag sizes, hgrad", "[apps][cli][user]") {
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/graded.msh";
  const double n0 = info_json(box, input).num("elements");  // 2611
  const auto refined = [&](const std::vector<std::string>& options) {
    std::vector<std::string> args = {"refine", input, "out.msh", "--report", "r.json", "--quiet"};
    args.insert(args.end(), options.begin(), options.end());
    const RunResult r = box.run(args);
    INFO(r);
    REQUIRE(r.status == 0);
    const JsonValue info = info_json(box, "out.msh");
    CHECK(info.at("valid").boolean);
    CHECK(info.num("min_angle_deg") >= 30.0);
    return info;
  };
  // The default keeps the author's grading: the mesh is already at it.
  const JsonValue same = refined({});
  CHECK(same.num("elements") >= 0.95 * n0);
  CHECK(same.num("elements") <= 1.05 * n0);
  CHECK(parse_json(box.read("r.json")).at("rho").text == "input");
  // hmax 0.1 refines the far field (0.2 there), nothing else.
  const JsonValue capped = refined({"--hmax", "0.1"});
  CHECK(capped.num("elements") > 1.2 * n0);
  // A finer body (0.01 on its 65 edges of 0.02) with a gradation bound: the body's edges double.
  const JsonValue body = refined({"--tag-size", "body=0.01", "--hgrad", "1.2"});
  CHECK(body.at("tags").num("4") >= 2 * 65 - 5);
  CHECK(body.num("elements") > capped.num("elements"));
  // The paper's rho from the boundary forgets the wake box and the grading inside: far fewer.
  const JsonValue paper = refined({"--size-from", "boundary"});
  CHECK(paper.num("elements") < 0.7 * n0);
  CHECK(parse_json(box.read("r.json")).at("rho").text == "boundary");
}

namespace {

// Runs a shell command line in the sandbox's work/ directory; its exit status (-1: not run).
int shell(const Sandbox& box, const std::string& line) {
  const std::string full = "cd '" + box.path("") + "' && " + line + " > shell.out 2>&1";
  const int status = std::system(full.c_str());
  return status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

bool have_gmsh() { return std::system("command -v gmsh > /dev/null 2>&1") == 0; }
bool have_meshio() { return std::system("/usr/bin/python3 -c 'import meshio' > /dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("a user's files after adaptation, in every encoding, read back in evomesh, gmsh and meshio", "[apps][cli][formats]") {
  // The inclusion moved 2 cycles (2D, two regions, an interface) and the two-volume sphere-in-box
  // refined (3D): each output in ASCII and binary .msh 4.1 and 2.2 and .vtu, checked in evomesh
  // (counts, regions, tags and names), in meshio (cell counts) and in gmsh (a re-save that evomesh
  // reads again with the same counts).
  Sandbox box;
  const std::string data = std::string(EVOMESH_TEST_DATA);
  struct Case {
    std::vector<std::string> run;
    std::size_t dim;
  };
  const std::vector<Case> cases = {
      {{"move", data + "/core2d/inclusion.msh", "OUT", "--tag", "interface", "--translate", "0.1,0", "--cycles", "2"}, 2},
      {{"refine", data + "/core3d/two_volumes.msh", "OUT", "--size", "0.12"}, 3},
  };
  const std::vector<std::vector<std::string>> encodings = {{"--ascii"}, {"--binary"}, {"--msh22"}, {"--msh22", "--binary"}};
  const bool gmsh = have_gmsh(), meshio = have_meshio();
  if (!gmsh) WARN("gmsh not found: the gmsh re-saves are not checked");
  if (!meshio) WARN("meshio not importable by /usr/bin/python3: the meshio reads are not checked");
  for (const Case& c : cases) {
    JsonValue reference;
    bool first = true;
    for (const std::string ext : {".msh", ".vtu"})
      for (const auto& encoding : encodings) {
        if (ext == std::string(".vtu") && encoding.size() == 2) continue;  // --msh22 means nothing for .vtu
        if (ext == std::string(".vtu") && encoding[0] == "--msh22") continue;
        const std::string out = "out" + ext;
        std::vector<std::string> args = c.run;
        for (std::string& a : args)
          if (a == "OUT") a = out;
        args.insert(args.end(), encoding.begin(), encoding.end());
        args.push_back("--quiet");
        INFO(args[0] << " " << ext << " " << encoding[0] << (encoding.size() > 1 ? " " + encoding[1] : ""));
        const RunResult r = box.run(args);
        INFO(r);
        REQUIRE(r.status == 0);
        const JsonValue info = info_json(box, out);
        CHECK(info.at("valid").boolean);
        CHECK(info.num("dim") == static_cast<double>(c.dim));
        CHECK(info.at("regions").members.size() == 2);
        CHECK(info.num("interface_facets") > 0);
        CHECK(info.at("tag_names").members.size() == 4);
        if (first) {
          reference = info;
          first = false;
        } else if (c.run[0] == "refine") {  // refine is deterministic: every encoding the same mesh
          CHECK(info.num("elements") == reference.num("elements"));
          CHECK(info.num("vertices") == reference.num("vertices"));
        }
        if (meshio) {
          const std::string script =
              "import meshio, sys\n"
              "m = meshio.read(sys.argv[1])\n"
              "n = {}\n"
              "for b in m.cells: n[b.type] = n.get(b.type, 0) + len(b.data)\n"
              "print(n.get('triangle', 0), n.get('tetra', 0), len(m.points))\n";
          box.write("count.py", script);
          REQUIRE(shell(box, "/usr/bin/python3 count.py " + out) == 0);
          std::istringstream counts(box.read("shell.out"));
          double triangles = 0, tetrahedra = 0, points = 0;
          counts >> triangles >> tetrahedra >> points;
          INFO("meshio: " << box.read("shell.out"));
          CHECK(points == info.num("vertices"));
          CHECK((c.dim == 3 ? tetrahedra : triangles) == info.num("elements"));
        }
        if (gmsh && ext == std::string(".msh")) {
          REQUIRE(shell(box, "gmsh " + out + " -0 -o resaved.msh -format msh41 -save_all") == 0);
          const JsonValue again = info_json(box, "resaved.msh");
          CHECK(again.num("elements") == info.num("elements"));
          CHECK(again.num("vertices") == info.num("vertices"));
          CHECK(again.at("regions").members.size() == 2);
        }
      }
  }
}

TEST_CASE("the size guard: refine refuses sizes that would not fit before inserting anything", "[apps][cli]") {
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/inclusion.msh";
  const RunResult r = box.run({"refine", input, "out.msh", "--size", "0.0001", "--report", "r.json"});
  INFO(r);
  CHECK(r.status == 2);
  CHECK(contains(r.err, "the sizes ask for about 5e+08 triangles, more than the limit of"));
  CHECK(contains(r.err, "--max-elements"));
  CHECK_FALSE(box.exists("out.msh"));
  CHECK_FALSE(box.exists("r.json"));
  const RunResult small = box.run({"refine", input, "out.msh", "--size", "0.05", "--max-elements", "100"});
  CHECK(small.status == 2);
  CHECK(contains(small.err, "more than the limit of 100"));
  CHECK(box.run({"refine", input, "out.msh", "--max-elements", "lots"}).status == 2);
  const RunResult fits = box.run({"refine", input, "out.msh", "--size", "0.05", "--max-elements", "100000", "--quiet"});
  CHECK(fits.status == 0);
  CHECK(box.exists("out.msh"));
  const RunResult moved = box.run({"move", input, "m.msh", "--tag", "interface", "--translate", "0.1,0", "--size", "0.0001"});
  CHECK(moved.status == 2);
  CHECK_FALSE(box.exists("m.msh"));
  // mesh: the built-in domain's area or volume at H (this one would be killed at 24 GB).
  const RunResult meshed = box.run({"mesh", "disk-in-duct", "d.msh", "--size", "0.0001"});
  CHECK(meshed.status == 2);
  CHECK(contains(meshed.err, "ask for about 3.95e+09 triangles"));
  CHECK(box.run({"mesh", "sphere-in-box", "s.msh", "--size", "0.001"}).status == 2);
  CHECK_FALSE(box.exists("d.msh"));
  CHECK_FALSE(box.exists("s.msh"));
}

TEST_CASE("a report on stdout (--report -), the rest on stderr, help COMMAND, messages list what exists", "[apps][cli]") {
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/inclusion.msh";
  const RunResult r = box.run({"refine", input, "out.msh", "--size", "0.1", "--report", "-"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue report = parse_json(r.out);
  CHECK(report.at("ok").boolean);
  CHECK(report.num("estimated_elements") > 0);
  CHECK(contains(r.err, "out.msh: "));  // the summary line
  CHECK_FALSE(box.exists("-"));
  const RunResult help = box.run({"help", "refine"});
  CHECK(help.status == 0);
  CHECK(help.out == box.run({"refine", "--help"}).out);
  CHECK(box.run({"help", "nosuch"}).status == 2);
  const RunResult field = box.run({"refine", input, "out.msh", "--size-field", "sol"});
  CHECK(field.status == 1);
  CHECK(contains(field.err, "inclusion.msh: no scalar field 'sol' (the mesh has no vertex fields)"));
  // --size-field rho: a file's rho array is the mesh's own rho (an output of evomesh read back).
  REQUIRE(box.run({"refine", input, "r.vtu", "--size", "0.1", "--quiet"}).status == 0);
  const RunResult by_rho = box.run({"refine", "r.vtu", "again.vtu", "--size-field", "rho", "--report", "rho.json", "--quiet"});
  INFO(by_rho);
  CHECK(by_rho.status == 0);
  CHECK(parse_json(box.read("rho.json")).at("rho").text == "carried");
  CHECK(box.run({"refine", input, "out.msh", "--size-field", "rho"}).status == 1);  // (inclusion.msh has no rho)
  const RunResult tag = box.run({"move", input, "out.msh", "--tag", "nosuch", "--translate", "0.1,0"});
  CHECK(tag.status == 2);
  CHECK(contains(tag.err, "(its tags: 1 outer, 5 interface)"));
  CHECK(box.run({"convert", input, "x.vtu", "--binary", "--ascii"}).status == 2);
  // --field NAME=RULE: an unknown field names the file and lists the fields; an unknown rule is usage.
  const RunResult no_field = box.run({"move", input, "out.msh", "--tag", "interface", "--translate", "0.1,0", "--field", "u=move-with-vertex"});
  CHECK(no_field.status == 1);
  CHECK(contains(no_field.err, "inclusion.msh: --field: no vertex or element field 'u' (the mesh has no vertex fields)"));
  REQUIRE(box.run({"move", input, "v.vtu", "--tag", "interface", "--translate", "0.1,0", "--mesh-velocity", "w", "--quiet"}).status == 0);
  const RunResult rule = box.run({"refine", "v.vtu", "out.msh", "--field", "w=conserve"});
  CHECK(rule.status == 2);
  CHECK(contains(rule.err, "unknown rule 'conserve'"));
  CHECK(box.run({"refine", "v.vtu", "out.msh", "--field", "w=move-with-vertex", "--quiet"}).status == 0);
}

TEST_CASE("Medit files with MMG's .sol: rho written beside OUT.mesh, read back beside IN.mesh, --size-file", "[apps][cli][formats]") {
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/inclusion.msh";
  REQUIRE(box.run({"refine", input, "a.mesh", "--size", "0.05", "--quiet"}).status == 0);
  REQUIRE(box.exists("a.sol"));  // rho, one size per vertex
  const JsonValue a = info_json(box, "a.mesh");
  CHECK(a.at("tag_names").at("11").text == "inclusion");  // names travel in the comment block
  CHECK(a.num("interface_facets") == 27);
  // Refining a.mesh again keeps its rho (from a.sol): the same mesh, give or take a few triangles.
  const RunResult again = box.run({"refine", "a.mesh", "b.msh", "--report", "r.json"});
  INFO(again);
  REQUIRE(again.status == 0);
  CHECK(contains(again.err, "the sizes of a.sol are the mesh's rho"));
  CHECK(std::fabs(info_json(box, "b.msh").num("elements") - a.num("elements")) < 0.02 * a.num("elements"));
  CHECK(parse_json(box.read("r.json")).at("rho").text == "carried");
  // An explicit size file: uniform 0.03 from a hand-written .sol.
  const double n = a.num("vertices");
  std::string sol = "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n" + std::to_string(static_cast<long>(n)) + "\n1 1\n";
  for (long i = 0; i < static_cast<long>(n); ++i) sol += "0.03\n";
  box.write("u.sol", sol + "End\n");
  REQUIRE(box.run({"refine", "a.mesh", "c.msh", "--size-file", "u.sol", "--quiet"}).status == 0);
  CHECK(info_json(box, "c.msh").num("elements") > 2 * a.num("elements"));
  box.write("short.sol", "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 1\n0.1\n0.1\n0.1\nEnd\n");
  const RunResult bad = box.run({"refine", "a.mesh", "d.msh", "--size-file", "short.sol"});
  CHECK(bad.status == 1);
  CHECK(contains(bad.err, "short.sol: 3 sizes for the"));
  CHECK_FALSE(box.exists("d.msh"));
  CHECK(box.run({"refine", "a.mesh", "d.msh", "--size-file", "u.sol", "--size", "0.1"}).status == 2);
  CHECK(box.run({"convert", "a.mesh", "d.mesh", "--binary"}).status == 2);  // no binary Medit here
}

TEST_CASE("broken binary files through the command: exit 1 naming the file, nothing written", "[apps][cli][formats]") {
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/inclusion.msh";
  for (const std::string name : {"b.msh", "b.vtu"}) {
    REQUIRE(box.run({"convert", input, name, "--binary", "--quiet"}).status == 0);
    const std::string whole = box.read(name);
    // Cut at a third and at two thirds, and flip a byte in the middle of the data.
    std::vector<std::string> broken = {whole.substr(0, whole.size() / 3), whole.substr(0, 2 * whole.size() / 3)};
    std::string flipped = whole;
    flipped[whole.size() / 2] = static_cast<char>(flipped[whole.size() / 2] ^ 0x5a);
    broken.push_back(flipped);
    for (std::size_t k = 0; k < broken.size(); ++k) {
      const std::string bad = "bad" + std::to_string(k) + name;
      box.write(bad, broken[k]);
      const RunResult r = box.run({"refine", bad, "out.vtu"});
      INFO(bad << "\n" << r);
      if (k == 2 && r.status == 0) continue;  // a flipped coordinate bit may still be a valid mesh
      CHECK(r.status == 1);
      CHECK(contains(r.err, bad + ":"));
      CHECK_FALSE(box.exists("out.vtu"));
    }
  }
}

TEST_CASE("element fields: convert keeps them in order, the commands that change the elements carry them by their rules", "[apps][cli][formats]") {
  if (!have_meshio()) {
    WARN("meshio not importable by /usr/bin/python3: skipped");
    return;
  }
  Sandbox box;
  const std::string input = std::string(EVOMESH_TEST_DATA) + "/core2d/inclusion.msh";
  box.write("make.py",
            "import meshio, numpy as np\n"
            "m = meshio.read('" + input + "')\n"
            "cells = [(c.type, c.data) for c in m.cells]\n"
            "data = {'gmsh:physical': m.cell_data['gmsh:physical'], 'density': [np.arange(len(c.data), dtype=float) for c in m.cells]}\n"
            "meshio.write('cf.vtu', meshio.Mesh(m.points, cells, cell_data=data))\n");
  REQUIRE(shell(box, "/usr/bin/python3 make.py") == 0);
  REQUIRE(box.run({"convert", "cf.vtu", "kept.msh", "--quiet"}).status == 0);
  box.write("check.py",
            "import meshio, numpy as np\n"
            "m = meshio.read('kept.msh')\n"
            "d = [x for c, x in zip(m.cells, m.cell_data['density']) if c.type == 'triangle'][0]\n"
            "print(int((d == np.arange(len(d))).all()), len(d))\n");
  REQUIRE(shell(box, "/usr/bin/python3 check.py") == 0);
  INFO(box.read("shell.out"));
  std::istringstream words(box.read("shell.out"));
  std::vector<std::string> tokens;
  for (std::string w; words >> w;) tokens.push_back(w);
  REQUIRE(tokens.size() >= 2);
  CHECK(tokens[tokens.size() - 2] == "1");  // every element's value where it was
  CHECK(tokens.back() == "1305");
  // The commands that change the elements carry them: conserve by default (the total of density
  // times area is kept), inject on request (every value is one of the old ones).
  box.write("total.py",
            "import meshio, numpy as np, sys\n"
            "def total(path):\n"
            "    m = meshio.read(path)\n"
            "    t, n, values = 0.0, 0, set()\n"
            "    for c, d in zip(m.cells, m.cell_data['density']):\n"
            "        if c.type != 'triangle': continue\n"
            "        p = m.points[c.data]\n"
            "        a = 0.5 * ((p[:,1,0]-p[:,0,0])*(p[:,2,1]-p[:,0,1]) - (p[:,1,1]-p[:,0,1])*(p[:,2,0]-p[:,0,0]))\n"
            "        t += (d * a).sum(); n += len(d); values |= set(np.unique(d))\n"
            "    return t, n, values <= set(range(1305))\n"
            "t0, n0, _ = total('cf.vtu'); t1, n1, _ = total('out.vtu'); t2, n2, injected = total('inj.msh')\n"
            "print('%.17g %.17g %d %d %d' % (t0, t1, n0, n1, int(injected)))\n");
  for (const std::vector<std::string>& how : std::vector<std::vector<std::string>>{{"refine", "--size", "0.05"}, {"coarsen", "--size", "0.2"}, {"swap"}}) {
    INFO(how[0]);
    std::vector<std::string> conserve = {how[0], "cf.vtu", "out.vtu", "--quiet"}, inject = {how[0], "cf.vtu", "inj.msh", "--quiet", "--field", "density=inject"};
    conserve.insert(conserve.end(), how.begin() + 1, how.end());
    inject.insert(inject.end(), how.begin() + 1, how.end());
    REQUIRE(box.run(conserve).status == 0);
    REQUIRE(box.run(inject).status == 0);
    REQUIRE(shell(box, "/usr/bin/python3 total.py") == 0);
    std::istringstream out(box.read("shell.out"));
    double t0 = 0, t1 = 0;
    int n0 = 0, n1 = 0, injected = 0;
    out >> t0 >> t1 >> n0 >> n1 >> injected;
    INFO(box.read("shell.out"));
    CHECK(t1 == Approx(t0).epsilon(1e-12));
    CHECK(n0 == 1404);  // 1305 + 99 in two regions
    if (how[0] != "swap") CHECK(n1 != n0);
    CHECK(injected == 1);
  }
  // move: the inclusion (tag 5) moved in 3 cycles; the content moves with the elements.
  REQUIRE(box.run({"move", "cf.vtu", "out.vtu", "--tag", "5", "--translate", "0.15,0.05", "--cycles", "3", "--quiet"}).status == 0);
  REQUIRE(box.run({"move", "cf.vtu", "inj.msh", "--tag", "5", "--translate", "0.15,0.05", "--cycles", "3", "--field", "density=inject", "--quiet"}).status == 0);
  REQUIRE(shell(box, "/usr/bin/python3 total.py") == 0);
  {
    INFO(box.read("shell.out"));
    std::istringstream out(box.read("shell.out"));
    double t0 = 0, t1 = 0;
    int n0 = 0, n1 = 0, injected = 0;
    out >> t0 >> t1 >> n0 >> n1 >> injected;
    CHECK(t1 == Approx(t0).epsilon(1e-12));
    CHECK(injected == 1);
  }
  // The report names each field's rule and its total before and after, as info does.
  REQUIRE(box.run({"refine", "cf.vtu", "out.vtu", "--size", "0.05", "--field", "density=conserve-linear", "--report", "r.json", "--quiet"}).status == 0);
  box.write("report.py",
            "import json\n"
            "r = json.load(open('r.json'))\n"
            "a = [f for f in r['initial']['fields'] if f['name'] == 'density'][0]\n"
            "b = [f for f in r['final']['fields'] if f['name'] == 'density'][0]\n"
            "print(a['on'], a['rule'], '%.17g %.17g' % (a['integral'][0], b['integral'][0]))\n");
  REQUIRE(shell(box, "/usr/bin/python3 report.py") == 0);
  {
    std::istringstream out(box.read("shell.out"));
    std::string on, rule;
    double before = 0, after = 0;
    out >> on >> rule >> before >> after;
    CHECK(on == "element");
    CHECK(rule == "conserve-linear");
    CHECK(after == Approx(before).epsilon(1e-12));
    CHECK(before > 100);
  }
  const RunResult info = box.run({"info", "cf.vtu"});
  CHECK(contains(info.out, "density            element conserve"));
  const RunResult bad_rule = box.run({"refine", "cf.vtu", "out2.vtu", "--field", "density=interpolate"});
  CHECK(bad_rule.status == 2);
  CHECK(contains(bad_rule.err, "unknown rule 'interpolate' for an element field (conserve, conserve-linear, inject, recompute)"));
  CHECK_FALSE(box.exists("out2.vtu"));
  const RunResult no_field = box.run({"refine", "cf.vtu", "out2.vtu", "--field", "mass=conserve"});
  CHECK(no_field.status == 1);
  CHECK(contains(no_field.err, "no vertex or element field 'mass'"));
  CHECK(contains(no_field.err, "(element fields: density (1))"));
}

// `evomesh mesh FILE` (issue 28): a user's boundary. tests/data/apps/mesh/plate.msh (gmsh -1 of
// plate.geo beside it): a plate with a V notch, a circular hole and a circular inclusion, four
// physical curves, graded (fine at the hole and the notch).
TEST_CASE("mesh FILE meshes a user's boundary from gmsh, Medit and Triangle files", "[apps][cli][user]") {
  Sandbox box;
  const std::string plate = std::string(EVOMESH_TEST_DATA) + "/apps/mesh/plate.msh";
  RunResult r = box.run({"mesh", plate, "plate.vtu", "--report", "r.json"});
  INFO(r);
  REQUIRE(r.status == 0);
  JsonValue j = info_json(box, "plate.vtu");
  CHECK(j.at("valid").boolean);
  CHECK(j.num("min_angle_deg") >= 30.0 - 1e-9);
  Counts c = counts_of(j);
  CHECK(c.tags.size() == 4);  // by the nesting rule the inclusion is a second hole, tag 4 its boundary
  CHECK(c.tags.count("1"));
  CHECK(c.tags.count("4"));
  CHECK(j.at("tag_names").at("2").text == "notch");
  const JsonValue report = parse_json(box.read("r.json"));
  CHECK(report.at("input").num("segments") > 100);
  CHECK(report.at("triangulation").num("regions") == 1);
  CHECK(report.at("rho").text == "boundary");

  // The inclusion kept as region 7 by a seed: its circle becomes an interface; at H = 0.05 on the
  // polygon, or on the Hermite curve through its vertices with --curved (closer to the circle's area).
  r = box.run({"mesh", plate, "flat.msh", "--region", "1.5,0.5:7", "--size", "0.05", "--quiet"});
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());
  j = info_json(box, "flat.msh");
  CHECK(j.at("valid").boolean);
  CHECK(j.num("interface_facets") > 0);
  CHECK(j.at("interface_tags").find("4"));
  const double flat = j.at("region_measures").num("7");
  REQUIRE(box.run({"mesh", plate, "curved.msh", "--region", "1.5,0.5:7", "--size", "0.05", "--curved", "--quiet"}).status == 0);
  const double curved = info_json(box, "curved.msh").at("region_measures").num("7");
  const double disk = M_PI * 0.25 * 0.25;
  CHECK(std::fabs(curved - disk) < 0.5 * std::fabs(flat - disk));
  CHECK(flat < disk);

  // MMG's kind of input (Medit with Edges only, like MMG's carretest.mesh) and Triangle's .poly with a
  // hole seed: the square with a square hole.
  box.write("carre.mesh",
            "MeshVersionFormatted 2\nDimension 2\nVertices\n8\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n0.4 0.4 2\n0.6 0.4 2\n0.6 0.6 2\n0.4 0.6 2\n"
            "Edges\n8\n1 2 1\n2 3 1\n3 4 1\n4 1 1\n5 6 2\n6 7 2\n7 8 2\n8 5 2\nEnd\n");
  box.write("sq.poly",
            "# the square with a square hole\n8 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n5 0.4 0.4 2\n6 0.6 0.4 2\n7 0.6 0.6 2\n8 0.4 0.6 2\n"
            "8 1\n1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n5 5 6 2\n6 6 7 2\n7 7 8 2\n8 8 5 2\n1\n1 0.5 0.5\n");
  for (const char* in : {"carre.mesh", "sq.poly"}) {
    r = box.run({"mesh", in, "sq.vtu", "--size", "0.05", "--quiet"});
    INFO(in << "\n" << r);
    REQUIRE(r.status == 0);
    j = info_json(box, "sq.vtu");
    CHECK(j.at("valid").boolean);
    CHECK(j.at("region_measures").num("0") == Approx(0.96).epsilon(1e-12));
    CHECK(j.num("min_angle_deg") >= 30.0 - 1e-9);
    c = counts_of(j);
    CHECK(c.tags.size() == 2);
  }
}

TEST_CASE("mesh FILE refuses bad boundaries with exit 1 naming them, bad seeds with exit 2, and writes nothing", "[apps][cli][user]") {
  Sandbox box;
  const auto poly = [](const std::string& points, const std::string& segments) {
    return "# test\n" + points + segments + "0\n";
  };
  const std::string square = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n";
  box.write("open.poly", poly(square, "3 0\n1 1 2\n2 2 3\n3 3 4\n"));
  box.write("cross.poly", poly("4 2 0 0\n1 0 0\n2 1 0\n3 0 1\n4 1 1\n", "4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n"));
  box.write("square.poly", poly(square, "4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n"));
  const std::map<std::string, std::string> expected = {{"open.poly", "the boundary is not closed: node 1"},
                                                       {"cross.poly", "the boundary meets itself: segment 2"}};
  for (const auto& [file, words] : expected) {
    const RunResult r = box.run({"mesh", file, "out.vtu", "--report", "r.json"});
    INFO(r);
    CHECK(r.status == 1);
    CHECK(contains(r.err, file));
    CHECK(contains(r.err, words));
    CHECK_FALSE(box.exists("out.vtu"));
    CHECK_FALSE(box.exists("r.json"));
  }
  RunResult r = box.run({"mesh", "square.poly", "out.vtu", "--hole", "2,2"});
  CHECK(r.status == 2);  // an impossible option, not a bad file (a seed of the file's own exits 1)
  CHECK(contains(r.err, "square.poly: the hole seed --hole 2,2 lies outside every boundary"));
  CHECK_FALSE(box.exists("out.vtu"));
  r = box.run({"mesh", "square.poly", "out.vtu", "--region", "0.5,0.5"});
  CHECK(r.status == 2);
  CHECK(contains(r.err, "X,Y:TAG"));
  r = box.run({"mesh", "square.poly", "out.vtu", "--hole", "0.5,0.5,0.5"});
  CHECK(r.status == 2);
  r = box.run({"mesh", "square", "out.vtu", "--hole", "0.5,0.5"});
  CHECK(r.status == 2);
  CHECK(contains(r.err, "not a built-in domain"));
  box.write("edges.mesh", "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 1\n1 0 1\n0 1 1\nEdges\n3\n1 2 1\n2 3 1\n3 1 1\nEnd\n");
  const std::string before = box.read("edges.mesh");
  r = box.run({"mesh", "edges.mesh", "edges.mesh"});
  CHECK(r.status == 2);  // the output is the input
  CHECK(box.read("edges.mesh") == before);
  CHECK_FALSE(box.exists("out.vtu"));
  r = box.run({"mesh", "square.poly", "out.vtu", "--size", "0.1", "--hole", "0.5,0.5"});
  CHECK(r.status == 1);
  CHECK(contains(r.err, "encloses no region"));
}

// tests/data/apps/mesh/sphere_hole.msh and .stl (gmsh -2 of sphere_hole.geo beside them): the box
// [0,2]^3 less a ball of radius 0.5, its surface as 1130 triangles (box 1, sphere 2); and TetGen's
// cube of quadrilateral facets with a region (tests/data/io/boundary/cube_quads.poly).
TEST_CASE("mesh FILE tetrahedralizes a user's closed surface from gmsh, STL and TetGen files", "[apps][cli][user][3d]") {
  Sandbox box;
  const std::string data = std::string(EVOMESH_TEST_DATA);
  for (const std::string in : {"/apps/mesh/sphere_hole.msh", "/apps/mesh/sphere_hole.stl"}) {
    const RunResult r = box.run({"mesh", data + in, "out.vtu", "--size", "0.2", "--report", "r.json"});
    INFO(in << "\n" << r);
    REQUIRE(r.status == 0);
    const JsonValue j = info_json(box, "out.vtu");
    CHECK(j.num("dim") == 3);
    CHECK(j.at("valid").boolean);
    CHECK(j.num("min_dihedral_deg") >= 10.0);
    const double volume = j.at("region_measures").num("0");
    CHECK(volume > 8 - 4.0 / 3.0 * M_PI * 0.125);  // the ball's polyhedron is inside the ball
    CHECK(volume < 8 - 0.45);
    const Counts c = counts_of(j);
    CHECK(c.tags.size() == (in.find(".msh") != std::string::npos ? 2u : 1u));
    const JsonValue report = parse_json(box.read("r.json"));
    CHECK(report.at("input").num("triangles") == 1130);
    CHECK(report.at("triangulation").num("tetrahedra") > 0);
    // New boundary points on the input's facets: the volume is the polyhedron's whatever the size;
    // with --curved the sphere's points go onto the Hermite surface, towards the ball.
    REQUIRE(box.run({"mesh", data + in, "coarse.vtu", "--size", "0.35", "--quiet"}).status == 0);
    CHECK(info_json(box, "coarse.vtu").at("region_measures").num("0") == Approx(volume).epsilon(1e-12));
    REQUIRE(box.run({"mesh", data + in, "curved.vtu", "--size", "0.2", "--curved", "--quiet"}).status == 0);
    CHECK(info_json(box, "curved.vtu").at("region_measures").num("0") < volume - 1e-3);
  }
  RunResult r = box.run({"mesh", data + "/io/boundary/cube_quads.poly", "cube.msh", "--size", "0.25", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue j = info_json(box, "cube.msh");
  CHECK(j.at("region_measures").num("5") == Approx(1.0).epsilon(1e-12));  // the .poly's region, the cube's exact volume
  CHECK(counts_of(j).tags.size() == 6);

  // A surface with a hole in it (one triangle of a cube left out): exit 1 naming the open edge.
  std::string stl = "solid open\n";
  const int corners[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                              {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (int f = 0; f < 11; ++f) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (const int v : corners[f]) stl += "vertex " + std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " + std::to_string((v >> 2) & 1) + "\n";
    stl += "endloop\nendfacet\n";
  }
  box.write("open.stl", stl + "endsolid open\n");
  r = box.run({"mesh", "open.stl", "bad.vtu"});
  CHECK(r.status == 1);
  CHECK(contains(r.err, "open.stl"));
  CHECK(contains(r.err, "not closed"));
  r = box.run({"mesh", data + "/apps/mesh/sphere_hole.msh", "bad.vtu", "--method", "voronoi"});
  CHECK(r.status == 2);
  r = box.run({"mesh", data + "/apps/mesh/sphere_hole.msh", "bad.vtu", "--hole", "1,1"});
  CHECK(r.status == 2);
  CHECK_FALSE(box.exists("bad.vtu"));
}

// Issue 27's slit: a crack whose two sides have their own nodes (here the slit y = 0.5, x in [0, 1],
// of a 2 x 1 plate: nodes 7 and 8 at its mouth) is refused at input, naming the nodes and the remedy.
TEST_CASE("a slit read from a file is refused naming its duplicated nodes and the internal-curve remedy", "[apps][cli][user]") {
  Sandbox box;
  box.write("slit.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n10\n1 0 0 0\n2 1 0 0\n3 2 0 0\n4 2 1 0\n5 1 1 0\n6 0 1 0\n7 0 0.5 0\n"
            "8 0 0.5 0\n9 1 0.5 0\n10 2 0.5 0\n$EndNodes\n$Elements\n8\n1 2 2 10 1 1 2 9\n2 2 2 10 1 1 9 7\n3 2 2 10 1 2 3 10\n"
            "4 2 2 10 1 2 10 9\n5 2 2 10 1 9 10 4\n6 2 2 10 1 9 4 5\n7 2 2 10 1 8 9 5\n8 2 2 10 1 8 5 6\n$EndElements\n");
  for (const std::vector<std::string>& words : {std::vector<std::string>{"info", "slit.msh"}, {"refine", "slit.msh", "out.msh"}}) {
    const RunResult r = box.run(words);
    INFO(r);
    CHECK(r.status == 1);
    CHECK(contains(r.err + r.out, "slit.msh:13: nodes 7 and 8 are duplicates (same coordinates): a slit"));
    CHECK(contains(r.err + r.out, "internal curve"));
    CHECK_FALSE(box.exists("out.msh"));
  }
}

// fuzz_structure's find: one tetrahedron at the scale of 1e-30 moved by a cycle. New boundary points
// lost their coordinates below 1e-30 (snapped to 0, core3d/point_placement.h) and the boundary folded
// onto itself; coordinates down to 1e-40 are the predicates' range and are kept now.
TEST_CASE("a tetrahedron at the scale of 1e-30 moved by a cycle stays valid", "[apps][cli][3d]") {
  Sandbox box;
  box.write("tiny.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 -1.226026466743285e-30 8.3501130968573896e-32 1.2262316987674962e-29\n"
            "3 1.0000000000000001e-30 0 0\n4 0 0 1.0000000000000001e-30\n$EndNodes\n$Elements\n1\n1 4 2 7 1 1 3 2 4\n$EndElements\n");
  const RunResult r = box.run({"move", "tiny.msh", "out.msh", "--tag", "0", "--translate", "1e-31,0,0", "--cycles", "1", "--scheme", "jacobi", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  CHECK(info_json(box, "out.msh").at("valid").boolean);
}

TEST_CASE("demo sphere-in-box --shift D moves the sphere D per cycle, back and forth within the box", "[apps][cli][3d]") {
  Sandbox box;
  // 0.25 per cycle, reversed every 4 cycles: x = 0.75 -> 1.75 -> 0.75 after 8.
  const RunResult r = box.run({"demo", "sphere-in-box", "--shift", "0.25", "--cycles", "6", "--back-and-forth", "4", "--frames", "none",
                               "--report", "r.json", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue report = parse_json(box.read("r.json"));
  CHECK(report.at("ok").boolean);
  CHECK(report.num("sphere_shift_per_cycle") == 0.25);
  CHECK(report.num("sphere_center_x") == Approx(1.25).margin(1e-12));  // 4 forth, 2 back
  CHECK(report.at("drift").num("boundary_distance_max") <= 1e-9);     // the sphere where the probe says
  CHECK(report.at("cycles").items.size() == 6);
  // Impossible shifts and legs: exit 2, nothing written.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"demo", "sphere-in-box", "--shift", "0", "--frames", "none"},
           {"demo", "sphere-in-box", "--shift", "3", "--frames", "none"},
           {"demo", "sphere-in-box", "--shift", "0.5", "--cycles", "6", "--frames", "none"},
           {"demo", "sphere-in-box", "--shift", "1", "--back-and-forth", "3", "--cycles", "6", "--frames", "none"},
           {"demo", "disk-in-duct", "--shift", "0.2", "--frames", "none"}}) {
    const RunResult bad = box.run(args);
    INFO(bad);
    CHECK(bad.status == 2);
  }
}

TEST_CASE("demo disk-in-duct --jacobi-solver multigrid moves the disk in one round and says so in the report", "[apps][cli]") {
  Sandbox box;
  const RunResult r = box.run({"demo", "disk-in-duct", "--cycles", "2", "--jacobi-solver", "multigrid", "--frames", "none", "--report", "r.json", "--quiet"});
  INFO(r);
  REQUIRE(r.status == 0);
  const JsonValue report = parse_json(box.read("r.json"));
  CHECK(report.at("ok").boolean);
  CHECK(report.at("motion").at("jacobi_solver").text == "multigrid");
  REQUIRE(report.at("cycles").items.size() == 2);
  for (const JsonValue& cycle : report.at("cycles").items) CHECK(cycle.at("counts").num("rounds") == 1);
  const RunResult bad = box.run({"demo", "disk-in-duct", "--cycles", "1", "--jacobi-solver", "chebyshev", "--frames", "none"});
  INFO(bad);
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--jacobi-solver 'chebyshev'") != std::string::npos);
  CHECK(bad.err.find("auto, sweeps, multigrid") != std::string::npos);
}
