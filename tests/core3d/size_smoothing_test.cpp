// Smoothing to rho (core3d/size_smoothing.h): the box refined by Delaunay insertion, then its
// vertices moved nearer rho: more edges within [0.7, 1.4] rho, the mesh valid after every move (the
// full checker), the worst dihedral score of the mesh not lowered (each star keeps min(its worst
// score, the floor)), the walls' vertices on their walls (the box's volume to rounding), a linear
// Interpolate field still linear at the moved vertices, kept vertices where they were.
#include "common/element_quality.h"
#include "common/length_density.h"
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/enrichment.h"
#include "core3d/size_smoothing.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_smoothing.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

double share_in_band(const TetMesh& mesh) {  // over tetrahedron edges (an edge once per tetrahedron)
  std::size_t in = 0, all = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto& tv = mesh.tet(t);
    for (const auto& e : tet_edge_vertices) {
      const int a = tv[at(e[0])], b = tv[at(e[1])];
      const double r = norm(sub(mesh.point(a), mesh.point(b))) / (0.5 * (mesh.rho(a) + mesh.rho(b)));
      ++all;
      in += r >= 0.7 && r <= 1.4;
    }
  }
  return static_cast<double>(in) / static_cast<double>(all);
}

double worst_score(const TetMesh& mesh) {
  double worst = 180;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto x = mesh.tet_points(t);
    worst = std::min(worst, dihedral_score(x[0], x[1], x[2], x[3]));
  }
  return worst;
}

double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto x = mesh.tet_points(t);
    v += orient3d_value(x[0], x[1], x[2], x[3]) / 6;
  }
  return v;
}

double linear(const Point3& p) { return 1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2]; }

// The unit box (2 x 2 x 2 Kuhn cells) refined by the Enricher to rho 0.2, with or without its
// smoothing to rho, checked.
TetMesh refined_box(bool smooth_to_rho, std::size_t* size_moves = nullptr) {
  BoxOptions box;
  box.nx = box.ny = box.nz = 2;
  TetMesh mesh = make_box_mesh(box);
  set_uniform_density(mesh, 0.2);
  EnrichmentOptions options;
  options.smooth_to_rho = smooth_to_rho;
  Enricher enricher(mesh, options);
  enricher.run();
  mesh.compact();
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
  if (size_moves) *size_moves = enricher.n_size_moves();
  return mesh;
}

struct Counter : OperationObserver {
  std::size_t applied = 0, refused = 0;
  void on_operation(const OperationEvent& e) override {
    CHECK(e.kind == OperationKind::Smooth);
    CHECK(std::string(e.stage) == "size");
    (e.applied() ? applied : refused) += 1;
  }
};

}  // namespace

TEST_CASE("smoothing to rho: more edges near rho, every move valid, the worst dihedral kept, walls and fields exact", "[core3d][size_smoothing]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(false);
  const int f = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, f, 0) = linear(mesh.point(v));
  // One interior vertex kept.
  int kept = -1;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()) && kept < 0; ++v) {
    const Point3 p = mesh.point(v);
    if (p[0] > 0.3 && p[0] < 0.7 && p[1] > 0.3 && p[1] < 0.7 && p[2] > 0.3 && p[2] < 0.7) kept = v;
  }
  REQUIRE(kept >= 0);
  mesh.set_kept(kept, true);
  const Point3 kept_at = mesh.point(kept);
  const TetMesh before = mesh;
  const double share0 = share_in_band(mesh), worst0 = worst_score(mesh), volume0 = total_volume(mesh);

  Counter counter;
  SizeSmoother smoother(mesh, {}, &counter);
  double worst = worst0;
  for (StepStatus s = smoother.step(); s != StepStatus::Done; s = smoother.step()) {
    if (s != StepStatus::Applied) continue;
    const CheckReport r = check_mesh(mesh);
    INFO(r.to_string());
    REQUIRE(r.ok());
    const double w = worst_score(mesh);
    CHECK(w >= std::min(worst, SmoothingOptions{}.size_quality_floor) - 1e-12);
    worst = std::min(worst, w);
  }
  const double share1 = share_in_band(mesh);
  INFO("share " << share0 << " -> " << share1 << ", worst score " << worst0 << " -> " << worst_score(mesh) << ", " << smoother.n_moves()
                << " moves, " << smoother.n_refused() << " refused");
  CHECK(smoother.n_moves() > 0);
  CHECK(counter.applied == smoother.n_moves());
  CHECK(counter.refused == smoother.n_refused());
  CHECK(share1 > share0 + 0.03);
  CHECK(worst_score(mesh) >= std::min(worst0, SmoothingOptions{}.size_quality_floor) - 1e-12);
  CHECK(std::abs(total_volume(mesh) - volume0) < 1e-12);
  CHECK(mesh.point(kept) == kept_at);
  std::size_t moved = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3 a = before.point(v), b = mesh.point(v);
    if (a == b) continue;
    ++moved;
    for (int c = 0; c < 3; ++c)
      if (a[at(c)] == 0.0 || a[at(c)] == 1.0) CHECK(b[at(c)] == a[at(c)]);  // on its wall
    CHECK(std::abs(mesh.field(v, f, 0) - linear(b)) < 1e-12);
    CHECK(mesh.rho(v) == Approx(0.2).margin(1e-12));
  }
  CHECK(moved > 0);
  CHECK(moved <= smoother.n_moves());  // a vertex may move in both sweeps
}

TEST_CASE("the Enricher ends with smoothing to rho: the box at rho 0.2 has more of its edges near rho than without", "[core3d][size_smoothing][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  std::size_t plain_moves = 0, smoothed_moves = 0;
  const TetMesh plain = refined_box(false, &plain_moves), smoothed = refined_box(true, &smoothed_moves);
  CHECK(plain_moves == 0);
  CHECK(smoothed_moves > 0);
  INFO("share " << share_in_band(plain) << " -> " << share_in_band(smoothed));
  CHECK(plain.n_tets() == smoothed.n_tets());
  CHECK(share_in_band(smoothed) > share_in_band(plain) + 0.03);
  CHECK(worst_score(smoothed) >= std::min(worst_score(plain), SmoothingOptions{}.size_quality_floor) - 1e-12);
}

TEST_CASE("smoothing to rho refuses a mesh without rho and options it cannot honour, naming them", "[core3d][size_smoothing]") {
  BoxOptions box;
  box.nx = box.ny = box.nz = 1;
  TetMesh mesh = make_box_mesh(box);
  REQUIRE_FALSE(mesh.has_rho());
  CHECK_THROWS_WITH(SizeSmoother(mesh), Catch::Contains("smoothing to rho needs rho"));
  set_uniform_density(mesh, 0.5);
  SizeSmoothingOptions quality;
  quality.vertex.objective = SmoothingObjective::Quality;
  CHECK_THROWS_WITH(SizeSmoother(mesh, quality), Catch::Contains("objective"));
  SizeSmoothingOptions band;
  band.high = band.low;
  CHECK_THROWS_WITH(SizeSmoother(mesh, band), Catch::Contains("options.high > options.low"));
  const TetMesh before = mesh;
  SizeSmoother ok(mesh);  // a valid request changes nothing before it steps
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) CHECK(mesh.point(v) == before.point(v));
}
