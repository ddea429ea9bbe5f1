// The sweeps of the Jacobi edge scheme on the band of rings (common/jacobi_sweeps.h) and the
// sub-step control of the movement stage (common/motion_common.h).
#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/jacobi_sweeps.h"
#include "common/motion_common.h"

using namespace evomesh;

namespace {

// An n x n lattice graph, vertex i + n j; the border is Dirichlet, the rest unknowns; each row has
// its four neighbours with random positive weights summing to 1 (fixed seed), so the rows are not
// symmetric and the test does not depend on a uniform grid's cancellations.
struct Lattice {
  int n = 0;
  std::vector<int> row_start, neighbour, unknown2vertex, vertex2unknown;
  std::vector<double> weight;
  JacobiRows rows() const { return jacobi_rows(row_start, neighbour, weight, unknown2vertex, vertex2unknown); }
};

Lattice lattice(int n, unsigned seed) {
  Lattice g;
  g.n = n;
  g.vertex2unknown.assign(static_cast<std::size_t>(n * n), -1);
  for (int j = 1; j + 1 < n; ++j)
    for (int i = 1; i + 1 < n; ++i) {
      g.vertex2unknown[static_cast<std::size_t>(i + n * j)] = static_cast<int>(g.unknown2vertex.size());
      g.unknown2vertex.push_back(i + n * j);
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> w(0.5, 1.5);
  g.row_start.push_back(0);
  for (int v : g.unknown2vertex) {
    const int nb[4] = {v - 1, v + 1, v - n, v + n};
    double sum = 0.0, ws[4];
    for (int k = 0; k < 4; ++k) sum += ws[k] = w(rng);
    for (int k = 0; k < 4; ++k) {
      g.neighbour.push_back(nb[k]);
      g.weight.push_back(ws[k] / sum);
    }
    g.row_start.push_back(static_cast<int>(g.neighbour.size()));
  }
  return g;
}

// Plain point Jacobi over every unknown, as eq (11) reads (the reference).
JacobiSweepResult dense_jacobi(const Lattice& g, std::vector<double>& x, double threshold, int max_sweeps) {
  JacobiSweepResult result;
  std::vector<double> next = x;
  for (int sweep = 1; sweep <= max_sweeps; ++sweep) {
    double largest = 0.0;
    for (std::size_t r = 0; r < g.unknown2vertex.size(); ++r) {
      const int v = g.unknown2vertex[r];
      double d[2] = {0.0, 0.0};
      for (int e = g.row_start[r]; e < g.row_start[r + 1]; ++e)
        for (int c = 0; c < 2; ++c) d[c] += g.weight[static_cast<std::size_t>(e)] * (x[2 * static_cast<std::size_t>(g.neighbour[static_cast<std::size_t>(e)]) + c] - x[2 * static_cast<std::size_t>(v) + c]);
      for (int c = 0; c < 2; ++c) next[2 * static_cast<std::size_t>(v) + c] = x[2 * static_cast<std::size_t>(v) + c] + d[c];
      largest = std::max(largest, std::max(std::abs(d[0]), std::abs(d[1])));
    }
    std::swap(x, next);
    result.sweeps = sweep;
    result.residual = largest;
    result.evaluations += g.unknown2vertex.size();
    if (largest <= threshold) {
      result.converged = true;
      break;
    }
  }
  return result;
}

// The left border moves by (1, 0.5) (the moving Dirichlet vertices), the rest of the border is fixed.
std::vector<double> boundary_data(const Lattice& g, std::vector<char>& moving) {
  std::vector<double> x(2 * static_cast<std::size_t>(g.n * g.n), 0.0);
  moving.assign(static_cast<std::size_t>(g.n * g.n), 0);
  for (int j = 1; j + 1 < g.n; ++j) {
    const std::size_t v = static_cast<std::size_t>(g.n * j);
    x[2 * v] = 1.0;
    x[2 * v + 1] = 0.5;
    moving[v] = 1;
  }
  return x;
}

}  // namespace

TEST_CASE("Jacobi on the rings of the moving boundary: point Jacobi bit for bit with drop 0, a band with a drop", "[motion]") {
  evomesh_test::FloatingPointTrap trap;
  const Lattice g = lattice(120, 7);
  const JacobiRows rows = g.rows();
  JacobiWorkspace ws;
  ws.resize(rows.n_unknowns, g.neighbour.size(), static_cast<std::size_t>(g.n * g.n), 2);
  std::vector<char> moving;
  const std::vector<double> start = boundary_data(g, moving);
  const int max_sweeps = 300;

  SECTION("from a zero guess, drop 0: the same iterate, residual and sweep count as full sweeps") {
    std::vector<double> reference = start, banded = start;
    const JacobiSweepResult a = dense_jacobi(g, reference, 0.0, max_sweeps);
    const JacobiSweepResult b = jacobi_sweeps<2>(rows, moving, banded.data(), 0.0, 0.0, 1.0, max_sweeps, ws);
    CHECK(b.sweeps == a.sweeps);
    CHECK(b.residual == a.residual);
    CHECK(b.converged == a.converged);
    CHECK(banded == reference);  // bit for bit
    // The band grows one ring per sweep from the left border (118 columns): the first sweep is full,
    // the next ones cover 2, 3, ... columns until the band reaches the right border at sweep 118.
    INFO("evaluations " << b.evaluations << " of " << a.evaluations);
    CHECK(b.evaluations < a.evaluations * 85 / 100);
  }

  SECTION("from a guess that is not zero (a previous solve, scaled), drop 0: bit for bit again") {
    std::vector<double> reference = start;
    dense_jacobi(g, reference, 0.0, 40);
    for (std::size_t v = 0; v < reference.size(); ++v) reference[v] *= 0.75;
    std::vector<double> banded = reference;
    for (int j = 1; j + 1 < g.n; ++j) banded[2 * static_cast<std::size_t>(g.n * j)] = reference[2 * static_cast<std::size_t>(g.n * j)] = 1.0;
    const JacobiSweepResult a = dense_jacobi(g, reference, 0.0, max_sweeps);
    const JacobiSweepResult b = jacobi_sweeps<2>(rows, moving, banded.data(), 0.0, 0.0, 1.0, max_sweeps, ws);
    CHECK(b.sweeps == a.sweeps);
    CHECK(banded == reference);
  }

  SECTION("drop = 1e-2 of the threshold: within the threshold of full sweeps, on a narrower band") {
    const double threshold = 1e-6;
    std::vector<double> reference = start, exact_band = start, banded = start;
    const JacobiSweepResult a = dense_jacobi(g, reference, threshold, max_sweeps);
    const JacobiSweepResult e = jacobi_sweeps<2>(rows, moving, exact_band.data(), threshold, 0.0, 1.0, max_sweeps, ws);
    const JacobiSweepResult b = jacobi_sweeps<2>(rows, moving, banded.data(), threshold, 1e-2 * threshold, 1.0, max_sweeps, ws);
    CHECK(exact_band == reference);
    CHECK(b.sweeps == a.sweeps);  // the cap: not converged in 300 sweeps on 118 columns
    double worst = 0.0;
    for (std::size_t i = 0; i < banded.size(); ++i) worst = std::max(worst, std::abs(banded[i] - reference[i]));
    INFO("largest difference " << worst << ", evaluations " << b.evaluations << " against " << e.evaluations);
    CHECK(worst < threshold);
    CHECK(b.evaluations < e.evaluations);
  }

  SECTION("converged runs stop at the same sweep and agree to the threshold") {
    const Lattice small = lattice(24, 11);
    JacobiWorkspace w2;
    w2.resize(small.unknown2vertex.size(), small.neighbour.size(), static_cast<std::size_t>(24 * 24), 2);
    std::vector<char> m;
    std::vector<double> reference = boundary_data(small, m), banded = reference;
    const JacobiSweepResult a = dense_jacobi(small, reference, 1e-9, 100000);
    const JacobiSweepResult b = jacobi_sweeps<2>(small.rows(), m, banded.data(), 1e-9, 1e-11, 1.0, 100000, w2);
    REQUIRE(a.converged);
    CHECK(b.converged);
    CHECK(std::abs(b.sweeps - a.sweeps) <= 2);
    for (std::size_t i = 0; i < banded.size(); ++i) CHECK(std::abs(banded[i] - reference[i]) < 1e-7);
  }
}

TEST_CASE("The sub-step control: doubling after a success, halving or the secant after a refusal, a floor", "[motion]") {
  evomesh_test::FloatingPointTrap trap;
  MeshMotionOptions options;  // limit 0.1, 10 halvings
  SECTION("the adaptive control") {
    SubstepControl c(options);
    CHECK(c.fraction() == 1.0);
    REQUIRE(c.refused(true, 1.0, 0.0));  // an inversion: half
    CHECK(c.fraction() == 0.5);
    REQUIRE(c.refused(false, 1.0, 0.05));  // far from the limit the secant asks for more than half: half
    CHECK(c.fraction() == 0.25);
    c.accepted();
    CHECK(c.fraction() == 0.5);  // twice the accepted fraction of the rest
    c.accepted();
    c.accepted();
    CHECK(c.fraction() == 1.0);  // never more than all of it
    // Near the limit: sigma 0.2 now, 0.01 tried; target 0.1 + 0.1 / 4 = 0.125, theta = 0.075 / 0.19.
    REQUIRE(c.refused(false, 0.2, 0.01));
    CHECK(c.fraction() == Approx(0.075 / 0.19));
    // sigma 0.11 now, 1e-4 tried: theta = 0.0075 / 0.1099, above the clamp 1/16.
    const double f = c.fraction();
    REQUIRE(c.refused(false, 0.11, 1e-4));
    CHECK(c.fraction() == Approx(f * 0.0075 / 0.1099));
    // ... and never below 2^-10; a refusal there ends the stage.
    while (c.fraction() > std::ldexp(1.0, -10)) REQUIRE(c.refused(true, 0.11, 0.0));
    CHECK(c.fraction() == std::ldexp(1.0, -10));
    CHECK_FALSE(c.refused(true, 0.11, 0.0));
  }
  SECTION("the simplest control") {
    options.adaptive_steps = false;
    SubstepControl c(options);
    for (int k = 1; k <= 10; ++k) {
      REQUIRE(c.refused(false, 0.5, 0.01));
      CHECK(c.fraction() == std::ldexp(1.0, -k));
    }
    CHECK_FALSE(c.refused(false, 0.5, 0.01));  // after 10 halvings
    c.accepted();
    CHECK(c.fraction() == 1.0);
  }
}
