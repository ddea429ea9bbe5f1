// Mesh movement (paper sections 6 and 8): the prescribed boundary displacement, the Jacobi, Laplace
// and elastic schemes, and the movement stage with its deformation monitor.
#include "core2d/boundary_motion.h"
#include "core2d/check.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/edge_collapse.h"
#include "core2d/mesh_motion.h"
#include "core2d/rectangle_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <map>
#include <random>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

using evomesh_test::FloatingPointTrap;

void require_ok(const TriMesh& mesh) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
}

TriMesh disk_in_duct() { return mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.1}); }

// Moves every interior vertex by up to `fraction` of the spacing h, reproducibly.
void jiggle_interior(TriMesh& mesh, double h, double fraction, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-fraction * h, fraction * h);
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    const double dx = offset(random), dy = offset(random);
    mesh.set_point(v, mesh.point(v) + Vec3(dx, dy, 0));
  }
}

// Displacements are Point3 (common/point.h); the tests compute with OpenMesh's Vec3.
Vec3 vec(const Point3& p) { return Vec3(p[0], p[1], p[2]); }
Point3 pt(const Vec3& v) { return {v[0], v[1], v[2]}; }

// u(x) = M x + t on every vertex (the exact answer for a linear displacement).
Vec3 linear_displacement(const Vec3& p) {
  return Vec3(0.3 * p[0] - 0.2 * p[1] + 0.05, 0.1 * p[0] + 0.25 * p[1] - 0.02, 0.0);
}

// Boundary vertices get the linear displacement, interior vertices 0 (the solvers' input).
std::vector<Point3> linear_boundary_data(const TriMesh& mesh) {
  std::vector<Point3> d(mesh.n_vertices(), Point3{0, 0, 0});
  for (VertexHandle v : mesh.vertices())
    if (mesh.is_boundary(v)) d[static_cast<std::size_t>(v.idx())] = pt(linear_displacement(mesh.point(v)));
  return d;
}

double max_interior_error(const TriMesh& mesh, const std::vector<Point3>& d) {
  double error = 0.0;
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    const Vec3 e = vec(d[static_cast<std::size_t>(v.idx())]) - linear_displacement(mesh.point(v));
    error = std::max(error, std::max(std::abs(e[0]), std::abs(e[1])));
  }
  return error;
}

// The mesh with `d` added to its points.
TriMesh displaced(const TriMesh& mesh, const std::vector<Point3>& d) {
  TriMesh moved = mesh;
  for (VertexHandle v : moved.vertices()) moved.set_point(v, moved.point(v) + vec(d[static_cast<std::size_t>(v.idx())]));
  return moved;
}

std::size_t n_inverted(const TriMesh& mesh) {
  std::size_t n = 0;
  for (FaceHandle f : mesh.faces()) {
    Vec3 p[3];
    int i = 0;
    for (VertexHandle v : mesh.fv_range(f)) p[i++] = mesh.point(v);
    if (orient2d(p[0].data(), p[1].data(), p[2].data()) != Orientation::Positive) ++n;
  }
  return n;
}

// The vertices on edges of tag `tag`.
std::vector<VertexHandle> tagged_vertices(const TriMesh& mesh, int tag) {
  std::vector<char> seen(mesh.n_vertices(), 0);
  std::vector<VertexHandle> out;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e) || mesh.tag(e) != tag) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    for (VertexHandle v : {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h)}) {
      if (seen[static_cast<std::size_t>(v.idx())]) continue;
      seen[static_cast<std::size_t>(v.idx())] = 1;
      out.push_back(v);
    }
  }
  return out;
}

const BoundaryCurve& curve_of_tag(const TriMesh& mesh, int tag) {
  for (const BoundaryCurve& c : mesh.curves())
    if (c.tag == tag) return c;
  FAIL("no curve of tag " << tag);
  return mesh.curves().front();
}

// Records every movement event.
struct MoveRecorder : OperationObserver {
  std::vector<OperationEvent> events;
  void on_operation(const OperationEvent& e) override { events.push_back(e); }
};

const MotionScheme kSchemes[] = {MotionScheme::Jacobi, MotionScheme::Laplace, MotionScheme::Elastic};

}  // namespace

// --- eq (5) ------------------------------------------------------------------------------------------

TEST_CASE("eq (5): tau = 1 + (Vmax - Vmin) / V on hand-computed areas", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.x1 = o.y1 = 2.0;
  o.nx = o.ny = 2;
  TriMesh mesh = make_rectangle_mesh(o);
  // Uniform: every element has the same area, tau = 1.
  for (FaceHandle f : mesh.faces()) CHECK(element_diffusivity(mesh)[static_cast<std::size_t>(f.idx())] == 1.0);

  // The centre (1, 1) moved to (1.5, 1): the four corner triangles keep area 1/2, the two centre
  // triangles towards the right wall have area 1/4, the two towards the left wall 3/4.
  // Vmax - Vmin = 1/2: tau = 2 (corners), 3 (right), 5/3 (left).
  VertexHandle centre;
  for (VertexHandle v : mesh.vertices())
    if (!mesh.is_boundary(v)) centre = v;
  REQUIRE(centre.is_valid());
  mesh.set_point(centre, Vec3(1.5, 1.0, 0.0));
  require_ok(mesh);
  const std::vector<double> tau = element_diffusivity(mesh);
  std::vector<double> values;
  for (FaceHandle f : mesh.faces()) values.push_back(tau[static_cast<std::size_t>(f.idx())]);
  std::sort(values.begin(), values.end());
  const std::vector<double> expected = {5.0 / 3.0, 5.0 / 3.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0};
  REQUIRE(values.size() == expected.size());
  for (std::size_t i = 0; i < values.size(); ++i) CHECK(values[i] == Approx(expected[i]).epsilon(1e-15));
  // The 2 x 2 union jack: every triangle has the centre as a vertex and one side on the boundary.
  // The large (left) elements are the soft ones: tau is smallest there.
  for (FaceHandle f : mesh.faces()) {
    int n_left = 0, n_right = 0;
    bool has_centre = false;
    for (VertexHandle v : mesh.fv_range(f)) {
      has_centre = has_centre || v == centre;
      if (v != centre && mesh.point(v)[0] == 0.0) ++n_left;
      if (v != centre && mesh.point(v)[0] == 2.0) ++n_right;
    }
    REQUIRE(has_centre);
    const double t = tau[static_cast<std::size_t>(f.idx())];
    if (n_left == 2)
      CHECK(t == Approx(5.0 / 3.0).epsilon(1e-15));
    else if (n_right == 2)
      CHECK(t == Approx(3.0).epsilon(1e-15));
    else
      CHECK(t == Approx(2.0).epsilon(1e-15));
  }
}

// --- exactness for linear displacements (section 6) -----------------------------------------------

TEST_CASE("Laplace with tau = 1 reproduces a linear displacement exactly (P1)", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 24;
  o.ny = 17;
  o.x1 = 2.0;
  TriMesh grid = make_rectangle_mesh(o);
  jiggle_interior(grid, 1.0 / 17, 0.2, 7);
  require_ok(grid);
  const TriMesh disk = disk_in_duct();
  for (const TriMesh* mesh : {static_cast<const TriMesh*>(&grid), &disk}) {
    LaplaceMotionOptions options;
    options.variable_diffusivity = false;
    std::vector<Point3> d = linear_boundary_data(*mesh);
    const LinearMotionReport report = solve_laplace_motion(*mesh, d, options);
    CHECK(report.converged);
    CHECK(report.solver == MotionLinearSolver::SparseCholesky);
    CHECK(report.n_unknowns > 0);
    CHECK(max_interior_error(*mesh, d) < 1e-10);

    for (MotionLinearSolver solver :
         {MotionLinearSolver::ConjugateGradientIncompleteCholesky, MotionLinearSolver::ConjugateGradientDiagonal,
          MotionLinearSolver::ConjugateGradientMultigrid}) {
      options.solver = solver;
      options.tolerance = 1e-13;
      std::vector<Point3> dc = linear_boundary_data(*mesh);
      const LinearMotionReport r = solve_laplace_motion(*mesh, dc, options);
      CHECK(r.converged);
      CHECK(r.cg_iterations > 0);
      CHECK(max_interior_error(*mesh, dc) < 1e-10);
    }
  }
  // The multigrid V-cycle with more than one level (4,900 unknowns; the coarsest level is factorized
  // at 1,500): exact for the linear field too, and with eq (5) the same answer as LDLT.
  {
    RectangleOptions big;
    big.nx = big.ny = 71;
    TriMesh fine = make_rectangle_mesh(big);
    jiggle_interior(fine, 1.0 / 71, 0.2, 9);
    LaplaceMotionOptions options;
    options.variable_diffusivity = false;
    options.solver = MotionLinearSolver::ConjugateGradientMultigrid;
    options.tolerance = 1e-13;
    std::vector<Point3> dm = linear_boundary_data(fine);
    const LinearMotionReport r = solve_laplace_motion(fine, dm, options);
    CHECK(r.converged);
    CHECK(r.solver == MotionLinearSolver::ConjugateGradientMultigrid);
    CHECK(r.cg_iterations > 1);
    CHECK(r.cg_iterations < 60);
    CHECK(max_interior_error(fine, dm) < 1e-10);
    LaplaceMotionOptions direct;
    direct.solver = MotionLinearSolver::SparseCholesky;
    options.variable_diffusivity = true;
    std::vector<Point3> a = linear_boundary_data(fine), b = a;
    solve_laplace_motion(fine, a, direct);
    solve_laplace_motion(fine, b, options);
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, norm(sub(a[i], b[i])));
    CHECK(worst < 1e-10);
  }
  // With eq (5) on the jiggled grid tau varies: the linear field is no longer the discrete solution,
  // but the iterated scheme (tau on the moved mesh) still gives a valid mesh.
  LaplaceMotionOptions variable;
  variable.iterations = 3;
  std::vector<Point3> d = linear_boundary_data(grid);
  const LinearMotionReport report = solve_laplace_motion(grid, d, variable);
  CHECK(report.iterations == 3);
  CHECK(max_interior_error(grid, d) > 1e-6);
  require_ok(displaced(grid, d));
}

TEST_CASE("Elasticity with constant coefficients reproduces a linear displacement exactly", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 20;
  o.ny = 13;
  TriMesh grid = make_rectangle_mesh(o);
  jiggle_interior(grid, 1.0 / 20, 0.2, 11);
  const TriMesh disk = disk_in_duct();
  CHECK(lame_ratio(0.3) == Approx(0.6 / 0.4));  // eq (9): nu = lambda / (2 (lambda + mu))
  CHECK(lame_ratio(0.0) == 0.0);
  for (const TriMesh* mesh : {static_cast<const TriMesh*>(&grid), &disk}) {
    for (double nu : {0.0, 0.3, 0.45}) {
      ElasticMotionOptions options;
      options.poisson_ratio = nu;
      options.variable_diffusivity = false;
      std::vector<Point3> d = linear_boundary_data(*mesh);
      const LinearMotionReport report = solve_elastic_motion(*mesh, d, options);
      CHECK(report.converged);
      CHECK(report.n_unknowns == 2 * build_motion_topology(*mesh).n_unknowns());
      CHECK(max_interior_error(*mesh, d) < 1e-10);
    }
  }
}

TEST_CASE("Elasticity by CG with the rigid-body multigrid: the direct solver's answer in a few dozen iterations", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions big;
  big.nx = big.ny = 71;  // 9,800 unknowns: a hierarchy of at least two levels (the coarsest at 1,500)
  TriMesh fine = make_rectangle_mesh(big);
  jiggle_interior(fine, 1.0 / 71, 0.2, 17);
  CHECK(resolved_elastic_solver<2>(MotionLinearSolver::Auto, 100000) == MotionLinearSolver::SparseCholesky);
  CHECK(resolved_elastic_solver<2>(MotionLinearSolver::Auto, 100001) == MotionLinearSolver::ConjugateGradientMultigrid);
  for (double nu : {0.0, 0.3, 0.45}) {
    // Constant coefficients: the linear field, exactly.
    ElasticMotionOptions options;
    options.poisson_ratio = nu;
    options.variable_diffusivity = false;
    options.solver = MotionLinearSolver::ConjugateGradientMultigrid;
    options.tolerance = 1e-13;
    std::vector<Point3> d = linear_boundary_data(fine);
    const LinearMotionReport r = solve_elastic_motion(fine, d, options);
    INFO("nu " << nu << ": " << r.cg_iterations << " iterations");
    CHECK(r.converged);
    CHECK(r.solver == MotionLinearSolver::ConjugateGradientMultigrid);
    CHECK(r.cg_iterations > 1);
    CHECK(r.cg_iterations < 60);
    CHECK(max_interior_error(fine, d) < 1e-10);
    // Eq (5)'s diffusivity (stiffness over orders of magnitude): the LDLT answer.
    options.variable_diffusivity = true;
    options.tolerance = 1e-12;
    ElasticMotionOptions direct = options;
    direct.solver = MotionLinearSolver::SparseCholesky;
    std::vector<Point3> a = linear_boundary_data(fine), b = a;
    const LinearMotionReport rv = solve_elastic_motion(fine, a, options);
    solve_elastic_motion(fine, b, direct);
    INFO("variable diffusivity: " << rv.cg_iterations << " iterations");
    CHECK(rv.converged);
    CHECK(rv.cg_iterations < 80);
    double difference = 0.0;
    for (std::size_t v = 0; v < a.size(); ++v) difference = std::max(difference, norm(sub(a[v], b[v])));
    CHECK(difference < 1e-9);
  }
}

// --- the Jacobi scheme (eqs 10-11) -----------------------------------------------------------------

TEST_CASE("Jacobi reaches its tolerance, is exact for a translation but not for a linear field", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = o.ny = 16;
  const TriMesh grid = make_rectangle_mesh(o);

  SECTION("a linear displacement on a uniform grid: the residual falls below the tolerance") {
    JacobiMotionOptions options;
    options.max_sweeps = 20000;
    std::vector<Point3> d = linear_boundary_data(grid);
    const JacobiMotionReport report = solve_jacobi_motion(grid, d, options);
    CHECK(report.converged);
    CHECK(report.sweeps > 1);
    CHECK(report.residual <= options.tolerance * report.scale);
    // A symmetric grid happens to satisfy eq (10) for linear fields: the error is the tolerance's.
    CHECK(max_interior_error(grid, d) < 1e-3);
  }

  SECTION("on a general mesh a linear field is not a solution of eq (10)") {
    TriMesh jiggled = grid;
    jiggle_interior(jiggled, 1.0 / 16, 0.25, 3);
    for (bool variable : {false, true}) {
      JacobiMotionOptions options;
      options.variable_diffusivity = variable;
      options.tolerance = 1e-13;
      options.max_sweeps = 100000;
      std::vector<Point3> d = linear_boundary_data(jiggled);
      const JacobiMotionReport report = solve_jacobi_motion(jiggled, d, options);
      CHECK(report.converged);
      CHECK(max_interior_error(jiggled, d) > 1e-4);  // converged, and still not the linear field
      // Laplace (P1, tau = 1) on the same mesh is exact: the difference is Jacobi's, not the mesh's.
      LaplaceMotionOptions laplace;
      laplace.variable_diffusivity = false;
      std::vector<Point3> dl = linear_boundary_data(jiggled);
      solve_laplace_motion(jiggled, dl, laplace);
      CHECK(max_interior_error(jiggled, dl) < 1e-10);
    }
  }

  SECTION("a rigid translation of the whole boundary is exactly the translation") {
    TriMesh jiggled = grid;
    jiggle_interior(jiggled, 1.0 / 16, 0.25, 5);
    const Point3 t{0.125, -0.0625, 0.0};
    std::vector<Point3> d(jiggled.n_vertices(), Point3{0, 0, 0});
    for (VertexHandle v : jiggled.vertices())
      if (jiggled.is_boundary(v)) d[static_cast<std::size_t>(v.idx())] = t;
    // From a zero guess: the fixed point, to the tolerance.
    JacobiMotionOptions options;
    options.tolerance = 1e-14;
    options.max_sweeps = 100000;
    std::vector<Point3> from_zero = d;
    CHECK(solve_jacobi_motion(jiggled, from_zero, options).converged);
    // From the translation (what the stage passes once a sub-step was accepted): bit for bit.
    std::vector<Point3> from_translation(jiggled.n_vertices(), t);
    const JacobiMotionReport report = solve_jacobi_motion(jiggled, from_translation, options);
    CHECK(report.sweeps == 1);
    CHECK(report.residual == 0.0);
    for (VertexHandle v : jiggled.vertices()) {
      const std::size_t i = static_cast<std::size_t>(v.idx());
      CHECK(norm(sub(from_zero[i], t)) < 1e-12);
      CHECK(from_translation[i] == t);
    }
  }

  SECTION("a zero boundary displacement gives zero without a sweep") {
    std::vector<Point3> d(grid.n_vertices(), Point3{1, 1, 0});
    for (VertexHandle v : grid.vertices())
      if (grid.is_boundary(v)) d[static_cast<std::size_t>(v.idx())] = Point3{0, 0, 0};
    const JacobiMotionReport report = solve_jacobi_motion(grid, d, {});
    CHECK(report.sweeps == 0);
    for (const Point3& u : d) CHECK(u == Point3{0, 0, 0});
  }
}

TEST_CASE("Jacobi by multigrid gives the fixed point of eq (11) in one solve of a few iterations", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = o.ny = 60;  // 3481 unknowns: a hierarchy of two levels (common/multigrid.h)
  TriMesh jiggled = make_rectangle_mesh(o);
  jiggle_interior(jiggled, 1.0 / 60, 0.25, 11);
  for (bool variable : {false, true}) {
    JacobiMotionOptions sweeps;
    sweeps.solver = JacobiSolver::Sweeps;
    sweeps.variable_diffusivity = variable;
    sweeps.tolerance = 1e-13;
    sweeps.max_sweeps = 200000;
    sweeps.active_drop = 0.0;
    std::vector<Point3> by_sweeps = linear_boundary_data(jiggled);
    const JacobiMotionReport swept = solve_jacobi_motion(jiggled, by_sweeps, sweeps);
    REQUIRE(swept.converged);
    JacobiMotionOptions multigrid = sweeps;
    multigrid.solver = JacobiSolver::Multigrid;
    multigrid.cg_tolerance = 1e-12;
    std::vector<Point3> by_multigrid = linear_boundary_data(jiggled);
    const JacobiMotionReport solved = solve_jacobi_motion(jiggled, by_multigrid, multigrid);
    CHECK(solved.converged);
    CHECK(solved.sweeps == 0);
    CHECK(solved.cg_iterations > 0);
    CHECK(solved.cg_iterations <= 2 * 15);  // both components, against the sweeps' thousands
    CHECK(swept.sweeps > 1000);
    double difference = 0.0;
    for (std::size_t v = 0; v < by_sweeps.size(); ++v) difference = std::max(difference, norm(sub(by_sweeps[v], by_multigrid[v])));
    CHECK(difference < 1e-9 * swept.scale);
  }

  SECTION("a translation stays exactly the translation, a zero boundary gives zero") {
    const Point3 t{0.125, -0.0625, 0.0};
    JacobiMotionOptions multigrid;
    multigrid.solver = JacobiSolver::Multigrid;
    std::vector<Point3> d(jiggled.n_vertices(), t);
    const JacobiMotionReport report = solve_jacobi_motion(jiggled, d, multigrid);
    CHECK(report.cg_iterations == 0);
    for (const Point3& u : d) CHECK(u == t);
    std::vector<Point3> zero(jiggled.n_vertices(), Point3{1, 1, 0});
    for (VertexHandle v : jiggled.vertices())
      if (jiggled.is_boundary(v)) zero[static_cast<std::size_t>(v.idx())] = Point3{0, 0, 0};
    CHECK(solve_jacobi_motion(jiggled, zero, multigrid).cg_iterations == 0);
    for (const Point3& u : zero) CHECK(u == Point3{0, 0, 0});
  }

  SECTION("Auto sweeps up to kJacobiSweepsLimit interior vertices, solves by multigrid above") {
    CHECK(resolved_jacobi_solver(JacobiSolver::Auto, kJacobiSweepsLimit) == JacobiSolver::Sweeps);
    CHECK(resolved_jacobi_solver(JacobiSolver::Auto, kJacobiSweepsLimit + 1) == JacobiSolver::Multigrid);
    CHECK(resolved_jacobi_solver(JacobiSolver::Sweeps, 10 * kJacobiSweepsLimit) == JacobiSolver::Sweeps);
    CHECK(resolved_jacobi_solver(JacobiSolver::Multigrid, 10) == JacobiSolver::Multigrid);
  }
}

// --- the prescribed boundary displacement -------------------------------------------------------------

TEST_CASE("Boundary displacement: per-tag motions, the corner rule, fields, callbacks, curves", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 8;
  o.ny = 4;
  o.x1 = 2.0;
  TriMesh mesh = make_rectangle_mesh(o);  // tags: 1 left, 2 right, 3 bottom and top
  const auto at = [&](const std::vector<Point3>& d, double x, double y) {
    for (VertexHandle v : mesh.vertices())
      if (mesh.point(v) == Vec3(x, y, 0)) return vec(d[static_cast<std::size_t>(v.idx())]);
    FAIL("no vertex at " << x << ", " << y);
    return Vec3(0, 0, 0);
  };

  SECTION("a moving tag owns its corners; tags not named are fixed") {
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.1, 0.05));
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    CHECK(at(d, 0.0, 0.5) == Vec3(0.1, 0.05, 0));
    CHECK(at(d, 0.0, 0.0) == Vec3(0.1, 0.05, 0));  // corner of left (moving) and bottom (fixed)
    CHECK(at(d, 0.0, 1.0) == Vec3(0.1, 0.05, 0));
    CHECK(at(d, 0.25, 0.0) == Vec3(0, 0, 0));
    CHECK(at(d, 2.0, 0.5) == Vec3(0, 0, 0));
    CHECK(at(d, 1.0, 0.5) == Vec3(0, 0, 0));  // interior
  }

  SECTION("two moving tags at a corner: the smaller tag number wins") {
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.1, 0.0)).set(3, TagMotion::translation_by(0.0, 0.2));
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    CHECK(at(d, 0.0, 0.0) == Vec3(0.1, 0.0, 0));
    CHECK(at(d, 2.0, 0.0) == Vec3(0.0, 0.2, 0));  // right (2) is fixed: tag 3 moves it
    CHECK(at(d, 1.0, 0.0) == Vec3(0.0, 0.2, 0));
  }

  SECTION("a sliding wall keeps the tangential part; its corners stay fixed") {
    BoundaryMotion motion;
    motion.set(3, TagMotion::translation_by(0.3, 0.2).slide());
    const std::vector<Point3> d = boundary_displacement(mesh, motion);
    CHECK(at(d, 0.75, 0.0) == Vec3(0.3, 0.0, 0));
    CHECK(at(d, 1.25, 1.0) == Vec3(0.3, 0.0, 0));
    CHECK(at(d, 0.0, 0.0) == Vec3(0, 0, 0));
    CHECK(at(d, 2.0, 1.0) == Vec3(0, 0, 0));
    CHECK(at(d, 0.0, 0.5) == Vec3(0, 0, 0));
  }

  SECTION("fields, callbacks, the parameter s and the remaining motion") {
    const int f = mesh.add_field(FieldInfo{"u", 2, TransferRule::MoveWithVertex});
    for (VertexHandle v : mesh.vertices()) mesh.field(v, f) = Vec3(0.01 * mesh.point(v)[1], 0.02, 0);
    BoundaryMotion motion;
    motion.set(1, TagMotion::from_field("u"));
    motion.set(2, TagMotion::from_callback([](const Point3& p, std::int64_t) { return Point3{0.0, 0.1 * p[1], 0}; }));
    const std::vector<Point3> half = boundary_displacement(mesh, motion, 0.5);
    CHECK(at(half, 0.0, 0.5)[0] == Approx(0.5 * 0.005));
    CHECK(at(half, 0.0, 0.5)[1] == Approx(0.01));
    CHECK(at(half, 2.0, 0.75)[1] == Approx(0.5 * 0.075));
    BoundaryMotion missing;
    missing.set(3, TagMotion::from_field("nope"));
    CHECK_THROWS_AS(boundary_displacement(mesh, missing), InputError);
    // A field-moved exact curve has no exact image: it becomes a polyline; a fixed one stays.
    TriMesh moved = mesh;
    move_curves(moved, motion, 1.0);
    CHECK(curve_of_tag(moved, 1).kind == CurveKind::Polyline);
    CHECK(curve_of_tag(moved, 3).kind == CurveKind::Segment);
    // The rest of a rigid motion after s takes the state at s to the end state.
    BoundaryMotion rigid;
    rigid.set(4, TagMotion::rigid(0.7, {0.3, -0.2, 0}, 0.5, 0.25));
    const BoundaryMotion rest = remaining_motion(rigid, 0.375);
    const Point3 p{1.25, 0.5, 0};
    const Point3 mid = rigid_map(rigid.tags.at(4), p, 0.375);
    const Point3 end = rigid_map(rest.tags.at(4), mid, 1.0);
    const Point3 direct = rigid_map(rigid.tags.at(4), p, 1.0);
    CHECK(norm(sub(end, direct)) < 1e-14);
  }
}

// --- the movement stage (section 8) ------------------------------------------------------------------

TEST_CASE("A translation of the disk by 0.1 keeps the mesh valid with every scheme", "[motion]") {
  FloatingPointTrap trap;
  const TriMesh start = disk_in_duct();
  const std::vector<VertexHandle> body = tagged_vertices(start, 4);
  REQUIRE(body.size() > 10);
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme));
    TriMesh mesh = start;
    BoundaryMotion motion;
    motion.set(4, TagMotion::translation_by(0.1, 0.0));
    MeshMotionOptions options;
    options.scheme = scheme;
    MoveRecorder recorder;
    MeshMover mover(mesh, motion, options, &recorder);
    StepStatus status;
    while ((status = mover.step()) != StepStatus::Done) require_ok(mesh);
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
    double smallest = 1.0;
    for (FaceHandle f : mesh.faces())
      smallest = std::min(smallest, mover.sigma_min()[static_cast<std::size_t>(f.idx())]);
    CHECK(smallest == mover.min_sigma());
    for (VertexHandle v : body) CHECK(mesh.point(v) == start.point(v) + Vec3(0.1, 0, 0));
    const BoundaryCurve& circle = curve_of_tag(mesh, 4);
    CHECK(circle.kind == CurveKind::Circle);
    CHECK(circle.center[0] == Approx(1.1));
    CHECK(circle.center[1] == Approx(1.0));
    for (VertexHandle v : body) CHECK((mesh.point(v) - circle.center).norm() == Approx(circle.radius).epsilon(1e-12));
    // The walls did not move.
    for (VertexHandle v : tagged_vertices(start, 3)) CHECK(mesh.point(v) == start.point(v));
  }
}

TEST_CASE("step() and run() of the movement stage agree", "[motion]") {
  FloatingPointTrap trap;
  const TriMesh start = disk_in_duct();
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(1.0, 0.1));
  for (MotionScheme scheme : {MotionScheme::Jacobi, MotionScheme::Laplace}) {
    MeshMotionOptions options;
    options.scheme = scheme;
    TriMesh by_run = start, by_step = start;
    MeshMover run_mover(by_run, motion, options);
    run_mover.run();
    MeshMover step_mover(by_step, motion, options);
    std::size_t refused = 0;
    StepStatus status;
    while ((status = step_mover.step()) != StepStatus::Done)
      if (status == StepStatus::Refused) ++refused;
    CHECK(refused > 0);  // this one needs halvings
    CHECK(run_mover.n_attempts() == step_mover.n_attempts());
    CHECK(run_mover.reached() == step_mover.reached());
    CHECK(run_mover.failed() == step_mover.failed());
    CHECK(evomesh_test::mesh_difference(by_run, by_step) == "");
    require_ok(by_run);
  }
}

TEST_CASE("A translation of 7 diameters by movement alone exhausts the halvings and keeps the last good mesh",
          "[motion]") {
  FloatingPointTrap trap;
  const TriMesh start = disk_in_duct();
  std::map<MotionScheme, std::size_t> simple_attempts;
  for (bool adaptive : {false, true})
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme) << (adaptive ? ", adaptive steps" : ", simplest step control"));
    TriMesh mesh = start;
    BoundaryMotion motion;
    motion.set(4, TagMotion::translation_by(3.5, 0.0));  // paper figure 11: seven cycles of one diameter
    MeshMotionOptions options;
    options.scheme = scheme;
    options.adaptive_steps = adaptive;
    MoveRecorder recorder;
    MeshMover mover(mesh, motion, options, &recorder);
    std::vector<Point3> last_good = positions(mesh);
    StepStatus status;
    while ((status = mover.step()) != StepStatus::Done) {
      require_ok(mesh);
      if (status == StepStatus::Applied)
        last_good = positions(mesh);
      else
        CHECK(positions(mesh) == last_good);  // a refused sub-step is undone bit for bit
    }
    CHECK(mover.failed());
    CHECK(mover.failure() == Refusal::Exhausted);
    CHECK((mover.last_refusal() == Refusal::Inversion || mover.last_refusal() == Refusal::Quality));
    CHECK(mover.reached() > 0.0);
    CHECK(mover.reached() < 0.5);
    CHECK(mover.min_sigma() >= options.sigma_min_limit);
    CHECK(positions(mesh) == last_good);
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
        CHECK(e.vertices[0] >= 0);
      }
      simple_attempts[scheme] = mover.n_attempts();
    } else {
      // The last attempt tried the smallest fraction, 2^-max_halvings; the refusals before it at
      // least halved the fraction each time (the secant may divide it by up to 16).
      CHECK(recorder.events[n - 1].point[0] == std::ldexp(1.0, -options.max_halvings));
      for (std::size_t k = n - 1; k > 0 && !recorder.events[k - 1].applied(); --k) {
        const OperationEvent& e = recorder.events[k];
        CHECK(e.vertices[0] >= 0);
        CHECK((e.point[0] <= 0.5 * recorder.events[k - 1].point[0] || e.point[0] == std::ldexp(1.0, -options.max_halvings)));
      }
      CHECK(mover.n_attempts() < simple_attempts.at(scheme));  // the point of the control
    }
    // The body's curve sits where its vertices are: at the reached fraction of the motion.
    const BoundaryCurve& circle = curve_of_tag(mesh, 4);
    CHECK(circle.center[0] == Approx(1.0 + 3.5 * mover.reached()));
    for (VertexHandle v : tagged_vertices(mesh, 4))
      CHECK((mesh.point(v) - circle.center).norm() == Approx(circle.radius).epsilon(1e-12));
    // Another stage can take the rest.
    const BoundaryMotion rest = remaining_motion(motion, mover.reached());
    CHECK(rest.tags.at(4).translation[0] == Approx(3.5 * (1.0 - mover.reached())));
  }
}

TEST_CASE("A deformation budget ends the stage at the first sub-step whose sigma_min falls below it", "[motion]") {
  FloatingPointTrap trap;
  const TriMesh start = disk_in_duct();
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(3.5, 0.0));
  MeshMotionOptions options;
  options.budget_sigma = 0.5;
  TriMesh mesh = start;
  MoveRecorder recorder;
  MeshMover mover(mesh, motion, options, &recorder);
  double sigma_before = 1.0;
  while (mover.step() != StepStatus::Done) {
    require_ok(mesh);
    if (!mover.done()) {
      CHECK(mover.min_sigma() >= options.budget_sigma);  // the stage goes on only within the budget
      sigma_before = mover.min_sigma();
    }
  }
  CHECK(mover.failed());
  CHECK(mover.budget_spent());
  CHECK(mover.reached() > 0.0);
  CHECK(mover.reached() < 1.0);
  CHECK(mover.min_sigma() < options.budget_sigma);
  CHECK(mover.min_sigma() >= options.sigma_min_limit);
  CHECK(sigma_before >= options.budget_sigma);
  CHECK(recorder.events.back().applied());  // it stopped on an accepted state, not on a refusal
  CHECK(n_inverted(mesh) == 0);
  // Without the budget the same stage goes on further.
  TriMesh free_mesh = start;
  MeshMover free_mover(free_mesh, motion, MeshMotionOptions{});
  free_mover.run();
  CHECK_FALSE(free_mover.budget_spent());
  CHECK(free_mover.reached() > mover.reached());
}

TEST_CASE("Elasticity survives shears that invert the Laplace scheme's mesh", "[motion]") {
  FloatingPointTrap trap;
  SECTION("a unit square whose top slides by 1.5 relative to its bottom, the sides following y^3") {
    RectangleOptions o;
    o.nx = o.ny = 20;
    const TriMesh mesh = make_rectangle_mesh(o);
    BoundaryMotion motion;
    const DisplacementCallback shear = [](const Point3& p, std::int64_t) { return Point3{1.5 * p[1] * p[1] * p[1], 0, 0}; };
    for (int tag : {1, 2, 3}) motion.set(tag, TagMotion::from_callback(shear));
    const std::vector<Point3> boundary = boundary_displacement(mesh, motion);
    std::vector<Point3> laplace = boundary, elastic = boundary;
    solve_laplace_motion(mesh, laplace);
    solve_elastic_motion(mesh, elastic);  // nu = 0.3, tau of eq (5)
    // Laplace moves x alone (u_y = 0 on the boundary, so everywhere): det = 1 + du_x/dx, and the
    // right half is compressed past zero. Elasticity couples u_y in and turns the shear into rotation.
    CHECK(n_inverted(displaced(mesh, laplace)) > 10);
    CHECK(n_inverted(displaced(mesh, elastic)) == 0);
    require_ok(displaced(mesh, elastic));
    for (const Point3& u : laplace) CHECK(u[1] == 0.0);
  }
  SECTION("the disk pushed 0.6 (more than a diameter) along the duct") {
    const TriMesh mesh = disk_in_duct();
    BoundaryMotion motion;
    motion.set(4, TagMotion::translation_by(0.6, 0.0));
    const std::vector<Point3> boundary = boundary_displacement(mesh, motion);
    std::vector<Point3> laplace = boundary, elastic = boundary;
    solve_laplace_motion(mesh, laplace);
    solve_elastic_motion(mesh, elastic);
    CHECK(n_inverted(displaced(mesh, laplace)) > 0);
    CHECK(n_inverted(displaced(mesh, elastic)) == 0);
    require_ok(displaced(mesh, elastic));
    // The stage with the monitor: elasticity gets further than Laplace before the limit.
    TriMesh a = mesh, b = mesh;
    BoundaryMotion far;
    far.set(4, TagMotion::translation_by(1.0, 0.0));
    MeshMotionOptions options;
    options.scheme = MotionScheme::Laplace;
    MeshMover by_laplace(a, far, options);
    by_laplace.run();
    options.scheme = MotionScheme::Elastic;
    MeshMover by_elasticity(b, far, options);
    by_elasticity.run();
    CHECK(by_elasticity.reached() > by_laplace.reached());
    require_ok(a);
    require_ok(b);
  }
}

TEST_CASE("Sliding walls keep their vertices on the wall exactly", "[motion]") {
  FloatingPointTrap trap;
  SECTION("straight walls: the bottom and top walls slide along x") {
    RectangleOptions o;
    o.nx = 20;
    o.ny = 10;
    o.x1 = 2.0;
    const TriMesh start = make_rectangle_mesh(o);
    for (MotionScheme scheme : kSchemes) {
      INFO(to_string(scheme));
      TriMesh mesh = start;
      BoundaryMotion motion;
      motion.set(3, TagMotion::translation_by(0.03, 0.4).slide());  // the normal part is dropped
      MeshMotionOptions options;
      options.scheme = scheme;
      MeshMover mover(mesh, motion, options);
      while (mover.step() != StepStatus::Done) require_ok(mesh);
      CHECK(!mover.failed());
      for (VertexHandle v : tagged_vertices(start, 3)) {
        const Vec3& p0 = start.point(v);
        const Vec3& p = mesh.point(v);
        CHECK(p[1] == p0[1]);  // exactly on y = 0 or y = 1
        if (start.is_corner(v))
          CHECK(p == p0);
        else
          CHECK(p[0] == p0[0] + 0.03);
      }
      CHECK(curve_of_tag(mesh, 3).kind == CurveKind::Segment);
    }
  }
  SECTION("a circular wall: the disk's vertices slide round it") {
    const TriMesh start = disk_in_duct();
    TriMesh mesh = start;
    BoundaryMotion motion;
    motion.set(4, TagMotion::rotation_by(0.15, {1.0, 1.0, 0}).slide());
    MeshMotionOptions options;
    options.scheme = MotionScheme::Laplace;
    MeshMover mover(mesh, motion, options);
    CHECK(mover.run());
    require_ok(mesh);
    const BoundaryCurve& circle = curve_of_tag(mesh, 4);
    CHECK(circle.center == Vec3(1.0, 1.0, 0));
    std::size_t moved = 0;
    for (VertexHandle v : tagged_vertices(start, 4)) {
      CHECK((mesh.point(v) - circle.center).norm() == Approx(0.25).epsilon(1e-14));
      if ((mesh.point(v) - start.point(v)).norm() > 0.03) ++moved;
    }
    CHECK(moved > 10);
  }
}

TEST_CASE("Rotation of a body about a point", "[motion]") {
  FloatingPointTrap trap;
  const TriMesh start = disk_in_duct();
  const Point3 pivot{1.2, 1.0, 0};
  const double angle = M_PI / 6;
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme));
    TriMesh mesh = start;
    BoundaryMotion motion;
    motion.set(4, TagMotion::rotation_by(angle, pivot));
    MeshMotionOptions options;
    options.scheme = scheme;
    MeshMover mover(mesh, motion, options);
    while (mover.step() != StepStatus::Done) require_ok(mesh);
    CHECK(!mover.failed());
    CHECK(mover.min_sigma() >= 0.1);
    // The centre turned about the pivot; the vertices are on the moved circle, each rotated.
    const Vec3 centre(pivot[0] - 0.2 * std::cos(angle), pivot[1] - 0.2 * std::sin(angle), 0);
    const BoundaryCurve& circle = curve_of_tag(mesh, 4);
    CHECK((circle.center - centre).norm() < 1e-14);
    for (VertexHandle v : tagged_vertices(start, 4)) {
      CHECK((mesh.point(v) - circle.center).norm() == Approx(0.25).epsilon(1e-12));
      CHECK((mesh.point(v) - vec(rigid_map(motion.tags.at(4), pt(start.point(v)), 1.0))).norm() < 1e-15);
    }
  }
}

TEST_CASE("The movement stage skips deleted elements (a mesh collapsed but not compacted)", "[motion]") {
  FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = o.ny = 10;
  TriMesh mesh = make_rectangle_mesh(o);
  // Collapse one interior edge with the core's collapse (which leaves compaction to the caller: none
  // here), keeping the mesh valid.
  bool collapsed = false;
  for (HalfedgeHandle h : mesh.halfedges()) {
    if (mesh.is_boundary(mesh.edge_handle(h)) || mesh.is_boundary(mesh.from_vertex_handle(h))) continue;
    const Vec3 survivor = mesh.point(mesh.to_vertex_handle(h));
    if (mesh.is_boundary(mesh.to_vertex_handle(h)) || can_collapse_edge(mesh, h, survivor, CollapseOptions{}) != Refusal::None) continue;
    TriMesh trial = mesh;
    collapse_edge(trial, CollapsePlan{h, survivor});
    if (!check_mesh(trial).ok()) continue;
    mesh = trial;
    collapsed = true;
    break;
  }
  REQUIRE(collapsed);
  REQUIRE(mesh.n_live_faces() < mesh.n_faces());
  for (MotionScheme scheme : kSchemes) {
    INFO(to_string(scheme));
    TriMesh moved = mesh;
    BoundaryMotion motion;
    motion.set(1, TagMotion::translation_by(0.05, 0.02));
    MeshMotionOptions options;
    options.scheme = scheme;
    MeshMover mover(moved, motion, options);
    CHECK(mover.run());
    require_ok(moved);
    REQUIRE(mover.sigma_min().size() == moved.n_faces());
    for (FaceHandle f : moved.all_faces()) {
      const double s = mover.sigma_min()[static_cast<std::size_t>(f.idx())];
      if (moved.status(f).deleted()) CHECK(s == 1.0);
      else CHECK(s >= 0.1);
    }
    for (VertexHandle v : moved.all_vertices())
      if (moved.status(v).deleted()) CHECK(moved.point(v) == mesh.point(v));
  }
}
