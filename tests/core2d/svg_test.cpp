// SVG figures of a TriMesh (core2d/svg_figure.h): structure, determinism, colours, geometry.
#include "common/element_quality.h"
#include "common/error.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/svg_figure.h"
#include "core2d/tri_mesh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

/// Well-formed enough for an XML parser: every element closed in order, attribute quotes balanced.
bool well_formed(const std::string& s) {
  std::vector<std::string> open;
  std::size_t p = 0;
  while ((p = s.find('<', p)) != std::string::npos) {
    const std::size_t end = s.find('>', p);
    if (end == std::string::npos) return false;
    const std::string tag = s.substr(p + 1, end - p - 1);
    p = end + 1;
    if (count(tag, "\"") % 2 != 0) return false;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
  }
  return open.empty();
}

/// The fill colours of the polygons, in order.
std::vector<std::string> polygon_fills(const std::string& svg) {
  std::vector<std::string> fills;
  const std::regex fill(R"re(<polygon points="[^"]*" fill="(#[0-9a-f]{6})"/>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), fill); it != std::sregex_iterator(); ++it) fills.push_back((*it)[1]);
  return fills;
}

/// Every polygon vertex (pixels).
std::vector<std::array<double, 2>> polygon_points(const std::string& svg) {
  std::vector<std::array<double, 2>> points;
  const std::regex polygon(R"re(<polygon points="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polygon); it != std::sregex_iterator(); ++it) {
    std::istringstream in((*it)[1].str());
    std::string pair;
    while (in >> pair) {
      const std::size_t comma = pair.find(',');
      points.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
    }
  }
  return points;
}

TriMesh one_triangle(const Point3& a, const Point3& b, const Point3& c) {
  MeshData d;
  d.dim = 2;
  d.source = "triangle";
  d.points = {a, b, c};
  d.elements = {0, 1, 2};
  d.facets = {0, 1, 1, 2, 2, 0};
  d.facet_tags = {1, 2, 2};
  std::vector<std::string> warnings;
  return TriMesh::from_data(d, warnings);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("an SVG figure has one polygon per triangle and is well formed", "[svg]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 5;
  o.ny = 3;
  const TriMesh mesh = make_rectangle_mesh(o);
  SvgOptions options;
  options.title = "a < b & \"c\"";
  const std::string svg = svg_text(mesh, options);
  CHECK(svg.rfind("<svg ", 0) == 0);
  CHECK(svg.size() > 7);
  CHECK(svg.compare(svg.size() - 7, 7, "</svg>\n") == 0);
  CHECK(count(svg, "<polygon") == mesh.n_live_faces());
  CHECK(count(svg, "<path") == 0);
  CHECK(well_formed(svg));
  CHECK(svg.find("a &lt; b &amp; &quot;c&quot;") != std::string::npos);
  // Boundary edges: one <line> each in the groups of their tags (1 left, 2 right, 3 bottom and top).
  std::size_t boundary_lines = 0;
  for (int tag : {1, 2, 3}) {
    const std::size_t start = svg.find("<g class=\"boundary tag-" + std::to_string(tag) + "\"");
    REQUIRE(start != std::string::npos);
    boundary_lines += count(svg.substr(start, svg.find("</g>", start) - start), "<line");
  }
  CHECK(boundary_lines == mesh.n_boundary_edges());
  CHECK(svg.find("linearGradient") != std::string::npos);
  CHECK(polygon_fills(svg).size() == mesh.n_live_faces());

  SvgOptions plain;
  plain.colouring = SvgColouring::None;
  plain.tag_legend = false;
  const std::string none = svg_text(mesh, plain);
  CHECK(none.find("linearGradient") == std::string::npos);
  CHECK(none.find("class=\"legend\"") == std::string::npos);
  const std::vector<std::string> fills = polygon_fills(none);
  REQUIRE(fills.size() == mesh.n_live_faces());
  for (const std::string& f : fills) CHECK(f == fills.front());
  CHECK(well_formed(none));
}

TEST_CASE("SVG output is deterministic and written atomically", "[svg]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh mesh = make_rectangle_mesh();
  const TriMesh copy = mesh;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("evomesh_svg_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.svg").string(), b = (dir / "b.svg").string();
  write_svg(a, mesh, {});
  write_svg(b, copy, {});
  CHECK(slurp(a) == slurp(b));
  CHECK(slurp(a) == svg_text(mesh));
  CHECK_FALSE(std::filesystem::exists(a + ".tmp"));
  CHECK_THROWS_AS(write_svg((dir / "no" / "such" / "dir.svg").string(), mesh, {}), InputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("SVG colours: min angle on 0..60 degrees and face fields", "[svg]") {
  evomesh_test::FloatingPointTrap trap;
  const double h = std::sqrt(3.0) / 2;
  const TriMesh equilateral = one_triangle({0, 0, 0}, {1, 0, 0}, {0.5, h, 0});
  const std::string svg = svg_text(equilateral);
  REQUIRE(polygon_fills(svg).size() == 1);
  CHECK(polygon_fills(svg)[0] == viridis_hex(1.0));
  CHECK(viridis_hex(1.0) == "#fde725");
  CHECK(svg.find("<stop offset=\"1.000\" stop-color=\"#fde725\"/>") != std::string::npos);  // top of the bar
  CHECK(svg.find("<stop offset=\"0.000\" stop-color=\"#440154\"/>") != std::string::npos);

  // A right isosceles triangle: min angle 45 degrees, three quarters up the scale.
  const TriMesh right = one_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  CHECK(polygon_fills(svg_text(right))[0] == viridis_hex(0.75));
  CHECK(viridis_hex(0.75) == "#35b779");
  CHECK(viridis_hex(0.0) == "#440154");
  CHECK(viridis_hex(-1.0) == "#440154");
  CHECK(viridis_hex(2.0) == "#fde725");
  {
    const evomesh_test::NonFiniteInput nan_value;
    CHECK(viridis_hex(std::nan("")) == "#440154");
  }

  // A face field: the lowest value is the bottom colour, the highest the top one, NaN grey.
  const TriMesh mesh = make_rectangle_mesh();
  SvgOptions options;
  options.colouring = SvgColouring::FaceField;
  options.field_label = "error";
  options.face_field.resize(mesh.n_faces());
  for (FaceHandle f : mesh.faces()) options.face_field[static_cast<std::size_t>(f.idx())] = f.idx();
  options.face_field[5] = std::nan("");
  const evomesh_test::NonFiniteInput nan_face;  // every figure below has the NaN face
  const std::vector<std::string> fills = polygon_fills(svg_text(mesh, options));
  REQUIRE(fills.size() == mesh.n_faces());
  CHECK(fills.front() == "#440154");
  CHECK(fills.back() == "#fde725");
  CHECK(fills[5] == "#bfbfbf");
  CHECK(svg_text(mesh, options).find(">error</text>") != std::string::npos);
  options.field_min = 0;
  options.field_max = 2 * static_cast<double>(mesh.n_faces() - 1);  // everything in the lower half
  CHECK(polygon_fills(svg_text(mesh, options)).back() == viridis_hex(0.5));

  options.face_field.resize(3);
  CHECK_THROWS_AS(svg_text(mesh, options), InternalError);
}

TEST_CASE("SVG geometry: one scale for x and y and y pointing up", "[svg]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.x1 = 2.0;
  o.nx = 4;
  o.ny = 2;
  const TriMesh mesh = make_rectangle_mesh(o);
  SvgOptions options;
  options.width_px = 500;
  const std::string svg = svg_text(mesh, options);
  const auto points = polygon_points(svg);
  REQUIRE(points.size() == 3 * mesh.n_faces());
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& p : points) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  CHECK((xmax - xmin) / (ymax - ymin) == Approx(2.0).epsilon(1e-3));
  CHECK(xmax <= 500);
  const std::smatch height = [&] {
    std::smatch m;
    std::regex_search(svg, m, std::regex(R"re(height="([0-9.]+)")re"));
    return m;
  }();
  CHECK(std::stod(height[1]) >= ymax);
  CHECK(svg.find("width=\"500.00\"") != std::string::npos);

  // y up: the apex of a triangle pointing up is drawn with the smallest pixel y.
  const TriMesh up = one_triangle({0, 0, 0}, {1, 0, 0}, {0.5, 0.8, 0});
  const auto tri = polygon_points(svg_text(up));
  REQUIRE(tri.size() == 3);
  auto top = tri;
  std::sort(top.begin(), top.end(), [](const auto& a, const auto& b) { return a[1] < b[1]; });
  CHECK(top[0][1] < top[1][1]);
  CHECK(top[1][1] == top[2][1]);  // the base is horizontal
  CHECK(top[0][0] == Approx((top[1][0] + top[2][0]) / 2));
}

TEST_CASE("SVG window: a zoom draws the triangles it meets, clipped, at the window's scale", "[svg]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.x1 = 2.0;
  o.nx = 8;
  o.ny = 4;
  const TriMesh mesh = make_rectangle_mesh(o);  // [0, 2] x [0, 1], cells 0.25 x 0.25
  SvgOptions options;
  options.width_px = 500;
  options.colour_bar = false;
  options.window = {0.0, 0.0, 0.5, 0.5};
  const std::string svg = svg_text(mesh, options);
  // The 2 x 2 cells inside and the ring of cells touching the window's sides (bounding boxes that
  // meet the window): x < 0.75 and y < 0.75, 3 x 3 cells of 2 triangles.
  const auto points = polygon_points(svg);
  REQUIRE(points.size() == 3 * 18);
  REQUIRE(count(svg, "<clipPath id=\"window\">") == 1);
  REQUIRE(count(svg, "clip-path=\"url(#window)\"") == 1);
  // The window's width fills the plot: x = 0.5 lands at the plot's right edge (500 - 2 margins).
  double xmax = 0;
  for (const auto& p : points) xmax = std::max(xmax, p[0]);
  CHECK(xmax == Approx(12.0 + (500.0 - 24.0) * 0.75 / 0.5).epsilon(1e-6));
  // Without a window nothing changes: no clip.
  REQUIRE(count(svg_text(mesh), "clipPath") == 0);
}
