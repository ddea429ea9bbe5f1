// The tetrahedral container and its validity checker.
#include "common/error.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/mesh_info.h"
#include "core3d/tet_mesh.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

MeshData one_tet() {
  MeshData d;
  d.dim = 3;
  d.source = "tet.msh";
  d.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  d.elements = {0, 1, 2, 3};
  d.element_lines = {7};
  return d;
}

// The message of the InputError that building `d` throws ("" when it builds); its reason in `reason`.
std::string build_error(const MeshData& d, bool reorient = false, InputError::Reason* reason = nullptr) {
  std::vector<std::string> warnings;
  BuildOptions o;
  o.reorient = reorient;
  try {
    TetMesh::from_data(d, warnings, o);
  } catch (const InputError& e) {
    if (reason) *reason = e.reason();
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the structured box is a valid tetrahedral mesh with tagged sides", "[tet_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  BoxOptions o;
  o.nx = 3;
  o.ny = 2;
  o.nz = 2;
  const TetMesh mesh = make_box_mesh(o);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(mesh.n_tets() == 6 * 12);
  CHECK(mesh.n_vertices() == 4 * 3 * 3);
  CHECK(mesh.n_boundary_faces() == 2 * 2 * (3 * 2 + 3 * 2 + 2 * 2));
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.tags.at(1) == 8);
  CHECK(info.tags.at(2) == 8);
  CHECK(info.tags.at(3) == 2 * 2 * (6 + 6));
  CHECK(info.valid);
  // Kuhn tetrahedra of a cube: dihedral angles of 45, 60 and 90 degrees (cells here are not cubes,
  // so just the range).
  CHECK(info.min_dihedral_deg > 30);
  CHECK(info.max_dihedral_deg < 130);
}

TEST_CASE("neighbours are symmetric and boundary faces point out", "[tet_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh mesh = make_box_mesh();
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    for (int i = 0; i < 4; ++i) {
      const int n = mesh.neighbours(t)[static_cast<std::size_t>(i)];
      if (is_tet(n)) continue;
      const BoundaryFace& b = mesh.boundary_face(boundary_face_of(n));
      // The outward normal points away from the tetrahedron's fourth vertex.
      const auto& p0 = mesh.point(b.v[0]);
      const auto& p1 = mesh.point(b.v[1]);
      const auto& p2 = mesh.point(b.v[2]);
      const auto& q = mesh.point(mesh.tet(t)[static_cast<std::size_t>(i)]);
      const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      CHECK(nrm[0] * (q[0] - p0[0]) + nrm[1] * (q[1] - p0[1]) + nrm[2] * (q[2] - p0[2]) < 0);
    }
}

TEST_CASE("a single tetrahedron: untagged faces warn, to_data round-trips", "[tet_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  MeshData d = one_tet();
  d.point_fields.push_back({"u", 3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}});
  const TetMesh mesh = TetMesh::from_data(d, warnings);
  REQUIRE(check_mesh(mesh).ok());
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("4 boundary faces have no boundary element") != std::string::npos);
  CHECK(mesh.field(2, 0, 1) == 1.0);
  const MeshData back = mesh.to_data();
  CHECK(back.n_facets() == 4);
  CHECK(back.point_fields.at(0).values == d.point_fields[0].values);
  CHECK(back.point_fields.at(0).rule == static_cast<int>(TransferRule::Interpolate));
  // A field's rule survives the round trip (distributed parts are built this way).
  MeshData ruled = back;
  ruled.point_fields.at(0).rule = static_cast<int>(TransferRule::MoveWithVertex);
  ruled.cell_fields.push_back({"q", 1, {2.0}, static_cast<int>(ElementRule::ConserveLinear)});
  const TetMesh rebuilt = TetMesh::from_data(ruled, warnings);
  CHECK(rebuilt.field_info(0).rule == TransferRule::MoveWithVertex);
  CHECK(rebuilt.element_field_info(0).rule == ElementRule::ConserveLinear);
  CHECK(rebuilt.to_data().cell_fields.at(0).rule == static_cast<int>(ElementRule::ConserveLinear));
}

TEST_CASE("bad tetrahedral meshes are refused with file, line and element", "[tet_mesh][bad-input]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("inverted") {
    MeshData d = one_tet();
    std::swap(d.elements[2], d.elements[3]);
    InputError::Reason reason = InputError::Reason::Other;
    const std::string e = build_error(d, false, &reason);
    CHECK(e.find("tet.msh:7: tetrahedron 1 is inverted") != std::string::npos);
    CHECK(reason == InputError::Reason::ConsistentlyReversed);
    CHECK(e.find("consistently reversed") != std::string::npos);
    CHECK(e.find("--") == std::string::npos);  // the library names no command-line flag
    CHECK(build_error(d, true).empty());
  }
  SECTION("zero volume") {
    MeshData d = one_tet();
    d.points[3] = {1, 1, 0};
    CHECK(build_error(d).find("zero volume") != std::string::npos);
  }
  SECTION("a face in three tetrahedra") {
    MeshData d = one_tet();
    d.points.push_back({0.3, 0.3, -1});
    d.points.push_back({0.2, 0.2, -2});
    d.elements.insert(d.elements.end(), {0, 2, 1, 4, 0, 2, 1, 5});
    CHECK(build_error(d).find("face") != std::string::npos);
  }
  SECTION("overlapping tetrahedra") {
    MeshData d = one_tet();
    d.points.push_back({0.2, 0.2, 0.5});
    d.elements.insert(d.elements.end(), {0, 1, 2, 4});
    CHECK(build_error(d).find("overlap") != std::string::npos);
  }
  SECTION("a boundary triangle that is no face") {
    MeshData d = one_tet();
    d.points.push_back({1, 1, 1});
    d.elements.insert(d.elements.end(), {1, 2, 3, 4});
    d.facets = {0, 1, 4};
    d.facet_tags = {1};
    CHECK(build_error(d).find("boundary triangle 1") != std::string::npos);
  }
  SECTION("two tetrahedra sharing only an edge") {
    MeshData d = one_tet();
    d.points.push_back({1, 1, 1});
    d.points.push_back({2, 0, 1});
    d.elements.insert(d.elements.end(), {1, 3, 5, 4});
    const std::string e = build_error(d, false);
    CHECK(e.find("non-manifold") != std::string::npos);
  }
}

TEST_CASE("the 3D checker finds an inverted tetrahedron", "[check]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = make_box_data();
  // Move an interior vertex far away: some tetrahedra around it invert. The data builder refuses such
  // a mesh, so the vertex is moved after building.
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(d, warnings);
  int interior = -1;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const auto& p = mesh.point(v);
    if (p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1 && p[2] > 0 && p[2] < 1) { interior = v; break; }
  }
  REQUIRE(interior >= 0);
  auto p = mesh.point(interior);
  p[0] += 0.6;
  mesh.set_point(interior, p);
  CHECK(check_mesh(mesh).to_string().find("inverted") != std::string::npos);
}

// The helper of the "same mesh" tests (tests/support/same_mesh.h) must see what it claims to.
TEST_CASE("mesh_difference names the first difference of two tetrahedral meshes", "[tet_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  using evomesh_test::mesh_difference;
  TetMesh a = make_box_mesh();
  for (int v = 0; v < static_cast<int>(a.n_vertices()); ++v) a.set_rho(v, 0.5);
  a.set_has_rho(true);
  CHECK(mesh_difference(a, TetMesh(a)) == "");
  TetMesh b = a;
  Point3 p = b.point(5);
  p[2] += 1e-16;
  b.set_point(5, p);
  CHECK(mesh_difference(a, b).find("vertex 5 (id 5): position") == 0);
  b = a;
  b.set_rho(6, 0.25);
  CHECK(mesh_difference(a, b).find("vertex 6 (id 6): rho 0.5 against 0.25") == 0);
  b = a;
  b.add_vertex({2, 2, 2});
  CHECK(mesh_difference(a, b).find("vertex slots") == 0);
  // A tetrahedron is the same under an even permutation of its vertices (its orientation kept), not
  // under an odd one.
  using evomesh_test::detail::same_up_to_even_permutation;
  CHECK(same_up_to_even_permutation<4>({1, 2, 3, 4}, {2, 3, 1, 4}));
  CHECK(same_up_to_even_permutation<4>({1, 2, 3, 4}, {2, 1, 4, 3}));
  CHECK_FALSE(same_up_to_even_permutation<4>({1, 2, 3, 4}, {2, 1, 3, 4}));
  CHECK_FALSE(same_up_to_even_permutation<4>({1, 2, 3, 4}, {1, 2, 3, 5}));
  CHECK(same_up_to_even_permutation<2>({1, 2}, {1, 2}));
  CHECK_FALSE(same_up_to_even_permutation<2>({1, 2}, {2, 1}));
}
