// The validity checker's global items (core3d/check.h, items 4 and 6-9): tetrahedral meshes whose
// every tetrahedron is fine but which overlap themselves, touch themselves at a vertex, nest one
// part in another, meet themselves along a slit, or hold a tetrahedron too flat for double
// precision; and the valid meshes (built-in domains, the test data with cavities, several regions
// and interfaces) that must pass.
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/solid_domain.h"
#include "core3d/tet_mesh.h"
#include "core3d/tet_mesher.h"
#include "io/mesh_io.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

// Appends mesh data b to a (points, tetrahedra, boundary triangles, tags).
void append(MeshData& a, const MeshData& b) {
  const int base = static_cast<int>(a.points.size());
  a.dim = 3;
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (int v : b.elements) a.elements.push_back(base + v);
  a.element_tags.insert(a.element_tags.end(), b.element_tags.begin(), b.element_tags.end());
  for (int v : b.facets) a.facets.push_back(base + v);
  a.facet_tags.insert(a.facet_tags.end(), b.facet_tags.begin(), b.facet_tags.end());
}

MeshData box(double x0, double y0, double z0, double side, int n) {
  BoxOptions o;
  o.x0 = x0;
  o.y0 = y0;
  o.z0 = z0;
  o.x1 = x0 + side;
  o.y1 = y0 + side;
  o.z1 = z0 + side;
  o.nx = o.ny = o.nz = n;
  return make_box_data(o);
}

// A mesh data of single tetrahedra given by their corners (each made positive).
MeshData tets(const std::vector<std::array<Point3, 4>>& corners) {
  MeshData d;
  d.dim = 3;
  for (const auto& c : corners) {
    const int base = static_cast<int>(d.points.size());
    for (const Point3& p : c) d.points.push_back(p);
    const bool positive = orient3d(c[0], c[1], c[2], c[3]) == Orientation::Positive;
    for (int k : {0, 1, positive ? 2 : 3, positive ? 3 : 2}) d.elements.push_back(base + k);
    d.element_tags.push_back(0);
  }
  return d;
}

TetMesh build(const MeshData& d) {
  std::vector<std::string> warnings;
  return TetMesh::from_data(d, warnings);
}

bool reports(const CheckReport& report, const std::string& text) {
  for (const std::string& p : report.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("3D: two overlapping tetrahedra, two overlapping boxes are refused", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("tetrahedra") {
    const CheckReport report = check_mesh(build(tets({{Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}},
                                                      {Point3{0.2, 0.2, 0.2}, Point3{1.2, 0.2, 0.2}, Point3{0.2, 1.2, 0.2}, Point3{0.2, 0.2, 1.2}}})));
    INFO(report.to_string());
    CHECK(reports(report, "boundary face"));
    CHECK(reports(report, " cross: the mesh overlaps itself"));
  }
  SECTION("boxes") {
    MeshData d = box(0.0, 0.0, 0.0, 1.0, 2);
    append(d, box(0.3, 0.3, 0.3, 1.0, 2));
    const CheckReport report = check_mesh(build(d));
    INFO(report.to_string());
    CHECK(reports(report, " cross: the mesh overlaps itself"));
  }
  SECTION("a box whose corner touches a face of another") {
    MeshData d = box(0.0, 0.0, 0.0, 1.0, 2);
    append(d, tets({{Point3{0.3, 0.4, 1.0}, Point3{1, 0.5, 2}, Point3{0.5, 1, 2}, Point3{0.2, 0.2, 2}}}));
    const CheckReport report = check_mesh(build(d));
    INFO(report.to_string());
    CHECK(reports(report, " touch (a vertex or an edge of one lies on the other)"));
  }
}

TEST_CASE("3D: two tetrahedra sharing one vertex only are refused (non-manifold vertex)", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = tets({{Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}}});
  d.points.push_back({-1, 0, 0});
  d.points.push_back({0, -1, 0});
  d.points.push_back({0, 0, -1});
  // (0, -x, -z, -y): positive
  for (int v : {0, 4, 6, 5}) d.elements.push_back(v);
  d.element_tags.push_back(0);
  // The builder refuses it (as 2D refuses the bow-tie: found by fuzz_medit, which had the checker
  // refuse what from_data had built), with the checker's item 7a.
  std::vector<std::string> warnings;
  try {
    TetMesh::from_data(d, warnings);
    FAIL("from_data accepted two tetrahedra touching at one vertex");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("vertex #0 is not manifold: tetrahedra 0 and 1 hold it but are not connected through the faces around it") !=
          std::string::npos);
  }
}

TEST_CASE("3D: a box inside another box is refused, a box in a cavity is valid", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = box(0.0, 0.0, 0.0, 3.0, 3);
  append(d, box(1.2, 1.2, 1.2, 0.6, 1));
  const CheckReport report = check_mesh(build(d));
  INFO(report.to_string());
  REQUIRE(report.problems.size() == 1);
  CHECK(reports(report, "(12 faces) lies inside the boundary surface through"));
  CHECK(reports(report, "covered 2 times, not once"));

  std::vector<std::string> warnings;
  MeshData hole = read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/sphere_hole.msh", warnings);
  REQUIRE(check_mesh(build(hole)).ok());  // a box with a spherical cavity: the cavity's shell counts 0
  append(hole, box(0.7, 0.45, 0.45, 0.1, 1));  // inside the cavity of radius 0.25 at (0.75, 0.5, 0.5)
  const CheckReport in_cavity = check_mesh(build(hole));
  INFO(in_cavity.to_string());
  CHECK(in_cavity.ok());
}

TEST_CASE("3D: a slit (duplicated nodes on the boundary) is refused as such", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = box(0.0, 0.0, 0.0, 1.0, 2);
  const int base = static_cast<int>(d.points.size());
  append(d, box(0.0, 0.0, 1.5, 1.0, 2));
  TetMesh mesh = build(d);
  REQUIRE(check_mesh(mesh).ok());
  for (int v = base; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (mesh.point(v)[2] == 1.5) mesh.set_point(v, {mesh.point(v)[0], mesh.point(v)[1], 1.0});
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  CHECK(report.problems.size() == 9);
  CHECK(reports(report, "and both lie on the boundary: a slit (a zero-width crack"));
}

TEST_CASE("3D: a tetrahedron below the floor of 6V / l^3 is refused, on input and by default", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh flat = build(tets({{Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0.3, 0.3, 1e-12}}}));
  CHECK(check_mesh(flat, CheckOptions{0.0}).ok());  // without the floor: positive in double precision
  CHECK_FALSE(check_mesh(flat).ok());  // the default holds the floor: every operator keeps it
  CHECK_FALSE(usable_tetrahedron(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0.3, 0.3, 1e-12}));
  CHECK(usable_tetrahedron(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0.3, 0.3, 1e-9}));
  const CheckReport report = check_mesh(flat, CheckOptions::input());
  INFO(report.to_string());
  REQUIRE(report.problems.size() == 1);
  CHECK(reports(report, "is degenerate: 6V / l_max^3 = 3.54e-13, below the floor 1e-10"));
  CHECK(check_local(flat, {0}).ok());
  // A boundary layer of aspect ratio 1e6 passes.
  BoxOptions layer;
  layer.z1 = 1e-6;
  layer.nx = layer.ny = 2;
  layer.nz = 1;
  CHECK(check_mesh(make_box_mesh(layer), CheckOptions::input()).ok());
}

TEST_CASE("3D: valid meshes pass the global items: built-in domains and the test data", "[check][global]") {
  evomesh_test::FloatingPointTrap trap;
  for (const std::string& name : builtin_domain_names()) {
    INFO(name);
    const TetMesh mesh = mesh_domain(builtin_domain(name));
    const CheckReport report = check_mesh(mesh, CheckOptions::input());
    INFO(report.to_string());
    CHECK(report.ok());
  }
  for (const char* file : {"box_slivers.msh", "cylinder_slivers.msh", "sphere_hole.msh", "two_halves.msh", "two_volumes.msh"}) {
    INFO(file);
    std::vector<std::string> warnings;
    const TetMesh mesh = build(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/" + file, warnings));
    const CheckReport report = check_mesh(mesh, CheckOptions::input());
    INFO(report.to_string());
    CHECK(report.ok());
  }
  CHECK(check_mesh(make_box_mesh(BoxOptions{0, 0, 0, 1, 1, 1, 6, 6, 6})).ok());
}
