// Plane-strain P2 elasticity (physics/elasticity.h): exact for uniform states, the orders of
// convergence on a smooth manufactured solution, a refused (singular) problem, and the strain energy
// density along a free surface with a cosine perturbation against the first-order analytic solution.
#include "physics/elasticity.h"
#include "physics/slab_mesh.h"
#include "physics/surface_diffusion.h"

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

constexpr double kE = 2.5, kNu = 0.3;

// The largest deviation of the P2 nodal displacements (vertices and mid-edge nodes) from u(x).
double max_nodal_error(const TriMesh& mesh, const ElasticSolution& s, const VectorField& u) {
  double worst = 0.0;
  for (core2d::VertexHandle v : mesh.vertices()) {
    const Point3 exact = u(mesh.position(v.idx()));
    worst = std::max(worst, norm(sub(exact, s.vertex_displacement[at(v.idx())])));
  }
  for (core2d::EdgeHandle e : mesh.edges()) {
    const auto m = mesh.calc_edge_midpoint(e);
    const Point3 exact = u({m[0], m[1], 0.0});
    worst = std::max(worst, norm(sub(exact, s.edge_displacement[at(e.idx())])));
  }
  return worst;
}

// The uniform state of a slab stretched along x by the strain e with a free top: sigma_yy = 0, so
// eps_yy = -nu / (1 - nu) e (plane strain) and sigma_xx = E e / (1 - nu^2).
Point3 uniaxial(const Point3& x, double e) { return {e * x[0], -kNu / (1.0 - kNu) * e * x[1], 0.0}; }

void require_uniform_stress(const TriMesh& mesh, const ElasticSolution& s, const Stress& expected, double w) {
  for (core2d::FaceHandle f : mesh.faces()) {
    for (int c = 0; c < 3; ++c) REQUIRE(s.element_stress[at(f.idx())][at(c)] == Approx(expected[at(c)]).margin(1e-10));
    REQUIRE(s.element_energy_density[at(f.idx())] == Approx(w).epsilon(1e-10));
  }
  for (core2d::VertexHandle v : mesh.vertices()) {
    for (int c = 0; c < 3; ++c) REQUIRE(s.vertex_stress[at(v.idx())][at(c)] == Approx(expected[at(c)]).margin(1e-10));
    REQUIRE(s.vertex_energy_density[at(v.idx())] == Approx(w).epsilon(1e-10));
  }
}

}  // namespace

TEST_CASE("uniform uniaxial tension of a slab is exact in P2 (rollers, displacement or traction)", "[physics][elasticity]") {
  FloatingPointTrap trap;
  SlabOptions slab;
  slab.length = 2.0;
  slab.height = 1.0;
  slab.nx = 7;
  slab.ny = 5;
  slab.grading = 1.5;
  const TriMesh mesh = make_slab_mesh(slab);
  const double e = 0.01, sigma = kE * e / (1.0 - kNu * kNu), w = 0.5 * sigma * e;
  ElasticityOptions options;
  options.young = kE;
  options.poisson = kNu;
  options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
  options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();

  SECTION("a prescribed normal displacement on the right") {
    options.boundary[SlabRight] = ElasticBoundaryCondition::roller(e * slab.length);
  }
  SECTION("a traction on the right") {
    options.boundary[SlabRight] = ElasticBoundaryCondition::traction_of(sigma, 0.0);
  }
  const ElasticSolution s = solve_elasticity(mesh, options);
  REQUIRE(s.status == ElasticityStatus::Solved);
  REQUIRE(max_nodal_error(mesh, s, [&](const Point3& x) { return uniaxial(x, e); }) < 1e-10);
  require_uniform_stress(mesh, s, {sigma, 0.0, 0.0}, w);
  REQUIRE(s.strain_energy == Approx(w * slab.length * slab.height).epsilon(1e-10));
}

TEST_CASE("rollers on slanted walls work in the walls' own bases", "[physics][elasticity]") {
  FloatingPointTrap trap;
  // The slab of the test above turned by 30 degrees about the origin: the rollers' normals are no
  // longer along the axes, so each roller node works in its rotated basis.
  SlabOptions slab;
  slab.length = 2.0;
  slab.nx = 6;
  slab.ny = 4;
  TriMesh mesh = make_slab_mesh(slab);
  const double c = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  for (core2d::VertexHandle v : mesh.vertices()) {
    const auto p = mesh.point(v);
    mesh.set_point(v, core2d::Vec3(c * p[0] - s30 * p[1], s30 * p[0] + c * p[1], 0.0));
  }
  const double e = 0.02;
  ElasticityOptions options;
  options.young = kE;
  options.poisson = kNu;
  options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
  options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  options.boundary[SlabRight] = ElasticBoundaryCondition::roller(e * slab.length);
  const ElasticSolution sol = solve_elasticity(mesh, options);
  REQUIRE(sol.status == ElasticityStatus::Solved);
  const auto exact = [&](const Point3& x) {
    const Point3 local{c * x[0] + s30 * x[1], -s30 * x[0] + c * x[1], 0.0};  // back to the slab's frame
    const Point3 u = uniaxial(local, e);
    return Point3{c * u[0] - s30 * u[1], s30 * u[0] + c * u[1], 0.0};
  };
  REQUIRE(max_nodal_error(mesh, sol, exact) < 1e-10);
  const double sigma = kE * e / (1.0 - kNu * kNu);
  for (core2d::VertexHandle v : mesh.vertices())
    REQUIRE(sol.vertex_energy_density[at(v.idx())] == Approx(0.5 * sigma * e).epsilon(1e-10));
}

TEST_CASE("conditions that leave a rigid motion free are refused as Singular", "[physics][elasticity]") {
  FloatingPointTrap trap;
  const TriMesh mesh = make_slab_mesh(SlabOptions{});
  ElasticityOptions options;
  options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();  // nothing stops a vertical translation
  options.boundary[SlabRight] = ElasticBoundaryCondition::traction_of(1.0, 0.0);
  REQUIRE(solve_elasticity(mesh, options).status == ElasticityStatus::Singular);
  options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  REQUIRE(solve_elasticity(mesh, options).status == ElasticityStatus::Solved);
}

namespace {

// A smooth manufactured solution on the unit square, with the body force that makes it exact:
//   u = (sin(a x) cos(b y), cos(a x) sin(b y) / 2),
//   f = -div sigma = mu (a^2 + b^2) u + (lambda + mu) (a + b / 2) (a sin(a x) cos(b y), b cos(a x) sin(b y)).
struct Manufactured {
  double a = 2.0, b = 3.0;
  double lambda = kE * kNu / ((1 + kNu) * (1 - 2 * kNu)), mu = kE / (2 * (1 + kNu));
  Point3 u(const Point3& x) const {
    return {std::sin(a * x[0]) * std::cos(b * x[1]), 0.5 * std::cos(a * x[0]) * std::sin(b * x[1]), 0.0};
  }
  Strain strain(const Point3& x) const {
    const double sa = std::sin(a * x[0]), ca = std::cos(a * x[0]), sb = std::sin(b * x[1]), cb = std::cos(b * x[1]);
    return {a * ca * cb, 0.5 * b * ca * cb, -b * sa * sb - 0.5 * a * sa * sb};
  }
  Point3 force(const Point3& x) const {
    const Point3 ux = u(x);
    const double sa = std::sin(a * x[0]), ca = std::cos(a * x[0]), sb = std::sin(b * x[1]), cb = std::cos(b * x[1]);
    const double g = (lambda + mu) * (a + 0.5 * b);
    return {mu * (a * a + b * b) * ux[0] + g * a * sa * cb, mu * (a * a + b * b) * ux[1] + g * b * ca * sb, 0.0};
  }
};

struct Errors {
  double l2 = 0.0, energy = 0.0;
};

Errors manufactured_errors(int n) {
  const Manufactured m;
  core2d::RectangleOptions r;
  r.nx = r.ny = n;
  const TriMesh mesh = core2d::make_rectangle_mesh(r);
  ElasticityOptions options;
  options.young = kE;
  options.poisson = kNu;
  for (int tag : {1, 2, 3}) options.boundary[tag] = ElasticBoundaryCondition::prescribed([&](const Point3& x) { return m.u(x); });
  options.body_force = [&](const Point3& x) { return m.force(x); };
  const ElasticSolution s = solve_elasticity(mesh, options);
  REQUIRE(s.status == ElasticityStatus::Solved);
  const TriangleQuadrature& q = degree5_quadrature();
  Errors err;
  for (core2d::FaceHandle f : mesh.faces()) {
    const auto corners = mesh.element_vertices(f.idx());
    const double area = mesh.element_measure(f.idx());
    for (std::size_t k = 0; k < q.points.size(); ++k) {
      const auto& L = q.points[k];
      Point3 x{0, 0, 0};
      for (int a = 0; a < 3; ++a) x = add(x, times(L[at(a)], mesh.position(corners[at(a)])));
      const Point3 du = sub(m.u(x), displacement_at(mesh, s, f, L));
      err.l2 += area * q.weights[k] * dot(du, du);
      const Strain exact = m.strain(x), h = strain_at(mesh, s, f, L);
      const Strain de{exact[0] - h[0], exact[1] - h[1], exact[2] - h[2]};
      err.energy += area * q.weights[k] * 2.0 * strain_energy_density(de, kE, kNu);
    }
  }
  err.l2 = std::sqrt(err.l2);
  err.energy = std::sqrt(err.energy);
  return err;
}

}  // namespace

TEST_CASE("P2 converges at order 3 in L2 and 2 in energy on a manufactured solution", "[physics][elasticity]") {
  FloatingPointTrap trap;
  std::vector<Errors> errors;
  const int sizes[] = {4, 8, 16, 32};
  for (int n : sizes) errors.push_back(manufactured_errors(n));
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order_l2 = std::log2(errors[i - 1].l2 / errors[i].l2);
    const double order_energy = std::log2(errors[i - 1].energy / errors[i].energy);
    std::printf("P2 manufactured: n %2d -> %2d  L2 %.3e -> %.3e (order %.3f)  energy %.3e -> %.3e (order %.3f)\n",
                sizes[i - 1], sizes[i], errors[i - 1].l2, errors[i].l2, order_l2, errors[i - 1].energy, errors[i].energy,
                order_energy);
    if (i + 1 == errors.size()) {
      REQUIRE(order_l2 > 2.85);
      REQUIRE(order_l2 < 3.15);
      REQUIRE(order_energy > 1.9);
      REQUIRE(order_energy < 2.1);
    }
  }
}

namespace {

// The cosine amplitude (2 / L) int_0^L f cos(k x) dx of values at the chain's points, by the
// trapezoidal rule on the chain's x (the chain spans a half wavelength, k L = pi).
double cosine_amplitude(const std::vector<Point3>& chain, const std::vector<double>& f, double k) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    const double dx = chain[i + 1][0] - chain[i][0];
    sum += 0.5 * dx * (f[i] * std::cos(k * chain[i][0]) + f[i + 1] * std::cos(k * chain[i + 1][0]));
  }
  return 2.0 * sum / (chain.back()[0] - chain.front()[0]);
}

}  // namespace

// The first-order perturbation (derived in physics/README.md): a surface y = H + A cos(k x) of a thick
// solid under the far-field stress sigma along x carries sigma_tt = sigma (1 - 2 A k cos(k x)), and a
// traction-free surface in plane strain has w = (1 - nu^2) sigma_tt^2 / (2 E), so
//   w(x) = w0 (1 - 4 A k cos(k x)) + O((A k)^2),   w0 = (1 - nu^2) sigma^2 / (2 E).
// The surface strain energy density w along the chain against the first-order theory
// w = w0 (1 - 4 A k cos kx) (physics/README.md): the cosine amplitude of w / w0 - 1 and the largest
// pointwise deviation from the theory; e the applied strain.
struct SurfaceEnergy {
  double amplitude, worst;
};
SurfaceEnergy surface_energy(const TriMesh& mesh, const std::vector<core2d::VertexHandle>& chain, const ElasticSolution& s, double e, double A, double k) {
  const std::vector<Point3> points = chain_points(mesh, chain);
  const std::vector<double> w = chain_values(s.vertex_energy_density, chain);
  const double sigma = kE * e / (1.0 - kNu * kNu), w0 = (1.0 - kNu * kNu) * sigma * sigma / (2.0 * kE);
  std::vector<double> relative(w.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    relative[i] = w[i] / w0 - 1.0;
    worst = std::max(worst, std::abs(relative[i] + 4.0 * A * k * std::cos(k * points[i][0])));
  }
  return {cosine_amplitude(points, relative, k), worst};
}

TEST_CASE("the strain energy density along a cosine surface under tension matches first-order theory", "[physics][elasticity]") {
  FloatingPointTrap trap;
  const double k = 2.0, A = 0.01 / k, e = 0.01;
  SlabOptions slab;
  slab.length = M_PI / k;  // a half wavelength between the mirror walls (the rollers)
  slab.height = 2.0 * M_PI / k;
  slab.nx = 32;
  slab.ny = 24;
  slab.grading = 2.5;
  slab.surface = [&](double x) { return A * std::cos(k * x); };
  const TriMesh mesh = make_slab_mesh(slab);
  ElasticityOptions options;
  options.young = kE;
  options.poisson = kNu;
  options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
  options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  options.boundary[SlabRight] = ElasticBoundaryCondition::roller(e * slab.length);
  const ElasticSolution s = solve_elasticity(mesh, options);
  REQUIRE(s.status == ElasticityStatus::Solved);
  const auto chain = boundary_chain(mesh, SlabTop);
  REQUIRE(chain.size() == at(slab.nx + 1));
  const SurfaceEnergy se = surface_energy(mesh, chain, s, e, A, k);
  const double amplitude = se.amplitude, worst = se.worst;
  std::printf("surface w: cosine amplitude of w/w0 - 1 = %.6f (first order -4 A k = %.6f, ratio %.4f); "
              "largest pointwise deviation %.2e (of 4 A k = %.2e)\n",
              amplitude, -4.0 * A * k, amplitude / (-4.0 * A * k), worst, 4.0 * A * k);
  REQUIRE(amplitude == Approx(-4.0 * A * k).epsilon(0.01));
  REQUIRE(worst < 0.05 * 4.0 * A * k);
}

TEST_CASE("the surface strain energy density on an unstructured Delaunay mesh of the cosine slab", "[physics][elasticity]") {
  FloatingPointTrap trap;
  // The same problem as above, meshed by the constrained Delaunay mesher: the top a densely sampled
  // polyline, fine surface spacing, the interior graded from the boundary spacing (section 3).
  const double k = 2.0, A = 0.01 / k, e = 0.01, L = M_PI / k, H = 2.0 * M_PI / k;
  core2d::PlanarDomain domain;
  domain.name = "cosine-slab";
  domain.tag_names = {{SlabLeft, "left"}, {SlabRight, "right"}, {SlabBottom, "bottom"}, {SlabTop, "top"}};
  core2d::DomainPiece bottom, right, top, left;
  bottom.tag = SlabBottom;
  bottom.a = core2d::Vec3(0, 0, 0);
  bottom.b = core2d::Vec3(L, 0, 0);
  right.tag = SlabRight;
  right.a = bottom.b;
  right.b = core2d::Vec3(L, H - A, 0);
  top.tag = SlabTop;
  top.kind = core2d::CurveKind::Polyline;
  for (int i = 0; i <= 2000; ++i) {
    const double x = L * (1.0 - i / 2000.0);
    top.samples.emplace_back(i == 2000 ? 0.0 : x, H + A * std::cos(k * x), 0.0);
  }
  left.tag = SlabLeft;
  left.a = core2d::Vec3(0, H + A, 0);
  left.b = core2d::Vec3(0, 0, 0);
  domain.loops = {{bottom, right, top, left}};
  core2d::MesherOptions mesher(L / 4, L / 8);
  mesher.tag_size[SlabTop] = L / 32;
  mesher.rho_from_boundary = true;
  const TriMesh mesh = core2d::mesh_domain(domain, mesher);
  ElasticityOptions options;
  options.young = kE;
  options.poisson = kNu;
  options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
  options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
  options.boundary[SlabRight] = ElasticBoundaryCondition::roller(e * L);
  const ElasticSolution s = solve_elasticity(mesh, options);
  REQUIRE(s.status == ElasticityStatus::Solved);
  const auto chain = boundary_chain(mesh, SlabTop);
  REQUIRE(chain.size() > 30);
  const std::vector<Point3> points = chain_points(mesh, chain);
  REQUIRE(points.front()[0] == 0.0);
  REQUIRE(points.back()[0] == L);
  const SurfaceEnergy se = surface_energy(mesh, chain, s, e, A, k);
  const double amplitude = se.amplitude, worst = se.worst;
  std::printf("surface w, Delaunay mesh (%zu triangles, %zu surface vertices): amplitude ratio %.4f; largest pointwise "
              "deviation %.2e (of 4 A k = %.2e)\n",
              mesh.n_faces(), chain.size(), amplitude / (-4.0 * A * k), worst, 4.0 * A * k);
  REQUIRE(amplitude == Approx(-4.0 * A * k).epsilon(0.01));
  REQUIRE(worst < 0.05 * 4.0 * A * k);
}

TEST_CASE("the cost of a large P2 solve", "[.][validate][physics]") {
  FloatingPointTrap trap;
  for (int n : {32, 64, 128}) {
    SlabOptions slab;
    slab.length = 4.0;
    slab.nx = 2 * n;
    slab.ny = n / 2;
    slab.surface = [](double x) { return 0.01 * std::cos(M_PI * x); };
    const TriMesh mesh = make_slab_mesh(slab);
    ElasticityOptions options;
    options.boundary[SlabLeft] = ElasticBoundaryCondition::roller();
    options.boundary[SlabBottom] = ElasticBoundaryCondition::roller();
    options.boundary[SlabRight] = ElasticBoundaryCondition::roller(0.01);
    const auto start = std::chrono::steady_clock::now();
    const ElasticSolution s = solve_elasticity(mesh, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE(s.status == ElasticityStatus::Solved);
    std::printf("P2 solve: %zu triangles, %d unknowns: %.3f s\n", mesh.n_faces(), s.n_unknowns, seconds);
  }
}
