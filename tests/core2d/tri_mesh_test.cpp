// The 2D mesh, its attributes, the validity checker and the boundary geometry.
#include "core2d/boundary_curve.h"
#include "core2d/check.h"
#include "core2d/edge_collapse.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/planar_domain.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>
#include <utility>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// TriMesh hides OpenMesh's mutators, which bypass ids, tags, curves, rho and fields (the operators of
// core2d reach them through core2d/tri_mesh_editor.h), and keeps OpenMesh's read API and set_point.
// Each probe is true when its call compiles on a mesh of type M; a hidden call is also probed on
// OpenMesh's own mesh, so that a misspelt probe cannot pass by never compiling.
#define EVOMESH_PROBE(name, call)                                                                    \
  template <class M, class = void>                                                                   \
  struct name : std::false_type {};                                                                  \
  template <class M>                                                                                 \
  struct name<M, std::void_t<decltype(std::declval<M&>().call)>> : std::true_type {};
#define EVOMESH_HIDDEN(name, call)                                                                   \
  EVOMESH_PROBE(name, call)                                                                          \
  static_assert(name<OpenMeshTriMesh>::value, "OpenMesh has " #call);                                \
  static_assert(!name<TriMesh>::value, "TriMesh hides " #call);
#define EVOMESH_PUBLIC(name, call) \
  EVOMESH_PROBE(name, call)        \
  static_assert(name<TriMesh>::value, "TriMesh offers " #call);

EVOMESH_HIDDEN(has_add_vertex, add_vertex(Vec3()))
EVOMESH_HIDDEN(has_add_face, add_face(VertexHandle(), VertexHandle(), VertexHandle()))
EVOMESH_HIDDEN(has_split_edge_at, split(EdgeHandle(), Vec3()))
EVOMESH_HIDDEN(has_split_face_at, split(FaceHandle(), Vec3()))
EVOMESH_HIDDEN(has_split_copy, split_copy(FaceHandle(), Vec3()))
EVOMESH_HIDDEN(has_split_edge, split_edge(EdgeHandle(), VertexHandle()))
EVOMESH_HIDDEN(has_collapse, collapse(HalfedgeHandle()))
EVOMESH_HIDDEN(has_flip, flip(EdgeHandle()))
EVOMESH_HIDDEN(has_delete_face, delete_face(FaceHandle(), false))
EVOMESH_HIDDEN(has_delete_vertex, delete_vertex(VertexHandle(), false))
EVOMESH_HIDDEN(has_delete_edge, delete_edge(EdgeHandle(), false))
EVOMESH_HIDDEN(has_garbage_collection, garbage_collection())
EVOMESH_HIDDEN(has_set_next_halfedge_handle, set_next_halfedge_handle(HalfedgeHandle(), HalfedgeHandle()))
EVOMESH_HIDDEN(has_set_vertex_handle, set_vertex_handle(HalfedgeHandle(), VertexHandle()))
EVOMESH_HIDDEN(has_set_face_handle, set_face_handle(HalfedgeHandle(), FaceHandle()))
EVOMESH_HIDDEN(has_set_halfedge_handle, set_halfedge_handle(VertexHandle(), HalfedgeHandle()))
EVOMESH_HIDDEN(has_new_edge, new_edge(VertexHandle(), VertexHandle()))
EVOMESH_HIDDEN(has_new_face, new_face())
EVOMESH_HIDDEN(has_add_property, add_property(std::declval<OpenMesh::VPropHandleT<int>&>()))
EVOMESH_HIDDEN(has_remove_property, remove_property(std::declval<OpenMesh::VPropHandleT<int>&>()))
EVOMESH_HIDDEN(has_property, property(OpenMesh::VPropHandleT<int>(), VertexHandle()))
EVOMESH_HIDDEN(has_request_vertex_normals, request_vertex_normals())
EVOMESH_HIDDEN(has_release_face_status, release_face_status())
EVOMESH_HIDDEN(has_assign_connectivity, assign_connectivity(std::declval<const OpenMeshTriMesh&>()))
EVOMESH_HIDDEN(has_clear, clear())
EVOMESH_HIDDEN(has_writable_status, status(FaceHandle()).set_deleted(true))

EVOMESH_PUBLIC(has_halfedge_handle, halfedge_handle(FaceHandle()))
EVOMESH_PUBLIC(has_next_halfedge_handle, next_halfedge_handle(HalfedgeHandle()))
EVOMESH_PUBLIC(has_is_boundary, is_boundary(EdgeHandle()))
EVOMESH_PUBLIC(has_vertices, vertices())
EVOMESH_PUBLIC(has_fv_range, fv_range(FaceHandle()))
EVOMESH_PUBLIC(has_voh_range, voh_range(VertexHandle()))
EVOMESH_PUBLIC(has_point, point(VertexHandle()))
EVOMESH_PUBLIC(has_set_point, set_point(VertexHandle(), Vec3()))
EVOMESH_PUBLIC(has_calc_edge_length, calc_edge_length(HalfedgeHandle()))
EVOMESH_PUBLIC(has_status, status(FaceHandle()).deleted())
EVOMESH_PUBLIC(has_new_vertex, new_vertex(Vec3()))
EVOMESH_PUBLIC(has_compact, compact())

#undef EVOMESH_PUBLIC
#undef EVOMESH_HIDDEN
#undef EVOMESH_PROBE

MeshData two_triangles() {
  MeshData d;
  d.dim = 2;
  d.source = "two.msh";
  d.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  d.elements = {0, 1, 2, 0, 2, 3};
  d.element_lines = {10, 11};
  d.facets = {0, 1, 1, 2, 2, 3, 3, 0};
  d.facet_tags = {3, 2, 3, 1};
  return d;
}

// The message of the InputError that building `d` throws ("" when it builds); its reason in `reason`.
std::string build_error(const MeshData& d, bool reorient = false, InputError::Reason* reason = nullptr) {
  std::vector<std::string> warnings;
  BuildOptions options;
  options.reorient = reorient;
  try {
    TriMesh::from_data(d, warnings, options);
  } catch (const InputError& e) {
    if (reason) *reason = e.reason();
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the rectangle sample mesh is valid and tagged", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 6;
  o.ny = 4;
  const TriMesh mesh = make_rectangle_mesh(o);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(mesh.n_live_vertices() == 7 * 5);
  CHECK(mesh.n_live_faces() == 2 * 6 * 4);
  CHECK(mesh.n_boundary_edges() == 2 * (6 + 4));
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.tags.at(1) == 4);
  CHECK(info.tags.at(2) == 4);
  CHECK(info.tags.at(3) == 12);
  CHECK(info.min_angle_deg == Approx(std::atan2(1.0 / 6, 1.0 / 4) * 180 / M_PI).epsilon(1e-12));
  int corners = 0;
  for (VertexHandle v : mesh.vertices()) corners += mesh.is_corner(v);
  CHECK(corners == 4);
  REQUIRE(mesh.curves().size() == 4);
  for (const BoundaryCurve& c : mesh.curves()) CHECK(c.kind == CurveKind::Segment);
}

TEST_CASE("curve normals point to the side asked for, out of the domain on the boundary", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh mesh = make_rectangle_mesh();
  for (VertexHandle v : mesh.vertices()) {
    if (!mesh.is_boundary(v) || mesh.is_corner(v)) continue;
    const Vec3& p = mesh.point(v);
    const Vec3 expected = p[0] == 0 ? Vec3(-1, 0, 0) : p[0] == 1 ? Vec3(1, 0, 0) : p[1] == 0 ? Vec3(0, -1, 0) : Vec3(0, 1, 0);
    CHECK((mesh.curve_normal(v, expected) - expected).norm() < 1e-14);
    CHECK((mesh.curve_normal(v, -expected) + expected).norm() < 1e-14);
  }
}

TEST_CASE("the curve normal is exact on a circle however unevenly its vertices are spaced", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  // A fan of triangles from the centre of the unit circle to 12 boundary points at uneven angles:
  // the normal at each boundary vertex is the radial direction (the mean of the two edge normals
  // would be off by a quarter of the difference of the two edges' angles).
  MeshData d;
  d.dim = 2;
  d.points.push_back({0, 0, 0});
  const double angles[12] = {0.0, 0.3, 0.45, 1.1, 1.5, 2.4, 2.6, 3.5, 4.1, 4.4, 5.3, 5.9};
  for (double a : angles) d.points.push_back({std::cos(a), std::sin(a), 0});
  for (int k = 0; k < 12; ++k) d.elements.insert(d.elements.end(), {0, 1 + k, 1 + (k + 1) % 12});
  std::vector<std::string> warnings;
  TriMesh mesh = TriMesh::from_data(d, warnings, BuildOptions{false, 60.0});
  REQUIRE(check_mesh(mesh).ok());
  int n = 0;
  for (VertexHandle v : mesh.vertices()) {
    if (!mesh.is_boundary(v)) continue;
    REQUIRE_FALSE(mesh.is_corner(v));
    const Vec3& p = mesh.point(v);
    CHECK((mesh.curve_normal(v, p) - p).norm() < 1e-14);
    ++n;
  }
  CHECK(n == 12);
}

TEST_CASE("from_data builds tags, names and fields, and to_data gives them back", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = two_triangles();
  d.tag_names = {{1, "left"}};
  d.point_fields.push_back({"pressure", 1, {1, 2, 3, 4}});
  d.point_fields.push_back({"rho", 1, {0.5, 0.5, 0.25, 0.25}});
  std::vector<std::string> warnings;
  const TriMesh mesh = TriMesh::from_data(d, warnings);
  REQUIRE(check_mesh(mesh).ok());
  CHECK(warnings.empty());
  CHECK(mesh.has_rho());
  REQUIRE(mesh.find_field("pressure") == 0);
  CHECK(mesh.field(VertexHandle(2), 0)[0] == 3.0);
  CHECK(mesh.rho(VertexHandle(3)) == 0.25);
  const MeshData back = mesh.to_data();
  CHECK(back.points == d.points);
  CHECK(back.elements == d.elements);
  CHECK(back.n_facets() == 4);
  CHECK(back.tag_names == d.tag_names);
  REQUIRE(back.point_fields.size() == 2);
  std::vector<std::string> w2;
  const TriMesh again = TriMesh::from_data(back, w2);
  CHECK(mesh_info(again).tags == mesh_info(mesh).tags);
  // A field's rule survives the round trip (distributed parts are built this way); a reader's -1 is
  // the default.
  CHECK(again.field_info(0).rule == TransferRule::Interpolate);
  TriMesh ruled = again;
  ruled.set_field_rule(0, TransferRule::MoveWithVertex);
  const int q = ruled.add_element_field(ElementFieldInfo{"q", 1, ElementRule::Inject});
  const MeshData ruled_data = ruled.to_data();
  const TriMesh rebuilt = TriMesh::from_data(ruled_data, w2);
  CHECK(rebuilt.field_info(0).rule == TransferRule::MoveWithVertex);
  CHECK(rebuilt.element_field_info(q).rule == ElementRule::Inject);
}

TEST_CASE("untagged boundary edges get tag 0 with a warning", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  MeshData d = two_triangles();
  d.facets = {0, 1};
  d.facet_tags = {3};
  std::vector<std::string> warnings;
  const TriMesh mesh = TriMesh::from_data(d, warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("3 boundary edges have no boundary element") != std::string::npos);
  CHECK(mesh_info(mesh).tags.at(0) == 3);
  CHECK(check_mesh(mesh).ok());
}

TEST_CASE("bad triangulations are refused with file, line and element", "[tri_mesh][bad-input]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("clockwise triangle") {
    MeshData d = two_triangles();
    std::swap(d.elements[4], d.elements[5]);
    const std::string e = build_error(d);
    CHECK(e.find("two.msh:11: triangle 2") != std::string::npos);
    CHECK(e.find("clockwise") != std::string::npos);
  }
  SECTION("a consistently reversed mesh is reversed only on request") {
    MeshData d = two_triangles();
    std::swap(d.elements[1], d.elements[2]);
    std::swap(d.elements[4], d.elements[5]);
    InputError::Reason reason = InputError::Reason::Other;
    const std::string e = build_error(d, false, &reason);
    CHECK(reason == InputError::Reason::ConsistentlyReversed);
    CHECK(e.find("consistently reversed") != std::string::npos);
    CHECK(e.find("--") == std::string::npos);  // the library names no command-line flag
    CHECK(build_error(d, true).empty());
    std::vector<std::string> warnings;
    BuildOptions o;
    o.reorient = true;
    CHECK(check_mesh(TriMesh::from_data(d, warnings, o)).ok());
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0] == "two.msh: every triangle was clockwise; reversed as requested");
  }
  SECTION("a partly reversed mesh cannot be reoriented, and says so") {
    MeshData d = two_triangles();
    std::swap(d.elements[4], d.elements[5]);
    const std::string e = build_error(d, true);
    CHECK(e.find("1 of 2 triangles are clockwise: the mesh is not consistently reversed") != std::string::npos);
    CHECK(e.find("--") == std::string::npos);
  }
  SECTION("zero area") {
    MeshData d = two_triangles();
    d.points[2] = {0.5, 0.5, 0};  // on the diagonal 0-2? no: make 0,1,2 collinear
    d.points[2] = {2, 0, 0};
    CHECK(build_error(d).find("zero area") != std::string::npos);
  }
  SECTION("node off the plane") {
    MeshData d = two_triangles();
    d.points[3][2] = 1e-3;
    CHECK(build_error(d).find("z = 0") != std::string::npos);
  }
  SECTION("NaN and out-of-range coordinates") {
    MeshData d = two_triangles();
    d.points[1][0] = std::nan("");
    {
      const evomesh_test::NonFiniteInput nan_coordinate;
      CHECK(build_error(d).find("supported range") != std::string::npos);
    }
    d.points[1][0] = 1e41;
    CHECK(build_error(d).find("supported range") != std::string::npos);
  }
  SECTION("duplicate nodes") {
    MeshData d = two_triangles();
    d.points.push_back({1, 1, 0});
    d.elements.insert(d.elements.end(), {1, 4, 3});
    CHECK(build_error(d).find("duplicates") != std::string::npos);
  }
  SECTION("an edge in three triangles") {
    MeshData d = two_triangles();
    d.points.push_back({2, 0.5, 0});
    d.points.push_back({-1, 0.5, 0});
    d.elements.insert(d.elements.end(), {0, 4, 2});  // a third triangle on edge 0-2
    CHECK(build_error(d).find("more than two triangles") != std::string::npos);
  }
  SECTION("overlapping triangles") {
    MeshData d = two_triangles();
    d.points.push_back({1, 0.5, 0});
    d.elements.insert(d.elements.end(), {0, 1, 4});  // same side of edge 0-1 as triangle 1
    CHECK(build_error(d).find("overlap") != std::string::npos);
  }
  SECTION("two fans touching at a vertex") {
    MeshData d;
    d.dim = 2;
    d.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    d.elements = {0, 1, 2, 0, 3, 4};
    CHECK(build_error(d).find("non-manifold") != std::string::npos);
  }
  SECTION("a boundary element that is no edge") {
    MeshData d = two_triangles();
    d.facets = {1, 3};
    d.facet_tags = {1};
    d.facet_lines = {42};
    const std::string e = build_error(d);
    CHECK(e.find(":42: boundary edge 1") != std::string::npos);
  }
  SECTION("a repeated node") {
    MeshData d = two_triangles();
    d.elements[5] = 0;
    CHECK(build_error(d).find("repeats a node") != std::string::npos);
  }
  SECTION("a node of no triangle") {
    MeshData d = two_triangles();
    d.points.push_back({5, 5, 0});
    CHECK(build_error(d).find("belongs to no triangle") != std::string::npos);
  }
  SECTION("no triangles") {
    MeshData d = two_triangles();
    d.elements.clear();
    CHECK(build_error(d).find("no triangles") != std::string::npos);
  }
}

TEST_CASE("the checker finds an inverted triangle, locally and fully", "[check]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh();
  REQUIRE(check_mesh(mesh).ok());
  // Push an interior vertex across its neighbours.
  VertexHandle v;
  for (VertexHandle w : mesh.vertices())
    if (!mesh.is_boundary(w)) { v = w; break; }
  mesh.set_point(v, mesh.point(v) + Vec3(0.3, 0.0, 0.0));
  std::vector<FaceHandle> touched;
  for (FaceHandle f : mesh.vf_range(v)) touched.push_back(f);
  const CheckReport local = check_local(mesh, touched);
  CHECK_FALSE(local.ok());
  CHECK(local.to_string().find("inverted") != std::string::npos);
  CHECK_FALSE(check_mesh(mesh).ok());
}

TEST_CASE("the checker finds duplicate vertices and wrong tags", "[check]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh();
  for (EdgeHandle e : mesh.edges())
    if (!mesh.is_boundary(e)) { mesh.set_tag(e, 7); break; }
  // A tag inside makes the edge an internal curve: a constraint, which must lie on a curve.
  CHECK(check_mesh(mesh).to_string().find("is on an interface but has no curve") != std::string::npos);
  mesh.detect_corners_and_curves();
  CHECK(check_mesh(mesh).ok());
  CHECK(mesh.n_interface_edges() == 1);
}

TEST_CASE("stable ids and fields survive compaction", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = make_rectangle_mesh();
  const int f = mesh.add_field(FieldInfo{"x", 1, TransferRule::Interpolate});
  for (VertexHandle v : mesh.vertices()) mesh.field(v, f)[0] = mesh.point(v)[0] + 10 * mesh.point(v)[1];
  // Collapse one interior edge into its to-vertex, which stays put (so its field still matches its
  // position): the first one the core's collapse accepts.
  HalfedgeHandle h;
  for (HalfedgeHandle g : mesh.halfedges())
    if (!mesh.is_boundary(mesh.from_vertex_handle(g)) && !mesh.is_boundary(mesh.to_vertex_handle(g)) &&
        can_collapse_edge(mesh, g, mesh.point(mesh.to_vertex_handle(g)), CollapseOptions{}) == Refusal::None) { h = g; break; }
  REQUIRE(h.is_valid());
  const std::int64_t gone = mesh.id(mesh.from_vertex_handle(h));
  collapse_edge(mesh, CollapsePlan{h, mesh.point(mesh.to_vertex_handle(h))});
  const std::vector<int> old2new = mesh.compact();
  CHECK(std::count(old2new.begin(), old2new.end(), -1) == 1);
  for (VertexHandle v : mesh.vertices()) {
    CHECK(mesh.id(v) != gone);
    CHECK(mesh.field(v, f)[0] == mesh.point(v)[0] + 10 * mesh.point(v)[1]);
  }
  CHECK(check_mesh(mesh).ok());
  const VertexHandle fresh = mesh.new_vertex(Vec3(2, 2, 0));
  CHECK(mesh.id(fresh) == 81);  // 9 x 9 vertices had ids 0..80
}

// The helper of the "same mesh" tests (tests/support/same_mesh.h) must see what it claims to.
TEST_CASE("mesh_difference names the first difference of two triangle meshes", "[tri_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  using evomesh_test::mesh_difference;
  TriMesh a = make_rectangle_mesh();
  for (VertexHandle v : a.vertices()) a.set_rho(v, 0.5);
  a.set_has_rho(true);
  const int f = a.add_field(FieldInfo{"u", 2, TransferRule::Interpolate});
  CHECK(mesh_difference(a, TriMesh(a)) == "");
  TriMesh b = a;
  b.set_point(VertexHandle(7), b.point(VertexHandle(7)) + Vec3(1e-16, 0, 0));
  CHECK(mesh_difference(a, b).find("vertex 7 (id 7): position") == 0);
  b = a;
  b.set_rho(VertexHandle(3), 0.25);
  CHECK(mesh_difference(a, b).find("vertex 3 (id 3): rho 0.5 against 0.25") == 0);
  b = a;
  b.field(VertexHandle(4), f)[1] = 1.0;
  CHECK(mesh_difference(a, b).find("vertex 4 (id 4): field u[1]") == 0);
  b = a;
  for (EdgeHandle e : b.edges())
    if (b.is_boundary(e)) {
      b.set_tag(e, 99);
      break;
    }
  CHECK(mesh_difference(a, b).find("tag") != std::string::npos);
  b = a;
  b.new_vertex(Vec3(2, 2, 0));
  CHECK(mesh_difference(a, b) == "vertex slots 81 against 82");
  // A triangle is the same under a rotation of its vertices, not under a reflection.
  using evomesh_test::detail::same_up_to_even_permutation;
  CHECK(same_up_to_even_permutation<3>({1, 2, 3}, {2, 3, 1}));
  CHECK_FALSE(same_up_to_even_permutation<3>({1, 2, 3}, {2, 1, 3}));
  CHECK_FALSE(same_up_to_even_permutation<3>({1, 2, 3}, {1, 2, 4}));
}

TEST_CASE("exact curves and the planar Hermite midpoint (eq 13)", "[boundary_curve]") {
  evomesh_test::FloatingPointTrap trap;
  const BoundaryCurve circle = BoundaryCurve::circle(4, Vec3(1, 1, 0), 0.25);
  const Vec3 a(1.25, 1, 0), b(1, 1.25, 0);
  const Vec3 m = curve_midpoint(circle, a, b, Vec3(1, 0, 0), Vec3(0, 1, 0));
  CHECK(std::fabs((m - circle.center).norm() - 0.25) < 1e-15);
  const BoundaryCurve line = BoundaryCurve::segment(3, Vec3(0, 0, 0), Vec3(8, 0, 0));
  CHECK(curve_midpoint(line, Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, -1, 0), Vec3(0, -1, 0))[1] == 0.0);
  // Hermite on the unit circle with exact normals: error O(h^4), against the chord's O(h^2).
  double previous_hermite = 0, previous_chord = 0;
  for (int k = 0; k < 5; ++k) {
    const double theta = 0.4 / std::pow(2.0, k);
    const Vec3 x0(std::cos(-theta), std::sin(-theta), 0), x1(std::cos(theta), std::sin(theta), 0);
    const Vec3 q = hermite_midpoint(x0, x1, x0, x1);
    const double err_hermite = std::fabs(q.norm() - 1.0);
    const double err_chord = std::fabs((0.5 * (x0 + x1)).norm() - 1.0);
    CHECK(q[1] == Approx(0.0).margin(1e-15));
    if (k > 0) {
      CHECK(std::log2(previous_hermite / err_hermite) > 3.8);
      CHECK(std::log2(previous_chord / err_chord) == Approx(2.0).margin(0.05));
    }
    previous_hermite = err_hermite;
    previous_chord = err_chord;
  }
}

TEST_CASE("an unknown built-in domain is a request the library cannot honour", "[planar_domain]") {
  evomesh_test::FloatingPointTrap trap;
  CHECK_THROWS_AS(builtin_domain("cube"), RequestError);  // the library's own type: no command's usage error
  CHECK_THROWS_WITH(builtin_domain("cube"), Catch::Contains("unknown domain 'cube'") && Catch::Contains("square, disk-in-duct"));
  for (const std::string& name : builtin_domain_names()) CHECK_NOTHROW(builtin_domain(name));
}
