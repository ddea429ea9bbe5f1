// Boundary enrichment (paper section 7, eqs 12-13): vertex normals, the Hermite midpoint, the split
// point on exact shapes and their intersections, the BoundaryEnricher, and the volume Enricher's
// boundary splits on a curved domain.
#include "common/element_quality.h"
#include "common/predicates.h"
#include "core3d/boundary_enrichment.h"
#include "core3d/boundary_surface.h"
#include "core3d/box_mesh.h"
#include "core3d/check.h"
#include "core3d/edge_split.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesh.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

double radius_of(const Point3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
double distance(const Point3& p, const Point3& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}
Point3 midpoint(const Point3& a, const Point3& b) { return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])}; }

Point3 on_unit_sphere(const Point3& p) {
  const double r = radius_of(p);
  return {p[0] / r, p[1] / r, p[2] / r};
}

// The icosahedron inscribed in the unit sphere, each face subdivided `level` times into four (edge
// midpoints pushed radially onto the sphere), as a ball: a centre vertex joined to every face. Boundary
// tag 1; no exact shape is set.
MeshData icosphere_ball_data(int level) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Point3> points = {{0, 0, 0}};
  for (double s : {-1.0, 1.0})
    for (double t : {-1.0, 1.0}) {
      points.push_back(on_unit_sphere({0, s, t * phi}));
      points.push_back(on_unit_sphere({s, t * phi, 0}));
      points.push_back(on_unit_sphere({t * phi, 0, s}));
    }
  // The 20 faces: the triples of mutually adjacent vertices, oriented outward.
  double shortest = 1e9;
  for (int i = 1; i <= 12; ++i)
    for (int j = i + 1; j <= 12; ++j) shortest = std::min(shortest, distance(points[i], points[j]));
  std::vector<std::array<int, 3>> faces;
  auto adjacent = [&](int i, int j) { return distance(points[i], points[j]) < shortest * 1.01; };
  for (int i = 1; i <= 12; ++i)
    for (int j = i + 1; j <= 12; ++j)
      for (int k = j + 1; k <= 12; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) {
          if (orient3d(points[0], points[i], points[j], points[k]) == Orientation::Positive) faces.push_back({i, j, k});
          else faces.push_back({i, k, j});
        }
  REQUIRE(faces.size() == 20);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      points.push_back(on_unit_sphere(midpoint(points[a], points[b])));
      const int m = static_cast<int>(points.size()) - 1;
      middle.emplace(key, m);
      return m;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({ab, f[1], bc});
      finer.push_back({ca, bc, f[2]});
      finer.push_back({ab, bc, ca});
    }
    faces = finer;
  }
  MeshData data;
  data.dim = 3;
  data.points = points;
  for (const auto& f : faces) {
    for (int v : {0, f[0], f[1], f[2]}) data.elements.push_back(v);  // (centre, face) is positive
    data.element_tags.push_back(1);
    for (int v : f) data.facets.push_back(v);
    data.facet_tags.push_back(1);
  }
  return data;
}

TetMesh icosphere_ball(int level) {
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(icosphere_ball_data(level), warnings);
  return mesh;
}

void require_valid(const TetMesh& mesh, const std::string& where) {
  const CheckReport report = check_mesh(mesh);
  INFO(where << ": " << report.to_string());
  REQUIRE(report.ok());
}

// Least-squares slope of log(error) against log(h).
double fitted_order(const std::vector<double>& h, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(error[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Every boundary edge once, as (face, u, w) with u < w.
std::vector<std::array<int, 3>> boundary_edges(const TetMesh& mesh) {
  std::vector<std::array<int, 3>> edges;
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
    const BoundaryFace& bf = mesh.boundary_face(f);
    for (int i = 0; i < 3; ++i) {
      const int u = bf.v[static_cast<std::size_t>(i)], w = bf.v[static_cast<std::size_t>((i + 1) % 3)];
      if (u < w) edges.push_back({f, u, w});
    }
  }
  return edges;
}

std::set<int> boundary_vertices(const TetMesh& mesh) {
  std::set<int> vertices;
  for (const BoundaryFace& bf : mesh.boundary_faces())
    for (int v : bf.v) vertices.insert(v);
  return vertices;
}

// Steps a driver to the end, checking the whole mesh after every applied split.
template <class Driver>
std::size_t step_checked(Driver& driver, const TetMesh& mesh, const char* what) {
  std::size_t steps = 0;
  for (StepStatus s; (s = driver.step()) != StepStatus::Done; ++steps) {
    if (s != StepStatus::Applied) continue;
    const CheckReport report = check_mesh(mesh);
    INFO(what << ", step " << steps << ": " << report.to_string());
    REQUIRE(report.ok());
  }
  return steps;
}

bool is_0_or_1(double x) { return x == 0.0 || x == 1.0; }

// Records the detail of every boundary-split event.
struct DetailCounter : OperationObserver {
  std::map<std::string, std::size_t> applied;
  std::size_t refused = 0;
  void on_operation(const OperationEvent& event) override {
    if (event.kind != OperationKind::BoundarySplit) return;
    if (event.applied()) ++applied[event.detail];
    else ++refused;
  }
};

}  // namespace

TEST_CASE("the Hermite midpoint of eq 13 on a circle is the cubic's midpoint", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // Two points of the unit circle in the plane y = 0, with their exact normals: the midpoint of the
  // cubic lies 1 + phi^4 / 8 + O(phi^6) from the centre, the chord midpoint cos(phi).
  for (double phi : {0.2, 0.1, 0.05}) {
    const Point3 x0 = {-std::sin(phi), 0, std::cos(phi)}, x1 = {std::sin(phi), 0, std::cos(phi)};
    bool ok = false;
    const Point3 q = hermite_midpoint(x0, x1, x0, x1, {0, 1, 0}, 1.0, &ok);
    REQUIRE(ok);
    CHECK(q[0] == Approx(0).margin(1e-15));
    CHECK(q[1] == 0.0);
    CHECK(q[2] - 1 == Approx(std::pow(phi, 4) / 8).epsilon(0.05));
    // The sense of Gamma's normal and of the tangents does not matter.
    const Point3 r = hermite_midpoint(x0, x1, x0, x1, {0, -1, 0}, 1.0, &ok);
    CHECK(r[2] == Approx(q[2]).epsilon(1e-15));
  }
  // A tangent steeper than max_slope: the chord midpoint, not ok.
  bool ok = true;
  const Point3 q = hermite_midpoint({0, 0, 0}, {1, 0, 0}, {-1, 0, 0.1}, {0, 0, 1}, {0, 1, 0}, 1.0, &ok);
  CHECK_FALSE(ok);
  CHECK(q == Point3{0.5, 0, 0});
}

TEST_CASE("vertex normals and fans on the icosphere", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = icosphere_ball(2);
  require_valid(mesh, "icosphere level 2");
  REQUIRE(mesh.n_boundary_faces() == 320);
  // Each boundary face has three neighbours across its edges, naming the edge back.
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) {
    const BoundaryFace& bf = mesh.boundary_face(f);
    for (int i = 0; i < 3; ++i) {
      const int u = bf.v[static_cast<std::size_t>(i)], w = bf.v[static_cast<std::size_t>((i + 1) % 3)];
      const int g = adjacent_boundary_face(mesh, f, u, w);
      const auto& gv = mesh.boundary_face(g).v;
      CHECK(std::count(gv.begin(), gv.end(), u) == 1);
      CHECK(std::count(gv.begin(), gv.end(), w) == 1);
      CHECK(adjacent_boundary_face(mesh, g, u, w) == f);
    }
  }
  // Every normal is close to the radial direction; no edge is a crease (no salient angle, one tag).
  double worst = 0;
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f)
    for (int v : mesh.boundary_face(f).v) {
      const Point3 n = boundary_vertex_normal(mesh, f, v);
      const Point3 r = on_unit_sphere(mesh.point(v));
      worst = std::max(worst, std::acos(std::min(1.0, n[0] * r[0] + n[1] * r[1] + n[2] * r[2])));
      CHECK(radius_of(n) == Approx(1.0).epsilon(1e-14));
    }
  CHECK(worst < 0.02);
  for (const auto& e : boundary_edges(mesh)) {
    const int t = mesh.boundary_face(e[0]).tet;
    int fa, fb;
    REQUIRE(edge_boundary_faces(mesh, t, local_edge(mesh, t, e[1], e[2]), &fa, &fb));
    CHECK((fa == e[0] || fb == e[0]));
    CHECK_FALSE(is_crease(mesh, fa, fb));
  }
  // An interior edge (centre to a boundary vertex) has no boundary faces.
  const int t = mesh.boundary_face(0).tet;
  int fa, fb;
  CHECK_FALSE(edge_boundary_faces(mesh, t, local_edge(mesh, t, 0, mesh.boundary_face(0).v[0]), &fa, &fb));
}

namespace {

// The distance from p to the ellipsoid with semi-axes axes (x^2/a^2 + y^2/b^2 + z^2/c^2 = 1): its
// nearest point is a_i^2 p_i / (a_i^2 + t) with t the root of sum (a_i p_i / (a_i^2 + t))^2 = 1,
// found by bisection (the sum decreases in t > -min a_i^2).
double ellipsoid_distance(const Point3& axes, const Point3& p) {
  auto f = [&](double t) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = axes[static_cast<std::size_t>(i)] * p[static_cast<std::size_t>(i)] / (axes[static_cast<std::size_t>(i)] * axes[static_cast<std::size_t>(i)] + t);
      sum += q * q;
    }
    return sum - 1;
  };
  const double lowest = -std::min({axes[0] * axes[0], axes[1] * axes[1], axes[2] * axes[2]});
  double lo = lowest * (1 - 1e-9), hi = 1.0;  // f(lo) > 0 for every point near the surface here
  while (f(hi) > 0) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Point3 q;
  for (int i = 0; i < 3; ++i) {
    const double a2 = axes[static_cast<std::size_t>(i)] * axes[static_cast<std::size_t>(i)];
    q[static_cast<std::size_t>(i)] = a2 * p[static_cast<std::size_t>(i)] / (a2 + t);
  }
  return distance(p, q);
}

struct OrderMeasure {
  std::vector<double> h, chord;
  std::map<NormalWeighting, std::vector<double>> hermite;
  std::string table;
};

const NormalWeighting kWeightings[] = {NormalWeighting::Angle, NormalWeighting::Area, NormalWeighting::Uniform, NormalWeighting::Max};

// At levels 0..4, for every boundary edge of the icosphere ball scaled to semi-axes `axes`: the largest
// distance to the surface of the chord midpoint and of the Hermite midpoint with each weighting (no
// exact shape is set: the mesh alone), against h the longest boundary edge.
OrderMeasure measure_orders(const Point3& axes) {
  OrderMeasure out;
  std::ostringstream table;
  const bool sphere = axes[0] == 1 && axes[1] == 1 && axes[2] == 1;
  auto surface_distance = [&](const Point3& p) { return sphere ? std::abs(radius_of(p) - 1) : ellipsoid_distance(axes, p); };
  for (int level = 0; level <= 4; ++level) {
    TetMesh mesh = icosphere_ball(level);
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
      const Point3& p = mesh.point(v);
      mesh.set_point(v, {axes[0] * p[0], axes[1] * p[1], axes[2] * p[2]});
    }
    require_valid(mesh, "icosphere");
    double longest = 0, chord = 0;
    std::map<NormalWeighting, double> hermite;
    std::size_t n_edges = 0, n_inverting = 0;
    for (const auto& e : boundary_edges(mesh)) {
      ++n_edges;
      const Point3 &p = mesh.point(e[1]), &q = mesh.point(e[2]);
      longest = std::max(longest, distance(p, q));
      chord = std::max(chord, surface_distance(midpoint(p, q)));
      const int t = mesh.boundary_face(e[0]).tet, k = local_edge(mesh, t, e[1], e[2]);
      for (NormalWeighting w : kWeightings) {
        SurfacePointOptions options;
        options.weighting = w;
        const SplitPoint sp = hermite_edge_point(mesh, t, k, options);
        if (sphere || level > 0) REQUIRE(sp.placement == SplitPlacement::Hermite);  // the bare ellipsoid has creases
        hermite[w] = std::max(hermite[w], surface_distance(sp.point));
        if (w == SurfacePointOptions{}.weighting) {
          // surface_split_point is the same point unless it would invert a tetrahedron.
          const SplitPoint placed = surface_split_point(mesh, t, k, options);
          if (placed.placement == SplitPlacement::ChordInversion || placed.placement == SplitPlacement::PartInversion) ++n_inverting;
          else CHECK(placed.point == sp.point);
        }
      }
    }
    CHECK(n_edges == 30u << (2 * level));
    CHECK(n_inverting == 0);
    out.h.push_back(longest);
    out.chord.push_back(chord);
    for (NormalWeighting w : kWeightings) out.hermite[w].push_back(hermite[w]);
    table << "  level " << level << ": h " << longest << ", chord " << chord;
    for (NormalWeighting w : kWeightings) table << ", " << to_string(w) << " " << hermite[w];
    table << "\n";
  }
  out.table = table.str();
  return out;
}

std::vector<double> levels_1_to_4(const std::vector<double>& v) { return std::vector<double>(v.begin() + 1, v.end()); }

}  // namespace

TEST_CASE("Hermite midpoints on refined icosahedra converge faster than chord midpoints", "[core3d][boundary_enrichment][order]") {
  evomesh_test::FloatingPointTrap trap;
  // Orders fitted on levels 1..4 (level 0, the bare icosahedron, is outside the asymptotic range).
  const OrderMeasure m = measure_orders({1, 1, 1});
  const double chord_order = fitted_order(levels_1_to_4(m.h), levels_1_to_4(m.chord));
  std::map<NormalWeighting, double> order;
  std::ostringstream text;
  text << "icosphere, distance to the unit sphere of the chord and Hermite midpoints (weightings angle, area, uniform, max):\n" << m.table
       << "  orders (levels 1-4): chord " << chord_order;
  for (NormalWeighting w : kWeightings) {
    order[w] = fitted_order(levels_1_to_4(m.h), levels_1_to_4(m.hermite.at(w)));
    text << ", " << to_string(w) << " " << order[w];
  }
  INFO(text.str());
  CHECK(chord_order == Approx(2.0).margin(0.05));
  const auto& best = m.hermite.at(NormalWeighting::Max);
  const auto& angle = m.hermite.at(NormalWeighting::Angle);
  // Max's weights are exact for vertices whose neighbours lie on a sphere: the error is the cubic's
  // own, order 4. With the other weightings the normals err by O(h) on the irregular stars of the
  // recursive subdivision, and Hermite keeps the chord's order 2 with a constant 18 times smaller.
  CHECK(order[NormalWeighting::Max] > 3.8);
  CHECK(order[NormalWeighting::Angle] > 1.5);
  for (std::size_t level = 0; level < m.h.size(); ++level) {
    CHECK(angle[level] < m.chord[level] / 10);
    CHECK(best[level] <= angle[level] * (1 + 1e-9));
    // Every weighting well below the chord at every level (measured: 7.6 times at worst, area at level 4).
    for (NormalWeighting w : kWeightings) CHECK(m.hermite.at(w)[level] < m.chord[level] / 5);
  }
  CHECK(best.back() < m.chord.back() / 1000);
}

TEST_CASE("Hermite midpoints on refined ellipsoids", "[core3d][boundary_enrichment][order]") {
  evomesh_test::FloatingPointTrap trap;
  const OrderMeasure m = measure_orders({1.0, 0.75, 0.5});
  const double chord_order = fitted_order(levels_1_to_4(m.h), levels_1_to_4(m.chord));
  std::map<NormalWeighting, double> order;
  std::ostringstream text;
  text << "ellipsoid 1 x 0.75 x 0.5, distance of the chord and Hermite midpoints (weightings angle, area, uniform, max):\n" << m.table
       << "  orders (levels 1-4): chord " << chord_order;
  for (NormalWeighting w : kWeightings) {
    order[w] = fitted_order(levels_1_to_4(m.h), levels_1_to_4(m.hermite.at(w)));
    text << ", " << to_string(w) << " " << order[w];
  }
  INFO(text.str());
  CHECK(chord_order == Approx(2.0).margin(0.1));
  // No weighting is exact here: every one keeps order 2 (the normals err by O(h)), the angle
  // weighting with the smallest constant at level 4, 15 times below the chord's.
  const auto& angle = m.hermite.at(NormalWeighting::Angle);
  CHECK(order[NormalWeighting::Angle] > 1.8);
  for (NormalWeighting w : kWeightings) CHECK(order[w] > 1.5);  // measured: area 1.59, the others 2.1 - 2.5
  for (std::size_t level = 2; level < m.h.size(); ++level) CHECK(angle[level] < m.chord[level] / 8);
  for (NormalWeighting w : kWeightings) CHECK(angle.back() <= m.hermite.at(w).back());
}

TEST_CASE("flat faces stay exactly flat and a cube's creases straight under the BoundaryEnricher", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  BoxOptions box;
  box.nx = box.ny = box.nz = 2;
  TetMesh mesh = make_box_mesh(box);  // no exact shapes set
  set_uniform_density(mesh, 0.2);
  std::vector<Point3> corners;
  for (int v = 0; v < 27; ++v) {
    const Point3& p = mesh.point(v);
    if (is_0_or_1(p[0]) && is_0_or_1(p[1]) && is_0_or_1(p[2])) corners.push_back(p);
  }
  REQUIRE(corners.size() == 8);
  const std::size_t n0 = mesh.n_vertices();
  DetailCounter details;
  BoundaryEnricher enricher(mesh, {}, &details);
  step_checked(enricher, mesh, "box");
  INFO("splits " << enricher.n_splits() << " in " << enricher.n_passes() << " passes");
  CHECK(enricher.n_splits() > 100);
  CHECK(enricher.n_refused() == 0);
  // Every point was the exact chord midpoint: the faces are flat and the creases straight.
  CHECK(enricher.n_placed(SplitPlacement::Flat) == enricher.n_splits());
  CHECK(details.applied["flat"] == enricher.n_splits());
  // Every boundary face lies in a face plane of the cube (a coordinate exactly 0 or 1 at its three
  // vertices), every new vertex too; the corners are where they were.
  for (const BoundaryFace& bf : mesh.boundary_faces()) {
    bool in_plane = false;
    for (int c = 0; c < 3; ++c) {
      const double x = mesh.point(bf.v[0])[static_cast<std::size_t>(c)];
      if (is_0_or_1(x) && mesh.point(bf.v[1])[static_cast<std::size_t>(c)] == x && mesh.point(bf.v[2])[static_cast<std::size_t>(c)] == x) in_plane = true;
    }
    CHECK(in_plane);
  }
  for (int v = 0; v < 27; ++v) {
    const Point3& p = mesh.point(v);
    if (is_0_or_1(p[0]) && is_0_or_1(p[1]) && is_0_or_1(p[2])) CHECK(std::find(corners.begin(), corners.end(), p) != corners.end());
  }
  std::size_t corner_count = 0, on_cube_edges = 0;
  for (int v : boundary_vertices(mesh)) {
    const Point3& p = mesh.point(v);
    const int n01 = is_0_or_1(p[0]) + is_0_or_1(p[1]) + is_0_or_1(p[2]);
    if (n01 == 3) ++corner_count;
    if (n01 == 2) ++on_cube_edges;
  }
  CHECK(corner_count == 8);
  CHECK(on_cube_edges == 12 * 3);  // cube edges of 1 in four, 0.25 < 1.35 rho
  // Every crease of the refined surface lies on one edge line of the cube.
  std::size_t n_creases = 0;
  for (const auto& e : boundary_edges(mesh)) {
    const int g = adjacent_boundary_face(mesh, e[0], e[1], e[2]);
    if (!is_crease(mesh, e[0], g)) continue;
    ++n_creases;
    const Point3 &p = mesh.point(e[1]), &q = mesh.point(e[2]);
    int shared = 0;
    for (int c = 0; c < 3; ++c) shared += is_0_or_1(p[static_cast<std::size_t>(c)]) && p[static_cast<std::size_t>(c)] == q[static_cast<std::size_t>(c)];
    CHECK(shared == 2);
  }
  CHECK(n_creases == on_cube_edges + 12);  // each cube edge: its interior vertices plus one
  CHECK(mesh.n_vertices() > n0);
}

TEST_CASE("a rotated cube stays flat and straight to rounding", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // Rotated, the coordinates are no longer exact: the flat test fails somewhere and the Hermite cubic
  // takes over; its slopes vanish to rounding, so the points stay on the planes and lines.
  BoxOptions box;
  box.nx = box.ny = box.nz = 2;
  TetMesh mesh = make_box_mesh(box);
  const double a = 0.3, b = 0.7;
  const double R[3][3] = {{std::cos(a), -std::sin(a) * std::cos(b), std::sin(a) * std::sin(b)},
                          {std::sin(a), std::cos(a) * std::cos(b), -std::cos(a) * std::sin(b)},
                          {0, std::sin(b), std::cos(b)}};
  auto rotate = [&](const Point3& p) {
    return Point3{R[0][0] * p[0] + R[0][1] * p[1] + R[0][2] * p[2], R[1][0] * p[0] + R[1][1] * p[1] + R[1][2] * p[2],
                  R[2][0] * p[0] + R[2][1] * p[1] + R[2][2] * p[2]};
  };
  auto unrotate = [&](const Point3& p) {
    return Point3{R[0][0] * p[0] + R[1][0] * p[1] + R[2][0] * p[2], R[0][1] * p[0] + R[1][1] * p[1] + R[2][1] * p[2],
                  R[0][2] * p[0] + R[1][2] * p[1] + R[2][2] * p[2]};
  };
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_point(v, rotate(mesh.point(v)));
  require_valid(mesh, "rotated box");
  set_uniform_density(mesh, 0.2);
  BoundaryEnricher enricher(mesh);
  step_checked(enricher, mesh, "rotated box");
  CHECK(enricher.n_splits() > 100);
  double off_plane = 0, off_line = 0;
  for (int v : boundary_vertices(mesh)) {
    const Point3 p = unrotate(mesh.point(v));
    double d[3];
    for (int c = 0; c < 3; ++c) d[c] = std::min(std::abs(p[static_cast<std::size_t>(c)]), std::abs(p[static_cast<std::size_t>(c)] - 1));
    std::sort(d, d + 3);
    off_plane = std::max(off_plane, d[0]);
    if (d[1] < 1e-6) off_line = std::max(off_line, d[1]);  // a vertex on a cube edge
  }
  INFO("rotated box: " << enricher.n_splits() << " splits (" << enricher.n_placed(SplitPlacement::Flat) << " flat, "
                       << enricher.n_placed(SplitPlacement::Hermite) << " hermite, " << enricher.n_placed(SplitPlacement::HermiteCrease)
                       << " hermite crease); farthest from a face plane " << off_plane << ", from an edge line " << off_line);
  CHECK(off_plane < 1e-14);
  CHECK(off_line < 1e-14);
}

TEST_CASE("a sphere with its exact shape: every new boundary point on it", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = icosphere_ball(1);
  mesh.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
  set_uniform_density(mesh, 0.2);
  const std::size_t n0 = mesh.n_vertices();
  BoundaryEnricher enricher(mesh);
  step_checked(enricher, mesh, "sphere");
  CHECK(enricher.n_splits() > 200);
  CHECK(enricher.n_placed(SplitPlacement::ExactSurface) == enricher.n_splits());
  double worst = 0;
  for (int v : boundary_vertices(mesh)) worst = std::max(worst, std::abs(radius_of(mesh.point(v)) - 1));
  CHECK(worst < 1e-12);
  CHECK(mesh.n_vertices() == n0 + enricher.n_splits());
  // No face is too large for rho any more.
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) CHECK_FALSE(is_marked_face(mesh, f, {}, false));

  // The volume Enricher's boundary splits go on the sphere too.
  TetMesh ball = icosphere_ball(1);
  ball.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
  set_uniform_density(ball, 0.3);
  EnrichmentOptions options;
  options.remove_slivers = false;
  options.smooth_to_rho = false;
  DetailCounter details;
  Enricher volume(ball, options, &details);
  volume.run();
  require_valid(ball, "ball after volume enrichment");
  INFO("BoundaryEnricher " << enricher.n_splits() << " splits; Enricher at rho 0.3 " << volume.n_boundary_splits() << " boundary splits, "
                           << volume.n_insertions() << " insertions");
  CHECK(volume.n_boundary_splits() > 50);
  CHECK(volume.n_placed(SplitPlacement::ExactSurface) == volume.n_boundary_splits());
  CHECK(details.applied["exact surface"] == volume.n_boundary_splits());
  worst = 0;
  for (int v : boundary_vertices(ball)) worst = std::max(worst, std::abs(radius_of(ball.point(v)) - 1));
  CHECK(worst < 1e-12);
}

TEST_CASE("the BoundaryEnricher on a sphere without its shape: Hermite points", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  double chord = 0;  // the chord sagitta of the initial edges, for comparison
  {
    TetMesh initial = icosphere_ball(2);
    for (const auto& e : boundary_edges(initial)) chord = std::max(chord, std::abs(radius_of(midpoint(initial.point(e[1]), initial.point(e[2]))) - 1));
  }
  std::ostringstream text;
  text << "icosphere level 2 without its shape refined to rho 0.12 (chord sagitta of its edges " << chord << "): new points within";
  std::map<NormalWeighting, double> worst, fitted;
  for (NormalWeighting w : kWeightings)
  for (bool fit : {false, true}) {
    TetMesh mesh = icosphere_ball(2);
    set_uniform_density(mesh, 0.12);  // level 2 edges are 0.27 to 0.35
    const std::size_t n0 = mesh.n_vertices();
    BoundaryEnrichmentOptions options;
    options.surface.weighting = w;
    options.surface.fit_normals = fit;
    DetailCounter details;
    BoundaryEnricher enricher(mesh, options, &details);
    if (w == SurfacePointOptions{}.weighting) step_checked(enricher, mesh, "sphere without shape");
    else enricher.run();
    require_valid(mesh, "sphere without shape");
    CHECK(enricher.n_splits() > 500);
    CHECK(enricher.n_placed(SplitPlacement::Hermite) == enricher.n_splits());
    CHECK(details.applied["hermite"] == enricher.n_splits());
    double& error = fit ? fitted[w] : worst[w];
    for (int v = static_cast<int>(n0); v < static_cast<int>(mesh.n_vertices()); ++v) error = std::max(error, std::abs(radius_of(mesh.point(v)) - 1));
    text << " " << error << " (" << to_string(w) << (fit ? " + fit" : "") << ", " << enricher.n_splits() << " splits in " << enricher.n_passes() << " passes)";
  }
  INFO(text.str());
  CHECK(worst[NormalWeighting::Angle] < chord / 5);
  // Every mean weighting well inside the chord's sagitta (measured: area 0.30 of it, the worst); Max's
  // weights, exact on a sphere, 19 times closer than the angle weighting's.
  for (NormalWeighting w : kWeightings) CHECK(worst[w] < chord / 3);
  CHECK(worst[NormalWeighting::Max] < worst[NormalWeighting::Angle] / 10);
  // The fitted normals (the default) are exact on a sphere whatever the weighting: each as close as
  // Max's (what remains is the Hermite cubic's own error, eq 13).
  for (NormalWeighting w : kWeightings) CHECK(fitted[w] <= worst[NormalWeighting::Max] * 1.01);
}

namespace {

// A spherical cone: the centre (0,0,0), the pole (0,0,1) and n points of the unit circle in z = 0;
// tetrahedra (centre, e_i, e_i+1, pole); tag 1 on the sphere (e_i, e_i+1, pole), tag 2 on the disk.
TetMesh spherical_cone(int n) {
  MeshData data;
  data.dim = 3;
  data.points = {{0, 0, 0}, {0, 0, 1}};
  for (int i = 0; i < n; ++i) data.points.push_back({std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n), 0});
  for (int i = 0; i < n; ++i) {
    const int e0 = 2 + i, e1 = 2 + (i + 1) % n;
    for (int v : {0, e0, e1, 1}) data.elements.push_back(v);
    data.element_tags.push_back(1);
    for (int v : {e0, e1, 1}) data.facets.push_back(v);
    data.facet_tags.push_back(1);
    for (int v : {0, e1, e0}) data.facets.push_back(v);
    data.facet_tags.push_back(2);
  }
  std::vector<std::string> warnings;
  return TetMesh::from_data(data, warnings);
}

}  // namespace

TEST_CASE("where two tags meet: the shapes' intersection, or Hermite in the plane of the crease", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // With both shapes: the equator edges' points are on the circle exactly, the others on their shape.
  {
    TetMesh mesh = spherical_cone(8);
    require_valid(mesh, "cone");
    mesh.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
    mesh.set_surface(2, SurfaceShape::plane({0, 0, 0}, {0, 0, -1}));
    std::size_t n_equator = 0;
    for (const auto& e : boundary_edges(mesh)) {
      const int t = mesh.boundary_face(e[0]).tet, k = local_edge(mesh, t, e[1], e[2]);
      const SplitPoint sp = surface_split_point(mesh, t, k);
      const bool equator = e[1] >= 2 && e[2] >= 2;
      if (equator) {
        ++n_equator;
        CHECK(sp.placement == SplitPlacement::ShapeIntersection);
        CHECK(sp.point[2] == 0.0);
        CHECK(radius_of(sp.point) == Approx(1.0).epsilon(1e-15));
        // The nearest point of the circle to the chord midpoint: the arc's midpoint.
        const Point3 m = on_unit_sphere(midpoint(mesh.point(e[1]), mesh.point(e[2])));
        CHECK(distance(sp.point, m) < 1e-15);
      } else {
        CHECK(sp.placement == SplitPlacement::ExactSurface);
        if (e[1] == 0) CHECK(sp.point[2] == 0.0);
        else CHECK(radius_of(sp.point) == Approx(1.0).epsilon(1e-15));
      }
    }
    CHECK(n_equator == 8);
    // Split them all, checking after each.
    BoundaryEnrichmentOptions options;
    options.max_passes = 2;
    set_uniform_density(mesh, 0.3);
    BoundaryEnricher enricher(mesh, options);
    step_checked(enricher, mesh, "cone with shapes");
    CHECK(enricher.n_splits() > 8);
    CHECK(enricher.n_placed(SplitPlacement::ChordInversion) + enricher.n_placed(SplitPlacement::PartInversion) == 0);
    for (int v : boundary_vertices(mesh)) {
      const Point3& p = mesh.point(v);
      if (v == 0) continue;
      CHECK((p[2] == 0.0 || std::abs(radius_of(p) - 1) < 1e-15));
    }
  }
  // Without shapes: the equator is a crease (two tags, 90 + degrees); its flat side gives Gamma, the
  // sector normals its tangents. Error against n: order ~4, against the chord's 2.
  std::vector<double> h, chord_error, hermite_error;
  for (int n : {8, 16, 32, 64}) {
    TetMesh mesh = spherical_cone(n);
    double chord = 0, hermite = 0;
    for (const auto& e : boundary_edges(mesh)) {
      if (e[1] < 2 || e[2] < 2) continue;
      const int t = mesh.boundary_face(e[0]).tet, k = local_edge(mesh, t, e[1], e[2]);
      int fa, fb;
      REQUIRE(edge_boundary_faces(mesh, t, k, &fa, &fb));
      CHECK(is_crease(mesh, fa, fb));
      const SplitPoint sp = surface_split_point(mesh, t, k);
      CHECK(sp.placement == SplitPlacement::HermiteCrease);
      CHECK(sp.point[2] == 0.0);
      chord = std::max(chord, 1 - radius_of(midpoint(mesh.point(e[1]), mesh.point(e[2]))));
      hermite = std::max(hermite, std::abs(radius_of(sp.point) - 1));
    }
    h.push_back(2 * std::sin(kPi / n));
    chord_error.push_back(chord);
    hermite_error.push_back(hermite);
  }
  const double chord_order = fitted_order(h, chord_error), hermite_order = fitted_order(h, hermite_error);
  INFO("crease z = 0 of the spherical cone, n = 8..64: chord errors " << chord_error[0] << " .. " << chord_error[3] << " (order " << chord_order
                                                                       << "), hermite crease " << hermite_error[0] << " .. " << hermite_error[3]
                                                                       << " (order " << hermite_order << ")");
  CHECK(chord_order == Approx(2.0).margin(0.05));
  CHECK(hermite_order > 3.5);
  CHECK(hermite_error[0] < chord_error[0] / 10);
}

TEST_CASE("shape_intersection_point on pairs of shapes", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  bool ok = false;
  const SurfaceShape unit_sphere = SurfaceShape::sphere({0, 0, 0}, 1.0);
  // Two spheres: the circle in the radical plane x = 0.5, radius sqrt(3)/2.
  Point3 p = shape_intersection_point(unit_sphere, SurfaceShape::sphere({1, 0, 0}, 1.0), {0.4, 0.9, 0.1}, &ok);
  REQUIRE(ok);
  CHECK(p[0] == Approx(0.5));
  CHECK(std::hypot(p[1], p[2]) == Approx(std::sqrt(3.0) / 2));
  // A plane across a cylinder's axis: the circle.
  const SurfaceShape cylinder = SurfaceShape::cylinder({0, 0, 0}, {0, 0, 1}, 0.5);
  p = shape_intersection_point(SurfaceShape::plane({0, 0, 2}, {0, 0, 1}), cylinder, {0.3, 0.3, 1.9}, &ok);
  REQUIRE(ok);
  CHECK(p[2] == 2.0);
  CHECK(std::hypot(p[0], p[1]) == Approx(0.5));
  // Gauss-Newton: a tilted plane across the cylinder (an ellipse), a sphere around the cylinder.
  const SurfaceShape tilted = SurfaceShape::plane({0, 0, 0}, {0, std::sin(0.4), std::cos(0.4)});
  p = shape_intersection_point(tilted, cylinder, {0.45, 0.1, 0.05}, &ok);
  REQUIRE(ok);
  CHECK(std::abs(surface_distance(tilted, p)) < 1e-14);
  CHECK(std::abs(surface_distance(cylinder, p)) < 1e-14);
  CHECK(distance(p, {0.45, 0.1, 0.05}) < 0.2);
  p = shape_intersection_point(SurfaceShape::sphere({0, 0, 0}, 1.0), cylinder, {0.5, 0.1, 0.8}, &ok);
  REQUIRE(ok);
  CHECK(std::abs(radius_of(p) - 1) < 1e-14);
  CHECK(std::abs(surface_distance(cylinder, p)) < 1e-14);
  // Shapes that do not meet: refused.
  shape_intersection_point(unit_sphere, SurfaceShape::sphere({3, 0, 0}, 1.0), {1.5, 0, 0}, &ok);
  CHECK_FALSE(ok);
  shape_intersection_point(unit_sphere, SurfaceShape{}, {1, 0, 0}, &ok);
  CHECK_FALSE(ok);
}

TEST_CASE("a surface point that would invert a tetrahedron moves part way, or stays at the chord midpoint", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // A ball of 20 tetrahedra around the centre, the centre pushed almost onto a face: a concave shape
  // for the tag (a sphere centred far out beyond that face, through its vertices) pulls the face's
  // edge points inwards, past the centre's height above the face's plane when pushed far enough.
  for (const double push : {0.995, 0.9999}) {
    TetMesh mesh = icosphere_ball(0);
    const BoundaryFace& bf = mesh.boundary_face(0);
    Point3 centroid = {0, 0, 0};
    for (int v : bf.v)
      for (int i = 0; i < 3; ++i) centroid[static_cast<std::size_t>(i)] += mesh.point(v)[static_cast<std::size_t>(i)] / 3;
    mesh.set_point(0, {push * centroid[0], push * centroid[1], push * centroid[2]});
    require_valid(mesh, "pushed centre");
    const Point3 far = {12 * centroid[0], 12 * centroid[1], 12 * centroid[2]};
    const SurfaceShape concave = SurfaceShape::sphere(far, distance(far, mesh.point(bf.v[0])));
    mesh.set_surface(1, concave);
    const int t = bf.tet, k = local_edge(mesh, t, bf.v[0], bf.v[1]);
    const Point3 mid = midpoint(mesh.point(bf.v[0]), mesh.point(bf.v[1]));
    const Point3 target = project_to_surface(concave, mid);
    REQUIRE(can_split_edge(mesh, t, k, &target) == Refusal::Inversion);
    const SplitPoint sp = surface_split_point(mesh, t, k);
    CHECK(can_split_edge(mesh, t, k, &sp.point) == Refusal::None);
    if (push == 0.995) {
      CHECK(sp.placement == SplitPlacement::PartInversion);
      const double fraction = distance(sp.point, mid) / distance(target, mid);
      INFO("the point went " << fraction << " of the way to the surface");
      CHECK((fraction == Approx(0.5) || fraction == Approx(0.25) || fraction == Approx(0.125)));
    } else {
      CHECK(sp.placement == SplitPlacement::ChordInversion);
      CHECK(sp.point == mid);
    }
    // The driver reports the fallbacks in the events' detail.
    DetailCounter details;
    set_uniform_density(mesh, 0.5);  // every face is too large
    BoundaryEnrichmentOptions options;
    options.max_passes = 1;
    BoundaryEnricher enricher(mesh, options, &details);
    step_checked(enricher, mesh, "pushed centre");
    CHECK(enricher.n_placed(SplitPlacement::ChordInversion) + enricher.n_placed(SplitPlacement::PartInversion) > 0);
    CHECK(details.applied["chord: would invert"] == enricher.n_placed(SplitPlacement::ChordInversion));
    CHECK(details.applied["part way: would invert"] == enricher.n_placed(SplitPlacement::PartInversion));
  }
}

TEST_CASE("BoundaryEnricher: stepping and running give the same mesh, the ratio rule alone", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh a = icosphere_ball(1), b = icosphere_ball(1);
  set_uniform_density(a, 0.25);
  set_uniform_density(b, 0.25);
  OperationCounter ca, cb;
  BoundaryEnricher ra(a, {}, &ca);
  ra.run();
  BoundaryEnricher rb(b, {}, &cb);
  std::size_t steps = 0;
  while (rb.step() != StepStatus::Done) ++steps;
  CHECK(steps == ra.n_splits() + ra.n_refused());
  CHECK(evomesh_test::mesh_difference(a, b) == "");
  CHECK(ca.applied(OperationKind::BoundarySplit) == ra.n_splits());
  CHECK(cb.applied(OperationKind::BoundarySplit) == rb.n_splits());
  require_valid(a, "run");

  // Without rho only the ratio rule marks: one stretched face pair on the icosphere is split until no
  // face has its longest edge over twice its shortest.
  TetMesh mesh = icosphere_ball(1);
  const std::size_t n0 = mesh.n_vertices();
  BoundaryEnricher none(mesh);
  none.run();
  CHECK(none.n_splits() == 0);  // level 1 faces are nearly equilateral
  CHECK(none.n_passes() == 0);
  // Stretch the mesh along z: faces near the poles stay, faces near the equator get long in z.
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    Point3 p = mesh.point(v);
    p[2] *= 4;
    mesh.set_point(v, p);
  }
  require_valid(mesh, "stretched");
  auto ratio_marked = [](const TetMesh& m) {
    std::size_t n = 0;
    for (int f = 0; f < static_cast<int>(m.n_boundary_faces()); ++f) n += is_marked_face(m, f);
    return n;
  };
  const std::size_t marked_before = ratio_marked(mesh), faces_before = mesh.n_boundary_faces();
  REQUIRE(marked_before > 0);
  BoundaryEnricher stretched(mesh);
  step_checked(stretched, mesh, "stretched");
  CHECK(stretched.n_passes() == 1);  // the ratio rule in the first pass only, and no rho
  CHECK(stretched.n_splits() > 0);
  CHECK(mesh.n_vertices() == n0 + stretched.n_splits());
  const std::size_t marked_after = ratio_marked(mesh);
  INFO("icosphere level 1 stretched 4x in z, ratio rule alone: " << marked_before << " of " << faces_before << " faces marked; one pass, "
                                                                 << stretched.n_splits() << " splits: " << marked_after << " of "
                                                                 << mesh.n_boundary_faces() << " marked");
  CHECK(marked_after * faces_before < marked_before * mesh.n_boundary_faces());  // a smaller share
}

TEST_CASE("enrich_surface_then_volume on a sphere with its shape", "[core3d][boundary_enrichment][enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = icosphere_ball(1);
  mesh.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
  set_uniform_density(mesh, 0.3);
  DetailCounter details;
  const SurfaceThenVolumeReport report = enrich_surface_then_volume(mesh, {}, {}, &details);
  require_valid(mesh, "surface then volume");
  CHECK(report.boundary_splits == 200);
  CHECK(report.insertions > 100);
  // Every boundary vertex is on the sphere but those a fallback placed (a flat tetrahedron along the
  // boundary left by the volume refinement would invert): one here.
  double worst = 0;
  std::size_t off = 0;
  for (int v : boundary_vertices(mesh)) {
    const double d = std::abs(radius_of(mesh.point(v)) - 1);
    off += d > 1e-12;
    if (d <= 1e-12) worst = std::max(worst, d);
  }
  const std::size_t fallbacks = details.applied["part way: would invert"] + details.applied["chord: would invert"];
  std::size_t splits = 0;
  for (const auto& entry : details.applied) splits += entry.second;
  INFO(report.boundary_splits << " surface splits in " << report.boundary_passes << " passes, then " << report.insertions << " insertions and "
                              << report.volume_boundary_splits << " boundary splits; " << mesh.n_tets() << " tetrahedra; " << fallbacks
                              << " fallbacks (" << details.applied["part way: would invert"] << " part way), " << off
                              << " boundary vertices off the sphere");
  CHECK(splits == report.boundary_splits + report.volume_boundary_splits);
  CHECK(details.applied["exact surface"] + fallbacks == splits);
  CHECK(off <= fallbacks);
  CHECK(fallbacks * 100 <= splits);
  CHECK(worst < 1e-12);
}

namespace {

// The shell between the spheres of radius 1 (tag 1, concave seen from the domain) and 2 (tag 2): the
// icosphere of `level` on both, each prism between them cut into three tetrahedra by the diagonals
// through the smaller vertex index of each side (consistent across prisms).
TetMesh spherical_shell(int level) {
  const MeshData ball = icosphere_ball_data(level);
  const int n = static_cast<int>(ball.points.size()) - 1;  // the centre, vertex 0 of the ball, is left out
  MeshData data;
  data.dim = 3;
  for (int scale : {1, 2})
    for (int v = 1; v <= n; ++v) {
      const Point3& x = ball.points[static_cast<std::size_t>(v)];
      data.points.push_back({scale * x[0], scale * x[1], scale * x[2]});
    }
  auto add_tet = [&](std::array<int, 4> t) {
    const auto& x = data.points;
    if (orient3d(x[static_cast<std::size_t>(t[0])], x[static_cast<std::size_t>(t[1])], x[static_cast<std::size_t>(t[2])], x[static_cast<std::size_t>(t[3])]) !=
        Orientation::Positive)
      std::swap(t[0], t[1]);
    for (int v : t) data.elements.push_back(v);
    data.element_tags.push_back(1);
  };
  for (std::size_t f = 0; f < ball.n_facets(); ++f) {
    std::array<int, 3> b = {ball.facets[3 * f] - 1, ball.facets[3 * f + 1] - 1, ball.facets[3 * f + 2] - 1};
    for (int v : b) data.facets.push_back(v);
    data.facet_tags.push_back(1);
    for (int v : b) data.facets.push_back(v + n);
    data.facet_tags.push_back(2);
    std::sort(b.begin(), b.end());  // p < q < r; the outer copies p' q' r' keep the order
    const int p = b[0], q = b[1], r = b[2];
    add_tet({p, q, r, r + n});
    add_tet({p, q, q + n, r + n});
    add_tet({p, p + n, q + n, r + n});
  }
  std::vector<std::string> warnings;
  TetMesh mesh = TetMesh::from_data(data, warnings);
  return mesh;
}

}  // namespace

TEST_CASE("a spherical shell: new points on the concave inner sphere and the outer one", "[core3d][boundary_enrichment]") {
  evomesh_test::FloatingPointTrap trap;
  // Without shapes the inner sphere's Hermite points bulge into the domain, towards the centre.
  {
    TetMesh mesh = spherical_shell(2);
    require_valid(mesh, "shell");
    double chord = 0, hermite = 0;
    std::size_t n_inner = 0;
    for (const auto& e : boundary_edges(mesh)) {
      const Point3 &p = mesh.point(e[1]), &q = mesh.point(e[2]);
      const double radius = radius_of(p);
      const int t = mesh.boundary_face(e[0]).tet, k = local_edge(mesh, t, e[1], e[2]);
      const SplitPoint sp = surface_split_point(mesh, t, k);
      CHECK(sp.placement == SplitPlacement::Hermite);
      chord = std::max(chord, std::abs(radius_of(midpoint(p, q)) / radius - 1));
      hermite = std::max(hermite, std::abs(radius_of(sp.point) / radius - 1));
      if (radius < 1.5) ++n_inner;
    }
    CHECK(n_inner == 480);
    CHECK(hermite < chord / 10);
  }
  // With the shapes: every new boundary point on its sphere, by the BoundaryEnricher and by the
  // volume Enricher after it.
  TetMesh mesh = spherical_shell(2);
  mesh.set_surface(1, SurfaceShape::sphere({0, 0, 0}, 1.0));
  mesh.set_surface(2, SurfaceShape::sphere({0, 0, 0}, 2.0));
  set_uniform_density(mesh, 0.3);
  DetailCounter details;
  BoundaryEnricher surface(mesh, {}, &details);
  step_checked(surface, mesh, "shell");
  CHECK(surface.n_splits() > 300);
  CHECK(surface.n_placed(SplitPlacement::ExactSurface) == surface.n_splits());
  auto worst_off = [](const TetMesh& m, std::size_t* off) {
    double worst = 0;
    *off = 0;
    for (int v : boundary_vertices(m)) {
      const double r = radius_of(m.point(v));
      const double d = std::min(std::abs(r - 1), std::abs(r / 2 - 1));
      if (d > 1e-12) ++*off;
      else worst = std::max(worst, d);
    }
    return worst;
  };
  std::size_t off = 0;
  CHECK(worst_off(mesh, &off) < 1e-12);
  CHECK(off == 0);
  compute_boundary_density(mesh);
  EnrichmentOptions options;
  Enricher volume(mesh, options, &details);
  volume.run();
  require_valid(mesh, "shell after volume enrichment");
  const double worst = worst_off(mesh, &off);
  const std::size_t fallbacks = volume.n_placed(SplitPlacement::PartInversion) + volume.n_placed(SplitPlacement::ChordInversion);
  INFO(surface.n_splits() << " surface splits at rho 0.3, then " << volume.n_insertions() << " insertions, " << volume.n_boundary_splits()
                          << " boundary splits (" << fallbacks << " fallbacks); " << mesh.n_tets() << " tetrahedra, " << off
                          << " boundary vertices off their sphere");
  CHECK(worst < 1e-12);
  CHECK(off <= fallbacks);
  CHECK(fallbacks * 100 <= volume.n_boundary_splits() + 1);
}
