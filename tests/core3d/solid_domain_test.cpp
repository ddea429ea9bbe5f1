// The built-in 3D domains and their mesher (core3d/solid_domain.h, core3d/tet_mesher.h): the
// descriptions, the initial meshes built in code, and the meshes enriched to a size (paper sections
// 3 and 7, sliver removal of section 2).
#include "common/element_quality.h"
#include "common/error.h"
#include "common/operation_log.h"
#include "common/predicates.h"
#include "core3d/boundary_surface.h"
#include "core3d/check.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/solid_domain.h"
#include "core3d/tet_mesh.h"
#include "core3d/tet_mesher.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {


double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) {
      const auto x = mesh.tet_points(t);
      v += orient3d_value(x[0], x[1], x[2], x[3]) / 6;
    }
  return v;
}

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double triangle_area(const Point3& a, const Point3& b, const Point3& c) {
  const Point3 u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Point3 n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

// Distance from c to the plane of triangle (a, b, d).
double plane_distance(const Point3& c, const Point3& a, const Point3& b, const Point3& d) {
  const Point3 u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  const Point3 n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return std::abs(n[0] * (c[0] - a[0]) + n[1] * (c[1] - a[1]) + n[2] * (c[2] - a[2])) / length;
}

struct DihedralStats {
  double min_deg = 180, max_deg = 0;
  std::size_t under_10 = 0, under_5 = 0, over_170 = 0, n_tets = 0;  // angles, and tetrahedra
  std::size_t tets_under_10 = 0;                                     // tetrahedra with an angle under 10
};

DihedralStats dihedral_stats(const TetMesh& mesh) {
  DihedralStats s;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    ++s.n_tets;
    const auto x = mesh.tet_points(t);
    const TetrahedronQuality q = tetrahedron_quality(x[0], x[1], x[2], x[3]);
    s.min_deg = std::min(s.min_deg, q.min_dihedral_deg);
    s.max_deg = std::max(s.max_deg, q.max_dihedral_deg);
    if (q.min_dihedral_deg < 10) ++s.tets_under_10;
    for (double d : q.dihedral_deg) {
      if (d < 10) ++s.under_10;
      if (d < 5) ++s.under_5;
      if (d > 170) ++s.over_170;
    }
  }
  return s;
}

std::string describe(const DihedralStats& s) {
  return std::to_string(s.n_tets) + " tets, dihedral " + std::to_string(s.min_deg) + " - " + std::to_string(s.max_deg) +
         " deg, tets with an angle under 10: " + std::to_string(s.tets_under_10) + ", angles under 10: " + std::to_string(s.under_10) +
         ", under 5: " + std::to_string(s.under_5) + ", over 170: " + std::to_string(s.over_170);
}

// The boundary surface: its Euler characteristic V - E + F and its connected components.
struct SurfaceTopology {
  long euler = 0;
  int components = 0;
};

SurfaceTopology boundary_topology(const TetMesh& mesh) {
  std::set<int> vertices;
  std::set<std::pair<int, int>> edges;
  std::vector<int> parent(mesh.n_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[at(v)] != v) v = parent[at(v)] = parent[at(parent[at(v)])];
    return v;
  };
  for (const BoundaryFace& f : mesh.boundary_faces())
    for (int i = 0; i < 3; ++i) {
      const int u = f.v[at(i)], w = f.v[at((i + 1) % 3)];
      vertices.insert(u);
      edges.insert({std::min(u, w), std::max(u, w)});
      parent[at(find(u))] = find(w);
    }
  SurfaceTopology s;
  s.euler = static_cast<long>(vertices.size()) - static_cast<long>(edges.size()) + static_cast<long>(mesh.n_boundary_faces());
  std::set<int> roots;
  for (int v : vertices) roots.insert(find(v));
  s.components = static_cast<int>(roots.size());
  return s;
}

std::map<int, std::size_t> tag_counts(const TetMesh& mesh) {
  std::map<int, std::size_t> counts;
  for (const BoundaryFace& f : mesh.boundary_faces()) ++counts[f.tag];
  return counts;
}

std::map<int, double> tag_areas(const TetMesh& mesh) {
  std::map<int, double> areas;
  for (const BoundaryFace& f : mesh.boundary_faces()) areas[f.tag] += triangle_area(mesh.point(f.v[0]), mesh.point(f.v[1]), mesh.point(f.v[2]));
  return areas;
}

// Every boundary face of a plane-tagged kind lies on one plane patch of its tag: all three vertices
// within `tolerance` of it (0: exactly). Returns the number of faces on no patch of their tag.
std::size_t faces_off_their_planes(const TetMesh& mesh, const SolidDomain& domain, double tolerance) {
  std::size_t off = 0;
  for (const BoundaryFace& f : mesh.boundary_faces()) {
    bool on_some = false, is_plane_tag = false;
    for (const SolidPatch& patch : domain.patches) {
      if (patch.tag != f.tag || patch.shape.kind != SurfaceKind::Plane) continue;
      is_plane_tag = true;
      bool on = true;
      for (int v : f.v) on = on && std::abs(surface_distance(patch.shape, mesh.point(v))) <= tolerance;
      on_some = on_some || on;
    }
    if (is_plane_tag && !on_some) ++off;
  }
  return off;
}

// Boundary vertices in [0, n_placed) of plane tags that are not exactly on a plane of their tag.
std::size_t placed_vertices_off_planes(const TetMesh& mesh, const SolidDomain& domain, std::size_t n_placed) {
  std::size_t off = 0;
  for (const BoundaryFace& f : mesh.boundary_faces())
    for (int v : f.v) {
      if (at(v) >= n_placed) continue;
      bool plane_tag = false, on = false;
      for (const SolidPatch& patch : domain.patches) {
        if (patch.tag != f.tag || patch.shape.kind != SurfaceKind::Plane) continue;
        plane_tag = true;
        on = on || surface_distance(patch.shape, mesh.point(v)) == 0.0;
      }
      if (plane_tag && !on) ++off;
    }
  return off;
}

// The largest distance from the sphere's centre to the plane of a tag-4 face: the chordal error of
// the sphere's triangulation is r minus the smallest such distance.
double sphere_chord_height(const TetMesh& mesh, const SolidDomain& domain) {
  double height = 0;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == 4)
      height = std::max(height, domain.sphere_radius - plane_distance(domain.sphere_center, mesh.point(f.v[0]), mesh.point(f.v[1]), mesh.point(f.v[2])));
  return height;
}

void require_valid(const TetMesh& mesh) {
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
}

}  // namespace

TEST_CASE("builtin 3D domains: names, tags, exact shapes, volumes", "[core3d][solid_domain]") {
  evomesh_test::FloatingPointTrap trap;
  CHECK(builtin_domain_names() == std::vector<std::string>{"box", "sphere-in-box"});
  CHECK_THROWS_AS(builtin_domain("cube"), RequestError);  // the library's own type: no command's usage error
  CHECK_THROWS_WITH(builtin_domain("cube"), Catch::Contains("box, sphere-in-box"));

  const SolidDomain box = builtin_domain("box");
  CHECK(box.kind == SolidKind::Box);
  CHECK(box.tag_names == std::map<int, std::string>{{1, "x0"}, {2, "x1"}, {3, "walls"}});
  CHECK(box.patches.size() == 6);
  REQUIRE(box.surfaces.size() == 2);  // the walls span four planes: no single shape
  CHECK(box.surfaces.at(1).kind == SurfaceKind::Plane);
  CHECK(surface_distance(box.surfaces.at(1), {0, 0.3, 0.7}) == 0.0);
  CHECK(surface_distance(box.surfaces.at(2), {1, 0.3, 0.7}) == 0.0);
  CHECK(surface_distance(box.surfaces.at(2), {0.5, 0.3, 0.7}) == -0.5);  // inside: negative
  CHECK(box.volume == 1.0);
  CHECK(box.tag_area == std::map<int, double>{{1, 1.0}, {2, 1.0}, {3, 4.0}});
  CHECK(distance_to_tag(box, 3, {0.5, 0.5, 0.9}) == Approx(0.1));
  CHECK(distance_to_tag(box, 4, {0.5, 0.5, 0.5}) == std::numeric_limits<double>::infinity());

  const SolidDomain sib = builtin_domain("sphere-in-box");
  CHECK(sib.kind == SolidKind::SphereInBox);
  CHECK(sib.tag_names.size() == 4);
  CHECK(sib.patches.size() == 7);
  REQUIRE(sib.surfaces.count(4) == 1);
  CHECK(sib.surfaces.at(4).kind == SurfaceKind::Sphere);
  CHECK(sib.surfaces.at(4).radius == 0.25);
  CHECK(sib.surfaces.at(4).point == Point3{0.75, 0.5, 0.5});
  CHECK(sib.surfaces.at(2).point[0] == 4.0);
  CHECK(sib.volume == Approx(4.0 - 4.0 / 3.0 * M_PI * 0.015625).epsilon(1e-15));
  CHECK(sib.tag_area.at(3) == 16.0);
  CHECK(sib.tag_area.at(4) == Approx(M_PI / 4));
}

TEST_CASE("the initial box mesh: Kuhn cells, exact planes, tag counts, closed boundary", "[core3d][solid_domain]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain box = builtin_domain("box");
  MesherOptions options(0.1);
  options.enrich = false;
  MesherReport report;
  const TetMesh mesh = mesh_domain(box, options, nullptr, &report);
  require_valid(mesh);
  // initial_cell_factor 3: cells of 1/4 (four per side), six tetrahedra each.
  CHECK(mesh.n_vertices() == 125);
  CHECK(mesh.n_tets() == 6 * 64);
  CHECK(report.n_initial_vertices == 125);
  CHECK(tag_counts(mesh) == std::map<int, std::size_t>{{1, 32}, {2, 32}, {3, 128}});
  CHECK(std::abs(total_volume(mesh) - 1.0) < 1e-12);
  CHECK(faces_off_their_planes(mesh, box, 0.0) == 0);
  CHECK(mesh.surface(1).kind == SurfaceKind::Plane);
  CHECK(mesh.surface(3).kind == SurfaceKind::None);
  CHECK(mesh.tag_names().at(3) == "walls");
  const SurfaceTopology topology = boundary_topology(mesh);
  CHECK(topology.components == 1);
  CHECK(topology.euler == 2);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.rho(v) == 0.1);
}

TEST_CASE("the initial sphere-in-box mesh: O-grid around the sphere, exact surfaces, two closed surfaces", "[core3d][solid_domain]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  for (const double h : {0.2, 0.1, 0.05}) {
    INFO("h = " << h);
    MesherOptions options(h);
    options.enrich = false;
    const TetMesh mesh = mesh_domain(sib, options);
    require_valid(mesh);
    // The grid: N x N per cube face (the smallest N with every sphere quadrilateral side and diagonal
    // at most 1.35 h, MesherOptions::sphere_edge_factor), L = round(0.25 / h) layers, box cells of
    // max(3 h, 1 / N) along x.
    const int n = static_cast<int>(std::lround(std::sqrt(tag_counts(mesh).at(4) / 12.0)));
    CHECK(n == (h == 0.2 ? 2 : h == 0.1 ? 5 : 9));
    const int layers = static_cast<int>(std::lround(0.25 / h));
    const double cell = std::max(3 * h, 1.0 / n);
    const int n_left = static_cast<int>(std::ceil(0.25 / cell - 1e-9)), n_right = static_cast<int>(std::ceil(2.75 / cell - 1e-9));
    const std::size_t hexes = static_cast<std::size_t>(n * n * (6 * layers + n_left + n_right));
    CHECK(mesh.n_tets() == 12 * hexes);
    const std::size_t nn = static_cast<std::size_t>(n * n);
    CHECK(tag_counts(mesh) == std::map<int, std::size_t>{{1, 2 * nn}, {2, 2 * nn}, {3, 8 * nn + 8 * static_cast<std::size_t>(n * (n_left + n_right))}, {4, 12 * nn}});
    CHECK(faces_off_their_planes(mesh, sib, 0.0) == 0);
    const std::map<int, double> areas = tag_areas(mesh);
    CHECK(areas.at(1) == Approx(1.0).epsilon(1e-12));
    CHECK(areas.at(2) == Approx(1.0).epsilon(1e-12));
    CHECK(areas.at(3) == Approx(16.0).epsilon(1e-12));
    CHECK(areas.at(4) < M_PI / 4);
    // Every sphere vertex at distance r to rounding; every sphere edge at most 1.35 h (no split needed
    // for length).
    double longest = 0, shortest = 1;
    for (const BoundaryFace& f : mesh.boundary_faces()) {
      if (f.tag != 4) continue;
      for (int i = 0; i < 3; ++i) {
        CHECK(std::abs(distance(mesh.point(f.v[at(i)]), sib.sphere_center) - 0.25) <= 1e-12);
        const double length = distance(mesh.point(f.v[at(i)]), mesh.point(f.v[at((i + 1) % 3)]));
        longest = std::max(longest, length);
        shortest = std::min(shortest, length);
      }
    }
    CHECK(longest <= 1.35 * h);
    CHECK(shortest >= 0.4 * h);
    // Volume: the polyhedron inscribed in the sphere leaves out at most the shell of the chord height.
    const double chord = sphere_chord_height(mesh, sib);
    CHECK(chord <= longest * longest / (6 * 0.25) * 1.05);
    const double excess = total_volume(mesh) - sib.volume;
    CHECK(excess > 0);
    CHECK(excess <= M_PI * 0.25 * 0.25 * 4 * chord);
    const SurfaceTopology topology = boundary_topology(mesh);
    CHECK(topology.components == 2);
    CHECK(topology.euler == 4);
    CHECK(mesh.surface(4).kind == SurfaceKind::Sphere);
    // The O-grid's dihedral angles, measured 15.6 - 152.0 degrees at h 0.05, 16.1 - 145.7 at 0.2.
    const DihedralStats s = dihedral_stats(mesh);
    INFO("N " << n << ", layers " << layers << ", " << mesh.n_vertices() << " vertices, sphere edges " << shortest << " - " << longest
              << ", chord height " << chord << ", volume excess " << excess << "; " << describe(s));
    CHECK(s.min_deg >= 15.0);
    CHECK(s.max_deg <= 155.0);
  }
}

namespace {

// The checks every meshed built-in domain passes; returns its dihedral statistics.
DihedralStats check_meshed(const TetMesh& mesh, const SolidDomain& domain, const MesherReport& report, double initial_volume,
                           double initial_chord) {
  require_valid(mesh);
  CHECK(report.n_insertions > 0);
  CHECK(report.n_boundary_splits > 0);
  // Boundary vertices: the initial mesh's exactly on their planes; every face on one plane of its tag
  // (chord midpoints of axis-aligned planes are exact; 1e-12 leaves room for other placements).
  CHECK(placed_vertices_off_planes(mesh, domain, report.n_initial_vertices) == 0);
  CHECK(faces_off_their_planes(mesh, domain, 1e-12) == 0);
  const std::map<int, double> areas = tag_areas(mesh);
  for (const auto& [tag, area] : domain.tag_area) {
    if (domain.surfaces.count(tag) && domain.surfaces.at(tag).kind == SurfaceKind::Sphere) continue;
    CHECK(areas.at(tag) == Approx(area).epsilon(1e-12));
  }
  const double volume = total_volume(mesh);
  if (domain.kind == SolidKind::Box) {
    CHECK(std::abs(volume - domain.volume) < 1e-12);
  } else {
    // New sphere points lie between the chord (a midpoint) and the sphere (a projected point): the
    // meshed volume lies between the exact one and the initial polyhedron's.
    CHECK(volume >= domain.volume - 1e-12);
    CHECK(volume <= initial_volume + 1e-12);
    const double r = domain.sphere_radius;
    std::size_t placed = 0;
    for (const BoundaryFace& f : mesh.boundary_faces()) {
      if (f.tag != 4) continue;
      for (int v : f.v) {
        const double d = distance(mesh.point(v), domain.sphere_center);
        if (at(v) < report.n_initial_vertices) {
          CHECK(std::abs(d - r) <= 1e-12);
          ++placed;
        } else {
          CHECK(d <= r + 1e-12);
          CHECK(d >= r - initial_chord - 1e-12);
        }
      }
    }
    CHECK(placed > 0);
  }
  const SurfaceTopology topology = boundary_topology(mesh);
  CHECK(topology.components == (domain.kind == SolidKind::Box ? 1 : 2));
  CHECK(topology.euler == 2 * topology.components);
  return dihedral_stats(mesh);
}

}  // namespace

TEST_CASE("mesh_domain: the box enriched to h 0.1, sliver removal included", "[core3d][solid_domain][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain box = builtin_domain("box");
  MesherReport report;
  OperationCounter counter;
  const TetMesh mesh = mesh_domain(box, MesherOptions(0.1), &counter, &report);
  const DihedralStats s = check_meshed(mesh, box, report, 1.0, 0.0);
  // The observer sees the enrichment's attempts (and the sliver remover's).
  CHECK(counter.applied(OperationKind::Insertion) >= report.n_insertions + report.n_sliver_insertions);
  CHECK(counter.applied(OperationKind::BoundarySplit) >= report.n_boundary_splits);
  INFO(describe(s) << "; " << report.n_insertions << " insertions, " << report.n_boundary_splits << " boundary splits");
  CHECK(s.min_deg >= 5.0);
  CHECK(s.max_deg <= 170.0);
}

TEST_CASE("mesh_domain: sphere-in-box enriched to h 0.15, sliver removal included", "[core3d][solid_domain][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  MesherOptions initial_options(0.15);
  initial_options.enrich = false;
  const TetMesh initial = mesh_domain(sib, initial_options);
  MesherReport report;
  const TetMesh mesh = mesh_domain(sib, MesherOptions(0.15), nullptr, &report);
  CHECK(report.n_initial_vertices == initial.n_vertices());
  // The initial vertices stay on their surfaces (check_meshed): sliver smoothing may move a few on
  // the sphere (two of the sphere's at h 0.15), never off it; smoothing to rho moves those of the
  // flat walls within their wall (the coordinate of the wall kept exactly) and the interior's.
  std::size_t moved_on_sphere = 0, on_sphere = 0;
  for (std::size_t v = 0; v < initial.n_vertices(); ++v) {
    const Point3 before = initial.point(static_cast<int>(v)), after = mesh.point(static_cast<int>(v));
    const bool sphere = std::abs(distance(before, sib.sphere_center) - sib.sphere_radius) < 1e-12;
    on_sphere += sphere;
    if (after == before) continue;
    if (sphere) {
      ++moved_on_sphere;
      CHECK(std::abs(distance(after, sib.sphere_center) - sib.sphere_radius) < 1e-12);
    }
    for (int c = 0; c < 3; ++c)
      if (before[at(c)] == sib.lo[at(c)] || before[at(c)] == sib.hi[at(c)]) CHECK(after[at(c)] == before[at(c)]);
  }
  CHECK(moved_on_sphere <= on_sphere / 50);
  const DihedralStats s = check_meshed(mesh, sib, report, total_volume(initial), sphere_chord_height(initial, sib));
  INFO(describe(s) << "; " << report.n_insertions << " insertions, " << report.n_boundary_splits << " boundary splits, volume "
                   << total_volume(mesh) << " (exact " << sib.volume << ")");
  CHECK(s.min_deg >= 5.0);
  CHECK(s.max_deg <= 170.0);
}

TEST_CASE("mesh_domain: per-tag sizes, graded by the Laplace solve", "[core3d][solid_domain][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  MesherOptions options(0.3);
  options.tag_size[4] = 0.1;
  options.rho_from_boundary = true;
  MesherReport report;
  const TetMesh mesh = mesh_domain(sib, options, nullptr, &report);
  require_valid(mesh);
  CHECK(report.laplace.n_unknowns > 0);
  CHECK(report.laplace.converged);
  // Mean boundary edge length per tag: the sphere near its spacing, the far outflow face near H.
  std::map<int, double> sum, count;
  for (const BoundaryFace& f : mesh.boundary_faces())
    for (int i = 0; i < 3; ++i) {
      sum[f.tag] += distance(mesh.point(f.v[at(i)]), mesh.point(f.v[at((i + 1) % 3)]));
      count[f.tag] += 1;
    }
  const double sphere_mean = sum[4] / count[4], outflow_mean = sum[2] / count[2];
  const DihedralStats s = dihedral_stats(mesh);
  INFO(describe(s) << "; mean edge sphere " << sphere_mean << ", outflow " << outflow_mean);
  CHECK(sphere_mean < 0.1 * 1.35);
  CHECK(outflow_mean > 2 * sphere_mean);
  // Sliver removal holds the graded mesh to the same bounds as the uniform ones (measured 10.1 - 159.8).
  CHECK(s.min_deg >= 5.0);
  CHECK(s.max_deg <= 170.0);
  // rho: the sphere spacing on the sphere, H on the faces far from it, in between inside.
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    CHECK(mesh.rho(v) >= 0.1 - 1e-12);
    CHECK(mesh.rho(v) <= 0.3 + 1e-12);
  }
}

namespace {
// The share of the mesh's edges whose length over the mean rho of their ends is within [0.7, 1.4].
double share_within_band(const TetMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto v = mesh.tet(t);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edges.insert(std::minmax(v[at(i)], v[at(j)]));
  }
  std::size_t in = 0;
  for (const auto& [a, b] : edges) {
    const double r = distance(mesh.point(a), mesh.point(b)) / (0.5 * (mesh.rho(a) + mesh.rho(b)));
    in += r >= 0.7 && r <= 1.4;
  }
  return static_cast<double>(in) / static_cast<double>(edges.size());
}
}  // namespace

TEST_CASE("mesh_domain: coarsening to rho repeated until it settles (the sphere-in-box demo's mesh)", "[core3d][solid_domain][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  MesherOptions options(0.2, 0.2);  // as demos::sphere_in_box at its H: the sphere at 0.4 H, rho from the boundary
  options.tag_size[4] = 0.08;
  options.rho_from_boundary = true;
  options.coarsen_to_rho = true;
  MesherReport one_report, settled_report;
  const TetMesh one = mesh_domain(sib, options, nullptr, &one_report);
  options.coarsen_passes = 4;
  const TetMesh settled = mesh_domain(sib, options, nullptr, &settled_report);
  require_valid(one);
  require_valid(settled);
  const double one_share = share_within_band(one), settled_share = share_within_band(settled);
  const DihedralStats s = dihedral_stats(settled);
  INFO(one.n_tets() << " tetrahedra after one pass (" << one_share << " of the edges in the band), " << settled.n_tets() << " after up to four ("
                    << settled_share << "), " << one_report.n_collapses << " and " << settled_report.n_collapses << " collapses; " << describe(s));
  // Measured: 11,869 (0.73 of the edges within [0.7, 1.4] rho) against 9,129 (0.84); since the
  // smoothing to rho (its spring steps only) 10,210 (0.84) against 8,181 (0.92).
  CHECK(settled.n_tets() < 0.85 * one.n_tets());
  CHECK(settled_share > one_share + 0.08);
  CHECK(settled_share > 0.8);
  CHECK(settled_report.n_collapses > one_report.n_collapses);
  CHECK(s.min_deg >= 10.0);
  CHECK(s.max_deg <= 170.0);
}

TEST_CASE("mesher density: uniform, per-tag spacings on the boundary, Laplace inside", "[core3d][solid_domain]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  MesherOptions options(0.3);
  options.tag_size[4] = 0.1;
  options.enrich = false;
  CHECK(tag_spacings(sib, options) == std::map<int, double>{{1, 0.3}, {2, 0.3}, {3, 0.3}, {4, 0.1}});
  const TetMesh flat = mesh_domain(sib, options);
  std::vector<int> on_sphere(flat.n_vertices(), 0), on_boundary(flat.n_vertices(), 0);
  for (const BoundaryFace& f : flat.boundary_faces())
    for (int v : f.v) {
      on_boundary[at(v)] = 1;
      if (f.tag == 4) on_sphere[at(v)] = 1;
    }
  for (int v = 0; v < static_cast<int>(flat.n_vertices()); ++v) CHECK(flat.rho(v) == (on_sphere[at(v)] ? 0.1 : 0.3));
  options.rho_from_boundary = true;
  MesherReport report;
  const TetMesh graded = mesh_domain(sib, options, nullptr, &report);
  CHECK(report.laplace.n_unknowns > 0);
  std::size_t between = 0;
  for (int v = 0; v < static_cast<int>(graded.n_vertices()); ++v) {
    if (on_boundary[at(v)]) {
      CHECK(graded.rho(v) == (on_sphere[at(v)] ? 0.1 : 0.3));
    } else {
      CHECK(graded.rho(v) >= 0.1);
      CHECK(graded.rho(v) <= 0.3);
      between += graded.rho(v) > 0.1 && graded.rho(v) < 0.3;
    }
  }
  CHECK(between > 100);
  options.boundary_size = 0.2;
  CHECK(tag_spacings(sib, options).at(3) == 0.2);

  // A description the sphere-in-box grid cannot build.
  SolidDomain off_centre = sib;
  off_centre.sphere_center[1] = 0.4;
  CHECK_THROWS_AS(mesh_domain(off_centre, options), RequestError);
  CHECK_THROWS_AS(mesh_domain(sib, MesherOptions(-1.0)), RequestError);
  {
    const evomesh_test::NonFiniteInput nan_size;
    CHECK_THROWS_AS(mesh_domain(sib, MesherOptions(std::nan(""))), RequestError);
  }
  MesherOptions bad_tag(0.3);
  bad_tag.tag_size[7] = 0.1;
  CHECK_THROWS_WITH(mesh_domain(sib, bad_tag), Catch::Contains("no tag 7"));
  bad_tag.tag_size = {{4, 0.0}};
  CHECK_THROWS_AS(mesh_domain(sib, bad_tag), RequestError);
  CHECK(target_size(sib, MesherOptions()) == 0.1);
}
