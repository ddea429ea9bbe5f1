// The 3D enrichment family: boundary edge split, sliver removal, the Enricher (paper sections 2, 3, 7).
#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/edge_split.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/point_placement.h"
#include "core3d/sliver_removal.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_insert.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1p-53; }

double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) {
      const auto x = mesh.tet_points(t);
      v += orient3d_value(x[0], x[1], x[2], x[3]) / 6;
    }
  return v;
}

struct DihedralStats {
  double min_deg = 180, max_deg = 0;
  std::size_t under_10 = 0, under_5 = 0, over_170 = 0;
  std::size_t n_tets = 0;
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
    for (double d : q.dihedral_deg) {
      if (d < 10) ++s.under_10;
      if (d < 5) ++s.under_5;
      if (d > 170) ++s.over_170;
    }
  }
  return s;
}

std::string describe(const DihedralStats& s) {
  return std::to_string(s.n_tets) + " tets, dihedral min " + std::to_string(s.min_deg) + " max " + std::to_string(s.max_deg) +
         ", under 10: " + std::to_string(s.under_10) + ", under 5: " + std::to_string(s.under_5) + ", over 170: " + std::to_string(s.over_170);
}

TetMesh unit_box(int n) {
  BoxOptions box;
  box.nx = box.ny = box.nz = n;
  return make_box_mesh(box);
}

}  // namespace

TEST_CASE("point placement in a tetrahedron: the centroid, and tiny coordinates snapped to 0", "[core3d][placement]") {
  evomesh_test::FloatingPointTrap trap;
  const std::array<Point3, 4> x = {Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 2, 0}, Point3{0, 0, 4}};
  CHECK(tetrahedron_centroid(x) == Point3{0.25, 0.5, 1.0});
  // Below the predicates' range (kMinCoordinate = 1e-40) to 0; a mesh at the scale of 1e-31 keeps
  // its coordinates (found by fuzz_structure: the snap at 1e-30 flattened such a mesh's new points).
  const Point3 snapped = snap_tiny({1e-120, -1e-41, 1e-31});
  CHECK(snapped[0] == 0.0);
  CHECK(snapped[1] == 0.0);
  CHECK(snapped[2] == 1e-31);
}

TEST_CASE("split_edge bisects a boundary edge, its two boundary faces and its star", "[core3d][edge_split]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, 0.5);
  const int field = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, field, 0) = mesh.point(v)[0] + 2 * mesh.point(v)[1];
  const BoundaryFace bf = mesh.boundary_face(0);
  const int a = bf.v[0], b = bf.v[1];
  const int t = bf.tet;
  const int k = local_edge(mesh, t, a, b);
  REQUIRE(k >= 0);
  REQUIRE(is_boundary_edge(mesh, t, k));
  std::vector<int> star;
  REQUIRE(edge_star(mesh, t, k, star));
  const std::size_t n_tets = mesh.n_tets(), n_faces = mesh.n_boundary_faces();
  const double volume = total_volume(mesh);
  REQUIRE(can_split_edge(mesh, t, k) == Refusal::None);
  std::vector<int> created;
  const int m = split_edge(mesh, t, k, nullptr, &created);
  CHECK(created.size() == 2 * star.size());
  CHECK(mesh.n_tets() == n_tets + star.size());
  CHECK(mesh.n_boundary_faces() == n_faces + 2);
  CHECK(mesh.boundary_face(static_cast<int>(n_faces)).tag == bf.tag);
  CHECK(mesh.rho(m) == Approx(0.5));
  CHECK(mesh.field(m, field, 0) == Approx(mesh.point(m)[0] + 2 * mesh.point(m)[1]));
  CHECK(total_volume(mesh) == Approx(volume));
  const CheckReport local = check_local(mesh, created);
  INFO(local.to_string());
  CHECK(local.ok());
  const CheckReport full = check_mesh(mesh);
  INFO(full.to_string());
  CHECK(full.ok());

  // A point far off the chord inverts a half: refused, nothing changes.
  const BoundaryFace bf2 = mesh.boundary_face(1);
  const int t2 = bf2.tet, k2 = local_edge(mesh, t2, bf2.v[0], bf2.v[1]);
  const Point3 &p0 = mesh.point(bf2.v[0]), &p1 = mesh.point(bf2.v[1]);
  const Point3 far = {0.5 * (p0[0] + p1[0]) + 5.0, 0.5 * (p0[1] + p1[1]) - 5.0, 0.5 * (p0[2] + p1[2]) + 5.0};
  CHECK(can_split_edge(mesh, t2, k2, &far) == Refusal::Inversion);

  // A point slightly off the chord, towards the inside (where a Hermite placement may put it): split.
  const Point3 near = {0.5 * (p0[0] + p1[0]) + 0.01 * (0.5 - p0[0]), 0.5 * (p0[1] + p1[1]) + 0.01 * (0.5 - p0[1]),
                       0.5 * (p0[2] + p1[2]) + 0.01 * (0.5 - p0[2])};
  REQUIRE(can_split_edge(mesh, t2, k2, &near) == Refusal::None);
  const int m2 = split_edge(mesh, t2, k2, &near, &created);
  CHECK(mesh.point(m2) == near);
  const CheckReport off = check_mesh(mesh);
  INFO(off.to_string());
  CHECK(off.ok());
}

TEST_CASE("random boundary splits and insertions keep the mesh valid", "[core3d][edge_split][property]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, 0.5);
  std::mt19937_64 rng(20260214);
  CavityInserter inserter(mesh);
  std::size_t n_splits = 0, n_insertions = 0;
  for (int it = 0; it < 400; ++it) {
    std::vector<int> touched;
    if (rng() % 2 == 0) {
      const int f = static_cast<int>(rng() % mesh.n_boundary_faces());
      const BoundaryFace& bf = mesh.boundary_face(f);
      const int i = static_cast<int>(rng() % 3);
      const int t = bf.tet, k = local_edge(mesh, t, bf.v[static_cast<std::size_t>(i)], bf.v[static_cast<std::size_t>((i + 1) % 3)]);
      REQUIRE(k >= 0);
      REQUIRE(is_boundary_edge(mesh, t, k));
      if (can_split_edge(mesh, t, k) != Refusal::None) continue;
      split_edge(mesh, t, k, nullptr, &touched);
      ++n_splits;
    } else {
      const Point3 p = {uniform(rng, 0.01, 0.99), uniform(rng, 0.01, 0.99), uniform(rng, 0.01, 0.99)};
      int start = 0;
      while (mesh.is_deleted(start)) ++start;
      const PointLocation loc = locate_point(mesh, p, start);
      if (loc.where == Location::Outside || loc.where == Location::OnVertex) continue;
      if (inserter.find_cavity(p, loc.tet) != Refusal::None) continue;
      inserter.insert(p);
      touched = inserter.new_tets();
      ++n_insertions;
    }
    const CheckReport local = check_local(mesh, touched);
    INFO("iteration " << it << ": " << local.to_string());
    REQUIRE(local.ok());
  }
  CHECK(n_splits > 50);
  CHECK(n_insertions > 50);
  const CheckReport full = check_mesh(mesh);
  INFO(full.to_string());
  CHECK(full.ok());
  CHECK(total_volume(mesh) == Approx(1.0));
}

TEST_CASE("SliverRemover removes hand-made slivers", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  // A 3x3x3 Kuhn box whose interior vertices are pushed towards planes of their neighbours: the
  // tetrahedra around them become flat.
  TetMesh mesh = unit_box(3);
  set_uniform_density(mesh, 1.0 / 3);
  // Push one interior vertex along a direction until just before a tetrahedron of its star inverts.
  int moved = -1;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3 p = mesh.point(v);
    if (std::abs(p[0] - 1.0 / 3) + std::abs(p[1] - 1.0 / 3) + std::abs(p[2] - 1.0 / 3) < 1e-9) moved = v;
  }
  REQUIRE(moved >= 0);
  const Point3 origin = mesh.point(moved);
  const Point3 direction = {0.3, 0.1, -0.06};
  double s = 0, limit = 1;  // bisection on the largest valid move
  for (int it = 0; it < 40; ++it) {
    const double trial = 0.5 * (s + limit);
    mesh.set_point(moved, {origin[0] + trial * direction[0], origin[1] + trial * direction[1], origin[2] + trial * direction[2]});
    (check_mesh(mesh).ok() ? s : limit) = trial;
  }
  s *= 0.97;
  mesh.set_point(moved, {origin[0] + s * direction[0], origin[1] + s * direction[1], origin[2] + s * direction[2]});
  REQUIRE(check_mesh(mesh).ok());
  const DihedralStats before = dihedral_stats(mesh);
  INFO("before: " << describe(before));
  REQUIRE(before.under_10 > 0);
  OperationCounter counter;
  SliverRemover remover(mesh, {}, &counter);
  remover.run();
  const DihedralStats after = dihedral_stats(mesh);
  INFO("after: " << describe(after) << "; edge removals " << remover.n_edge_removals() << ", face swaps " << remover.n_face_swaps()
                 << ", insertions " << remover.n_insertions() << ", refused " << remover.n_refused());
  const CheckReport full = check_mesh(mesh);
  INFO(full.to_string());
  CHECK(full.ok());
  CHECK(counter.applied(OperationKind::Swap) + counter.applied(OperationKind::Insertion) > 0);
  CHECK(after.min_deg > before.min_deg);
  CHECK(after.under_10 < before.under_10);
  CHECK(total_volume(mesh) == Approx(1.0));
}

TEST_CASE("Enricher: stepping and running give the same mesh", "[core3d][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh a = unit_box(2), b = unit_box(2);
  set_uniform_density(a, 0.3);
  set_uniform_density(b, 0.3);
  OperationCounter counter_a, counter_b;
  Enricher run_enricher(a, {}, &counter_a);
  run_enricher.run();
  Enricher step_enricher(b, {}, &counter_b);
  std::size_t steps = 0;
  while (step_enricher.step() != StepStatus::Done) ++steps;
  CHECK(steps > 0);
  CHECK(evomesh_test::mesh_difference(a, b) == "");
  CHECK(counter_a.applied(OperationKind::Insertion) == counter_b.applied(OperationKind::Insertion));
  CHECK(check_mesh(a).ok());
  CHECK(run_enricher.n_insertions() > 0);
  CHECK(run_enricher.n_boundary_splits() > 0);
}

// Regression, as in 2D: insertion and boundary split carry any number of fields (the 2D inserter
// had a cap of 16 that threw mid-refinement).
TEST_CASE("Enricher: refinement with more than 16 fields interpolates every one exactly", "[core3d][enrichment][fields]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, 0.3);
  constexpr int kFields = 20;
  auto value = [](int i, const Point3& p) { return 0.5 * i + (1.0 + 0.1 * i) * p[0] - 0.3 * i * p[1] + 0.2 * p[2]; };
  std::vector<int> fields;
  for (int i = 0; i < kFields; ++i) fields.push_back(mesh.add_field(FieldInfo{"f" + std::to_string(i), 1, TransferRule::Interpolate}));
  const int n_old = static_cast<int>(mesh.n_vertices());
  for (int v = 0; v < n_old; ++v)
    for (int i = 0; i < kFields; ++i) mesh.field(v, fields[at(i)], 0) = value(i, mesh.point(v));
  EnrichmentOptions options;
  options.remove_slivers = false;  // vertex smoothing moves vertices: only insertions and splits here
  options.smooth_to_rho = false;
  Enricher enricher(mesh, options);
  enricher.run();
  CHECK(enricher.n_insertions() > 0);
  CHECK(enricher.n_boundary_splits() > 0);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  // A linear field is reproduced exactly by linear interpolation (the box's faces are flat: the
  // boundary points are chord midpoints).
  for (int v = n_old; v < static_cast<int>(mesh.n_vertices()); ++v)
    for (int i = 0; i < kFields; ++i) CHECK(mesh.field(v, fields[at(i)], 0) == Approx(value(i, mesh.point(v))).margin(1e-12));
  CHECK(mesh.n_vertices() == static_cast<std::size_t>(n_old) + enricher.n_insertions() + enricher.n_boundary_splits());
}

// Refinement and sliver removal timed apart: bench_evomesh sliver-removal (bench/README.md).
TEST_CASE("Enricher refines the box to a uniform rho 0.1", "[core3d][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, 0.1);
  EnrichmentOptions options;
  options.remove_slivers = false;
  options.smooth_to_rho = false;
  Enricher enricher(mesh, options);
  enricher.run();
  {
    const CheckReport full = check_mesh(mesh);
    INFO(full.to_string());
    REQUIRE(full.ok());
  }
  std::size_t over = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    if (enricher.size_ratio(t) > 1 + 1e-12) ++over;
  }
  const DihedralStats before = dihedral_stats(mesh);
  INFO(enricher.n_insertions() << " insertions, " << enricher.n_boundary_splits() << " boundary splits, " << enricher.n_refused()
                               << " refused; before sliver removal: " << describe(before));
  // The size bound holds except where every placement was refused (a circumcenter outside or
  // encroaching on a short boundary face, on a tetrahedron too small by its edges for the centroid
  // fallback): a handful at the box's boundary.
  INFO(over << " of " << before.n_tets << " tetrahedra above the size bound");
  CHECK(over * 200 < before.n_tets);
  SliverRemover remover(mesh);
  remover.run();
  const CheckReport full = check_mesh(mesh);
  INFO(full.to_string());
  REQUIRE(full.ok());
  CHECK(total_volume(mesh) == Approx(1.0));
  const DihedralStats after = dihedral_stats(mesh);
  INFO("after (" << remover.n_edge_removals() << " edge removals, " << remover.n_face_swaps() << " face swaps, " << remover.n_insertions()
                 << " insertions, " << remover.n_refused() << " refused): " << describe(after));
  CHECK(after.under_10 <= before.under_10);
  CHECK(after.min_deg >= 5.0);
  CHECK(after.max_deg <= 170.0);
}
