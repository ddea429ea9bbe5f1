// The size controls of common/length_density.h on triangles: rho from the input's own grading
// (set_input_density), per-tag sizes (apply_tag_sizes), hmin / hmax / hgrad (apply_size_bounds and
// detail::limit_gradation), the sources of compute_density that carry them (Input, Carried,
// Boundary with tag_size) and validate_density_options. Every expectation is computed here again,
// from OpenMesh's own edge list, not from detail::unique_edges.
#include "common/error.h"
#include "common/pipeline.h"
#include "core2d/length_density.h"
#include "core2d/pipeline.h"
#include "tests/support/user_mesh_2d.h"
#include "core2d/mesh_traits.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include "core2d/tri_mesh_editor.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/gradation_reference.h"
#include "tests/support/jiggle_2d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

using evomesh_test::FloatingPointTrap;
using evomesh_test::NonFiniteInput;
using evomesh_test::Edge;
using evomesh_test::graded_fixpoint;
using evomesh_test::graph_distance;
using evomesh_test::check_gradation;
using evomesh_test::jiggle_interior;

double distance(const TriMesh& mesh, int a, int b) {
  const Point3 p = mesh.position(a), q = mesh.position(b);
  const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Every live edge once, from OpenMesh's edge list.
std::vector<Edge> mesh_edges(const TriMesh& mesh) {
  std::vector<Edge> edges;
  for (EdgeHandle e : mesh.edges()) {
    if (mesh.status(e).deleted()) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    edges.push_back({a, b, distance(mesh, a, b)});
  }
  return edges;
}

// The mean length of the edges at each vertex (0 where there is none).
std::vector<double> mean_edge_length(const TriMesh& mesh) {
  std::vector<double> sum(mesh.n_vertices(), 0.0);
  std::vector<int> count(mesh.n_vertices(), 0);
  for (const Edge& e : mesh_edges(mesh))
    for (int v : {e.a, e.b}) {
      sum[static_cast<std::size_t>(v)] += e.length;
      ++count[static_cast<std::size_t>(v)];
    }
  for (std::size_t v = 0; v < sum.size(); ++v)
    if (count[v] > 0) sum[v] /= count[v];
  return sum;
}

std::vector<double> rho_of(const TriMesh& mesh) {
  std::vector<double> rho(mesh.n_vertices());
  for (std::size_t v = 0; v < rho.size(); ++v) rho[v] = mesh.rho(static_cast<int>(v));
  return rho;
}

int vertex_at(const TriMesh& mesh, double x, double y) {
  for (VertexHandle v : mesh.vertices())
    if (std::abs(mesh.point(v)[0] - x) < 1e-12 && std::abs(mesh.point(v)[1] - y) < 1e-12) return v.idx();
  FAIL("no vertex at (" << x << ", " << y << ")");
  return -1;
}



// The cotangent weights w_ij = (cot a_ij + cot b_ij) / 2 of every edge, computed per triangle.
std::map<std::pair<int, int>, double> cotangent_weights(const TriMesh& mesh) {
  std::map<std::pair<int, int>, double> w;
  for (FaceHandle f : mesh.faces()) {
    const auto vs = mesh.element_vertices(f.idx());
    for (int k = 0; k < 3; ++k) {
      const int o = vs[static_cast<std::size_t>(k)], i = vs[static_cast<std::size_t>((k + 1) % 3)],
                j = vs[static_cast<std::size_t>((k + 2) % 3)];
      const Point3 po = mesh.position(o), pi = mesh.position(i), pj = mesh.position(j);
      const double ux = pi[0] - po[0], uy = pi[1] - po[1], vx = pj[0] - po[0], vy = pj[1] - po[1];
      const double cot = (ux * vx + uy * vy) / std::abs(ux * vy - uy * vx);
      w[{std::min(i, j), std::max(i, j)}] += 0.5 * cot;
    }
  }
  return w;
}

}  // namespace

TEST_CASE("2D input density: the mean length of each vertex's distinct edges", "[size]") {
  FloatingPointTrap trap;
  STATIC_REQUIRE(MeshTraits<TriMesh>::kMeanEdgePerRho == 1.0);
  const double h = 0.25, s2 = std::sqrt(2.0);

  SECTION("all diagonals one way: 6 edges inside, 3 or 2 at the corners, 4 along a side") {
    // Each cell (i, j) is split by its diagonal (i, j)-(i+1, j+1).
    TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, false});
    set_input_density(mesh);
    CHECK(mesh.has_rho());
    CHECK(mesh.rho(vertex_at(mesh, 0.5, 0.5)) == Approx((4 * h + 2 * h * s2) / 6).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.25, 0.75)) == Approx((4 * h + 2 * h * s2) / 6).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 0.0)) == Approx((2 * h + h * s2) / 3).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 1.0, 1.0)) == Approx((2 * h + h * s2) / 3).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 1.0, 0.0)) == Approx(h).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 1.0)) == Approx(h).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.5, 0.0)) == Approx((3 * h + h * s2) / 4).epsilon(1e-14));
  }
  SECTION("union jack: 8 edges at an even vertex, 4 at an odd one") {
    TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, true});
    set_input_density(mesh);
    CHECK(mesh.rho(vertex_at(mesh, 0.25, 0.25)) == Approx((4 * h + 4 * h * s2) / 8).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.5, 0.25)) == Approx(h).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 0.0)) == Approx((2 * h + h * s2) / 3).epsilon(1e-14));
  }
  SECTION("an unstructured mesh: every vertex against the mean over OpenMesh's edges") {
    TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 10, 6, true});
    jiggle_interior(mesh, 1.0 / 6.0, 0.2, 11u);
    for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, -1.0);
    set_input_density(mesh);
    const std::vector<double> expected = mean_edge_length(mesh);
    for (VertexHandle v : mesh.vertices()) {
      CAPTURE(v.idx());
      CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v.idx())]) <= 1e-14 * expected[static_cast<std::size_t>(v.idx())]);
    }
  }
}

TEST_CASE("2D unique_edges: every edge of a live triangle once, (a < b), sorted", "[size]") {
  FloatingPointTrap trap;
  const int nx = 5, ny = 3;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, nx, ny, true});
  std::vector<std::pair<int, int>> expected;
  for (const Edge& e : mesh_edges(mesh)) expected.emplace_back(std::min(e.a, e.b), std::max(e.a, e.b));
  std::sort(expected.begin(), expected.end());
  const std::vector<std::pair<int, int>> edges = evomesh::detail::unique_edges(mesh);
  CHECK(edges.size() == static_cast<std::size_t>(nx * (ny + 1) + (nx + 1) * ny + nx * ny));
  CHECK(edges == expected);
}

TEST_CASE("limit_gradation on a small graph, by hand", "[size]") {
  FloatingPointTrap trap;
  // 0 --1.0-- 1 --2.0-- 2 --0.5-- 3       4 (no edge)
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {2, 3}};
  const std::vector<double> length = {1.0, 2.0, 0.5};
  const double infinity = std::numeric_limits<double>::infinity();

  SECTION("one small value spreads along the path with slope G - 1") {
    std::vector<double> rho = {5.0, 5.0, 0.1, 5.0, 0.001};
    evomesh::detail::limit_gradation(rho, edges, length, 2.0);
    CHECK(rho[2] == 0.1);
    CHECK(rho[1] == 0.1 + 2.0);
    CHECK(rho[0] == (0.1 + 2.0) + 1.0);
    CHECK(rho[3] == 0.1 + 0.5);
    CHECK(rho[4] == 0.001);  // no edge: it neither bounds nor is bounded
  }
  SECTION("two small values: each vertex takes the lower bound, the small ones stay") {
    std::vector<double> rho = {0.05, 5.0, 0.1, 5.0, 7.0};
    evomesh::detail::limit_gradation(rho, edges, length, 1.5);
    CHECK(rho[0] == 0.05);
    CHECK(rho[1] == 0.05 + 0.5 * 1.0);  // below 0.1 + 0.5 * 2.0
    CHECK(rho[2] == 0.1);
    CHECK(rho[3] == 0.1 + 0.5 * 0.5);
    CHECK(rho[4] == 7.0);
  }
  SECTION("an infinite value (a slot of no live element in apply_size_bounds) is bounded like any other") {
    std::vector<double> rho = {infinity, 5.0, 0.1, infinity, infinity};
    evomesh::detail::limit_gradation(rho, edges, length, 2.0);
    CHECK(rho[0] == (0.1 + 2.0) + 1.0);
    CHECK(rho[3] == 0.1 + 0.5);
    CHECK(rho[4] == infinity);
  }
}

TEST_CASE("2D hgrad: the largest rho below the input that satisfies the bound on every edge", "[size]") {
  FloatingPointTrap trap;
  const double hgrad = 1.3;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 16, 16, true});
  jiggle_interior(mesh, 1.0 / 16.0, 0.2, 5u);
  std::mt19937 random(3u);
  std::uniform_real_distribution<double> value(0.02, 0.5);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, value(random));
  mesh.set_has_rho(true);
  const std::vector<double> before = rho_of(mesh);
  const std::vector<Edge> edges = mesh_edges(mesh);
  std::vector<bool> lowered;
  const std::vector<double> expected = graded_fixpoint(before, edges, hgrad, &lowered);

  LengthDensityOptions options;
  options.hgrad = hgrad;
  apply_size_bounds(mesh, options);

  check_gradation(mesh, mesh_edges(mesh), hgrad);
  std::size_t n_kept = 0, n_lowered = 0;
  for (VertexHandle v : mesh.vertices()) {
    const std::size_t i = static_cast<std::size_t>(v.idx());
    CAPTURE(v.idx(), before[i], expected[i]);
    CHECK(mesh.rho(v) <= before[i]);
    CHECK(std::abs(mesh.rho(v) - expected[i]) <= 1e-12);
    if (lowered[i]) {
      ++n_lowered;
    } else {
      ++n_kept;
      CHECK(mesh.rho(v) == before[i]);  // bounded by no smaller value: exactly unchanged
    }
  }
  CHECK(n_kept > 0);
  CHECK(n_lowered > 0);
}

TEST_CASE("2D hgrad: a single small value grows by (G - 1) times the graph distance", "[size]") {
  FloatingPointTrap trap;
  const double hgrad = 2.0, small = 0.01;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 20, 10, true});
  jiggle_interior(mesh, 0.1, 0.2, 9u);
  const int source = vertex_at(mesh, 0.0, 0.5);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, v.idx() == source ? small : 1.0);
  const std::vector<double> d = graph_distance(mesh.n_vertices(), mesh_edges(mesh), source);

  LengthDensityOptions options;
  options.hgrad = hgrad;
  apply_size_bounds(mesh, options);

  check_gradation(mesh, mesh_edges(mesh), hgrad);
  std::size_t n_unchanged = 0;
  for (VertexHandle v : mesh.vertices()) {
    const double expected = std::min(1.0, small + (hgrad - 1.0) * d[static_cast<std::size_t>(v.idx())]);
    CAPTURE(v.idx(), d[static_cast<std::size_t>(v.idx())]);
    CHECK(std::abs(mesh.rho(v) - expected) <= 1e-12);
    if (small + (hgrad - 1.0) * d[static_cast<std::size_t>(v.idx())] > 1.0 + 1e-9) {
      CHECK(mesh.rho(v) == 1.0);  // beyond the front's reach: untouched
      ++n_unchanged;
    }
  }
  CHECK(mesh.rho(source) == small);
  CHECK(n_unchanged > 0);
}

TEST_CASE("2D hgrad: a rho that satisfies the bound already is unchanged", "[size]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 12, 6, true});
  jiggle_interior(mesh, 1.0 / 6.0, 0.2, 4u);
  // |grad rho| = 0.125 < G - 1 = 0.2: every edge satisfies the bound with room to spare.
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.3 + 0.1 * mesh.point(v)[0] - 0.075 * mesh.point(v)[1]);
  const std::vector<double> before = rho_of(mesh);
  LengthDensityOptions options;
  options.hgrad = 1.2;
  apply_size_bounds(mesh, options);
  CHECK(rho_of(mesh) == before);
}

TEST_CASE("2D hmin and hmax clamp exactly", "[size]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 8, 8, true});
  const auto original = [](const Vec3& p) { return 0.05 + p[0] * p[0] + 0.5 * p[1]; };
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, original(mesh.point(v)));
  mesh.set_has_rho(true);

  SECTION("both") {
    LengthDensityOptions options;
    options.hmin = 0.2;
    options.hmax = 0.7;
    apply_size_bounds(mesh, options);
    std::size_t n_low = 0, n_high = 0;
    for (VertexHandle v : mesh.vertices()) {
      const double r = original(mesh.point(v));
      CHECK(mesh.rho(v) == std::clamp(r, 0.2, 0.7));
      n_low += r < 0.2;
      n_high += r > 0.7;
    }
    CHECK(n_low > 0);
    CHECK(n_high > 0);
  }
  SECTION("hmin alone") {
    LengthDensityOptions options;
    options.hmin = 0.3;
    apply_size_bounds(mesh, options);
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == std::max(original(mesh.point(v)), 0.3));
  }
  SECTION("hmax alone") {
    LengthDensityOptions options;
    options.hmax = 0.4;
    apply_size_bounds(mesh, options);
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == std::min(original(mesh.point(v)), 0.4));
  }
  SECTION("no control changes nothing") {
    apply_size_bounds(mesh, LengthDensityOptions{});
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == original(mesh.point(v)));
  }
  SECTION("clamped first, then graded") {
    LengthDensityOptions options;
    options.hmin = 0.2;
    options.hmax = 0.7;
    options.hgrad = 1.5;
    std::vector<double> clamped(mesh.n_vertices());
    for (VertexHandle v : mesh.vertices()) clamped[static_cast<std::size_t>(v.idx())] = std::clamp(original(mesh.point(v)), 0.2, 0.7);
    const std::vector<double> expected = graded_fixpoint(clamped, mesh_edges(mesh), 1.5);
    apply_size_bounds(mesh, options);
    check_gradation(mesh, mesh_edges(mesh), 1.5);
    for (VertexHandle v : mesh.vertices()) {
      CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v.idx())]) <= 1e-12);
      CHECK(mesh.rho(v) >= 0.2);
      CHECK(mesh.rho(v) <= 0.7);
    }
  }
}

TEST_CASE("2D size bounds leave a vertex of no live triangle alone", "[size]") {
  FloatingPointTrap trap;
  // All diagonals one way: the corner (1, 0) is in one triangle only. Its deletion (through the
  // editor door, a state no operator leaves) isolates the corner, which keeps its rho and bounds
  // nobody along the deleted edges.
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 2, 2, false});
  const int corner = vertex_at(mesh, 1.0, 0.0);
  FaceHandle only;
  int n_faces = 0;
  for (FaceHandle f : mesh.faces()) {
    const auto vs = mesh.element_vertices(f.idx());
    if (std::find(vs.begin(), vs.end(), corner) != vs.end()) {
      only = f;
      ++n_faces;
    }
  }
  REQUIRE(n_faces == 1);
  TriMeshEditor(mesh).delete_face(only, false);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, v.idx() == corner ? 0.001 : 1.0);
  LengthDensityOptions options;
  options.hmin = 0.01;
  options.hmax = 0.9;
  options.hgrad = 1.1;
  apply_size_bounds(mesh, options);
  for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == (v.idx() == corner ? 0.001 : 0.9));
}

TEST_CASE("2D tag sizes: exactly the vertices of the constrained facets of a sized tag", "[size]") {
  FloatingPointTrap trap;
  // Tags 1 left, 2 right, 3 bottom and top; tag 5 on the interior edges along x = 0.5 makes an
  // internal curve (a constrained facet like the boundary).
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, true});
  for (EdgeHandle e : mesh.edges()) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    if (!mesh.is_boundary(e) && mesh.point(mesh.from_vertex_handle(h))[0] == 0.5 && mesh.point(mesh.to_vertex_handle(h))[0] == 0.5)
      mesh.set_tag(e, 5);
  }
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 1.0);

  SECTION("the smallest where tags meet; an unsized tag and the interior untouched") {
    const std::vector<std::uint8_t> set = apply_tag_sizes(mesh, {{1, 0.1}, {3, 0.05}, {5, 0.2}, {99, 0.001}});
    REQUIRE(set.size() == mesh.n_vertices());
    std::size_t n_set = 0;
    for (VertexHandle v : mesh.vertices()) {
      const double x = mesh.point(v)[0], y = mesh.point(v)[1];
      CAPTURE(x, y);
      double expected = 1.0;
      if (y == 0.0 || y == 1.0) expected = 0.05;  // walls, the corners with tag 1 and the ends of tag 5 included
      else if (x == 0.0) expected = 0.1;
      else if (x == 0.5) expected = 0.2;
      CHECK(mesh.rho(v) == expected);
      CHECK(static_cast<bool>(set[static_cast<std::size_t>(v.idx())]) == (expected != 1.0));
      n_set += set[static_cast<std::size_t>(v.idx())];
    }
    CHECK(n_set == 5u + 5u + 3u + 3u);  // bottom, top, then the inner vertices of x = 0 and x = 0.5
  }
  SECTION("a smaller left tag wins at the left corners") {
    apply_tag_sizes(mesh, {{1, 0.02}, {3, 0.05}});
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 0.0)) == 0.02);
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 1.0)) == 0.02);
    CHECK(mesh.rho(vertex_at(mesh, 0.25, 0.0)) == 0.05);
    CHECK(mesh.rho(vertex_at(mesh, 1.0, 0.0)) == 0.05);
    CHECK(mesh.rho(vertex_at(mesh, 0.5, 0.5)) == 1.0);
  }
  SECTION("no tag sizes: nothing set") {
    const std::vector<std::uint8_t> set = apply_tag_sizes(mesh, {});
    CHECK(std::count(set.begin(), set.end(), std::uint8_t{1}) == 0);
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 1.0);
  }
}

TEST_CASE("2D compute_density, Boundary with tag_size: tag sizes and boundary means are the Dirichlet data", "[size]") {
  FloatingPointTrap trap;
  // [0,2]x[0,1], 8 x 5 cells: horizontal boundary edges 0.25, vertical ones 0.2; the left side
  // (tag 1) sized 0.05. No obtuse angle: the discrete maximum principle holds.
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 8, 5, true});
  TriMesh untagged = mesh;
  LengthDensityOptions options;
  options.source = DensitySource::Boundary;
  options.tag_size = {{1, 0.05}};
  const LaplaceReport report = compute_density(mesh, options);
  compute_density(untagged, LengthDensityOptions{});
  CHECK(mesh.has_rho());
  CHECK(report.n_unknowns == 7u * 4u);
  CHECK(report.converged);
  CHECK(report.n_clamped == 0u);

  for (VertexHandle v : mesh.vertices()) {
    const double x = mesh.point(v)[0], y = mesh.point(v)[1];
    CAPTURE(x, y);
    const bool on_y = y == 0.0 || y == 1.0;
    if (x == 0.0) CHECK(mesh.rho(v) == 0.05);
    else if (x == 2.0 && on_y) CHECK(mesh.rho(v) == Approx(0.225).margin(1e-15));
    else if (x == 2.0) CHECK(mesh.rho(v) == Approx(0.2).margin(1e-15));
    else if (on_y) CHECK(mesh.rho(v) == Approx(0.25).margin(1e-15));
    else {
      CHECK(mesh.rho(v) >= 0.05);
      CHECK(mesh.rho(v) <= 0.25);
      CHECK(mesh.rho(v) < untagged.rho(v));  // the small left side pulls the whole interior down
    }
  }
  // The interior solves the cotangent Laplace equation: sum_j w_ij (rho_j - rho_i) = 0.
  std::vector<double> balance(mesh.n_vertices(), 0.0), scale(mesh.n_vertices(), 0.0);
  for (const auto& [edge, w] : cotangent_weights(mesh)) {
    const double difference = mesh.rho(edge.second) - mesh.rho(edge.first);
    balance[static_cast<std::size_t>(edge.first)] += w * difference;
    balance[static_cast<std::size_t>(edge.second)] -= w * difference;
    scale[static_cast<std::size_t>(edge.first)] += std::abs(w);
    scale[static_cast<std::size_t>(edge.second)] += std::abs(w);
  }
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    CAPTURE(v.idx());
    CHECK(std::abs(balance[static_cast<std::size_t>(v.idx())]) <= 1e-12 * scale[static_cast<std::size_t>(v.idx())]);
  }

  SECTION("the bounds come after the solve") {
    TriMesh graded = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 8, 5, true});
    LengthDensityOptions with_bounds = options;
    with_bounds.hgrad = 1.2;
    with_bounds.hmax = 0.22;
    compute_density(graded, with_bounds);
    std::vector<double> clamped = rho_of(mesh);
    for (double& r : clamped) r = std::min(r, 0.22);
    const std::vector<double> expected = graded_fixpoint(clamped, mesh_edges(graded), 1.2);
    check_gradation(graded, mesh_edges(graded), 1.2);
    for (VertexHandle v : graded.vertices()) CHECK(std::abs(graded.rho(v) - expected[static_cast<std::size_t>(v.idx())]) <= 1e-12);
  }
}

TEST_CASE("2D compute_density, Input: the mean edge lengths, then tag sizes and bounds", "[size]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 10, 6, true});
  jiggle_interior(mesh, 1.0 / 6.0, 0.2, 21u);
  const std::vector<double> mean = mean_edge_length(mesh);

  SECTION("alone") {
    LengthDensityOptions options;
    options.source = DensitySource::Input;
    CHECK(compute_density(mesh, options).n_unknowns == 0u);
    CHECK(mesh.has_rho());
    for (VertexHandle v : mesh.vertices())
      CHECK(std::abs(mesh.rho(v) - mean[static_cast<std::size_t>(v.idx())]) <= 1e-14 * mean[static_cast<std::size_t>(v.idx())]);
  }
  SECTION("with a tag size and hgrad") {
    LengthDensityOptions options;
    options.source = DensitySource::Input;
    options.tag_size = {{2, 0.01}};
    options.hgrad = 1.5;
    compute_density(mesh, options);
    std::vector<double> start = mean;
    for (VertexHandle v : mesh.vertices())
      if (mesh.point(v)[0] == 2.0) start[static_cast<std::size_t>(v.idx())] = 0.01;
    const std::vector<double> expected = graded_fixpoint(start, mesh_edges(mesh), 1.5);
    check_gradation(mesh, mesh_edges(mesh), 1.5);
    for (VertexHandle v : mesh.vertices()) {
      CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v.idx())]) <= 1e-12);
      if (mesh.point(v)[0] == 2.0) CHECK(mesh.rho(v) == 0.01);
    }
  }
}

TEST_CASE("2D compute_density, Carried: the mesh's own rho, then tag sizes and bounds", "[size]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 8, 8, true});
  const auto carried = [](const Vec3& p) { return 0.08 + 0.3 * p[0] * p[1]; };
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, carried(mesh.point(v)));

  SECTION("a mesh without rho is a bug of the caller") {
    mesh.set_has_rho(false);
    LengthDensityOptions options;
    options.source = DensitySource::Carried;
    CHECK_THROWS_AS(compute_density(mesh, options), InternalError);
  }
  mesh.set_has_rho(true);
  SECTION("kept as it is") {
    LengthDensityOptions options;
    options.source = DensitySource::Carried;
    CHECK(compute_density(mesh, options).n_unknowns == 0u);
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == carried(mesh.point(v)));
  }
  SECTION("tag sizes, hmin and hgrad on top") {
    LengthDensityOptions options;
    options.source = DensitySource::Carried;
    options.tag_size = {{1, 0.02}};
    options.hmin = 0.1;
    options.hgrad = 1.25;
    compute_density(mesh, options);
    std::vector<double> start(mesh.n_vertices());
    for (VertexHandle v : mesh.vertices())
      start[static_cast<std::size_t>(v.idx())] = std::max(mesh.point(v)[0] == 0.0 ? 0.02 : carried(mesh.point(v)), 0.1);
    const std::vector<double> expected = graded_fixpoint(start, mesh_edges(mesh), 1.25);
    check_gradation(mesh, mesh_edges(mesh), 1.25);
    for (VertexHandle v : mesh.vertices()) {
      CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v.idx())]) <= 1e-12);
      CHECK(mesh.rho(v) <= std::max(carried(mesh.point(v)), 0.1));
    }
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 0.5)) == 0.1);  // the tag size 0.02 raised to hmin
  }
}

TEST_CASE("validate_density_options refuses impossible size controls", "[size]") {
  FloatingPointTrap trap;
  const auto with = [](auto change) {
    LengthDensityOptions options;
    change(options);
    return options;
  };
  CHECK_NOTHROW(validate_density_options(LengthDensityOptions{}));
  CHECK_NOTHROW(validate_density_options(with([](LengthDensityOptions& o) { o.hgrad = 0.0; })));
  CHECK_NOTHROW(validate_density_options(with([](LengthDensityOptions& o) { o.hgrad = 1.3; })));
  CHECK_NOTHROW(validate_density_options(with([](LengthDensityOptions& o) {
    o.hmin = 0.1;
    o.hmax = 0.1;
    o.tag_size = {{3, 0.05}};
  })));
  CHECK_NOTHROW(validate_density_options(with([](LengthDensityOptions& o) {
    o.source = DensitySource::Uniform;
    o.uniform_length = 0.2;
  })));

  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) { o.hmin = -0.1; })), std::invalid_argument,
                       Catch::Message("hmin must be >= 0 and finite, not -0.1"));
  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) {
                         o.hmin = 0.5;
                         o.hmax = 0.2;
                       })),
                       std::invalid_argument, Catch::Message("hmax 0.2 is below hmin 0.5"));
  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) { o.hgrad = 0.5; })), std::invalid_argument,
                       Catch::Message("hgrad must be above 1 (or 0 for none), not 0.5"));
  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) { o.hgrad = 1.0; })), std::invalid_argument,
                       Catch::Message("hgrad must be above 1 (or 0 for none), not 1"));
  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) { o.tag_size = {{3, 0.0}}; })), std::invalid_argument,
                       Catch::Message("the size of tag 3 must be positive and finite, not 0"));
  CHECK_THROWS_MATCHES(validate_density_options(with([](LengthDensityOptions& o) {
                         o.source = DensitySource::Uniform;
                         o.uniform_length = 0.0;
                       })),
                       std::invalid_argument, Catch::Message("the uniform size must be positive and finite, not 0"));
  {
    const NonFiniteInput nan;
    const double not_a_number = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(validate_density_options(with([&](LengthDensityOptions& o) { o.tag_size = {{7, not_a_number}}; })),
                      Catch::Contains("the size of tag 7 must be positive and finite"));
    CHECK_THROWS_AS(validate_density_options(with([&](LengthDensityOptions& o) { o.hgrad = not_a_number; })), std::invalid_argument);
  }
}

TEST_CASE("the size guard: the estimate is within 1.5x of refine's count, and a refusal inserts nothing", "[sizes][guard]") {
  FloatingPointTrap trap;
  // gmsh's inclusion in a plate (tests/data/core2d/inclusion.msh) refined to uniform sizes: the
  // estimate (common/length_density.h) taken on the rho stage's result against what refine makes.
  for (double h : {0.05, 0.02}) {
    TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
    set_uniform_density(mesh, h);
    const double estimate = estimated_elements(mesh);
    PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = h;
    Pipeline<TriMesh> pipeline(mesh, options);
    pipeline.run();
    INFO("h " << h << ": estimate " << estimate << ", refine " << mesh.n_faces());
    CHECK(estimate > static_cast<double>(mesh.n_faces()) / 1.5);
    CHECK(estimate < static_cast<double>(mesh.n_faces()) * 1.5);
  }
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  const std::size_t n0 = mesh.n_faces();
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 1e-4;  // about 5e8 triangles
  options.max_elements = 1e6;
  OperationCounter counter;
  Pipeline<TriMesh> pipeline(mesh, options, &counter);
  CHECK_THROWS_AS(pipeline.run(), RequestError);
  CHECK(counter.applied(OperationKind::Insertion) == 0);
  CHECK(counter.applied(OperationKind::BoundarySplit) == 0);
  CHECK(mesh.n_faces() <= n0);  // the first swap pass may have run; nothing was inserted
}
