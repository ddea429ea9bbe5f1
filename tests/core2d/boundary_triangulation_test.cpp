// The constrained Delaunay triangulation of a user's boundary (core2d/boundary_triangulation.h):
// holes and regions by the nesting rule and by seeds, interfaces, isolated points, the refusals of
// bad graphs; then the refine pipeline on the result (the second half of `evomesh mesh FILE`):
// valid after every stage, every input segment still covered by boundary edges on it (split, not
// lost), tags and regions kept, 30 degrees where the input angles allow.
#include "common/element_quality.h"
#include "common/error.h"
#include "common/pipeline.h"
#include "core2d/boundary_triangulation.h"
#include "core2d/check.h"
#include "core2d/pipeline.h"
#include "core2d/tri_mesh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// A boundary graph built loop by loop: each loop a closed polygon with one tag.
struct Graph {
  MeshData data;
  Graph() {
    data.dim = 2;
    data.source = "graph";
  }
  int point(double x, double y) {
    data.points.push_back({x, y, 0});
    return static_cast<int>(data.points.size()) - 1;
  }
  void segment(int a, int b, int tag) {
    data.facets.push_back(a);
    data.facets.push_back(b);
    data.facet_tags.push_back(tag);
    data.facet_lines.push_back(static_cast<std::int64_t>(data.facet_tags.size()) + 100);
  }
  std::vector<int> loop(const std::vector<std::array<double, 2>>& corners, int tag) {
    std::vector<int> ids;
    for (const auto& c : corners) ids.push_back(point(c[0], c[1]));
    for (std::size_t i = 0; i < ids.size(); ++i) segment(ids[i], ids[(i + 1) % ids.size()], tag);
    return ids;
  }
  void square(double x0, double y0, double side, int tag) { loop({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}, tag); }
};

double area_of(const MeshData& m) {
  double a = 0;
  for (std::size_t e = 0; e < m.n_elements(); ++e) {
    const auto& p = m.points[static_cast<std::size_t>(m.elements[3 * e])];
    const auto& q = m.points[static_cast<std::size_t>(m.elements[3 * e + 1])];
    const auto& r = m.points[static_cast<std::size_t>(m.elements[3 * e + 2])];
    const double t = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
    REQUIRE(t > 0);
    a += t;
  }
  return a;
}

std::map<int, double> area_by_region(const TriMesh& mesh) {
  std::map<int, double> a;
  for (FaceHandle f : mesh.faces()) a[mesh.region(f)] += mesh.element_measure(f.idx());
  return a;
}

void require_valid(const TriMesh& mesh, const std::string& when) {
  const CheckReport r = check_mesh(mesh);
  INFO(when << ": " << r.to_string());
  REQUIRE(r.ok());
}

// Refines the triangulation as `evomesh mesh` does (rho from --size H, no coarsening), the checker
// after every stage.
TriMesh refined(const MeshData& data, double h, bool on_polylines = true) {
  std::vector<std::string> warnings;
  TriMesh mesh = TriMesh::from_data(data, warnings);
  require_valid(mesh, "the triangulation");
  if (on_polylines) keep_curves_on_polylines(mesh);
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.stages = {PipelineStage::Rho, PipelineStage::Swap, PipelineStage::Enrich};
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = h;
  struct Checker : PipelineListener<TriMesh> {
    void on_stage_end(const PipelineRecord& r, const TriMesh& m) override { require_valid(m, std::string("after ") + to_string(r.stage)); }
  } checker;
  Pipeline<TriMesh>(mesh, options, nullptr, &checker).run();
  require_valid(mesh, "the refined mesh");
  return mesh;
}

// Every input segment is covered by constrained edges lying on it, their lengths summing to its own.
void require_segments_kept(const MeshData& input, const TriMesh& mesh) {
  for (std::size_t s = 0; s < input.n_facets(); ++s) {
    const auto& a = input.points[static_cast<std::size_t>(input.facets[2 * s])];
    const auto& b = input.points[static_cast<std::size_t>(input.facets[2 * s + 1])];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    double covered = 0;
    for (EdgeHandle e : mesh.edges()) {
      if (!mesh.is_constrained(e)) continue;
      const Vec3 p = mesh.point(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)));
      const Vec3 q = mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)));
      const auto dist = [&](const Vec3& x) {  // distance from the segment's line, and the parameter
        const double t = ((x[0] - a[0]) * (b[0] - a[0]) + (x[1] - a[1]) * (b[1] - a[1])) / (len * len);
        return std::array<double, 2>{std::fabs((b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0])) / len, t};
      };
      const auto dp = dist(p), dq = dist(q);
      if (dp[0] < 1e-12 && dq[0] < 1e-12 && std::min(dp[1], dq[1]) > -1e-12 && std::max(dp[1], dq[1]) < 1 + 1e-12) covered += (q - p).norm();
    }
    INFO("segment " << s);
    REQUIRE(covered == Approx(len).epsilon(1e-12));
  }
}

double min_angle(const TriMesh& mesh) {
  double m = 180;
  for (FaceHandle f : mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (VertexHandle v : mesh.fv_range(f)) p[k++] = mesh.point(v);
    m = std::min(m, triangle_quality({p[0][0], p[0][1], 0}, {p[1][0], p[1][1], 0}, {p[2][0], p[2][1], 0}).min_angle_deg);
  }
  return m;
}

std::string refusal(const MeshData& data, const RegionSeeds& seeds = {}) {
  std::vector<std::string> warnings;
  try {
    triangulate_segments(data, seeds, warnings);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("A square with a square hole is a ring by the nesting rule, refined with every segment kept", "[boundary_triangulation]") {
  evomesh_test::FloatingPointTrap trap;
  Graph g;
  g.square(0, 0, 1, 1);
  g.square(0.4, 0.4, 0.2, 2);
  std::vector<std::string> warnings;
  BoundaryTriangulationReport report;
  const MeshData cdt = triangulate_segments(g.data, {}, warnings, &report);
  CHECK(warnings.empty());
  CHECK(report.n_components == 3);
  CHECK(report.n_regions == 1);
  CHECK(area_of(cdt) == Approx(1 - 0.04).epsilon(1e-14));
  CHECK(cdt.n_facets() == 8);
  CHECK(std::set<int>(cdt.element_tags.begin(), cdt.element_tags.end()) == std::set<int>{0});
  const TriMesh mesh = refined(cdt, 0.05);
  require_segments_kept(g.data, mesh);
  CHECK(area_by_region(mesh)[0] == Approx(0.96).epsilon(1e-13));
  CHECK(min_angle(mesh) >= 30.0);
  std::set<int> tags;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_boundary(e)) tags.insert(mesh.tag(e));
  CHECK(tags == std::set<int>{1, 2});
}

TEST_CASE("Seeds decide components: a hole seed empties a region, a region seed keeps a nested square with an interface", "[boundary_triangulation]") {
  evomesh_test::FloatingPointTrap trap;
  Graph g;
  g.square(0, 0, 1, 1);
  g.square(0.25, 0.25, 0.5, 2);
  g.square(0.4, 0.4, 0.2, 3);  // inside the middle square: by the nesting rule a region again
  std::vector<std::string> warnings;
  SECTION("the nesting rule alone: the outer ring and the innermost square") {
    const MeshData cdt = triangulate_segments(g.data, {}, warnings);
    CHECK(area_of(cdt) == Approx(1 - 0.25 + 0.04).epsilon(1e-14));
    CHECK(std::set<int>(cdt.element_tags.begin(), cdt.element_tags.end()) == std::set<int>{4, 5});  // above the tags 1-3
  }
  SECTION("a region seed in the middle square: three regions, two interfaces") {
    const RegionSeeds seeds{{{0.3, 0.3, 0}, false, 7, "--region 0.3,0.3:7"}};
    const MeshData cdt = triangulate_segments(g.data, seeds, warnings);
    CHECK(area_of(cdt) == Approx(1.0).epsilon(1e-14));
    CHECK(cdt.n_facets() == 12);
    const TriMesh mesh = refined(cdt, 0.08);
    require_segments_kept(g.data, mesh);
    auto areas = area_by_region(mesh);
    CHECK(areas.size() == 3);
    CHECK(areas[7] == Approx(0.25 - 0.04).epsilon(1e-13));
    CHECK(mesh.n_interface_edges() > 0);
    CHECK(min_angle(mesh) >= 30.0);
  }
  SECTION("a hole seed in the innermost square and a region seed in the outer ring") {
    const RegionSeeds seeds{{{0.5, 0.5, 0}, true, 0, "--hole 0.5,0.5"}, {{0.1, 0.1, 0}, false, 4, "--region 0.1,0.1:4"}};
    const MeshData cdt = triangulate_segments(g.data, seeds, warnings);
    CHECK(area_of(cdt) == Approx(0.75).epsilon(1e-14));
    CHECK(std::set<int>(cdt.element_tags.begin(), cdt.element_tags.end()) == std::set<int>{4});
  }
}

TEST_CASE("A re-entrant corner of 30 degrees and an isolated point are meshed, the point a vertex", "[boundary_triangulation]") {
  evomesh_test::FloatingPointTrap trap;
  Graph g;
  // The unit square with a V notch from the top edge: its opening 30 degrees, depth 0.5.
  const double half = 0.5 * std::tan(15.0 * M_PI / 180.0);
  g.loop({{0, 0}, {1, 0}, {1, 1}, {0.5 + half, 1}, {0.5, 0.5}, {0.5 - half, 1}, {0, 1}}, 1);
  g.point(0.2, 0.3);
  std::vector<std::string> warnings;
  const MeshData cdt = triangulate_segments(g.data, {}, warnings);
  CHECK(cdt.n_points() == 8);
  CHECK(area_of(cdt) == Approx(1 - 0.5 * half).epsilon(1e-14));
  const TriMesh mesh = refined(cdt, 0.05);
  require_segments_kept(g.data, mesh);
  bool found = false;
  for (VertexHandle v : mesh.vertices()) found = found || (mesh.point(v) - Vec3(0.2, 0.3, 0)).norm() == 0;
  CHECK(found);
  CHECK(min_angle(mesh) >= 30.0);
}

TEST_CASE("A curved boundary given by segments stays on its polygon, or on its Hermite curve when asked", "[boundary_triangulation]") {
  evomesh_test::FloatingPointTrap trap;
  Graph g;
  std::vector<std::array<double, 2>> circle;
  for (int k = 0; k < 24; ++k) circle.push_back({std::cos(k * M_PI / 12), std::sin(k * M_PI / 12)});
  g.loop(circle, 1);
  std::vector<std::string> warnings;
  const MeshData cdt = triangulate_segments(g.data, {}, warnings);
  const double polygon = area_of(cdt);
  const double exact = 12 * std::sin(M_PI / 12);  // 24 sides in the unit circle
  CHECK(polygon == Approx(exact).epsilon(1e-14));
  const TriMesh flat = refined(cdt, 0.05, true);
  require_segments_kept(g.data, flat);
  CHECK(area_by_region(flat)[0] == Approx(exact).epsilon(1e-12));
  const TriMesh curved = refined(cdt, 0.05, false);
  const double a = area_by_region(curved)[0];
  CHECK(a > exact + 0.8 * (M_PI - exact));  // most of the gap to the circle closed
  CHECK(std::fabs(a - M_PI) < 2e-3);
}

TEST_CASE("Bad boundary graphs are refused naming the segments, points or seeds", "[boundary_triangulation]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("crossing segments") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.square(0.5, 0.5, 1, 2);
    const std::string why = refusal(g.data);
    CHECK(why.find("the boundary meets itself") != std::string::npos);
    CHECK(why.find("cross") != std::string::npos);
    CHECK(why.find("graph:") == 0);
  }
  SECTION("a point of one loop on another's segment") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.loop({{0.5, 0}, {0.7, 0.3}, {0.3, 0.3}}, 2);
    CHECK(refusal(g.data).find("touch") != std::string::npos);
  }
  SECTION("an open loop") {
    Graph g;
    const int a = g.point(0, 0), b = g.point(1, 0), c = g.point(1, 1), d = g.point(0, 1);
    g.segment(a, b, 1);
    g.segment(b, c, 1);
    g.segment(c, d, 1);
    const std::string why = refusal(g.data);
    INFO(why);
    CHECK(why.find("not closed") != std::string::npos);
    CHECK(why.find("node 1") != std::string::npos);
  }
  SECTION("two points at the same coordinates (a slit)") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.point(1, 1);
    CHECK(refusal(g.data).find("same coordinates") != std::string::npos);
  }
  SECTION("a segment given twice with two tags, and a zero-length segment") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.segment(0, 1, 5);
    CHECK(refusal(g.data).find("another tag") != std::string::npos);
    Graph z;
    z.square(0, 0, 1, 1);
    z.segment(2, 2, 1);
    CHECK(refusal(z.data).find("zero length") != std::string::npos);
  }
  SECTION("a segment through an isolated point") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.point(0.5, 0);
    CHECK(refusal(g.data).find("passes through") != std::string::npos);
  }
  SECTION("a point 1e-12 from a segment it is not on (found by fuzz_boundary)") {
    Graph g;
    g.square(0, 0, 1, 1);
    g.point(0.5, 1e-12);
    const std::string why = refusal(g.data);
    CHECK(why.find("so nearly on one line") != std::string::npos);
    CHECK(why.find("node 5") != std::string::npos);
  }
  SECTION("two squares that touch at one corner (found by fuzz_boundary)") {
    Graph g;
    const int a = g.point(0, 0), b = g.point(1, 0), c = g.point(1, 1), d = g.point(0, 1), e = g.point(2, 1), f = g.point(2, 2), h = g.point(1, 2);
    for (const auto& [p, q] : std::vector<std::pair<int, int>>{{a, b}, {b, c}, {c, d}, {d, a}, {c, e}, {e, f}, {f, h}, {h, c}}) g.segment(p, q, 1);
    const std::string why = refusal(g.data);
    CHECK(why.find("the domain pinches at node 3") != std::string::npos);
  }
  SECTION("seeds on a segment, outside, or disagreeing") {
    Graph g;
    g.square(0, 0, 1, 1);
    CHECK(refusal(g.data, {{{0.5, 0, 0}, true, 0, "--hole 0.5,0"}}).find("--hole 0.5,0 lies on a boundary segment") != std::string::npos);
    CHECK(refusal(g.data, {{{2, 2, 0}, true, 0, "--hole 2,2"}}).find("outside every boundary") != std::string::npos);
    CHECK(refusal(g.data, {{{0.5, 0.5, 0}, true, 0, "A"}, {{0.6, 0.5, 0}, false, 2, "B"}}).find("disagree") != std::string::npos);
    CHECK(refusal(g.data, {{{0.5, 0.5, 0}, true, 0, "--hole 0.5,0.5"}}).find("encloses no region") != std::string::npos);
  }
}
