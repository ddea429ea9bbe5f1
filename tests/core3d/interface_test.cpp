// Regions and interfaces in 3D (core3d/tet_mesh.h): where two regions meet the mesh is cut into
// twin boundary faces, so every operator that stops at the boundary stops there, and the operators
// that change an interface vertex or edge (split, collapse) change both sides. The input is a Gmsh
// mesh of tests/data/core3d/two_volumes.geo: the box [0,2] x [0,1] x [0,1] (region 10 "matrix")
// with a spherical inclusion of radius 0.25 at (0.75, 0.5, 0.5) (region 11 "inclusion"), the
// sphere tagged 5 "interface". Every run checks the mesh along the way and at the end: valid, every
// tetrahedron in region 10 or 11, the interface on the sphere (within 2e-3), each region's volume
// as close to the exact one as the input's was, give or take 0.5% (issue 17).
#include "common/dynamic_cycle.h"
#include "common/length_density.h"
#include "common/moved_fields.h"
#include "common/pipeline.h"
#include "common/static_adaptation.h"
#include "core3d/boundary_face_swap.h"
#include "core3d/check.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"
#include "core3d/static_adaptation.h"
#include "core3d/tet_mesh.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kExactInclusion = 4.0 / 3.0 * kPi * 0.25 * 0.25 * 0.25;
const double kExactMatrix = 2.0 - kExactInclusion;

TetMesh two_volumes() {
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/two_volumes.msh", warnings), warnings);
  for (const std::string& w : warnings) UNSCOPED_INFO(w);
  return mesh;
}

std::map<int, double> region_volumes(const TetMesh& mesh) {
  std::map<int, double> volume;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) volume[mesh.region(t)] += mesh.element_measure(t);
  return volume;
}

// The largest distance of a vertex of the faces tagged 5 from the sphere of radius 0.25 about c.
double interface_distance(const TetMesh& mesh, const Point3& c, std::size_t* n_vertices = nullptr) {
  std::set<int> vertices;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == 5) vertices.insert(f.v.begin(), f.v.end());
  double worst = 0;
  for (int v : vertices) {
    const Point3& p = mesh.point(v);
    worst = std::max(worst, std::fabs(std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2])) - 0.25));
  }
  if (n_vertices) *n_vertices = vertices.size();
  return worst;
}

// After every applied operation: no tetrahedron outside regions 10 and 11; every 50th operation
// (and the last, by the caller) the full checker, which also holds every interface pair.
struct EveryOperation : OperationObserver {
  const TetMesh* mesh = nullptr;
  std::size_t applied = 0;
  std::vector<std::string> problems;
  void on_operation(const OperationEvent& event) override {
    if (!event.applied() || event.kind == OperationKind::MoveSubstep || problems.size() > 3) return;
    ++applied;
    for (int t = 0; t < static_cast<int>(mesh->n_tet_slots()); ++t)
      if (!mesh->is_deleted(t) && mesh->region(t) != 10 && mesh->region(t) != 11) {
        problems.push_back(std::string(event.stage) + ": a tetrahedron of region " + std::to_string(mesh->region(t)));
        break;
      }
    if (applied % 50 != 0) return;
    const CheckReport r = check_mesh(*mesh);
    if (!r.ok()) problems.push_back(std::string(event.stage) + " (" + to_string(event.kind) + "): " + r.to_string());
  }
};

// What every test asserts at the end: valid, both regions, the interface at `centre`, volumes.
void check_result(const TetMesh& mesh, const Point3& centre, double input_error, double max_distance = 2e-3) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  CHECK(r.ok());
  const std::map<int, double> v = region_volumes(mesh);
  REQUIRE(v.size() == 2);
  CHECK(v.at(10) + v.at(11) == Approx(2.0).epsilon(1e-12));
  const double inclusion_error = std::fabs(v.at(11) - kExactInclusion) / kExactInclusion;
  const double matrix_error = std::fabs(v.at(10) - kExactMatrix) / kExactMatrix;
  INFO("inclusion volume " << v.at(11) << " (error " << inclusion_error << ", input " << input_error << ")");
  CHECK(inclusion_error <= input_error + 5e-3);
  CHECK(matrix_error <= input_error + 5e-3);
  CHECK(interface_distance(mesh, centre) < max_distance);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.min_dihedral_deg >= 5.0);
  CHECK(info.max_dihedral_deg <= 170.0);
}

double input_error() {
  return std::fabs(region_volumes(two_volumes()).at(11) - kExactInclusion) / kExactInclusion;
}

}  // namespace

TEST_CASE("a file's two volumes are cut at their interface: twin faces, checked, written once", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = two_volumes();
  REQUIRE(check_mesh(mesh).ok());
  // gmsh's 154 triangles on the sphere: 154 pairs, each face outward for its own side, the tag of
  // the file's triangle on both.
  CHECK(mesh.n_interface_faces() == 154);
  std::size_t outer = 0;
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
    const BoundaryFace& b = mesh.boundary_face(f);
    if (!mesh.is_interface_face(f)) {
      ++outer;
      CHECK(b.tag == 1);
      continue;
    }
    const BoundaryFace& o = mesh.boundary_face(b.twin);
    CHECK(o.twin == f);
    CHECK(b.tag == 5);
    CHECK(o.tag == 5);
    CHECK(mesh.region(b.tet) != mesh.region(o.tet));
  }
  CHECK(outer == 1834);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.boundary_facets == 1834);
  CHECK(info.interface_facets == 154);
  CHECK(info.interface_tags.at(5) == 154);
  // Written once per pair, read back the same.
  const MeshData data = mesh.to_data();
  CHECK(data.n_facets() == 1834 + 154);
  std::vector<std::string> warnings;
  const TetMesh again = TetMesh::from_data(data, warnings);
  CHECK(warnings.empty());
  CHECK(again.n_interface_faces() == 154);
  CHECK(check_mesh(again).ok());
  // An interface the file gives no triangle for still is one, with tag 0 and a warning.
  MeshData bare = data;
  bare.facets.clear();
  bare.facet_tags.clear();
  for (std::size_t k = 0; k < data.n_facets(); ++k) {
    if (data.facet_tags[k] == 5) continue;
    bare.facets.insert(bare.facets.end(), data.facets.begin() + static_cast<std::ptrdiff_t>(3 * k), data.facets.begin() + static_cast<std::ptrdiff_t>(3 * k + 3));
    bare.facet_tags.push_back(data.facet_tags[k]);
  }
  warnings.clear();
  const TetMesh untagged = TetMesh::from_data(bare, warnings);
  CHECK(untagged.n_interface_faces() == 154);
  REQUIRE(warnings.size() == 1);
  INFO(warnings[0]);
  CHECK(warnings[0].find("154 faces between two regions") != std::string::npos);
}

TEST_CASE("refine and coarsen keep the inclusion's regions, its sphere and the volumes", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh input = two_volumes();
  const double error0 = input_error();
  std::size_t n_interface0 = 0;
  interface_distance(input, {0.75, 0.5, 0.5}, &n_interface0);
  REQUIRE(n_interface0 == 79);
  // "loose coarsen": an absolute Hausdorff bound of 0.05 lets the sphere's edges of about 0.1 grow;
  // the default (1e-3 of the diagonal, 2.4e-3) keeps them.
  for (const char* recipe : {"refine", "coarsen", "loose coarsen"}) {
    INFO(recipe);
    const bool refine = std::string(recipe) == "refine", loose = std::string(recipe) == "loose coarsen";
    TetMesh mesh = input;
    EveryOperation check;
    check.mesh = &mesh;
    PipelineOptions<TetMesh> options = refine ? refine_pipeline<TetMesh>() : coarsen_pipeline<TetMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = refine ? 0.1 : 0.2;
    if (loose) {
      options.coarsening.collapse.hausdorff = 0.05;
      options.coarsening.collapse.hausdorff_ratio = 1.0;
    }
    Pipeline pipeline(mesh, options, &check);
    pipeline.run();
    CHECK(check.applied > 100);
    CHECK(check.problems.empty());
    for (const std::string& p : check.problems) UNSCOPED_INFO(p);
    std::size_t n = 0;
    interface_distance(mesh, {0.75, 0.5, 0.5}, &n);
    if (refine) {
      CHECK(mesh.n_tets() > 3 * input.n_tets());        // 6454 -> 23134
      CHECK(2 * n > 3 * n_interface0);  // split on the sphere (Hermite, fitted normals): 79 -> 132 ...
      CHECK(interface_distance(mesh, {0.75, 0.5, 0.5}) < 1e-3);
    } else {
      CHECK(mesh.n_tets() < input.n_tets());
    }
    if (!refine && !loose) CHECK(n == n_interface0);  // ... and not coarsened under the default bound
    if (loose) CHECK(n < n_interface0);                // ... but under the loose one, along itself
    if (loose) {
      // The loose bound loses volume, as it allows; the interface vertices stay on the sphere.
      CHECK(check_mesh(mesh).ok());
      CHECK(interface_distance(mesh, {0.75, 0.5, 0.5}) < 1e-12);
    } else {
      check_result(mesh, {0.75, 0.5, 0.5}, error0);
    }
  }
}

TEST_CASE("static adaptation to a front across the inclusion keeps regions, sphere and volumes", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  // An error estimator peaked on the plane x = 0.75 through the inclusion's centre (eqs 1-4):
  // refinement crosses the interface, coarsening happens far from it.
  TetMesh mesh = two_volumes();
  set_input_density(mesh);
  const std::size_t n0 = mesh.n_tets();
  ErrorSource source;
  source.function = [](const Point3& p) { return std::exp(-std::pow((p[0] - 0.75) / 0.08, 2)); };
  EveryOperation check;
  check.mesh = &mesh;
  adapt_to_error(mesh, source, StaticAdaptationOptions<TetMesh>{}, &check);
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  CHECK(mesh.n_tets() > n0);
  check_result(mesh, {0.75, 0.5, 0.5}, input_error());
}

TEST_CASE("the inclusion moved by its interface's tag for 5 cycles stays a sphere of its regions", "[interface][cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = two_volumes();
  const std::size_t n0 = mesh.n_tets();
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.1, 0.0, 0.0));  // 0.5 in 5 cycles
  EveryOperation check;
  check.mesh = &mesh;
  DynamicCycle<TetMesh> cycle(mesh, motion, 5, {}, &check);
  REQUIRE(cycle.run());
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  check_result(mesh, {1.25, 0.5, 0.5}, input_error());
  CHECK(static_cast<double>(mesh.n_tets()) > 0.75 * static_cast<double>(n0));
  CHECK(static_cast<double>(mesh.n_tets()) < 1.25 * static_cast<double>(n0));
}

TEST_CASE("a linear Interpolate field stays exact through 3 cycles of the moving inclusion, MoveWithVertex survivors keep theirs", "[interface][fields]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = two_volumes();
  const int u = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  const int m = mesh.add_field(FieldInfo{"m", 1, TransferRule::MoveWithVertex});
  auto linear = [](const Point3& p) { return 0.1 * p[0] - 0.3 * p[1] + 0.2 * p[2] + 0.7; };
  std::map<std::int64_t, double> original;  // by stable id
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    mesh.field(v, u, 0) = linear(mesh.point(v));
    mesh.field(v, m, 0) = linear(mesh.point(v));
    original[mesh.id(v)] = linear(mesh.point(v));
  }
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.1, 0.0, 0.0));
  DynamicCycle<TetMesh> cycle(mesh, motion, 3);
  REQUIRE(cycle.run());
  double worst = 0;
  std::size_t survivors = 0, kept = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (mesh.is_vertex_deleted(v)) continue;
    worst = std::max(worst, std::fabs(mesh.field(v, u, 0) - linear(mesh.point(v))));
    const auto it = original.find(mesh.id(v));
    if (it == original.end()) continue;
    ++survivors;
    kept += mesh.field(v, m, 0) == it->second;
  }
  INFO("worst Interpolate error " << worst << "; " << kept << " of " << survivors << " survivors kept their MoveWithVertex value");
  CHECK(worst < 1e-12);
  CHECK(survivors > 100);  // the 3D cycle replaces most vertices (its churn: the README)
  CHECK(kept == survivors);
}

TEST_CASE("transfer_vertex_fields between two tetrahedral meshes: linear fields exact", "[fields]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh coarse = two_volumes();
  const int u = coarse.add_field(FieldInfo{"u", 3, TransferRule::Interpolate});
  auto linear = [](const Point3& p, int c) { return (c + 1) * 0.1 * p[0] - 0.3 * p[1] + 0.2 * c * p[2] + 0.7; };
  for (int v = 0; v < static_cast<int>(coarse.n_vertices()); ++v)
    for (int c = 0; c < 3; ++c) coarse.field(v, u, c) = linear(coarse.point(v), c);
  TetMesh fine = two_volumes();
  PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.1;
  Pipeline<TetMesh>(fine, options).run();
  REQUIRE(fine.find_field("u") < 0);
  const std::size_t outside = transfer_vertex_fields(coarse, fine);
  const int g = fine.find_field("u");
  REQUIRE(g >= 0);
  double worst = 0;
  for (int v = 0; v < static_cast<int>(fine.n_vertices()); ++v)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(fine.field(v, g, c) - linear(fine.point(v), c)));
  CHECK(worst < 1e-12);
  CHECK(outside == 0);  // the box's faces are flat: every refined vertex lies in the coarse mesh
  CHECK_THROWS_AS(transfer_vertex_fields(coarse, fine, {"nosuch"}), std::invalid_argument);
}

TEST_CASE("a flat interface's 2-2 swap changes both sides at once, a curved or mixed one is refused", "[interface]") {
  evomesh_test::FloatingPointTrap trap;
  // tests/data/core3d/two_halves.msh (gmsh; two_halves.geo beside it): the box cut at x = 1.
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/two_halves.msh", warnings), warnings);
  REQUIRE(check_mesh(mesh).ok());
  const std::size_t pairs = mesh.n_interface_faces();
  REQUIRE(pairs == 118);
  std::size_t swapped = 0, refused = 0;
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()) && swapped < 10; ++f) {
    if (!mesh.is_interface_face(f) || !mesh.is_primary_face(f)) continue;
    const int t = mesh.boundary_face(f).tet;
    for (int k = 0; k < 6 && swapped < 10; ++k) {
      if (can_swap_22(mesh, t, k) != Refusal::None) {
        ++refused;
        continue;
      }
      const BoundarySwap22 plan = plan_swap_22(mesh, t, k);
      CHECK(plan.both_sides);
      std::array<int, 2> other{-1, -1};
      swap_22(mesh, t, k, &other);
      ++swapped;
      const CheckReport r = check_mesh(mesh);
      INFO(r.to_string());
      REQUIRE(r.ok());  // both sides conforming, twins paired, each side's region kept
      CHECK(mesh.region(other[0]) != mesh.region(t));
      break;  // t is gone
    }
  }
  CHECK(swapped == 10);
  CHECK(refused > 0);
  CHECK(mesh.n_interface_faces() == pairs);
  double left = 0, right = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) (mesh.region(t) == 21 ? left : right) += mesh.element_measure(t);
  CHECK(left == Approx(1.0).epsilon(1e-14));
  CHECK(right == Approx(1.0).epsilon(1e-14));
}
