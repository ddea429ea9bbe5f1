// The input's grading transported with the boundary (common/reference_grading.h): rho at each
// vertex from the reference mesh at its reference position, the harmonic extension of the
// boundary's, so that remeshing thousands of times does not drift it.
#include "common/dynamic_cycle.h"
#include "common/length_density.h"
#include "common/reference_grading.h"
#include "core2d/check.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_info.h"
#include "core2d/tri_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/user_mesh_2d.h"

#include <cmath>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

TEST_CASE("the reference grading gives back the reference mesh's rho at its own vertices", "[density][reference]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("graded.msh");  // an ellipse in a channel: a hole
  set_input_density(mesh);
  const ReferenceGrading<TriMesh> reference(mesh);
  reference.attach(mesh);
  std::vector<double> before;
  for (VertexHandle v : mesh.vertices()) before.push_back(mesh.rho(v));
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, 1.0);  // the carried values: none kept
  CHECK(reference.evaluate(mesh, LaplaceOptions{}));  // transported: the map is the identity
  double worst = 0;
  for (VertexHandle v : mesh.vertices())
    worst = std::max(worst, std::fabs(mesh.rho(v) - before[static_cast<std::size_t>(v.idx())]) / before[static_cast<std::size_t>(v.idx())]);
  CHECK(worst <= 1e-9);  // the harmonic extension of x is x (to the solver's tolerance)
  // The fields are the library's own: not in what a writer or info gets.
  for (const PointField& f : mesh.to_data().point_fields) CHECK(f.name.rfind("evomesh.", 0) == std::string::npos);
  CHECK(mesh_info(mesh).fields.empty());
}

TEST_CASE("a graded body pitched back and forth 60 times gets its input's rho back, the count kept", "[cycle][reference]") {
  // Carried as vertex values, rho diffused with the wandering vertices (a NACA 0012: 13.5% fewer
  // triangles after 10,000 cycles); transported with the boundary it comes back exactly when the
  // body does.
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("graded.msh");
  set_input_density(mesh);
  BoundaryMotion forth, back;
  forth.set(4, TagMotion::rotation_by(5.0 * M_PI / 180.0, {1.5, 1.0, 0.0}));
  back.set(4, TagMotion::rotation_by(-5.0 * M_PI / 180.0, {1.5, 1.0, 0.0}));
  DynamicCycleOptions<TriMesh> options;
  REQUIRE(options.rho.source == DensitySource::Input);
  evomesh_test::EveryOperation check;  // the checker after every operator of the first period
  check.mesh = &mesh;
  check.regions = {10};
  double first = 0, low = 1e300, high = 0;
  for (int c = 1; c <= 60; ++c) {
    options.rho_continues = c > 1;
    DynamicCycle<TriMesh> cycle(mesh, (c - 1) % 4 < 2 ? forth : back, 1, options, c <= 4 ? &check : nullptr);  // +10, -10 degrees
    REQUIRE(cycle.run());
    options.input_reference = cycle.input_reference();
    REQUIRE(options.input_reference);
    const double n = static_cast<double>(mesh.n_faces());
    if (c == 1) first = n;
    low = std::min(low, n);
    high = std::max(high, n);
    REQUIRE(check_mesh(mesh).ok());
  }
  CHECK(check.problems.empty());
  CHECK(check.applied > 0);
  CHECK(low >= 0.95 * first);
  CHECK(high <= 1.05 * first);
  // The body is back where it started (4k cycles): the boundary's map is the identity, so is its
  // harmonic extension, and every vertex's rho is the input's grading at its place.
  const int f = mesh.find_field(kReferencePositionField);
  REQUIRE(f >= 0);
  double worst = 0;
  for (VertexHandle v : mesh.vertices()) {
    const Point3 p = mesh.position(v.idx());
    for (int k = 0; k < 2; ++k) worst = std::max(worst, std::fabs(mesh.field(v.idx(), f, k) - p[static_cast<std::size_t>(k)]));
  }
  INFO("largest |X - x| " << worst << ", triangles " << low << "-" << high << " (first " << first << ")");
  CHECK(worst <= 1e-9);  // X = x everywhere
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.min_angle_deg >= 30.0 - 1e-9);
}
