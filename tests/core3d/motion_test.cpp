// 3D mesh movement (paper sections 6 and 8): the prescribed boundary displacement, the Jacobi,
// Laplace and elastic schemes on tetrahedra, and the movement stage with its deformation monitor.
#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/boundary_motion.h"
#include "core3d/boundary_surface.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/edge_swap.h"
#include "core3d/mesh_motion.h"
#include "core3d/enrichment.h"
#include "core3d/face_swap.h"
#include "core3d/length_density.h"
#include "core3d/mesh_motion.h"
#include "core3d/tet_mesh.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

using evomesh_test::FloatingPointTrap;

void require_ok(const TetMesh& mesh) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
}


// Vertex -> on a boundary face.
std::vector<char> boundary_flags(const TetMesh& mesh) {
  std::vector<char> on(mesh.n_vertices(), 0);
  for (const BoundaryFace& f : mesh.boundary_faces())
    for (int v : f.v) on[static_cast<std::size_t>(v)] = 1;
  return on;
}

// The vertices of faces tagged `tag`, increasing.
std::vector<int> tagged_vertices(const TetMesh& mesh, int tag) {
  std::set<int> out;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == tag) out.insert(f.v.begin(), f.v.end());
  return {out.begin(), out.end()};
}

// Moves every interior vertex by up to `fraction` of the spacing h in each coordinate, reproducibly.
void jiggle_interior(TetMesh& mesh, double h, double fraction, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-fraction * h, fraction * h);
  const std::vector<char> on = boundary_flags(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (on[static_cast<std::size_t>(v)]) continue;
    const double dx = offset(random), dy = offset(random), dz = offset(random);
    mesh.set_point(v, add(mesh.point(v), {dx, dy, dz}));
  }
}

// u(x) = M x + t (the exact answer for an affine displacement).
Point3 affine_displacement(const Point3& p) {
  return {0.3 * p[0] - 0.2 * p[1] + 0.1 * p[2] + 0.05, 0.1 * p[0] + 0.25 * p[1] - 0.15 * p[2] - 0.02,
          -0.05 * p[0] + 0.2 * p[1] + 0.15 * p[2] + 0.01};
}

// Boundary vertices get the affine displacement, interior vertices 0 (the solvers' input).
std::vector<Point3> affine_boundary_data(const TetMesh& mesh) {
  std::vector<Point3> d(mesh.n_vertices(), Point3{0, 0, 0});
  const std::vector<char> on = boundary_flags(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (on[static_cast<std::size_t>(v)]) d[static_cast<std::size_t>(v)] = affine_displacement(mesh.point(v));
  return d;
}

double max_interior_error(const TetMesh& mesh, const std::vector<Point3>& d) {
  double error = 0.0;
  const std::vector<char> on = boundary_flags(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (on[static_cast<std::size_t>(v)]) continue;
    const Point3 e = sub(d[static_cast<std::size_t>(v)], affine_displacement(mesh.point(v)));
    for (double x : e) error = std::max(error, std::abs(x));
  }
  return error;
}

TetMesh displaced(const TetMesh& mesh, const std::vector<Point3>& d) {
  TetMesh moved = mesh;
  for (int v = 0; v < static_cast<int>(moved.n_vertices()); ++v) moved.set_point(v, add(moved.point(v), d[static_cast<std::size_t>(v)]));
  return moved;
}

std::size_t n_inverted(const TetMesh& mesh) {
  std::size_t n = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto x = mesh.tet_points(t);
    if (orient3d(x[0].data(), x[1].data(), x[2].data(), x[3].data()) != Orientation::Positive) ++n;
  }
  return n;
}

// The unit cube with a cubic hole: the Kuhn box of n^3 cells without the cells [lo, hi)^3 (and the
// lattice points inside the hole). The hole's faces are tagged 4 (x = lo/n), 5 (x = hi/n), 6, 7 (y),
// 8, 9 (z), each with its Plane shape; the outer tags are the box's (1 x0, 2 x1, 3 walls).
TetMesh box_with_hole(int n, int lo, int hi) {
  MeshData data = make_box_data(BoxOptions{0, 0, 0, 1, 1, 1, n, n, n});
  const auto lattice = [&](int p) {
    return std::array<int, 3>{p % (n + 1), (p / (n + 1)) % (n + 1), p / ((n + 1) * (n + 1))};
  };
  const auto in_hole = [&](std::size_t e) {
    const std::size_t cell = e / 6;  // make_box_data: six tetrahedra per cell, cells i fastest
    const int i = static_cast<int>(cell % static_cast<std::size_t>(n));
    const int j = static_cast<int>((cell / static_cast<std::size_t>(n)) % static_cast<std::size_t>(n));
    const int k = static_cast<int>(cell / static_cast<std::size_t>(n * n));
    return lo <= i && i < hi && lo <= j && j < hi && lo <= k && k < hi;
  };
  std::set<std::array<int, 3>> removed_faces;
  for (std::size_t e = 0; e < data.n_elements(); ++e) {
    if (!in_hole(e)) continue;
    for (const auto& f : kFaceVertices) {
      std::array<int, 3> key = {data.elements[4 * e + static_cast<std::size_t>(f[0])], data.elements[4 * e + static_cast<std::size_t>(f[1])],
                                data.elements[4 * e + static_cast<std::size_t>(f[2])]};
      std::sort(key.begin(), key.end());
      removed_faces.insert(key);
    }
  }
  MeshData out;
  out.dim = 3;
  out.source = "box-with-hole";
  std::vector<int> old2new(data.n_points(), -1);
  const auto renumber = [&](int p) {
    if (old2new[static_cast<std::size_t>(p)] < 0) {
      old2new[static_cast<std::size_t>(p)] = static_cast<int>(out.points.size());
      out.points.push_back(data.points[static_cast<std::size_t>(p)]);
    }
    return old2new[static_cast<std::size_t>(p)];
  };
  for (std::size_t e = 0; e < data.n_elements(); ++e) {
    if (in_hole(e)) continue;
    const std::int32_t* v = &data.elements[4 * e];
    for (int i = 0; i < 4; ++i) out.elements.push_back(renumber(v[i]));
    out.element_tags.push_back(0);
    for (const auto& f : kFaceVertices) {
      std::array<int, 3> key = {v[f[0]], v[f[1]], v[f[2]]};
      std::sort(key.begin(), key.end());
      if (removed_faces.count(key) == 0) continue;
      // A face of the hole, outward for this (kept) tetrahedron: tag it by its side.
      const std::array<int, 3> a = lattice(v[f[0]]), b = lattice(v[f[1]]), c = lattice(v[f[2]]);
      int tag = -1;
      for (int axis = 0; axis < 3; ++axis)
        if (a[static_cast<std::size_t>(axis)] == b[static_cast<std::size_t>(axis)] && a[static_cast<std::size_t>(axis)] == c[static_cast<std::size_t>(axis)])
          tag = 4 + 2 * axis + (a[static_cast<std::size_t>(axis)] == hi ? 1 : 0);
      REQUIRE(tag >= 4);
      out.facets.insert(out.facets.end(), {renumber(v[f[0]]), renumber(v[f[1]]), renumber(v[f[2]])});
      out.facet_tags.push_back(tag);
    }
  }
  for (std::size_t f = 0; f < data.facet_tags.size(); ++f) {
    out.facets.insert(out.facets.end(), {renumber(data.facets[3 * f]), renumber(data.facets[3 * f + 1]), renumber(data.facets[3 * f + 2])});
    out.facet_tags.push_back(data.facet_tags[f]);
  }
  out.tag_names = data.tag_names;
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(out, warnings);
  const double l = static_cast<double>(lo) / n, h = static_cast<double>(hi) / n;
  for (int axis = 0; axis < 3; ++axis) {
    Point3 normal{0, 0, 0};
    normal[static_cast<std::size_t>(axis)] = 1.0;
    Point3 low{0, 0, 0}, high{0, 0, 0};
    low[static_cast<std::size_t>(axis)] = l;
    high[static_cast<std::size_t>(axis)] = h;
    mesh.set_surface(4 + 2 * axis, SurfaceShape::plane(low, normal));
    mesh.set_surface(5 + 2 * axis, SurfaceShape::plane(high, normal));
  }
  return mesh;
}

const int kHoleTags[] = {4, 5, 6, 7, 8, 9};

BoundaryMotion hole_motion(const TagMotion& m) {
  BoundaryMotion motion;
  for (int tag : kHoleTags) motion.set(tag, m);
  return motion;
}

std::vector<int> hole_vertices(const TetMesh& mesh) {
  std::set<int> out;
  for (int tag : kHoleTags)
    for (int v : tagged_vertices(mesh, tag)) out.insert(v);
  return {out.begin(), out.end()};
}

// The unit box refined to rho 0.25 by the 3D Enricher (unstructured, with the box's flat walls).
TetMesh refined_box() {
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 2, 2, 2});
  set_uniform_density(mesh, 0.25);
  Enricher enricher(mesh);
  enricher.run();
  return mesh;
}

struct MoveRecorder : OperationObserver {
  std::vector<OperationEvent> events;
  void on_operation(const OperationEvent& e) override { events.push_back(e); }
};

const MotionScheme kSchemes[] = {MotionScheme::Jacobi, MotionScheme::Laplace, MotionScheme::Elastic};

}  // namespace

// --- eq (5) ------------------------------------------------------------------------------------------

TEST_CASE("3D eq (5): tau = 1 + (Vmax - Vmin) / V on the tetrahedra's volumes", "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 2, 2, 2, 2, 2, 2});
  // Kuhn's six tetrahedra of a unit cell have the same volume 1/6: tau = 1 everywhere.
  for (double tau : element_diffusivity(mesh)) CHECK(tau == 1.0);
  int centre = -1;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (mesh.point(v) == Point3{1, 1, 1}) centre = v;
  REQUIRE(centre >= 0);
  mesh.set_point(centre, {1.25, 1.0, 1.0});
  require_ok(mesh);
  std::vector<double> volume;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    const auto x = mesh.tet_points(t);
    volume.push_back(orient3d_value(x[0], x[1], x[2], x[3]) / 6.0);
  }
  const double v_min = *std::min_element(volume.begin(), volume.end());
  const double v_max = *std::max_element(volume.begin(), volume.end());
  // Moving the centre by 1/4 along x changes six times the volume of a tetrahedron holding it by
  // 1/4 times the x component of its opposite face's edge cross product, which is -1, 0 or 1 on the
  // unit lattice: V in {1/6 - 1/24, 1/6, 1/6 + 1/24}.
  CHECK(v_min == Approx(1.0 / 8.0).epsilon(1e-15));
  CHECK(v_max == Approx(5.0 / 24.0).epsilon(1e-15));
  const std::vector<double> tau = element_diffusivity(mesh);
  REQUIRE(tau.size() == volume.size());
  for (std::size_t t = 0; t < tau.size(); ++t) CHECK(tau[t] == Approx(1.0 + (v_max - v_min) / volume[t]).epsilon(1e-14));
  CHECK(*std::max_element(tau.begin(), tau.end()) == Approx(v_max / v_min).epsilon(1e-14));  // tau_max = Vmax / Vmin
}

// --- exactness for affine displacements (section 6) -----------------------------------------------

TEST_CASE("3D Laplace with tau = 1 reproduces an affine displacement exactly (P1)", "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh grid = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 8, 5, 4});
  jiggle_interior(grid, 0.2, 0.2, 7);
  require_ok(grid);
  const TetMesh refined = refined_box();
  require_ok(refined);
  const TetMesh holed = box_with_hole(6, 2, 4);
  require_ok(holed);
  for (const TetMesh* mesh : {static_cast<const TetMesh*>(&grid), &refined, &holed}) {
    LaplaceMotionOptions options;
    options.variable_diffusivity = false;
    options.solver = MotionLinearSolver::SparseCholesky;  // exact to round-off (Auto is CG in 3D)
    std::vector<Point3> d = affine_boundary_data(*mesh);
    const LinearMotionReport report = solve_laplace_motion(*mesh, d, options);
    CHECK(report.converged);
    CHECK(report.solver == MotionLinearSolver::SparseCholesky);
    CHECK(report.n_unknowns == build_motion_topology(*mesh).n_unknowns());
    CHECK(report.n_unknowns > 0);
    CHECK(max_interior_error(*mesh, d) < 1e-10);
    for (MotionLinearSolver solver :
         {MotionLinearSolver::ConjugateGradientIncompleteCholesky, MotionLinearSolver::ConjugateGradientDiagonal}) {
      options.solver = solver;
      options.tolerance = 1e-13;
      std::vector<Point3> dc = affine_boundary_data(*mesh);
      const LinearMotionReport r = solve_laplace_motion(*mesh, dc, options);
      CHECK(r.converged);
      CHECK(r.cg_iterations > 0);
      CHECK(max_interior_error(*mesh, dc) < 1e-10);
    }
    // The default in 3D: CG with incomplete Cholesky to a relative residual of 1e-10.
    std::vector<Point3> da = affine_boundary_data(*mesh);
    LaplaceMotionOptions by_default;
    by_default.variable_diffusivity = false;
    const LinearMotionReport r = solve_laplace_motion(*mesh, da, by_default);
    CHECK(r.solver == MotionLinearSolver::ConjugateGradientIncompleteCholesky);
    CHECK(r.converged);
    CHECK(r.residual <= 1e-10);
    CHECK(max_interior_error(*mesh, da) < 1e-8);
  }
  // With eq (5) on the jiggled grid tau varies: the affine field is no longer the discrete solution,
  // but the iterated scheme (tau on the moved mesh) still gives a valid mesh.
  LaplaceMotionOptions variable;
  variable.iterations = 3;
  std::vector<Point3> d = affine_boundary_data(grid);
  const LinearMotionReport report = solve_laplace_motion(grid, d, variable);
  CHECK(report.iterations == 3);
  CHECK(max_interior_error(grid, d) > 1e-6);
  require_ok(displaced(grid, d));
}

TEST_CASE("3D elasticity with constant coefficients reproduces an affine displacement exactly", "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh grid = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 5, 4, 4});
  jiggle_interior(grid, 0.2, 0.2, 11);
  require_ok(grid);
  const TetMesh refined = refined_box();
  const TetMesh holed = box_with_hole(6, 2, 4);
  CHECK(lame_ratio(0.3) == Approx(0.6 / 0.4));  // eq (9): nu = lambda / (2 (lambda + mu))
  for (const TetMesh* mesh : {static_cast<const TetMesh*>(&grid), &refined, &holed}) {
    for (double nu : {0.0, 0.3, 0.45}) {
      ElasticMotionOptions options;
      options.poisson_ratio = nu;
      options.variable_diffusivity = false;
      options.solver = MotionLinearSolver::SparseCholesky;
      std::vector<Point3> d = affine_boundary_data(*mesh);
      const LinearMotionReport report = solve_elastic_motion(*mesh, d, options);
      CHECK(report.converged);
      CHECK(report.n_unknowns == 3 * build_motion_topology(*mesh).n_unknowns());
      CHECK(max_interior_error(*mesh, d) < 1e-10);
    }
  }
  // CG on the coupled system gets there too.
  ElasticMotionOptions cg;
  cg.variable_diffusivity = false;
  cg.solver = MotionLinearSolver::ConjugateGradientIncompleteCholesky;
  cg.tolerance = 1e-13;
  std::vector<Point3> d = affine_boundary_data(holed);
  CHECK(solve_elastic_motion(holed, d, cg).converged);
  CHECK(max_interior_error(holed, d) < 1e-10);
}

TEST_CASE("3D elasticity by CG with the rigid-body multigrid: CG with incomplete Cholesky's answer", "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh jiggled = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 12, 12, 12});  // 3,993 unknowns: two levels
  jiggle_interior(jiggled, 1.0 / 12, 0.2, 19);
  ElasticMotionOptions options;
  options.variable_diffusivity = false;
  options.solver = MotionLinearSolver::ConjugateGradientMultigrid;
  options.tolerance = 1e-13;
  std::vector<Point3> d = affine_boundary_data(jiggled);
  const LinearMotionReport r = solve_elastic_motion(jiggled, d, options);
  INFO(r.cg_iterations << " iterations");
  CHECK(r.converged);
  CHECK(r.cg_iterations > 1);
  CHECK(r.cg_iterations < 60);
  CHECK(max_interior_error(jiggled, d) < 1e-10);
  options.variable_diffusivity = true;
  options.tolerance = 1e-12;
  ElasticMotionOptions ic = options;
  ic.solver = MotionLinearSolver::ConjugateGradientIncompleteCholesky;
  std::vector<Point3> a = affine_boundary_data(jiggled), b = a;
  CHECK(solve_elastic_motion(jiggled, a, options).converged);
  CHECK(solve_elastic_motion(jiggled, b, ic).converged);
  double difference = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) difference = std::max(difference, norm(sub(a[v], b[v])));
  CHECK(difference < 1e-9);
}

// --- the Jacobi scheme (eqs 10-11) -----------------------------------------------------------------

TEST_CASE("3D Jacobi converges to the affine field on the Kuhn box, is exact for a translation", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh grid = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 6, 6, 6});

  SECTION("an affine displacement on the Kuhn box: the fixed point of eq (11) is the affine field") {
    JacobiMotionOptions options;
    options.tolerance = 1e-12;
    options.max_sweeps = 100000;
    std::vector<Point3> d = affine_boundary_data(grid);
    const JacobiMotionReport report = solve_jacobi_motion(grid, d, options);
    CHECK(report.converged);
    CHECK(report.sweeps > 10);
    CHECK(report.residual <= options.tolerance * report.scale);
    CHECK(max_interior_error(grid, d) < 1e-9);
  }

  SECTION("on general meshes an affine field is not a solution of eq (10)") {
    TetMesh jiggled = grid;
    jiggle_interior(jiggled, 1.0 / 6, 0.25, 3);
    const TetMesh refined = refined_box();
    for (const TetMesh* mesh : {static_cast<const TetMesh*>(&jiggled), &refined}) {
      for (bool variable : {false, true}) {
        JacobiMotionOptions options;
        options.variable_diffusivity = variable;
        options.tolerance = 1e-13;
        options.max_sweeps = 100000;
        std::vector<Point3> d = affine_boundary_data(*mesh);
        const JacobiMotionReport report = solve_jacobi_motion(*mesh, d, options);
        CHECK(report.converged);
        CHECK(max_interior_error(*mesh, d) > 1e-4);  // converged, and still not the affine field
        // Laplace (P1, tau = 1) on the same mesh is exact: the difference is Jacobi's, not the mesh's.
        LaplaceMotionOptions laplace;
        laplace.variable_diffusivity = false;
        std::vector<Point3> dl = affine_boundary_data(*mesh);
        solve_laplace_motion(*mesh, dl, laplace);
        CHECK(max_interior_error(*mesh, dl) < 1e-10);
      }
    }
  }

  SECTION("a translation of the whole boundary is exactly the translation") {
    TetMesh jiggled = grid;
    jiggle_interior(jiggled, 1.0 / 6, 0.25, 5);
    const Point3 t{0.125, -0.0625, 0.25};
    const std::vector<char> on = boundary_flags(jiggled);
    std::vector<Point3> d(jiggled.n_vertices(), Point3{0, 0, 0});
    for (std::size_t v = 0; v < d.size(); ++v)
      if (on[v]) d[v] = t;
    JacobiMotionOptions options;
    options.tolerance = 1e-14;
    options.max_sweeps = 100000;
    std::vector<Point3> from_zero = d;
    CHECK(solve_jacobi_motion(jiggled, from_zero, options).converged);
    std::vector<Point3> from_translation(jiggled.n_vertices(), t);
    const JacobiMotionReport report = solve_jacobi_motion(jiggled, from_translation, options);
    CHECK(report.sweeps == 1);
    CHECK(report.residual == 0.0);
    for (std::size_t v = 0; v < d.size(); ++v) {
      CHECK(norm(sub(from_zero[v], t)) < 1e-12);
      CHECK(from_translation[v] == t);
    }
  }

  SECTION("a zero boundary displacement gives zero without a sweep") {
    const std::vector<char> on = boundary_flags(grid);
    std::vector<Point3> d(grid.n_vertices(), Point3{1, 1, 1});
    for (std::size_t v = 0; v < d.size(); ++v)
      if (on[v]) d[v] = {0, 0, 0};
    const JacobiMotionReport report = solve_jacobi_motion(grid, d, {});
    CHECK(report.sweeps == 0);
    for (const Point3& u : d) CHECK(u == Point3{0, 0, 0});
  }
}

TEST_CASE("3D Jacobi by multigrid gives the fixed point of eq (11) in one solve", "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh jiggled = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 14, 14, 14});  // 2197 unknowns: two levels
  jiggle_interior(jiggled, 1.0 / 14, 0.25, 13);
  JacobiMotionOptions sweeps;
  sweeps.solver = JacobiSolver::Sweeps;
  sweeps.tolerance = 1e-13;
  sweeps.max_sweeps = 200000;
  sweeps.active_drop = 0.0;
  std::vector<Point3> by_sweeps = affine_boundary_data(jiggled);
  const JacobiMotionReport swept = solve_jacobi_motion(jiggled, by_sweeps, sweeps);
  REQUIRE(swept.converged);
  JacobiMotionOptions multigrid = sweeps;
  multigrid.solver = JacobiSolver::Multigrid;
  multigrid.cg_tolerance = 1e-12;
  std::vector<Point3> by_multigrid = affine_boundary_data(jiggled);
  const JacobiMotionReport solved = solve_jacobi_motion(jiggled, by_multigrid, multigrid);
  CHECK(solved.converged);
  CHECK(solved.cg_iterations > 0);
  CHECK(solved.cg_iterations <= 3 * 15);
  CHECK(swept.sweeps > 100);
  double difference = 0.0;
  for (std::size_t v = 0; v < by_sweeps.size(); ++v) difference = std::max(difference, norm(sub(by_sweeps[v], by_multigrid[v])));
  CHECK(difference < 1e-9 * swept.scale);
}

// --- the prescribed boundary displacement -------------------------------------------------------------

TEST_CASE("3D boundary displacement: per-tag motions, walls, edges and corners, fields, callbacks, shapes",
          "[core3d][motion]") {
  FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 8, 4, 4});  // 1 x = 0, 2 x = 2, 3 the four walls
  const auto index = [&](double x, double y, double z) {
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      if (mesh.point(v) == Point3{x, y, z}) return v;
    FAIL("no vertex at " << x << ", " << y << ", " << z);
    return -1;
  };
  const auto at = [&](const std::vector<Point3>& d, double x, double y, double z) { return d[static_cast<std::size_t>(index(x, y, z))]; };

  SECTION("a moving tag owns its edges and corners; tags not named are fixed") {
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.1, 0.05, 0.02));
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    const Point3 t{0.1, 0.05, 0.02};
    CHECK(at(d, 0, 0.5, 0.5) == t);
    CHECK(at(d, 0, 0, 0.5) == t);  // on the edge with the (fixed) walls
    CHECK(at(d, 0, 1, 1) == t);    // a corner
    CHECK(at(d, 0.25, 0, 0.5) == Point3{0, 0, 0});
    CHECK(at(d, 2, 0.5, 0.5) == Point3{0, 0, 0});
    CHECK(at(d, 1, 0.5, 0.5) == Point3{0, 0, 0});  // interior
  }

  SECTION("two moving tags: the smaller tag number wins where they meet") {
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.1, 0, 0)).set(3, TagMotion::translation_by(0, 0.2, 0.1));
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    CHECK(at(d, 0, 0, 0.25) == Point3{0.1, 0, 0});
    CHECK(at(d, 2, 0, 0.25) == Point3{0, 0.2, 0.1});  // x1 (2) is fixed: tag 3 moves it
    CHECK(at(d, 1, 1, 0.5) == Point3{0, 0.2, 0.1});
  }

  SECTION("sliding walls keep their tangential part, edges between them slide along the edge, corners stay") {
    BoundaryMotion motion;
    motion.set(3, TagMotion::translation_by(0.3, 0.2, 0.1).slide());
    const ResolvedBoundaryMotion resolved(mesh, motion);
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    CHECK(at(d, 0.75, 0, 0.5) == Point3{0.3, 0, 0.1});   // y = 0: the y part is dropped, exactly
    CHECK(at(d, 1.25, 0.25, 1) == Point3{0.3, 0.2, 0});  // z = 1
    CHECK(at(d, 0.75, 1, 0) == Point3{0.3, 0, 0});       // the edge y = 1, z = 0: along x
    CHECK(at(d, 0, 0.5, 0) == Point3{0, 0, 0});          // on x = 0 (fixed): fixed
    CHECK(at(d, 0, 0, 0) == Point3{0, 0, 0});
    CHECK(at(d, 2, 1, 1) == Point3{0, 0, 0});
    CHECK(at(d, 1, 0.5, 0.5) == Point3{0, 0, 0});
    std::map<ResolvedBoundaryMotion::Constraint, int> kinds;
    for (std::size_t k = 0; k < resolved.boundary_vertices().size(); ++k) ++kinds[resolved.constraint(k)];
    // 8 x 4 x 4 cells: the walls' face-interior vertices 4 * (7 * 3) = 84, their four x-parallel edges
    // 4 * 7 = 28; everything on x = 0 and x = 2 is fixed (5 * 5 each).
    CHECK(kinds[ResolvedBoundaryMotion::Constraint::Plane] == 84);
    CHECK(kinds[ResolvedBoundaryMotion::Constraint::Line] == 28);
    CHECK(kinds[ResolvedBoundaryMotion::Constraint::Fixed] == 50);
    CHECK(kinds[ResolvedBoundaryMotion::Constraint::Free] == 0);
    // Two sliding tags: their common edge slides along its line, the corner of three walls stays.
    motion.set(1, TagMotion::translation_by(0.3, 0.2, 0.1).slide());
    const std::vector<Point3> both = boundary_displacement(mesh, motion);
    CHECK(at(both, 0, 0.5, 0.5) == Point3{0, 0.2, 0.1});
    CHECK(at(both, 0, 0, 0.5) == Point3{0, 0, 0.1});
    CHECK(at(both, 0, 1, 0.25) == Point3{0, 0, 0.1});
    CHECK(at(both, 0, 0.25, 1) == Point3{0, 0.2, 0});
    CHECK(at(both, 0, 0, 0) == Point3{0, 0, 0});
    CHECK(at(both, 0, 1, 1) == Point3{0, 0, 0});
    CHECK(at(both, 2, 0, 0.5) == Point3{0, 0, 0});  // x = 2 is still fixed
  }

  SECTION("fields, callbacks, the parameter s and the remaining motion") {
    const int f3 = mesh.add_field(FieldInfo{"u", 3, TransferRule::MoveWithVertex});
    const int f2 = mesh.add_field(FieldInfo{"w", 2, TransferRule::MoveWithVertex});
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
      mesh.field(v, f3, 0) = 0.01 * mesh.point(v)[1];
      mesh.field(v, f3, 1) = 0.02;
      mesh.field(v, f3, 2) = -0.03 * mesh.point(v)[2];
      mesh.field(v, f2, 0) = 0.04;
      mesh.field(v, f2, 1) = 0.05;
    }
    BoundaryMotion motion;
    motion.set(1, TagMotion::from_field("u"));
    motion.set(2, TagMotion::from_callback([](const Point3& p, std::int64_t) { return Point3{0.0, 0.1 * p[1], 0.2 * p[2]}; }));
    const std::vector<Point3> half = boundary_displacement(mesh, motion, 0.5);
    CHECK(at(half, 0, 0.5, 0.25)[0] == Approx(0.5 * 0.005));
    CHECK(at(half, 0, 0.5, 0.25)[1] == Approx(0.01));
    CHECK(at(half, 0, 0.5, 0.25)[2] == Approx(0.5 * -0.0075));
    CHECK(at(half, 2, 0.75, 0.5) == Point3{0.0, 0.5 * (0.1 * 0.75), 0.5 * (0.2 * 0.5)});
    BoundaryMotion planar;
    planar.set(3, TagMotion::from_field("w"));
    CHECK(at(boundary_displacement(mesh, planar), 1, 0, 0.5) == Point3{0.04, 0.05, 0});  // 2 components: u_3 = 0
    BoundaryMotion missing;
    missing.set(3, TagMotion::from_field("nope"));
    CHECK_THROWS_AS(boundary_displacement(mesh, missing), InputError);
    BoundaryMotion no_callback;
    no_callback.set(3, TagMotion::from_callback(nullptr));
    CHECK_THROWS_AS(boundary_displacement(mesh, no_callback), InputError);
    // The rest of a rigid motion after s takes the state at s to the end state.
    BoundaryMotion rigid;
    rigid.set(4, TagMotion::rigid(0.7, {0.3, -0.2, 0.1}, {1, 2, -0.5}, {0.5, 0.25, -0.125}));
    const BoundaryMotion rest = remaining_motion(rigid, 0.375);
    const Point3 p{1.25, 0.5, -0.75};
    const Point3 mid = rigid_map(rigid.tags.at(4), p, 0.375);
    const Point3 end = rigid_map(rest.tags.at(4), mid, 1.0);
    const Point3 direct = rigid_map(rigid.tags.at(4), p, 1.0);
    CHECK(norm(sub(end, direct)) < 1e-14);
    CHECK(norm(sub(rigid_map(rigid.tags.at(4), p, 0.0), p)) == 0.0);
    // A rotation is a rotation: orthonormal, determinant 1, the axis fixed, right-handed.
    const std::array<double, 9> R = rotation_matrix(rigid.tags.at(4), 1.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double product = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
        CHECK(product == Approx(i == j ? 1.0 : 0.0).margin(1e-15));
      }
    const TagMotion quarter = TagMotion::rotation_by(M_PI / 2, {0, 0, 0}, {0, 0, 2});
    const Point3 turned = rigid_map(quarter, {1, 0, 0.5}, 1.0);
    CHECK(norm(sub(turned, {0, 1, 0.5})) < 1e-15);
    // Rigid tags carry their exact shapes; sliding, fixed and field-moved ones do not.
    TetMesh shaped = mesh;
    shaped.set_surface(1, SurfaceShape::plane({0, 0, 0}, {1, 0, 0}));
    shaped.set_surface(2, SurfaceShape::plane({2, 0, 0}, {1, 0, 0}));
    shaped.set_surface(5, SurfaceShape::sphere({1, 0.5, 0.5}, 0.25));
    BoundaryMotion shapes;
    shapes.set(1, TagMotion::translation_by(0.5, 0, 0));
    shapes.set(2, TagMotion::from_field("u"));
    shapes.set(5, TagMotion::rotation_by(M_PI / 2, {1, 0.5, 0}, {1, 0, 0}));
    move_surfaces(shaped, shapes, 0.5);
    CHECK(shaped.surface(1).point == Point3{0.25, 0, 0});
    CHECK(shaped.surface(1).axis == Point3{1, 0, 0});
    CHECK(shaped.surface(2).kind == SurfaceKind::None);
    CHECK(norm(sub(shaped.surface(5).point, {1, 0.5 - 0.5 * std::sin(M_PI / 4), 0.5 * std::cos(M_PI / 4)})) < 1e-15);
    CHECK(shaped.surface(5).radius == 0.25);
    BoundaryMotion sliding;
    sliding.set(1, TagMotion::translation_by(0.5, 0, 0).slide());
    TetMesh kept = mesh;
    kept.set_surface(1, SurfaceShape::plane({0, 0, 0}, {1, 0, 0}));
    move_surfaces(kept, sliding);
    CHECK(kept.surface(1).point == Point3{0, 0, 0});
  }
}

// --- the movement stage (section 8) ------------------------------------------------------------------

TEST_CASE("3D: a translation of an inner body keeps the mesh valid with every scheme", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh start = box_with_hole(6, 2, 4);
  const std::vector<int> body = hole_vertices(start);
  REQUIRE(body.size() == 26);  // the 3 x 3 x 3 lattice points of the hole's surface
  const Point3 t{0.05, -0.025, 0.0375};
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme));
    TetMesh mesh = start;
    MeshMotionOptions options;
    options.scheme = scheme;
    MoveRecorder recorder;
    MeshMover mover(mesh, hole_motion(TagMotion::translation_by(t[0], t[1], t[2])), options, &recorder);
    while (mover.step() != StepStatus::Done) require_ok(mesh);
    CHECK(!mover.failed());
    CHECK(mover.failure() == Refusal::None);
    CHECK(mover.reached() == 1.0);
    CHECK(mover.n_substeps() == 1);
    CHECK(mover.min_sigma() > 0.1);
    CHECK(mover.min_sigma() < 1.0);
    REQUIRE(recorder.events.size() == mover.n_attempts());
    CHECK(recorder.events.back().kind == OperationKind::MoveSubstep);
    CHECK(recorder.events.back().applied());
    CHECK(recorder.events.back().point[1] == 1.0);
    CHECK(*std::min_element(mover.sigma_min().begin(), mover.sigma_min().end()) == mover.min_sigma());
    for (int v : body) CHECK(mesh.point(v) == add(start.point(v), t));
    // The hole's planes moved with it; the outer walls did not move.
    for (int tag : kHoleTags) {
      const SurfaceShape plane = mesh.surface(tag);
      CHECK(plane.kind == SurfaceKind::Plane);
      for (int v : tagged_vertices(mesh, tag)) CHECK(surface_distance(plane, mesh.point(v)) == Approx(0.0).margin(1e-15));
    }
    for (int tag : {1, 2, 3})
      for (int v : tagged_vertices(start, tag)) CHECK(mesh.point(v) == start.point(v));
  }
}

TEST_CASE("3D: step() and run() of the movement stage agree", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh start = box_with_hole(6, 2, 4);
  const BoundaryMotion motion = hole_motion(TagMotion::translation_by(0.3, 0.05, 0));  // the gap is 1/3
  for (MotionScheme scheme : {MotionScheme::Jacobi, MotionScheme::Laplace}) {
    INFO(to_string(scheme));
    MeshMotionOptions options;
    options.scheme = scheme;
    TetMesh by_run = start, by_step = start;
    MeshMover run_mover(by_run, motion, options);
    run_mover.run();
    MeshMover step_mover(by_step, motion, options);
    std::size_t refused = 0;
    StepStatus status;
    while ((status = step_mover.step()) != StepStatus::Done) {
      if (status == StepStatus::Refused) ++refused;
      if (status == StepStatus::Applied) require_ok(by_step);
    }
    CHECK(refused > 0);  // this one needs halvings
    CHECK(run_mover.n_attempts() == step_mover.n_attempts());
    CHECK(run_mover.reached() == step_mover.reached());
    CHECK(run_mover.failed() == step_mover.failed());
    CHECK(evomesh_test::mesh_difference(by_run, by_step) == "");
    require_ok(by_run);
  }
}

TEST_CASE("3D: a deformation budget ends the stage on an accepted state below it", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh start = box_with_hole(6, 2, 4);
  const BoundaryMotion motion = hole_motion(TagMotion::translation_by(0.5, 0, 0));
  MeshMotionOptions options;
  options.budget_sigma = 0.6;
  TetMesh mesh = start;
  MoveRecorder recorder;
  MeshMover mover(mesh, motion, options, &recorder);
  while (mover.step() != StepStatus::Done) require_ok(mesh);
  require_ok(mesh);
  CHECK(mover.failed());
  CHECK(mover.budget_spent());
  CHECK(mover.reached() > 0.0);
  CHECK(mover.min_sigma() < options.budget_sigma);
  CHECK(mover.min_sigma() >= options.sigma_min_limit);
  CHECK(recorder.events.back().applied());
  CHECK(n_inverted(mesh) == 0);
}

TEST_CASE("3D: a body pushed through the wall exhausts the halvings and keeps the last good mesh", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh start = box_with_hole(6, 2, 4);
  const BoundaryMotion motion = hole_motion(TagMotion::translation_by(0.5, 0, 0));  // the gap is 1/3
  std::map<MotionScheme, std::size_t> simple_attempts;
  for (bool adaptive : {false, true})
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme) << (adaptive ? ", adaptive steps" : ", simplest step control"));
    TetMesh mesh = start;
    MeshMotionOptions options;
    options.scheme = scheme;
    options.adaptive_steps = adaptive;
    MoveRecorder recorder;
    MeshMover mover(mesh, motion, options, &recorder);
    std::vector<Point3> last_good = mesh.points();
    std::size_t inverted_attempts = 0;
    StepStatus status;
    while ((status = mover.step()) != StepStatus::Done) {
      require_ok(mesh);
      if (status == StepStatus::Applied)
        last_good = mesh.points();
      else
        CHECK(mesh.points() == last_good);  // a refused sub-step leaves the mesh bit for bit
      if (status == StepStatus::Refused && mover.last_refusal() == Refusal::Inversion) ++inverted_attempts;
    }
    CHECK(mover.failed());
    CHECK(mover.failure() == Refusal::Exhausted);
    CHECK(mover.reached() > 0.0);
    CHECK(mover.reached() < 2.0 / 3.0);
    CHECK(mover.min_sigma() >= options.sigma_min_limit);
    CHECK(mesh.points() == last_good);
    CHECK(n_inverted(mesh) == 0);
    require_ok(mesh);
    REQUIRE(recorder.events.size() == mover.n_attempts());
    const std::size_t n = recorder.events.size();
    CHECK(recorder.events[n - 1].refusal == Refusal::Exhausted);
    if (!adaptive) {
      // The last max_halvings + 1 attempts were refused, the fraction halving each time.
      REQUIRE(n >= static_cast<std::size_t>(options.max_halvings + 1));
      for (int k = 0; k <= options.max_halvings; ++k) {
        const OperationEvent& e = recorder.events[n - 1 - static_cast<std::size_t>(k)];
        CHECK(!e.applied());
        CHECK(e.point[0] == std::ldexp(1.0, -(options.max_halvings - k)));
        for (std::int64_t id : e.vertices) CHECK(id >= 0);  // the four corners of the offending tetrahedron
      }
      simple_attempts[scheme] = mover.n_attempts();
    } else {
      // The last attempt tried the smallest fraction, 2^-max_halvings; the refusals before it at
      // least halved the fraction each time (the secant may divide it by up to 16).
      CHECK(recorder.events[n - 1].point[0] == std::ldexp(1.0, -options.max_halvings));
      for (std::size_t k = n - 1; k > 0 && !recorder.events[k - 1].applied(); --k) {
        const OperationEvent& e = recorder.events[k];
        for (std::int64_t id : e.vertices) CHECK(id >= 0);  // the four corners of the offending tetrahedron
        CHECK((e.point[0] <= 0.5 * recorder.events[k - 1].point[0] || e.point[0] == std::ldexp(1.0, -options.max_halvings)));
      }
      CHECK(mover.n_attempts() < simple_attempts.at(scheme));  // the point of the control
    }
    // The first attempt (the whole push) inverts elements: the monitor saw it.
    CHECK(recorder.events.front().refusal == Refusal::Inversion);
    CHECK(inverted_attempts > 0);
    // The body and its planes sit at the reached fraction of the motion; another stage can take the rest.
    const double dx = 0.5 * mover.reached();
    for (int v : hole_vertices(start)) CHECK(mesh.point(v) == add(start.point(v), {dx, 0, 0}));
    CHECK(mesh.surface(5).point[0] == Approx(4.0 / 6.0 + dx));
    const BoundaryMotion rest = remaining_motion(motion, mover.reached());
    CHECK(rest.tags.at(5).translation[0] == Approx(0.5 * (1.0 - mover.reached())));
  }
}

TEST_CASE("3D elasticity survives a shear that inverts the Laplace scheme's mesh", "[core3d][motion]") {
  FloatingPointTrap trap;
  // The unit cube whose top slides by 2 relative to its bottom, the sides following 2 z^3.
  const TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 8, 8, 8});
  BoundaryMotion motion;
  const DisplacementCallback shear = [](const Point3& p, std::int64_t) { return Point3{2.0 * p[2] * p[2] * p[2], 0, 0}; };
  for (int tag : {1, 2, 3}) motion.set(tag, TagMotion::from_callback(shear));
  const std::vector<Point3> boundary = boundary_displacement(mesh, motion);
  std::vector<Point3> laplace = boundary, elastic = boundary;
  solve_laplace_motion(mesh, laplace);
  solve_elastic_motion(mesh, elastic);  // nu = 0.3, tau of eq (5)
  // Laplace moves x alone (u_y = u_z = 0 on the boundary, so everywhere): det = 1 + du_x/dx, and
  // part of the cube is compressed past zero (126 of 3072 measured). Elasticity couples u_z in and
  // turns the shear into rotation.
  const std::size_t laplace_inverted = n_inverted(displaced(mesh, laplace));
  const std::size_t elastic_inverted = n_inverted(displaced(mesh, elastic));
  INFO("inverted: Laplace " << laplace_inverted << ", elasticity " << elastic_inverted);
  CHECK(laplace_inverted > 100);
  CHECK(elastic_inverted == 0);
  require_ok(displaced(mesh, elastic));
  for (const Point3& u : laplace) CHECK((u[1] == 0.0 && u[2] == 0.0));
  // The stage with the monitor, sub-steps re-solved on the moved mesh: elasticity goes all the way,
  // Laplace stops short (0.72 measured), Jacobi shorter still (0.46).
  double reached[3] = {0, 0, 0};
  for (MotionScheme scheme : kSchemes) {
    TetMesh moved = mesh;
    MeshMotionOptions options;
    options.scheme = scheme;
    MeshMover mover(moved, motion, options);
    mover.run();
    require_ok(moved);
    reached[static_cast<int>(scheme)] = mover.reached();
  }
  INFO("reached: Jacobi " << reached[0] << ", Laplace " << reached[1] << ", elasticity " << reached[2]);
  CHECK(reached[2] == 1.0);
  CHECK(reached[1] < 1.0);
  CHECK(reached[0] < reached[1]);
}

TEST_CASE("3D sliding walls keep their vertices on their planes exactly", "[core3d][motion]") {
  FloatingPointTrap trap;
  SECTION("the four walls of a box slide; their edges slide along x; x = 0 and x = 2 stay") {
    const TetMesh start = make_box_mesh(BoxOptions{0, 0, 0, 2, 1, 1, 8, 4, 4});
    const Point3 t{0.03, 0.05, -0.04};
    for (MotionScheme scheme : kSchemes) {
      INFO(to_string(scheme));
      TetMesh mesh = start;
      BoundaryMotion motion;
      motion.set(3, TagMotion::translation_by(t[0], t[1], t[2]).slide());  // the normal part is dropped
      MeshMotionOptions options;
      options.scheme = scheme;
      MeshMover mover(mesh, motion, options);
      while (mover.step() != StepStatus::Done) require_ok(mesh);
      CHECK(!mover.failed());
      const double s = mover.reached();
      CHECK(s == 1.0);
      std::size_t moved = 0;
      for (int v : tagged_vertices(start, 3)) {
        const Point3& p0 = start.point(v);
        const Point3& p = mesh.point(v);
        const bool on_y = p0[1] == 0.0 || p0[1] == 1.0, on_z = p0[2] == 0.0 || p0[2] == 1.0;
        if (on_y) CHECK(p[1] == p0[1]);  // exactly on y = 0 or y = 1
        if (on_z) CHECK(p[2] == p0[2]);
        if (p0[0] == 0.0 || p0[0] == 2.0) {
          CHECK(p == p0);  // on the fixed ends
          continue;
        }
        CHECK(p[0] == p0[0] + t[0]);
        if (!on_y) CHECK(p[1] == p0[1] + t[1]);
        if (!on_z) CHECK(p[2] == p0[2] + t[2]);
        ++moved;
      }
      CHECK(moved == 84 + 28);
    }
  }

  SECTION("an oblique wall with its Plane shape, and a ball's sphere") {
    // The box turned by 30 degrees about z: the wall x = 0 becomes an oblique plane.
    TetMesh oblique = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 5, 5, 5});
    const TagMotion turn = TagMotion::rotation_by(M_PI / 6, {0, 0, 0}, {0, 0, 1});
    for (int v = 0; v < static_cast<int>(oblique.n_vertices()); ++v) oblique.set_point(v, rigid_map(turn, oblique.point(v), 1.0));
    const SurfaceShape wall = SurfaceShape::plane({0, 0, 0}, {std::cos(M_PI / 6), std::sin(M_PI / 6), 0});
    oblique.set_surface(1, wall);
    require_ok(oblique);
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.05, 0.1, 0.08).slide());
    TetMesh mesh = oblique;
    MeshMotionOptions options;
    options.scheme = MotionScheme::Laplace;
    MeshMover mover(mesh, motion, options);
    CHECK(mover.run());
    require_ok(mesh);
    std::size_t moved = 0;
    for (int v : tagged_vertices(oblique, 1)) {
      CHECK(std::abs(surface_distance(wall, mesh.point(v))) < 1e-15);
      if (norm(sub(mesh.point(v), oblique.point(v))) > 0.05) ++moved;
    }
    CHECK(moved == 16);  // the 4 x 4 face-interior vertices; its edges meet fixed walls
    CHECK(mesh.surface(1).point == wall.point);  // a sliding wall's plane stays

    // The ball: the box [-1, 1]^3 mapped radially onto the unit ball, one tag with its Sphere, turned.
    MeshData data = make_box_data(BoxOptions{-1, -1, -1, 1, 1, 1, 6, 6, 6});
    for (auto& p : data.points) {
      const double inf = std::max(std::abs(p[0]), std::max(std::abs(p[1]), std::abs(p[2])));
      const double two = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      if (two > 0) p = {p[0] * inf / two, p[1] * inf / two, p[2] * inf / two};
    }
    for (int& tag : data.facet_tags) tag = 1;
    std::vector<std::string> warnings;
    TetMesh ball = TetMesh::from_data(data, warnings);
    ball.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
    require_ok(ball);
    BoundaryMotion spin;
    spin.set(1, TagMotion::rotation_by(0.2, {0, 0, 0}, {1, 1, 1}).slide());
    const TetMesh ball_start = ball;
    MeshMover ball_mover(ball, spin, options);
    CHECK(ball_mover.run());
    require_ok(ball);
    for (int v : tagged_vertices(ball_start, 1)) {
      CHECK(norm(ball.point(v)) == Approx(1.0).epsilon(1e-15));
      CHECK(norm(sub(ball.point(v), rigid_map(spin.tags.at(1), ball_start.point(v), 1.0))) < 1e-14);
    }
  }
}

TEST_CASE("3D rotation of an inner body about an axis", "[core3d][motion]") {
  FloatingPointTrap trap;
  const TetMesh start = box_with_hole(6, 2, 4);
  const Point3 centre{0.5, 0.5, 0.5};
  const TagMotion rotation = TagMotion::rotation_by(M_PI / 12, centre, {1, 1, 2});
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme));
    TetMesh mesh = start;
    MeshMotionOptions options;
    options.scheme = scheme;
    MeshMover mover(mesh, hole_motion(rotation), options);
    while (mover.step() != StepStatus::Done) require_ok(mesh);
    CHECK(!mover.failed());
    CHECK(mover.min_sigma() >= 0.1);
    for (int v : hole_vertices(start)) CHECK(norm(sub(mesh.point(v), rigid_map(rotation, start.point(v), 1.0))) < 1e-15);
    // The six planes turned with the body: every vertex of a face of the hole is on its moved plane.
    for (int tag : kHoleTags) {
      const SurfaceShape plane = mesh.surface(tag);
      CHECK(norm(plane.axis) == Approx(1.0).epsilon(1e-15));
      for (int v : tagged_vertices(mesh, tag)) CHECK(std::abs(surface_distance(plane, mesh.point(v))) < 1e-15);
    }
    // The body is rigid: its edge lengths did not change.
    for (int v : hole_vertices(start))
      CHECK(norm(sub(mesh.point(v), centre)) == Approx(norm(sub(start.point(v), centre))).epsilon(1e-14));
  }
}

TEST_CASE("3D movement stage skips deleted tetrahedron slots (a mesh before compaction)", "[core3d][motion]") {
  FloatingPointTrap trap;
  // A 2-3 face swap and the 3-2 swap back give the same tetrahedra and one free slot.
  TetMesh mesh = make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 4, 4, 4});
  jiggle_interior(mesh, 0.25, 0.2, 13);  // the Kuhn box itself has no convex pair: d-e meets an edge
  bool freed = false;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()) && !freed; ++t)
    for (int i = 0; i < 4 && !freed; ++i) {
      if (can_swap_23(mesh, t, i) != Refusal::None) continue;
      const int n = mesh.neighbours(t)[static_cast<std::size_t>(i)];
      const int d = mesh.tet(t)[static_cast<std::size_t>(i)];
      int e = -1;
      for (int v : mesh.tet(n))
        if (std::find(mesh.tet(t).begin(), mesh.tet(t).end(), v) == mesh.tet(t).end()) e = v;
      const int created = swap_23(mesh, t, i)[0];
      for (int k = 0; k < 6 && !freed; ++k) {
        const int a = mesh.tet(created)[static_cast<std::size_t>(tet_edge_vertices[k][0])];
        const int b = mesh.tet(created)[static_cast<std::size_t>(tet_edge_vertices[k][1])];
        if (!((a == d && b == e) || (a == e && b == d))) continue;
        REQUIRE(can_swap_32(mesh, created, k) == Refusal::None);
        swap_32(mesh, created, k);
        freed = true;
      }
    }
  REQUIRE(freed);
  require_ok(mesh);
  REQUIRE(mesh.n_tets() + 1 == mesh.n_tet_slots());
  const TetMesh holey = mesh;
  for (const TetMesh* start : {&holey, static_cast<const TetMesh*>(nullptr)}) {
    const TetMesh base = start != nullptr ? *start : refined_box();  // the Enricher's mesh, free slots or not
    for (MotionScheme scheme : kSchemes) {
      INFO(to_string(scheme));
      TetMesh moved = base;
      BoundaryMotion motion;
      motion.set(1, TagMotion::translation_by(0.05, 0.02, -0.03));
      MeshMotionOptions options;
      options.scheme = scheme;
      MeshMover mover(moved, motion, options);
      CHECK(mover.run());
      require_ok(moved);
      REQUIRE(mover.sigma_min().size() == moved.n_tet_slots());
      for (int t = 0; t < static_cast<int>(moved.n_tet_slots()); ++t) {
        const double sigma = mover.sigma_min()[static_cast<std::size_t>(t)];
        if (moved.is_deleted(t))
          CHECK(sigma == 1.0);
        else
          CHECK(sigma >= 0.1);
      }
    }
  }
}
