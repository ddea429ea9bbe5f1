// The 3D elementary operators: Delaunay cavity insertion, point location, 2-3 and 3-2 swaps.
#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/edge_swap.h"
#include "core3d/face_swap.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_insert.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

// Uniform in [lo, hi) from the 53 high bits of a 64-bit Mersenne twister (portable across libraries,
// unlike std::uniform_real_distribution).
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1p-53; }

double tet_volume(const TetMesh& mesh, int t) {
  const auto x = mesh.tet_points(t);
  return orient3d_value(x[0], x[1], x[2], x[3]) / 6;
}

double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) v += tet_volume(mesh, t);
  return v;
}

// Every interior face is locally Delaunay: the far vertex of the neighbour is not strictly inside
// the circumsphere of the tetrahedron.
int n_non_delaunay_faces(const TetMesh& mesh) {
  int bad = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto x = mesh.tet_points(t);
    for (int n : mesh.neighbours(t)) {
      if (!is_tet(n)) continue;
      for (int v : mesh.tet(n)) {
        const auto& tv = mesh.tet(t);
        if (std::find(tv.begin(), tv.end(), v) != tv.end()) continue;
        if (insphere(x[0], x[1], x[2], x[3], mesh.point(v)) == Orientation::Positive) ++bad;
      }
    }
  }
  return bad;
}

double linear_field(const Point3& p) { return 1 + p[0] + 2 * p[1] + 3 * p[2]; }

// Two tetrahedra sharing the face (a b c) = points 0 1 2, apexes d = point 3 above and e = point 4
// below.
TetMesh two_tets(const Point3& d, const Point3& e) {
  MeshData data;
  data.dim = 3;
  data.source = "two_tets";
  data.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, d, e};
  data.elements = {0, 1, 2, 3, 0, 2, 1, 4};
  std::vector<std::string> warnings;
  return TetMesh::from_data(data, warnings);
}

int shared_face(const TetMesh& mesh, int t) {
  for (int i = 0; i < 4; ++i)
    if (is_tet(mesh.neighbours(t)[static_cast<std::size_t>(i)])) return i;
  return -1;
}

int local_edge(const TetMesh& mesh, int t, int a, int b) {
  const auto& v = mesh.tet(t);
  for (int k = 0; k < 6; ++k) {
    const int x = v[static_cast<std::size_t>(tet_edge_vertices[k][0])], y = v[static_cast<std::size_t>(tet_edge_vertices[k][1])];
    if ((x == a && y == b) || (x == b && y == a)) return k;
  }
  return -1;
}

}  // namespace

TEST_CASE("random insertions into the box keep it valid and Delaunay", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  BoxOptions o;
  o.nx = o.ny = o.nz = 3;
  TetMesh mesh = make_box_mesh(o);
  mesh.set_has_rho(true);
  const int field = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    mesh.set_rho(v, 1 + mesh.point(v)[0]);
    mesh.field(v, field, 0) = linear_field(mesh.point(v));
  }
  const std::size_t n_boundary = mesh.n_boundary_faces();
  CavityInserter inserter(mesh);
  std::mt19937_64 rng(20030807);
  int start = 0;
  int n_shrunk = 0;
  std::size_t total_steps = 0;
  const int n_points = 2000;
  for (int k = 0; k < n_points; ++k) {
    const Point3 p{uniform(rng, 0.01, 0.99), uniform(rng, 0.01, 0.99), uniform(rng, 0.01, 0.99)};
    const PointLocation where = locate_point(mesh, p, start);
    total_steps += static_cast<std::size_t>(where.steps);
    REQUIRE((where.where == Location::Inside || where.where == Location::OnFace));
    REQUIRE(inserter.find_cavity(p, where.tet) == Refusal::None);
    const std::size_t n_cavity = inserter.cavity().size();
    REQUIRE(n_cavity >= 1);
    REQUIRE(inserter.cavity_ids().size() == 4 * n_cavity);
    if (inserter.shrunk()) ++n_shrunk;
    const std::size_t before = mesh.n_tets();
    const int v = inserter.insert(p);
    REQUIRE(v == static_cast<int>(mesh.n_vertices()) - 1);
    REQUIRE(mesh.point(v) == p);
    // Euler: a star-shaped ball with F boundary faces and n cavity tetrahedra gains F - n.
    REQUIRE(mesh.n_tets() == before + inserter.new_tets().size() - n_cavity);
    const CheckReport local = check_local(mesh, inserter.new_tets());
    INFO("insertion " << k << ": " << local.to_string());
    REQUIRE(local.ok());
    REQUIRE(mesh.vertex_tet(v) >= 0);
    REQUIRE(std::abs(mesh.rho(v) - (1 + p[0])) < 1e-12);
    REQUIRE(std::abs(mesh.field(v, field, 0) - linear_field(p)) < 1e-12);
    start = inserter.new_tets().front();
  }
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(n_shrunk == 0);  // Delaunay cavities in a convex box are star-shaped: nothing to shrink
  CHECK(n_non_delaunay_faces(mesh) == 0);
  CHECK(std::abs(total_volume(mesh) - 1.0) < 1e-12);
  CHECK(mesh.n_boundary_faces() == n_boundary);
  CHECK(total_steps < static_cast<std::size_t>(n_points) * 60);
  // Every vertex seed is a live tetrahedron holding the vertex.
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const int t = mesh.vertex_tet(v);
    REQUIRE(t >= 0);
    REQUIRE(!mesh.is_deleted(t));
    const auto& tv = mesh.tet(t);
    REQUIRE(std::find(tv.begin(), tv.end(), v) != tv.end());
  }

  const std::size_t live = mesh.n_tets();
  const std::size_t slots = mesh.n_tet_slots();
  const std::vector<int> old2new = mesh.compact();
  CHECK(old2new.size() == slots);
  CHECK(mesh.n_tet_slots() == live);
  CHECK(mesh.n_tets() == live);
  const CheckReport after = check_mesh(mesh);
  INFO(after.to_string());
  REQUIRE(after.ok());
  CHECK(n_non_delaunay_faces(mesh) == 0);
}

TEST_CASE("point location and refused insertions", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = make_box_mesh();
  const PointLocation outside = locate_point(mesh, {2.0, 0.5, 0.5}, 0);
  CHECK(outside.where == Location::Outside);
  REQUIRE(outside.boundary_face >= 0);
  CHECK(mesh.boundary_face(outside.boundary_face).tag == 2);  // the x = x1 side
  CHECK(mesh.boundary_face(outside.boundary_face).tet == outside.tet);

  const Point3 corner = mesh.point(7);
  const PointLocation at_vertex = locate_point(mesh, corner, 0);
  CHECK(at_vertex.where == Location::OnVertex);
  CavityInserter inserter(mesh);
  CHECK(inserter.find_cavity(corner, at_vertex.tet) == Refusal::NoCavity);

  // A point on a boundary face has no cavity (it is the boundary split's business).
  const Point3 on_side{1.0, 0.3, 0.6};
  const PointLocation on_face = locate_point(mesh, on_side, 0);
  CHECK(on_face.where == Location::OnFace);
  CHECK(inserter.find_cavity(on_side, on_face.tet) == Refusal::NoCavity);
  // A seed that does not hold the point.
  CHECK(inserter.find_cavity({0.5, 0.5, 0.5}, locate_point(mesh, {0.1, 0.1, 0.1}, 0).tet) == Refusal::NoCavity);
  CHECK(mesh.n_vertices() == 125);
  CHECK(check_mesh(mesh).ok());
}

TEST_CASE("a 2-3 swap and its 3-2 reverse", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = two_tets({0.3, 0.3, 1}, {0.25, 0.35, -1});
  REQUIRE(check_mesh(mesh).ok());
  const double volume = total_volume(mesh);
  const int face = shared_face(mesh, 0);
  REQUIRE(face == 3);  // opposite d
  REQUIRE(can_swap_23(mesh, 0, face) == Refusal::None);
  CHECK(can_swap_32(mesh, 0, 0) == Refusal::Boundary);

  const std::array<int, 3> created = swap_23(mesh, 0, face);
  CHECK(mesh.n_tets() == 3);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  for (int t : created) {
    const auto& v = mesh.tet(t);
    CHECK(std::count(v.begin(), v.end(), 3) == 1);  // d
    CHECK(std::count(v.begin(), v.end(), 4) == 1);  // e
    int n_new_neighbours = 0;
    for (int n : mesh.neighbours(t))
      if (is_tet(n)) ++n_new_neighbours;
    CHECK(n_new_neighbours == 2);  // the other two around d-e
  }
  CHECK(std::abs(total_volume(mesh) - volume) < 1e-15);
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) CHECK(!mesh.is_deleted(mesh.boundary_face(f).tet));

  const int edge = local_edge(mesh, created[1], 3, 4);
  REQUIRE(edge >= 0);
  std::vector<int> ring_tets, ring_vertices;
  REQUIRE(edge_ring(mesh, created[1], edge, ring_tets, ring_vertices));
  CHECK(ring_tets.size() == 3);
  std::vector<int> sorted = ring_vertices;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == std::vector<int>{0, 1, 2});
  REQUIRE(can_swap_32(mesh, created[1], edge) == Refusal::None);
  const std::array<int, 2> back = swap_32(mesh, created[1], edge);
  CHECK(mesh.n_tets() == 2);
  const CheckReport again = check_mesh(mesh);
  INFO(again.to_string());
  REQUIRE(again.ok());
  CHECK(std::abs(total_volume(mesh) - volume) < 1e-15);
  for (int t : back) {
    const auto& v = mesh.tet(t);
    CHECK(std::count(v.begin(), v.end(), 0) == 1);
    CHECK(std::count(v.begin(), v.end(), 1) == 1);
    CHECK(std::count(v.begin(), v.end(), 2) == 1);
  }
  CHECK(mesh.compact().size() == 3);  // the 2-3 reused both slots and added one
  CHECK(check_mesh(mesh).ok());
}

TEST_CASE("refused swaps: not convex, boundary, topology", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  // The segment d-e misses the shared triangle: the union is not convex there.
  TetMesh mesh = two_tets({0.3, 0.3, 1}, {2, 2, -1});
  REQUIRE(check_mesh(mesh).ok());
  CHECK(can_swap_23(mesh, 0, 3) == Refusal::NotConvex);
  // d-e through an edge of the triangle (a flat new tetrahedron).
  TetMesh flat = two_tets({0.5, 0.5, 1}, {0.5, 0.5, -1});
  CHECK(can_swap_23(flat, 0, 3) == Refusal::NotConvex);
  for (int i = 0; i < 3; ++i) CHECK(can_swap_23(mesh, 0, i) == Refusal::Boundary);

  // In the box every interior edge has a ring; those of size other than three are refused as topology.
  TetMesh box = make_box_mesh();
  int n_topology = 0, n_boundary = 0;
  for (int t = 0; t < static_cast<int>(box.n_tet_slots()); ++t)
    for (int k = 0; k < 6; ++k) {
      const Refusal r = can_swap_32(box, t, k);
      if (r == Refusal::Topology) ++n_topology;
      if (r == Refusal::Boundary) ++n_boundary;
    }
  CHECK(n_topology > 0);
  CHECK(n_boundary > 0);
  CHECK(check_mesh(box).ok());
}

TEST_CASE("2-3 then 3-2 swaps over a Delaunay mesh round-trip and stay valid", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  BoxOptions o;
  o.nx = o.ny = o.nz = 2;
  TetMesh mesh = make_box_mesh(o);
  CavityInserter inserter(mesh);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 200; ++k) {
    const Point3 p{uniform(rng, 0.05, 0.95), uniform(rng, 0.05, 0.95), uniform(rng, 0.05, 0.95)};
    const PointLocation where = locate_point(mesh, p, 0);
    REQUIRE(inserter.find_cavity(p, where.tet) == Refusal::None);
    inserter.insert(p);
  }
  REQUIRE(check_mesh(mesh).ok());
  const double volume = total_volume(mesh);
  const std::size_t n_tets = mesh.n_tets();
  int n_swapped = 0, n_refused = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()) && n_swapped < 300; ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int i = 0; i < 4; ++i) {
      if (can_swap_23(mesh, t, i) != Refusal::None) { ++n_refused; continue; }
      const int n = mesh.neighbours(t)[static_cast<std::size_t>(i)];
      const int d = mesh.tet(t)[static_cast<std::size_t>(i)];
      int e = -1;
      for (int x : mesh.tet(n)) {
        const auto& tv = mesh.tet(t);
        if (std::find(tv.begin(), tv.end(), x) == tv.end()) e = x;
      }
      const std::array<int, 3> created = swap_23(mesh, t, i);
      std::vector<int> touched(created.begin(), created.end());
      for (int c : created)
        for (int x : mesh.neighbours(c))
          if (is_tet(x)) touched.push_back(x);
      const CheckReport local = check_local(mesh, touched);
      INFO(local.to_string());
      REQUIRE(local.ok());
      REQUIRE(mesh.n_tets() == n_tets + 1);
      const int edge = local_edge(mesh, created[0], d, e);
      REQUIRE(can_swap_32(mesh, created[0], edge) == Refusal::None);
      swap_32(mesh, created[0], edge);
      REQUIRE(mesh.n_tets() == n_tets);
      ++n_swapped;
      break;
    }
  }
  CHECK(n_swapped > 0);
  CHECK(n_refused > 0);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(std::abs(total_volume(mesh) - volume) < 1e-12);
  CHECK(n_non_delaunay_faces(mesh) == 0);  // each round trip restores the same two tetrahedra
}

TEST_CASE("insertions into a non-convex domain shrink the cavity to what the point sees", "[insertion]") {
  evomesh_test::FloatingPointTrap trap;
  // An L-shaped prism: the box without the cells of the corner x > 0.5, y > 0.5 (re-entrant edge at
  // x = y = 0.5). Points near the re-entrant edge have Delaunay cavities that reach round it.
  BoxOptions o;
  o.nx = o.ny = 4;
  o.nz = 2;
  const MeshData box = make_box_data(o);
  MeshData data;
  data.dim = 3;
  data.source = "l_shape";
  data.points = box.points;
  std::vector<char> used(box.n_points(), 0);
  for (std::size_t e = 0; e < box.n_elements(); ++e) {
    Point3 centroid{0, 0, 0};
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) centroid[static_cast<std::size_t>(c)] += box.points[static_cast<std::size_t>(box.elements[4 * e + static_cast<std::size_t>(k)])][static_cast<std::size_t>(c)] / 4;
    if (centroid[0] > 0.5 && centroid[1] > 0.5) continue;
    for (int k = 0; k < 4; ++k) {
      data.elements.push_back(box.elements[4 * e + static_cast<std::size_t>(k)]);
      used[static_cast<std::size_t>(box.elements[4 * e + static_cast<std::size_t>(k)])] = 1;
    }
  }
  // Drop the nodes of the removed corner (renumbered).
  std::vector<int> old2new(box.n_points(), -1);
  data.points.clear();
  for (std::size_t v = 0; v < box.n_points(); ++v)
    if (used[v]) {
      old2new[v] = static_cast<int>(data.points.size());
      data.points.push_back(box.points[v]);
    }
  for (auto& v : data.elements) v = old2new[static_cast<std::size_t>(v)];
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(data, warnings);
  REQUIRE(check_mesh(mesh).ok());
  const double volume = total_volume(mesh);

  CavityInserter inserter(mesh);
  std::mt19937_64 rng(42);
  int n_inserted = 0, n_shrunk = 0;
  for (int k = 0; k < 400; ++k) {
    // Near the re-entrant edge, inside the L.
    const Point3 p{uniform(rng, 0.3, 0.7), uniform(rng, 0.3, 0.7), uniform(rng, 0.02, 0.98)};
    if (p[0] >= 0.5 && p[1] >= 0.5) continue;
    PointLocation where = locate_point(mesh, p, mesh.vertex_tet(0));
    if (where.where == Location::Outside) {
      // The straight walk left through the re-entrant faces: scan (a test, not the library's job).
      for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
        if (mesh.is_deleted(t)) continue;
        const PointLocation here = locate_point(mesh, p, t);
        if (here.where != Location::Outside) { where = here; break; }
      }
    }
    REQUIRE(where.where != Location::Outside);
    if (where.where != Location::Inside) continue;
    REQUIRE(inserter.find_cavity(p, where.tet) == Refusal::None);
    if (inserter.shrunk()) ++n_shrunk;
    inserter.insert(p);
    ++n_inserted;
    std::vector<int> touched = inserter.new_tets();
    for (int t : inserter.new_tets())
      for (int n : mesh.neighbours(t))
        if (is_tet(n)) touched.push_back(n);
    const CheckReport local = check_local(mesh, touched);
    INFO("insertion " << k << ": " << local.to_string());
    REQUIRE(local.ok());
  }
  CHECK(n_inserted > 100);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(std::abs(total_volume(mesh) - volume) < 1e-12);
  CHECK(n_shrunk > 0);  // 104 of 307 with this seed
}

TEST_CASE("edge removal raises the worst quality of the ring and keeps the mesh valid", "[swap]") {
  evomesh_test::FloatingPointTrap trap;
  BoxOptions o;
  o.nx = o.ny = o.nz = 2;
  TetMesh mesh = make_box_mesh(o);
  CavityInserter inserter(mesh);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 300; ++k) {
    const Point3 p{uniform(rng, 0.02, 0.98), uniform(rng, 0.02, 0.98), uniform(rng, 0.02, 0.98)};
    const PointLocation where = locate_point(mesh, p, 0);
    REQUIRE(inserter.find_cavity(p, where.tet) == Refusal::None);
    inserter.insert(p);
  }
  const double volume = total_volume(mesh);
  auto worst_shape = [&]() {
    double q = 1;
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
      if (!mesh.is_deleted(t)) q = std::min(q, tetrahedron_quality(mesh.point(mesh.tet(t)[0]), mesh.point(mesh.tet(t)[1]), mesh.point(mesh.tet(t)[2]), mesh.point(mesh.tet(t)[3])).shape);
    return q;
  };
  const double worst_before = worst_shape();
  int n_removed = 0, n_boundary = 0, n_quality = 0, n_ring3 = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    for (int k = 0; k < 6 && !mesh.is_deleted(t); ++k) {
      const EdgeRemoval r = can_remove_edge(mesh, t, k);
      if (r.refusal == Refusal::Boundary) ++n_boundary;
      if (r.refusal == Refusal::Quality) ++n_quality;
      if (r.refusal != Refusal::None) continue;
      REQUIRE(r.new_quality > r.old_quality);
      const std::size_t before = mesh.n_tets();
      const std::vector<int> created = remove_edge(mesh, t, k);
      REQUIRE(created.size() == static_cast<std::size_t>(2 * (r.n_ring - 2)));
      REQUIRE(mesh.n_tets() == before + created.size() - static_cast<std::size_t>(r.n_ring));
      if (r.n_ring == 3) ++n_ring3;
      std::vector<int> touched = created;
      for (int c : created)
        for (int x : mesh.neighbours(c))
          if (is_tet(x)) touched.push_back(x);
      const CheckReport local = check_local(mesh, touched);
      INFO(local.to_string());
      REQUIRE(local.ok());
      ++n_removed;
    }
  CHECK(n_removed > 0);
  CHECK(n_boundary > 0);
  CHECK(n_quality > 0);
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
  CHECK(std::abs(total_volume(mesh) - volume) < 1e-12);
  CHECK(worst_shape() >= worst_before);
  INFO("removed " << n_removed << " (" << n_ring3 << " of ring 3)");
  CHECK(n_removed >= n_ring3);
}
