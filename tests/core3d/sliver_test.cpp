// The sliver-removal family (paper section 2, ref [3]): each swap type on its own configuration
// (2-3, 3-2, 4-4, general edge removal and its reusable EdgeRemover, 2-2 on flat boundary faces),
// vertex smoothing (interior, in a flat face, on a sphere and on a cylinder), and the SliverRemover
// bringing refined boxes, perturbed Kuhn boxes, Gmsh meshes and the near field of sphere-in-box at
// H 0.05 within 5-170 degrees.
#include "common/element_quality.h"
#include "common/error.h"
#include "io/mesh_io.h"
#include "common/predicates.h"
#include "core3d/boundary_face_swap.h"
#include "core3d/boundary_surface.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/edge_split.h"
#include "core3d/edge_swap.h"
#include "core3d/enrichment.h"
#include "core3d/face_swap.h"
#include "core3d/length_density.h"
#include "core3d/pipeline.h"
#include "core3d/sliver_removal.h"
#include "core3d/solid_domain.h"
#include "core3d/tet_mesh.h"
#include "core3d/tet_mesher.h"
#include "core3d/vertex_smoothing.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <set>
#include <sstream>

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
  std::ostringstream out;
  out.precision(4);
  out << s.n_tets << " tets, dihedral " << s.min_deg << "-" << s.max_deg << " deg, " << s.under_10 << " under 10, " << s.under_5
      << " under 5, " << s.over_170 << " over 170";
  return out.str();
}

std::string describe(const SliverRemover& r) {
  std::ostringstream out;
  out << r.n_edge_removals() << " edge removals, " << r.n_boundary_swaps() << " 2-2 swaps, " << r.n_face_swaps() << " 2-3 swaps, "
      << r.n_insertions() << " insertions, " << r.n_smoothings() << " smoothings, " << r.n_refused() << " refused";
  return out.str();
}

TetMesh unit_box(int n) {
  BoxOptions box;
  box.nx = box.ny = box.nz = n;
  return make_box_mesh(box);
}

void require_valid(const TetMesh& mesh) {
  const CheckReport report = check_mesh(mesh);
  INFO(report.to_string());
  REQUIRE(report.ok());
}

// Runs the remover step by step, checking the touched tetrahedra after every applied step and the
// whole mesh every `full_every` steps and at the end. Returns the number of steps.
std::size_t run_checked(SliverRemover& remover, const TetMesh& mesh, std::size_t full_every) {
  std::size_t steps = 0;
  for (StepStatus status; (status = remover.step()) != StepStatus::Done; ++steps) {
    if (status == StepStatus::Applied) {
      const CheckReport local = check_local(mesh, remover.touched());
      INFO("step " << steps << ": " << local.to_string());
      REQUIRE(local.ok());
    }
    if (full_every && steps % full_every == 0) require_valid(mesh);
  }
  require_valid(mesh);
  return steps;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Each swap type on its own configuration
// ------------------------------------------------------------------------------------------------

namespace {

double shape(const TetMesh& mesh, const std::array<int, 4>& v) {
  return tetrahedron_shape(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}

double worst_shape(const TetMesh& mesh) {
  double q = 1;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) q = std::min(q, shape(mesh, mesh.tet(t)));
  return q;
}

std::array<int, 4> sorted(std::array<int, 4> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// The live tetrahedra as sorted vertex sets, sorted.
std::vector<std::array<int, 4>> tet_sets(const TetMesh& mesh) {
  std::vector<std::array<int, 4>> sets;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) sets.push_back(sorted(mesh.tet(t)));
  std::sort(sets.begin(), sets.end());
  return sets;
}

bool has_edge(const TetMesh& mesh, int u, int v) {
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t) && local_edge(mesh, t, u, v) >= 0) return true;
  return false;
}

int tet_with_edge(const TetMesh& mesh, int u, int v, int* edge) {
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t) && (*edge = local_edge(mesh, t, u, v)) >= 0) return t;
  return -1;
}

// Tetrahedra from vertex lists, each reordered to be positive; boundary faces untagged (tag 0).
TetMesh build(const std::vector<Point3>& points, const std::vector<std::array<int, 4>>& tets,
              const std::vector<std::array<int, 3>>& facets = {}, const std::vector<int>& facet_tags = {}) {
  MeshData data;
  data.dim = 3;
  data.source = "sliver_test";
  data.points = points;
  for (auto v : tets) {
    if (orient3d(points[at(v[0])], points[at(v[1])], points[at(v[2])], points[at(v[3])]) == Orientation::Negative) std::swap(v[2], v[3]);
    data.elements.insert(data.elements.end(), v.begin(), v.end());
  }
  for (const auto& f : facets) data.facets.insert(data.facets.end(), f.begin(), f.end());
  data.facet_tags = facet_tags;
  std::vector<std::string> warnings;
  return TetMesh::from_data(data, warnings);
}

// n tetrahedra around the edge a = 0 (0, 0, h), b = 1 (0, 0, -h); ring vertex 2 + i at angle 2 pi i / n
// on the ellipse of semi-axes rx, ry in z = 0.
TetMesh ring_mesh(int n, double rx, double ry, double h) {
  std::vector<Point3> points = {{0, 0, h}, {0, 0, -h}};
  std::vector<std::array<int, 4>> tets;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i) {
    points.push_back({rx * std::cos(2 * pi * i / n), ry * std::sin(2 * pi * i / n), 0});
    tets.push_back({0, 1, 2 + i, 2 + (i + 1) % n});
  }
  return build(points, tets);
}

}  // namespace

TEST_CASE("2-3 face swap: two tetrahedra on a face become three around the new edge", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  const double s3 = std::sqrt(3.0);
  for (const double h : {0.2, 1.0}) {
    // Face (0 1 2) equilateral, apexes 3 above and 4 below its centroid at height h.
    TetMesh mesh = build({{0, 0, 0}, {1, 0, 0}, {0.5, s3 / 2, 0}, {0.5, s3 / 6, h}, {0.5, s3 / 6, -h}}, {{0, 1, 2, 3}, {0, 2, 1, 4}});
    const double old_worst = worst_shape(mesh);
    const double volume = total_volume(mesh);
    int t = 0, face = -1;
    for (int i = 0; i < 4; ++i)
      if (is_tet(mesh.neighbours(t)[at(i)])) face = i;
    REQUIRE(can_swap_23(mesh, t, face) == Refusal::None);
    const auto created = swap_23(mesh, t, face);
    require_valid(mesh);
    CHECK(mesh.n_tets() == 3);
    CHECK(mesh.n_boundary_faces() == 6);
    CHECK(tet_sets(mesh) == std::vector<std::array<int, 4>>{{0, 1, 3, 4}, {0, 2, 3, 4}, {1, 2, 3, 4}});
    for (int c : created) CHECK(local_edge(mesh, c, 3, 4) >= 0);
    int edge = -1;
    const int around = tet_with_edge(mesh, 3, 4, &edge);
    std::vector<int> ring_tets, ring_vertices;
    REQUIRE(edge_ring(mesh, around, edge, ring_tets, ring_vertices));
    CHECK(ring_tets.size() == 3);
    CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
    // Flat pair (h = 0.2): the swap raises the worst mean ratio, 0.570 -> 0.676; tall pair (h = 1):
    // it lowers it, 0.981 -> 0.507 (the sliver remover would not do it).
    const double new_worst = worst_shape(mesh);
    if (h == 0.2) {
      CHECK(old_worst == Approx(0.570).margin(1e-3));
      CHECK(new_worst == Approx(0.676).margin(1e-3));
    } else {
      CHECK(old_worst == Approx(0.981).margin(1e-3));
      CHECK(new_worst == Approx(0.507).margin(1e-3));
    }
  }
  // The apexes not across the face's interior: refused, nothing changes.
  TetMesh skew = build({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {1.5, 1.5, -0.2}}, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  for (int i = 0; i < 4; ++i) {
    if (!is_tet(skew.neighbours(0)[at(i)])) {
      CHECK(can_swap_23(skew, 0, i) == Refusal::Boundary);
      continue;
    }
    CHECK(can_swap_23(skew, 0, i) == Refusal::NotConvex);
  }
}

TEST_CASE("3-2 edge swap: three tetrahedra around an edge become two on its ring triangle", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  // A long edge (h = 2, length 4) through an equilateral ring of radius 1: removal raises the worst
  // mean ratio 0.444 -> 0.945; a short one (h = 0.3) would lower it 0.633 -> 0.522: Quality.
  for (const double h : {2.0, 0.3}) {
    TetMesh mesh = ring_mesh(3, 1, 1, h);
    const double volume = total_volume(mesh);
    int edge = -1;
    const int t = tet_with_edge(mesh, 0, 1, &edge);
    REQUIRE(can_swap_32(mesh, t, edge) == Refusal::None);
    const EdgeRemoval removal = can_remove_edge(mesh, t, edge);
    CHECK(removal.n_ring == 3);
    if (h == 0.3) {
      CHECK(removal.refusal == Refusal::Quality);
      CHECK(removal.old_quality == Approx(0.633).margin(1e-3));
      CHECK(removal.new_quality == Approx(0.522).margin(1e-3));
      continue;
    }
    REQUIRE(removal.refusal == Refusal::None);
    CHECK(removal.old_quality == Approx(0.444).margin(1e-3));
    CHECK(removal.new_quality == Approx(0.945).margin(1e-3));
    const auto created = swap_32(mesh, t, edge);
    require_valid(mesh);
    CHECK(mesh.n_tets() == 2);
    CHECK(tet_sets(mesh) == std::vector<std::array<int, 4>>{{0, 2, 3, 4}, {1, 2, 3, 4}});
    CHECK(mesh.tet(created[0])[0] + mesh.tet(created[0])[1] + mesh.tet(created[0])[2] + mesh.tet(created[0])[3] == 0 + 2 + 3 + 4);
    CHECK_FALSE(has_edge(mesh, 0, 1));
    CHECK(worst_shape(mesh) == Approx(removal.new_quality));
    CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
  }
  // Four around the edge: not a 3-2 (Topology); a boundary edge: Boundary.
  TetMesh four = ring_mesh(4, 1, 1, 2);
  int edge = -1;
  const int t = tet_with_edge(four, 0, 1, &edge);
  CHECK(can_swap_32(four, t, edge) == Refusal::Topology);
  CHECK(can_swap_32(four, t, local_edge(four, t, 0, four.tet(t)[0] == 0 ? four.tet(t)[1] == 1 ? four.tet(t)[2] : four.tet(t)[1] : four.tet(t)[0])) == Refusal::Boundary);
}

TEST_CASE("4-4 swap: edge removal of a ring of four tries both diagonals and keeps the better", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  // A rhombus ring (semi-axes 1.6 and 0.6) round an edge of length 3: the short diagonal gives the
  // worst mean ratio 0.884, the long one 0.541, the ring has 0.572. Turned by 90 degrees, the other
  // diagonal wins.
  for (const bool turned : {false, true}) {
    TetMesh mesh = turned ? ring_mesh(4, 0.6, 1.6, 1.5) : ring_mesh(4, 1.6, 0.6, 1.5);
    const double volume = total_volume(mesh);
    auto worst_of = [&](int i, int j, int k, int l) {  // the triangulation by diagonal i-k of ring i j k l
      return std::min({shape(mesh, {0, i, j, k}), shape(mesh, {0, i, k, l}), shape(mesh, {1, i, k, j}), shape(mesh, {1, i, l, k})});
    };
    const double diagonal_02 = std::abs(worst_of(2, 3, 4, 5)), diagonal_13 = std::abs(worst_of(3, 4, 5, 2));
    int edge = -1;
    const int t = tet_with_edge(mesh, 0, 1, &edge);
    const EdgeRemoval removal = can_remove_edge(mesh, t, edge);
    REQUIRE(removal.refusal == Refusal::None);
    CHECK(removal.n_ring == 4);
    CHECK(removal.old_quality == Approx(0.572).margin(1e-3));
    CHECK(removal.new_quality == Approx(std::max(diagonal_02, diagonal_13)));
    CHECK(removal.new_quality == Approx(0.884).margin(1e-3));
    CHECK(std::min(diagonal_02, diagonal_13) == Approx(0.541).margin(1e-3));
    const std::vector<int> created = remove_edge(mesh, t, edge);
    require_valid(mesh);
    CHECK(created.size() == 4);
    CHECK(mesh.n_tets() == 4);
    CHECK_FALSE(has_edge(mesh, 0, 1));
    // Untouched: the short diagonal joins ring vertices 3 and 5 (on the 0.6 axis) unless turned.
    CHECK(has_edge(mesh, 3, 5) == !turned);
    CHECK(has_edge(mesh, 2, 4) == turned);
    CHECK(worst_shape(mesh) == Approx(removal.new_quality));
    CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
  }
}

TEST_CASE("general edge removal: rings of 5 and 6 become 2(n-2) tetrahedra, larger rings only when max_ring allows", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  for (const int n : {5, 6}) {
    TetMesh mesh = ring_mesh(n, 1, 1, 2);
    const double volume = total_volume(mesh);
    const double old_worst = worst_shape(mesh);
    int edge = -1;
    const int t = tet_with_edge(mesh, 0, 1, &edge);
    const EdgeRemoval removal = can_remove_edge(mesh, t, edge);
    REQUIRE(removal.refusal == Refusal::None);
    CHECK(removal.n_ring == n);
    CHECK(removal.old_quality == Approx(old_worst));
    CHECK(removal.new_quality > removal.old_quality + 0.05);
    const std::vector<int> created = remove_edge(mesh, t, edge);
    require_valid(mesh);
    CHECK(created.size() == static_cast<std::size_t>(2 * (n - 2)));
    CHECK(mesh.n_tets() == static_cast<std::size_t>(2 * (n - 2)));
    CHECK_FALSE(has_edge(mesh, 0, 1));
    CHECK(worst_shape(mesh) == Approx(removal.new_quality));
    CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
    // A short edge through the same ring: every triangulation is worse than the ring.
    TetMesh short_edge = ring_mesh(n, 1, 1, 0.3);
    const int s = tet_with_edge(short_edge, 0, 1, &edge);
    CHECK(can_remove_edge(short_edge, s, edge).refusal == Refusal::Quality);
  }
  // Larger rings are refused under the default max_ring and searched when it allows them. The ring
  // of 40 is a regression: Klincsek's tables were fixed arrays of 32 x 32, and a larger max_ring was
  // silently cut to 32.
  for (const int n : {8, 40}) {
    TetMesh large = ring_mesh(n, 1, 1, 2);
    int edge = -1;
    const int t = tet_with_edge(large, 0, 1, &edge);
    CHECK(can_remove_edge(large, t, edge).refusal == Refusal::Topology);  // max_ring 7
    EdgeRemovalOptions wide;
    wide.max_ring = n;
    const EdgeRemoval removal = can_remove_edge(large, t, edge, wide);
    CHECK(removal.n_ring == n);
    // Searched: the best triangulation of the polygon is found, but none beats the ring here.
    CHECK(removal.refusal == Refusal::Quality);
    CHECK(removal.new_quality > 0.0);
  }
}

TEST_CASE("EdgeRemover: one plan performed once, the same tetrahedra as remove_edge, its buffers reused", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  EdgeRemover remover;  // one remover for every ring below: its buffers are reused
  for (const int n : {5, 6, 5}) {
    TetMesh mesh = ring_mesh(n, 1, 1, 2);
    TetMesh reference = mesh;
    int edge = -1;
    const int t = tet_with_edge(mesh, 0, 1, &edge);
    const EdgeRemoval expected = can_remove_edge(reference, t, edge);
    const EdgeRemoval plan = remover.plan(mesh, t, edge);
    REQUIRE(plan.refusal == Refusal::None);
    CHECK(plan.n_ring == expected.n_ring);
    CHECK(plan.old_quality == expected.old_quality);
    CHECK(plan.new_quality == expected.new_quality);
    CHECK(remover.ring_tets().size() == static_cast<std::size_t>(n));
    CHECK(remover.ring_vertices().size() == static_cast<std::size_t>(n));
    const std::vector<int> created = remover.remove(mesh);
    require_valid(mesh);
    CHECK(check_local(mesh, created).ok());
    const std::vector<int> reference_created = remove_edge(reference, t, edge);
    CHECK(created.size() == reference_created.size());
    CHECK(tet_sets(mesh) == tet_sets(reference));
    CHECK_THROWS_AS(remover.remove(mesh), InternalError);  // a plan is performed once
  }
  // A refused plan cannot be performed.
  TetMesh short_edge = ring_mesh(5, 1, 1, 0.3);
  int edge = -1;
  const int t = tet_with_edge(short_edge, 0, 1, &edge);
  CHECK(remover.plan(short_edge, t, edge).refusal == Refusal::Quality);
  CHECK_THROWS_AS(remover.remove(short_edge), InternalError);
}

namespace {

// Two tetrahedra (a b c x) and (a b d x) on the quad a = 0, c = 2, b = 1, d = 3 of the plane z = 0
// (the bottom, tag `tag_c` on (a b c), `tag_d` on (a b d)), apex x = 4; the four sides tagged 9.
TetMesh quad_pair(const Point3& a, const Point3& b, const Point3& c, const Point3& d, const Point3& x, int tag_c = 1, int tag_d = 1) {
  const std::vector<Point3> points = {a, b, c, d, x};
  // Outward = the orientation of each face as its tetrahedron sees it; from_data only needs the
  // vertex sets of the tagged triangles.
  return build(points, {{0, 1, 2, 4}, {0, 1, 3, 4}}, {{0, 1, 2}, {0, 1, 3}, {0, 2, 4}, {1, 2, 4}, {0, 3, 4}, {1, 3, 4}}, {tag_c, tag_d, 9, 9, 9, 9});
}

int tag_of_face(const TetMesh& mesh, std::array<int, 3> v) {
  std::sort(v.begin(), v.end());
  for (const BoundaryFace& bf : mesh.boundary_faces()) {
    std::array<int, 3> w = bf.v;
    std::sort(w.begin(), w.end());
    if (w == v) return bf.tag;
  }
  return -1;
}

}  // namespace

TEST_CASE("2-2 swap of two flat boundary faces: the quad's other diagonal, the tag kept", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  // The long diagonal a-b = (0,0,0)-(2,0,0) of the flat quad, c = (1,-0.3,0), d = (1,0.3,0), apex (1,0,0.5).
  TetMesh mesh = quad_pair({0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0}, {1, 0, 0.5});
  require_valid(mesh);
  const double volume = total_volume(mesh);
  const double old_worst = worst_shape(mesh);
  int edge = -1;
  const int t = tet_with_edge(mesh, 0, 1, &edge);
  REQUIRE(is_boundary_edge(mesh, t, edge));
  REQUIRE(can_swap_22(mesh, t, edge) == Refusal::None);
  const BoundarySwap22 plan = plan_swap_22(mesh, t, edge);
  CHECK(std::min(plan.corners[0], plan.corners[1]) == 0);
  CHECK(std::max(plan.corners[0], plan.corners[1]) == 1);
  CHECK(std::min(plan.corners[2], plan.corners[3]) == 2);
  CHECK(std::max(plan.corners[2], plan.corners[3]) == 3);
  const auto created = swap_22(mesh, t, edge);
  require_valid(mesh);
  CHECK(tet_sets(mesh) == std::vector<std::array<int, 4>>{{0, 2, 3, 4}, {1, 2, 3, 4}});
  CHECK(sorted(mesh.tet(created[0])) == sorted(plan.new_tets[0]));
  CHECK(sorted(mesh.tet(created[1])) == sorted(plan.new_tets[1]));
  CHECK_FALSE(has_edge(mesh, 0, 1));
  CHECK(has_edge(mesh, 2, 3));
  CHECK(mesh.n_boundary_faces() == 6);
  CHECK(tag_of_face(mesh, {0, 2, 3}) == 1);  // the bottom, still tag 1, on the new diagonal
  CHECK(tag_of_face(mesh, {1, 2, 3}) == 1);
  CHECK(tag_of_face(mesh, {0, 1, 2}) == -1);
  CHECK(tag_of_face(mesh, {0, 2, 4}) == 9);
  CHECK(old_worst == Approx(0.376).margin(1e-3));
  CHECK(worst_shape(mesh) == Approx(0.758).margin(1e-3));
  CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
  // And back: the swap of c-d restores a-b.
  const int u = tet_with_edge(mesh, 2, 3, &edge);
  REQUIRE(can_swap_22(mesh, u, edge) == Refusal::None);
  swap_22(mesh, u, edge);
  require_valid(mesh);
  CHECK(tet_sets(mesh) == std::vector<std::array<int, 4>>{{0, 1, 2, 4}, {0, 1, 3, 4}});

  // Refusals, nothing changed: two tags, a crease (d off the plane by 1e-3), a non-convex quad, an
  // edge held by one tetrahedron.
  TetMesh tags = quad_pair({0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0}, {1, 0, 0.5}, 1, 2);
  const int t2 = tet_with_edge(tags, 0, 1, &edge);
  CHECK(can_swap_22(tags, t2, edge) == Refusal::Boundary);
  TetMesh crease = quad_pair({0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 1e-3}, {1, 0, 0.5});
  const int t3 = tet_with_edge(crease, 0, 1, &edge);
  CHECK(can_swap_22(crease, t3, edge) == Refusal::Boundary);
  TetMesh reflex = quad_pair({0, 0, 0}, {2, 0, 0}, {1, -1, 0}, {2.5, 0.3, 0}, {1, 0, 0.5});
  require_valid(reflex);
  const int t4 = tet_with_edge(reflex, 0, 1, &edge);
  CHECK(can_swap_22(reflex, t4, edge) == Refusal::NotConvex);
  const int t5 = tet_with_edge(reflex, 2, 4, &edge);
  CHECK(can_swap_22(reflex, t5, edge) == Refusal::Topology);
  // An interior edge.
  TetMesh ring = ring_mesh(4, 1, 1, 1);
  const int t6 = tet_with_edge(ring, 0, 1, &edge);
  CHECK(can_swap_22(ring, t6, edge) == Refusal::Topology);
}

TEST_CASE("2-2 swaps on the faces of a Kuhn box keep it valid and flat", "[core3d][sliver][swap]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(3);
  const double volume = total_volume(mesh);
  std::map<int, std::size_t> faces_per_tag;
  for (const BoundaryFace& bf : mesh.boundary_faces()) ++faces_per_tag[bf.tag];
  std::size_t n_swaps = 0, n_refused = 0;
  for (int round = 0; round < 2; ++round)
    for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f)
      for (int i = 0; i < 3; ++i) {
        const BoundaryFace bf = mesh.boundary_face(f);
        const int t = bf.tet, edge = local_edge(mesh, t, bf.v[at(i)], bf.v[at((i + 1) % 3)]);
        REQUIRE(edge >= 0);
        if (can_swap_22(mesh, t, edge) != Refusal::None) {
          ++n_refused;
          continue;
        }
        const auto created = swap_22(mesh, t, edge);
        ++n_swaps;
        std::vector<int> touched(created.begin(), created.end());
        for (int c : created)
          for (int n : mesh.neighbours(c))
            if (is_tet(n)) touched.push_back(n);
        const CheckReport local = check_local(mesh, touched);
        INFO(local.to_string());
        REQUIRE(local.ok());
      }
  require_valid(mesh);
  // Every boundary face still lies on a side of the box and keeps the side's tag.
  std::map<int, std::size_t> after;
  for (const BoundaryFace& bf : mesh.boundary_faces()) {
    ++after[bf.tag];
    bool on_side = false;
    for (int axis = 0; axis < 3; ++axis)
      for (const double side : {0.0, 1.0})
        on_side = on_side || (mesh.point(bf.v[0])[at(axis)] == side && mesh.point(bf.v[1])[at(axis)] == side && mesh.point(bf.v[2])[at(axis)] == side);
    CHECK(on_side);
  }
  CHECK(after == faces_per_tag);
  CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-14));
  CHECK(n_swaps > 0);  // 18 diagonals with this box: each side's face diagonals held by two tetrahedra
  CHECK(n_refused > 0);
}

// ------------------------------------------------------------------------------------------------
// Vertex smoothing
// ------------------------------------------------------------------------------------------------

TEST_CASE("dihedral_score is min(smallest dihedral, (180 - largest) / 2)", "[core3d][sliver][smoothing]") {
  evomesh_test::FloatingPointTrap trap;
  std::mt19937_64 rng(77);
  for (int k = 0; k < 1000; ++k) {
    Point3 p[4];
    for (auto& x : p) x = {uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const TetrahedronQuality q = tetrahedron_quality(p[0], p[1], p[2], p[3]);
    CHECK(dihedral_score(p[0], p[1], p[2], p[3]) == Approx(std::min(q.min_dihedral_deg, 0.5 * (180 - q.max_dihedral_deg))).margin(1e-6));
  }
  const double s3 = std::sqrt(3.0);
  // The regular tetrahedron: every dihedral acos(1/3) = 70.53 degrees, score (180 - 70.53) / 2.
  CHECK(dihedral_score({0, 0, 0}, {1, 0, 0}, {0.5, s3 / 2, 0}, {0.5, s3 / 6, std::sqrt(2.0 / 3)}) == Approx(54.735610).margin(1e-5));
  // A Kuhn tetrahedron (dihedrals 45, 60, 90): 45.
  CHECK(dihedral_score({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}) == Approx(45.0).margin(1e-9));
  CHECK(dihedral_score({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}) == 0.0);  // flat
}

namespace {

int vertex_at(const TetMesh& mesh, const Point3& p) {
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (std::abs(mesh.point(v)[0] - p[0]) + std::abs(mesh.point(v)[1] - p[1]) + std::abs(mesh.point(v)[2] - p[2]) < 1e-12) return v;
  return -1;
}

double star_worst_score(const TetMesh& mesh, int v) {
  double worst = 180;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto& tv = mesh.tet(t);
    if (std::find(tv.begin(), tv.end(), v) == tv.end()) continue;
    const auto x = mesh.tet_points(t);
    const TetrahedronQuality q = tetrahedron_quality(x[0], x[1], x[2], x[3]);
    worst = std::min(worst, std::min(q.min_dihedral_deg, 0.5 * (180 - q.max_dihedral_deg)));
  }
  return worst;
}

double linear(const Point3& p) { return 1 + 2 * p[0] - 3 * p[1] + 0.5 * p[2]; }

}  // namespace

TEST_CASE("vertex smoothing raises the worst dihedral of an interior vertex's star", "[core3d][sliver][smoothing]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(3);
  const int v = vertex_at(mesh, {1.0 / 3, 1.0 / 3, 1.0 / 3});
  REQUIRE(v >= 0);
  mesh.set_point(v, {1.0 / 3 + 0.14, 1.0 / 3 + 0.05, 1.0 / 3 - 0.03});  // towards the planes of its star
  require_valid(mesh);
  set_density(mesh, [](const Point3& p) { return 0.1 + p[0]; });
  const int interpolated = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  const int material = mesh.add_field(FieldInfo{"m", 1, TransferRule::MoveWithVertex});
  for (int x = 0; x < static_cast<int>(mesh.n_vertices()); ++x) {
    mesh.field(x, interpolated, 0) = linear(mesh.point(x));
    mesh.field(x, material, 0) = 7.0 + x;
  }
  const double before = star_worst_score(mesh, v);
  const Point3 old_point = mesh.point(v);
  const VertexSmoothing plan = can_smooth_vertex(mesh, v);
  REQUIRE(plan.refusal == Refusal::None);
  CHECK_FALSE(plan.on_boundary);
  CHECK(plan.n_star == 24);  // the Kuhn vertex at (1,1,1)/3 is in 24 tetrahedra
  CHECK(plan.old_quality == Approx(before).margin(1e-9));
  CHECK(plan.new_quality > plan.old_quality + 10);
  CHECK(mesh.point(v) == old_point);  // the check changes nothing
  smooth_vertex(mesh, v);
  require_valid(mesh);
  CHECK(star_worst_score(mesh, v) == Approx(plan.new_quality).margin(1e-9));
  CHECK(mesh.point(v) == plan.point);
  CHECK(mesh.field(v, interpolated, 0) == Approx(linear(plan.point)).margin(1e-12));  // linear fields are reproduced
  CHECK(mesh.rho(v) == Approx(0.1 + plan.point[0]).margin(1e-12));
  CHECK(mesh.field(v, material, 0) == 7.0 + v);
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-14));
  // At its optimum the vertex stays: a second search finds nothing better.
  CHECK(can_smooth_vertex(mesh, v).refusal == Refusal::Quality);
}

TEST_CASE("vertex smoothing moves a boundary vertex within its flat face only", "[core3d][sliver][smoothing]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(3);
  set_uniform_density(mesh, 1.0 / 3);
  const int v = vertex_at(mesh, {1.0 / 3, 2.0 / 3, 0});  // on the side z = 0, inside it
  REQUIRE(v >= 0);
  mesh.set_point(v, {1.0 / 3 + 0.13, 2.0 / 3 - 0.1, 0});
  require_valid(mesh);
  const VertexSmoothing plan = can_smooth_vertex(mesh, v);
  REQUIRE(plan.refusal == Refusal::None);
  CHECK(plan.on_boundary);
  CHECK(plan.new_quality > plan.old_quality + 5);
  CHECK(plan.point[2] == 0.0);  // exactly in the plane
  smooth_vertex(mesh, v);
  require_valid(mesh);
  CHECK(mesh.point(v)[2] == 0.0);
  CHECK(star_worst_score(mesh, v) == Approx(plan.new_quality).margin(1e-9));
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-14));

  // Not allowed to move: boundary vertices when move_boundary is off, on a box edge, at a corner.
  SmoothingOptions fixed;
  fixed.move_boundary = false;
  mesh.set_point(v, {1.0 / 3 + 0.13, 2.0 / 3 - 0.1, 0});
  CHECK(can_smooth_vertex(mesh, v, fixed).refusal == Refusal::Boundary);
  const int on_edge = vertex_at(mesh, {1.0 / 3, 0, 0});
  const int corner = vertex_at(mesh, {1, 1, 1});
  REQUIRE(on_edge >= 0);
  REQUIRE(corner >= 0);
  CHECK(can_smooth_vertex(mesh, on_edge).refusal == Refusal::Boundary);
  CHECK(can_smooth_vertex(mesh, corner).refusal == Refusal::Boundary);
}

namespace {

// How many faces of tag `tag` see `p` on each side (orient3d of the face, outward, and p).
std::map<Orientation, int> sides_seen(const TetMesh& mesh, int tag, const Point3& p) {
  std::map<Orientation, int> sides;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == tag) ++sides[orient3d(mesh.point(f.v[0]), mesh.point(f.v[1]), mesh.point(f.v[2]), p)];
  return sides;
}

}  // namespace

TEST_CASE("vertex smoothing moves a vertex of a sphere on the sphere, the boundary unfolded", "[core3d][sliver][smoothing]") {
  evomesh_test::FloatingPointTrap trap;
  const SolidDomain sib = builtin_domain("sphere-in-box");
  MesherOptions options(0.1);
  options.enrich = false;  // the initial O-grid mesh, rho set
  TetMesh mesh = mesh_domain(sib, options);
  const SurfaceShape sphere = mesh.surface(4);
  REQUIRE(sphere.kind == SurfaceKind::Sphere);
  const std::map<Orientation, int> sides = sides_seen(mesh, 4, sphere.point);
  REQUIRE(sides.size() == 1);  // every face of the sphere sees its centre on one side (outward: the centre is outside the domain)
  // A sphere vertex moved on the sphere a third of the way to a neighbour on it.
  int v = -1, w = -1;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == 4) {
      v = f.v[0];
      w = f.v[1];
      break;
    }
  REQUIRE(v >= 0);
  const Point3 p = mesh.point(v), q = mesh.point(w);
  mesh.set_point(v, project_to_surface(sphere, {p[0] + (q[0] - p[0]) / 3, p[1] + (q[1] - p[1]) / 3, p[2] + (q[2] - p[2]) / 3}));
  require_valid(mesh);
  const double volume = total_volume(mesh);

  const VertexSmoothing plan = can_smooth_vertex(mesh, v);
  REQUIRE(plan.refusal == Refusal::None);
  CHECK(plan.on_boundary);
  CHECK(plan.old_quality == Approx(star_worst_score(mesh, v)).margin(1e-9));
  CHECK(plan.new_quality > plan.old_quality + 5);
  CHECK(std::abs(surface_distance(sphere, plan.point)) <= 1e-15);  // on the sphere, to rounding
  smooth_vertex(mesh, v);
  require_valid(mesh);
  CHECK(mesh.point(v) == plan.point);
  CHECK(star_worst_score(mesh, v) == Approx(plan.new_quality).margin(1e-9));
  CHECK(sides_seen(mesh, 4, sphere.point) == sides);  // no face of the sphere folded over
  CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-3));  // the chordal polyhedron changes a little

  // Refused (Boundary): with move_curved_boundary off, on a tag without an exact shape (faces not
  // coplanar), off the sphere.
  mesh.set_point(v, project_to_surface(sphere, {p[0] + (q[0] - p[0]) / 3, p[1] + (q[1] - p[1]) / 3, p[2] + (q[2] - p[2]) / 3}));
  SmoothingOptions flat_only;
  flat_only.move_curved_boundary = false;
  CHECK(can_smooth_vertex(mesh, v, flat_only).refusal == Refusal::Boundary);
  CHECK(can_smooth_vertex(mesh, v).refusal == Refusal::None);
  const Point3 on = mesh.point(v);
  const double lift = 1 + 1e-6;
  mesh.set_point(v, {sphere.point[0] + lift * (on[0] - sphere.point[0]), sphere.point[1] + lift * (on[1] - sphere.point[1]), sphere.point[2] + lift * (on[2] - sphere.point[2])});
  require_valid(mesh);
  CHECK(can_smooth_vertex(mesh, v).refusal == Refusal::Boundary);
  mesh.set_point(v, on);
  mesh.set_surface(4, SurfaceShape{});
  CHECK(can_smooth_vertex(mesh, v).refusal == Refusal::Boundary);
}

// ------------------------------------------------------------------------------------------------
// The SliverRemover on meshes with slivers
// ------------------------------------------------------------------------------------------------

namespace {

struct SliverRun {
  DihedralStats before, after;
  std::size_t n_smoothings = 0;
  std::string report;  // the statistics and the remover's counts, for the caller's INFO
};

SliverRun remove_slivers_checked(const std::string& label, TetMesh& mesh, std::size_t full_every, const SliverRemovalOptions& options = {}) {
  SliverRun run;
  run.before = dihedral_stats(mesh);
  const double volume = total_volume(mesh);
  OperationCounter counter;
  SliverRemover remover(mesh, options, &counter);
  const std::size_t steps = run_checked(remover, mesh, full_every);
  run.after = dihedral_stats(mesh);
  run.report = label + ": before " + describe(run.before) + "; after (" + describe(remover) + "): " + describe(run.after);
  INFO(run.report);
  run.n_smoothings = remover.n_smoothings();
  CHECK(total_volume(mesh) == Approx(volume).epsilon(1e-12));
  // One event per step, applied or refused.
  std::size_t events = 0;
  for (const OperationKind kind : {OperationKind::Swap, OperationKind::Insertion, OperationKind::Smooth})
    events += counter.applied(kind) + counter.refused(kind);
  CHECK(events == steps);
  CHECK(counter.applied(OperationKind::Swap) == remover.n_edge_removals() + remover.n_boundary_swaps() + remover.n_face_swaps());
  CHECK(counter.applied(OperationKind::Insertion) == remover.n_insertions());
  CHECK(counter.applied(OperationKind::Smooth) == remover.n_smoothings());
  return run;
}

// The unit box refined to a uniform rho by the Enricher without its sliver removal (timed apart from
// the removal by bench_evomesh sliver-removal, bench/README.md).
// The box refined by the circumradius alone (size_edge_factor 0, the enrichment's rule before the
// long-edge test), without the Delaunay guard (delaunay_guard 0: circumcenters near a vertex of
// their constrained cavity inserted too) and without smoothing to rho: more slivers than the default makes, which is what these
// tests need (at rho 0.05 the default refinement leaves 7.1 degrees to swaps and insertion alone, no
// smoothing needed; with the guard too, 9.7).
TetMesh refined_box(double rho) {
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, rho);
  EnrichmentOptions options;
  options.size_edge_factor = 0;
  options.delaunay_guard = 0;
  options.smooth_to_rho = false;
  options.remove_slivers = false;
  Enricher enricher(mesh, options);
  enricher.run();
  require_valid(mesh);
  return mesh;
}

void refine_box_and_remove(double rho) {
  TetMesh mesh = refined_box(rho);
  std::ostringstream label;
  label << "box rho " << rho;
  const SliverRun run = remove_slivers_checked(label.str(), mesh, 0);
  INFO(run.report);
  CHECK(run.before.under_5 > 0);
  CHECK(run.after.min_deg >= 5.0);
  CHECK(run.after.max_deg <= 170.0);
  CHECK(run.after.under_10 < run.before.under_10);
}

// The n x n x n Kuhn box with every vertex moved at random (seed): interior ones up to 0.45 h in
// each coordinate, boundary ones within their side (a coordinate on a side is kept exactly); a move
// that would invert a tetrahedron is halved until it does not. rho = h.
TetMesh perturbed_kuhn_box(int n, std::uint64_t seed) {
  const double h = 1.0 / n;
  TetMesh mesh = unit_box(n);
  set_uniform_density(mesh, h);
  std::mt19937_64 rng(seed);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3 p = mesh.point(v);
    Point3 d{0, 0, 0};
    for (int c = 0; c < 3; ++c)
      if (p[at(c)] != 0.0 && p[at(c)] != 1.0) d[at(c)] = uniform(rng, -0.45, 0.45) * h;
    for (int halvings = 0; halvings < 8; ++halvings) {
      mesh.set_point(v, {p[0] + d[0], p[1] + d[1], p[2] + d[2]});
      bool positive = true;
      for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()) && positive; ++t) {
        const auto& tv = mesh.tet(t);
        if (std::find(tv.begin(), tv.end(), v) == tv.end()) continue;
        const auto x = mesh.tet_points(t);
        positive = orient3d(x[0], x[1], x[2], x[3]) == Orientation::Positive;
      }
      if (positive) break;
      d = {0.5 * d[0], 0.5 * d[1], 0.5 * d[2]};
      mesh.set_point(v, p);
    }
  }
  require_valid(mesh);
  return mesh;
}

}  // namespace

TEST_CASE("sliver removal: the box refined at rho 0.1 ends within 5-170 degrees", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  refine_box_and_remove(0.1);
}
TEST_CASE("sliver removal: the box refined at rho 0.07 ends within 5-170 degrees", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  refine_box_and_remove(0.07);
}

TEST_CASE("sliver removal: the box refined at rho 0.05 ends within 5-170 degrees, which needs smoothing", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh refined = refined_box(0.05);
  // Swaps and insertion alone stop short of the bound here; vertex smoothing reaches it.
  TetMesh without = refined;
  SliverRemovalOptions swaps_and_insertion;
  swaps_and_insertion.smooth_vertices = false;
  const SliverRun partial = remove_slivers_checked("box rho 0.05 without smoothing", without, 0, swaps_and_insertion);
  INFO(partial.report);
  CHECK(partial.after.min_deg < 5.0);
  TetMesh mesh = refined;
  const SliverRun run = remove_slivers_checked("box rho 0.05", mesh, 0);
  INFO(run.report);
  CHECK(run.before.under_5 > 0);
  CHECK(run.n_smoothings > 0);
  CHECK(run.after.min_deg >= 5.0);
  CHECK(run.after.max_deg <= 170.0);
  CHECK(run.after.under_10 < partial.after.under_10);
}

TEST_CASE("sliver removal: perturbed Kuhn boxes end within 5-170 degrees", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    TetMesh mesh = perturbed_kuhn_box(6, seed);
    const SliverRun run = remove_slivers_checked("perturbed 6x6x6 Kuhn box, seed " + std::to_string(seed), mesh, 50);
    INFO(run.report);
    CHECK(run.before.under_5 > 0);
    CHECK(run.after.min_deg >= 5.0);
    CHECK(run.after.max_deg <= 170.0);
  }
}

TEST_CASE("SliverRemover: stepping and running give the same mesh", "[core3d][sliver]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh a = perturbed_kuhn_box(4, 9), b = perturbed_kuhn_box(4, 9);
  SliverRemover run_remover(a);
  run_remover.run();
  SliverRemover step_remover(b);
  std::size_t steps = 0;
  while (step_remover.step() != StepStatus::Done) ++steps;
  CHECK(steps > 0);
  CHECK(evomesh_test::mesh_difference(a, b) == "");
  CHECK(run_remover.n_smoothings() == step_remover.n_smoothings());
  CHECK(run_remover.n_edge_removals() + run_remover.n_boundary_swaps() + run_remover.n_face_swaps() + run_remover.n_insertions() > 0);
  CHECK(step_remover.step() == StepStatus::Done);  // and it stays done
}

TEST_CASE("sliver removal: Gmsh Delaunay meshes of a box and a cylinder end within 5-170 degrees", "[core3d][sliver][gmsh]") {
  evomesh_test::FloatingPointTrap trap;
  // Made by tests/data/core3d/*.geo with Gmsh 4.8 (default Delaunay, optimizer off): the box as
  // Msh 4.1 (flat sides), the cylinder as Msh 2.2 (a curved wall, where no boundary vertex moves and
  // no 2-2 swap applies).
  for (const char* name : {"box_slivers.msh", "cylinder_slivers.msh"}) {
    INFO(name);
    std::vector<std::string> warnings;
    const MeshData data = read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/" + name, warnings);
    TetMesh mesh = TetMesh::from_data(data, warnings);
    CHECK(warnings.empty());
    require_valid(mesh);
    compute_boundary_density(mesh);
    const std::size_t n_boundary_faces = mesh.n_boundary_faces();
    const SliverRun run = remove_slivers_checked(name, mesh, 1);
    INFO(run.report);
    CHECK(run.before.under_5 > 0);
    CHECK(run.after.min_deg >= 5.0);
    CHECK(run.after.max_deg <= 170.0);
    CHECK(run.after.under_10 == 0);
    CHECK(mesh.n_boundary_faces() == n_boundary_faces);
  }
}

namespace {

// Records the stable ids of the vertices that applied Smooth events moved.
struct SmoothRecorder : OperationObserver {
  std::vector<std::int64_t> moved;
  OperationCounter counter;
  void on_operation(const OperationEvent& event) override {
    counter.on_operation(event);
    if (event.kind == OperationKind::Smooth && event.applied()) moved.push_back(event.vertices[0]);
  }
};

// The vertices of the boundary faces of tag `tag`.
std::set<int> tag_vertices(const TetMesh& mesh, int tag) {
  std::set<int> vertices;
  for (const BoundaryFace& f : mesh.boundary_faces())
    if (f.tag == tag) vertices.insert(f.v.begin(), f.v.end());
  return vertices;
}

}  // namespace

TEST_CASE("sliver removal: sphere-in-box near the sphere at H 0.05 ends within 5-170 degrees, with moves on the sphere",
          "[core3d][sliver][sphere]") {
  evomesh_test::FloatingPointTrap trap;
  // Regression: the full domain at H 0.05 kept one tetrahedron of 3.36-176.2 degrees, four sphere
  // vertices nearly on one circle with two faces on the sphere, which no swap or insertion removes
  // and which only a move of a sphere vertex on the sphere fixes. The box is cut at x = 1.5 (the
  // sphere's cube is [0.25, 1.25]): the same near field in a third of the tetrahedra (about 368000).
  SolidDomain sib = builtin_domain("sphere-in-box");
  sib.hi[0] = 1.5;
  sib.patches[1].shape.point = sib.hi;  // the outflow plane x = 1.5
  sib.surfaces[2] = sib.patches[1].shape;
  // (Its refinement and sliver removal are timed by bench_evomesh sliver-removal --domain sphere-in-box
  // --size 0.05 --x1 1.5, bench/README.md.)
  MesherOptions options(0.05);
  options.enrichment.remove_slivers = false;
  options.enrichment.size_edge_factor = 0;  // the circumradius alone, no Delaunay guard, and the
  options.enrichment.delaunay_guard = 0;     // sphere's finer grid of before: the regression's mesh
  options.enrichment.smooth_to_rho = false;
  options.sphere_edge_factor = 1.15;
  TetMesh mesh = mesh_domain(sib, options);
  const SurfaceShape sphere = mesh.surface(4);
  REQUIRE(sphere.kind == SurfaceKind::Sphere);
  const std::set<int> on_sphere = tag_vertices(mesh, 4);
  std::map<int, Point3> sphere_points;
  for (const int v : on_sphere) sphere_points[v] = mesh.point(v);
  const std::map<Orientation, int> sides = sides_seen(mesh, 4, sphere.point);
  REQUIRE(sides.size() == 1);

  const DihedralStats before = dihedral_stats(mesh);
  SmoothRecorder recorder;
  SliverRemover remover(mesh, {}, &recorder);
  const std::size_t steps = run_checked(remover, mesh, 0);
  const DihedralStats after = dihedral_stats(mesh);
  INFO("before " << describe(before) << "; after (" << describe(remover) << "): " << describe(after));
  CHECK(before.under_5 > 0);
  CHECK(after.min_deg >= 5.0);
  CHECK(after.max_deg <= 170.0);
  CHECK(after.under_10 < before.under_10 / 100);
  CHECK(remover.n_passes() >= 2);  // the first pass changed the mesh: its bad tetrahedra were queued again

  // One event per step; smoothing moved vertices of the sphere, on it. (Boundary splits put their
  // points at chord midpoints, up to 0.0015 off the sphere here: those stay where they are.)
  std::size_t events = 0;
  for (const OperationKind kind : {OperationKind::Swap, OperationKind::Insertion, OperationKind::Smooth})
    events += recorder.counter.applied(kind) + recorder.counter.refused(kind);
  CHECK(events == steps);
  const std::set<std::int64_t> moved_ids(recorder.moved.begin(), recorder.moved.end());
  std::size_t sphere_moves = 0;  // distinct sphere vertices smoothed
  for (const int v : on_sphere) sphere_moves += moved_ids.count(mesh.id(v));
  CHECK(sphere_moves > 0);
  CHECK(tag_vertices(mesh, 4) == on_sphere);  // the sphere has the same vertices: swaps and insertions stay off it
  std::size_t moved = 0;
  double off = 0;
  for (const int v : on_sphere) {
    if (mesh.point(v) == sphere_points[v]) continue;
    ++moved;
    off = std::max(off, std::abs(surface_distance(sphere, mesh.point(v))));
  }
  CHECK(moved == sphere_moves);
  CHECK(off <= 1e-15);
  CHECK(sides_seen(mesh, 4, sphere.point) == sides);
}

TEST_CASE("smoothing on the exact wall of the Gmsh cylinder: vertices move on the cylinder", "[core3d][sliver][gmsh]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/cylinder_slivers.msh", warnings), warnings);
  compute_boundary_density(mesh);
  const SurfaceShape wall = SurfaceShape::cylinder({0, 0, 0}, {0, 0, 1}, 0.5);  // tests/data/core3d/cylinder_slivers.geo
  mesh.set_surface(1, wall);
  // Every wall face sees the axis point at its centroid's height on one side (the axis is inside).
  auto wall_sides = [&]() {
    std::map<Orientation, int> sides;
    for (const BoundaryFace& f : mesh.boundary_faces()) {
      if (f.tag != 1) continue;
      const double z = (mesh.point(f.v[0])[2] + mesh.point(f.v[1])[2] + mesh.point(f.v[2])[2]) / 3;
      ++sides[orient3d(mesh.point(f.v[0]), mesh.point(f.v[1]), mesh.point(f.v[2]), {0, 0, z})];
    }
    return sides;
  };
  const std::map<Orientation, int> sides = wall_sides();
  REQUIRE(sides.size() == 1);
  const std::set<int> on_wall = tag_vertices(mesh, 1);
  {
    // A wall vertex off the rims moved on the cylinder a third of the way to a wall neighbour: the
    // smoother brings it back up, on the cylinder.
    const std::set<int> rims = [&] {
      std::set<int> r = tag_vertices(mesh, 2), bottom = tag_vertices(mesh, 3);
      r.insert(bottom.begin(), bottom.end());
      return r;
    }();
    int v = -1, w = -1;
    for (const BoundaryFace& f : mesh.boundary_faces())
      if (f.tag == 1 && !rims.count(f.v[0]) && !rims.count(f.v[1])) {
        v = f.v[0];
        w = f.v[1];
        break;
      }
    REQUIRE(v >= 0);
    REQUIRE(can_smooth_vertex(mesh, v, {}).refusal != Refusal::Boundary);  // a wall vertex may move
    const Point3 p = mesh.point(v), q = mesh.point(w);
    mesh.set_point(v, project_to_surface(wall, {p[0] + (q[0] - p[0]) / 3, p[1] + (q[1] - p[1]) / 3, p[2] + (q[2] - p[2]) / 3}));
    require_valid(mesh);
    const VertexSmoothing plan = can_smooth_vertex(mesh, v);
    REQUIRE(plan.refusal == Refusal::None);
    CHECK(plan.on_boundary);
    CHECK(plan.new_quality > plan.old_quality + 1);
    CHECK(std::abs(surface_distance(wall, plan.point)) <= 1e-15);
    smooth_vertex(mesh, v);
    require_valid(mesh);
    CHECK(wall_sides() == sides);
  }
  std::map<int, Point3> wall_points;
  for (const int v : on_wall) wall_points[v] = mesh.point(v);
  const SliverRun run = remove_slivers_checked("cylinder_slivers.msh with the exact wall", mesh, 1);
  INFO(run.report);
  CHECK(run.after.min_deg >= 5.0);
  CHECK(run.after.max_deg <= 170.0);
  CHECK(run.after.under_10 == 0);
  std::size_t moved = 0;
  double off = 0;
  for (const int v : on_wall) {
    if (mesh.point(v) == wall_points[v]) continue;
    ++moved;
    off = std::max(off, std::abs(surface_distance(wall, mesh.point(v))));
  }
  // The remover needs no smoothing on this mesh (none measured: its swaps and insertions suffice), so
  // no wall vertex moves here; the check holds any move it would make to the cylinder.
  INFO(moved << " wall vertices moved by the remover, farthest off the cylinder " << off);
  CHECK(off <= 1e-15);
  CHECK(wall_sides() == sides);
}

namespace {

// The sliver-removal attempts of a run (one event per attempt, applied or refused: stage "sliver")
// and the most tetrahedra the mesh had at any of them.
class SliverWork : public OperationObserver {
public:
  explicit SliverWork(const TetMesh& mesh) : mesh_(mesh) {}
  void on_operation(const OperationEvent& event) override {
    if (std::strcmp(event.stage, "sliver") != 0) return;
    ++attempts;
    if (event.kind == OperationKind::Smooth) ++smoothing_attempts;
    peak_tets = std::max(peak_tets, mesh_.n_tets());
  }
  std::size_t attempts = 0, smoothing_attempts = 0, peak_tets = 0;

private:
  const TetMesh& mesh_;
};

double mean_edge_length(const MeshData& data) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t e = 0; e < data.n_elements(); ++e)
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j) {
        const auto& a = data.points[static_cast<std::size_t>(data.elements[4 * e + i])];
        const auto& b = data.points[static_cast<std::size_t>(data.elements[4 * e + j])];
        sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        ++count;
      }
  return sum / static_cast<double>(count);
}

}  // namespace

// Issue 24, fuzz_structure's slow unit (tests/data/core3d/fuzz_slow_needle.msh): one needle
// tetrahedron at the scale of 1e-14 (its edges 2.5e-15 to 1.7e-13, dihedral angles 0.53-160.6),
// refined as the harness does (the refine pipeline at a uniform rho of 0.7 times the mean edge, the
// size guard at 20000 elements). The domain's own edge of 0.53 degrees leaves slivers no operator can
// remove, and swaps, insertions and moves undid each other's work: 10498 sliver-removal attempts
// (5721 smoothings, 26208 vertex searches) for 521 tetrahedra, 3.8 s in Release (14.6 s in the fuzz
// build). The work bound of a pass (SliverRemovalOptions::max_attempts_per_tet) ends it: 614
// attempts, 123 tetrahedra, the same 0.48 degrees. Sliver removal is scale-invariant: the enriched
// mesh scaled by 2^47 (exactly) sees the same operations.
TEST_CASE("issue 24: a needle tetrahedron at 1e-14 refined as fuzz_structure does has its sliver removal bounded by the tetrahedra",
          "[core3d][sliver][regression]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  const MeshData data = read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/fuzz_slow_needle.msh", warnings);
  const TetMesh built = TetMesh::from_data(data, warnings);
  REQUIRE(built.n_tets() == 1);
  REQUIRE(check_mesh(built, CheckOptions::input()).ok());
  const double rho = 0.7 * mean_edge_length(data);
  REQUIRE(rho == Approx(7.2457e-14).epsilon(1e-4));
  constexpr double kGuard = 20000;

  SliverRemovalOptions defaults;
  {
    TetMesh mesh = built;
    PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = rho;
    options.max_elements = kGuard;
    SliverWork work(mesh);
    Pipeline<TetMesh>(mesh, options, &work).run();
    const CheckReport report = check_mesh(mesh);
    INFO(report.to_string());
    CHECK(report.ok());
    CHECK(static_cast<double>(mesh.n_tets()) <= kGuard);
    const DihedralStats after = dihedral_stats(mesh);
    INFO(describe(after) << "; " << work.attempts << " sliver-removal attempts (" << work.smoothing_attempts << " ending in smoothing), at most "
                         << work.peak_tets << " tetrahedra");
    // The work bound: a pass makes at most max_attempts_per_tet attempts per tetrahedron plus
    // max_attempts, and there are at most max_passes of them; 12 per tetrahedron covers it (it was 20).
    CHECK(static_cast<double>(work.attempts) <=
          defaults.max_passes * (defaults.max_attempts_per_tet * static_cast<double>(work.peak_tets) + defaults.max_attempts));
    CHECK(work.attempts <= 12 * work.peak_tets);
  }
  {
    // The sliver-removal stage alone, at the file's scale and scaled by 2^47 (exact: every decision
    // the same, so every count the same), and its own counters.
    TetMesh mesh = built;
    PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = rho;
    options.max_elements = kGuard;
    options.stages = {PipelineStage::Rho, PipelineStage::Enrich};
    Pipeline<TetMesh>(mesh, options).run();
    TetMesh scaled = mesh;
    for (int v = 0; v < static_cast<int>(scaled.n_vertices()); ++v) {
      Point3 p = scaled.point(v);
      for (double& c : p) c = std::ldexp(c, 47);
      scaled.set_point(v, p);
      scaled.set_rho(v, std::ldexp(scaled.rho(v), 47));
    }
    SliverRemover small(mesh, options.swaps), unit(scaled, options.swaps);
    small.run();
    unit.run();
    require_valid(mesh);
    require_valid(scaled);
    INFO(describe(small) << "; " << small.n_attempts() << " attempts, " << small.n_smoothing_searches() << " vertex searches, "
                         << small.n_passes_cut() << " passes cut");
    CHECK(small.n_attempts() <= 12 * mesh.n_tets());
    CHECK(small.n_smoothing_searches() <= 4 * small.n_attempts());
    CHECK(unit.n_attempts() == small.n_attempts());
    CHECK(unit.n_smoothings() == small.n_smoothings());
    CHECK(unit.n_insertions() == small.n_insertions());
    CHECK(unit.n_edge_removals() == small.n_edge_removals());
    CHECK(scaled.n_tets() == mesh.n_tets());
  }
}
