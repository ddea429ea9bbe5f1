// Edge collapse and coarsening to rho.
#include "core2d/check.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/edge_collapse.h"
#include "core2d/mesh_info.h"
#include "core2d/rectangle_mesh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

void require_ok(const TriMesh& mesh) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
}

// Checks the faces around the survivor after every collapse.
struct LocalChecker : OperationObserver {
  TriMesh* mesh = nullptr;
  std::size_t collapses = 0;
  void on_operation(const OperationEvent& e) override {
    if (e.kind != OperationKind::Collapse || !e.applied()) return;
    ++collapses;
    for (VertexHandle v : mesh->vertices())
      if (mesh->id(v) == e.vertices[1]) {
        std::vector<FaceHandle> faces(mesh->vf_begin(v), mesh->vf_end(v));
        const CheckReport r = check_local(*mesh, faces);
        INFO(r.to_string());
        REQUIRE(r.ok());
        return;
      }
    FAIL("the survivor is gone");
  }
};

bool on_segment_line(const BoundaryCurve& c, const Vec3& p) {
  const Vec3 d = c.b - c.a, w = p - c.a;
  return d[0] * w[1] - d[1] * w[0] == 0.0;
}

}  // namespace

TEST_CASE("collapse rules: corners stay, boundary vertices move only along their curve", "[collapse]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = o.ny = 4;
  TriMesh mesh = make_rectangle_mesh(o);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.25);
  const CollapseOptions options;
  for (HalfedgeHandle h : mesh.halfedges()) {
    const VertexHandle v0 = mesh.from_vertex_handle(h), v1 = mesh.to_vertex_handle(h);
    const Refusal why = can_collapse_edge(mesh, h, mesh.point(v1), options);
    if (mesh.is_corner(v0)) CHECK(why == Refusal::Boundary);
    if (mesh.is_boundary(v0) && !mesh.is_boundary(v1)) CHECK(why == Refusal::Boundary);
    if (mesh.is_boundary(v0) && mesh.is_boundary(v1) && !mesh.is_boundary(mesh.edge_handle(h))) CHECK(why == Refusal::Boundary);
  }
  // An interior vertex may not move off its place when it collapses onto a boundary vertex.
  for (HalfedgeHandle h : mesh.halfedges())
    if (!mesh.is_boundary(mesh.from_vertex_handle(h)) && mesh.is_boundary(mesh.to_vertex_handle(h))) {
      const Vec3 mid = 0.5 * (mesh.point(mesh.from_vertex_handle(h)) + mesh.point(mesh.to_vertex_handle(h)));
      CHECK(can_collapse_edge(mesh, h, mid, options) == Refusal::Boundary);
    }
}

TEST_CASE("a collapse that would invert a triangle is refused", "[collapse]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh();
  // Move an interior vertex next to a neighbour, then try collapsing a far vertex onto it across.
  std::size_t refused_inversion = 0;
  for (HalfedgeHandle h : mesh.halfedges()) {
    const VertexHandle v0 = mesh.from_vertex_handle(h);
    if (mesh.is_boundary(v0)) continue;
    // Collapse v0 to a position far away along the edge direction: 3 edge lengths beyond v1.
    const Vec3 far = mesh.point(mesh.to_vertex_handle(h)) + 3.0 * (mesh.point(mesh.to_vertex_handle(h)) - mesh.point(v0));
    if (mesh.is_boundary(mesh.to_vertex_handle(h))) continue;
    if (can_collapse_edge(mesh, h, far, CollapseOptions{0.0, 0.1, true}) == Refusal::Inversion) ++refused_inversion;
  }
  CHECK(refused_inversion > 0);
}

TEST_CASE("thousands of random collapses and swaps keep the mesh valid", "[collapse][property]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.05, 0, true, {}});
  require_ok(mesh);
  std::mt19937_64 rng(12345);
  std::size_t applied = 0;
  CollapseOptions options;
  options.min_angle_deg = 5.0;
  for (int i = 0; i < 6000; ++i) {
    std::uniform_int_distribution<int> pick(0, static_cast<int>(mesh.n_edges()) - 1);
    const EdgeHandle e(pick(rng));
    if (mesh.status(e).deleted()) continue;
    CollapsePlan plan;
    if (plan_collapse(mesh, e, options, &plan) != Refusal::None) continue;
    const VertexHandle survivor = collapse_edge(mesh, plan);
    std::vector<FaceHandle> faces(mesh.vf_begin(survivor), mesh.vf_end(survivor));
    const CheckReport r = check_local(mesh, faces);
    INFO(r.to_string());
    REQUIRE(r.ok());
    ++applied;
    if (applied % 500 == 0) {
      make_delaunay(mesh);
      require_ok(mesh);
    }
  }
  CHECK(applied > 2000);
  make_delaunay(mesh);
  require_ok(mesh);
  mesh.compact();
  require_ok(mesh);
}

TEST_CASE("coarsening to 4x the size divides the triangle count by about 16, keeping the geometry", "[coarsening]") {
  evomesh_test::FloatingPointTrap trap;
  const PlanarDomain domain = builtin_domain("disk-in-duct");
  const double h = 0.025;
  TriMesh mesh = mesh_domain(domain, MesherOptions{h, 0, true, {}});
  const std::size_t before = mesh.n_live_faces();
  const MeshInfo info_before = mesh_info(mesh);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 4 * h);
  LocalChecker checker;
  checker.mesh = &mesh;
  Coarsener coarsener(mesh, CoarseningOptions<TriMesh>{}, &checker);
  coarsener.run();
  make_delaunay(mesh);
  mesh.compact();
  require_ok(mesh);
  const std::size_t after = mesh.n_live_faces();
  const double ratio = static_cast<double>(before) / static_cast<double>(after);
  INFO("triangles " << before << " -> " << after << " ratio " << ratio << " collapses " << checker.collapses);
  CHECK(ratio > 10.0);
  CHECK(ratio < 24.0);
  // Corners, tags, holes, straight boundaries.
  const MeshInfo info_after = mesh_info(mesh);
  for (const auto& [tag, count] : info_before.tags) CHECK(info_after.tags.count(tag) == 1);
  int corners = 0;
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.is_corner(v)) {
      ++corners;
      const Vec3& p = mesh.point(v);
      CHECK(((p[0] == 0 || p[0] == 8) && (p[1] == 0 || p[1] == 2)));
    }
    if (!mesh.is_boundary(v) || mesh.is_corner(v)) continue;
    const BoundaryCurve& c = mesh.curves()[static_cast<std::size_t>(mesh.vertex_curve(v))];
    if (c.kind == CurveKind::Segment) CHECK(on_segment_line(c, mesh.point(v)));
    if (c.kind == CurveKind::Circle) CHECK(std::fabs((mesh.point(v) - c.center).norm() - c.radius) < 1e-14);
  }
  CHECK(corners == 4);
  // The hole survives: two boundary loops (Euler characteristic checked by check_mesh).
  CHECK(info_after.tags.at(4) >= 8);
}

TEST_CASE("the cycle's size rule marks a short edge among long ones, and the quality rule a flat triangle the size rule leaves", "[coarsening]") {
  evomesh_test::FloatingPointTrap trap;
  const auto make = [](double shift) {
    // An 8 x 8 union jack at rho = its spacing 0.125, the vertex at (0.5, 0.5) moved right by
    // `shift`: its edge to (0.625, 0.5) is 0.125 - shift long, the triangles beside it keep a long
    // longest edge (0.125 or more).
    TriMesh mesh = make_rectangle_mesh({0, 0, 1, 1, 8, 8, true});
    for (VertexHandle v : mesh.vertices()) {
      mesh.set_rho(v, 0.125);
      if (mesh.point(v) == Vec3(0.5, 0.5, 0)) mesh.set_point(v, Vec3(0.5 + shift, 0.5, 0));
    }
    mesh.set_has_rho(true);
    return mesh;
  };
  const auto marked = [](const TriMesh& mesh, const CoarseningMarker<TriMesh>& marker) {
    int n = 0;
    for (FaceHandle f : mesh.faces()) n += marker(mesh, f.idx()) > 0.0 ? 1 : 0;
    return n;
  };
  const CoarseningOptions<TriMesh> cycle = cycle_coarsening_options<TriMesh>();
  CHECK(cycle.size_factor == 0.8);
  CHECK(cycle.short_edge_factor == 0.7);
  {
    const TriMesh mesh = make(0.07);  // an edge of 0.055 < 0.7 rho; the angle opposite it 23.7 degrees
    CHECK(marked(mesh, size_marker(0.9)) == 0);  // static coarsening's rule: the longest edges are long
    CHECK(marked(mesh, size_marker(cycle.size_factor, cycle.short_edge_factor)) == 2);  // the two beside the short edge
  }
  {
    TriMesh mesh = make(0.07);
    CoarseningOptions<TriMesh> options;  // the static rule, which leaves it ...
    Coarsener<TriMesh>(mesh, options).run();
    CHECK(mesh.n_faces() == 128);
    options.quality_angle_deg = 25.0;  // ... and the cycle's quality rule, which does not
    Coarsener<TriMesh> coarsener(mesh, options);
    coarsener.run();
    CHECK(coarsener.n_collapses() >= 1);
    require_ok(mesh);
    CHECK(mesh_info(mesh).min_angle_deg > 23.8);
  }
}
