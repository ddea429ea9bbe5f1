// The length density function rho (paper section 3): boundary means, the P1 Laplace interior, and the
// uniform, analytic and field sources.
#include "common/error.h"
#include "core2d/length_density.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include "core2d/tri_mesh_editor.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/jiggle_2d.h"

#include <cfenv>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;
using evomesh_test::jiggle_interior;

namespace {

using evomesh_test::FloatingPointTrap;
using evomesh_test::NonFiniteInput;

const LaplaceSolver kSolvers[] = {LaplaceSolver::Auto, LaplaceSolver::SparseCholesky,
                                  LaplaceSolver::ConjugateGradientIncompleteCholesky,
                                  LaplaceSolver::ConjugateGradientDiagonal,
                                  LaplaceSolver::ConjugateGradientMultigrid};

LaplaceOptions tight(LaplaceSolver solver) {
  LaplaceOptions o;
  o.solver = solver;
  o.tolerance = 1e-14;
  return o;
}


double linear(const Vec3& p) { return 1.0 + 0.5 * p[0] - 0.25 * p[1]; }

}  // namespace

TEST_CASE("constant boundary spacing gives a constant rho", "[length_density]") {
  FloatingPointTrap trap;
  for (LaplaceSolver solver : kSolvers) {
    CAPTURE(to_string(solver));
    TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 20, 10, true});
    const LaplaceReport report = compute_boundary_density(mesh, tight(solver));
    CHECK(mesh.has_rho());
    CHECK(report.converged);
    CHECK(report.n_unknowns == 19u * 9u);
    CHECK(report.n_clamped == 0u);
    for (VertexHandle v : mesh.vertices()) CHECK(std::abs(mesh.rho(v) - 0.1) <= 1e-12);
  }
}

TEST_CASE("boundary vertices get the mean of their boundary edges", "[length_density]") {
  FloatingPointTrap trap;
  // [0,2]x[0,1] with 4 x 5 cells: horizontal boundary edges 0.5, vertical ones 0.2.
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 2.0, 1.0, 4, 5, true});
  const LaplaceReport report = compute_boundary_density(mesh);
  CHECK(report.n_unknowns == 3u * 4u);
  CHECK(report.solver == LaplaceSolver::SparseCholesky);
  for (VertexHandle v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    const bool on_x = p[0] == 0.0 || p[0] == 2.0;
    const bool on_y = p[1] == 0.0 || p[1] == 1.0;
    CAPTURE(p[0], p[1]);
    if (on_x && on_y) CHECK(mesh.rho(v) == Approx(0.35).margin(1e-15));
    else if (on_x) CHECK(mesh.rho(v) == Approx(0.2).margin(1e-15));
    else if (on_y) CHECK(mesh.rho(v) == Approx(0.5).margin(1e-15));
    else {
      CHECK(mesh.rho(v) >= 0.2);
      CHECK(mesh.rho(v) <= 0.5);
    }
  }
}

TEST_CASE("P1 Laplace reproduces linear Dirichlet data", "[length_density]") {
  FloatingPointTrap trap;
  for (bool alternate : {true, false})
    for (LaplaceSolver solver : kSolvers) {
      CAPTURE(alternate, to_string(solver));
      TriMesh mesh = make_rectangle_mesh(RectangleOptions{-1.0, 0.0, 1.0, 1.5, 16, 12, alternate});
      jiggle_interior(mesh, 0.125, 0.2, 7u);
      for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, mesh.is_boundary(v) ? linear(mesh.point(v)) : 0.0);
      const LaplaceReport report = solve_laplace_interior(mesh, tight(solver));
      CHECK(report.converged);
      CHECK(report.n_unknowns == 15u * 11u);
      CHECK(report.residual < 1e-12);
      for (VertexHandle v : mesh.vertices()) CHECK(std::abs(mesh.rho(v) - linear(mesh.point(v))) <= 1e-10);
    }
}

TEST_CASE("the interior solution is clamped to the boundary range", "[length_density]") {
  FloatingPointTrap trap;
  // One interior vertex p; the angles at q0 and q2 opposite the edge p-q1 are nearly flat, so its
  // cotangent weight is negative and the low value at q1 pushes p above every boundary value:
  //
  //        q3                       rho = 1 on the boundary but 0.1 at q1
  //          \        q2
  //           \  p ---------- q1
  //           /        q0
  //        q4
  MeshData d;
  d.dim = 2;
  d.source = "dart";
  d.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.1, 0}, {-1, 1, 0}, {-1, -1, 0}, {0.5, -0.1, 0}};
  d.elements = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0, 5, 1};
  d.facets = {1, 2, 2, 3, 3, 4, 4, 5, 5, 1};
  d.facet_tags = {1, 1, 1, 1, 1};
  std::vector<std::string> warnings;
  TriMesh mesh = TriMesh::from_data(d, warnings);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, v.idx() == 1 ? 0.1 : 1.0);
  const LaplaceReport report = solve_laplace_interior(mesh);
  CHECK(report.n_unknowns == 1u);
  CHECK(report.n_clamped == 1u);
  CHECK(mesh.rho(mesh.vertex_handle(0)) == 1.0);
}

TEST_CASE("a mesh without interior vertices only gets the boundary means", "[length_density]") {
  FloatingPointTrap trap;
  // Horizontal edges 1, vertical ones 0.5: corners 0.75, the others 1.
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 3.0, 0.5, 3, 1, true});
  const LaplaceReport report = compute_boundary_density(mesh);
  CHECK(report.n_unknowns == 0u);
  CHECK(report.iterations == 0);
  CHECK(mesh.has_rho());
  for (VertexHandle v : mesh.vertices()) {
    const double x = mesh.point(v)[0];
    CHECK(mesh.rho(v) == Approx(x == 0.0 || x == 3.0 ? 0.75 : 1.0).margin(1e-15));
  }
}

TEST_CASE("deleted faces open a hole whose edges are boundary edges", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 6, 6, true});
  // The face containing (0.45, 0.45), an interior one.
  const Vec3 target(0.45, 0.45, 0.0);
  FaceHandle hole = *mesh.faces_begin();
  for (FaceHandle f : mesh.faces())
    if ((mesh.calc_face_centroid(f) - target).norm() < (mesh.calc_face_centroid(hole) - target).norm()) hole = f;
  // Through the editor door (core2d/tri_mesh_editor.h): no operator of the core deletes a lone face
  // and leaves it uncompacted, with untagged hole edges; this test builds that state on purpose.
  TriMeshEditor(mesh).delete_face(hole, false);
  const LaplaceReport report = compute_boundary_density(mesh);
  CHECK(report.n_unknowns == 5u * 5u - 3u);
  for (HalfedgeHandle h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || mesh.status(h).deleted()) continue;
    const VertexHandle v = mesh.to_vertex_handle(h);
    const Vec3& p = mesh.point(v);
    if (p[0] == 0.0 || p[0] == 1.0 || p[1] == 0.0 || p[1] == 1.0) continue;
    // A hole vertex: the mean of its two hole edges.
    const HalfedgeHandle next = mesh.next_halfedge_handle(h);
    const double expected = 0.5 * (mesh.calc_edge_length(h) + mesh.calc_edge_length(next));
    CHECK(mesh.rho(v) == Approx(expected).margin(1e-15));
  }
  for (VertexHandle v : mesh.vertices()) {
    CHECK(mesh.rho(v) >= 1.0 / 6.0 - 1e-15);
    CHECK(mesh.rho(v) <= std::sqrt(2.0) / 6.0 + 1e-15);
  }
}

TEST_CASE("the current rho is the CG initial guess", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 3.0, 1.0, 60, 40, true});
  LaplaceOptions options;
  options.solver = LaplaceSolver::ConjugateGradientIncompleteCholesky;
  const LaplaceReport cold = compute_boundary_density(mesh, options);
  const LaplaceReport warm = compute_boundary_density(mesh, options);
  CHECK(cold.converged);
  CHECK(warm.converged);
  CHECK(cold.iterations > 0);
  CHECK(warm.iterations < cold.iterations);
}

TEST_CASE("CG with the multigrid V-cycle agrees with the direct solve on a multilevel problem", "[length_density]") {
  FloatingPointTrap trap;
  // 240 x 80 cells, jiggled: 18881 unknowns, two levels of aggregation before the coarse LDLT;
  // boundary spacing 0.0125 on the long sides and 0.0075 on the short ones: a graded rho.
  TriMesh direct = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 3.0, 0.6, 240, 80, true});
  jiggle_interior(direct, 0.0075, 0.2, 7);
  TriMesh multigrid = direct;
  const LaplaceReport exact = compute_boundary_density(direct, tight(LaplaceSolver::SparseCholesky));
  LaplaceOptions options;
  options.solver = LaplaceSolver::ConjugateGradientMultigrid;
  options.tolerance = 1e-12;
  const LaplaceReport cold = compute_boundary_density(multigrid, options);
  REQUIRE(exact.n_unknowns == 239u * 79u);
  CHECK(cold.solver == LaplaceSolver::ConjugateGradientMultigrid);
  CHECK(cold.converged);
  CHECK(cold.residual <= 1e-12);
  CHECK(cold.iterations > 1);
  CHECK(cold.iterations <= 30);  // measured 17; CG with the diagonal needs hundreds here
  double worst = 0.0;
  for (VertexHandle v : direct.vertices()) worst = std::max(worst, std::abs(direct.rho(v) - multigrid.rho(v)));
  CHECK(worst < 1e-9);
  // The solution as the initial guess: converged at once.
  const LaplaceReport warm = compute_boundary_density(multigrid, options);
  CHECK(warm.converged);
  CHECK(warm.iterations < cold.iterations);
}

TEST_CASE("uniform density", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 3, 3, true});
  set_uniform_density(mesh, 0.25);
  CHECK(mesh.has_rho());
  for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 0.25);
  CHECK_THROWS_AS(set_uniform_density(mesh, 0.0), InternalError);
  CHECK_THROWS_AS(set_uniform_density(mesh, -1.0), InternalError);
  CHECK_THROWS_AS(set_uniform_density(mesh, std::numeric_limits<double>::infinity()), InternalError);
}

TEST_CASE("analytic density", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, true});
  set_density(mesh, [](const Point3& p) { return 0.1 + p[0] * p[1]; });
  CHECK(mesh.has_rho());
  for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 0.1 + mesh.point(v)[0] * mesh.point(v)[1]);

  SECTION("a non-positive value is refused, naming the point, and the mesh is unchanged") {
    try {
      set_density(mesh, [](const Point3& p) { return p[0] == 0.75 && p[1] == 0.5 ? -2.0 : 1.0; });
      FAIL("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains("(0.75, 0.5)") && Catch::Contains("-2"));
    }
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 0.1 + mesh.point(v)[0] * mesh.point(v)[1]);
  }
  SECTION("so is a non-finite one") {
    const NonFiniteInput nan_and_infinity;
    CHECK_THROWS_AS(set_density(mesh, [](const Point3&) { return std::numeric_limits<double>::quiet_NaN(); }),
                    std::invalid_argument);
    CHECK_THROWS_AS(set_density(mesh, [](const Point3&) { return std::numeric_limits<double>::infinity(); }),
                    std::invalid_argument);
  }
}

TEST_CASE("density from a scalar field", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, true});
  const int size = mesh.add_field(FieldInfo{"size", 1, TransferRule::Interpolate});
  mesh.add_field(FieldInfo{"velocity", 2, TransferRule::MoveWithVertex});
  for (VertexHandle v : mesh.vertices()) mesh.field(v, size)[0] = 0.2 + mesh.point(v)[0];
  set_density_from_field(mesh, "size");
  CHECK(mesh.has_rho());
  for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 0.2 + mesh.point(v)[0]);

  SECTION("a missing or vector field is refused") {
    try {
      set_density_from_field(mesh, "nope");
      FAIL("no exception");
    } catch (const InputError& e) {
      CHECK(e.problem() == "no scalar field 'nope' (fields: size (1), velocity (2), and rho)");
    }
    CHECK_THROWS_WITH(set_density_from_field(mesh, "velocity"), Catch::Contains("no scalar field 'velocity'"));
  }
  SECTION("a non-positive value is refused, naming the vertex, and the mesh is unchanged") {
    const VertexHandle bad = mesh.vertex_handle(7);
    mesh.field(bad, size)[0] = 0.0;
    try {
      set_density_from_field(mesh, "size");
      FAIL("no exception");
    } catch (const InputError& e) {
      CHECK_THAT(e.problem(), Catch::Contains("vertex " + std::to_string(mesh.id(bad))));
    }
    for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == 0.2 + mesh.point(v)[0]);
  }
}

TEST_CASE("compute_density dispatches on the source", "[length_density]") {
  FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh(RectangleOptions{0.0, 0.0, 1.0, 1.0, 4, 4, true});
  LengthDensityOptions options;
  options.source = DensitySource::Uniform;
  options.uniform_length = 0.3;
  CHECK(compute_density(mesh, options).n_unknowns == 0u);
  CHECK(mesh.rho(mesh.vertex_handle(0)) == 0.3);

  options.source = DensitySource::Analytic;
  options.analytic = [](const Point3& p) { return 1.0 + p[1]; };
  compute_density(mesh, options);
  CHECK(mesh.rho(mesh.vertex_handle(24)) == 2.0);

  options.source = DensitySource::Field;
  options.field_name = "missing";
  CHECK_THROWS_AS(compute_density(mesh, options), InputError);

  options.source = DensitySource::Boundary;
  const LaplaceReport report = compute_density(mesh, options);
  CHECK(report.n_unknowns == 9u);
  for (VertexHandle v : mesh.vertices()) CHECK(mesh.rho(v) == Approx(0.25).margin(1e-12));
}
