// Delaunay swaps, cavity insertion, point placement, enrichment (CPI) and the constrained Delaunay
// mesher.
#include "common/element_quality.h"
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/edge_flip.h"
#include "core2d/enrichment.h"
#include "core2d/mesh_info.h"
#include "core2d/point_location.h"
#include "core2d/point_placement.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/vertex_insert.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// Checks the faces an operation made, and fails the test with the problems.
void require_local_ok(const TriMesh& mesh, const std::vector<FaceHandle>& faces) {
  const CheckReport r = check_local(mesh, faces);
  INFO(r.to_string());
  REQUIRE(r.ok());
}

void require_ok(const TriMesh& mesh) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
}

double mean_edge_length(const TriMesh& mesh) {
  double sum = 0;
  std::size_t n = 0;
  for (EdgeHandle e : mesh.edges()) {
    sum += mesh.calc_edge_length(e);
    ++n;
  }
  return sum / static_cast<double>(n);
}

}  // namespace

TEST_CASE("Delaunay swaps turn any triangulation of a grid into a constrained Delaunay one", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 12;
  o.ny = 9;
  o.x1 = 3.0;
  o.alternate = false;
  TriMesh mesh = make_rectangle_mesh(o);
  // Jitter the interior vertices (fixed seed) so the grid is not cocircular everywhere.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (VertexHandle v : mesh.vertices())
    if (!mesh.is_boundary(v)) mesh.set_point(v, mesh.point(v) + Vec3(jitter(rng) * 3.0 / 12, jitter(rng) / 9, 0));
  require_ok(mesh);
  CHECK_FALSE(is_constrained_delaunay(mesh));
  DelaunaySwapper swapper(mesh);
  std::size_t steps = 0;
  StepStatus s;
  while ((s = swapper.step()) != StepStatus::Done) {
    ++steps;
    // The two triangles of the last swap: all of the mesh is small, check it all locally.
    std::vector<FaceHandle> all(mesh.faces_begin(), mesh.faces_end());
    require_local_ok(mesh, all);
  }
  CHECK(swapper.n_swaps() > 0);
  CHECK(steps == swapper.n_swaps() + swapper.n_refused());
  require_ok(mesh);
  CHECK(is_constrained_delaunay(mesh));
}

TEST_CASE("the minimum angle never falls under Delaunay swapping", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 10;
  o.ny = 10;
  o.alternate = false;
  TriMesh mesh = make_rectangle_mesh(o);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.35, 0.35);
  for (VertexHandle v : mesh.vertices())
    if (!mesh.is_boundary(v)) mesh.set_point(v, mesh.point(v) + Vec3(jitter(rng) / 10, jitter(rng) / 10, 0));
  const double before = mesh_info(mesh).min_angle_deg;
  make_delaunay(mesh);
  CHECK(mesh_info(mesh).min_angle_deg >= before);
  CHECK(is_constrained_delaunay(mesh));
}

TEST_CASE("random cavity insertions keep the mesh valid and Delaunay", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh();
  make_delaunay(mesh);
  CavityInserter inserter(mesh);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> coord(0.0, 1.0);
  FaceHandle last = *mesh.faces_begin();
  std::size_t inserted = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(coord(rng), coord(rng), 0.0);
    const Location loc = locate_point(mesh, p, last, static_cast<std::uint32_t>(i));
    if (loc.kind != LocationKind::InFace && loc.kind != LocationKind::OnEdge) continue;
    if (loc.kind == LocationKind::OnEdge && mesh.is_boundary(mesh.edge_handle(loc.halfedge))) continue;
    REQUIRE(inserter.find_cavity(p, loc.face) == Refusal::None);
    inserter.insert(p);
    require_local_ok(mesh, inserter.new_faces());
    last = inserter.new_faces().front();
    ++inserted;
  }
  CHECK(inserted > 1900);
  require_ok(mesh);
  CHECK(is_constrained_delaunay(mesh));
}

TEST_CASE("cavity insertion relinks the cavity in place: 2 faces and 3 edges more, nothing deleted", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  // Euler: a cavity of k faces has k + 2 boundary edges and k - 1 inner ones; its fan has k + 2
  // faces and k + 2 spokes. A boundary split replaces one boundary edge by two: 1 face, 2 edges.
  TriMesh mesh = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.2, 0.2, false, {}});
  require_ok(mesh);
  CavityInserter inserter(mesh);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(0.0, 8.0), y(0.0, 2.0);
  FaceHandle last = *mesh.faces_begin();
  std::size_t inserted = 0, largest_cavity = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(x(rng), y(rng), 0.0);
    const Location loc = locate_point(mesh, p, last, static_cast<std::uint32_t>(i));
    if (loc.kind != LocationKind::InFace) continue;
    if (inserter.find_cavity(p, loc.face) != Refusal::None) continue;
    const std::size_t k = inserter.cavity().size();
    REQUIRE(inserter.cavity_boundary().size() == k + 2);
    largest_cavity = std::max(largest_cavity, k);
    const std::size_t nv = mesh.n_vertices(), ne = mesh.n_edges(), nf = mesh.n_faces();
    inserter.insert(p);
    CHECK(mesh.n_vertices() == nv + 1);
    CHECK(mesh.n_edges() == ne + 3);
    CHECK(mesh.n_faces() == nf + 2);
    REQUIRE(inserter.new_faces().size() == k + 2);
    require_local_ok(mesh, inserter.new_faces());
    last = inserter.new_faces().front();
    ++inserted;
  }
  CHECK(inserted > 300);
  CHECK(largest_cavity >= 4);
  // Split every boundary edge of the disk once.
  std::vector<HalfedgeHandle> body;
  for (HalfedgeHandle h : mesh.halfedges())
    if (mesh.face_handle(h).is_valid() && mesh.is_boundary(mesh.edge_handle(h)) && mesh.tag(mesh.edge_handle(h)) == 4) body.push_back(h);
  for (HalfedgeHandle h : body) {
    const Vec3 p = 0.5 * (mesh.point(mesh.from_vertex_handle(h)) + mesh.point(mesh.to_vertex_handle(h)));
    REQUIRE(inserter.find_cavity(p, mesh.face_handle(h), h) == Refusal::None);
    const std::size_t k = inserter.cavity().size();
    const std::size_t ne = mesh.n_edges(), nf = mesh.n_faces();
    inserter.insert(p);
    CHECK(mesh.n_edges() == ne + 2);
    CHECK(mesh.n_faces() == nf + 1);
    CHECK(inserter.new_faces().size() == k + 1);
    require_local_ok(mesh, inserter.new_faces());
  }
  require_ok(mesh);
  for (FaceHandle f : mesh.all_faces()) CHECK_FALSE(mesh.status(f).deleted());
  for (EdgeHandle e : mesh.all_edges()) CHECK_FALSE(mesh.status(e).deleted());
}

TEST_CASE("a boundary split gives a boundary_map field the rigid map of its edge, off the chord", "[insertion][fields]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.4, 0.4, false, {}});
  // X and Y hold the same values: on the body a rigid map (turned 30 degrees, moved), elsewhere
  // the same map perturbed (as the harmonic extension of the reference positions is not the body's
  // rigid map). X is a map of the boundary (the reference positions' rule), Y a field of space.
  FieldInfo map_info{"X", 3, TransferRule::Interpolate};
  map_info.boundary_map = true;
  const int x_field = mesh.add_field(map_info), y_field = mesh.add_field(FieldInfo{"Y", 3, TransferRule::Interpolate});
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  auto rigid = [&](const Vec3& p) { return Vec3(c * p[0] - s * p[1] + 0.3, s * p[0] + c * p[1] - 0.2, 0.0); };
  std::vector<HalfedgeHandle> body;
  std::vector<char> on_body(mesh.n_vertices(), 0);
  for (HalfedgeHandle h : mesh.halfedges())
    if (mesh.face_handle(h).is_valid() && mesh.is_boundary(mesh.edge_handle(h)) && mesh.tag(mesh.edge_handle(h)) == 4) {
      body.push_back(h);
      on_body[static_cast<std::size_t>(mesh.from_vertex_handle(h).idx())] = 1;
    }
  REQUIRE(body.size() >= 6);
  for (VertexHandle v : mesh.vertices()) {
    Vec3 value = rigid(mesh.point(v));
    if (!on_body[static_cast<std::size_t>(v.idx())]) value += Vec3(0.01 * std::sin(7 * mesh.point(v)[0]), 0.01 * std::cos(5 * mesh.point(v)[1]), 0.0);
    mesh.field(v, x_field) = mesh.field(v, y_field) = value;
  }
  CavityInserter inserter(mesh);
  double worst_map = 0, worst_space = 0;
  for (HalfedgeHandle h : body) {
    const BoundaryCurve& curve = mesh.curves()[static_cast<std::size_t>(mesh.curve(mesh.edge_handle(h)))];
    const Vec3 p = curve_midpoint(curve, mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)), Vec3(0, 0, 0), Vec3(0, 0, 0));
    REQUIRE(inserter.find_cavity(p, mesh.face_handle(h), h) == Refusal::None);
    const VertexHandle v = inserter.insert(p);
    require_local_ok(mesh, inserter.new_faces());
    worst_map = std::max(worst_map, (mesh.field(v, x_field) - rigid(p)).norm());
    worst_space = std::max(worst_space, (mesh.field(v, y_field) - rigid(p)).norm());
  }
  require_ok(mesh);
  INFO("the map's error " << worst_map << ", the field of space's " << worst_space);
  CHECK(worst_map < 1e-14);    // the rigid map at the point on the circle (measured 2.5e-16)
  CHECK(worst_space > 1e-4);   // the triangle beside brought the interior's perturbation in
}

TEST_CASE("a boundary split puts the new point on the exact curve and keeps tags", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.4, 0.4, false, {}});
  require_ok(mesh);
  CavityInserter inserter(mesh);
  // Split every body edge once.
  std::vector<HalfedgeHandle> body;
  for (HalfedgeHandle h : mesh.halfedges())
    if (mesh.face_handle(h).is_valid() && mesh.is_boundary(mesh.edge_handle(h)) && mesh.tag(mesh.edge_handle(h)) == 4) body.push_back(h);
  const std::size_t n_body = body.size();
  for (HalfedgeHandle h : body) {
    const EdgeHandle e = mesh.edge_handle(h);
    const BoundaryCurve& curve = mesh.curves()[static_cast<std::size_t>(mesh.curve(e))];
    REQUIRE(curve.kind == CurveKind::Circle);
    const Vec3 a = mesh.point(mesh.from_vertex_handle(h)), b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3 p = curve_midpoint(curve, a, b, Vec3(0, 0, 0), Vec3(0, 0, 0));
    REQUIRE(inserter.find_cavity(p, mesh.face_handle(h), h) == Refusal::None);
    const VertexHandle v = inserter.insert(p);
    require_local_ok(mesh, inserter.new_faces());
    CHECK(std::fabs((mesh.point(v) - curve.center).norm() - 0.25) < 1e-15);
    CHECK(mesh.vertex_curve(v) == mesh.curve(e));
  }
  require_ok(mesh);
  std::size_t n_after = 0;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_boundary(e) && mesh.tag(e) == 4) ++n_after;
  CHECK(n_after == 2 * n_body);
}

TEST_CASE("point placement: the off-center meets the shape bound, Rebay's point the size", "[insertion][placement]") {
  evomesh_test::FloatingPointTrap trap;
  auto circumcenter = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Point3 o = triangle_circumcenter_2d({a[0], a[1], 0.0}, {b[0], b[1], 0.0}, {c[0], c[1], 0.0});
    return Vec3(o[0], o[1], o[2]);
  };
  auto circumradius = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return (circumcenter(a, b, c) - a).norm(); };
  const double beta = 1.0 / (2.0 * std::sin(30.0 * M_PI / 180.0));  // min_angle 30 degrees: beta = 1
  const Vec3 e0(0, 0, 0), e1(1, 0, 0);
  SECTION("a needle's off-center: on its shortest edge's bisector, the new triangle has R / l = beta") {
    const Vec3 c(0.5, 10.0, 0.0);
    const Vec3 x = off_center(e0, e1, c, circumcenter(e0, e1, c), beta);
    CHECK(x[0] == Approx(0.5).epsilon(1e-15));
    CHECK(x[1] == Approx(beta + std::sqrt(beta * beta - 0.25)).epsilon(1e-15));
    CHECK(circumradius(e0, e1, x) / (e1 - e0).norm() == Approx(beta).epsilon(1e-12));
    // The shortest edge is found in any vertex order.
    const Vec3 y = off_center(c, e0, e1, circumcenter(c, e0, e1), beta);
    CHECK((y - x).norm() < 1e-12);
  }
  SECTION("a circumcenter closer than the off-center is kept") {
    const Vec3 c(0.5, std::sqrt(3.0) / 2, 0.0);
    const Vec3 center = circumcenter(e0, e1, c);
    CHECK(off_center(e0, e1, c, center, beta) == center);
  }
  SECTION("Rebay's point gives the triangle on the front edge the circumradius rho / sqrt(3)") {
    const double rho = 0.8 * std::sqrt(3.0);
    const Vec3 x = voronoi_segment_point(e0, e1, rho, Vec3(0.5, 10.0, 0.0));
    CHECK(x[0] == Approx(0.5).epsilon(1e-15));
    CHECK(x[1] > 0.5);  // into the triangle: left of e0 -> e1
    CHECK(circumradius(e0, e1, x) == Approx(rho / std::sqrt(3.0)).epsilon(1e-12));
  }
  SECTION("Rebay's point is clamped to the circumcenter and to the smallest circle through the edge") {
    const Vec3 center(0.5, 0.6, 0.0);
    CHECK((voronoi_segment_point(e0, e1, 0.8 * std::sqrt(3.0), center) - center).norm() < 1e-12);
    const Vec3 x = voronoi_segment_point(e0, e1, 0.01, Vec3(0.5, 10.0, 0.0));
    CHECK((x - Vec3(0.5, 0.5, 0.0)).norm() < 1e-12);
    // A circumcenter close to the edge (q = 0.1 < half = 0.5: the angle opposite the edge near 90
    // degrees) with a target above Rebay's bound: the circumcenter, not the far point of the circle
    // through e0, e1 and o (at 2.5 along the bisector, far outside the circumcircle of radius 0.51).
    const Vec3 near(0.5, 0.1, 0.0);
    CHECK(voronoi_segment_point(e0, e1, 2.0, near) == near);
  }
  SECTION("on a mesh: the circumcenter, the off-center or Rebay's point of a face") {
    TriMesh mesh = make_rectangle_mesh();
    for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.1);
    const FaceHandle f = *mesh.faces_begin();
    const HalfedgeHandle h = mesh.halfedge_handle(f);
    const Vec3 &a = mesh.point(mesh.from_vertex_handle(h)), &b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    const Vec3 center = face_circumcenter(mesh, f);
    CHECK(center == circumcenter(a, b, c));
    CHECK((a - center).norm() == Approx((b - center).norm()).epsilon(1e-14));
    CHECK((a - center).norm() == Approx((c - center).norm()).epsilon(1e-14));
    CHECK(refinement_point(mesh, f, HalfedgeHandle(), false, beta) == center);
    CHECK(refinement_point(mesh, f, HalfedgeHandle(), true, beta) == off_center(a, b, c, center, beta));
    CHECK(refinement_point(mesh, f, h, true, beta) == voronoi_segment_point(a, b, 0.1, center));
  }
}

TEST_CASE("the mesher and CPI enrichment on every built-in domain", "[mesher][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  for (const std::string& name : builtin_domain_names()) {
    DYNAMIC_SECTION(name) {
      const PlanarDomain domain = builtin_domain(name);
      OperationCounter counter;
      const TriMesh mesh = mesh_domain(domain, MesherOptions{}, &counter);
      require_ok(mesh);
      CHECK(is_constrained_delaunay(mesh));
      const MeshInfo info = mesh_info(mesh);
      INFO("min angle " << info.min_angle_deg << " max angle " << info.max_angle_deg << " triangles " << info.elements);
      CHECK(info.min_angle_deg >= 28.0);
      CHECK(counter.applied(OperationKind::Insertion) > 0);
      for (const auto& [tag, name_of_tag] : domain.tag_names) CHECK(info.tags.count(tag) == 1);
    }
  }
}

TEST_CASE("stepping and running the enrichment give the same mesh", "[enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const PlanarDomain domain = builtin_domain("cylinder-channel");
  TriMesh a = triangulate_boundary(domain, 0.03);
  TriMesh b = a;
  for (VertexHandle v : a.vertices()) a.set_rho(v, 0.03);
  for (VertexHandle v : b.vertices()) b.set_rho(v, 0.03);
  Enricher ea(a);
  ea.run();
  Enricher eb(b);
  std::size_t steps = 0;
  while (eb.step() != StepStatus::Done) ++steps;
  CHECK(steps == eb.n_insertions() + eb.n_boundary_splits() + eb.n_refused());
  CHECK(evomesh_test::mesh_difference(a, b) == "");
}

TEST_CASE("batches in Hilbert order and the strict worst-first order give meshes of the same quality", "[enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const PlanarDomain domain = builtin_domain("disk-in-duct");
  MesherOptions batched{0.05};
  MesherOptions strict{0.05};
  strict.enrichment.batch_ratio = 1.0;
  const TriMesh a = mesh_domain(domain, batched);
  const TriMesh b = mesh_domain(domain, strict);
  require_ok(a);
  require_ok(b);
  CHECK(is_constrained_delaunay(a));
  CHECK(is_constrained_delaunay(b));
  const MeshInfo ia = mesh_info(a), ib = mesh_info(b);
  INFO("batched: " << ia.elements << " triangles, " << ia.min_angle_deg << "-" << ia.max_angle_deg << " deg; strict: " << ib.elements
                   << " triangles, " << ib.min_angle_deg << "-" << ib.max_angle_deg << " deg");
  CHECK(ia.min_angle_deg >= 28.0);
  CHECK(ib.min_angle_deg >= 28.0);
  CHECK(std::fabs(static_cast<double>(ia.elements) / static_cast<double>(ib.elements) - 1.0) < 0.05);
}

TEST_CASE("uniform refinement: mean edge length near H and triangle count near area / (sqrt(3)/4 H^2)", "[enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const double H = 0.025;
  const TriMesh mesh = mesh_domain(builtin_domain("square"), MesherOptions{H, 0, true, {}});
  require_ok(mesh);
  const double mean = mean_edge_length(mesh);
  INFO("mean edge " << mean << " H " << H << " triangles " << mesh.n_faces());
  CHECK(std::fabs(mean - H) < 0.15 * H);
  const double ideal = 1.0 / (std::sqrt(3.0) / 4.0 * H * H);
  const double factor = static_cast<double>(mesh.n_faces()) / ideal;
  INFO("count factor " << factor);
  CHECK(factor > 0.8);
  CHECK(factor < 1.4);
}

TEST_CASE("Voronoi-segment insertion against CPI on the same domain", "[enrichment][voronoi]") {
  evomesh_test::FloatingPointTrap trap;
  // The comparison the README quotes: counts and angle histograms of both methods.
  for (const std::string& name : {std::string("square"), std::string("disk-in-duct"), std::string("cylinder-channel")}) {
    DYNAMIC_SECTION(name) {
      MesherOptions cpi_options, voronoi_options;
      voronoi_options.enrichment.method = PlacementMethod::VoronoiSegment;
      const TriMesh cpi = mesh_domain(builtin_domain(name), cpi_options);
      const TriMesh voronoi = mesh_domain(builtin_domain(name), voronoi_options);
      require_ok(voronoi);
      CHECK(is_constrained_delaunay(voronoi));
      const MeshInfo a = mesh_info(cpi), b = mesh_info(voronoi);
      INFO("cpi " << a.elements << " triangles, angles " << a.min_angle_deg << ".." << a.max_angle_deg << "; voronoi " << b.elements
                  << " triangles, angles " << b.min_angle_deg << ".." << b.max_angle_deg);
      CHECK(b.min_angle_deg >= 25.0);
      // Same target size: counts within 15% of each other.
      CHECK(std::fabs(static_cast<double>(b.elements) / static_cast<double>(a.elements) - 1.0) < 0.15);
      // Rebay's points make more near-equilateral triangles: a larger share of angles in 50-70 degrees.
      const double share_cpi = static_cast<double>(a.histogram.counts[5] + a.histogram.counts[6]) / static_cast<double>(a.histogram.total());
      const double share_voronoi = static_cast<double>(b.histogram.counts[5] + b.histogram.counts[6]) / static_cast<double>(b.histogram.total());
      INFO("share of angles in 50-70 degrees: cpi " << share_cpi << " voronoi " << share_voronoi);
      CHECK(share_voronoi > share_cpi);
    }
  }
}

TEST_CASE("a mesh read from a file (curves reconstructed, Hermite midpoints) refines to at least 28 degrees", "[enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // Every boundary angle of disk-in-duct is at least 90 degrees; at H = 0.1 the disk has 16 edges (a
  // turn of 22.5 degrees per vertex, under the 30-degree corner angle, so it is one smooth curve).
  const TriMesh coarse = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.1, 0, true, {}});
  std::vector<std::string> warnings;
  MeshData data = coarse.to_data();
  data.source = "disk-in-duct.msh";
  TriMesh mesh = TriMesh::from_data(data, warnings);
  for (const BoundaryCurve& c : mesh.curves()) CHECK(c.kind == CurveKind::Polyline);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.025);
  Enricher enricher(mesh);
  enricher.run();
  mesh.compact();
  require_ok(mesh);
  CHECK(is_constrained_delaunay(mesh));
  const MeshInfo info = mesh_info(mesh);
  INFO("min angle " << info.min_angle_deg << ", " << info.elements << " triangles");
  CHECK(info.min_angle_deg >= 28.0);
  // New points on the body lie close to the true circle (Hermite on the reconstructed curve).
  double worst = 0;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_boundary(e) && mesh.tag(e) == 4) {
      const Vec3& p = mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)));
      worst = std::max(worst, std::fabs((p - Vec3(1, 1, 0)).norm() - 0.25));
    }
  // The 16-gon's own chords sag by 0.25 (1 - cos 11.25 deg) = 0.0048 from the circle.
  INFO("largest distance of a body vertex from the circle: " << worst);
  CHECK(worst < 0.0025);  // measured 0.0012: a quarter of the chord sagitta
}

TEST_CASE("refining every built-in domain to a fine size: counts near area / (sqrt(3)/4 H^2)", "[enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  struct Case { std::string name; double h, area; };
  const Case cases[] = {{"square", 0.02, 1.0},
                        {"disk-in-duct", 0.04, 16.0 - M_PI * 0.0625},
                        {"cylinder-channel", 0.01, 2.2 * 0.41 - M_PI * 0.0025},
                        {"notched-bar", 0.03, 4.0 - 0.01}};
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const TriMesh mesh = mesh_domain(builtin_domain(c.name), MesherOptions{c.h, 0, true, {}});
      require_ok(mesh);
      CHECK(is_constrained_delaunay(mesh));
      const MeshInfo info = mesh_info(mesh);
      const double factor = static_cast<double>(info.elements) / (c.area / (std::sqrt(3.0) / 4.0 * c.h * c.h));
      INFO("triangles " << info.elements << ", factor " << factor << ", min angle " << info.min_angle_deg);
      CHECK(info.min_angle_deg >= 28.0);
      CHECK(factor > 0.8);
      CHECK(factor < 1.4);
    }
  }
}
