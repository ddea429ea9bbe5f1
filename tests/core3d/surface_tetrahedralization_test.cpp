// The tetrahedral mesh of a closed triangulated surface (core3d/surface_tetrahedralization.h): the
// surfaces are built in code (cubes, a split box with an internal face, icospheres). Every result is
// read by TetMesh::from_data, checked by the validity checker, its output facets must cover every
// input facet exactly (each inside its input facet, their areas summing to its area), its volume
// must be the enclosed one, and its regions and tags the expected ones; then the refine pipeline at a
// uniform size must give a valid mesh with every dihedral angle within 5-170 degrees (README, the
// bounds of sliver removal in 3D).
#include "core3d/surface_tetrahedralization.h"

#include "common/error.h"
#include "common/pipeline.h"
#include "common/predicates.h"
#include "core3d/check.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"
#include "core3d/tet_mesh.h"
#include "io/boundary_input.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

// Appends a triangle; its line is its 1-based facet number, so an output facet names its input.
void add_facet(MeshData& s, int a, int b, int c, int tag) {
  s.facets.insert(s.facets.end(), {a, b, c});
  s.facet_tags.push_back(tag);
  s.facet_lines.push_back(static_cast<std::int64_t>(s.n_facets()));
}

MeshData empty_surface() {
  MeshData s;
  s.dim = 3;
  s.source = "surface.stl";
  return s;
}

// The box [lo, hi] as 12 triangles, side k tagged tags[k] (x0 x1 y0 y1 z0 z1), outward.
void add_box(MeshData& s, const Point3& lo, const Point3& hi, const std::array<int, 6>& tags) {
  const int o = static_cast<int>(s.points.size());
  for (int k = 0; k < 8; ++k) s.points.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int q = 0; q < 6; ++q) {
    const auto& v = quads[q];
    add_facet(s, o + v[0], o + v[1], o + v[2], tags[static_cast<std::size_t>(q)]);
    add_facet(s, o + v[0], o + v[2], o + v[3], tags[static_cast<std::size_t>(q)]);
  }
}

void add_box(MeshData& s, const Point3& lo, const Point3& hi, int tag) { add_box(s, lo, hi, {tag, tag, tag, tag, tag, tag}); }

// An icosphere: the icosahedron with every triangle split in four `levels` times, points pushed to
// the sphere; inward when `inward`.
void add_icosphere(MeshData& s, const Point3& c, double r, int levels, int tag, bool inward = false) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Point3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                           {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> t = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Point3& x : p) x = times(1.0 / norm(x), x);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      Point3 m = times(0.5, add(p[static_cast<std::size_t>(a)], p[static_cast<std::size_t>(b)]));
      p.push_back(times(1.0 / norm(m), m));
      middle[key] = static_cast<int>(p.size()) - 1;
      return static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : t) {
      const int a = mid(f[0], f[1]), b = mid(f[1], f[2]), d = mid(f[2], f[0]);
      next.push_back({f[0], a, d});
      next.push_back({f[1], b, a});
      next.push_back({f[2], d, b});
      next.push_back({a, b, d});
    }
    t.swap(next);
  }
  const int o = static_cast<int>(s.points.size());
  for (const Point3& x : p) s.points.push_back(add(c, times(r, x)));
  for (const auto& f : t) {
    if (inward) add_facet(s, o + f[0], o + f[2], o + f[1], tag);
    else add_facet(s, o + f[0], o + f[1], o + f[2], tag);
  }
}

// Rotates every point of s by the rotations about x, y and z by angles a, b and c (tilted facets:
// their Steiner points lie on their planes to rounding only).
void rotate(MeshData& s, double a, double b, double c) {
  for (Point3& p : s.points) {
    const double y = std::cos(a) * p[1] - std::sin(a) * p[2], z = std::sin(a) * p[1] + std::cos(a) * p[2];
    p = {p[0], y, z};
    const double x2 = std::cos(b) * p[0] + std::sin(b) * p[2], z2 = -std::sin(b) * p[0] + std::cos(b) * p[2];
    p = {x2, p[1], z2};
    const double x3 = std::cos(c) * p[0] - std::sin(c) * p[1], y3 = std::sin(c) * p[0] + std::cos(c) * p[1];
    p = {x3, y3, p[2]};
  }
}

// The volume inside the closed triangles of s (outward for the outer shells, inward for holes).
double signed_enclosed_volume(const MeshData& s, std::size_t first, std::size_t last) {
  double v = 0;
  for (std::size_t f = first; f < last; ++f) {
    const Point3& a = s.points[static_cast<std::size_t>(s.facets[3 * f])];
    const Point3& b = s.points[static_cast<std::size_t>(s.facets[3 * f + 1])];
    const Point3& c = s.points[static_cast<std::size_t>(s.facets[3 * f + 2])];
    v += dot(a, cross(b, c)) / 6.0;
  }
  return v;
}

double triangle_area(const Point3& a, const Point3& b, const Point3& c) { return 0.5 * norm(cross(sub(b, a), sub(c, a))); }

// The distance from p to the closed triangle a b c: to its plane when p projects inside, else to its
// nearest edge.
double triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  const double w0 = dot(cross(sub(b, p), sub(c, p)), n) / nn, w1 = dot(cross(sub(c, p), sub(a, p)), n) / nn;
  if (w0 >= 0 && w1 >= 0 && 1 - w0 - w1 >= 0) return std::fabs(dot(sub(p, a), n)) / std::sqrt(nn);
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& [x, y] : {std::make_pair(a, b), std::make_pair(b, c), std::make_pair(c, a)}) {
    const Point3 d = sub(y, x);
    const double t = std::min(1.0, std::max(0.0, dot(sub(p, x), d) / dot(d, d)));
    nearest = std::min(nearest, norm(sub(p, add(x, times(t, d)))));
  }
  return nearest;
}

std::map<int, double> region_volumes(const TetMesh& mesh) {
  std::map<int, double> volume;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) volume[mesh.region(t)] += mesh.element_measure(t);
  return volume;
}

// Every output facet lies in its input facet (named by its line) and they cover it: areas to 1e-12.
// Returns the number of input facets covered.
std::size_t check_cover(const MeshData& surface, const MeshData& out, const std::set<int>& expected_facets) {
  std::map<int, double> area;
  for (std::size_t k = 0; k < out.n_facets(); ++k) {
    const int f = static_cast<int>(out.facet_lines[k]) - 1;
    REQUIRE(f >= 0);
    REQUIRE(static_cast<std::size_t>(f) < surface.n_facets());
    CHECK(out.facet_tags[k] == surface.facet_tags[static_cast<std::size_t>(f)]);
    const Point3& a = surface.points[static_cast<std::size_t>(surface.facets[3 * static_cast<std::size_t>(f)])];
    const Point3& b = surface.points[static_cast<std::size_t>(surface.facets[3 * static_cast<std::size_t>(f) + 1])];
    const Point3& c = surface.points[static_cast<std::size_t>(surface.facets[3 * static_cast<std::size_t>(f) + 2])];
    const Point3 n = cross(sub(b, a), sub(c, a));
    const double scale = std::sqrt(norm(n));
    std::array<Point3, 3> x;
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = out.points[static_cast<std::size_t>(out.facets[3 * k + static_cast<std::size_t>(i)])];
    for (const Point3& p : x) {
      CHECK(std::fabs(dot(sub(p, a), n)) / norm(n) <= 1e-12 * scale);
      // Barycentric coordinates, each at least -1e-12.
      const double w0 = dot(cross(sub(b, p), sub(c, p)), n) / dot(n, n), w1 = dot(cross(sub(c, p), sub(a, p)), n) / dot(n, n);
      CHECK(w0 >= -1e-12);
      CHECK(w1 >= -1e-12);
      CHECK(1.0 - w0 - w1 >= -1e-12);
    }
    area[f] += triangle_area(x[0], x[1], x[2]);
  }
  std::size_t covered = 0;
  for (int f : expected_facets) {
    const std::size_t k = static_cast<std::size_t>(f);
    const double exact = triangle_area(surface.points[static_cast<std::size_t>(surface.facets[3 * k])], surface.points[static_cast<std::size_t>(surface.facets[3 * k + 1])],
                                       surface.points[static_cast<std::size_t>(surface.facets[3 * k + 2])]);
    CHECK(std::fabs(area[f] - exact) <= 1e-12 * exact);
    covered += std::fabs(area[f] - exact) <= 1e-12 * exact ? 1 : 0;
  }
  return covered;
}

std::set<int> all_facets(const MeshData& s) {
  std::set<int> out;
  for (std::size_t f = 0; f < s.n_facets(); ++f) out.insert(static_cast<int>(f));
  return out;
}

// from_data accepts the result and the checker finds it valid, with the floor on 6V / l_max^3 of a
// mesh read from a file (the command checks its input so: apps/mesh_file.cpp).
TetMesh build_valid(const MeshData& out) {
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(out, warnings);
  for (const std::string& w : warnings) UNSCOPED_INFO(w);
  const CheckReport report = check_mesh(mesh, CheckOptions::input());
  INFO(report.to_string());
  REQUIRE(report.ok());
  return mesh;
}

// The checker after every stage of a pipeline.
struct CheckEveryStage : PipelineListener<TetMesh> {
  void on_stage_end(const PipelineRecord& record, const TetMesh& mesh) override {
    const CheckReport report = check_mesh(mesh);
    INFO("after " << to_string(record.stage) << ": " << report.to_string());
    REQUIRE(report.ok());
  }
};

// The refine pipeline at a uniform size, checked after every stage; the tags get their shapes first
// as the command gives them (faceted: set_faceted_surfaces; else set_flat_surfaces, `--curved`).
TetMesh refine(TetMesh mesh, double size, bool faceted = true) {
  if (faceted) set_faceted_surfaces(mesh);
  else set_flat_surfaces(mesh);
  PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = size;
  CheckEveryStage checker;
  Pipeline<TetMesh>(mesh, options, nullptr, &checker).run();
  return mesh;
}

// The refine pipeline at a uniform size gives a valid mesh, every dihedral within 5-170 degrees.
void refine_and_check(const TetMesh& input, double size, const std::map<int, double>& volumes, double volume_tolerance, bool faceted = true) {
  const TetMesh mesh = refine(input, size, faceted);
  const MeshInfo info = mesh_info(mesh);
  INFO("tets " << info.elements << ", dihedrals " << info.min_dihedral_deg << "-" << info.max_dihedral_deg);
  REQUIRE(info.valid);
  CHECK(info.min_dihedral_deg >= 5.0);
  CHECK(info.max_dihedral_deg <= 170.0);
  const std::map<int, double> after = region_volumes(mesh);
  REQUIRE(after.size() == volumes.size());
  for (const auto& [region, v] : volumes) CHECK(std::fabs(after.at(region) - v) <= volume_tolerance * v);
}

std::string error_of(const MeshData& s, const RegionSeeds& seeds = {}) {
  std::vector<std::string> warnings;
  try {
    tetrahedralize_surface(s, seeds, warnings);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("tetrahedralize_surface: the unit cube", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData s = empty_surface();
  add_box(s, {0, 0, 0}, {1, 1, 1}, {1, 2, 3, 4, 5, 6});
  s.tag_names[1] = "left";
  std::vector<std::string> warnings;
  SurfaceTetrahedralizationReport report;
  const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
  CHECK(warnings.empty());
  CHECK(report.n_input_points == 8);
  CHECK(report.n_regions == 1);
  CHECK(report.n_tets == out.n_elements());
  CHECK(out.tag_names.at(1) == "left");
  // The input nodes come first, unchanged.
  for (std::size_t i = 0; i < 8; ++i) CHECK(out.points[i] == s.points[i]);
  for (std::size_t e = 0; e < out.n_elements(); ++e) {
    const auto p = [&](int k) { return out.points[static_cast<std::size_t>(out.elements[4 * e + static_cast<std::size_t>(k)])]; };
    CHECK(orient3d(p(0), p(1), p(2), p(3)) == Orientation::Positive);
    CHECK(out.element_tags[e] == 0);
  }
  CHECK(check_cover(s, out, all_facets(s)) == 12);
  TetMesh mesh = build_valid(out);
  const auto volumes = region_volumes(mesh);
  REQUIRE(volumes.size() == 1);
  CHECK(std::fabs(volumes.at(0) - 1.0) <= 1e-14);
  CHECK(set_flat_surfaces(mesh) == 6);
  CHECK(mesh.surface(1).kind == SurfaceKind::Plane);
  CHECK(std::fabs(mesh.surface(1).axis[0]) == 1.0);
  refine_and_check(mesh, 0.2, {{0, 1.0}}, 1e-12);
}

TEST_CASE("tetrahedralize_surface: a cube with a cube hole by the nesting rule", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData s = empty_surface();
  add_box(s, {0, 0, 0}, {3, 3, 3}, 1);
  add_box(s, {1, 1.25, 1}, {2, 2, 1.5}, 2);
  std::vector<std::string> warnings;
  SurfaceTetrahedralizationReport report;
  const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
  CHECK(report.n_regions == 1);
  CHECK(check_cover(s, out, all_facets(s)) == 24);
  TetMesh mesh = build_valid(out);
  const auto volumes = region_volumes(mesh);
  REQUIRE(volumes.size() == 1);
  CHECK(std::fabs(volumes.at(0) - (27.0 - 0.375)) <= 1e-12 * 27);
  CHECK(mesh_info(mesh).tags.at(2) > 0);
  refine_and_check(mesh, 0.4, volumes, 1e-12);
}

TEST_CASE("tetrahedralize_surface: a cube with a spherical hole", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData s = empty_surface();
  add_box(s, {0, 0, 0}, {2, 2, 2}, {1, 2, 3, 4, 5, 6});
  add_icosphere(s, {1, 1, 1}, 0.5, 2, 7, true);
  std::vector<std::string> warnings;
  SurfaceTetrahedralizationReport report;
  const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
  INFO("Steiner points " << report.n_steiner_points << ", rounds " << report.recovery_rounds << ", tets " << report.n_tets);
  CHECK(report.n_input_points == 8 + 162);
  CHECK(check_cover(s, out, all_facets(s)) == s.n_facets());
  TetMesh mesh = build_valid(out);
  const double exact = signed_enclosed_volume(s, 0, s.n_facets());  // the hole's facets point inward
  const auto volumes = region_volumes(mesh);
  REQUIRE(volumes.size() == 1);
  CHECK(std::fabs(volumes.at(0) - exact) <= 1e-12 * exact);
  CHECK(set_flat_surfaces(mesh) == 6);  // the box's sides, not the sphere
  refine_and_check(mesh, 0.3, volumes, 1e-12);  // the sphere kept faceted
  refine_and_check(mesh, 0.3, volumes, 0.02, false);  // the Hermite surface through its vertices
}

TEST_CASE("tetrahedralize_surface: an icosphere kept faceted, or bent toward the sphere", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData s = empty_surface();
  add_icosphere(s, {0, 0, 0}, 1.0, 2, 3);  // edges 0.27 to 0.33
  std::vector<std::string> warnings;
  const MeshData out = tetrahedralize_surface(s, {}, warnings);
  const TetMesh input = build_valid(out);
  const double polyhedron = signed_enclosed_volume(s, 0, s.n_facets()), sphere = 4.0 * M_PI / 3.0;
  REQUIRE(std::fabs(region_volumes(input).at(0) - polyhedron) <= 1e-12 * polyhedron);
  {
    TetMesh shaped = input;
    CHECK(set_faceted_surfaces(shaped) == 1);
    CHECK(shaped.surface(3).kind == SurfaceKind::Faceted);
  }
  const TetMesh faceted = refine(input, 0.1);
  INFO("faceted: " << faceted.n_live_vertices() << " vertices, " << faceted.n_tets() << " tets");
  REQUIRE(faceted.n_live_vertices() > 4 * input.n_live_vertices());
  std::set<int> boundary;
  for (const BoundaryFace& bf : faceted.boundary_faces()) boundary.insert(bf.v.begin(), bf.v.end());
  double off = 0;
  for (int v : boundary) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < s.n_facets(); ++f)
      nearest = std::min(nearest, triangle_distance(faceted.point(v), s.points[static_cast<std::size_t>(s.facets[3 * f])],
                                                    s.points[static_cast<std::size_t>(s.facets[3 * f + 1])],
                                                    s.points[static_cast<std::size_t>(s.facets[3 * f + 2])]));
    off = std::max(off, nearest);
  }
  CHECK(boundary.size() > 2 * 162);
  CHECK(off < 1e-12);  // the radius is 1
  const double kept = region_volumes(faceted).at(0);
  CHECK(std::fabs(kept - polyhedron) <= 1e-12 * polyhedron);
  const MeshInfo info = mesh_info(faceted);
  CHECK(info.min_dihedral_deg >= 5.0);
  CHECK(info.max_dihedral_deg <= 170.0);
  // The Hermite default (--curved) moves the new points off the facets, toward the sphere.
  const double bent = region_volumes(refine(input, 0.1, false)).at(0);
  INFO("volumes: polyhedron " << polyhedron << ", Hermite " << bent << ", sphere " << sphere);
  CHECK(bent > polyhedron + 0.5 * (sphere - polyhedron));
  CHECK(bent < sphere * (1 + 1e-3));
}

TEST_CASE("tetrahedralize_surface: two nested shells kept as two regions by a region seed", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData s = empty_surface();
  add_box(s, {0, 0, 0}, {3, 3, 3}, 1);
  add_box(s, {1, 1, 1}, {2, 2, 2}, 5);
  s.tag_names[5] = "interface";
  const RegionSeeds seeds = {RegionSeed{{1.5, 1.5, 1.25}, false, 7, "--region 1.5,1.5,1.25:7"}};
  std::vector<std::string> warnings;
  SurfaceTetrahedralizationReport report;
  const MeshData out = tetrahedralize_surface(s, seeds, warnings, {}, &report);
  CHECK(report.n_regions == 2);
  CHECK(check_cover(s, out, all_facets(s)) == 24);
  const std::set<int> regions(out.element_tags.begin(), out.element_tags.end());
  CHECK(regions == std::set<int>{1, 7});  // the unseeded shell gets 1, the first tag no seed uses
  TetMesh mesh = build_valid(out);
  const auto volumes = region_volumes(mesh);
  CHECK(std::fabs(volumes.at(1) - 26.0) <= 1e-12 * 26);
  CHECK(std::fabs(volumes.at(7) - 1.0) <= 1e-12);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.interface_facets > 0);
  CHECK(info.interface_tags.at(5) == info.interface_facets);
  refine_and_check(mesh, 0.4, volumes, 1e-12);
}

TEST_CASE("tetrahedralize_surface: a box split by an internal face and a hole seed", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  // [0,2] x [0,1] x [0,1] with the square x = 1 inside: three edges of that square are in three
  // facets each.
  MeshData s = empty_surface();
  for (int k = 0; k < 12; ++k) s.points.push_back({static_cast<double>(k % 3), static_cast<double>((k / 3) % 2), static_cast<double>(k / 6)});
  auto id = [](int x, int y, int z) { return x + 3 * y + 6 * z; };
  auto quad = [&](int a, int b, int c, int d, int tag) {
    add_facet(s, a, b, c, tag);
    add_facet(s, a, c, d, tag);
  };
  quad(id(0, 0, 0), id(0, 0, 1), id(0, 1, 1), id(0, 1, 0), 1);
  quad(id(2, 0, 0), id(2, 1, 0), id(2, 1, 1), id(2, 0, 1), 2);
  for (int x = 0; x < 2; ++x) {
    quad(id(x, 0, 0), id(x + 1, 0, 0), id(x + 1, 0, 1), id(x, 0, 1), 3);
    quad(id(x, 1, 0), id(x, 1, 1), id(x + 1, 1, 1), id(x + 1, 1, 0), 3);
    quad(id(x, 0, 0), id(x, 1, 0), id(x + 1, 1, 0), id(x + 1, 0, 0), 3);
    quad(id(x, 0, 1), id(x + 1, 0, 1), id(x + 1, 1, 1), id(x, 1, 1), 3);
  }
  quad(id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1), 9);
  std::vector<std::string> warnings;
  SECTION("both halves kept: two regions and their interface") {
    const MeshData out = tetrahedralize_surface(s, {}, warnings);
    CHECK(check_cover(s, out, all_facets(s)) == s.n_facets());
    TetMesh mesh = build_valid(out);
    const auto volumes = region_volumes(mesh);
    CHECK(volumes.size() == 2);
    CHECK(std::fabs(volumes.at(1) - 1.0) <= 1e-14);
    CHECK(std::fabs(volumes.at(2) - 1.0) <= 1e-14);
    // Region 1 touches node 0 (x = 0).
    for (std::size_t e = 0; e < out.n_elements(); ++e) {
      double x = 0;
      for (int k = 0; k < 4; ++k) x += out.points[static_cast<std::size_t>(out.elements[4 * e + static_cast<std::size_t>(k)])][0];
      CHECK(out.element_tags[e] == (x < 4.0 ? 1 : 2));
    }
    CHECK(mesh_info(mesh).interface_tags.at(9) > 0);
    refine_and_check(mesh, 0.25, volumes, 1e-12);
  }
  SECTION("a hole seed removes the right half") {
    const RegionSeeds seeds = {RegionSeed{{1.5, 0.5, 0.25}, true, 0, "holes.txt:3"}};
    const MeshData out = tetrahedralize_surface(s, seeds, warnings);
    std::set<int> left;
    for (std::size_t f = 0; f < s.n_facets(); ++f) {
      bool is_left = true;
      for (int k = 0; k < 3; ++k) is_left = is_left && s.points[static_cast<std::size_t>(s.facets[3 * f + static_cast<std::size_t>(k)])][0] <= 1.0;
      if (is_left) left.insert(static_cast<int>(f));
    }
    CHECK(check_cover(s, out, left) == left.size());
    TetMesh mesh = build_valid(out);
    const auto volumes = region_volumes(mesh);
    REQUIRE(volumes.size() == 1);
    CHECK(std::fabs(volumes.at(0) - 1.0) <= 1e-14);  // one region, no region seed: tag 0
    CHECK(mesh_info(mesh).tags.at(9) > 0);           // the internal face is now boundary
    CHECK(warnings.size() == 1);                     // the right half's nodes 2, 5, 8, 11
  }
}

TEST_CASE("tetrahedralize_surface: rotated cubes (tilted facets and tetrahedra flat to rounding)", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("a cube: the four corners of a side are cocircular, their flat tetrahedra are swapped away") {
    MeshData s = empty_surface();
    add_box(s, {0, 0, 0}, {1, 1, 1}, {1, 2, 3, 4, 5, 6});
    rotate(s, 0.3, 0.7, 1.1);
    std::vector<std::string> warnings;
    SurfaceTetrahedralizationReport report;
    const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
    CHECK(report.n_flat_left == 0);
    CHECK(check_cover(s, out, all_facets(s)) == 12);
    TetMesh mesh = build_valid(out);
    CHECK(std::fabs(region_volumes(mesh).at(0) - 1.0) <= 1e-12);
    CHECK(set_flat_surfaces(mesh) == 6);
    refine_and_check(mesh, 0.2, {{0, 1.0}}, 1e-9);
  }
  SECTION("a cube with a cube hole") {
    // The four cocircular corners of two sides of the inner cube leave two tetrahedra flat to
    // rounding lying on those sides' subfacets, that neither an edge removal nor a 2-3 swap improves:
    // the split of a subsegment they hold takes them out (report.n_flat_split). Left in, they failed
    // CheckOptions::input() and the vertex smoothing of sliver removal divided by their double volume
    // (core3d/vertex_smoothing.cpp, now robust to it).
    MeshData s = empty_surface();
    add_box(s, {0, 0, 0}, {3, 3, 3}, 1);
    add_box(s, {1, 1, 1}, {2, 2, 2}, 2);
    rotate(s, 0.3, 0.7, 1.1);
    std::vector<std::string> warnings;
    SurfaceTetrahedralizationReport report;
    const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
    INFO("flat tetrahedra: " << report.n_flat_removed << " removed, " << report.n_flat_split << " by a subsegment split, " << report.n_flat_left << " left");
    // Since the cavity of an insertion shrinks away from a tetrahedron the operators could not use
    // (core3d/check.h, usable_tetrahedron), none is made: nothing to remove, nothing left.
    CHECK(report.n_flat_left == 0);
    CHECK(report.n_flat_removed + report.n_flat_split == 0);
    CHECK(check_cover(s, out, all_facets(s)) == 24);
    TetMesh mesh = build_valid(out);
    const auto volumes = region_volumes(mesh);
    CHECK(std::fabs(volumes.at(0) - 26.0) <= 1e-12 * 26);
    CHECK(set_faceted_surfaces(mesh) == 2);  // each cube one tag over its six sides: Faceted
    refine_and_check(mesh, 0.4, volumes, 1e-9);
  }
}

TEST_CASE("tetrahedralize_surface refuses open or self-meeting surfaces and bad seeds", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData cube = empty_surface();
  add_box(cube, {0, 0, 0}, {1, 1, 1}, 1);
  SECTION("open") {
    MeshData s = cube;
    s.facets.resize(s.facets.size() - 3);
    s.facet_tags.pop_back();
    s.facet_lines.pop_back();
    const std::string e = error_of(s);
    INFO(e);
    CHECK(e.find("surface.stl:") == 0);
    CHECK(e.find("the surface is not closed") != std::string::npos);
    CHECK(e.find("has no other facet") != std::string::npos);
  }
  SECTION("two intersecting cubes") {
    MeshData s = cube;
    add_box(s, {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, 2);
    const std::string e = error_of(s);
    INFO(e);
    CHECK(e.find("the surface meets itself") != std::string::npos);
    CHECK(e.find("(line ") != std::string::npos);
  }
  SECTION("a degenerate facet") {
    MeshData s = cube;
    s.points.push_back({0.5, 0, 0});
    add_facet(s, 0, 1, 8, 1);
    CHECK(error_of(s).find("facet 13 (line 13) (nodes 1 2 9) is degenerate") != std::string::npos);
  }
  SECTION("a seed on a facet") {
    const std::string e = error_of(cube, {RegionSeed{{0.5, 0.25, 0.0}, false, 3, "--region 0.5,0.25,0:3"}});
    INFO(e);
    CHECK(e.find("the seed --region 0.5,0.25,0:3 lies on the surface") != std::string::npos);
  }
  SECTION("a seed on an edge of the surface") {
    CHECK(error_of(cube, {RegionSeed{{0.5, 0.0, 0.0}, true, 0, "--hole 0.5,0,0"}}).find("lies on the surface") != std::string::npos);
  }
  SECTION("a seed outside the bounding box") {
    CHECK(error_of(cube, {RegionSeed{{2, 0.5, 0.5}, true, 0, "--hole 2,0.5,0.5"}}).find("outside the surface's bounding box") != std::string::npos);
  }
  SECTION("two seeds that disagree") {
    const std::string e = error_of(cube, {RegionSeed{{0.5, 0.5, 0.5}, false, 3, "a"}, RegionSeed{{0.25, 0.5, 0.5}, true, 0, "b"}});
    CHECK(e.find("the seeds a and b lie in the same part") != std::string::npos);
  }
  SECTION("the Steiner bound") {
    MeshData s = empty_surface();
    add_box(s, {0, 0, 0}, {2, 2, 2}, 1);
    add_icosphere(s, {1, 1, 1}, 0.5, 2, 2);
    std::vector<std::string> warnings;
    SurfaceTetrahedralizationOptions options;
    options.max_steiner_points = 1;
    try {
      tetrahedralize_surface(s, {}, warnings, options);
      SUCCEED("recovered within one Steiner point");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("cannot recover facet") != std::string::npos);
    }
  }
}

// Not run by default (a timing for the record): ./test_core3d "[.speed]" -s
TEST_CASE("tetrahedralize_surface: speed on an icosphere of level 5 in a box", "[.speed]") {
  for (int level : {5, 6}) {
    MeshData s = empty_surface();
    add_box(s, {-2, -2, -2}, {2, 2, 2}, 1);
    add_icosphere(s, {0, 0, 0}, 1.0, level, 2);
    std::vector<std::string> warnings;
    SurfaceTetrahedralizationReport report;
    const auto start = std::chrono::steady_clock::now();
    const MeshData out = tetrahedralize_surface(s, {}, warnings, {}, &report);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WARN("level " << level << ": " << s.n_facets() << " facets, " << report.n_steiner_points << " Steiner points, " << report.n_tets << " tets, "
                  << report.recovery_rounds << " rounds, " << seconds << " s");
    std::vector<std::string> w;
    const auto t0 = std::chrono::steady_clock::now();
    TetMesh mesh = TetMesh::from_data(out, w);
    const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(check_mesh(mesh).ok());
    WARN("from_data " << build << " s");
  }
}

// fuzz_boundary's find (tests/data/core3d/fuzz_flat_surface.msh, a mutated sphere-in-box surface
// with facets that nearly touch): with a small Steiner bound the recovery stopped with a tetrahedron
// flatter than the checker's floor among the kept ones, which the command's input check then
// refused as "not a valid mesh". Now the tetrahedralization refuses it itself, naming its corners, or
// reaches the bound and names the facets.
TEST_CASE("a surface whose facets nearly touch is refused, never handed on with a flat tetrahedron", "[surface]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  for (const char* file : {"fuzz_flat_surface.msh", "fuzz_no_cavity_surface.msh"})  // the second: a Steiner point with no
    for (const std::size_t bound : {std::size_t(200), std::size_t(0)}) {          // cavity after the flat-tet swaps
    const BoundaryInput input = read_boundary(std::string(EVOMESH_TEST_DATA) + "/core3d/" + file, warnings);
    SurfaceTetrahedralizationOptions options;
    options.max_steiner_points = bound;
    try {
      const MeshData cells = tetrahedralize_surface(input.data, input.seeds, warnings, options);
      const TetMesh mesh = TetMesh::from_data(cells, warnings);
      CHECK(check_mesh(mesh, CheckOptions::input()).ok());  // if it is accepted, it is a valid input
    } catch (const InputError& e) {
      const std::string why = e.what();
      INFO(why);
      CHECK((why.find("cannot be tetrahedralized") != std::string::npos || why.find("cannot recover facet") != std::string::npos));
    }
  }
}
