// The 3D coarsening family: vertex deletion and compaction, the boundary classification, edge
// collapse and its rules, coarsening to rho, static adaptation (paper sections 2 and 4, eqs 1-4).
#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/coarsening.h"
#include "core3d/edge_collapse.h"
#include "core3d/edge_split.h"
#include "core3d/edge_swap.h"
#include "core3d/enrichment.h"
#include "core3d/face_swap.h"
#include "core3d/features.h"
#include "core3d/length_density.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"
#include "core3d/static_adaptation.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_insert.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {


double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1p-53; }

TetMesh unit_box(int n) {
  BoxOptions box;
  box.nx = box.ny = box.nz = n;
  return make_box_mesh(box);
}

void require_ok(const TetMesh& mesh) {
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
}

double total_volume(const TetMesh& mesh) {
  double v = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) {
      const auto x = mesh.tet_points(t);
      v += orient3d_value(x[0], x[1], x[2], x[3]) / 6;
    }
  return v;
}

int find_vertex(const TetMesh& mesh, const Point3& p) {
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (!mesh.is_vertex_deleted(v) && mesh.point(v) == p) return v;
  return -1;
}

// A live tetrahedron holding both u and v, and the local edge joining them in it.
std::pair<int, int> tet_edge(const TetMesh& mesh, int u, int v) {
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const int k = local_edge(mesh, t, u, v);
    if (k >= 0) return {t, k};
  }
  return {-1, -1};
}

std::set<std::pair<int, int>> mesh_edges(const TetMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto& tv = mesh.tet(t);
    for (int k = 0; k < 6; ++k) {
      const int a = tv[at(tet_edge_vertices[k][0])], b = tv[at(tet_edge_vertices[k][1])];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return edges;
}

double mean_edge_length(const TetMesh& mesh) {
  double sum = 0;
  const auto edges = mesh_edges(mesh);
  for (const auto& [a, b] : edges) {
    const Point3 &p = mesh.point(a), &q = mesh.point(b);
    sum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  }
  return sum / static_cast<double>(edges.size());
}

// The unit box's boundary faces lie exactly on its planes: tag 1 on x = 0, tag 2 on x = 1, tag 3 on
// y = 0, y = 1, z = 0 or z = 1 (all three vertices share that coordinate exactly).
bool on_box_plane(const TetMesh& mesh, const BoundaryFace& f) {
  const Point3 &a = mesh.point(f.v[0]), &b = mesh.point(f.v[1]), &c = mesh.point(f.v[2]);
  auto flat = [&](int axis, double value) { return a[at(axis)] == value && b[at(axis)] == value && c[at(axis)] == value; };
  if (f.tag == 1) return flat(0, 0.0);
  if (f.tag == 2) return flat(0, 1.0);
  return flat(1, 0.0) || flat(1, 1.0) || flat(2, 0.0) || flat(2, 1.0);
}

std::map<int, double> area_per_tag(const TetMesh& mesh) {
  std::map<int, double> area;
  for (const BoundaryFace& f : mesh.boundary_faces()) area[f.tag] += triangle_quality(mesh.point(f.v[0]), mesh.point(f.v[1]), mesh.point(f.v[2])).area;
  return area;
}

double linear(const Point3& p) { return 1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2]; }

// The box refined by the Enricher to a uniform rho (with sliver removal; smooth_to_rho false: the
// grid's vertices stay where the box put them, e.g. the centre of a side).
TetMesh refined_box(double rho, bool smooth_to_rho = true) {
  TetMesh mesh = unit_box(2);
  set_uniform_density(mesh, rho);
  EnrichmentOptions options;
  options.smooth_to_rho = smooth_to_rho;
  Enricher enricher(mesh, options);
  enricher.run();
  mesh.compact();
  return mesh;
}

// The neighbours of v (vertices sharing a tetrahedron with it).
std::set<int> neighbours_of(const TetMesh& mesh, int v) {
  std::vector<int> star;
  vertex_star(mesh, v, star);
  std::set<int> out;
  for (int t : star)
    for (int x : mesh.tet(t))
      if (x != v) out.insert(x);
  return out;
}

}  // namespace

// --- vertex deletion and compaction -------------------------------------------------------------

TEST_CASE("a collapse deletes a vertex, compaction removes it, to_data and mesh_info skip it", "[core3d][collapse][tet_mesh]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(4);
  set_uniform_density(mesh, 0.25);
  const int f = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, f, 0) = linear(mesh.point(v));
  BoundaryFeatures features(mesh);
  const int a = find_vertex(mesh, {0.5, 0.5, 0.5}), b = find_vertex(mesh, {0.75, 0.75, 0.5});
  REQUIRE(a >= 0);
  REQUIRE(b >= 0);
  const std::size_t n_vertices = mesh.n_vertices(), n_tets = mesh.n_tets();
  const auto [t, k] = tet_edge(mesh, a, b);
  REQUIRE(t >= 0);
  std::vector<int> ring;
  edge_star(mesh, t, k, ring);
  CollapsePlan plan;
  REQUIRE(plan_collapse(mesh, features, t, k, CollapseOptions{}, &plan) == Refusal::None);
  // Along a face diagonal of the Kuhn box either end would flatten tetrahedra: the midpoint is chosen.
  CHECK(plan.position == Point3{0.625, 0.625, 0.5});
  const std::int64_t removed_id = mesh.id(plan.removed), survivor_id = mesh.id(plan.survivor);
  std::vector<int> changed;
  const int survivor = collapse_edge(mesh, features, plan, &changed);
  CHECK(survivor == plan.survivor);
  CHECK(mesh.is_vertex_deleted(plan.removed));
  CHECK(mesh.n_vertices() == n_vertices);
  CHECK(mesh.n_live_vertices() == n_vertices - 1);
  CHECK(mesh.n_tets() == n_tets - ring.size());
  CHECK(mesh.field(survivor, f, 0) == Approx(linear(mesh.point(survivor))).epsilon(1e-15));
  {
    const CheckReport local = check_local(mesh, changed);
    INFO(local.to_string());
    REQUIRE(local.ok());
  }
  require_ok(mesh);
  CHECK(mesh_info(mesh).vertices == n_vertices - 1);
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-14));

  // to_data writes the live vertices only, numbered in order; the result builds a valid mesh.
  const MeshData data = mesh.to_data();
  CHECK(data.n_points() == n_vertices - 1);
  std::vector<std::string> warnings;
  const TetMesh rebuilt = TetMesh::from_data(data, warnings);
  require_ok(rebuilt);
  CHECK(rebuilt.n_tets() == mesh.n_tets());

  std::vector<int> vertex_old2new;
  const std::vector<int> old2new = mesh.compact(&vertex_old2new);
  CHECK(old2new.size() == n_tets);
  CHECK(vertex_old2new.size() == n_vertices);
  CHECK(vertex_old2new[at(plan.removed)] == -1);
  CHECK(mesh.n_vertices() == n_vertices - 1);
  CHECK(mesh.n_live_vertices() == n_vertices - 1);
  CHECK(mesh.n_tet_slots() == mesh.n_tets());
  require_ok(mesh);
  const int moved = vertex_old2new[at(survivor)];
  CHECK(mesh.id(moved) == survivor_id);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    CHECK(mesh.id(v) != removed_id);
    CHECK(mesh.field(v, f, 0) == Approx(linear(mesh.point(v))).epsilon(1e-15));
    const int seed = mesh.vertex_tet(v);
    REQUIRE(seed >= 0);
    CHECK(std::count(mesh.tet(seed).begin(), mesh.tet(seed).end(), v) == 1);
  }
  // The live vertices kept their order and the seeds their tetrahedra.
  for (std::size_t v = 1; v < n_vertices; ++v)
    if (vertex_old2new[v] >= 0 && vertex_old2new[v - 1] >= 0) CHECK(vertex_old2new[v] == vertex_old2new[v - 1] + 1);
}

// --- the boundary classification --------------------------------------------------------------

TEST_CASE("features of the box: 12 feature edges, 8 corners, feature vertices on its edges", "[core3d][features]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh mesh = unit_box(3);
  const BoundaryFeatures features(mesh);
  CHECK(features.count(VertexKind::Corner) == 8);
  CHECK(features.count(VertexKind::Feature) == 12 * 2);
  CHECK(features.count(VertexKind::Surface) == 6 * 4);
  CHECK(features.count(VertexKind::Interior) == 8);
  CHECK(features.n_feature_edges() == 12 * 3);
  CHECK(features.kind(find_vertex(mesh, {0, 0, 0})) == VertexKind::Corner);
  CHECK(features.kind(find_vertex(mesh, {1.0 / 3, 0, 0})) == VertexKind::Feature);
  CHECK(features.kind(find_vertex(mesh, {1.0 / 3, 1.0 / 3, 0})) == VertexKind::Surface);
  CHECK(features.kind(find_vertex(mesh, {1.0 / 3, 1.0 / 3, 1.0 / 3})) == VertexKind::Interior);
  CHECK(features.n_feature_edges(find_vertex(mesh, {0, 0, 0})) == 3);
  CHECK(features.is_feature_edge(find_vertex(mesh, {0, 0, 0}), find_vertex(mesh, {1.0 / 3, 0, 0})));
  CHECK_FALSE(features.is_feature_edge(find_vertex(mesh, {1.0 / 3, 0, 0}), find_vertex(mesh, {1.0 / 3, 1.0 / 3, 0})));

  // Above 90 degrees only tag changes make features: the two square loops where the sides x = 0 and
  // x = 1 (tags 1, 2) meet the walls (tag 3); no corner (two tags meet at each cube corner).
  FeatureOptions blunt;
  blunt.feature_angle_deg = 100.0;
  const BoundaryFeatures by_tags(mesh, blunt);
  CHECK(by_tags.count(VertexKind::Corner) == 0);
  CHECK(by_tags.count(VertexKind::Feature) == 2 * 12);
  CHECK(by_tags.n_feature_edges() == 2 * 12);
  CHECK(by_tags.kind(find_vertex(mesh, {1.0 / 3, 0, 0})) == VertexKind::Surface);  // on an edge of the walls

  // Three tags meeting make a corner even without any angle: the z = 0 side retagged 4.
  MeshData data = make_box_data(BoxOptions{0, 0, 0, 1, 1, 1, 3, 3, 3});
  for (std::size_t f = 0; f < data.n_facets(); ++f) {
    bool bottom = true;
    for (int i = 0; i < 3; ++i) bottom = bottom && data.points[at(data.facets[3 * f + at(i)])][2] == 0.0;
    if (bottom && data.facet_tags[f] == 3) data.facet_tags[f] = 4;
  }
  std::vector<std::string> warnings;
  const TetMesh retagged = TetMesh::from_data(data, warnings);
  const BoundaryFeatures three_tags(retagged, blunt);
  CHECK(three_tags.count(VertexKind::Corner) == 4);  // (0|1, 0|1, 0): tags 1 or 2, 3 and 4
  CHECK(three_tags.kind(find_vertex(retagged, {0, 0, 0})) == VertexKind::Corner);
  CHECK(three_tags.kind(find_vertex(retagged, {0, 0, 1})) == VertexKind::Feature);
}

// --- the rules of the collapse, one configuration each ------------------------------------------

TEST_CASE("collapse rules: corners stay, feature and surface vertices move only along the boundary", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh mesh = unit_box(2);
  const BoundaryFeatures features(mesh);
  const CollapseOptions options;
  const int corner = find_vertex(mesh, {0, 0, 0});
  const int feature = find_vertex(mesh, {0.5, 0, 0});        // on the cube edge y = z = 0
  const int surface = find_vertex(mesh, {0.5, 0.5, 0});      // the centre of the side z = 0
  const int interior = find_vertex(mesh, {0.5, 0.5, 0.5});   // the only interior vertex
  const int x1_centre = find_vertex(mesh, {1, 0.5, 0.5});    // the centre of the side x = 1
  REQUIRE(features.kind(corner) == VertexKind::Corner);
  REQUIRE(features.kind(feature) == VertexKind::Feature);
  REQUIRE(features.kind(surface) == VertexKind::Surface);
  REQUIRE(features.kind(interior) == VertexKind::Interior);
  REQUIRE(tet_edge(mesh, corner, feature).first >= 0);
  REQUIRE(tet_edge(mesh, feature, surface).first >= 0);
  REQUIRE(tet_edge(mesh, surface, interior).first >= 0);
  REQUIRE(tet_edge(mesh, feature, x1_centre).first >= 0);

  // A corner never goes.
  CHECK(can_collapse_edge(mesh, features, corner, feature, mesh.point(feature), options) == Refusal::Boundary);
  // A boundary vertex never moves: not to a midpoint, not as a survivor.
  const Point3 mid = {0.25, 0, 0};
  CHECK(can_collapse_edge(mesh, features, feature, corner, mid, options) == Refusal::Boundary);
  CHECK(can_collapse_edge(mesh, features, interior, surface, {0.5, 0.5, 0.25}, options) == Refusal::Boundary);
  // A feature vertex goes only along its feature edge: the edge to the side's centre is a boundary
  // edge, not a feature edge.
  CHECK(can_collapse_edge(mesh, features, feature, surface, mesh.point(surface), options) == Refusal::Boundary);
  // A surface vertex goes only along a boundary edge: not into the interior.
  CHECK(can_collapse_edge(mesh, features, surface, interior, mesh.point(interior), options) == Refusal::Boundary);
  // An interior edge joining two boundary vertices (the cell diagonal from the cube edge to the
  // centre of the side x = 1) would pinch the domain.
  CHECK(can_collapse_edge(mesh, features, feature, x1_centre, mesh.point(x1_centre), options) == Refusal::Boundary);
  CHECK(can_collapse_edge(mesh, features, x1_centre, feature, mesh.point(feature), options) == Refusal::Boundary);
  // Two vertices that share no edge.
  REQUIRE(tet_edge(mesh, interior, find_vertex(mesh, {1, 0, 0})).first < 0);
  CHECK(can_collapse_edge(mesh, features, interior, find_vertex(mesh, {1, 0, 0}), {1, 0, 0}, options) == Refusal::Topology);
  // The allowed moves pass the rules: a feature vertex onto the corner along its feature edge, a
  // surface vertex along a boundary edge of its side, an interior vertex onto a boundary vertex.
  // (In this coarse Kuhn box they flatten a tetrahedron: the refusal is geometric, not a rule.)
  CHECK(can_collapse_edge(mesh, features, feature, corner, mesh.point(corner), options) != Refusal::Boundary);
  CHECK(can_collapse_edge(mesh, features, surface, feature, mesh.point(feature), options) != Refusal::Boundary);
  CHECK(can_collapse_edge(mesh, features, interior, surface, mesh.point(surface), options) != Refusal::Boundary);
}

TEST_CASE("collapse rules: a feature vertex slides along its feature, a surface vertex on its side", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(0.3);
  require_ok(mesh);
  BoundaryFeatures features(mesh);
  const CollapseOptions options;
  std::size_t feature_done = 0, surface_done = 0, interior_to_boundary = 0;
  // Try every boundary edge of a feature or surface vertex; each applied collapse keeps the mesh
  // valid, the feature lines straight and the sides flat.
  for (int round = 0; round < 3; ++round) {
    for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
      const BoundaryFace bf = mesh.boundary_face(f);
      for (int i = 0; i < 3; ++i) {
        const int v0 = bf.v[at(i)], v1 = bf.v[at((i + 1) % 3)];
        const VertexKind kind = features.kind(v0);
        if (kind == VertexKind::Corner) continue;
        CollapseQuality q;
        const Refusal why = can_collapse_edge(mesh, features, v0, v1, mesh.point(v1), options, &q);
        if (kind == VertexKind::Feature && !features.is_feature_edge(v0, v1)) {
          CHECK(why == Refusal::Boundary);
          continue;
        }
        if (why != Refusal::None) continue;
        CHECK(q.min_dihedral_deg > 0.0);
        const std::int64_t survivor_id = mesh.id(v1);
        const Point3 before = mesh.point(v1);
        std::vector<int> changed;
        collapse_edge(mesh, features, CollapsePlan{v0, v1, mesh.point(v1), q}, &changed);
        CHECK(mesh.id(v1) == survivor_id);
        CHECK(mesh.point(v1) == before);
        const CheckReport local = check_local(mesh, changed);
        INFO(local.to_string());
        REQUIRE(local.ok());
        (kind == VertexKind::Feature ? feature_done : surface_done) += 1;
        break;  // the face changed
      }
    }
  }
  // Interior vertices onto boundary vertices (which stay).
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int k = 0; k < 6 && !mesh.is_deleted(t); ++k) {
      const int a = mesh.tet(t)[at(tet_edge_vertices[k][0])], b = mesh.tet(t)[at(tet_edge_vertices[k][1])];
      if (features.kind(a) != VertexKind::Interior || features.kind(b) == VertexKind::Interior) continue;
      if (can_collapse_edge(mesh, features, a, b, mesh.point(b), options) != Refusal::None) continue;
      std::vector<int> changed;
      collapse_edge(mesh, features, CollapsePlan{a, b, mesh.point(b), {}}, &changed);
      REQUIRE(check_local(mesh, changed).ok());
      ++interior_to_boundary;
    }
  }
  INFO("feature collapses " << feature_done << ", surface collapses " << surface_done << ", interior onto boundary " << interior_to_boundary);
  CHECK(feature_done > 10);
  CHECK(surface_done > 40);
  CHECK(interior_to_boundary > 10);
  require_ok(mesh);
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-12));
  for (const BoundaryFace& bf : mesh.boundary_faces()) CHECK(on_box_plane(mesh, bf));
  // Every feature vertex still lies on a cube edge (two coordinates in {0, 1}); the corners are kept.
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (mesh.is_vertex_deleted(v) || features.kind(v) != VertexKind::Feature) continue;
    int on = 0;
    for (double c : mesh.point(v)) on += c == 0.0 || c == 1.0;
    CHECK(on == 2);
  }
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0}) CHECK(find_vertex(mesh, {x, y, z}) >= 0);
  // The kept classification agrees with a fresh one.
  const BoundaryFeatures fresh(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (!mesh.is_vertex_deleted(v)) CHECK(fresh.kind(v) == features.kind(v));
  CHECK(fresh.n_feature_edges() == features.n_feature_edges());
}

TEST_CASE("a collapse that would flatten or invert a tetrahedron is refused", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  // In the Kuhn box, moving the centre onto its neighbour across a face diagonal (or that neighbour
  // onto the centre) makes four tetrahedra of its star flat; beyond the neighbour, they invert. The
  // midpoint is valid.
  const TetMesh mesh = unit_box(4);
  const BoundaryFeatures features(mesh);
  const int a = find_vertex(mesh, {0.5, 0.5, 0.5}), b = find_vertex(mesh, {0.75, 0.75, 0.5});
  REQUIRE(tet_edge(mesh, a, b).first >= 0);
  CollapseOptions options;
  CHECK(can_collapse_edge(mesh, features, a, b, mesh.point(b), options) == Refusal::Inversion);
  CHECK(can_collapse_edge(mesh, features, b, a, mesh.point(a), options) == Refusal::Inversion);
  CHECK(can_collapse_edge(mesh, features, a, b, {0.875, 0.875, 0.5}, options) == Refusal::Inversion);
  std::size_t flat = 0;
  std::vector<int> star;
  vertex_star(mesh, a, star);
  for (int t : star) {
    auto x = mesh.tet_points(t);
    const auto& tv = mesh.tet(t);
    if (std::count(tv.begin(), tv.end(), b)) continue;
    x[at(static_cast<int>(std::find(tv.begin(), tv.end(), a) - tv.begin()))] = mesh.point(b);
    flat += orient3d(x[0], x[1], x[2], x[3]) == Orientation::Zero;
  }
  CHECK(flat == 4);
  CollapseQuality q;
  CHECK(can_collapse_edge(mesh, features, a, b, {0.625, 0.625, 0.5}, options, &q) == Refusal::None);
  CHECK(q.min_dihedral_deg > 0.0);
}

TEST_CASE("the quality bound refuses a collapse that makes its tetrahedra worse than the bound", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh mesh = unit_box(4);
  const BoundaryFeatures features(mesh);
  const int a = find_vertex(mesh, {0.5, 0.5, 0.5}), b = find_vertex(mesh, {0.75, 0.5, 0.5});
  const Point3 mid = {0.625, 0.5, 0.5};
  CollapseQuality q;
  REQUIRE(can_collapse_edge(mesh, features, a, b, mid, CollapseOptions{}, &q) == Refusal::None);
  // The stretched tetrahedra are worse than the Kuhn ones on both counts.
  const auto kuhn_points = mesh.tet_points(0);
  const TetrahedronQuality kuhn = tetrahedron_quality(kuhn_points[0], kuhn_points[1], kuhn_points[2], kuhn_points[3]);
  INFO("Kuhn: min dihedral " << kuhn.min_dihedral_deg << ", R/r " << kuhn.radius_ratio << "; after the midpoint collapse: min dihedral "
                             << q.min_dihedral_deg << ", max R/r " << q.max_radius_ratio);
  REQUIRE(q.min_dihedral_deg < kuhn.min_dihedral_deg);
  REQUIRE(q.max_radius_ratio > kuhn.radius_ratio);
  CollapseOptions strict;
  strict.min_dihedral_deg = q.min_dihedral_deg + 1.0;
  CHECK(can_collapse_edge(mesh, features, a, b, mid, strict) == Refusal::Quality);
  strict = CollapseOptions{};
  strict.max_radius_ratio = q.max_radius_ratio - 0.1;
  CHECK(can_collapse_edge(mesh, features, a, b, mid, strict) == Refusal::Quality);
  // Just at the measured values the collapse passes.
  strict = CollapseOptions{};
  strict.min_dihedral_deg = q.min_dihedral_deg;
  strict.max_radius_ratio = q.max_radius_ratio;
  CHECK(can_collapse_edge(mesh, features, a, b, mid, strict) == Refusal::None);
  // plan_collapse reports the refusal when no candidate passes.
  CollapsePlan plan;
  strict.min_dihedral_deg = 80.0;
  const auto [t, k] = tet_edge(mesh, a, b);
  CHECK(plan_collapse(mesh, features, t, k, strict, &plan) == Refusal::Quality);  // both ends and the midpoint
}

TEST_CASE("the surface deviation bound: normals turn and the removed vertex's distance", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  // The side z = 1 of a refined box bent into a bump z = 1 + h sin(pi x) sin(pi y): a surface vertex
  // of the bump collapsing along it moves the surface. The side's centre stays a vertex, the crest.
  TetMesh mesh = refined_box(0.3, false);
  TetMesh flat = mesh;
  const double h = 0.2;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    Point3 p = mesh.point(v);
    p[2] *= 1.0 + h * std::sin(M_PI * p[0]) * std::sin(M_PI * p[1]);  // the interior follows, the other sides stay flat
    mesh.set_point(v, p);
  }
  require_ok(mesh);
  FeatureOptions smooth;
  smooth.feature_angle_deg = 60.0;  // the bump bends by less: no feature on it
  const BoundaryFeatures features(mesh, smooth), flat_features(flat, smooth);
  CollapseOptions loose;
  loose.max_normal_turn_deg = 180.0;
  loose.hausdorff_ratio = std::numeric_limits<double>::infinity();
  CollapseOptions no_turn = loose, no_distance = loose;
  no_turn.max_normal_turn_deg = 0.5;
  no_distance.hausdorff_ratio = 1e-3;
  CollapseOptions exact;  // zero turn and (almost) zero distance
  exact.max_normal_turn_deg = 0.0;
  exact.hausdorff_ratio = 1e-9;
  std::size_t tried = 0, turned = 0, crest = 0, distant = 0, flat_kept = 0;
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()) * 3; ++f) {
    const BoundaryFace& bf = mesh.boundary_face(f / 3);
    const int v0 = bf.v[at(f % 3)], v1 = bf.v[at((f + 1) % 3)];
    if (bf.tag != 3 || mesh.point(v0)[2] <= 1.0 || mesh.point(v1)[2] <= 1.0) continue;
    if (features.kind(v0) != VertexKind::Surface) continue;
    // Where the bump is curved (near the side's edges it is nearly flat: sin(pi x) sin(pi y) has no
    // curvature there).
    const Point3& x0 = mesh.point(v0);
    if (x0[0] < 0.25 || x0[0] > 0.75 || x0[1] < 0.25 || x0[1] > 0.75) continue;
    const Refusal loose_why = can_collapse_edge(mesh, features, v0, v1, mesh.point(v1), loose);
    if (loose_why != Refusal::None) continue;
    ++tried;
    turned += can_collapse_edge(mesh, features, v0, v1, mesh.point(v1), no_turn) == Refusal::Boundary;
    // The crest: every neighbour lies lower, so the removed vertex is far above any new face.
    if (x0[0] == 0.5 && x0[1] == 0.5) {
      ++crest;
      distant += can_collapse_edge(mesh, features, v0, v1, mesh.point(v1), no_distance) == Refusal::Boundary;
    }
    // The same collapse on the flat box passes the zero bounds (when its geometry allows it).
    if (can_collapse_edge(flat, flat_features, v0, v1, flat.point(v1), loose) == Refusal::None) {
      CHECK(can_collapse_edge(flat, flat_features, v0, v1, flat.point(v1), exact) == Refusal::None);
      ++flat_kept;
    }
  }
  INFO(tried << " collapses on the bump, " << turned << " refused for the normal turn; " << crest << " from its crest, " << distant
             << " refused for the distance; " << flat_kept << " checked flat");
  CHECK(tried >= 4);
  // Nearly all turn a normal by more than 0.5 degree; a collapse along a line of symmetry of the bump
  // (where it bends least across the edge) may not: the refined mesh decides how many there are.
  CHECK(10 * turned >= 9 * tried);
  CHECK(crest >= 1);
  CHECK(distant == crest);
  CHECK(flat_kept >= 4);
}

TEST_CASE("a collapse carries fields by their rules and rho", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = unit_box(4);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, 0.1 + mesh.point(v)[0]);
  mesh.set_has_rho(true);
  const int interp = mesh.add_field(FieldInfo{"u", 3, TransferRule::Interpolate});
  const int keep = mesh.add_field(FieldInfo{"id", 1, TransferRule::KeepSurvivor});
  const int moving = mesh.add_field(FieldInfo{"m", 1, TransferRule::MoveWithVertex});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const Point3& p = mesh.point(v);
    for (int c = 0; c < 3; ++c) mesh.field(v, interp, c) = linear(p) + c;
    mesh.field(v, keep, 0) = static_cast<double>(mesh.id(v));
    mesh.field(v, moving, 0) = 2 * p[1];
  }
  BoundaryFeatures features(mesh);
  const int a = find_vertex(mesh, {0.5, 0.5, 0.5}), b = find_vertex(mesh, {0.75, 0.5, 0.5});
  const Point3 mid = {0.625, 0.5, 0.5};
  CollapseQuality q;
  REQUIRE(can_collapse_edge(mesh, features, a, b, mid, CollapseOptions{}, &q) == Refusal::None);
  const double id_b = static_cast<double>(mesh.id(b));
  collapse_edge(mesh, features, CollapsePlan{a, b, mid, q});
  CHECK(mesh.point(b) == mid);
  CHECK(mesh.rho(b) == Approx(0.1 + 0.625).epsilon(1e-15));
  for (int c = 0; c < 3; ++c) CHECK(mesh.field(b, interp, c) == Approx(linear(mid) + c).epsilon(1e-15));
  CHECK(mesh.field(b, keep, 0) == id_b);
  CHECK(mesh.field(b, moving, 0) == Approx(1.0).epsilon(1e-15));
  require_ok(mesh);
}

TEST_CASE("at the survivor's own place a collapse keeps every value of the survivor", "[core3d][collapse]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(0.3);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, 0.1 + mesh.point(v)[0]);
  const int interp = mesh.add_field(FieldInfo{"u", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, interp, 0) = linear(mesh.point(v));
  BoundaryFeatures features(mesh);
  std::size_t done = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()) && done < 20; ++t) {
    if (mesh.is_deleted(t)) continue;
    const int a = mesh.tet(t)[0], b = mesh.tet(t)[1];
    CollapseQuality q;
    if (can_collapse_edge(mesh, features, a, b, mesh.point(b), CollapseOptions{}, &q) != Refusal::None) continue;
    const double rho = mesh.rho(b), u = mesh.field(b, interp, 0);
    const Point3 p = mesh.point(b);
    collapse_edge(mesh, features, CollapsePlan{a, b, p, q});
    CHECK(mesh.point(b) == p);
    CHECK(mesh.rho(b) == rho);
    CHECK(mesh.field(b, interp, 0) == u);
    ++done;
  }
  CHECK(done == 20);
  require_ok(mesh);
}

// --- property test: random collapses, insertions, splits and swaps -------------------------------

TEST_CASE("hundreds of random collapses, insertions, splits and swaps keep the checker silent", "[core3d][collapse][property]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(0.2);
  require_ok(mesh);
  const std::size_t initial_tets = mesh.n_tets();
  BoundaryFeatures features(mesh);
  std::mt19937_64 rng(20260301);
  CollapseOptions options;
  options.min_dihedral_deg = 1.0;  // loose: let the mesh degrade, the checker must stay silent
  options.max_radius_ratio = 1e6;
  CavityInserter inserter(mesh);
  CollapseScratch scratch;
  std::map<Refusal, std::size_t> refusals;
  std::size_t collapses = 0, insertions = 0, splits = 0, swaps = 0, link_checked = 0;
  std::vector<int> touched;
  for (int it = 0; it < 2500; ++it) {
    touched.clear();
    const unsigned op = static_cast<unsigned>(rng() % 10);
    int t = static_cast<int>(rng() % mesh.n_tet_slots());
    while (mesh.is_deleted(t)) t = static_cast<int>(rng() % mesh.n_tet_slots());
    const int k = static_cast<int>(rng() % 6);
    if (op < 6) {
      const int a = mesh.tet(t)[at(tet_edge_vertices[k][0])], b = mesh.tet(t)[at(tet_edge_vertices[k][1])];
      // The vertex part of the link condition, computed here independently, for two interior vertices:
      // a neighbour common to both ends that is not in the edge's ring forbids the collapse.
      if (features.kind(a) == VertexKind::Interior && features.kind(b) == VertexKind::Interior) {
        const std::set<int> na = neighbours_of(mesh, a), nb = neighbours_of(mesh, b);
        std::vector<int> ring;
        edge_star(mesh, t, k, ring);
        std::set<int> ring_vertices;
        for (int r : ring)
          for (int x : mesh.tet(r))
            if (x != a && x != b) ring_vertices.insert(x);
        bool common_outside_ring = false;
        for (int x : na)
          if (x != b && nb.count(x) && !ring_vertices.count(x)) common_outside_ring = true;
        if (common_outside_ring) {
          ++link_checked;
          CHECK(can_collapse_edge(mesh, features, a, b, mesh.point(b), options) == Refusal::Topology);
          CHECK(can_collapse_edge(mesh, features, b, a, mesh.point(a), options) == Refusal::Topology);
        }
      }
      CollapsePlan plan;
      const Refusal why = plan_collapse(mesh, features, t, k, options, &plan, &scratch);
      ++refusals[why];
      if (why != Refusal::None) continue;
      collapse_edge(mesh, features, plan, &touched, &scratch);
      ++collapses;
    } else if (op < 7) {
      // An insertion at a random point of a random tetrahedron.
      const auto x = mesh.tet_points(t);
      double w[4], sum = 0;
      for (double& wi : w) sum += (wi = uniform(rng, 0.1, 1.0));
      Point3 p{0, 0, 0};
      for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) p[at(c)] += w[i] / sum * x[at(i)][at(c)];
      const PointLocation loc = locate_point(mesh, p, t);
      if (loc.where == Location::Outside || loc.where == Location::OnVertex) continue;
      if (inserter.find_cavity(p, loc.tet) != Refusal::None) continue;
      inserter.insert(p);
      touched = inserter.new_tets();
      ++insertions;
      features = BoundaryFeatures(mesh);
    } else if (op < 8) {
      // A boundary edge split.
      const BoundaryFace bf = mesh.boundary_face(static_cast<int>(rng() % mesh.n_boundary_faces()));
      const int i = static_cast<int>(rng() % 3);
      const int kt = local_edge(mesh, bf.tet, bf.v[at(i)], bf.v[at((i + 1) % 3)]);
      REQUIRE(kt >= 0);
      if (can_split_edge(mesh, bf.tet, kt) != Refusal::None) continue;
      split_edge(mesh, bf.tet, kt, nullptr, &touched);
      ++splits;
      features = BoundaryFeatures(mesh);
    } else if (op < 9) {
      if (can_remove_edge(mesh, t, k).refusal != Refusal::None) continue;
      touched = remove_edge(mesh, t, k);
      ++swaps;
    } else {
      const int face = static_cast<int>(rng() % 4);
      if (can_swap_23(mesh, t, face) != Refusal::None) continue;
      const auto created = swap_23(mesh, t, face);
      touched.assign(created.begin(), created.end());
      ++swaps;
    }
    const CheckReport local = check_local(mesh, touched);
    INFO("iteration " << it << ": " << local.to_string());
    REQUIRE(local.ok());
    if (it % 100 == 99) require_ok(mesh);
  }
  INFO(initial_tets << " -> " << mesh.n_tets() << " tets; collapses " << collapses << ", insertions " << insertions << ", splits " << splits
                    << ", swaps " << swaps << "; refused: boundary " << refusals[Refusal::Boundary] << ", topology " << refusals[Refusal::Topology]
                    << ", inversion " << refusals[Refusal::Inversion] << ", quality " << refusals[Refusal::Quality]
                    << "; link condition cross-checked " << link_checked);
  CHECK(collapses >= 300);
  CHECK(insertions >= 50);
  CHECK(splits >= 50);
  CHECK(swaps >= 10);
  CHECK(refusals[Refusal::Topology] > 0);
  require_ok(mesh);
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-12));
  for (const BoundaryFace& bf : mesh.boundary_faces()) CHECK(on_box_plane(mesh, bf));
  mesh.compact();
  require_ok(mesh);
}

// --- the Coarsener -------------------------------------------------------------------------------

TEST_CASE("Coarsener: stepping and running give the same mesh", "[core3d][coarsening]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh a = refined_box(0.25), b = a;
  set_uniform_density(a, 0.5);
  set_uniform_density(b, 0.5);
  OperationCounter counter_a, counter_b;
  Coarsener run_coarsener(a, {}, &counter_a);
  run_coarsener.run();
  Coarsener step_coarsener(b, {}, &counter_b);
  std::size_t steps = 0;
  while (step_coarsener.step() != StepStatus::Done) ++steps;
  CHECK(steps == run_coarsener.n_collapses() + run_coarsener.n_refused());
  CHECK(run_coarsener.n_collapses() > 0);
  CHECK(evomesh_test::mesh_difference(a, b) == "");
  CHECK(counter_a.applied(OperationKind::Collapse) == run_coarsener.n_collapses());
  CHECK(counter_a.refused(OperationKind::Collapse) == run_coarsener.n_refused());
  CHECK(counter_b.applied(OperationKind::Collapse) == counter_a.applied(OperationKind::Collapse));
  require_ok(a);
}

TEST_CASE("coarsening the box from rho 0.1 to 0.25 keeps corners, sides, tags and a linear field", "[core3d][coarsening]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(0.1);
  const TetMesh reference = refined_box(0.25);  // what enrichment to 0.25 makes directly
  const std::size_t before = mesh.n_tets();
  const double mean_before = mean_edge_length(mesh);
  const int f = mesh.add_field(FieldInfo{"f", 1, TransferRule::Interpolate});
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.field(v, f, 0) = linear(mesh.point(v));
  const auto tags_before = area_per_tag(mesh);
  set_uniform_density(mesh, 0.25);

  // Checks the tetrahedra around each survivor after each collapse (indices are stable until
  // compaction: the survivor is found by its stable id).
  struct Recorder : OperationObserver {
    TetMesh* mesh = nullptr;
    std::map<std::int64_t, int> index_of;
    std::size_t applied = 0, refused = 0, ring_tets = 0, local_problems = 0;
    std::vector<int> star;
    void on_operation(const OperationEvent& e) override {
      if (e.kind != OperationKind::Collapse) return;
      if (!e.applied()) {
        ++refused;
        return;
      }
      ++applied;
      ring_tets += e.n_cavity;
      CHECK(e.cavity_stride == 4);
      CHECK(e.n_cavity >= 1);
      const int survivor = index_of.at(e.vertices[1]);
      CHECK(mesh->is_vertex_deleted(index_of.at(e.vertices[0])));
      vertex_star(*mesh, survivor, star);
      local_problems += check_local(*mesh, star).problems.size();
    }
  } recorder;
  recorder.mesh = &mesh;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) recorder.index_of[mesh.id(v)] = v;
  const std::size_t collapses = coarsen(mesh, CoarseningOptions<TetMesh>{}, &recorder);
  mesh.compact();
  require_ok(mesh);
  const std::size_t after = mesh.n_tets();
  const double ratio = static_cast<double>(before) / static_cast<double>(after);
  const double expected = static_cast<double>(before) / static_cast<double>(reference.n_tets());
  const double mean_after = mean_edge_length(mesh);
  const MeshInfo info = mesh_info(mesh);
  INFO("coarsening the box from rho 0.1 to 0.25: " << before << " -> " << after << " tets (ratio " << ratio << "; enrichment to 0.25 gives "
                                                   << reference.n_tets() << ", ratio " << expected << "; (0.25/0.1)^3 = 15.6), " << collapses
                                                   << " collapses, " << recorder.refused << " refused, mean edge " << mean_before << " -> "
                                                   << mean_after << ", dihedral " << info.min_dihedral_deg << "-" << info.max_dihedral_deg);
  CHECK(collapses == recorder.applied);
  CHECK(recorder.local_problems == 0);
  // The count falls by about (0.25 / 0.1)^3 = 15.6 (as in 2D, where 4x the size gives 14.6 of 16),
  // and ends near what enrichment to 0.25 makes directly: 11131 -> 1218, 916 enriched (enrichment
  // leaves edges up to 1.44 rho, its long-edge test; no collapse makes one above 1.3 rho).
  CHECK(ratio > 0.55 * 15.625);
  CHECK(ratio < 1.5 * 15.625);
  CHECK(static_cast<double>(after) > 0.6 * static_cast<double>(reference.n_tets()));
  CHECK(static_cast<double>(after) < 1.4 * static_cast<double>(reference.n_tets()));
  CHECK(std::abs(mean_after - 0.25) < 0.15 * 0.25);
  CHECK(total_volume(mesh) == Approx(1.0).epsilon(1e-12));
  // The 8 cube corners, exactly; every boundary face on its side's plane, exactly; the tags and
  // their areas.
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0}) CHECK(find_vertex(mesh, {x, y, z}) >= 0);
  std::size_t off_plane = 0;
  for (const BoundaryFace& bf : mesh.boundary_faces()) off_plane += !on_box_plane(mesh, bf);
  CHECK(off_plane == 0);
  const auto tags_after = area_per_tag(mesh);
  REQUIRE(tags_after.size() == tags_before.size());
  for (const auto& [tag, area] : tags_before) CHECK(tags_after.at(tag) == Approx(area).epsilon(1e-12));
  // The linear field, exactly (to rounding): survivors keep their values, midpoints average.
  double worst = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) worst = std::max(worst, std::abs(mesh.field(v, f, 0) - linear(mesh.point(v))));
  INFO("largest error of the linear field " << worst);
  CHECK(worst < 1e-13);
}

// --- static adaptation ----------------------------------------------------------------------------

TEST_CASE("3D: the statistics are weighted by dual volumes", "[core3d][static]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh mesh = unit_box(5);
  std::vector<double> x(mesh.n_vertices()), c(mesh.n_vertices(), 2.5), q(mesh.n_vertices());
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    x[at(v)] = mesh.point(v)[0];
    q[at(v)] = mesh.point(v)[1] + 2 * mesh.point(v)[2];
  }
  // The dual-volume mean of a linear function is its exact mean over the domain.
  CHECK(error_statistics(mesh, x).mean == Approx(0.5).epsilon(1e-13));
  CHECK(error_statistics(mesh, q).mean == Approx(1.5).epsilon(1e-13));
  const ErrorStatistics sc = error_statistics(mesh, c);
  CHECK(sc.mean == Approx(2.5));
  CHECK(sc.sigma == Approx(0.0).margin(1e-6));  // mean(E^2) - E_bar^2 cancels to rounding
  // Eqs (1)-(4) are the 2D ones.
  CHECK(adapted_density(0.3, 4.0, ErrorStatistics{1.0, 2.0}, AdaptationParameters{}) == Approx(0.3 / 1.5));
}

TEST_CASE("3D static adaptation to a Gaussian concentrates the vertices at its centre", "[core3d][static]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = refined_box(0.25);
  const std::size_t before = mesh.n_tets();
  const Point3 centre = {0.5, 0.5, 0.5};
  auto d2 = [](const Point3& p, const Point3& q) { return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]); };
  // Vertices per unit volume, and the mean length of the edges whose midpoint is there: within 0.2 of
  // the centre ("near", where rho is divided by 3), and farther than 0.45 from it ("far", where E is
  // below 1e-3 of its peak and rho stays the base).
  const double near_radius = 0.2, far_radius = 0.45;
  const double near_volume = 4.0 / 3.0 * M_PI * std::pow(near_radius, 3), far_volume = 1.0 - 4.0 / 3.0 * M_PI * std::pow(far_radius, 3);
  auto in_region = [&](const Point3& p, bool near) { return near ? d2(p, centre) < near_radius * near_radius : d2(p, centre) > far_radius * far_radius; };
  auto density = [&](bool near) {
    std::size_t n = 0;
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) n += in_region(mesh.point(v), near);
    return static_cast<double>(n) / (near ? near_volume : far_volume);
  };
  auto mean_edge = [&](bool near) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& [a, b] : mesh_edges(mesh)) {
      const Point3 &p = mesh.point(a), &q = mesh.point(b);
      if (!in_region({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])}, near)) continue;
      sum += std::sqrt(d2(p, q));
      ++n;
    }
    return sum / static_cast<double>(n);
  };
  const double near_before = density(true), far_before = density(false);
  const double edge_near_before = mean_edge(true), edge_far_before = mean_edge(false);

  ErrorSource source;
  source.function = [&](const Point3& p) { return std::exp(-d2(p, centre) / (0.15 * 0.15)); };
  StaticAdaptationOptions<TetMesh> options;
  options.parameters.alpha = 2.0;  // rho / 3 where e >= 1 (within about 0.2 of the centre), the base far away
  options.passes = 2;
  const AdaptationCounts counts = adapt_to_error(mesh, source, options);
  require_ok(mesh);
  CHECK(mesh.find_field("evomesh:base_rho") < 0);
  CHECK(counts.insertions > 0);
  CHECK(counts.collapses > 0);
  const double near = density(true), far = density(false);
  const double edge_near = mean_edge(true), edge_far = mean_edge(false);
  double rho_centre = 0;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (d2(mesh.point(v), centre) < 0.05 * 0.05) rho_centre = std::max(rho_centre, mesh.rho(v));
  const MeshInfo info = mesh_info(mesh);
  INFO("static adaptation of the box (rho 0.25) to a Gaussian (alpha 2, 2 passes): " << before << " -> " << mesh.n_tets() << " tets; "
       << counts.collapses << " collapses, " << counts.insertions << " insertions, " << counts.boundary_splits << " boundary splits, " << counts.swaps
       << " swaps; near the centre: vertex density " << near_before << " -> " << near << ", mean edge " << edge_near_before << " -> " << edge_near
       << "; far from it: " << far_before << " -> " << far << ", mean edge " << edge_far_before << " -> " << edge_far
       << "; rho at the centre " << rho_centre << ", dihedral " << info.min_dihedral_deg << "-" << info.max_dihedral_deg);
  // rho / 3 at the centre: (up to) 27 times the vertex density there; far away rho stays the base.
  CHECK(near >= 8.0 * near_before);
  CHECK(edge_near < 0.6 * edge_near_before);
  CHECK(far < 1.5 * far_before);
  CHECK(far > 0.67 * far_before);
  CHECK(edge_far == Approx(edge_far_before).epsilon(0.2));
  CHECK(near >= 3.0 * far);  // (the far region holds the box's boundary, denser to start with: 2.9 times the centre)
  CHECK(rho_centre == Approx(0.25 / 3).epsilon(0.01));  // base / (1 + alpha), interpolated onto new vertices
}

// STYLE rule 8 for the 3D drivers of common/: step() and run() give the same mesh.
TEST_CASE("3D static adaptation and the refine pipeline: stepping and running give the same mesh", "[core3d][static][pipeline]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh start = refined_box(0.3);
  {
    ErrorSource source;
    source.function = [](const Point3& p) { return std::exp(-((p[0] - 0.5) * (p[0] - 0.5) + (p[1] - 0.5) * (p[1] - 0.5) + (p[2] - 0.5) * (p[2] - 0.5)) / 0.04); };
    StaticAdaptationOptions<TetMesh> options;
    options.passes = 1;
    TetMesh ran = start, stepped = start;
    adapt_to_error(ran, source, options);
    StaticAdaptation adaptation(stepped, source, options);
    while (adaptation.step() != StepStatus::Done) {
    }
    CHECK(evomesh_test::mesh_difference(ran, stepped) == "");
    require_ok(stepped);
  }
  {
    PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
    REQUIRE(options.stages == std::vector<PipelineStage>{PipelineStage::Rho, PipelineStage::Enrich, PipelineStage::Slivers});
    CHECK_FALSE(options.enrichment.remove_slivers);  // the slivers stage does it
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = 0.2;
    TetMesh ran = start, stepped = start;
    Pipeline pipeline(ran, options);
    pipeline.run();
    Pipeline stepper(stepped, options);
    while (stepper.step() != StepStatus::Done) {
    }
    CHECK(evomesh_test::mesh_difference(ran, stepped) == "");
    require_ok(stepped);
    CHECK(mesh_info(stepped).min_dihedral_deg >= 5.0);
    CHECK(pipeline.records()[1].insertions > 0);
  }
}

