// The dynamic adaptation cycle (paper sections 5-8): move, coarsen, swap, boundary, rho, enrich.
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_info.h"
#include "core2d/mesh_motion.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/move_rounds.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

TriMesh disk_in_duct() {
  MesherOptions mesher(0.2, 0.2);
  mesher.tag_size = {{4, 0.05}};
  mesher.rho_from_boundary = true;
  return mesh_domain(builtin_domain("disk-in-duct"), mesher);
}

TriMesh rotating_ellipse() {
  MesherOptions mesher(0.2, 0.2);
  mesher.tag_size = {{4, 0.04}};
  mesher.rho_from_boundary = true;
  return mesh_domain(builtin_domain("rotating-ellipse"), mesher);
}

// Runs the full validity checker after every stage and keeps the worst angles seen at cycle ends.
struct ValidatingListener : CycleListener<TriMesh> {
  std::size_t stages = 0;
  double min_angle_at_cycle_end = 180.0;
  void on_stage_end(int, CycleStage stage, const TriMesh& mesh) override {
    ++stages;
    const CheckReport r = check_mesh(mesh);
    INFO("after stage " << to_string(stage) << ": " << r.to_string());
    REQUIRE(r.ok());
    if (stage == CycleStage::Enrich) min_angle_at_cycle_end = std::min(min_angle_at_cycle_end, mesh_info(mesh).min_angle_deg);
  }
};

}  // namespace

TEST_CASE("seven cycles move the disk 3.5 with every state valid and the quality kept, for each scheme", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  for (MotionScheme scheme : {MotionScheme::Jacobi, MotionScheme::Laplace, MotionScheme::Elastic}) {
    DYNAMIC_SECTION(to_string(scheme)) {
      TriMesh mesh = disk_in_duct();
      const MeshInfo initial = mesh_info(mesh);
      BoundaryMotion motion;
      motion.set(4, TagMotion::translation_by(0.5, 0.0));
      DynamicCycleOptions<TriMesh> options;
      options.motion.scheme = scheme;
      ValidatingListener listener;
      DynamicCycle cycle(mesh, motion, 7, options, nullptr, &listener);
      REQUIRE(cycle.run());
      // Each cycle: the six stages, then each settling round the five after the move; the first
      // cycle settles first_settle_rounds (6 in 2D) rounds.
      REQUIRE(options.first_settle_rounds == 6);
      CHECK(listener.stages ==
            static_cast<std::size_t>(7 * (kCycleStages + options.settle_rounds * (kCycleStages - 1)) + (6 - options.settle_rounds) * (kCycleStages - 1)));
      for (const CycleRecord& r : cycle.records()) CHECK(r.settle_rounds == (r.cycle == 1 ? 6 : options.settle_rounds));
      const MeshInfo final_info = mesh_info(mesh);
      INFO("initial angles " << initial.min_angle_deg << ".." << initial.max_angle_deg << ", final " << final_info.min_angle_deg << ".."
                             << final_info.max_angle_deg);
      CHECK(final_info.min_angle_deg >= initial.min_angle_deg - 3.0);
      CHECK(final_info.max_angle_deg <= initial.max_angle_deg + 10.0);
      CHECK(listener.min_angle_at_cycle_end >= 20.0);
      // The disk moved 3.5: its vertices lie on the circle of radius 0.25 about (4.5, 1).
      std::size_t on_body = 0;
      for (EdgeHandle e : mesh.edges()) {
        if (!mesh.is_boundary(e) || mesh.tag(e) != 4) continue;
        for (unsigned k = 0; k < 2; ++k) {
          const Vec3& p = mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, k)));
          CHECK(std::fabs((p - Vec3(4.5, 1.0, 0.0)).norm() - 0.25) < 1e-9);
          ++on_body;
        }
      }
      CHECK(on_body > 0);
      for (const CycleRecord& r : cycle.records()) {
        CHECK(r.sigma_min >= options.motion.sigma_min_limit);
        CHECK(r.adaptation_share() > 0.0);
      }
    }
  }
}

TEST_CASE("the 2D cycle spends the deformation budget: a round that stops short ends at sigma_min below 0.15", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  // The rule of the 3D cycle (core3d dynamic_cycle_test), from the same driver: a round's move stops
  // once an accepted sub-step's smallest sigma_min falls below motion.budget_sigma, above the
  // monitor's limit, and the rest of the cycle's motion goes to a further round.
  const DynamicCycleOptions<TriMesh> options;
  CHECK(options.motion.budget_sigma == 0.15);
  CHECK(options.motion.sigma_min_limit == 0.1);
  TriMesh mesh = disk_in_duct();
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(1.5, 0.0));  // three diameters a cycle: on this coarse mesh less stays within the budget
  ValidatingListener validating;
  evomesh_test::check_cycle_spends_budget(mesh, motion, 2, options, &validating);
}

TEST_CASE("movement alone over the same 3.5 fails, leaving a valid mesh, the cycle does not", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = disk_in_duct();
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(3.5, 0.0));
  MeshMover mover(mesh, motion);
  CHECK_FALSE(mover.run());
  CHECK(mover.failed());
  CHECK(mover.reached() < 1.0);
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  CHECK(r.ok());
  // (The cycle over the same distance is the test above.)
}

TEST_CASE("the rotating ellipse turns 90 degrees with every state valid", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = rotating_ellipse();
  BoundaryMotion motion;
  motion.set(4, TagMotion::rotation_by(M_PI / 12.0, {0, 0, 0}));
  ValidatingListener listener;
  DynamicCycle cycle(mesh, motion, 6, DynamicCycleOptions<TriMesh>{}, nullptr, &listener);
  REQUIRE(cycle.run());
  // The ellipse's long axis is now along y: its vertices satisfy (x/0.2)^2 + (y/0.6)^2 = 1.
  double worst = 0;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_boundary(e) || mesh.tag(e) != 4) continue;
    const Vec3& p = mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)));
    worst = std::max(worst, std::fabs(std::sqrt(p[0] * p[0] / 0.04 + p[1] * p[1] / 0.36) - 1.0));
  }
  INFO("largest relative distance of an ellipse vertex from the rotated ellipse: " << worst);
  CHECK(worst < 0.02);
}

TEST_CASE("keep_rigid_surfaces: the turning ellipse keeps its boundary edges, its area to rounding", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = rotating_ellipse();
  const auto ellipse = [](const TriMesh& m, std::set<std::pair<std::int64_t, std::int64_t>>* edges) {
    double area = 0;
    for (EdgeHandle e : m.edges()) {
      if (!m.is_boundary(e) || m.tag(e) != 4) continue;
      const HalfedgeHandle h = m.halfedge_handle(e, 0);
      const VertexHandle a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
      edges->insert(std::minmax(m.id(a), m.id(b)));
      area += m.point(a)[0] * m.point(b)[1] - m.point(b)[0] * m.point(a)[1];
    }
    return std::fabs(area) / 2;
  };
  std::set<std::pair<std::int64_t, std::int64_t>> before, after;
  const double area0 = ellipse(mesh, &before);
  BoundaryMotion motion;
  motion.set(4, TagMotion::rotation_by(M_PI / 12.0, {0, 0, 0}));
  DynamicCycleOptions<TriMesh> options;
  options.keep_rigid_surfaces = true;
  ValidatingListener listener;
  DynamicCycle cycle(mesh, motion, 6, options, nullptr, &listener);
  REQUIRE(cycle.run());
  const double area1 = ellipse(mesh, &after);
  INFO(before.size() << " ellipse edges, area " << area0 << " -> " << area1);
  CHECK(after == before);
  CHECK(std::fabs(area1 - area0) < 1e-13 * area0);
  // The price: a triangle whose circumcenter encroaches on a kept edge is not refined by splitting
  // it, so the 30-degree bound does not hold beside the body (measured 24.0 degrees; 30.0 without).
  CHECK(listener.min_angle_at_cycle_end >= 20.0);
  CHECK(check_mesh(mesh).ok());
  for (VertexHandle v : mesh.vertices()) CHECK_FALSE(mesh.is_kept(v));
}

TEST_CASE("stepping the cycle and running it give the same mesh", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh a = disk_in_duct();
  TriMesh b = a;
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0));
  DynamicCycle run_all(a, motion, 1);
  run_all.run();
  DynamicCycle stepper(b, motion, 1);
  std::size_t steps = 0;
  while (stepper.step() != StepStatus::Done) ++steps;
  CHECK(steps > 10);
  CHECK(evomesh_test::mesh_difference(a, b) == "");
}

TEST_CASE("Jacobi by multigrid moves the disk one diameter in one round where short sweeps need two", "[cycle]") {
  evomesh_test::FloatingPointTrap trap;
  // A sweep cap of 10 reaches about three rings per solve, as 500 sweeps do on W4's 1.1e6
  // triangles (bench/README.md): the band runs out and the cycle needs more rounds (measured: 2
  // rounds of 3 sub-steps, sigma_min 0.130; by multigrid one sub-step, sigma_min 0.450).
  for (JacobiSolver solver : {JacobiSolver::Sweeps, JacobiSolver::Multigrid}) {
    DYNAMIC_SECTION(to_string(solver)) {
      TriMesh mesh = disk_in_duct();
      BoundaryMotion motion;
      motion.set(4, TagMotion::translation_by(0.5, 0.0));
      DynamicCycleOptions<TriMesh> options;
      options.motion.jacobi.solver = solver;
      options.motion.jacobi.max_sweeps = 10;
      ValidatingListener listener;
      DynamicCycle cycle(mesh, motion, 1, options, nullptr, &listener);
      REQUIRE(cycle.run());
      const CycleRecord& r = cycle.records().front();
      INFO("rounds " << r.rounds << ", sub-steps " << r.substeps << ", sigma_min " << r.sigma_min);
      if (solver == JacobiSolver::Multigrid) {
        CHECK(r.rounds == 1);
        CHECK(r.sigma_min > 0.4);
      } else {
        CHECK(r.rounds >= 2);
        CHECK(r.sigma_min < 0.15);  // the round stopped on the budget (cycle_motion_options)
      }
      CHECK(listener.min_angle_at_cycle_end >= 30.0 - 1e-9);
    }
  }
}
