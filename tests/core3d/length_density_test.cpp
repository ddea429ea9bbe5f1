// The length density function rho on tetrahedra (paper section 3): boundary means on the boundary
// surface, the P1 Laplace interior, and the uniform, analytic and field sources.
#include "common/error.h"
#include "core3d/box_mesh.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/jiggle_3d.h"

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;
using evomesh_test::jiggle_interior;
using evomesh_test::on_boundary;

namespace {

using evomesh_test::FloatingPointTrap;
using evomesh_test::NonFiniteInput;

const LaplaceSolver kSolvers[] = {LaplaceSolver::Auto, LaplaceSolver::SparseCholesky,
                                  LaplaceSolver::ConjugateGradientIncompleteCholesky,
                                  LaplaceSolver::ConjugateGradientDiagonal};

LaplaceOptions tight(LaplaceSolver solver) {
  LaplaceOptions o;
  o.solver = solver;
  o.tolerance = 1e-14;
  return o;
}



double linear(const Point3& p) { return 1.0 + 0.5 * p[0] - 0.25 * p[1] + 0.125 * p[2]; }

}  // namespace

TEST_CASE("3D: constant Dirichlet data gives a constant rho", "[length_density]") {
  FloatingPointTrap trap;
  for (LaplaceSolver solver : kSolvers) {
    CAPTURE(to_string(solver));
    TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 8, 4, 4});
    const std::vector<bool> boundary = on_boundary(mesh);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      mesh.set_rho(v, boundary[static_cast<std::size_t>(v)] ? 0.3 : 0.0);
    const LaplaceReport report = solve_laplace_interior(mesh, tight(solver));
    CHECK(mesh.has_rho());
    CHECK(report.converged);
    CHECK(report.n_unknowns == 7u * 3u * 3u);
    CHECK(report.n_clamped == 0u);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(std::abs(mesh.rho(v) - 0.3) <= 1e-12);
  }
}

TEST_CASE("3D: P1 Laplace reproduces linear Dirichlet data", "[length_density]") {
  FloatingPointTrap trap;
  for (LaplaceSolver solver : kSolvers) {
    CAPTURE(to_string(solver));
    TetMesh mesh = make_box_mesh(BoxOptions{-1, 0, 0, 1, 1, 1.5, 8, 4, 6});
    jiggle_interior(mesh, 0.25, 0.1, 11u);
    const std::vector<bool> boundary = on_boundary(mesh);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      mesh.set_rho(v, boundary[static_cast<std::size_t>(v)] ? linear(mesh.point(v)) : 0.0);
    const LaplaceReport report = solve_laplace_interior(mesh, tight(solver));
    CHECK(report.converged);
    CHECK(report.n_unknowns == 7u * 3u * 5u);
    CHECK(report.residual < 1e-12);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      CHECK(std::abs(mesh.rho(v) - linear(mesh.point(v))) <= 1e-10);
  }
}

TEST_CASE("3D: boundary vertices get the mean of their boundary surface edges", "[length_density]") {
  FloatingPointTrap trap;
  // Unit box, 2 cells a side (h = 0.5). Kuhn's subdivision splits every boundary square along the
  // diagonal from its lowest corner, so the corner (0,0,0) has 3 axis edges and 3 diagonals on the
  // surface and the corner (1,0,0) 3 axis edges and 1 diagonal (on the side x = 1).
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  const LaplaceReport report = compute_boundary_density(mesh);
  CHECK(report.n_unknowns == 1u);
  const double h = 0.5, diagonal = 0.5 * std::sqrt(2.0);
  CHECK(mesh.point(0) == Point3{0, 0, 0});
  CHECK(mesh.rho(0) == Approx((3 * h + 3 * diagonal) / 6).margin(1e-15));
  CHECK(mesh.point(2) == Point3{1, 0, 0});
  CHECK(mesh.rho(2) == Approx((3 * h + diagonal) / 4).margin(1e-15));
  // The centre of the side z = 0, (0.5, 0.5, 0): 4 axis edges and 2 diagonals.
  CHECK(mesh.point(4) == Point3{0.5, 0.5, 0});
  CHECK(mesh.rho(4) == Approx((4 * h + 2 * diagonal) / 6).margin(1e-15));
  // The centre of the box is the only unknown, within the boundary range.
  CHECK(mesh.point(13) == Point3{0.5, 0.5, 0.5});
  double low = 1e300, high = -1e300;
  for (int v = 0; v < 27; ++v)
    if (v != 13) {
      low = std::min(low, mesh.rho(v));
      high = std::max(high, mesh.rho(v));
    }
  CHECK(mesh.rho(13) >= low);
  CHECK(mesh.rho(13) <= high);
}

TEST_CASE("3D: a box without interior vertices only gets the boundary means", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 1, 1, 1});
  const LaplaceReport report = compute_boundary_density(mesh);
  CHECK(report.n_unknowns == 0u);
  CHECK(mesh.has_rho());
  for (int v = 0; v < 8; ++v) CHECK(mesh.rho(v) >= 1.0);
}

TEST_CASE("3D: the boundary density solve and the warm start", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 3, 1, 1, 24, 6, 6});
  LaplaceOptions options;
  options.solver = LaplaceSolver::ConjugateGradientIncompleteCholesky;
  const LaplaceReport cold = compute_boundary_density(mesh, options);
  CHECK(cold.converged);
  CHECK(cold.iterations > 0);
  TetMesh direct_mesh = make_box_mesh(BoxOptions{0, 0, 0, 3, 1, 1, 24, 6, 6});
  compute_boundary_density(direct_mesh, tight(LaplaceSolver::SparseCholesky));
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    CHECK(mesh.rho(v) == Approx(direct_mesh.rho(v)).epsilon(1e-7));
  const LaplaceReport warm = compute_boundary_density(mesh, options);
  CHECK(warm.iterations < cold.iterations);
}

TEST_CASE("3D: uniform density", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  set_uniform_density(mesh, 0.25);
  CHECK(mesh.has_rho());
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == 0.25);
  CHECK_THROWS_AS(set_uniform_density(mesh, 0.0), InternalError);
  CHECK_THROWS_AS(set_uniform_density(mesh, -std::numeric_limits<double>::infinity()), InternalError);
}

TEST_CASE("3D: analytic density", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  auto expected = [](const Point3& p) { return 0.1 + p[0] + p[1] * p[2]; };
  set_density(mesh, expected);
  CHECK(mesh.has_rho());
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == expected(mesh.point(v)));

  try {
    set_density(mesh, [](const Point3& p) { return p == Point3{0.5, 1, 0} ? -3.0 : 1.0; });
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK_THAT(e.what(), Catch::Contains("(0.5, 1, 0)") && Catch::Contains("-3"));
  }
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == expected(mesh.point(v)));
  const NonFiniteInput nan_rho;
  CHECK_THROWS_AS(set_density(mesh, [](const Point3&) { return std::numeric_limits<double>::quiet_NaN(); }),
                  std::invalid_argument);
}

TEST_CASE("3D: density from a scalar field", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  const int size = mesh.add_field(FieldInfo{"size", 1, TransferRule::Interpolate});
  mesh.add_field(FieldInfo{"displacement", 3, TransferRule::MoveWithVertex});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, size, 0) = 0.2 + mesh.point(v)[2];
  set_density_from_field(mesh, "size");
  CHECK(mesh.has_rho());
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == 0.2 + mesh.point(v)[2]);

  try {
    set_density_from_field(mesh, "nope");
    FAIL("no exception");
  } catch (const InputError& e) {
    CHECK(e.problem() == "no scalar field 'nope' (fields: size (1), displacement (3), and rho)");
  }
  CHECK_THROWS_WITH(set_density_from_field(mesh, "displacement"), Catch::Contains("no scalar field 'displacement'"));

  mesh.field(5, size, 0) = -1.0;
  try {
    set_density_from_field(mesh, "size");
    FAIL("no exception");
  } catch (const InputError& e) {
    CHECK_THAT(e.problem(), Catch::Contains("vertex " + std::to_string(mesh.id(5))));
  }
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == 0.2 + mesh.point(v)[2]);
}

TEST_CASE("3D: compute_density dispatches on the source", "[length_density]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  LengthDensityOptions options;
  options.source = DensitySource::Uniform;
  options.uniform_length = 0.3;
  CHECK(compute_density(mesh, options).n_unknowns == 0u);
  CHECK(mesh.rho(0) == 0.3);
  options.source = DensitySource::Analytic;
  options.analytic = [](const Point3& p) { return 1.0 + p[2]; };
  compute_density(mesh, options);
  CHECK(mesh.rho(26) == 2.0);
  options.source = DensitySource::Field;
  options.field_name = "missing";
  CHECK_THROWS_AS(compute_density(mesh, options), InputError);
  options.source = DensitySource::Boundary;
  CHECK(compute_density(mesh, options).n_unknowns == 1u);
}
