// The crack nucleation driver (physics/crack_nucleation.h): a short run of the demo's bar checks that
// the depression deepens at every step and that every state is a valid mesh within its angle
// bounds (the validity checker after every stage of every cycle and after every step), that the
// mesh is finer at the tip than far away, that step() and run() agree, and the measures on a known
// surface.
#include "physics/crack_nucleation.h"
#include "physics/slab_mesh.h"

#include <catch2/catch.hpp>

#include "core2d/check.h"
#include "core2d/mesh_info.h"
#include "tests/support/floating_point_trap.h"

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace evomesh;
using namespace evomesh::physics;
using evomesh::core2d::TriMesh;
using evomesh_test::FloatingPointTrap;

namespace {

// check_mesh at the end of every stage of every cycle.
class StageChecker : public CycleListener<TriMesh> {
public:
  void on_stage_end(int cycle, CycleStage stage, const TriMesh& mesh) override {
    const CheckReport report = core2d::check_mesh(mesh);
    INFO("cycle " << cycle << ", stage " << to_string(stage));
    REQUIRE(report.ok());
    ++stages;
  }
  int stages = 0;
};

// A shorter bar than the demo's, started deeper in the nonlinear regime and with longer steps so
// that a few steps show the growth: L = 16, H = 6, d = 0.3, dt = 0.5, 8 steps.
CrackNucleationOptions short_run() {
  CrackNucleationOptions o;
  o.length = 16.0;
  o.height = 6.0;
  o.depth = 0.3;
  o.max_time_step = 0.5;
  o.max_steps = 8;
  return o;
}

}  // namespace

TEST_CASE("a short crack nucleation run deepens at every step and every state is valid", "[physics][crack]") {
  FloatingPointTrap trap;
  const auto start = std::chrono::steady_clock::now();
  StageChecker checker;
  CrackNucleation run(short_run(), nullptr, &checker);
  REQUIRE(core2d::check_mesh(run.mesh()).ok());
  double depth = run.state().depth;
  REQUIRE(depth == Approx(0.3).epsilon(0.01));
  while (run.step() != StepStatus::Done) {
    const CrackStepRecord& r = run.records().back();
    const MeshInfo info = core2d::mesh_info(run.mesh());
    INFO("step " << r.step << ", t = " << r.state.time << ", depth " << r.state.depth);
    REQUIRE(core2d::check_mesh(run.mesh()).ok());
    REQUIRE(info.valid);
    CHECK(info.min_angle_deg >= 20.0);  // the cycle's coarsening takes what falls below 20 (enrichment's bound: 30)
    CHECK(info.max_angle_deg <= 130.0);
    REQUIRE(r.state.depth > depth);
    REQUIRE(r.step_ratio <= run.options().max_step_ratio * (1.0 + 1e-12));
    std::printf("crack step %d: t = %.3f, depth %.4f, tip curvature %.3f, %zu triangles (angles %.1f to %.1f), tip density %.2fx\n", r.step,
                r.state.time, r.state.depth, r.state.tip_curvature, r.state.elements, info.min_angle_deg, info.max_angle_deg,
                r.state.tip_density_ratio);
    depth = r.state.depth;
  }
  CHECK(run.stop() == CrackStop::Steps);
  CHECK(run.records().size() == 8);
  CHECK(checker.stages >= 8 * 6);
  CHECK(run.state().tip_density_ratio > 2.0);  // finer at the tip than a bar height away
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("short crack run: depth %.4f -> %.4f in %zu steps, %.1f s\n", run.initial().depth, run.state().depth, run.records().size(), seconds);
}

TEST_CASE("the crack driver: step() and run() make the same run", "[physics][crack]") {
  FloatingPointTrap trap;
  CrackNucleationOptions o = short_run();
  o.max_steps = 2;
  CrackNucleation stepped(o), ran(o);
  while (stepped.step() != StepStatus::Done) {
  }
  ran.run();
  REQUIRE(stepped.mesh().n_live_vertices() == ran.mesh().n_live_vertices());
  REQUIRE(stepped.mesh().n_live_faces() == ran.mesh().n_live_faces());
  for (core2d::VertexHandle v : stepped.mesh().vertices()) REQUIRE(stepped.mesh().point(v) == ran.mesh().point(v));
  CHECK(stepped.state().depth == ran.state().depth);
  CHECK(stepped.time() == ran.time());
}

TEST_CASE("crack measures on a known surface, the bar's boundary conditions and motion", "[physics][crack]") {
  FloatingPointTrap trap;
  // A structured slab with the surface y = H - A cos(pi x / L): its deepest point at x = 0 (a mirror
  // wall), A below the level H, the curvature -A (pi / L)^2 there.
  SlabOptions slab;
  slab.length = 4.0;
  slab.height = 2.0;
  slab.nx = 64;
  slab.ny = 16;
  const double A = 0.01;
  slab.surface = [&](double x) { return -A * std::cos(M_PI * x / slab.length); };
  TriMesh mesh = make_slab_mesh(slab);
  CrackNucleationOptions o;
  o.length = slab.length;
  o.height = slab.height;
  o.width = 0.5;
  const CrackState s = measure_crack(mesh, o, nullptr);
  CHECK(s.level == Approx(2.0));
  CHECK(s.depth == Approx(A));
  CHECK(s.tip[0] == 0.0);
  CHECK(s.tip_curvature == Approx(-A * std::pow(M_PI / slab.length, 2)).epsilon(0.01));
  CHECK(s.elements == mesh.n_live_faces());
  // The elasticity holds the bar: uniform tension in the flat case.
  slab.surface = nullptr;
  mesh = make_slab_mesh(slab);
  const ElasticSolution solution = solve_elasticity(mesh, crack_elasticity(o));
  REQUIRE(solution.status == ElasticityStatus::Solved);
  for (core2d::FaceHandle f : mesh.faces()) {
    CHECK(solution.element_stress[at(f.idx())][0] == Approx(o.stress).epsilon(1e-9));
    CHECK(std::abs(solution.element_stress[at(f.idx())][1]) < 1e-9);
  }
  // The motion: the top by the field, the sides sliding by it, the bottom fixed.
  const auto chain = boundary_chain(mesh, SlabTop);
  std::vector<Point3> d(chain.size(), Point3{0, 0, 0});
  d.front() = {0, 0.1, 0};
  d.back() = {0, -0.2, 0};
  const int field = write_surface_motion(mesh, chain, d, "surface_motion");
  const BoundaryMotion motion = crack_motion("surface_motion");
  CHECK(!motion.find(SlabBottom));
  REQUIRE(motion.find(SlabLeft));
  CHECK(motion.find(SlabLeft)->sliding);
  CHECK(!motion.find(SlabTop)->sliding);
  for (int j = 0; j < slab.ny; ++j) {
    const double y = mesh.position(slab_vertex(slab, 0, j))[1];
    CHECK(mesh.field(core2d::VertexHandle(slab_vertex(slab, 0, j)), field)[1] == Approx(0.1 * y / 2.0));
    CHECK(mesh.field(core2d::VertexHandle(slab_vertex(slab, slab.nx, j)), field)[1] == Approx(-0.2 * y / 2.0));
  }
}
