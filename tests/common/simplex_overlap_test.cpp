// The overlap kernels of the conservative transfer (common/simplex_overlap.h): exact values where
// they are known by hand, the degenerate configurations remeshing produces (identical, touching,
// nested, shared and coplanar faces), conservation over pairs of partitions of one domain (every row
// and column of the overlap matrix sums to the element's own integrals), and a randomized stress test
// checked against symmetry, bounds and a Monte-Carlo estimate. All seeds are fixed.
//
// Every overlap of those tests is computed by overlap(a, b), which asks the three entries for it
// (triangle_overlap / tetrahedron_overlap, simplex_overlap<Dim>, and prepared_overlap of freshly
// prepared simplices) and requires the same bits from all three: the prepared kernel is checked on
// every configuration here. The tests of PreparedSimplex itself, of simplices prepared once and
// reused over many pairs, and of exactly shared vertices follow them.
#include "common/simplex_overlap.h"

#include "common/predicates.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace evomesh;

namespace {

using evomesh_test::FloatingPointTrap;
using Triangle = std::array<Point3, 3>;
using Tetrahedron = std::array<Point3, 4>;
template <int Dim>
using SimplexPoints = std::array<Point3, Dim + 1>;

Overlap integrals(const Triangle& t) { return triangle_integrals(t); }
Overlap integrals(const Tetrahedron& t) { return tetrahedron_integrals(t); }

Overlap& operator+=(Overlap& sum, const Overlap& o) {
  sum.measure += o.measure;
  sum.moment = add(sum.moment, o.moment);
  return sum;
}

// Relative agreement of two overlaps: the measures to rel of the expected measure, the moments to
// rel of the expected moment's norm (every moment tested here is far from 0).
bool agrees(const Overlap& got, const Overlap& expected, double rel) {
  return std::fabs(got.measure - expected.measure) <= rel * expected.measure &&
         norm(sub(got.moment, expected.moment)) <= rel * norm(expected.moment);
}

std::string describe(const Overlap& o) {
  char text[160];
  std::snprintf(text, sizeof text, "measure %.17g moment (%.17g, %.17g, %.17g)", o.measure, o.moment[0],
                o.moment[1], o.moment[2]);
  return text;
}

Overlap expected(double measure, const Point3& centroid) { return Overlap{measure, times(measure, centroid)}; }

// The same bits (not only ==, which would take -0 for 0).
bool same_bits(const Overlap& a, const Overlap& b) {
  return std::memcmp(&a.measure, &b.measure, sizeof(double)) == 0 &&
         std::memcmp(a.moment.data(), b.moment.data(), sizeof(Point3)) == 0;
}

// The overlap by each entry of the API, which must agree to the bit.
template <int Dim>
Overlap checked_overlap(const SimplexPoints<Dim>& a, const SimplexPoints<Dim>& b, const Overlap& by_name) {
  const Overlap generic = simplex_overlap<Dim>(a, b);
  const Overlap prepared = prepared_overlap(prepare_simplex<Dim>(a), prepare_simplex<Dim>(b));
  INFO("by name " << describe(by_name) << ", simplex_overlap " << describe(generic) << ", prepared "
                  << describe(prepared));
  REQUIRE(same_bits(generic, by_name));
  REQUIRE(same_bits(prepared, by_name));
  return by_name;
}
Overlap overlap(const Triangle& a, const Triangle& b) { return checked_overlap<2>(a, b, triangle_overlap(a, b)); }
Overlap overlap(const Tetrahedron& a, const Tetrahedron& b) {
  return checked_overlap<3>(a, b, tetrahedron_overlap(a, b));
}

Point3 p2(double x, double y) { return {x, y, 0.0}; }

// ---- Partitions of the unit square and of the unit cube -------------------------------------------

std::vector<Triangle> square_split_by_main_diagonal() {
  return {{p2(0, 0), p2(1, 0), p2(1, 1)}, {p2(0, 0), p2(1, 1), p2(0, 1)}};
}

std::vector<Triangle> square_split_by_other_diagonal() {
  return {{p2(0, 0), p2(1, 0), p2(0, 1)}, {p2(1, 0), p2(1, 1), p2(0, 1)}};
}

// n x n squares, each cut along the same diagonal.
std::vector<Triangle> regular_grid(int n) {
  std::vector<Triangle> triangles;
  auto at_grid = [n](int i, int j) { return p2(double(i) / n, double(j) / n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      triangles.push_back({at_grid(i, j), at_grid(i + 1, j), at_grid(i + 1, j + 1)});
      triangles.push_back({at_grid(i, j), at_grid(i + 1, j + 1), at_grid(i, j + 1)});
    }
  return triangles;
}

// The n x n grid with its points moved at random (interior points freely by up to 0.2 of a cell,
// boundary points along the boundary only, corners fixed), each quadrilateral cut along its Delaunay
// diagonal: the same square, triangulated with nothing in common with a regular grid but the corners.
std::vector<Triangle> perturbed_delaunay_grid(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> shift(-0.2 / n, 0.2 / n);
  std::vector<Point3> points((n + 1) * (n + 1));
  auto index = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      Point3 p = p2(double(i) / n, double(j) / n);
      if (i != 0 && i != n) p[0] += shift(random);
      if (j != 0 && j != n) p[1] += shift(random);
      points[at(index(i, j))] = p;
    }
  std::vector<Triangle> triangles;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Point3 &p00 = points[at(index(i, j))], &p10 = points[at(index(i + 1, j))];
      const Point3 &p11 = points[at(index(i + 1, j + 1))], &p01 = points[at(index(i, j + 1))];
      if (incircle(p00.data(), p10.data(), p11.data(), p01.data()) == Orientation::Positive) {
        triangles.push_back({p00, p10, p01});
        triangles.push_back({p10, p11, p01});
      } else {
        triangles.push_back({p00, p10, p11});
        triangles.push_back({p00, p11, p01});
      }
    }
  return triangles;
}

const std::array<Point3, 8> kCubeCorners = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                             {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}};

// Corner index from bits x, y, z.
const Point3& corner(int x, int y, int z) { return kCubeCorners[at(x + 2 * y + 4 * z)]; }

// The six Kuhn (Freudenthal) tetrahedra of a box: from `low`, one step along each axis in the
// order of a permutation, to the opposite corner.
void append_kuhn_box(const Point3& low, const Point3& high, std::vector<Tetrahedron>& tetrahedra) {
  int axes[3] = {0, 1, 2};
  do {
    Tetrahedron t;
    t[0] = low;
    for (int step = 0; step < 3; ++step) {
      t[at(step + 1)] = t[at(step)];
      t[at(step + 1)][at(axes[step])] = high[at(axes[step])];
    }
    tetrahedra.push_back(t);
  } while (std::next_permutation(axes, axes + 3));
}

std::vector<Tetrahedron> cube_kuhn() {
  std::vector<Tetrahedron> tetrahedra;
  append_kuhn_box({0, 0, 0}, {1, 1, 1}, tetrahedra);
  return tetrahedra;
}

// Four corner tetrahedra cut off at alternate corners and the regular tetrahedron left between them.
std::vector<Tetrahedron> cube_five() {
  return {{corner(1, 0, 0), corner(0, 0, 0), corner(1, 1, 0), corner(1, 0, 1)},
          {corner(0, 1, 0), corner(0, 0, 0), corner(0, 1, 1), corner(1, 1, 0)},
          {corner(0, 0, 1), corner(0, 0, 0), corner(1, 0, 1), corner(0, 1, 1)},
          {corner(1, 1, 1), corner(1, 1, 0), corner(0, 1, 1), corner(1, 0, 1)},
          {corner(0, 0, 0), corner(1, 1, 0), corner(1, 0, 1), corner(0, 1, 1)}};
}

// Each face of the cube cut into two triangles, each triangle coned to the centre: 12 tetrahedra.
std::vector<Tetrahedron> cube_coned_to_centre() {
  const Point3 centre{0.5, 0.5, 0.5};
  std::vector<Tetrahedron> tetrahedra;
  for (int axis = 0; axis < 3; ++axis)
    for (int level = 0; level < 2; ++level) {
      Point3 quad[4];
      for (int k = 0; k < 4; ++k) {
        const int u = k == 1 || k == 2, v = k >= 2;  // (0,0) (1,0) (1,1) (0,1) around the face
        int bits[3];
        bits[axis] = level;
        bits[(axis + 1) % 3] = u;
        bits[(axis + 2) % 3] = v;
        quad[k] = corner(bits[0], bits[1], bits[2]);
      }
      tetrahedra.push_back({quad[0], quad[1], quad[2], centre});
      tetrahedra.push_back({quad[0], quad[2], quad[3], centre});
    }
  return tetrahedra;
}

// The n x n x n grid of the unit cube in Kuhn tetrahedra, its points moved at random by up to
// `amplitude` of a cell (boundary points within their boundary planes): a conforming mesh, since the
// Kuhn split of a cell and of its neighbour cut their shared face along the same diagonal.
std::vector<Tetrahedron> perturbed_kuhn_grid(int n, double amplitude, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> shift(-amplitude / n, amplitude / n);
  std::vector<Point3> points((n + 1) * (n + 1) * (n + 1));
  auto index = [n](int i, int j, int k) { return (i * (n + 1) + j) * (n + 1) + k; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const int grid[3] = {i, j, k};
        Point3 p;
        for (int d = 0; d < 3; ++d) {
          p[at(d)] = double(grid[d]) / n;
          if (grid[d] != 0 && grid[d] != n) p[at(d)] += shift(random);
        }
        points[at(index(i, j, k))] = p;
      }
  std::vector<Tetrahedron> tetrahedra;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        int axes[3] = {0, 1, 2};
        do {
          int step_at[3] = {i, j, k};
          Tetrahedron t;
          t[0] = points[at(index(i, j, k))];
          for (int step = 0; step < 3; ++step) {
            ++step_at[axes[step]];
            t[at(step + 1)] = points[at(index(step_at[0], step_at[1], step_at[2]))];
          }
          tetrahedra.push_back(t);
        } while (std::next_permutation(axes, axes + 3));
      }
  return tetrahedra;
}

// x -> offset + scale * x on every vertex: the same partition elsewhere, exactly conforming still
// (a shared vertex maps to one point).
template <std::size_t N>
std::vector<std::array<Point3, N>> moved(std::vector<std::array<Point3, N>> elements, const Point3& offset,
                                         double scale) {
  for (auto& e : elements)
    for (Point3& p : e) p = add(offset, times(scale, p));
  return elements;
}

// Every pair of elements of two partitions of one domain: each row (an element of `first` against
// all of `second`) and each column sum to that element's integrals, to rel.
template <int Dim>
void check_conservation(const std::vector<SimplexPoints<Dim>>& first, const std::vector<SimplexPoints<Dim>>& second,
                        double domain_measure, double rel) {
  std::vector<Overlap> row_sum(first.size()), column_sum(second.size());
  Overlap total;
  for (std::size_t i = 0; i < first.size(); ++i)
    for (std::size_t j = 0; j < second.size(); ++j) {
      const Overlap o = overlap(first[i], second[j]);
      REQUIRE(o.measure >= 0.0);
      REQUIRE(o.measure <= std::min(integrals(first[i]).measure, integrals(second[j]).measure) * (1 + 1e-12));
      row_sum[i] += o;
      column_sum[j] += o;
      total += o;
    }
  for (std::size_t i = 0; i < first.size(); ++i) {
    INFO("element " << i << " of the first partition: " << describe(row_sum[i]) << " expected "
                    << describe(integrals(first[i])));
    CHECK(agrees(row_sum[i], integrals(first[i]), rel));
  }
  for (std::size_t j = 0; j < second.size(); ++j) {
    INFO("element " << j << " of the second partition: " << describe(column_sum[j]) << " expected "
                    << describe(integrals(second[j])));
    CHECK(agrees(column_sum[j], integrals(second[j]), rel));
  }
  CHECK(total.measure == Approx(domain_measure).epsilon(rel));
}

template <int Dim>
void check_is_partition(const std::vector<SimplexPoints<Dim>>& elements, double domain_measure) {
  double sum = 0.0;
  for (const auto& e : elements) {
    REQUIRE(integrals(e).measure > 0.0);
    sum += integrals(e).measure;
  }
  REQUIRE(sum == Approx(domain_measure).epsilon(1e-14));
}

// ---- Random tetrahedra -------------------------------------------------------------------------

struct RandomTetrahedra {
  std::mt19937 random;
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  explicit RandomTetrahedra(unsigned seed) : random(seed) {}

  Point3 point() { return {unit(random), unit(random), unit(random)}; }
  Point3 lattice_point() {  // on {0, 1/4, ..., 1}^3: exact coincidences and coplanarities
    std::uniform_int_distribution<int> step(0, 4);
    return {step(random) / 4.0, step(random) / 4.0, step(random) / 4.0};
  }
  int index(int n) { return std::uniform_int_distribution<int>(0, n - 1)(random); }

  // Relative to a regular tetrahedron of the same longest edge (1 for it, 0 when flat).
  static double shape(const Tetrahedron& t) {
    double longest = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) longest = std::max(longest, norm(sub(t[at(i)], t[at(j)])));
    if (longest == 0.0) return 0.0;  // coincident lattice points
    return 6.0 * std::sqrt(2.0) * tetrahedron_integrals(t).measure / (longest * longest * longest);
  }

  // Fills the unset corners (from `first` on) with points from `make` until the shape is decent:
  // the accuracy checked below is meant for elements a mesh would keep.
  template <typename Make>
  Tetrahedron complete(Tetrahedron t, int first, Make make) {
    do {
      for (int i = first; i < 4; ++i) t[at(i)] = make();
    } while (shape(t) < 0.1);
    return t;
  }
  Tetrahedron any() { return complete({}, 0, [this] { return point(); }); }
  Tetrahedron on_lattice() { return complete({}, 0, [this] { return lattice_point(); }); }

  // A uniform point of t: barycentric coordinates drawn from the flat Dirichlet distribution.
  Point3 point_in(const Tetrahedron& t) {
    std::exponential_distribution<double> exponential(1.0);
    double weight[4], sum = 0.0;
    for (double& w : weight) sum += (w = exponential(random));
    Point3 p{0.0, 0.0, 0.0};
    for (int i = 0; i < 4; ++i) p = add(p, times(weight[i] / sum, t[at(i)]));
    return p;
  }
};

// Vertex k of t replaced by p: the 1-4 split of t at an interior p, numbered so every piece keeps t's
// orientation.
Tetrahedron replace_vertex(Tetrahedron t, int k, const Point3& p) {
  t[at(k)] = p;
  return t;
}

Orientation orientation(const Tetrahedron& t) { return orient3d(t[0].data(), t[1].data(), t[2].data(), t[3].data()); }

// p is in t (boundary included) when no sub-tetrahedron with p for a vertex is oriented against t.
bool inside_tetrahedron(const Tetrahedron& t, const Point3& p) {
  const Orientation against = -orientation(t);
  for (int k = 0; k < 4; ++k)
    if (orientation(replace_vertex(t, k, p)) == against) return false;
  return true;
}

const Tetrahedron kUnitTetrahedron = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
const Triangle kUnitTriangle = {p2(0, 0), p2(1, 0), p2(0, 1)};

Tetrahedron translated(Tetrahedron t, const Point3& shift) {
  for (Point3& p : t) p = add(p, shift);
  return t;
}

}  // namespace

// ---- Exact cases ----------------------------------------------------------------------------------

TEST_CASE("simplex_overlap: identical simplices give their whole integrals", "[simplex_overlap]") {
  FloatingPointTrap trap;
  const Triangle triangle = {p2(0.1, 0.2), p2(1.3, 0.4), p2(0.5, 1.1)};
  const Overlap area = overlap(triangle, triangle);
  CHECK(area.measure == triangle_integrals(triangle).measure);
  CHECK(area.moment == triangle_integrals(triangle).moment);
  CHECK(area.measure == Approx(0.5 * (1.2 * 0.9 - 0.2 * 0.4)).epsilon(1e-15));

  const Tetrahedron tetrahedron = {{{0.1, 0.2, 0.05}, {1.1, 0.1, 0.2}, {0.3, 1.2, 0.1}, {0.2, 0.3, 0.9}}};
  const Overlap volume = overlap(tetrahedron, tetrahedron);
  CHECK(volume.measure == tetrahedron_integrals(tetrahedron).measure);
  CHECK(volume.moment == tetrahedron_integrals(tetrahedron).moment);
  CHECK(tetrahedron_integrals(kUnitTetrahedron).measure == Approx(1.0 / 6.0).epsilon(1e-15));
  CHECK(agrees(tetrahedron_integrals(kUnitTetrahedron), expected(1.0 / 6.0, {0.25, 0.25, 0.25}), 1e-15));

  // The same simplex with its vertices listed in another order (and orientation).
  const Triangle triangle_permuted = {triangle[2], triangle[1], triangle[0]};
  CHECK(agrees(overlap(triangle, triangle_permuted), triangle_integrals(triangle), 1e-14));
  const Tetrahedron tetrahedron_permuted = {tetrahedron[3], tetrahedron[0], tetrahedron[2], tetrahedron[1]};
  CHECK(agrees(overlap(tetrahedron_permuted, tetrahedron), tetrahedron_integrals(tetrahedron), 1e-14));
}

TEST_CASE("simplex_overlap: disjoint and touching simplices overlap by nothing", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // 2D: far apart; sharing the hypotenuse; sharing a vertex; sharing part of an edge's line.
  const Triangle far = {p2(3, 3), p2(4, 3), p2(3, 4)};
  const Triangle across_hypotenuse = {p2(1, 1), p2(0, 1), p2(1, 0)};
  const Triangle at_vertex = {p2(1, 0), p2(2, 0), p2(1.5, 1)};
  const Triangle below_edge = {p2(0.25, 0), p2(0.5, -1), p2(2, 0)};
  for (const Triangle& other : {far, across_hypotenuse, at_vertex, below_edge}) {
    CHECK(overlap(kUnitTriangle, other).measure == 0.0);
    CHECK(overlap(other, kUnitTriangle).measure == 0.0);
  }

  // 3D: far apart; across the face x + y + z = 1; along an edge; at a vertex; below the face z = 0
  // sharing part of it; and an edge of the other crossing an edge of the unit tetrahedron at its
  // midpoint, where no face plane separates them (the clipping has to find the empty intersection).
  const Tetrahedron far3 = translated(kUnitTetrahedron, {2, 0, 0});
  const Tetrahedron across_face = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}};
  const Tetrahedron along_edge = {{{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 1, 1}}};
  const Tetrahedron at_vertex3 = {{{1, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 0, 1}}};
  const Tetrahedron below_face = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}}};
  const Tetrahedron crossing_edges = {{{0.5, 0.5, -1}, {0.5, 0.5, 1}, {1, 1, 0}, {1.2, 0.8, 0.1}}};
  for (const Tetrahedron& other : {far3, across_face, along_edge, at_vertex3, below_face}) {
    CHECK(overlap(kUnitTetrahedron, other).measure == 0.0);
    CHECK(overlap(other, kUnitTetrahedron).measure == 0.0);
  }
  CHECK(overlap(kUnitTetrahedron, crossing_edges).measure <= 1e-15);
  CHECK(overlap(crossing_edges, kUnitTetrahedron).measure <= 1e-15);

  // Flat input overlaps nothing.
  const Tetrahedron flat = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};
  CHECK(overlap(kUnitTetrahedron, flat).measure == 0.0);
  CHECK(overlap(kUnitTriangle, {p2(0, 0), p2(1, 1), p2(2, 2)}).measure == 0.0);
}

TEST_CASE("simplex_overlap: a simplex inside another gives the inner one's integrals", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // Strictly inside, and inside with a shared corner and coplanar faces (the corner simplex scaled
  // by 1/2 from the origin).
  const Triangle inner = {p2(0.1, 0.1), p2(0.5, 0.2), p2(0.2, 0.6)};
  const Triangle corner_half = {p2(0, 0), p2(0.5, 0), p2(0, 0.5)};
  for (const Triangle& t : {inner, corner_half}) {
    CHECK(overlap(kUnitTriangle, t).measure == triangle_integrals(t).measure);
    CHECK(overlap(t, kUnitTriangle).moment == triangle_integrals(t).moment);
  }
  CHECK(agrees(overlap(kUnitTriangle, corner_half), expected(0.125, {1.0 / 6, 1.0 / 6, 0}), 1e-15));

  const Tetrahedron inner3 = {{{0.1, 0.1, 0.1}, {0.5, 0.1, 0.1}, {0.1, 0.5, 0.1}, {0.1, 0.1, 0.5}}};
  const Tetrahedron corner_half3 = {{{0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}}};
  for (const Tetrahedron& t : {inner3, corner_half3}) {
    CHECK(overlap(kUnitTetrahedron, t).measure == tetrahedron_integrals(t).measure);
    CHECK(overlap(t, kUnitTetrahedron).moment == tetrahedron_integrals(t).moment);
  }
  CHECK(agrees(overlap(corner_half3, kUnitTetrahedron), expected(1.0 / 48, {0.125, 0.125, 0.125}), 1e-15));
}

TEST_CASE("simplex_overlap: hand-computed triangle overlaps", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // The mirror image in x = 1/2: the triangle (0,0) (1,0) (1/2,1/2).
  const Triangle mirror = {p2(1, 0), p2(0, 0), p2(1, 1)};
  CHECK(agrees(overlap(kUnitTriangle, mirror), expected(0.25, {0.5, 1.0 / 6, 0}), 1e-15));
  // A large triangle whose top edge is y = 1/2: the trapezoid (0,0) (1,0) (1/2,1/2) (0,1/2), the unit
  // triangle less its top corner (area 1/8, centroid (1/6, 2/3)).
  const Triangle below_half = {p2(-10, 0.5), p2(-10, -10), p2(10, 0.5)};
  const Overlap trapezoid{0.375, {1.0 / 6 - 1.0 / 48, 1.0 / 6 - 1.0 / 12, 0}};
  CHECK(agrees(overlap(kUnitTriangle, below_half), trapezoid, 1e-15));
  // The point reflection through the centroid: a hexagon of 2/3 of the area, same centroid.
  const Triangle reflected = {p2(2.0 / 3, 2.0 / 3), p2(-1.0 / 3, 2.0 / 3), p2(2.0 / 3, -1.0 / 3)};
  CHECK(agrees(overlap(kUnitTriangle, reflected), expected(1.0 / 3, {1.0 / 3, 1.0 / 3, 0}), 1e-15));

  // The orientation of either argument does not matter, nor does their order.
  for (const Triangle& b : {mirror, below_half, reflected}) {
    const Overlap reference = overlap(kUnitTriangle, b);
    const Triangle a_reversed = {kUnitTriangle[0], kUnitTriangle[2], kUnitTriangle[1]};
    const Triangle b_reversed = {b[1], b[0], b[2]};
    CHECK(agrees(overlap(a_reversed, b), reference, 1e-14));
    CHECK(agrees(overlap(kUnitTriangle, b_reversed), reference, 1e-14));
    CHECK(agrees(overlap(a_reversed, b_reversed), reference, 1e-14));
    // Swapped, the large triangle is the one clipped: its crossings are rounded to its size, 20.
    CHECK(agrees(overlap(b, kUnitTriangle), reference, 1e-14));
  }
  // z is ignored.
  const Triangle lifted = {Point3{1, 0, 5}, Point3{0, 0, -3}, Point3{1, 1, 2}};
  CHECK(agrees(overlap(kUnitTriangle, lifted), expected(0.25, {0.5, 1.0 / 6, 0}), 1e-15));
}

TEST_CASE("simplex_overlap: hand-computed tetrahedron overlaps", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // Shifted by 1/2 along x: the corner tetrahedron x >= 1/2 of the unit one, of volume (1/2)^3 / 6.
  const Tetrahedron shifted = translated(kUnitTetrahedron, {0.5, 0, 0});
  CHECK(agrees(overlap(kUnitTetrahedron, shifted), expected(1.0 / 48, {0.625, 0.125, 0.125}), 1e-15));
  // A large tetrahedron whose top face is z = 1/2: the unit one less its top corner (volume 1/48,
  // centroid (1/8, 1/8, 5/8)).
  const Tetrahedron below_half = {{{-10, -10, 0.5}, {30, -10, 0.5}, {-10, 30, 0.5}, {-10, -10, -40}}};
  const Overlap truncated{7.0 / 48, {1.0 / 24 - 0.125 / 48, 1.0 / 24 - 0.125 / 48, 1.0 / 24 - 0.625 / 48}};
  CHECK(agrees(overlap(kUnitTetrahedron, below_half), truncated, 1e-14));
  // The point reflection through the centroid: [0,1/2]^3 between the planes x + y + z = 1/2 and 1,
  // 8 faces (the most two tetrahedra can make), half the volume, the same centroid.
  Tetrahedron reflected;
  for (int i = 0; i < 4; ++i) reflected[at(i)] = sub({0.5, 0.5, 0.5}, kUnitTetrahedron[at(i)]);
  CHECK(agrees(overlap(kUnitTetrahedron, reflected), expected(1.0 / 12, {0.25, 0.25, 0.25}), 1e-15));

  for (const Tetrahedron& b : {shifted, below_half, reflected}) {
    const Overlap reference = overlap(kUnitTetrahedron, b);
    const Tetrahedron a_reversed = {kUnitTetrahedron[1], kUnitTetrahedron[0], kUnitTetrahedron[2], kUnitTetrahedron[3]};
    const Tetrahedron b_reversed = {b[0], b[1], b[3], b[2]};
    CHECK(agrees(overlap(a_reversed, b), reference, 1e-14));
    CHECK(agrees(overlap(kUnitTetrahedron, b_reversed), reference, 1e-14));
    CHECK(agrees(overlap(a_reversed, b_reversed), reference, 1e-14));
    CHECK(agrees(overlap(b, kUnitTetrahedron), reference, 1e-14));
  }
}

// ---- Conservation over partitions -----------------------------------------------------------------

TEST_CASE("simplex_overlap: two triangulations of the square conserve area and moment", "[simplex_overlap]") {
  FloatingPointTrap trap;
  const auto main_diagonal = square_split_by_main_diagonal();
  const auto other_diagonal = square_split_by_other_diagonal();
  check_conservation<2>(main_diagonal, other_diagonal, 1.0, 1e-12);
  check_conservation<2>(other_diagonal, main_diagonal, 1.0, 1e-12);
  // Each pair of the two diagonal splits overlaps in a quarter of the square.
  for (const auto& a : main_diagonal)
    for (const auto& b : other_diagonal) CHECK(overlap(a, b).measure == Approx(0.25).epsilon(1e-15));

  const auto grid = regular_grid(4);
  const auto perturbed = perturbed_delaunay_grid(5, 2024);
  check_is_partition<2>(grid, 1.0);
  check_is_partition<2>(perturbed, 1.0);
  check_conservation<2>(grid, perturbed, 1.0, 1e-12);
  check_conservation<2>(perturbed, grid, 1.0, 1e-12);
  check_conservation<2>(perturbed, perturbed_delaunay_grid(7, 7), 1.0, 1e-12);
  check_conservation<2>(main_diagonal, perturbed, 1.0, 1e-12);
}

// Clipping in absolute coordinates rounded each crossing point to eps * |x|, which for elements of
// size 1e-2 near x = 1e3 broke the sums by 2e-10 relative: the kernels now clip relative to a vertex.
TEST_CASE("simplex_overlap: partitions far from the origin conserve to the same accuracy", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // The moved square is not exactly of area 1e-4 (its corners are rounded): its elements say what it is.
  auto total = [](const auto& elements) {
    double sum = 0.0;
    for (const auto& e : elements) sum += integrals(e).measure;
    return sum;
  };
  const Point3 offset_2d{1000.0, -2000.0, 0.0};
  const auto grid = moved(regular_grid(4), offset_2d, 1e-2);
  const auto perturbed = moved(perturbed_delaunay_grid(5, 2024), offset_2d, 1e-2);
  check_conservation<2>(grid, perturbed, total(grid), 1e-12);
  check_conservation<2>(perturbed, grid, total(grid), 1e-12);

  const Point3 offset_3d{1000.0, -2000.0, 500.0};
  const auto kuhn = moved(perturbed_kuhn_grid(3, 0.15, 99), offset_3d, 1e-2);
  const auto five = moved(cube_five(), offset_3d, 1e-2);
  const auto coned = moved(cube_coned_to_centre(), offset_3d, 1e-2);
  check_conservation<3>(kuhn, five, total(five), 1e-12);
  check_conservation<3>(coned, kuhn, total(five), 1e-12);
}

TEST_CASE("simplex_overlap: tetrahedralisations of the cube conserve volume and moment", "[simplex_overlap]") {
  FloatingPointTrap trap;
  const auto kuhn = cube_kuhn();
  const auto five = cube_five();
  const auto coned = cube_coned_to_centre();
  REQUIRE(kuhn.size() == 6);
  REQUIRE(coned.size() == 12);
  for (const auto* partition : {&kuhn, &five, &coned}) check_is_partition<3>(*partition, 1.0);
  const std::vector<Tetrahedron>* partitions[] = {&kuhn, &five, &coned};
  for (const auto* first : partitions)
    for (const auto* second : partitions) check_conservation<3>(*first, *second, 1.0, 1e-12);

  // Unstructured against structured: a perturbed 3 x 3 x 3 Kuhn grid against the others.
  const auto perturbed = perturbed_kuhn_grid(3, 0.15, 99);
  const auto regular = perturbed_kuhn_grid(2, 0.0, 0);
  check_is_partition<3>(perturbed, 1.0);
  check_is_partition<3>(regular, 1.0);
  check_conservation<3>(perturbed, regular, 1.0, 1e-12);
  check_conservation<3>(perturbed, five, 1.0, 1e-12);
  check_conservation<3>(coned, perturbed, 1.0, 1e-12);
}

TEST_CASE("simplex_overlap: the pieces of a split tetrahedron add up to it", "[simplex_overlap]") {
  FloatingPointTrap trap;
  RandomTetrahedra random(5);
  const Tetrahedron whole = {{{0.1, 0.2, 0.05}, {1.1, 0.1, 0.2}, {0.3, 1.2, 0.1}, {0.2, 0.3, 0.9}}};
  const Overlap whole_integrals = tetrahedron_integrals(whole);

  std::vector<std::vector<Tetrahedron>> splits;
  // 1-4 at random interior points.
  for (int n = 0; n < 3; ++n) {
    const Point3 p = random.point_in(whole);
    splits.push_back({});
    for (int k = 0; k < 4; ++k) splits.back().push_back(replace_vertex(whole, k, p));
  }
  // 1-2 at the midpoint of each edge, and at a random point of one.
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const Point3 m = times(0.5, add(whole[at(i)], whole[at(j)]));
      splits.push_back({replace_vertex(whole, i, m), replace_vertex(whole, j, m)});
    }
  const Point3 on_edge = add(whole[1], times(0.3141, sub(whole[2], whole[1])));
  splits.push_back({replace_vertex(whole, 1, on_edge), replace_vertex(whole, 2, on_edge)});

  // Other tetrahedra against the whole and against its pieces: random ones, and ones sharing a face,
  // an edge or a vertex with the whole.
  std::vector<Tetrahedron> others;
  for (int n = 0; n < 4; ++n) others.push_back(random.any());
  others.push_back(random.complete(whole, 3, [&] { return random.point(); }));
  others.push_back(random.complete(whole, 2, [&] { return random.point(); }));
  others.push_back(random.complete(whole, 1, [&] { return random.point(); }));

  for (const auto& pieces : splits) {
    Overlap sum;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Overlap piece = tetrahedron_integrals(pieces[k]);
      sum += overlap(whole, pieces[k]);
      CHECK(agrees(overlap(pieces[k], whole), piece, 1e-14));
      for (std::size_t l = 0; l < pieces.size(); ++l)
        if (l != k) CHECK(overlap(pieces[k], pieces[l]).measure <= 1e-15 * piece.measure);
    }
    CHECK(agrees(sum, whole_integrals, 1e-12));
    for (const Tetrahedron& other : others) {
      // Relative to the smaller element, since the overlap itself may be small or empty.
      const Overlap reference = overlap(other, whole);
      const double smaller = std::min(tetrahedron_integrals(other).measure, whole_integrals.measure);
      Overlap pieces_sum;
      for (const Tetrahedron& piece : pieces) pieces_sum += overlap(other, piece);
      INFO(describe(pieces_sum) << " expected " << describe(reference));
      CHECK(std::fabs(pieces_sum.measure - reference.measure) <= 1e-12 * smaller);
      CHECK(norm(sub(pieces_sum.moment, reference.moment)) <= 1e-12 * smaller);
    }
  }
}

// ---- Randomized ------------------------------------------------------------------------------------

TEST_CASE("simplex_overlap: random pairs are bounded, symmetric and additive", "[simplex_overlap]") {
  FloatingPointTrap trap;
  RandomTetrahedra random(20240601);
  int n_intersecting = 0;
  for (int n = 0; n < 3000; ++n) {
    const int kind = n % 9;
    const Tetrahedron a = kind == 4 ? random.on_lattice() : random.any();
    Tetrahedron b;
    switch (kind) {
      case 0: b = random.any(); break;
      case 1: b = random.complete(a, 3, [&] { return random.point(); }); break;   // a shared face
      case 2: b = random.complete(a, 2, [&] { return random.point(); }); break;   // a shared edge
      case 3: b = random.complete(a, 1, [&] { return random.point(); }); break;   // a shared vertex
      case 4: b = random.on_lattice(); break;                                    // coplanarities
      case 5: b = {a[2], a[0], a[3], a[1]}; break;                               // identical
      case 7:                                                                    // nearly identical,
      case 8: {                                                                  // or a face nearly shared
        // Every vertex moved by 1e-17 .. 1e-11: around the On tolerance, where a plane classifies
        // some vertices of a face On and others not.
        const double size = std::pow(10.0, -17.0 + 6.0 * random.unit(random.random));
        std::uniform_real_distribution<double> shift(-size, size);
        b = a;
        for (Point3& p : b)
          for (double& x : p) x += shift(random.random);
        if (kind == 8) b = random.complete(b, 3, [&] { return random.point(); });
        break;
      }
      default: {                                                                 // scaled about a point
        const Point3 centre = random.point();
        const double factor = 0.3 + 1.4 * random.unit(random.random);
        for (int i = 0; i < 4; ++i) b[at(i)] = add(centre, times(factor, sub(a[at(i)], centre)));
      }
    }
    const double a_measure = tetrahedron_integrals(a).measure, b_measure = tetrahedron_integrals(b).measure;
    const double smaller = std::min(a_measure, b_measure);
    const Overlap ab = overlap(a, b);
    const Overlap ba = overlap(b, a);
    INFO("pair " << n << " kind " << kind << ": " << describe(ab) << " / " << describe(ba));
    REQUIRE(std::isfinite(ab.measure));
    REQUIRE(ab.measure >= 0.0);
    REQUIRE(ab.measure <= smaller * (1 + 1e-12));
    REQUIRE(std::fabs(ab.measure - ba.measure) <= 1e-12 * smaller);
    REQUIRE(norm(sub(ab.moment, ba.moment)) <= 1e-12 * smaller);  // coordinates are within [0, 2]
    if (kind == 5) REQUIRE(agrees(ab, tetrahedron_integrals(a), 1e-14));
    if (ab.measure > 1e-9 * smaller) {
      ++n_intersecting;
      // The centroid lies in both elements' boxes.
      const Point3 centroid = times(1.0 / ab.measure, ab.moment);
      for (int d = 0; d < 3; ++d)
        for (const Tetrahedron* t : std::array<const Tetrahedron*, 2>{&a, &b}) {
          double low = (*t)[0][at(d)], high = low;
          for (const Point3& p : *t) low = std::min(low, p[at(d)]), high = std::max(high, p[at(d)]);
          REQUIRE(centroid[at(d)] >= low - 1e-12);
          REQUIRE(centroid[at(d)] <= high + 1e-12);
        }
    }
    // Additivity over a 1-4 split of b at a random interior point.
    if (n % 5 == 0) {
      const Point3 p = random.point_in(b);
      Overlap pieces_sum;
      for (int k = 0; k < 4; ++k) pieces_sum += overlap(a, replace_vertex(b, k, p));
      REQUIRE(std::fabs(pieces_sum.measure - ab.measure) <= 1e-12 * smaller);
      REQUIRE(norm(sub(pieces_sum.moment, ab.moment)) <= 1e-12 * smaller);
    }
  }
  CHECK(n_intersecting > 2000);
}

TEST_CASE("simplex_overlap: random triangle pairs are bounded and symmetric", "[simplex_overlap]") {
  FloatingPointTrap trap;
  std::mt19937 random(77);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> lattice(0, 4);
  auto decent = [](const Triangle& t) {  // area relative to the equilateral triangle of the same longest edge
    const double longest = std::max({norm(sub(t[0], t[1])), norm(sub(t[1], t[2])), norm(sub(t[2], t[0]))});
    if (longest == 0.0) return false;  // coincident lattice points
    return triangle_integrals(t).measure / (std::sqrt(3.0) / 4 * longest * longest) > 0.1;
  };
  for (int n = 0; n < 3000; ++n) {
    const bool on_lattice = n % 3 == 2;
    auto point = [&] {
      return on_lattice ? p2(lattice(random) / 4.0, lattice(random) / 4.0) : p2(unit(random), unit(random));
    };
    Triangle a, b;
    do a = {point(), point(), point()}; while (!decent(a));
    do {
      b = {point(), point(), point()};
      if (n % 3 == 1) {  // a shared edge
        b[0] = a[1];
        b[1] = a[0];
      }
    } while (!decent(b));
    const double smaller = std::min(triangle_integrals(a).measure, triangle_integrals(b).measure);
    const Overlap ab = overlap(a, b), ba = overlap(b, a);
    INFO("pair " << n << ": " << describe(ab) << " / " << describe(ba));
    REQUIRE(ab.measure >= 0.0);
    REQUIRE(ab.measure <= smaller * (1 + 1e-12));
    REQUIRE(std::fabs(ab.measure - ba.measure) <= 1e-12 * smaller);
    REQUIRE(norm(sub(ab.moment, ba.moment)) <= 1e-12 * smaller);
  }
}

TEST_CASE("simplex_overlap: random overlaps agree with a Monte-Carlo estimate", "[simplex_overlap]") {
  FloatingPointTrap trap;
  RandomTetrahedra random(31);
  const int n_samples = 20000;
  int n_pairs = 0;
  while (n_pairs < 5) {
    const Tetrahedron a = random.any(), b = random.any();
    const Overlap exact = overlap(a, b);
    const double a_measure = tetrahedron_integrals(a).measure;
    if (exact.measure < 0.1 * std::min(a_measure, tetrahedron_integrals(b).measure)) continue;
    ++n_pairs;
    int hits = 0;
    for (int s = 0; s < n_samples; ++s) hits += inside_tetrahedron(b, random.point_in(a));
    const double fraction = double(hits) / n_samples;
    const double standard_error = a_measure * std::sqrt(fraction * (1 - fraction) / n_samples);
    INFO("pair " << n_pairs << ": exact " << exact.measure << " estimate " << a_measure * fraction << " +- "
                 << standard_error);
    CHECK(std::fabs(exact.measure - a_measure * fraction) <= 3 * standard_error);
  }

  // 2D, sampling the triangle by the folded unit square.
  std::mt19937 random_2d(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Triangle a = {p2(0.1, 0.1), p2(0.9, 0.3), p2(0.3, 0.8)};
  const Triangle bs[] = {{p2(0.5, 0.0), p2(0.7, 0.9), p2(0.0, 0.5)}, {p2(0.2, 0.6), p2(0.4, 0.1), p2(1.0, 0.7)}};
  for (const Triangle& b : bs) {
    const Overlap exact = overlap(a, b);
    int hits = 0;
    for (int s = 0; s < n_samples; ++s) {
      double u = unit(random_2d), v = unit(random_2d);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Point3 p = add(a[0], add(times(u, sub(a[1], a[0])), times(v, sub(a[2], a[0]))));
      const Orientation o0 = orient2d(b[0].data(), b[1].data(), p.data());
      const Orientation o1 = orient2d(b[1].data(), b[2].data(), p.data());
      const Orientation o2 = orient2d(b[2].data(), b[0].data(), p.data());
      hits += (o0 != Orientation::Negative && o1 != Orientation::Negative && o2 != Orientation::Negative) ||
              (o0 != Orientation::Positive && o1 != Orientation::Positive && o2 != Orientation::Positive);
    }
    const double a_measure = triangle_integrals(a).measure;
    const double fraction = double(hits) / n_samples;
    const double standard_error = a_measure * std::sqrt(fraction * (1 - fraction) / n_samples);
    REQUIRE(fraction > 0.05);
    CHECK(std::fabs(exact.measure - a_measure * fraction) <= 3 * standard_error);
  }
}

// ---- Prepared simplices ------------------------------------------------------------------------------

TEST_CASE("simplex_overlap: a prepared simplex holds its frame, planes, box and integrals", "[simplex_overlap]") {
  FloatingPointTrap trap;
  const Tetrahedron t = {{{0.1, 0.2, 0.05}, {1.1, 0.1, 0.2}, {0.3, 1.2, 0.1}, {0.2, 0.3, 0.9}}};
  for (const Tetrahedron& x : {t, Tetrahedron{t[0], t[1], t[3], t[2]}, Tetrahedron{t[2], t[0], t[3], t[1]}}) {
    INFO("corners " << x[0][0] << " " << x[1][0] << " " << x[2][0] << " " << x[3][0]);
    const PreparedSimplex<3> s = prepare_simplex<3>(x);
    REQUIRE_FALSE(s.degenerate);
    CHECK(s.corners == x);
    CHECK(s.vertex[0] == x[0]);
    CHECK(same_bits(s.integrals, tetrahedron_integrals(x)));
    CHECK(orientation(s.vertex) == Orientation::Positive);
    for (int i = 0; i < 4; ++i) {
      CHECK(std::count(x.begin(), x.end(), s.vertex[at(i)]) == 1);  // a permutation of the corners
      CHECK(s.local[at(i)] == sub(s.vertex[at(i)], s.vertex[0]));
      for (int d = 0; d < 3; ++d) {
        CHECK(s.low[at(d)] <= s.vertex[at(i)][at(d)]);
        CHECK(s.vertex[at(i)][at(d)] <= s.high[at(d)]);
      }
    }
    // Normal k: of unit length, through the face opposite vertex k, pointing away from that vertex.
    for (int k = 0; k < 4; ++k) {
      CHECK(norm(s.normal[at(k)]) == Approx(1.0).epsilon(1e-15));
      const Point3& through = s.local[k == 0 ? 1 : 0];
      for (int i = 0; i < 4; ++i) {
        const double d = dot(s.normal[at(k)], sub(s.local[at(i)], through));
        if (i == k)
          CHECK(d < -0.1);
        else
          CHECK(std::fabs(d) <= 1e-15);
      }
    }
    CHECK(s.tolerance == 1e-14 * std::max({1.1 - 0.1, 1.2 - 0.1, 0.9 - 0.05}));
  }

  // 2D: z is kept in the corners and dropped everywhere else; edge k runs from vertex k to k + 1.
  const Triangle triangle = {Point3{0.1, 0.2, 7.0}, Point3{1.3, 0.4, -2.0}, Point3{0.5, 1.1, 0.5}};
  for (const Triangle& x : {triangle, Triangle{triangle[0], triangle[2], triangle[1]}}) {
    const PreparedSimplex<2> s = prepare_simplex<2>(x);
    REQUIRE_FALSE(s.degenerate);
    CHECK(s.corners == x);
    CHECK(s.vertex[0] == p2(x[0][0], x[0][1]));
    CHECK(same_bits(s.integrals, triangle_integrals(x)));
    CHECK(orient2d(s.vertex[0].data(), s.vertex[1].data(), s.vertex[2].data()) == Orientation::Positive);
    CHECK(s.low[2] == 0.0);
    CHECK(s.high[2] == 0.0);
    for (int k = 0; k < 3; ++k) {
      CHECK(s.vertex[at(k)][2] == 0.0);
      CHECK(s.normal[at(k)][2] == 0.0);
      CHECK(norm(s.normal[at(k)]) == Approx(1.0).epsilon(1e-15));
      const Point3& from = s.local[at(k)];
      CHECK(std::fabs(dot(s.normal[at(k)], sub(s.local[at((k + 1) % 3)], from))) <= 1e-15);
      CHECK(dot(s.normal[at(k)], sub(s.local[at((k + 2) % 3)], from)) < -0.1);
    }
    CHECK(s.tolerance == 1e-14 * std::max(1.3 - 0.1, 1.1 - 0.2));
  }

  // Degenerate: flat, or two corners equal; such a simplex overlaps nothing, not even itself.
  const Tetrahedron flat = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};
  const Tetrahedron repeated = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}}};
  for (const Tetrahedron& x : {flat, repeated}) {
    const PreparedSimplex<3> s = prepare_simplex<3>(x);
    CHECK(s.degenerate);
    CHECK(s.integrals.measure == 0.0);
    CHECK(prepared_overlap(s, s).measure == 0.0);
    CHECK(prepared_overlap(s, prepare_simplex<3>(kUnitTetrahedron)).measure == 0.0);
    CHECK(prepared_overlap(prepare_simplex<3>(kUnitTetrahedron), s).measure == 0.0);
  }
  for (const Triangle& x : {Triangle{p2(0, 0), p2(1, 1), p2(2, 2)}, Triangle{p2(0, 0), p2(1, 0), p2(0, 0)}}) {
    const PreparedSimplex<2> s = prepare_simplex<2>(x);
    CHECK(s.degenerate);
    CHECK(prepared_overlap(s, prepare_simplex<2>(kUnitTriangle)).measure == 0.0);
  }
}

// The use the API is made for (common/element_transfer.h): every element of two partitions prepared
// once, then every pair evaluated from the prepared data, in any order.
template <int Dim>
void check_prepared_reuse(const std::vector<SimplexPoints<Dim>>& first, const std::vector<SimplexPoints<Dim>>& second,
                          double rel) {
  std::vector<PreparedSimplex<Dim>> prepared_first, prepared_second;
  for (const auto& e : first) prepared_first.push_back(prepare_simplex<Dim>(e));
  for (const auto& e : second) prepared_second.push_back(prepare_simplex<Dim>(e));
  const std::size_t n = first.size(), m = second.size();
  std::vector<Overlap> forward(n * m);
  std::vector<Overlap> row_sum(n), column_sum(m);
  for (std::size_t j = 0; j < m; ++j)  // as element_transfer.h runs: new elements outside, old inside
    for (std::size_t i = 0; i < n; ++i) {
      forward[i * m + j] = prepared_overlap(prepared_first[i], prepared_second[j]);
      row_sum[i] += forward[i * m + j];
      column_sum[j] += forward[i * m + j];
    }
  int n_positive = 0, n_mismatches = 0;
  for (std::size_t i = n; i-- > 0;)  // backwards, and against the unprepared kernel
    for (std::size_t j = m; j-- > 0;) {
      const Overlap again = prepared_overlap(prepared_first[i], prepared_second[j]);
      const Overlap unprepared = simplex_overlap<Dim>(first[i], second[j]);
      n_mismatches += !same_bits(again, forward[i * m + j]) || !same_bits(unprepared, forward[i * m + j]);
      n_positive += forward[i * m + j].measure > 0.0;
    }
  CHECK(n_mismatches == 0);
  CHECK(n_positive > 0);
  for (std::size_t i = 0; i < n; ++i) {
    INFO("element " << i << " of the first partition: " << describe(row_sum[i]));
    CHECK(agrees(row_sum[i], prepared_first[i].integrals, rel));
  }
  for (std::size_t j = 0; j < m; ++j) {
    INFO("element " << j << " of the second partition: " << describe(column_sum[j]));
    CHECK(agrees(column_sum[j], prepared_second[j].integrals, rel));
  }
}

TEST_CASE("simplex_overlap: simplices prepared once serve every pair of two partitions", "[simplex_overlap]") {
  FloatingPointTrap trap;
  const auto grid = regular_grid(4);
  const auto perturbed = perturbed_delaunay_grid(5, 2024);
  check_prepared_reuse<2>(grid, perturbed, 1e-12);
  check_prepared_reuse<2>(perturbed, perturbed_delaunay_grid(7, 7), 1e-12);
  const auto kuhn = perturbed_kuhn_grid(3, 0.15, 99);
  check_prepared_reuse<3>(kuhn, perturbed_kuhn_grid(2, 0.2, 5), 1e-12);
  check_prepared_reuse<3>(cube_coned_to_centre(), kuhn, 1e-12);
  // Far from the origin, and a partition against itself (identical, face-, edge- and vertex-sharing
  // pairs: the exact-sharing paths of the classification).
  const Point3 offset{1000.0, -2000.0, 500.0};
  const auto far_kuhn = moved(kuhn, offset, 1e-2);
  check_prepared_reuse<3>(far_kuhn, moved(cube_five(), offset, 1e-2), 1e-12);
  check_prepared_reuse<3>(far_kuhn, far_kuhn, 1e-12);
  check_prepared_reuse<2>(perturbed, perturbed, 1e-12);
}

// A vertex of one simplex equal to a vertex of the other is On each face plane through it, by
// construction rather than by the tolerance (the header's step 2).
TEST_CASE("simplex_overlap: vertices shared exactly lie on the faces through them", "[simplex_overlap]") {
  FloatingPointTrap trap;
  // A needle face p q r (r within 4e-4 of the line pq, beyond p) shared by two tetrahedra whose fourth
  // vertices lie on opposite sides. The normal of such a face is ill-conditioned: the distance of its
  // own vertices to its computed plane exceeds the On tolerance, which alone let the former kernel
  // find a sliver of 5.6e-20 between the two (found by a random search).
  const Point3 p{0.10621128546507733, 0.28068479150603942, 0.77621462637353544};
  const Point3 q{0.89016630428503318, 0.51059930696989575, 0.71570793397614596};
  const Point3 r{-0.49470151670969265, 0.10448552439187146, 0.82262192928756495};
  const Tetrahedron a = {p, q, r, {0.86118964152176747, 0.74532151192219986, 0.26454931258498698}};
  const Tetrahedron b = {p, q, r, {1.0966029813187059, 0.13600790706523597, 0.99278433442281766}};
  REQUIRE(orientation(a) == -orientation(b));  // opposite sides
  const PreparedSimplex<3> prepared_a = prepare_simplex<3>(a), prepared_b = prepare_simplex<3>(b);
  double worst = 0.0;  // the largest distance of a vertex of the shared face to its plane in b
  for (int k = 0; k < 4; ++k) {
    if (!(prepared_b.vertex[at(k)] == b[3])) continue;  // the shared face is the one opposite b[3]
    for (int i = 0; i < 4; ++i)
      if (i != k)
        worst = std::max(worst, std::fabs(dot(prepared_b.normal[at(k)],
                                              sub(prepared_b.local[at(i)], prepared_b.local[k == 0 ? 1 : 0]))));
  }
  CHECK(worst > std::max(prepared_a.tolerance, prepared_b.tolerance));
  CHECK(overlap(a, b).measure == 0.0);
  CHECK(overlap(b, a).measure == 0.0);
  // The same needle tetrahedron, listed otherwise: the whole of it, exactly.
  const Tetrahedron a_permuted = {a[3], a[2], a[0], a[1]};
  CHECK(same_bits(overlap(a, a_permuted), tetrahedron_integrals(a)));
  CHECK(same_bits(overlap(a_permuted, a), tetrahedron_integrals(a_permuted)));

  // A shared face with the fourth vertices on one side: the one inside the other, exactly.
  const Tetrahedron cone = {kUnitTetrahedron[1], kUnitTetrahedron[2], kUnitTetrahedron[3], {0.25, 0.25, 0.25}};
  CHECK(same_bits(overlap(kUnitTetrahedron, cone), tetrahedron_integrals(cone)));
  CHECK(same_bits(overlap(cone, kUnitTetrahedron), tetrahedron_integrals(cone)));
  // ... on opposite sides: nothing.
  const Tetrahedron mirrored_cone = {kUnitTetrahedron[1], kUnitTetrahedron[2], kUnitTetrahedron[3], {0.6, 0.6, 0.6}};
  CHECK(overlap(kUnitTetrahedron, mirrored_cone).measure == 0.0);
  CHECK(overlap(mirrored_cone, kUnitTetrahedron).measure == 0.0);

  // 2D: an edge shared, the third vertices on one side (nested) or on opposite sides (nothing).
  const Triangle nested = {kUnitTriangle[1], kUnitTriangle[2], p2(0.2, 0.3)};
  const Triangle across = {kUnitTriangle[2], kUnitTriangle[1], p2(0.9, 0.8)};
  CHECK(same_bits(overlap(kUnitTriangle, nested), triangle_integrals(nested)));
  CHECK(same_bits(overlap(nested, kUnitTriangle), triangle_integrals(nested)));
  CHECK(overlap(kUnitTriangle, across).measure == 0.0);
  CHECK(overlap(across, kUnitTriangle).measure == 0.0);
}
