// The 3D dynamic adaptation cycle (paper sections 5-8): the sphere of sphere-in-box moved along x.
#include "core3d/check.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_info.h"
#include "core3d/mesh_motion.h"
#include "core3d/pipeline.h"
#include "core3d/tet_mesher.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/move_rounds.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

constexpr double kSize = 0.3;  // coarse, for the test's time; the demo uses 0.2

TetMesh sphere_in_box(DynamicCycleOptions<TetMesh>* cycle) {
  MesherOptions mesher(kSize, kSize);
  mesher.tag_size = {{4, 0.4 * kSize}};
  mesher.rho_from_boundary = true;
  if (cycle) {
    cycle->rho.source = DensitySource::Uniform;
    cycle->rho.uniform_length = kSize;
    cycle->rho.tag_size = mesher.tag_size;
  }
  return mesh_domain(builtin_domain("sphere-in-box"), mesher);
}

// The full validity checker after every stage; the dihedral extremes at every cycle's end.
struct ValidatingListener : CycleListener<TetMesh> {
  std::size_t stages = 0;
  double min_dihedral_at_cycle_end = 180.0, max_dihedral_at_cycle_end = 0.0;
  std::map<int, std::size_t> tets_at_cycle_end;  // by cycle: after its last round
  void on_stage_end(int cycle, CycleStage stage, const TetMesh& mesh) override {
    ++stages;
    const CheckReport r = check_mesh(mesh);
    INFO("after stage " << to_string(stage) << ": " << r.to_string());
    REQUIRE(r.ok());
    if (stage == CycleStage::Enrich) {
      const MeshInfo info = mesh_info(mesh);
      min_dihedral_at_cycle_end = std::min(min_dihedral_at_cycle_end, info.min_dihedral_deg);
      max_dihedral_at_cycle_end = std::max(max_dihedral_at_cycle_end, info.max_dihedral_deg);
      tets_at_cycle_end[cycle] = info.elements;
    }
  }
};

// The largest distance of a tag-4 vertex from the sphere of radius 0.25 about `center`; `off` counts
// the vertices farther than 1e-9 (split points that fell back towards the chord where the exact point
// would have inverted a tetrahedron, core3d/boundary_enrichment.h).
double sphere_error(const TetMesh& mesh, const Point3& center, std::size_t* off = nullptr, std::size_t* all = nullptr) {
  double worst = 0.0;
  std::vector<char> seen(mesh.n_vertices(), 0);
  for (const BoundaryFace& f : mesh.boundary_faces()) {
    if (f.tag != 4) continue;
    for (int v : f.v) {
      if (seen[static_cast<std::size_t>(v)]) continue;
      seen[static_cast<std::size_t>(v)] = 1;
      const Point3& p = mesh.point(v);
      const double r = std::sqrt((p[0] - center[0]) * (p[0] - center[0]) + (p[1] - center[1]) * (p[1] - center[1]) + (p[2] - center[2]) * (p[2] - center[2]));
      worst = std::max(worst, std::fabs(r - 0.25));
      if (all) ++*all;
      if (off && std::fabs(r - 0.25) > 1e-9) ++*off;
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("five cycles move the sphere 2.5 with every state valid and the dihedral bounds kept", "[cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  DynamicCycleOptions<TetMesh> options;
  TetMesh mesh = sphere_in_box(&options);
  const MeshInfo initial = mesh_info(mesh);
  REQUIRE(sphere_error(mesh, {0.75, 0.5, 0.5}) < 1e-12);
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));
  ValidatingListener listener;
  DynamicCycle cycle(mesh, motion, 5, options, nullptr, &listener);
  REQUIRE(cycle.run());
  REQUIRE(cycle.records().size() == 5);
  CHECK(listener.stages >= 5u * kCycleStages);
  const MeshInfo final_info = mesh_info(mesh);
  INFO("initial dihedrals " << initial.min_dihedral_deg << ".." << initial.max_dihedral_deg << " (" << initial.elements << " tets), final "
                            << final_info.min_dihedral_deg << ".." << final_info.max_dihedral_deg << " (" << final_info.elements << " tets)");
  CHECK(final_info.min_dihedral_deg >= initial.min_dihedral_deg - 3.0);
  CHECK(listener.min_dihedral_at_cycle_end >= 5.0);
  CHECK(listener.max_dihedral_at_cycle_end <= 170.0);
  // The sphere moved 2.5 (its centre from x = 0.75 to 3.25); its vertices on the exact sphere to
  // rounding (the old ones moved rigidly, the new ones placed on the moved exact shape), but for the
  // few split points that fell back towards the chord, within the chord's sagitta.
  CHECK(mesh.surface(4).kind == SurfaceKind::Sphere);
  CHECK(mesh.surface(4).point[0] == Approx(3.25).margin(1e-12));
  std::size_t off = 0, all = 0;
  const double sagitta = (0.4 * kSize) * (0.4 * kSize) / (8 * 0.25);
  CHECK(sphere_error(mesh, {3.25, 0.5, 0.5}, &off, &all) < 1.5 * sagitta);
  INFO(off << " of " << all << " sphere vertices off the sphere");
  CHECK(off * 20 <= all);
  // The mesh neither explodes nor vanishes: after the first cycle's coarsening (the initial walls are
  // as fine as the sphere) the count stays within a factor 2.
  REQUIRE(listener.tets_at_cycle_end.size() == 5);
  for (const auto& [k, n] : listener.tets_at_cycle_end) {
    INFO("cycle " << k);
    CHECK(n < 2 * listener.tets_at_cycle_end[1]);
    CHECK(2 * n > listener.tets_at_cycle_end[1]);
  }
  for (const CycleRecord& r : cycle.records()) {
    CHECK(!r.move_failed);
    CHECK(r.collapses > 0);    // behind the sphere
    CHECK(r.insertions > 0);   // ahead of it
    CHECK(r.adaptation_share() > 0.0);
    CHECK(r.adaptation_share() < 1.0);
  }
}

TEST_CASE("keep_rigid_surfaces: the sphere moved 3 cycles keeps its surface mesh but for ears, its volume to rounding without", "[cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  DynamicCycleOptions<TetMesh> options;
  TetMesh mesh = sphere_in_box(&options);
  options.keep_rigid_surfaces = true;
  // The sphere's surface: its vertices by stable id, its faces as id triples; its volume.
  const auto surface = [](const TetMesh& m, std::map<std::int64_t, Point3>* points, std::set<std::array<std::int64_t, 3>>* faces) {
    double volume = 0;
    for (const BoundaryFace& f : m.boundary_faces()) {
      if (f.tag != 4) continue;
      std::array<std::int64_t, 3> ids{};
      for (int i = 0; i < 3; ++i) {
        ids[static_cast<std::size_t>(i)] = m.id(f.v[static_cast<std::size_t>(i)]);
        (*points)[m.id(f.v[static_cast<std::size_t>(i)])] = m.point(f.v[static_cast<std::size_t>(i)]);
      }
      std::sort(ids.begin(), ids.end());
      faces->insert(ids);
      const Point3 &a = m.point(f.v[0]), &b = m.point(f.v[1]), &c = m.point(f.v[2]);
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    return std::fabs(volume);
  };
  std::map<std::int64_t, Point3> before_points, after_points;
  std::set<std::array<std::int64_t, 3>> before_faces, after_faces;
  const double before_volume = surface(mesh, &before_points, &before_faces);
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));
  ValidatingListener listener;
  DynamicCycle cycle(mesh, motion, 3, options, nullptr, &listener);
  REQUIRE(cycle.run());
  const double after_volume = surface(mesh, &after_points, &after_faces);
  INFO(before_faces.size() << " sphere faces, volume " << before_volume << " -> " << after_volume);
  // The surface's faces are kept but where a boundary ear (a sliver on four of its vertices, which
  // no other operation may remove) was removed: each flips the diagonal under it, two faces for two
  // (core3d/boundary_ear.h), the volume changed by the sliver's.
  std::vector<std::array<std::int64_t, 3>> lost;
  std::set_difference(before_faces.begin(), before_faces.end(), after_faces.begin(), after_faces.end(), std::back_inserter(lost));
  INFO(lost.size() << " faces flipped by ears");
  CHECK(after_faces.size() == before_faces.size());
  CHECK(lost.size() % 2 == 0);
  CHECK(lost.size() <= 4);
  REQUIRE(after_points.size() == before_points.size());
  for (const auto& [id, p] : before_points) {
    const Point3& q = after_points.at(id);
    CHECK(std::fabs(q[0] - (p[0] + 1.5)) < 1e-12);
    CHECK(std::fabs(q[1] - p[1]) < 1e-12);
    CHECK(std::fabs(q[2] - p[2]) < 1e-12);
  }
  CHECK(std::fabs(after_volume - before_volume) < (lost.empty() ? 1e-13 : 1e-3) * before_volume);
  // The ears removed after the last stage the listener checked: the final mesh checked here.
  const CheckReport final_check = check_mesh(mesh);
  INFO(final_check.to_string());
  CHECK(final_check.ok());
  // The rest of the mesh adapted as usual, and no vertex is left locked.
  for (const CycleRecord& r : cycle.records()) {
    CHECK(r.collapses > 0);
    CHECK(r.insertions > 0);
  }
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (mesh.is_vertex_live(v)) CHECK_FALSE(mesh.is_kept(v));
  CHECK(listener.min_dihedral_at_cycle_end >= 5.0);
  CHECK(listener.max_dihedral_at_cycle_end <= 170.0);
}

TEST_CASE("the 3D cycle spends the deformation budget: a round that stops short ends at sigma_min below 0.15", "[cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  // The rule of the 2D cycle (core2d dynamic_cycle_test), from the same driver: a round's move stops
  // once an accepted sub-step's smallest sigma_min falls below motion.budget_sigma, above the
  // monitor's limit, and the rest of the cycle's motion goes to a further round.
  DynamicCycleOptions<TetMesh> options;
  CHECK(options.motion.budget_sigma == 0.15);
  CHECK(options.motion.sigma_min_limit == 0.1);
  TetMesh mesh = sphere_in_box(&options);
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));
  ValidatingListener validating;
  evomesh_test::check_cycle_spends_budget(mesh, motion, 2, options, &validating);
}

TEST_CASE("movement alone fails early, the cycle does not", "[cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  // The whole 2.5 at once, without adaptation: the monitor exhausts its halvings long before (the
  // previous test case runs the cycle through the same 2.5, one diameter per cycle).
  TetMesh moved = sphere_in_box(nullptr);
  BoundaryMotion all;
  all.set(4, TagMotion::translation_by(2.5, 0.0, 0.0));
  MeshMover mover(moved, all);
  mover.run();
  CHECK(mover.failed());
  CHECK(mover.reached() < 0.5);
  CHECK(mover.min_sigma() >= 0.1);
  CHECK(check_mesh(moved).ok());
}

TEST_CASE("Facets of a tag with an exact smooth shape make no feature edge and snapping puts points back on it", "[cycle3d]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = sphere_in_box(nullptr);
  REQUIRE(mesh.surface(4).kind == SurfaceKind::Sphere);
  // A sphere vertex pushed out radially by 0.05 (against a spacing of 0.12): its facets fold by more
  // than 30 degrees.
  int v = -1;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == 4) {
      v = f.v[0];
      break;
    }
  REQUIRE(v >= 0);
  const Point3 c = mesh.surface(4).point, p = mesh.point(v);
  const Point3 out = {c[0] + (p[0] - c[0]) * 1.2, c[1] + (p[1] - c[1]) * 1.2, c[2] + (p[2] - c[2]) * 1.2};
  TetMesh folded = mesh;
  folded.set_point(v, out);
  const BoundaryFeatures with_shape(folded);
  CHECK(with_shape.kind(v) == VertexKind::Surface);  // the sphere is smooth: no corner, no feature
  SurfaceShape none;
  folded.set_surface(4, none);
  const BoundaryFeatures without_shape(folded);
  CHECK(without_shape.n_feature_edges(v) > 0);  // without the shape the fold is a feature
  // The box's 12 edges stay feature edges either way (different tags meet there).
  CHECK(with_shape.count(VertexKind::Corner) >= 8);

  // Snapping: a sphere vertex moved inward by 0.00125, a sixth of the sagitta (the mesh stays valid), goes
  // back onto the exact sphere; nothing else moves.
  TetMesh inward = mesh;
  const Point3 in = {c[0] + (p[0] - c[0]) * 0.995, c[1] + (p[1] - c[1]) * 0.995, c[2] + (p[2] - c[2]) * 0.995};
  inward.set_point(v, in);
  REQUIRE(check_mesh(inward).ok());
  CHECK(snap_to_exact_surfaces(inward) == 1);
  const Point3 q = inward.point(v);
  const double r = std::sqrt((q[0] - c[0]) * (q[0] - c[0]) + (q[1] - c[1]) * (q[1] - c[1]) + (q[2] - c[2]) * (q[2] - c[2]));
  CHECK(std::abs(r - 0.25) < 1e-12);
  CHECK(check_mesh(inward).ok());
  for (int u = 0; u < static_cast<int>(mesh.n_vertices()); ++u)
    if (u != v) CHECK(inward.point(u) == mesh.point(u));
  CHECK(snap_to_exact_surfaces(inward) == 0);  // nothing left off its shape
}

TEST_CASE("a 3D cycle that moves nothing leaves a mesh refined to its rho nearly as it is", "[cycle][user]") {
  evomesh_test::FloatingPointTrap trap;
  // The balance of the cycle's coarsening (a tetrahedron whose longest edge is below 1.1 rho or its
  // shortest below 0.7 rho; no collapse makes an edge above 1.3 rho) and its enrichment (a
  // circumradius above that of the regular tetrahedron of edge 1.2 rho with an edge above 1.44 rho):
  // when enrichment refined by the circumradius alone, such a cycle on this mesh collapsed about
  // 8,000 edges and inserted 6,000 points every cycle, 42,000-45,700 tetrahedra.
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/sphere_hole.msh", warnings), warnings);
  PipelineOptions<TetMesh> refine = refine_pipeline<TetMesh>();
  refine.rho.source = DensitySource::Uniform;
  refine.rho.uniform_length = 0.12;
  Pipeline<TetMesh>(mesh, refine).run();
  const double n0 = static_cast<double>(mesh.n_tets());
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.0, 0.0, 0.0));
  DynamicCycleOptions<TetMesh> options;
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.12;
  ValidatingListener listener;
  DynamicCycle<TetMesh> cycle(mesh, motion, 4, options, nullptr, &listener);
  REQUIRE(cycle.run());
  const MeshInfo info = mesh_info(mesh);
  INFO("refined " << n0 << ", after 4 cycles " << info.elements);
  CHECK(info.valid);
  // 27,342 -> 25,829: the first cycles coarsen what the refinement left below 0.7 rho (1,403, 280,
  // 74 and 65 collapses; 793, 153, 40 and 41 insertions), then the mesh settles.
  CHECK(std::abs(static_cast<double>(info.elements) - n0) < 0.08 * n0);
  CHECK(info.min_dihedral_deg >= 10.0 - 1e-6);
  REQUIRE(cycle.records().size() == 4);
  for (const CycleRecord& r : cycle.records()) {
    INFO("cycle " << r.cycle << ": " << r.collapses << " collapses, " << r.insertions << " insertions, " << r.boundary_splits << " boundary splits");
    if (r.cycle < 3) continue;
    CHECK(static_cast<double>(r.collapses) < 0.005 * n0);
    CHECK(static_cast<double>(r.insertions + r.boundary_splits) < 0.005 * n0);
  }
}

TEST_CASE("the 3D cycle with default options on a user's gmsh mesh keeps sizes near the input's", "[cycle][user]") {
  evomesh_test::FloatingPointTrap trap;
  // tests/data/core3d/sphere_hole.msh (gmsh; sphere_hole.geo beside it): 5753 tetrahedra, graded
  // from 0.06 on the sphere to 0.25. The old default (rho from the boundary, taken again each
  // cycle) gave more than three times the tetrahedra in the first cycle.
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/sphere_hole.msh", warnings), warnings);
  const double n0 = static_cast<double>(mesh_info(mesh).elements);
  REQUIRE(n0 == 5753);
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.25, 0.0, 0.0));
  ValidatingListener listener;
  DynamicCycle<TetMesh> cycle(mesh, motion, 3, {}, nullptr, &listener);
  REQUIRE(cycle.run());
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.valid);
  CHECK(static_cast<double>(info.elements) > 0.75 * n0);
  CHECK(static_cast<double>(info.elements) < 1.25 * n0);
  CHECK(info.min_dihedral_deg >= 5.0);
  CHECK(info.max_dihedral_deg <= 170.0);
}
