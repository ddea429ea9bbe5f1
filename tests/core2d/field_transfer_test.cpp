// Fields through the operators (their declared rules) and between meshes.
#include "core2d/check.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/enrichment.h"
#include "core2d/field_transfer.h"
#include "core2d/rectangle_mesh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {
double linear(const Vec3& p) { return 1.0 + 2.0 * p[0] - 3.0 * p[1]; }
}

TEST_CASE("insertion interpolates linearly, collapse keeps the survivor's values", "[fields]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("square"), MesherOptions{0.2, 0, true, {}});
  const int lin = mesh.add_field(FieldInfo{"linear", 1, TransferRule::Interpolate});
  const int keep = mesh.add_field(FieldInfo{"keep", 1, TransferRule::KeepSurvivor});
  const int stale = mesh.add_field(FieldInfo{"stale", 1, TransferRule::Recompute});
  for (VertexHandle v : mesh.vertices()) {
    mesh.field(v, lin)[0] = linear(mesh.point(v));
    mesh.field(v, keep)[0] = static_cast<double>(mesh.id(v));
    mesh.field(v, stale)[0] = 7.0;
  }
  const std::int64_t first_new = mesh.next_id();
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.05);
  enrich(mesh);
  REQUIRE(check_mesh(mesh).ok());
  std::size_t checked = 0;
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.id(v) < first_new) continue;
    ++checked;
    // Interpolation of a linear field is exact (boundary points on straight walls too).
    CHECK(mesh.field(v, lin)[0] == Approx(linear(mesh.point(v))).margin(1e-12));
    CHECK(mesh.field(v, stale)[0] == 0.0);
    // KeepSurvivor on insertion: the value of a vertex of the triangle that held the point.
    CHECK(mesh.field(v, keep)[0] < static_cast<double>(first_new));
  }
  CHECK(checked > 100);
  // Collapse: survivors keep their values exactly.
  std::vector<std::pair<std::int64_t, double>> before;
  for (VertexHandle v : mesh.vertices()) before.emplace_back(mesh.id(v), mesh.field(v, keep)[0]);
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.2);
  Coarsener coarsener(mesh);
  coarsener.run();
  REQUIRE(coarsener.n_collapses() > 0);
  mesh.compact();
  REQUIRE(check_mesh(mesh).ok());
  for (VertexHandle v : mesh.vertices()) {
    const auto it = std::find_if(before.begin(), before.end(), [&](const auto& b) { return b.first == mesh.id(v); });
    REQUIRE(it != before.end());
    CHECK(mesh.field(v, keep)[0] == it->second);
  }
}

// Regression: CavityInserter::insert copied the fields through a fixed array of 16 and asserted
// n_fields <= 16, so a mesh carrying more fields threw in the middle of its refinement.
TEST_CASE("refinement with more than 16 fields interpolates every one exactly", "[fields][insertion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("square"), MesherOptions{0.2, 0, true, {}});
  constexpr int kFields = 20;
  auto value = [](int i, const Vec3& p) { return 0.5 * i + (1.0 + 0.1 * i) * p[0] - 0.3 * i * p[1]; };
  std::vector<int> fields;
  for (int i = 0; i < kFields; ++i) fields.push_back(mesh.add_field(FieldInfo{"f" + std::to_string(i), 1, TransferRule::Interpolate}));
  for (VertexHandle v : mesh.vertices())
    for (int i = 0; i < kFields; ++i) mesh.field(v, fields[static_cast<std::size_t>(i)])[0] = value(i, mesh.point(v));
  const std::int64_t first_new = mesh.next_id();
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 0.05);
  const auto [insertions, splits] = enrich(mesh);
  CHECK(insertions > 100);
  CHECK(splits > 0);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  std::size_t checked = 0;
  for (VertexHandle v : mesh.vertices()) {
    if (mesh.id(v) < first_new) continue;
    ++checked;
    // A linear field is reproduced exactly by linear interpolation (on the straight walls too).
    for (int i = 0; i < kFields; ++i) CHECK(mesh.field(v, fields[static_cast<std::size_t>(i)])[0] == Approx(value(i, mesh.point(v))).margin(1e-12));
  }
  CHECK(checked == insertions + splits);
}

TEST_CASE("transfer between two meshes reproduces a linear field", "[fields]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh coarse = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.3, 0, true, {}});
  const int f = coarse.add_field(FieldInfo{"u", 3, TransferRule::Interpolate});
  for (VertexHandle v : coarse.vertices()) coarse.field(v, f) = Vec3(linear(coarse.point(v)), -linear(coarse.point(v)), 0);
  TriMesh fine = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.1, 0, true, {}});
  const TransferReport r = transfer_fields(coarse, fine);
  CHECK(r.located + r.outside == fine.n_live_vertices());
  const int g = fine.find_field("u");
  REQUIRE(g >= 0);
  CHECK(fine.field_info(g).components == 3);
  for (VertexHandle v : fine.vertices()) {
    // Points on the circle lie outside the coarse polygon (the chords cut the disk less than the
    // circle): those take the nearest boundary point's values, off by O(h^2) there.
    const double expected = linear(fine.point(v));
    const double tolerance = fine.is_boundary(v) ? 0.05 : 1e-9;
    CHECK(std::fabs(fine.field(v, g)[0] - expected) <= tolerance);
  }
}
