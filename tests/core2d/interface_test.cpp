// Regions and interfaces in 2D (tri_mesh.h): every triangle keeps its region through every operator,
// and an interface (an edge between two regions, or a tagged internal curve) is a constraint like
// the boundary: never swapped, never crossed by a cavity, split on its curve, collapsed only along
// itself, moved by its tag. The inputs are Gmsh meshes of tests/data/core2d (their .geo beside them).
#include "common/dynamic_cycle.h"
#include "common/error.h"
#include "common/pipeline.h"
#include "common/static_adaptation.h"
#include "common/length_density.h"
#include "core2d/static_adaptation.h"
#include "core2d/check.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/edge_flip.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core2d/tri_mesh.h"
#include "io/mesh_io.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/user_mesh_2d.h"

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;
using evomesh_test::EveryOperation;
using evomesh_test::read_test_mesh;

namespace {


std::map<int, double> region_areas(const TriMesh& mesh) {
  std::map<int, double> area;
  for (FaceHandle f : mesh.faces()) area[mesh.region(f)] += mesh.element_measure(f.idx());
  return area;
}

std::map<int, std::size_t> region_counts(const TriMesh& mesh) {
  std::map<int, std::size_t> n;
  for (FaceHandle f : mesh.faces()) ++n[mesh.region(f)];
  return n;
}

// The largest distance of a vertex of the interface edges tagged `tag` from the circle.
double interface_distance(const TriMesh& mesh, int tag, double cx, double cy, double r, std::size_t* n_vertices = nullptr) {
  std::set<int> vertices;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_interface(e) && mesh.tag(e) == tag) {
      vertices.insert(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx());
      vertices.insert(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx());
    }
  double worst = 0;
  for (int v : vertices) {
    const Vec3& p = mesh.point(VertexHandle(v));
    worst = std::max(worst, std::fabs(std::hypot(p[0] - cx, p[1] - cy) - r));
  }
  if (n_vertices) *n_vertices = vertices.size();
  return worst;
}


constexpr double kPi = 3.14159265358979323846;

}  // namespace

TEST_CASE("a file's regions make interfaces: constrained, on curves, counted by mesh_info", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh mesh = read_test_mesh("two_regions.msh");
  REQUIRE(check_mesh(mesh).ok());
  CHECK(region_counts(mesh).size() == 2);
  // The cut x = 2 is an interface by the regions alone (no line element names it): 13 edges, all
  // on x = 2, its two ends (on the walls) corners, every other vertex of it on its curve.
  std::size_t n = 0;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_interface(e)) continue;
    ++n;
    CHECK(mesh.tag(e) == 0);
    CHECK(mesh.is_constrained(e));
    CHECK(can_flip_edge(mesh, e) == Refusal::Boundary);
    for (unsigned k = 0; k < 2; ++k) CHECK(mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, k)))[0] == 2.0);
  }
  CHECK(n == 13);
  CHECK(mesh.n_interface_edges() == 13);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.interface_facets == 13);
  CHECK(info.regions.at(10) == 759);
  CHECK(info.regions.at(11) == 770);
  const std::string json = info.to_json().dump(-1);
  INFO(json);
  CHECK(json.find("\"regions\":{\"10\":759,\"11\":770}") != std::string::npos);
  CHECK(json.find("\"region_names\":{\"10\":\"upstream\",\"11\":\"downstream\"}") != std::string::npos);
  CHECK(json.find("\"interface_facets\":13") != std::string::npos);
}

TEST_CASE("refine keeps every triangle's region, the interface on x = 2 and each region's area", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = read_test_mesh("two_regions.msh");
  const std::map<int, double> before = region_areas(mesh);
  EveryOperation check;
  check.mesh = &mesh;
  check.regions = {10, 11};
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.04;
  Pipeline pipeline(mesh, options, &check);
  pipeline.run();
  CHECK(check.applied > 1000);
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  const std::map<int, std::size_t> counts = region_counts(mesh);
  REQUIRE(counts.size() == 2);
  CHECK(counts.at(10) > 3 * 759);
  CHECK(counts.at(11) > 3 * 770);
  // The downstream region is the rectangle [2, 4] x [0, 1]: its area exactly 2 up to rounding, the
  // interface still the segment x = 2 (its splits at chord midpoints of a straight curve).
  const std::map<int, double> after = region_areas(mesh);
  CHECK(after.at(11) == Approx(2.0).epsilon(1e-12));
  CHECK(after.at(10) == Approx(before.at(10)).epsilon(1e-3));
  std::size_t n = 0;
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_interface(e)) {
      ++n;
      for (unsigned k = 0; k < 2; ++k) CHECK(mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, k)))[0] == Approx(2.0).margin(1e-14));
    }
  CHECK(n >= 25);  // refined with the rest (13 edges of 0.077 to rho 0.04)
  CHECK(is_constrained_delaunay(mesh));
  CHECK(mesh_info(mesh).min_angle_deg >= 30.0);
}

TEST_CASE("a circular inclusion: refine and coarsen keep it on its circle and each region's area", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh input = read_test_mesh("inclusion.msh");
  const double exact_inclusion = kPi * 0.2 * 0.2, exact_matrix = 2.0 - exact_inclusion;
  const std::map<int, double> a0 = region_areas(input);
  const double input_error = std::fabs(a0.at(11) - exact_inclusion) / exact_inclusion;
  REQUIRE(interface_distance(input, 5, 0.7, 0.5, 0.2) < 1e-12);
  // "loose coarsen": an absolute Hausdorff bound of 0.01 lets the 21 interface edges of 0.06 go to
  // chords of 0.12 (each removed vertex 9e-3 off its new chord, 0.4% of the inclusion's area); the
  // default, 1e-3 of the diagonal (2.2e-3), keeps them.
  for (const char* recipe : {"refine", "coarsen", "loose coarsen"}) {
    INFO(recipe);
    const bool refine = std::string(recipe) == "refine", loose = std::string(recipe) == "loose coarsen";
    TriMesh mesh = input;
    EveryOperation check;
    check.mesh = &mesh;
    check.regions = {10, 11};
    PipelineOptions<TriMesh> options = refine ? refine_pipeline<TriMesh>() : coarsen_pipeline<TriMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = refine ? 0.025 : 0.12;
    if (loose) options.coarsening.collapse.hausdorff = 0.01;
    Pipeline pipeline(mesh, options, &check);
    pipeline.run();
    CHECK(check.problems.empty());
    for (const std::string& p : check.problems) UNSCOPED_INFO(p);
    std::size_t n = 0;
    const double distance = interface_distance(mesh, 5, 0.7, 0.5, 0.2, &n);
    CHECK(distance < 2e-3);
    const std::map<int, double> a = region_areas(mesh);
    CHECK(a.at(10) + a.at(11) == Approx(2.0).epsilon(1e-12));
    const double inclusion_error = std::fabs(a.at(11) - exact_inclusion) / exact_inclusion;
    const double matrix_error = std::fabs(a.at(10) - exact_matrix) / exact_matrix;
    if (refine) {
      CHECK(n > 2 * 21);
      CHECK(distance < 1e-4);  // Hermite on the reconstructed circle, with circle-exact normals
    } else {
      CHECK(mesh.n_faces() < input.n_faces() / 2);  // the plate is coarsened ...
    }
    if (loose) {
      CHECK(n < 21);  // ... and, under the loose bound, the interface too, losing area
      CHECK(inclusion_error > input_error + 2e-3);
    } else {
      if (!refine) CHECK(n == 21);  // ... but not the interface, which keeps its shape
      CHECK(inclusion_error <= input_error + 2e-3);
      CHECK(matrix_error <= input_error + 2e-3);
    }
  }
}

TEST_CASE("static adaptation to a front across the inclusion keeps regions, circle and areas", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  // An error estimator peaked along the line x = 0.7 through the inclusion's centre (eqs 1-4):
  // refinement crosses the interface, coarsening happens far from it.
  TriMesh mesh = read_test_mesh("inclusion.msh");
  const double exact_inclusion = kPi * 0.2 * 0.2, exact_matrix = 2.0 - exact_inclusion;
  const std::map<int, double> a0 = region_areas(mesh);
  const double input_error = std::fabs(a0.at(11) - exact_inclusion) / exact_inclusion;
  set_input_density(mesh);
  const std::size_t n0 = mesh.n_faces();
  ErrorSource source;
  source.function = [](const Point3& p) { return std::exp(-std::pow((p[0] - 0.7) / 0.05, 2)); };
  EveryOperation check;
  check.mesh = &mesh;
  check.regions = {10, 11};
  adapt_to_error(mesh, source, StaticAdaptationOptions<TriMesh>{}, &check);
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  CHECK(check_mesh(mesh).ok());
  CHECK(mesh.n_faces() > n0);  // the front refined
  CHECK(region_counts(mesh).size() == 2);
  CHECK(interface_distance(mesh, 5, 0.7, 0.5, 0.2) < 2e-3);
  const std::map<int, double> a = region_areas(mesh);
  CHECK(std::fabs(a.at(11) - exact_inclusion) / exact_inclusion <= input_error + 2e-3);
  CHECK(std::fabs(a.at(10) - exact_matrix) / exact_matrix <= input_error + 2e-3);
  CHECK(a.at(10) + a.at(11) == Approx(2.0).epsilon(1e-12));
  CHECK(mesh_info(mesh).min_angle_deg >= 30.0);
}

TEST_CASE("the inclusion moved by its interface's tag for 5 cycles stays a circle of its regions", "[interface][cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = read_test_mesh("inclusion.msh");
  const double exact_inclusion = kPi * 0.2 * 0.2;
  const double input_error = std::fabs(region_areas(mesh).at(11) - exact_inclusion) / exact_inclusion;
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.08, 0.0));  // 0.4 in 5 cycles
  EveryOperation check;
  check.mesh = &mesh;
  check.regions = {10, 11};
  DynamicCycle cycle(mesh, motion, 5, {}, &check);
  cycle.run();
  REQUIRE_FALSE(cycle.failed());
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  CHECK(r.ok());
  CHECK(region_counts(mesh).size() == 2);
  CHECK(interface_distance(mesh, 5, 1.1, 0.5, 0.2) < 2e-3);
  const std::map<int, double> a = region_areas(mesh);
  CHECK(std::fabs(a.at(11) - exact_inclusion) / exact_inclusion <= input_error + 2e-3);
  CHECK(a.at(10) + a.at(11) == Approx(2.0).epsilon(1e-12));
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.min_angle_deg >= 25.0);
  CHECK(info.max_angle_deg <= 130.0);
}

TEST_CASE("a tagged line inside one region is an internal curve: kept, split on itself, written back", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  // The channel's two regions made one: the cut x = 2 stays a constraint only because a line
  // element names it (tag 7), as a crack path or a material line given in a file would.
  std::vector<std::string> warnings;
  MeshData data = read_mesh(std::string(EVOMESH_TEST_DATA) + "/core2d/two_regions.msh", warnings);
  for (int& t : data.element_tags) t = 10;
  {
    const TriMesh plain = TriMesh::from_data(data, warnings);
    REQUIRE(plain.n_interface_edges() == 0);
    for (EdgeHandle e : plain.edges()) {
      const HalfedgeHandle h = plain.halfedge_handle(e, 0);
      const Vec3 &a = plain.point(plain.from_vertex_handle(h)), &b = plain.point(plain.to_vertex_handle(h));
      if (plain.is_boundary(e) || a[0] != 2.0 || b[0] != 2.0) continue;
      data.facets.push_back(plain.from_vertex_handle(h).idx());
      data.facets.push_back(plain.to_vertex_handle(h).idx());
      data.facet_tags.push_back(7);
    }
  }
  data.tag_names[7] = "cut";
  TriMesh mesh = TriMesh::from_data(data, warnings);
  REQUIRE(mesh.n_interface_edges() == 13);
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.04;
  Pipeline pipeline(mesh, options);
  pipeline.run();
  REQUIRE(check_mesh(mesh).ok());
  CHECK(mesh.n_interface_edges() >= 25);
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_interface(e)) CHECK(mesh.tag(e) == 7);
  // Written back as line elements of tag 7 inside the domain, and read again as the same curve.
  const MeshData out = mesh.to_data();
  std::size_t n7 = 0;
  for (int t : out.facet_tags) n7 += t == 7 ? 1 : 0;
  CHECK(n7 == mesh.n_interface_edges());
  const TriMesh again = TriMesh::from_data(out, warnings);
  CHECK(again.n_interface_edges() == mesh.n_interface_edges());
  CHECK(check_mesh(again).ok());
}
