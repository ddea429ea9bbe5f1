// The size controls of common/length_density.h on tetrahedra: rho from the input's own grading
// (set_input_density, the mean edge over MeshTraits<TetMesh>::kMeanEdgePerRho), per-tag sizes,
// hmin / hmax / hgrad, and the Input, Carried and Boundary + tag_size sources of compute_density.
// Every expectation is computed here again, from the tetrahedra's own edges, not from
// detail::unique_edges.
#include "common/error.h"
#include "core3d/box_mesh.h"
#include "core3d/length_density.h"
#include "core3d/mesh_traits.h"
#include "core3d/tet_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/gradation_reference.h"
#include "tests/support/jiggle_3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

using evomesh_test::FloatingPointTrap;
using evomesh_test::Edge;
using evomesh_test::graded_fixpoint;
using evomesh_test::graph_distance;
using evomesh_test::check_gradation;
using evomesh_test::jiggle_interior;
using evomesh_test::on_boundary;

double distance(const TetMesh& mesh, int a, int b) {
  const Point3& p = mesh.point(a);
  const Point3& q = mesh.point(b);
  const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Every edge of a live tetrahedron once, from the six vertex pairs of each.
std::vector<Edge> mesh_edges(const TetMesh& mesh) {
  std::set<std::pair<int, int>> pairs;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const std::array<int, 4>& v = mesh.tet(t);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) pairs.insert({std::min(v[i], v[j]), std::max(v[i], v[j])});
  }
  std::vector<Edge> edges;
  for (const auto& [a, b] : pairs) edges.push_back({a, b, distance(mesh, a, b)});
  return edges;
}

// The mean length of the edges at each vertex (0 where there is none).
std::vector<double> mean_length(std::size_t n, const std::vector<Edge>& edges) {
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const Edge& e : edges)
    for (int v : {e.a, e.b}) {
      sum[static_cast<std::size_t>(v)] += e.length;
      ++count[static_cast<std::size_t>(v)];
    }
  for (std::size_t v = 0; v < n; ++v)
    if (count[v] > 0) sum[v] /= count[v];
  return sum;
}

// The edges of the boundary triangles, each once.
std::vector<Edge> boundary_edges(const TetMesh& mesh) {
  std::set<std::pair<int, int>> pairs;
  for (const BoundaryFace& f : mesh.boundary_faces())
    for (int i = 0; i < 3; ++i) {
      const int a = f.v[static_cast<std::size_t>(i)], b = f.v[static_cast<std::size_t>((i + 1) % 3)];
      pairs.insert({std::min(a, b), std::max(a, b)});
    }
  std::vector<Edge> edges;
  for (const auto& [a, b] : pairs) edges.push_back({a, b, distance(mesh, a, b)});
  return edges;
}

std::vector<double> rho_of(const TetMesh& mesh) {
  std::vector<double> rho(mesh.n_vertices());
  for (std::size_t v = 0; v < rho.size(); ++v) rho[v] = mesh.rho(static_cast<int>(v));
  return rho;
}

int vertex_at(const TetMesh& mesh, double x, double y, double z) {
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3& p = mesh.point(v);
    if (std::abs(p[0] - x) < 1e-12 && std::abs(p[1] - y) < 1e-12 && std::abs(p[2] - z) < 1e-12) return v;
  }
  FAIL("no vertex at (" << x << ", " << y << ", " << z << ")");
  return -1;
}





}  // namespace

TEST_CASE("3D input density: the mean length of each vertex's distinct edges over kMeanEdgePerRho", "[size]") {
  FloatingPointTrap trap;
  STATIC_REQUIRE(MeshTraits<TetMesh>::kMeanEdgePerRho > 0.5 && MeshTraits<TetMesh>::kMeanEdgePerRho < 1.0);
  const double k = MeshTraits<TetMesh>::kMeanEdgePerRho;

  SECTION("Kuhn cubes of side h: 14 edges inside, 7 or 4 at the corners") {
    // Each cube is cut along its diagonal from its lowest corner (i, j, k) to (i+1, j+1, k+1); the
    // face diagonals rise the same way.
    const double h = 0.25, s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);
    TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 4, 4, 4});
    set_input_density(mesh);
    CHECK(mesh.has_rho());
    CHECK(mesh.rho(vertex_at(mesh, 0.5, 0.5, 0.5)) == Approx((6 * h + 6 * h * s2 + 2 * h * s3) / 14 / k).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.25, 0.75, 0.5)) == Approx((6 * h + 6 * h * s2 + 2 * h * s3) / 14 / k).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 0.0, 0.0)) == Approx((3 * h + 3 * h * s2 + h * s3) / 7 / k).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 1.0, 1.0, 1.0)) == Approx((3 * h + 3 * h * s2 + h * s3) / 7 / k).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 1.0, 0.0, 0.0)) == Approx((3 * h + h * s2) / 4 / k).epsilon(1e-14));
    CHECK(mesh.rho(vertex_at(mesh, 0.0, 1.0, 1.0)) == Approx((3 * h + h * s2) / 4 / k).epsilon(1e-14));
  }
  SECTION("an unstructured box: every vertex against the mean over the tetrahedra's edges") {
    TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 5, 3, 2});
    jiggle_interior(mesh, 1.0 / 3.0, 0.1, 13u);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, -1.0);
    set_input_density(mesh);
    const std::vector<double> mean = mean_length(mesh.n_vertices(), mesh_edges(mesh));
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
      CAPTURE(v);
      const double expected = mean[static_cast<std::size_t>(v)] / k;
      CHECK(std::abs(mesh.rho(v) - expected) <= 1e-14 * expected);
    }
  }
}

TEST_CASE("3D unique_edges: every edge of a live tetrahedron once, (a < b), sorted", "[size]") {
  FloatingPointTrap trap;
  const int nx = 4, ny = 3, nz = 2;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, nx, ny, nz});
  std::vector<std::pair<int, int>> expected;
  for (const Edge& e : mesh_edges(mesh)) expected.emplace_back(e.a, e.b);
  const std::vector<std::pair<int, int>> edges = detail::unique_edges(mesh);
  // Kuhn: the cube edges, one diagonal per cube face and one per cube.
  const int axis = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz;
  const int face = nx * ny * (nz + 1) + nx * (ny + 1) * nz + (nx + 1) * ny * nz;
  CHECK(edges.size() == static_cast<std::size_t>(axis + face + nx * ny * nz));
  CHECK(edges == expected);
}

TEST_CASE("3D hgrad: the largest rho below the input that satisfies the bound on every edge", "[size]") {
  FloatingPointTrap trap;
  const double hgrad = 1.4;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1.2, 1, 0.8, 6, 5, 4});
  jiggle_interior(mesh, 0.2, 0.1, 17u);
  std::mt19937 random(23u);
  std::uniform_real_distribution<double> value(0.02, 0.6);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, value(random));
  mesh.set_has_rho(true);
  const std::vector<double> before = rho_of(mesh);
  std::vector<bool> lowered;
  const std::vector<double> expected = graded_fixpoint(before, mesh_edges(mesh), hgrad, &lowered);

  LengthDensityOptions options;
  options.hgrad = hgrad;
  apply_size_bounds(mesh, options);

  check_gradation(mesh, mesh_edges(mesh), hgrad);
  std::size_t n_kept = 0, n_lowered = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const std::size_t i = static_cast<std::size_t>(v);
    CAPTURE(v, before[i], expected[i]);
    CHECK(mesh.rho(v) <= before[i]);
    CHECK(std::abs(mesh.rho(v) - expected[i]) <= 1e-12);
    if (lowered[i]) {
      ++n_lowered;
    } else {
      ++n_kept;
      CHECK(mesh.rho(v) == before[i]);
    }
  }
  CHECK(n_kept > 0);
  CHECK(n_lowered > 0);
}

TEST_CASE("3D hgrad: a single small value grows by (G - 1) times the graph distance", "[size]") {
  FloatingPointTrap trap;
  const double hgrad = 2.0, small = 0.01;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 8, 4, 4});
  jiggle_interior(mesh, 0.25, 0.1, 29u);
  const int source = vertex_at(mesh, 0.0, 0.5, 0.5);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, v == source ? small : 1.0);
  const std::vector<double> d = graph_distance(mesh.n_vertices(), mesh_edges(mesh), source);

  LengthDensityOptions options;
  options.hgrad = hgrad;
  apply_size_bounds(mesh, options);

  check_gradation(mesh, mesh_edges(mesh), hgrad);
  std::size_t n_unchanged = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const double reach = small + (hgrad - 1.0) * d[static_cast<std::size_t>(v)];
    CAPTURE(v, d[static_cast<std::size_t>(v)]);
    CHECK(std::abs(mesh.rho(v) - std::min(1.0, reach)) <= 1e-12);
    if (reach > 1.0 + 1e-9) {
      CHECK(mesh.rho(v) == 1.0);
      ++n_unchanged;
    }
  }
  CHECK(mesh.rho(source) == small);
  CHECK(n_unchanged > 0);
}

TEST_CASE("3D hmin and hmax clamp exactly", "[size]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 4, 4, 4});
  const auto original = [](const Point3& p) { return 0.05 + p[0] + 0.5 * p[1] * p[2]; };
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, original(mesh.point(v)));
  mesh.set_has_rho(true);
  LengthDensityOptions options;
  options.hmin = 0.2;
  options.hmax = 0.9;
  apply_size_bounds(mesh, options);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == std::clamp(original(mesh.point(v)), 0.2, 0.9));
}

TEST_CASE("3D tag sizes: exactly the vertices of the boundary faces of a sized tag", "[size]") {
  FloatingPointTrap trap;
  // Tags 1 at x = 0, 2 at x = 1, 3 on the four other sides.
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 3, 3, 3});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, 1.0);
  const std::vector<std::uint8_t> set = apply_tag_sizes(mesh, {{2, 0.05}, {3, 0.1}});
  REQUIRE(set.size() == mesh.n_vertices());
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3& p = mesh.point(v);
    CAPTURE(p[0], p[1], p[2]);
    double expected = 1.0;
    if (p[0] == 1.0) expected = 0.05;  // its edges with the walls included
    else if (p[1] == 0.0 || p[1] == 1.0 || p[2] == 0.0 || p[2] == 1.0) expected = 0.1;
    CHECK(mesh.rho(v) == expected);
    CHECK(static_cast<bool>(set[static_cast<std::size_t>(v)]) == (expected != 1.0));
  }
}

TEST_CASE("3D compute_density, Boundary with tag_size: tag sizes and boundary means are the Dirichlet data", "[size]") {
  FloatingPointTrap trap;
  const BoxOptions box{0, 0, 0, 2, 1, 1, 8, 4, 4};
  TetMesh mesh = make_box_mesh(box);
  LengthDensityOptions options;
  options.source = DensitySource::Boundary;
  options.tag_size = {{1, 0.05}};
  options.laplace.tolerance = 1e-13;
  const LaplaceReport report = compute_density(mesh, options);
  CHECK(mesh.has_rho());
  CHECK(report.n_unknowns == 7u * 3u * 3u);
  CHECK(report.converged);
  CHECK(report.n_clamped == 0u);

  // The expected Dirichlet data, then the same Laplace solve on them alone.
  const std::vector<double> mean = mean_length(mesh.n_vertices(), boundary_edges(mesh));
  const std::vector<bool> boundary = on_boundary(mesh);
  TetMesh reference = make_box_mesh(box);
  double low = std::numeric_limits<double>::infinity(), high = 0.0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (!boundary[static_cast<std::size_t>(v)]) continue;
    const double expected = mesh.point(v)[0] == 0.0 ? 0.05 : mean[static_cast<std::size_t>(v)];
    CAPTURE(v, mesh.point(v)[0], mesh.point(v)[1], mesh.point(v)[2]);
    if (mesh.point(v)[0] == 0.0) CHECK(mesh.rho(v) == 0.05);
    else CHECK(std::abs(mesh.rho(v) - expected) <= 1e-15);
    reference.set_rho(v, expected);
    low = std::min(low, expected);
    high = std::max(high, expected);
  }
  solve_laplace_interior(reference, options.laplace);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (boundary[static_cast<std::size_t>(v)]) continue;
    CAPTURE(v);
    CHECK(mesh.rho(v) >= low);
    CHECK(mesh.rho(v) <= high);
    CHECK(std::abs(mesh.rho(v) - reference.rho(v)) <= 1e-10);
  }
}

TEST_CASE("3D compute_density, Input and Carried: then the bounds", "[size]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 5, 4, 3});
  jiggle_interior(mesh, 0.2, 0.1, 31u);
  const std::vector<Edge> edges = mesh_edges(mesh);
  const double k = MeshTraits<TetMesh>::kMeanEdgePerRho;

  SECTION("Input with hgrad") {
    LengthDensityOptions options;
    options.source = DensitySource::Input;
    options.tag_size = {{1, 0.02}};
    options.hgrad = 1.3;
    CHECK(compute_density(mesh, options).n_unknowns == 0u);
    std::vector<double> start = mean_length(mesh.n_vertices(), edges);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      start[static_cast<std::size_t>(v)] = mesh.point(v)[0] == 0.0 ? 0.02 : start[static_cast<std::size_t>(v)] / k;
    const std::vector<double> expected = graded_fixpoint(start, edges, 1.3);
    check_gradation(mesh, mesh_edges(mesh), 1.3);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v)]) <= 1e-12);
  }
  SECTION("Carried alone keeps the mesh's rho, with hmax and hgrad bounds it") {
    const auto carried = [](const Point3& p) { return 0.1 + 0.4 * p[0] * p[1] + 0.2 * p[2]; };
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, carried(mesh.point(v)));
    mesh.set_has_rho(true);
    LengthDensityOptions options;
    options.source = DensitySource::Carried;
    compute_density(mesh, options);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == carried(mesh.point(v)));

    options.hmax = 0.4;
    options.hgrad = 1.1;
    compute_density(mesh, options);
    std::vector<double> start(mesh.n_vertices());
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) start[static_cast<std::size_t>(v)] = std::min(carried(mesh.point(v)), 0.4);
    const std::vector<double> expected = graded_fixpoint(start, edges, 1.1);
    check_gradation(mesh, mesh_edges(mesh), 1.1);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(std::abs(mesh.rho(v) - expected[static_cast<std::size_t>(v)]) <= 1e-12);
  }
}
