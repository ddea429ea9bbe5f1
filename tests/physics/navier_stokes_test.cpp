// Taylor-Hood P2-P1 Navier-Stokes (physics/navier_stokes.h) and the Schäfer-Turek benchmark
// (physics/schaefer_turek.h): exact Poiseuille flow with a do-nothing outflow and its wall force,
// the orders of convergence on manufactured Stokes and Navier-Stokes solutions, BDF2's order in
// time, the curved cells' area, the vorticity recovery, the transfer between meshes, and the
// benchmark 2D-1 (a coarse mesh here; the intervals on a fine one behind [validate]).
#include "physics/navier_stokes.h"
#include "physics/schaefer_turek.h"

#include "core2d/delaunay_mesher.h"
#include "core2d/planar_domain.h"
#include "core2d/rectangle_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace evomesh;
using namespace evomesh::physics;
using evomesh::core2d::TriMesh;
using evomesh_test::FloatingPointTrap;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Sets every velocity node and every pressure of a state from functions of position.
FlowState state_of(const TriMesh& mesh, const std::function<Point3(const Point3&)>& u, const std::function<double(const Point3&)>& p) {
  FlowState s;
  const std::vector<Point3> x = velocity_node_positions(mesh);
  const std::size_t nv = mesh.n_vertices();
  s.vertex_velocity.assign(nv, Point3{0, 0, 0});
  s.edge_velocity.assign(mesh.n_edges(), Point3{0, 0, 0});
  s.vertex_pressure.assign(nv, 0.0);
  for (core2d::VertexHandle v : mesh.vertices()) {
    s.vertex_velocity[at(v.idx())] = u(x[at(v.idx())]);
    s.vertex_pressure[at(v.idx())] = p(x[at(v.idx())]);
  }
  for (core2d::EdgeHandle e : mesh.edges()) s.edge_velocity[e.idx()] = u(x[nv + at(e.idx())]);
  return s;
}

// The largest nodal deviation of a state's velocity and pressure from functions of position.
std::pair<double, double> max_nodal_error(const TriMesh& mesh, const FlowState& s, const std::function<Point3(const Point3&)>& u,
                                          const std::function<double(const Point3&)>& p) {
  const std::vector<Point3> x = velocity_node_positions(mesh);
  const std::size_t nv = mesh.n_vertices();
  double worst_u = 0.0, worst_p = 0.0;
  for (core2d::VertexHandle v : mesh.vertices()) {
    worst_u = std::max(worst_u, norm(sub(u(x[at(v.idx())]), s.vertex_velocity[at(v.idx())])));
    worst_p = std::max(worst_p, std::abs(p(x[at(v.idx())]) - s.vertex_pressure[at(v.idx())]));
  }
  for (core2d::EdgeHandle e : mesh.edges())
    worst_u = std::max(worst_u, norm(sub(u(x[nv + at(e.idx())]), s.edge_velocity[at(e.idx())])));
  return {worst_u, worst_p};
}

constexpr double kH = 0.41, kL = 2.0, kU = 0.3, kNuChannel = 1e-3;
Point3 poiseuille(const Point3& x) { return {4.0 * kU * x[1] * (kH - x[1]) / (kH * kH), 0.0, 0.0}; }
double poiseuille_pressure(const Point3& x) { return 8.0 * kNuChannel * kU / (kH * kH) * (kL - x[0]); }

NavierStokesOptions channel_options() {
  NavierStokesOptions options;
  options.viscosity = kNuChannel;
  options.boundary[1] = FlowBoundaryCondition::prescribed([](const Point3& x, double) { return poiseuille(x); });
  options.boundary[3] = FlowBoundaryCondition::no_slip();
  options.boundary[2] = FlowBoundaryCondition::do_nothing();
  return options;
}

}  // namespace

TEST_CASE("Poiseuille flow leaves through a do-nothing outflow exactly, with the wall force of the pressure drop", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  core2d::RectangleOptions rectangle;
  rectangle.x1 = kL;
  rectangle.y1 = kH;
  rectangle.nx = 10;
  rectangle.ny = 4;
  const TriMesh structured = core2d::make_rectangle_mesh(rectangle);
  const TriMesh delaunay = core2d::mesh_domain(
      [] {
        core2d::PlanarDomain d = core2d::builtin_domain("square");
        for (auto& piece : d.loops[0]) {  // the unit square stretched to the channel
          piece.a = core2d::Vec3(piece.a[0] * kL, piece.a[1] * kH, 0);
          piece.b = core2d::Vec3(piece.b[0] * kL, piece.b[1] * kH, 0);
        }
        return d;
      }(),
      core2d::MesherOptions(0.08));
  for (const TriMesh* mesh : {&structured, &delaunay}) {
    SECTION(mesh == &structured ? "structured" : "Delaunay") {
      NavierStokes solver(*mesh, channel_options());
      const NewtonReport report = solver.solve_steady();
      REQUIRE(report.converged);
      const auto [eu, ep] = max_nodal_error(*mesh, solver.state(), poiseuille, poiseuille_pressure);
      REQUIRE(eu < 1e-10);
      REQUIRE(ep < 1e-10);
      REQUIRE(report.residual < 1e-12);
      // The walls carry the pressure drop: 2 nu (4 U / H) L = 8 nu U L / H along x, nothing along y.
      // The walls carry the pressure drop: 2 nu (4 U / H) L = 8 nu U L / H along x, nothing along y.
      // Their test function is 1 at the inflow's corners too, so it reaches onto the inflow's
      // corner edges and takes the force on the inflow there: -p(0) length / 6 each (the integral of a P2
      // vertex function along its edge).
      double corner_load = 0.0;
      for (core2d::EdgeHandle e : mesh->edges()) {
        if (!mesh->is_boundary(e) || mesh->tag(e) != 1) continue;
        const core2d::HalfedgeHandle h = mesh->halfedge_handle(e, 0);
        for (core2d::VertexHandle v : {mesh->from_vertex_handle(h), mesh->to_vertex_handle(h)})
          for (core2d::EdgeHandle g : mesh->ve_range(v))
            if (mesh->is_boundary(g) && mesh->tag(g) == 3) corner_load += poiseuille_pressure({0, 0, 0}) * mesh->calc_edge_length(e) / 6.0;
      }
      const FlowForce walls = solver.force(3);
      REQUIRE(walls.x == Approx(8.0 * kNuChannel * kU * kL / kH - corner_load).epsilon(1e-9));
      REQUIRE(std::abs(walls.y) < 1e-12);
      REQUIRE(solver.errors({}, {}, {}).divergence_l2 < 1e-10);
      // A time step from the steady state keeps it, with either convection.
      for (ConvectionTreatment treatment : {ConvectionTreatment::Extrapolated, ConvectionTreatment::Newton}) {
        NavierStokesOptions options = channel_options();
        options.time_convection = treatment;
        NavierStokes stepper(*mesh, options);
        stepper.set_state(solver.state());
        stepper.step(0.1);
        stepper.step(0.1);
        const auto [su, sp] = max_nodal_error(*mesh, stepper.state(), poiseuille, poiseuille_pressure);
        REQUIRE(su < 1e-10);
        REQUIRE(sp < 1e-10);
      }
    }
  }
}

namespace {

// A smooth divergence-free field on the unit square, u = (sin a cos b, -cos a sin b) with
// a = pi x, b = pi y, and p = cos a sin b + x: -nu lap u = 2 nu pi^2 u, (u . grad) u =
// (pi/2) (sin 2a, sin 2b).
Point3 vortex(const Point3& x) {
  const double a = M_PI * x[0], b = M_PI * x[1];
  return {std::sin(a) * std::cos(b), -std::cos(a) * std::sin(b), 0.0};
}
std::array<double, 4> vortex_gradient(const Point3& x) {  // du/dx, du/dy, dv/dx, dv/dy
  const double a = M_PI * x[0], b = M_PI * x[1];
  return {M_PI * std::cos(a) * std::cos(b), -M_PI * std::sin(a) * std::sin(b), M_PI * std::sin(a) * std::sin(b),
          -M_PI * std::cos(a) * std::cos(b)};
}
double vortex_pressure(const Point3& x) { return std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]) + x[0]; }

struct ManufacturedErrors {
  NavierStokes::Errors errors;
  double residual = 0;
  int unknowns = 0;
};

// Velocity on the left, bottom and top, the exact traction nu (grad u) n - p n on the right (x = 1).
ManufacturedErrors manufactured(int n, double nu, bool convection, bool all_velocity = false) {
  core2d::RectangleOptions rectangle;
  rectangle.nx = n;
  rectangle.ny = n;
  const TriMesh mesh = core2d::make_rectangle_mesh(rectangle);
  NavierStokesOptions options;
  options.viscosity = nu;
  options.convection = convection;
  const auto exact = [](const Point3& x, double) { return vortex(x); };
  options.boundary[1] = FlowBoundaryCondition::prescribed(exact);
  options.boundary[3] = FlowBoundaryCondition::prescribed(exact);
  if (all_velocity) {
    options.boundary[2] = FlowBoundaryCondition::prescribed(exact);
  } else {
    options.boundary[2] = FlowBoundaryCondition::traction_of([nu](const Point3& x, double) {
      const auto g = vortex_gradient(x);
      return Point3{nu * g[0] - vortex_pressure(x), nu * g[2], 0.0};
    });
  }
  options.body_force = [nu, convection](const Point3& x, double) {
    const double a = M_PI * x[0], b = M_PI * x[1];
    const Point3 u = vortex(x);
    Point3 f = times(2.0 * nu * M_PI * M_PI, u);
    if (convection) f = add(f, {0.5 * M_PI * std::sin(2 * a), 0.5 * M_PI * std::sin(2 * b), 0.0});
    f[0] += -M_PI * std::sin(a) * std::sin(b) + 1.0;  // grad p
    f[1] += M_PI * std::cos(a) * std::cos(b);
    return f;
  };
  NavierStokes solver(mesh, options);
  const NewtonReport report = solver.solve_steady();
  REQUIRE(report.converged);
  ManufacturedErrors out;
  // With every tag a Velocity, p is known up to a constant: the solver's has zero mean, so is the
  // reference's (the mean of cos a sin b + x over the square is 1/2).
  const auto reference_pressure = [all_velocity](const Point3& x) { return vortex_pressure(x) - (all_velocity ? 0.5 : 0.0); };
  out.errors = solver.errors(vortex, vortex_gradient, reference_pressure);
  out.residual = report.residual;
  out.unknowns = solver.n_unknowns();
  return out;
}

void require_orders(const char* name, double nu, bool convection, bool all_velocity) {
  std::vector<ManufacturedErrors> e;
  const int sizes[] = {4, 8, 16, 32};
  for (int n : sizes) e.push_back(manufactured(n, nu, convection, all_velocity));
  for (std::size_t i = 1; i < e.size(); ++i) {
    const double ou = std::log2(e[i - 1].errors.velocity_l2 / e[i].errors.velocity_l2);
    const double oh = std::log2(e[i - 1].errors.velocity_h1 / e[i].errors.velocity_h1);
    const double op = std::log2(e[i - 1].errors.pressure_l2 / e[i].errors.pressure_l2);
    const double od = std::log2(e[i - 1].errors.divergence_l2 / e[i].errors.divergence_l2);
    std::printf("%s: n %2d -> %2d (%d unknowns)  u L2 %.2e (order %.2f)  u H1 %.2e (%.2f)  p L2 %.2e (%.2f)  div u L2 %.2e (%.2f)\n",
                name, sizes[i - 1], sizes[i], e[i].unknowns, e[i].errors.velocity_l2, ou, e[i].errors.velocity_h1, oh,
                e[i].errors.pressure_l2, op, e[i].errors.divergence_l2, od);
    if (i + 1 == e.size()) {
      REQUIRE(ou > 2.85);
      REQUIRE(ou < 3.2);
      REQUIRE(oh > 1.9);
      REQUIRE(op > 1.85);
      REQUIRE(od > 1.9);
    }
    REQUIRE(e[i].residual < 1e-9);
  }
  // The divergence is small, not zero: Taylor-Hood holds div u = 0 against P1 only, so div u is of
  // the size of the gradient's error (|div e| <= sqrt 2 |grad e|), and at order 2 above.
  REQUIRE(e.back().errors.divergence_l2 < e.back().errors.velocity_h1);
}

}  // namespace

TEST_CASE("Stokes converges at order 3 (velocity L2), 2 (velocity H1, pressure L2) on a manufactured solution", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  require_orders("Stokes, traction on the right", 1.0, false, false);
  require_orders("Stokes, velocity everywhere (pressure pinned, zero mean)", 1.0, false, true);
}

TEST_CASE("Navier-Stokes (Newton) converges at the same orders on a manufactured solution", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  require_orders("Navier-Stokes nu = 0.02", 0.02, true, false);
}

TEST_CASE("BDF2 is second order in time (BDF1 start, extrapolated or Newton convection)", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  // u = sin(t) U(y) along x, p = 0: exact in P2 in space, so the error is the time stepping's; the
  // forcing is f = cos(t) U + nu sin(t) 8 U_m / H^2.
  core2d::RectangleOptions rectangle;
  rectangle.x1 = kL;
  rectangle.y1 = kH;
  rectangle.nx = 6;
  rectangle.ny = 3;
  const TriMesh mesh = core2d::make_rectangle_mesh(rectangle);
  for (ConvectionTreatment treatment : {ConvectionTreatment::Extrapolated, ConvectionTreatment::Newton}) {
    NavierStokesOptions options = channel_options();
    options.time_convection = treatment;
    options.boundary[1] = FlowBoundaryCondition::prescribed([](const Point3& x, double t) { return times(std::sin(t), poiseuille(x)); });
    options.body_force = [](const Point3& x, double t) {
      Point3 f = times(std::cos(t), poiseuille(x));
      f[0] += kNuChannel * std::sin(t) * 8.0 * kU / (kH * kH);
      return f;
    };
    std::vector<double> error;
    for (int steps : {10, 20, 40}) {
      NavierStokes solver(mesh, options);
      for (int k = 0; k < steps; ++k) solver.step(1.0 / steps);
      REQUIRE(solver.state().time == Approx(1.0));
      error.push_back(max_nodal_error(mesh, solver.state(), [](const Point3& x) { return times(std::sin(1.0), poiseuille(x)); },
                                      [](const Point3&) { return 0.0; })
                          .first);
    }
    const double order = std::log2(error[1] / error[2]);
    std::printf("BDF2 (%s): errors at t = 1 with 10, 20, 40 steps: %.3e %.3e %.3e (order %.2f)\n",
                treatment == ConvectionTreatment::Newton ? "Newton" : "extrapolated", error[0], error[1], error[2], order);
    REQUIRE(order > 1.85);
    REQUIRE(order < 2.3);
  }
}

TEST_CASE("the curved cells at the cylinder give the domain's area to O(h^4)", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  const double exact = 2.2 * 0.41 - M_PI * 0.05 * 0.05;
  std::vector<double> curved_error, straight_error;
  for (double h : {0.02, 0.01, 0.005}) {
    SchaeferTurekMeshOptions m;
    m.size = 0.08;
    m.cylinder_size = h;
    const TriMesh mesh = make_schaefer_turek_mesh(m);
    NavierStokesOptions options = schaefer_turek_options(0.3);
    NavierStokes curved(mesh, options);
    options.curved_boundary = false;
    NavierStokes straight(mesh, options);
    curved_error.push_back(std::abs(curved.domain_area() - exact));
    straight_error.push_back(std::abs(straight.domain_area() - exact));
    // The mid-edge nodes of the cylinder's edges are on the circle.
    const std::vector<Point3> x = velocity_node_positions(mesh);
    for (core2d::EdgeHandle e : mesh.edges()) {
      if (!mesh.is_boundary(e) || mesh.tag(e) != kBodyTag) continue;
      const Point3 p = x[mesh.n_vertices() + at(e.idx())];
      REQUIRE(std::hypot(p[0] - 0.2, p[1] - 0.2) == Approx(0.05).epsilon(1e-14));
    }
  }
  for (std::size_t i = 1; i < curved_error.size(); ++i) {
    const double curved_order = std::log2(curved_error[i - 1] / curved_error[i]);
    const double straight_order = std::log2(straight_error[i - 1] / straight_error[i]);
    std::printf("domain area: cylinder spacing halved: straight error %.3e (order %.2f), curved %.3e (order %.2f)\n",
                straight_error[i], straight_order, curved_error[i], curved_order);
    REQUIRE(straight_order == Approx(2.0).margin(0.25));
    REQUIRE(curved_order == Approx(4.0).margin(0.35));
    REQUIRE(curved_error[i] < 1e-3 * straight_error[i]);
  }
}

TEST_CASE("the recovered vorticity is exact for quadratic velocities", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  const TriMesh mesh = core2d::mesh_domain(core2d::builtin_domain("square"), core2d::MesherOptions(0.15));
  const auto u = [](const Point3& x) { return Point3{x[0] * x[0] + 2 * x[0] * x[1] - x[1] * x[1], 3 * x[0] * x[1] - x[1], 0.0}; };
  NavierStokes solver(mesh, NavierStokesOptions{});
  solver.set_state(state_of(mesh, u, [](const Point3&) { return 0.0; }));
  const std::vector<double> omega = solver.vertex_vorticity();
  for (core2d::VertexHandle v : mesh.vertices()) {
    const Point3 x = mesh.position(v.idx());
    REQUIRE(omega[at(v.idx())] == Approx(3 * x[1] - (2 * x[0] - 2 * x[1])).margin(1e-11));  // dv/dx - du/dy
  }
}

TEST_CASE("transfer: a quadratic velocity and a linear pressure move exactly between meshes", "[physics][navier-stokes]") {
  FloatingPointTrap trap;
  const auto u = [](const Point3& x) { return Point3{x[0] * x[0] - 2 * x[0] * x[1] + 0.5, x[1] * x[1] + 3 * x[0] - x[0] * x[1], 0.0}; };
  const auto p = [](const Point3& x) { return 2 * x[0] - x[1] + 0.25; };
  core2d::RectangleOptions rectangle;
  rectangle.nx = 5;
  rectangle.ny = 4;
  const TriMesh old_mesh = core2d::make_rectangle_mesh(rectangle);
  const TriMesh new_mesh = core2d::mesh_domain(core2d::builtin_domain("square"), core2d::MesherOptions(0.07));
  NavierStokes old_solver(old_mesh, NavierStokesOptions{});
  TransferReport report;
  const FlowState moved = transfer(old_solver, state_of(old_mesh, u, p), new_mesh, true, &report);
  REQUIRE(report.n_nodes == new_mesh.n_vertices() + new_mesh.n_edges());
  REQUIRE(report.n_outside == 0);
  const auto [eu, ep] = max_nodal_error(new_mesh, moved, u, p);
  REQUIRE(eu < 1e-12);
  REQUIRE(ep < 1e-12);

  // On the channel, onto itself (curved cells too) the transfer is the identity, and onto a finer
  // mesh a smooth field moves with the interpolation error.
  SchaeferTurekMeshOptions coarse;
  coarse.size = 0.08;
  coarse.cylinder_size = 0.02;
  const TriMesh channel = make_schaefer_turek_mesh(coarse);
  SchaeferTurekMeshOptions fine = coarse;
  fine.cylinder_size = 0.01;
  const TriMesh finer = make_schaefer_turek_mesh(fine);
  const auto smooth = [](const Point3& x) { return Point3{std::sin(3 * x[0]) * x[1], std::cos(2 * x[1]) + x[0], 0.0}; };
  NavierStokes channel_solver(channel, schaefer_turek_options(0.3));
  const FlowState original = state_of(channel, smooth, p);
  const FlowState same = transfer(channel_solver, original, channel, true, &report);
  REQUIRE(report.n_outside == 0);
  const auto [iu, ip] = max_nodal_error(channel, same, [&](const Point3& x) { return smooth(x); }, p);
  REQUIRE(iu < 1e-12);
  REQUIRE(ip < 1e-12);
  const FlowState onto_finer = transfer(channel_solver, original, finer, true, &report);
  REQUIRE(report.n_outside == 0);
  REQUIRE(max_nodal_error(finer, onto_finer, smooth, p).first < 2e-4);
}

namespace {

// c_L = 1.02 sin(2 pi t / T) with T = 1/3 (St = 0.1 / (T U_mean) = 0.3 at U_m = 1.5), c_D = 3.2 +
// 0.02 cos(4 pi t / T), Delta p = 2.48 - 0.1 sin(2 pi t / T) (2.48 + 0.1 half a period after a
// lift maximum); sampled every T / 37, six periods; c_L raised by `jump` at every 10th sample.
std::vector<SheddingSample> synthetic_shedding(double jump) {
  const double T = 1.0 / 3.0;
  std::vector<SheddingSample> samples;
  for (int k = 0; k <= 37 * 6; ++k) {
    const double t = 1.0 + k * T / 37.0, phase = 2 * M_PI * t / T;
    samples.push_back({t, 3.2 + 0.02 * std::cos(2 * phase), 1.02 * std::sin(phase) + (k % 10 == 0 ? jump : 0.0), 2.48 - 0.1 * std::sin(phase)});
  }
  return samples;
}

}  // namespace

TEST_CASE("the shedding measures of a known periodic series", "[physics][schaefer-turek]") {
  FloatingPointTrap trap;
  const double T = 1.0 / 3.0;
  const std::vector<SheddingSample> samples = synthetic_shedding(0.0);
  const SheddingMeasures m = measure_shedding(samples, 1.5);
  REQUIRE(m.periodic);
  REQUIRE(m.period == Approx(T).epsilon(1e-4));
  REQUIRE(m.strouhal == Approx(0.3).epsilon(1e-4));
  REQUIRE(m.max_lift_coefficient == Approx(1.02).epsilon(1e-3));
  REQUIRE(m.max_drag_coefficient == Approx(3.22).epsilon(1e-3));
  REQUIRE(m.pressure_difference == Approx(2.58).epsilon(1e-3));
  REQUIRE(m.drift < 1e-6);
  REQUIRE_FALSE(measure_shedding(std::vector<SheddingSample>(samples.begin(), samples.begin() + 40), 1.5).periodic);
}

TEST_CASE("Schäfer-Turek 2D-1 on a coarse graded mesh", "[physics][navier-stokes][schaefer-turek]") {
  FloatingPointTrap trap;
  const auto start = std::chrono::steady_clock::now();
  SchaeferTurekMeshOptions m;
  m.size = 0.04;
  m.cylinder_size = 0.008;
  const TriMesh mesh = make_schaefer_turek_mesh(m);
  NavierStokes solver(mesh, schaefer_turek_options(0.3));
  const NewtonReport report = solver.solve_steady();
  REQUIRE(report.converged);
  REQUIRE(report.iterations <= 8);
  const SchaeferTurekMeasures st = measure_schaefer_turek(solver, 0.3);
  const double seconds = seconds_since(start);
  std::printf("2D-1 coarse: Newton corrections (max |du| / max |u|):");
  for (double c : report.corrections) std::printf(" %.1e", c);
  std::printf("; final residual %.1e\n", report.residual);
  std::printf("2D-1 coarse: %zu vertices, %d unknowns, %d Newton iterations: c_D %.5f c_L %.6f Delta p %.5f (%.2f s: "
              "analyse %.3f, factorise %.3f per factorisation)\n",
              mesh.n_live_vertices(), solver.n_unknowns(), report.iterations, st.drag_coefficient, st.lift_coefficient,
              st.pressure_difference, seconds, solver.cost().analyze_seconds,
              solver.cost().factorize_seconds / solver.cost().n_factorizations);
  REQUIRE(st.drag_coefficient == Approx(5.58).epsilon(0.01));
  REQUIRE(st.lift_coefficient > 0.005);
  REQUIRE(st.lift_coefficient < 0.02);
  REQUIRE(st.pressure_difference == Approx(0.1174).epsilon(0.01));
  // The vorticity is largest on the cylinder, where the boundary layer is.
  const std::vector<double> omega = solver.vertex_vorticity();
  double on_body = 0.0, elsewhere = 0.0;
  for (core2d::VertexHandle v : mesh.vertices()) {
    const Point3 x = mesh.position(v.idx());
    const bool body = std::hypot(x[0] - 0.2, x[1] - 0.2) < 0.0501;
    (body ? on_body : elsewhere) = std::max(body ? on_body : elsewhere, std::abs(omega[at(v.idx())]));
  }
  REQUIRE(on_body > elsewhere);
}

TEST_CASE("Schäfer-Turek 2D-1 within the benchmark's intervals", "[.][validate][physics][schaefer-turek]") {
  FloatingPointTrap trap;
  struct Run { double size, cylinder; };
  for (const Run run : {Run{0.03, 0.003}, Run{0.02, 0.002}, Run{0.015, 0.0015}}) {
    const auto start = std::chrono::steady_clock::now();
    SchaeferTurekMeshOptions m;
    m.size = run.size;
    m.cylinder_size = run.cylinder;
    const TriMesh mesh = make_schaefer_turek_mesh(m);
    const double mesh_seconds = seconds_since(start);
    NavierStokes solver(mesh, schaefer_turek_options(0.3));
    const NewtonReport report = solver.solve_steady();
    REQUIRE(report.converged);
    const SchaeferTurekMeasures st = measure_schaefer_turek(solver, 0.3);
    std::printf("2D-1 size %.3f cylinder %.4f: %zu vertices, %d unknowns, %zu nonzeros, %d Newton: c_D %.5f c_L %.6f "
                "Delta p %.5f (%.1f s, mesh %.1f s, analyse %.2f s, factorise %.2f s each)\n",
                run.size, run.cylinder, mesh.n_live_vertices(), solver.n_unknowns(), solver.cost().n_nonzeros, report.iterations,
                st.drag_coefficient, st.lift_coefficient, st.pressure_difference, seconds_since(start), mesh_seconds,
                solver.cost().analyze_seconds, solver.cost().factorize_seconds / solver.cost().n_factorizations);
    REQUIRE(st.drag_coefficient >= 5.57);
    REQUIRE(st.drag_coefficient <= 5.59);
    REQUIRE(st.lift_coefficient >= 0.0104);
    REQUIRE(st.lift_coefficient <= 0.0110);
    REQUIRE(st.pressure_difference >= 0.1172);
    REQUIRE(st.pressure_difference <= 0.1176);
  }
}

namespace {

// Steps the solver to end_time, appending the measures after every step and printing them every
// `every` steps.
void run_shedding(NavierStokes& solver, double dt, double end_time, std::vector<SheddingSample>& samples, int every,
                  std::chrono::steady_clock::time_point start) {
  const double max_inflow = 1.5;
  int k = 0;
  while (solver.state().time < end_time - 0.5 * dt) {
    solver.step(dt);
    const SchaeferTurekMeasures st = measure_schaefer_turek(solver, max_inflow);
    samples.push_back({solver.state().time, st.drag_coefficient, st.lift_coefficient, st.pressure_difference});
    if (++k % every == 0) {
      const SheddingMeasures sm = measure_shedding(samples, max_inflow);
      std::printf("t %6.3f  c_D %.4f c_L %+.4f dp %.4f | periodic %d St %.4f c_D,max %.4f c_L,max %.4f dp(T/2) %.4f drift %.1e (%.0f s)\n",
                  solver.state().time, st.drag_coefficient, st.lift_coefficient, st.pressure_difference, sm.periodic ? 1 : 0,
                  sm.strouhal, sm.max_drag_coefficient, sm.max_lift_coefficient, sm.pressure_difference, sm.drift, seconds_since(start));
      std::fflush(stdout);
    }
  }
}

}  // namespace

// From rest on a moderate mesh to periodic shedding (dt = 0.01), then the two last states
// transferred onto a finer mesh and BDF2 continued there at dt = 0.005 (a variable step, omega =
// 1/2): the transfer the adaptation will use, and the measures of the finer run.
TEST_CASE("Schäfer-Turek 2D-2: BDF2 from rest to periodic shedding", "[.][shedding][physics][schaefer-turek]") {
  FloatingPointTrap trap;
  const auto start = std::chrono::steady_clock::now();
  const double max_inflow = 1.5;
  SchaeferTurekMeshOptions m;
  m.size = 0.03;
  m.cylinder_size = 0.003;
  m.wake_size = 0.015;
  const TriMesh mesh = make_schaefer_turek_mesh(m);
  NavierStokes solver(mesh, schaefer_turek_options(max_inflow));
  std::printf("2D-2 stage 1: %zu vertices, %d unknowns, dt 0.01\n", mesh.n_live_vertices(), solver.n_unknowns());
  std::vector<SheddingSample> samples;
  run_shedding(solver, 0.01, 5.0, samples, 25, start);
  SheddingMeasures sm = measure_shedding(samples, max_inflow);
  std::printf("2D-2 stage 1 at t = 5: St %.4f c_D,max %.4f c_L,max %.4f Delta p %.4f (%.0f s; factorise %.3f s each)\n", sm.strouhal,
              sm.max_drag_coefficient, sm.max_lift_coefficient, sm.pressure_difference, seconds_since(start),
              solver.cost().factorize_seconds / solver.cost().n_factorizations);
  REQUIRE(sm.periodic);

  SchaeferTurekMeshOptions f;
  f.size = 0.02;
  f.cylinder_size = 0.002;
  f.wake_size = 0.008;
  const TriMesh finer = make_schaefer_turek_mesh(f);
  NavierStokes fine(finer, schaefer_turek_options(max_inflow));
  // The previous state is the solver's last but one: step once more on the coarse mesh and keep
  // both.
  const FlowState before = solver.state();
  solver.step(0.01);
  const FlowState now = transfer(solver, solver.state(), finer);
  const FlowState previous = transfer(solver, before, finer);
  fine.set_state(now, &previous, 0.01);
  std::printf("2D-2 stage 2: %zu vertices, %d unknowns, dt 0.005 from t = %.2f\n", finer.n_live_vertices(), fine.n_unknowns(),
              fine.state().time);
  std::vector<SheddingSample> fine_samples;
  run_shedding(fine, 0.005, 6.5, fine_samples, 20, start);
  sm = measure_shedding(fine_samples, max_inflow);
  std::printf("2D-2 stage 2 at t = %.2f: St %.4f c_D,max %.4f c_L,max %.4f Delta p %.4f (%.0f s; factorise %.3f s each)\n",
              fine.state().time, sm.strouhal, sm.max_drag_coefficient, sm.max_lift_coefficient, sm.pressure_difference,
              seconds_since(start), fine.cost().factorize_seconds / fine.cost().n_factorizations);
  REQUIRE(sm.periodic);
}

TEST_CASE("the shedding measures ignore the small jumps an adaptation puts in the forces", "[physics][schaefer-turek]") {
  FloatingPointTrap trap;
  // The series of the test above with a jump of 0.01 in c_L every 10 samples (an adaptation every
  // 10 steps): local maxima at every jump, one oscillation per period all the same.
  const double T = 1.0 / 3.0;
  const std::vector<SheddingSample> samples = synthetic_shedding(0.01);
  const SheddingMeasures m = measure_shedding(samples, 1.5);
  REQUIRE(m.periodic);
  REQUIRE(m.period == Approx(T).epsilon(2e-2));
  REQUIRE(m.strouhal == Approx(0.3).epsilon(2e-2));
  REQUIRE(m.max_lift_coefficient == Approx(1.02).epsilon(1.5e-2));
}
