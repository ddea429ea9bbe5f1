// The commands built on the physics library, run as a user runs them: `evomesh validate
// surface-diffusion --quick --json` prints exactly the documented object with its rates within
// tolerance, and a short `evomesh demo crack-nucleation` writes its frames, .pvd, SVGs and a
// report.json with the documented keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#ifndef EVOMESH_BIN
#error "EVOMESH_BIN must name the evomesh executable"
#endif

namespace {

namespace fs = std::filesystem;

// ---- a small JSON reader: objects, arrays, numbers, strings, literals ---------------------------

struct Json {
  enum class Kind { Null, Bool, Number, String, Array, Object } kind = Kind::Null;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json& at(const std::string& key) const {
    for (const auto& [k, v] : members)
      if (k == key) return v;
    throw std::runtime_error("JSON object has no key '" + key + "'");
  }
  bool has(const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return true;
    return false;
  }
  double num(const std::string& key) const {
    const Json& v = at(key);
    if (v.kind != Kind::Number) throw std::runtime_error("JSON key '" + key + "' is not a number");
    return v.number;
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& m : members) out.push_back(m.first);
    return out;
  }
};

class Parser {
public:
  explicit Parser(const std::string& s) : s_(s) {}
  Json document() {
    Json v = value();
    space();
    if (pos_ != s_.size()) fail("text after the value");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error("JSON: " + what + " at " + std::to_string(pos_)); }
  void space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  char peek() {
    space();
    if (pos_ >= s_.size()) fail("unexpected end");
    return s_[pos_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected ") + c);
    ++pos_;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\') ++pos_;
      out += s_[pos_++];
    }
    expect('"');
    return out;
  }
  Json value() {
    Json v;
    const char c = peek();
    if (c == '{' || c == '[') {
      const bool object = c == '{';
      v.kind = object ? Json::Kind::Object : Json::Kind::Array;
      ++pos_;
      if (peek() == (object ? '}' : ']')) {
        ++pos_;
        return v;
      }
      for (;;) {
        if (object) {
          std::string key = string();
          expect(':');
          v.members.emplace_back(std::move(key), value());
        } else {
          v.items.push_back(value());
        }
        if (peek() == ',') {
          ++pos_;
          continue;
        }
        expect(object ? '}' : ']');
        return v;
      }
    }
    if (c == '"') {
      v.kind = Json::Kind::String;
      v.text = string();
      return v;
    }
    for (const char* word : {"true", "false", "null"})
      if (s_.compare(pos_, std::string(word).size(), word) == 0) {
        pos_ += std::string(word).size();
        v.kind = word[0] == 'n' ? Json::Kind::Null : Json::Kind::Bool;
        v.boolean = word[0] == 't';
        return v;
      }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    v.number = std::strtod(begin, &end);
    if (end == begin) fail("not a value");
    v.kind = Json::Kind::Number;
    pos_ += static_cast<std::size_t>(end - begin);
    return v;
  }
  const std::string& s_;
  std::size_t pos_ = 0;
};

Json parse(const std::string& text) { return Parser(text).document(); }

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Run {
  int status = -1;
  std::string out, err;
};

// `evomesh ARGS` in `directory`, stdout and stderr captured.
Run run(const fs::path& directory, const std::string& args) {
  const fs::path out = directory / "stdout.txt", err = directory / "stderr.txt";
  const std::string command = "cd '" + directory.string() + "' && '" EVOMESH_BIN "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int raw = std::system(command.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

fs::path fresh_directory(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("evomesh_physics_cli_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("validate surface-diffusion --quick --json: exactly the documented object, rates within tolerance", "[apps][physics]") {
  const fs::path dir = fresh_directory("validate");
  const Run r = run(dir, "validate surface-diffusion --quick --json");
  INFO("exit " << r.status << "\n" << r.out << "\n" << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const Json j = parse(r.out);
  CHECK(j.keys() == std::vector<std::string>{"params", "mullins", "atg", "k_c"});
  const Json& params = j.at("params");
  CHECK(params.keys() == std::vector<std::string>{"B", "gamma", "E", "nu", "sigma"});
  const double B = params.num("B"), gamma = params.num("gamma"), E = params.num("E"), nu = params.num("nu"), sigma = params.num("sigma");
  REQUIRE(j.at("mullins").items.size() >= 3);
  for (const Json& row : j.at("mullins").items) {
    CHECK(row.keys() == std::vector<std::string>{"k", "measured", "analytic"});
    const double k = row.num("k");
    CHECK(row.num("analytic") == Approx(-B * gamma * std::pow(k, 4)));
    CHECK(row.num("measured") == Approx(row.num("analytic")).epsilon(0.02));
  }
  const double k_c = 2 * (1 - nu * nu) * sigma * sigma / (E * gamma);
  int below = 0, above = 0;
  for (const Json& row : j.at("atg").items) {
    const double k = row.num("k");
    CHECK(row.num("analytic") == Approx(B * k * k * k * (2 * (1 - nu * nu) * sigma * sigma / E - gamma * k)));
    CHECK(row.num("measured") == Approx(row.num("analytic")).epsilon(0.05));
    (k < k_c ? below : above) += 1;
    CHECK((row.num("measured") > 0) == (k < k_c));  // growth below k_c, decay above
  }
  CHECK(below >= 2);
  CHECK(above >= 2);
  CHECK(j.at("k_c").num("analytic") == Approx(k_c));
  CHECK(j.at("k_c").num("measured") == Approx(k_c).epsilon(0.05));
  // --report FILE: the same object in a file (the run is deterministic), nothing else on stdout's JSON.
  const Run rep = run(dir, "validate surface-diffusion --quick --json --report v.json");
  REQUIRE(rep.status == 0);
  CHECK(slurp(dir / "v.json") == r.out);
  CHECK(rep.out == r.out);
  fs::remove_all(dir);
}

TEST_CASE("validate: unknown names and positional counts are bad usage", "[apps][physics]") {
  const fs::path dir = fresh_directory("validate_usage");
  CHECK(run(dir, "validate").status == 2);
  CHECK(run(dir, "validate vortex-street").status == 2);
  const Run help = run(dir, "validate --help");
  CHECK(help.status == 0);
  CHECK(help.out.rfind("usage: evomesh validate", 0) == 0);
  fs::remove_all(dir);
}

TEST_CASE("demo crack-nucleation --steps 3: frames, .pvd, SVGs and a report with the documented keys", "[apps][physics]") {
  const fs::path dir = fresh_directory("crack");
  const Run r = run(dir, "demo crack-nucleation --steps 3 --frame-time 0 --svg-every 3 --out out");
  INFO("exit " << r.status << "\n" << r.out << "\n" << r.err);
  REQUIRE(r.status == 0);
  for (const char* file : {"frame_0000.vtu", "frame_0003.vtu", "crack-nucleation.pvd", "step_0000.svg", "step_0003.svg", "report.json"})
    CHECK(fs::exists(dir / "out" / file));
  const Json report = parse(slurp(dir / "out" / "report.json"));
  CHECK(report.at("demo").text == "crack-nucleation");
  CHECK(report.at("ok").boolean);
  for (const char* key : {"initial", "final", "parameters", "steps", "scheme", "stop", "adaptation_share"}) CHECK(report.has(key));
  const Json& p = report.at("parameters");
  for (const char* key : {"E", "nu", "gamma", "B", "sigma", "depth", "width", "width_k_c"}) CHECK(p.has(key));
  CHECK(p.num("width_k_c") == Approx(p.num("width") * 2 * (1 - p.num("nu") * p.num("nu")) * p.num("sigma") * p.num("sigma") /
                                     (p.num("E") * p.num("gamma"))));
  const auto& steps = report.at("steps").items;
  REQUIRE(steps.size() == 4);  // the initial state and three steps
  for (std::size_t i = 0; i < steps.size(); ++i) {
    for (const char* key : {"time", "depth", "tip_curvature", "elements", "tip_density_ratio"}) CHECK(steps[i].has(key));
    CHECK(steps[i].at("valid").boolean);
    // the default dip first fills a little (by 1.4% over t <= 0.5: its components above k_c decay
    // before those below grow); tests/physics/crack_nucleation_test.cpp checks the growth
    if (i > 0) CHECK(steps[i].num("time") > steps[i - 1].num("time"));
    CHECK(std::abs(steps[i].num("depth") / p.num("depth") - 1) < 0.02);
  }
  CHECK(steps[0].num("depth") == Approx(p.num("depth")).epsilon(0.01));
  CHECK(report.at("final").num("elements") == steps.back().num("elements"));
  fs::remove_all(dir);
}

TEST_CASE("validate schaefer-turek --case 2D-1 --json: the documented keys and the coarse adapted c_D within 1%", "[apps][physics]") {
  const fs::path dir = fresh_directory("schaefer_turek");
  const Run r = run(dir, "validate schaefer-turek --case 2D-1 --size 0.08 --cycles 2 --json --report st.json");
  INFO("exit " << r.status << "\n" << r.out << "\n" << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());  // --json: no progress lines
  const Json j = parse(r.out);
  for (const char* key : {"case", "c_D", "c_L", "delta_p", "vertices", "seconds", "intervals", "inside", "adaptation"}) CHECK(j.has(key));
  CHECK(j.at("case").text == "2D-1");
  CHECK(j.num("c_D") == Approx(5.58).epsilon(0.01));
  CHECK(j.num("delta_p") == Approx(0.1174).epsilon(0.01));
  for (const char* key : {"c_D", "c_L", "delta_p"}) CHECK(j.at("intervals").at(key).has("inside"));
  CHECK(parse(slurp(dir / "st.json")).num("c_D") == j.num("c_D"));
  // The unadapted mesh of the same size: no adaptation object.
  const Run u = run(dir, "validate schaefer-turek --case 2D-1 --uniform 0.08 --json");
  REQUIRE(u.status == 0);
  CHECK_FALSE(parse(u.out).has("adaptation"));
  // Bad options exit 2, naming the option.
  for (const char* bad : {"--case 3D-1", "--uniform 0", "--alpha -1", "--estimator pressure", "--case 2D-2 --dt 1"}) {
    const Run b = run(dir, std::string("validate schaefer-turek --json ") + bad);
    CHECK(b.status == 2);
    CHECK(b.err.find("validate schaefer-turek") != std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("validate schaefer-turek --case 2D-2, a few steps: the series in the report, the adaptations counted", "[apps][physics]") {
  const fs::path dir = fresh_directory("schaefer_turek_2d2");
  const Run r = run(dir, "validate schaefer-turek --case 2D-2 --size 0.08 --spinup 0.05 --end 0.6 --dt 0.01 --json --report st.json");
  INFO("exit " << r.status << "\n" << r.out << "\n" << r.err);
  REQUIRE(r.status == 0);
  const Json j = parse(r.out);
  for (const char* key : {"case", "c_D_max", "c_L_max", "St", "delta_p", "vertices", "seconds", "periodic", "adaptations", "step_seconds",
                          "adapt_seconds", "adaptation_share"})
    CHECK(j.has(key));
  CHECK_FALSE(j.at("periodic").boolean);  // 0.6 s from rest: no shedding yet
  CHECK(j.num("adaptations") == 6);       // before steps 1, 11, ..., 51 of 60
  const Json rep = parse(slurp(dir / "st.json"));
  REQUIRE(rep.at("series").items.size() == 60);
  CHECK(rep.at("series").items.back().items.size() == 5);  // t, c_D, c_L, delta p, vertices
  CHECK(rep.at("series").items.back().items[0].number == Approx(0.6));
  fs::remove_all(dir);
}

TEST_CASE("demo vortex-shedding, short: the figures, frames, .pvd and the report's documented keys", "[apps][physics]") {
  const fs::path dir = fresh_directory("vortex_shedding");
  // Too short to shed: the run is written, says so and exits 3 (incomplete).
  const Run r = run(dir, "demo vortex-shedding --size 0.08 --spinup 0.05 --time 0.3 --dt 0.01 --frame-every 10 --quiet --out out");
  INFO("exit " << r.status << "\n" << r.out << "\n" << r.err);
  REQUIRE(r.status == 3);
  CHECK(r.err.find("periodic") != std::string::npos);
  for (const char* file : {"fig1_unadapted_mesh.svg", "frame_0000.vtu", "frame_0001.vtu", "vortex-shedding.pvd", "report.json"})
    CHECK(fs::exists(dir / "out" / file));
  const Json report = parse(slurp(dir / "out" / "report.json"));
  CHECK(report.at("demo").text == "vortex-shedding");
  for (const char* key : {"setup", "measures", "steps", "adaptations", "step_seconds", "adapt_seconds", "adaptation_share", "snapshots", "final"})
    CHECK(report.has(key));
  const auto& steps = report.at("steps").items;
  REQUIRE(steps.size() == 30);
  for (const char* key : {"t", "c_D", "c_L", "delta_p", "vertices", "step_seconds", "adapt_seconds", "adaptation_share"}) CHECK(steps[0].has(key));
  CHECK(report.at("final").at("valid").boolean);
  fs::remove_all(dir);
}
