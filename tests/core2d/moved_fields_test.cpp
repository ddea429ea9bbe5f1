// The vertex fields' rules through movement (common/moved_fields.h): an Interpolate field is a field
// of space, resampled at the moved vertices in the mesh as it was (exact for a linear one, also where
// a vertex leaves the old mesh); a MoveWithVertex field keeps every vertex's value. On gmsh's
// circular inclusion in a plate (tests/data/core2d/inclusion.msh), the inclusion moved by its tag.
#include "common/dynamic_cycle.h"
#include "common/moved_fields.h"
#include "core2d/check.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_motion.h"
#include "core2d/tri_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/user_mesh_2d.h"

#include <cmath>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

double linear(const Point3& p) { return 0.1 * p[0] - 0.3 * p[1] + 0.7; }

// The largest |u - linear| over the live vertices.
double linear_error(const TriMesh& mesh, int field) {
  double worst = 0;
  for (VertexHandle v : mesh.vertices()) worst = std::max(worst, std::fabs(mesh.field(v.idx(), field, 0) - linear(mesh.position(v.idx()))));
  return worst;
}

}  // namespace

TEST_CASE("movement resamples Interpolate fields exactly for a linear field, MoveWithVertex keeps values", "[fields][motion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  const int u = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  const int m = mesh.add_field(FieldInfo{"m", 1, TransferRule::MoveWithVertex});
  for (VertexHandle v : mesh.vertices()) {
    mesh.field(v.idx(), u, 0) = linear(mesh.position(v.idx()));
    mesh.field(v.idx(), m, 0) = linear(mesh.position(v.idx()));
  }
  const std::vector<double> before = [&] {
    std::vector<double> x;
    for (VertexHandle v : mesh.vertices()) x.push_back(mesh.field(v.idx(), m, 0));
    return x;
  }();
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.15, 0.05));  // the inclusion (its interface)
  MeshMover mover(mesh, motion);
  REQUIRE(mover.run());
  REQUIRE(check_mesh(mesh).ok());
  // Before this rule an Interpolate field kept its values: off by up to 0.1 * 0.15 + 0.3 * 0.05.
  CHECK(linear_error(mesh, u) < 1e-13);
  std::size_t k = 0, changed = 0;
  for (VertexHandle v : mesh.vertices()) {
    CHECK(mesh.field(v.idx(), m, 0) == before[k++]);
    changed += mesh.position(v.idx()) != mover.start_positions()[static_cast<std::size_t>(v.idx())];
  }
  CHECK(changed > 50);
  // The whole cycle: movement, coarsening, enrichment and the splits of the curved interface (the
  // linear extension of the triangle beside the edge; along the chord it was off by 7.8e-4 after 3
  // cycles) keep a linear Interpolate field to round-off.
  DynamicCycle<TriMesh> cycle(mesh, motion, 3);
  REQUIRE(cycle.run());
  INFO("after 3 cycles: " << linear_error(mesh, u));
  CHECK(linear_error(mesh, u) < 1e-12);
}

TEST_CASE("resample_moved_fields: a vertex moved outside the old mesh takes the linear extension", "[fields][motion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  const int u = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  std::vector<Point3> start(mesh.n_vertex_slots());
  for (VertexHandle v : mesh.vertices()) {
    start[static_cast<std::size_t>(v.idx())] = mesh.position(v.idx());
    mesh.field(v.idx(), u, 0) = linear(mesh.position(v.idx()));
  }
  // Stretch the whole mesh by 1.1 about (1, 0.5): boundary vertices leave the old plate.
  for (VertexHandle v : mesh.vertices()) {
    const Point3 p = mesh.position(v.idx());
    mesh.set_position(v.idx(), {1 + 1.1 * (p[0] - 1), 0.5 + 1.1 * (p[1] - 0.5), 0});
  }
  const std::size_t outside = resample_moved_fields(mesh, start);
  CHECK(outside > 10);
  CHECK(linear_error(mesh, u) < 1e-13);
}

TEST_CASE("the mesh velocity of each cycle: a rigidly moved body's vertices have its velocity, fixed walls 0", "[fields][cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.05, 0.02));  // per cycle
  DynamicCycleOptions<TriMesh> options;
  options.velocity_field = "mesh_velocity";
  options.time_step = 0.01;  // so the inclusion moves at (5, 2)
  DynamicCycle<TriMesh> cycle(mesh, motion, 2, options);
  REQUIRE(cycle.run());
  const int f = mesh.find_field("mesh_velocity");
  REQUIRE(f >= 0);
  CHECK(mesh.field_info(f).components == 2);
  std::size_t on_body = 0, on_walls = 0;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_constrained(e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    for (VertexHandle v : {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h)}) {
      const double vx = mesh.field(v.idx(), f, 0), vy = mesh.field(v.idx(), f, 1);
      if (mesh.tag(e) == 5) {
        ++on_body;
        CHECK(vx == Approx(5.0).epsilon(1e-9));
        CHECK(vy == Approx(2.0).epsilon(1e-9));
      } else {
        ++on_walls;
        CHECK(vx == 0.0);
        CHECK(vy == 0.0);
      }
    }
  }
  CHECK(on_body > 20);
  CHECK(on_walls > 50);
  DynamicCycleOptions<TriMesh> bad;
  bad.time_step = 0;
  CHECK_THROWS_AS(DynamicCycle<TriMesh>(mesh, motion, 1, bad), std::invalid_argument);
}
