// Exact contacts between boundary facets and exact winding numbers (common/facet_intersection.h,
// common/facet_winding.h): every configuration the checkers meet, degenerate ones first (shared
// vertices and edges, collinear and coplanar facets, rays through vertices and along edges), and
// the bucketed searches against the all-pairs answer on random sets.
#include "common/facet_intersection.h"
#include "common/facet_winding.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace evomesh;

TEST_CASE("segment contacts: crossing, touching, collinear, shared vertex", "[facet_intersection]") {
  evomesh_test::FloatingPointTrap trap;
  const std::vector<Point3> x{{0, 0, 0}, {2, 0, 0}, {1, -1, 0}, {1, 1, 0}, {1, 0, 0}, {3, 0, 0}, {2, 1, 0}, {4, 0, 0}, {-1, 0, 0}, {1, 5, 0}};
  CHECK(segment_contact(x, {0, 1}, {2, 3}) == FacetContact::Crossing);
  CHECK(segment_contact(x, {0, 1}, {4, 3}) == FacetContact::Touching);     // (1, 0) on 0-2
  CHECK(segment_contact(x, {0, 1}, {4, 5}) == FacetContact::Overlapping);  // collinear, overlapping
  CHECK(segment_contact(x, {0, 4}, {1, 5}) == FacetContact::None);         // collinear, apart
  CHECK(segment_contact(x, {0, 1}, {1, 6}) == FacetContact::None);         // consecutive edges
  CHECK(segment_contact(x, {0, 1}, {1, 5}) == FacetContact::None);         // collinear, consecutive
  CHECK(segment_contact(x, {0, 1}, {0, 4}) == FacetContact::Overlapping);  // folded onto each other
  CHECK(segment_contact(x, {0, 1}, {0, 8}) == FacetContact::None);         // straight on
  CHECK(segment_contact(x, {0, 1}, {3, 9}) == FacetContact::None);
  CHECK(segment_contact(x, {0, 1}, {1, 0}) == FacetContact::Overlapping);  // the same vertices
}

TEST_CASE("triangle contacts: apart, crossing, touching, coplanar, shared vertex and edge", "[facet_intersection]") {
  evomesh_test::FloatingPointTrap trap;
  std::vector<Point3> x{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // 0, 1, 2: the base triangle in z = 0
  auto add = [&](double a, double b, double c) {
    x.push_back({a, b, c});
    return static_cast<int>(x.size()) - 1;
  };
  const std::array<int, 3> base{0, 1, 2};
  SECTION("no shared vertex") {
    CHECK(triangle_contact(x, base, {add(0, 0, 1), add(1, 0, 1), add(0, 1, 1)}) == FacetContact::None);
    CHECK(triangle_contact(x, base, {add(0.2, 0.2, -1), add(0.2, 0.2, 1), add(2, 2, 0.5)}) == FacetContact::Crossing);
    CHECK(triangle_contact(x, base, {add(0.2, 0.2, 0), add(0.2, 0.3, 1), add(0.3, 0.2, 1)}) == FacetContact::Touching);
    CHECK(triangle_contact(x, base, {add(0.5, 0, 0), add(0.5, -1, 1), add(0.5, -1, -1)}) == FacetContact::Touching);  // on an edge
    CHECK(triangle_contact(x, base, {add(0.2, 0.2, 0), add(2, 0.2, 0), add(0.2, 2, 0)}) == FacetContact::Overlapping);
    CHECK(triangle_contact(x, base, {add(0.6, 0.6, 0), add(2, 0.6, 0), add(0.6, 2, 0)}) == FacetContact::None);  // coplanar, apart
    CHECK(triangle_contact(x, base, {add(0.5, 0.5, 0), add(2, 0, 0), add(0, 2, 0)}) == FacetContact::Touching);  // vertex on edge
  }
  SECTION("one shared vertex") {
    CHECK(triangle_contact(x, base, {0, add(-1, 0, 0), add(0, -1, 0)}) == FacetContact::None);        // coplanar, opposite
    CHECK(triangle_contact(x, base, {0, add(1, 1, 0), add(2, 1, 0)}) == FacetContact::Overlapping);   // coplanar, angles overlap
    CHECK(triangle_contact(x, base, {0, add(0, 0, 1), add(-1, 0, 1)}) == FacetContact::None);
    CHECK(triangle_contact(x, base, {0, add(0.6, 0.6, 1), add(0.6, 0.6, -1)}) == FacetContact::Crossing);  // through its opposite edge
    CHECK(triangle_contact(x, base, {0, add(0.5, 0.5, 1), add(0.5, 0.5, -1)}) == FacetContact::Touching);  // edge on edge
    CHECK(triangle_contact(x, base, {0, add(0.5, 0.2, 0), add(0, 0, 1)}) == FacetContact::Touching);  // an edge lying in the base
  }
  SECTION("one shared edge") {
    CHECK(triangle_contact(x, base, {1, 0, add(0, -1, 0)}) == FacetContact::None);         // coplanar, opposite sides
    CHECK(triangle_contact(x, base, {1, 0, add(0.3, 0.3, 0)}) == FacetContact::Overlapping);  // folded
    CHECK(triangle_contact(x, base, {1, 0, add(0.3, 0.3, 1)}) == FacetContact::None);
    CHECK(triangle_contact(x, base, {2, 1, 0}) == FacetContact::Overlapping);  // the same vertices
  }
}

TEST_CASE("the bucketed search finds the same pairs as all pairs on random segments and triangles", "[facet_intersection]") {
  evomesh_test::FloatingPointTrap trap;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int round = 0; round < 4; ++round) {
    std::vector<Point3> x;
    std::vector<std::array<int, 2>> segments;
    std::vector<std::array<int, 3>> triangles;
    for (int k = 0; k < 300; ++k) {
      // Points on a coarse lattice, so that many contacts are exactly degenerate.
      auto lattice = [&] { return std::round(unit(random) * 40.0) / 8.0; };
      const Point3 p{lattice(), lattice(), std::round(unit(random) * 8.0) / 8.0};
      const Point3 q{p[0] + std::round(unit(random) * 4) / 8.0, p[1] + std::round(unit(random) * 4 - 2) / 8.0, p[2]};
      const Point3 r{p[0] + std::round(unit(random) * 4 - 2) / 8.0, p[1] + std::round(unit(random) * 4) / 8.0, p[2] + std::round(unit(random) * 2) / 8.0};
      const int i = static_cast<int>(x.size());
      x.push_back(p);
      x.push_back(q);
      x.push_back(r);
      if (p != q) segments.push_back({i, i + 1});
      if (p != q && p != r && q != r && (q[0] - p[0]) * (r[1] - p[1]) != (q[1] - p[1]) * (r[0] - p[0])) triangles.push_back({i, i + 1, i + 2});
    }
    std::set<std::pair<int, int>> expected2, expected3, found2, found3;
    for (int a = 0; a < static_cast<int>(segments.size()); ++a)
      for (int b = a + 1; b < static_cast<int>(segments.size()); ++b)
        if (segment_contact(x, segments[static_cast<std::size_t>(a)], segments[static_cast<std::size_t>(b)]) != FacetContact::None) expected2.insert({a, b});
    for (int a = 0; a < static_cast<int>(triangles.size()); ++a)
      for (int b = a + 1; b < static_cast<int>(triangles.size()); ++b)
        if (triangle_contact(x, triangles[static_cast<std::size_t>(a)], triangles[static_cast<std::size_t>(b)]) != FacetContact::None) expected3.insert({a, b});
    for (const FacetPair& p : improper_segment_pairs(x, segments, 1000000)) found2.insert({p.first, p.second});
    for (const FacetPair& p : improper_triangle_pairs(x, triangles, 1000000)) found3.insert({p.first, p.second});
    CHECK(expected2.size() > 10);
    CHECK(expected3.size() > 10);
    CHECK(found2 == expected2);
    CHECK(found3 == expected3);
  }
}

TEST_CASE("exact winding numbers through vertices and along edges", "[facet_winding]") {
  evomesh_test::FloatingPointTrap trap;
  SECTION("2D: a counter-clockwise square and a clockwise hole") {
    const std::vector<Point3> x{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {1, 1, 0}, {1, 3, 0}, {3, 3, 0}, {3, 1, 0},
                                {0.5, 1, 0}, {2, 2, 0}, {-1, 0, 0}, {0.5, 0.5, 0}, {4, 2, 0}};
    const std::vector<std::array<int, 2>> s{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}};
    const std::vector<int> label{0, 0, 0, 0, 1, 1, 1, 1};
    // (0.5, 1): level with the hole's bottom vertices; (2, 2) inside the hole; (-1, 0) level with an
    // edge of the square; (0.5, 0.5) between them; (4, 2) on the square's edge.
    const std::vector<Winding> w = winding_numbers_2(x, s, label, {{8, -1}, {9, -1}, {10, -1}, {11, -1}, {9, 1}, {12, 1}});
    CHECK(w[0].value == 1);
    CHECK(w[1].value == 0);
    CHECK(w[2].value == 0);
    CHECK(w[3].value == 1);
    CHECK(w[4].value == 1);
    CHECK(w[5].on_facet >= 0);
  }
  SECTION("3D: the outward surface of a unit cube, rays through its edges and vertices") {
    const std::vector<Point3> x{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                {0.5, 0.5, 0.5}, {-1, 0.5, 0.5}, {-1, 0, 0}, {-1, 1, 1}, {0.25, 0.25, 0.75}, {2, 0.5, 0.5}, {1, 0.3, 0.6}};
    // Two triangles a face, the diagonals chosen so that some rays meet them.
    const std::vector<std::array<int, 3>> t{{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                            {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
    const std::vector<int> label(t.size(), 0);
    const std::vector<Winding> w = winding_numbers_3(x, t, label, {{8, -1}, {9, -1}, {10, -1}, {11, -1}, {12, -1}, {13, -1}, {14, -1}});
    CHECK(w[0].value == 1);   // the centre
    CHECK(w[1].value == 0);   // level with the centre, outside: the ray crosses two faces at diagonals
    CHECK(w[2].value == 0);   // level with an edge of the cube
    CHECK(w[3].value == 0);   // level with the opposite edge
    CHECK(w[4].value == 1);
    CHECK(w[5].value == 0);   // beyond it
    CHECK(w[6].on_facet >= 0);  // on the face x = 1
  }
}
