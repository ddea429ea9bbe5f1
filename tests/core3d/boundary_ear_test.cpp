// The removal of a boundary ear (core3d/boundary_ear.h): a flat tetrahedron sitting on two others,
// two of its faces on the surface; removed, the surface takes the faces behind it, the mesh stays
// valid (the full checker), the volume drops by the ear's; what is not an ear is refused.
#include "common/element_quality.h"
#include "common/predicates.h"
#include "core3d/boundary_ear.h"
#include "core3d/check.h"
#include "core3d/tet_mesh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto p = mesh.tet_points(t);
    v += tetrahedron_quality(p[0], p[1], p[2], p[3]).signed_volume;
  }
  return v;
}

}  // namespace

TEST_CASE("a boundary ear is removed: the surface takes the faces behind it, the mesh stays valid", "[core3d][ear]") {
  evomesh_test::FloatingPointTrap trap;
  // p, q the ear's surface edge on z = 0; x, y its other corners, a little above it, so that the
  // ear (p q x y) is flat (its corners almost coplanar) and its faces (p q x), (q p y) face down, on
  // the surface; A = (p x y z) and B = (q y x z) lie above its faces (p x y) and (q y x).
  MeshData d;
  d.dim = 3;
  d.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.5, 0.02}, {0.5, -0.5, 0.02}, {0.5, 0, 1}};
  enum { p, q, x, y, z };
  const auto positive = [&](std::array<int, 4> v) {
    const auto at = [&](int i) { return d.points[static_cast<std::size_t>(v[static_cast<std::size_t>(i)])]; };
    if (orient3d(at(0), at(1), at(2), at(3)) != Orientation::Positive) std::swap(v[2], v[3]);
    return v;
  };
  const std::array<int, 4> ear = positive({p, q, x, y}), a = positive({p, x, y, z}), b = positive({q, y, x, z});
  for (const auto& t : {ear, a, b}) d.elements.insert(d.elements.end(), t.begin(), t.end());
  d.element_tags = {1, 1, 1};
  d.facets = {p, q, x, q, p, y, p, x, z, p, y, z, q, x, z, q, y, z};  // (orientation: from_data takes the tets')
  d.facet_tags = {7, 7, 7, 7, 7, 7};
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(d, warnings);
  REQUIRE(check_mesh(mesh).ok());
  REQUIRE(mesh.n_tets() == 3);
  int ear_t = -1, a_t = -1;
  for (int t = 0; t < 3; ++t) {
    const auto v = mesh.tet(t);
    if (std::count(v.begin(), v.end(), q) && std::count(v.begin(), v.end(), p)) ear_t = t;
    if (std::count(v.begin(), v.end(), z) && std::count(v.begin(), v.end(), p)) a_t = t;
  }
  REQUIRE(ear_t >= 0);
  REQUIRE(a_t >= 0);
  const double before = total_volume(mesh);
  const auto ep = mesh.tet_points(ear_t);
  const double ear_volume = tetrahedron_quality(ep[0], ep[1], ep[2], ep[3]).signed_volume;
  INFO("ear volume " << ear_volume << ", min dihedral " << tetrahedron_quality(ep[0], ep[1], ep[2], ep[3]).min_dihedral_deg);
  CHECK(can_remove_ear(mesh, a_t) == Refusal::None);  // A is an ear too: its faces (p x z), (p y z) on the surface
  REQUIRE(can_remove_ear(mesh, ear_t) == Refusal::None);
  remove_ear(mesh, ear_t);
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  CHECK(r.ok());
  CHECK(mesh.n_tets() == 2);
  CHECK(mesh.n_boundary_faces() == 6);
  CHECK(std::fabs(total_volume(mesh) - (before - ear_volume)) < 1e-15);
  // The surface: x-y is now a surface edge, p-q no longer.
  int xy = 0, pq = 0;
  for (const BoundaryFace& f : mesh.boundary_faces()) {
    CHECK(f.tag == 7);
    const auto has = [&](int w) { return f.v[0] == w || f.v[1] == w || f.v[2] == w; };
    xy += has(x) && has(y);
    pq += has(p) && has(q);
  }
  CHECK(xy == 2);
  CHECK(pq == 0);
  // What is left is no ear: each tetrahedron has three boundary faces now.
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) CHECK(can_remove_ear(mesh, t) == Refusal::Boundary);
}
