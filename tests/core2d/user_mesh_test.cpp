// A user's graded mesh through the dynamic cycle (issue: the input's grading respected). The input,
// tests/data/core2d/graded.msh, is gmsh's: an ellipse in a channel, 0.02 on the ellipse growing to
// 0.2 at 1.0 from it, a finer wake box (0.05) behind it (graded.geo beside it). rho is taken from
// the input's own edges (DensitySource::Input) and carried with the vertices.
#include "common/dynamic_cycle.h"
#include "common/length_density.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_info.h"
#include "core2d/tri_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/user_mesh_2d.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

// Per vertex: the mean length of its edges over its rho (1 where the mesh is at its rho).
std::vector<double> edge_over_rho(const TriMesh& mesh) {
  std::vector<double> ratio;
  for (VertexHandle v : mesh.vertices()) {
    double sum = 0;
    int n = 0;
    for (VertexHandle w : mesh.vv_range(v)) {
      sum += (mesh.point(w) - mesh.point(v)).norm();
      ++n;
    }
    ratio.push_back(sum / n / mesh.rho(v));
  }
  std::sort(ratio.begin(), ratio.end());
  return ratio;
}

}  // namespace

TEST_CASE("a graded user mesh rotated 10 degrees in 5 cycles keeps its count and its grading", "[cycle][user]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("graded.msh");
  REQUIRE_FALSE(mesh.has_rho());  // gmsh wrote no rho: the grading is in the edges alone
  const std::size_t n0 = mesh.n_faces();
  BoundaryMotion motion;
  motion.set(4, TagMotion::rotation_by(2.0 * M_PI / 180.0, {1.5, 1.0, 0.0}));
  DynamicCycleOptions<TriMesh> options;
  REQUIRE(options.rho.source == DensitySource::Input);  // the library's default
  evomesh_test::EveryOperation check;
  check.mesh = &mesh;
  check.regions = {10};
  DynamicCycle<TriMesh> cycle(mesh, motion, 5, options, &check);
  // The cycle took rho from the edges: every vertex is at its rho, exactly.
  const std::vector<double> before = edge_over_rho(mesh);
  CHECK(before.front() == Approx(1.0).epsilon(1e-12));
  CHECK(before.back() == Approx(1.0).epsilon(1e-12));
  REQUIRE(cycle.run());
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  CHECK(check.applied > 0);
  const double n = static_cast<double>(mesh.n_faces());
  CHECK(n >= 0.9 * static_cast<double>(n0));
  CHECK(n <= 1.1 * static_cast<double>(n0));
  const std::vector<double> after = edge_over_rho(mesh);
  const double median = after[after.size() / 2];
  CHECK(median >= 0.9);
  CHECK(median <= 1.1);
  // The ellipse's fine spacing and the channel's coarse one are both still there (the grading,
  // not a mean): the rho carried spans a factor of at least 5 ...
  double lo = 1e300, hi = 0;
  for (VertexHandle v : mesh.vertices()) {
    lo = std::min(lo, mesh.rho(v));
    hi = std::max(hi, mesh.rho(v));
  }
  CHECK(hi / lo > 5.0);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.min_angle_deg >= 30.0);
  CHECK(info.tags.at(4) >= 60);  // the ellipse's 65 edges, nearly all kept
  CHECK(info.tags.at(4) <= 72);
}

TEST_CASE("the same mesh under the paper's rho from the boundary loses its author's grading", "[cycle][user]") {
  evomesh_test::FloatingPointTrap trap;
  // Why Input, not Boundary, is the default for a user's file: Laplace from the boundary spacing
  // knows nothing of the wake box, and the first cycle coarsens it away.
  TriMesh mesh = evomesh_test::read_test_mesh("graded.msh");
  const std::size_t n0 = mesh.n_faces();
  BoundaryMotion motion;
  motion.set(4, TagMotion::rotation_by(2.0 * M_PI / 180.0, {1.5, 1.0, 0.0}));
  DynamicCycleOptions<TriMesh> paper;
  paper.rho.source = DensitySource::Boundary;
  DynamicCycle<TriMesh> cycle(mesh, motion, 1, paper);
  REQUIRE(cycle.run());
  CHECK(static_cast<double>(mesh.n_faces()) < 0.7 * static_cast<double>(n0));
}
