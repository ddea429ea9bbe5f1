// Element fields through every operator in 3D (common/element_transfer.h, the rules of
// common/field_set.h), with the totals after every operation and the validity checker along the way:
//  - on flat boundaries (the box cut in two halves, tests/data/core3d/two_halves.geo) refine,
//    coarsen and swap keep each region's integral of a Conserve and a ConserveLinear field to
//    round-off, a constant stays constant, ConserveLinear reproduces a linear field and keeps a step
//    inside its [min, max], Inject gives only old values;
//  - over 20 cycles of a moving body (the spherical inclusion of two_volumes.geo, a curved
//    interface) the total of a conserved field stays equal to its initial value within 1e-12.
#include "common/dynamic_cycle.h"
#include "common/element_transfer.h"
#include "common/moved_fields.h"
#include "common/pipeline.h"
#include "core3d/check.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/mesh_motion.h"
#include "core3d/pipeline.h"
#include "core3d/tet_mesh.h"
#include "io/mesh_io.h"

#include <catch2/catch.hpp>

#include "tests/support/element_fields.h"
#include "tests/support/floating_point_trap.h"

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core3d;
using evomesh_test::centroid;
using evomesh_test::total_change;
using evomesh_test::totals;

namespace {

TetMesh read_test_mesh(const std::string& name) {
  std::vector<std::string> warnings;
  return TetMesh::from_data(read_mesh(std::string(EVOMESH_TEST_DATA) + "/core3d/" + name, warnings), warnings);
}

double linear(const Point3& p) { return 1.0 + 0.3 * p[0] - 0.2 * p[1] + 0.1 * p[2]; }

// After every applied operation: every tetrahedron in one of `regions`, the totals of `conserved`
// every 20 operations as they started (the largest relative change kept), and every 40 the validity
// checker (both at the end too).
struct EveryOperationTotals : OperationObserver {
  const TetMesh* mesh = nullptr;
  std::set<int> regions;
  std::vector<int> conserved;
  std::vector<std::map<int, double>> start;
  std::size_t applied = 0;
  double worst = 0;
  std::vector<std::string> problems;
  void begin() {
    start.clear();
    for (int f : conserved) start.push_back(totals(*mesh, f));
  }
  void on_operation(const OperationEvent& event) override {
    if (!event.applied() || event.kind == OperationKind::MoveSubstep || problems.size() > 3) return;
    ++applied;
    for (int t = 0; t < static_cast<int>(mesh->n_tet_slots()); ++t)
      if (!mesh->is_deleted(t) && !regions.count(mesh->region(t))) {
        problems.push_back(std::string(event.stage) + ": a tetrahedron of region " + std::to_string(mesh->region(t)));
        break;
      }
    if (applied % 20 != 0) return;  // (each total is a pass over the mesh)
    for (std::size_t k = 0; k < conserved.size(); ++k) {
      const double change = total_change(start[k], totals(*mesh, conserved[k]));
      if (change > 1e-12 && worst <= 1e-12) problems.push_back(std::string(event.stage) + " (" + to_string(event.kind) + "): a total changed by " + std::to_string(change));
      worst = std::max(worst, change);
    }
    if (applied % 40 != 0) return;
    const CheckReport r = check_mesh(*mesh);
    if (!r.ok()) problems.push_back(std::string(event.stage) + " (" + to_string(event.kind) + "): " + r.to_string());
  }
};

// The distance from p to the boundary of the unit cube of region r (21: [0,1]^3, 22: [1,2]x[0,1]^2).
double to_region_boundary(const Point3& p, int region) {
  const double x0 = region == 21 ? 0.0 : 1.0;
  return std::min({p[0] - x0, x0 + 1.0 - p[0], p[1], 1.0 - p[1], p[2], 1.0 - p[2]});
}

}  // namespace

TEST_CASE("element fields through refine, coarsen and swap on flat boundaries: totals, constants, linear fields, bounds", "[fields][elements]") {
  evomesh_test::FloatingPointTrap trap;
  const TetMesh input = read_test_mesh("two_halves.msh");
  for (const char* recipe : {"refine", "coarsen", "swap"}) {
    INFO(recipe);
    const std::string how = recipe;
    TetMesh mesh = input;
    const int constant = mesh.add_element_field({"constant", 1, ElementRule::Conserve});
    const int lin = mesh.add_element_field({"linear", 1, ElementRule::ConserveLinear});
    const int lin1 = mesh.add_element_field({"linear first order", 1, ElementRule::Conserve});
    const int step = mesh.add_element_field({"step", 1, ElementRule::ConserveLinear});
    const int label = mesh.add_element_field({"label", 1, ElementRule::Inject});
    std::set<double> labels;
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
      const Point3 c = centroid(mesh, t);
      mesh.element_field(t, constant, 0) = 2.5;
      mesh.element_field(t, lin, 0) = mesh.element_field(t, lin1, 0) = linear(c);
      mesh.element_field(t, step, 0) = c[0] < 0.6 || (c[0] > 1.4 && c[2] > 0.5) ? 1.0 : 3.0;
      mesh.element_field(t, label, 0) = t;
      labels.insert(t);
    }
    const std::int64_t first_new_id = mesh.next_element_id();
    EveryOperationTotals check;
    check.mesh = &mesh;
    check.regions = {21, 22};
    check.conserved = {constant, lin, lin1, step};
    check.begin();
    PipelineOptions<TetMesh> options = how == "refine" ? refine_pipeline<TetMesh>() : how == "coarsen" ? coarsen_pipeline<TetMesh>() : swap_pipeline<TetMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = how == "refine" ? 0.1 : 0.4;
    Pipeline<TetMesh> pipeline(mesh, options, &check);
    pipeline.run();
    const CheckReport report = check_mesh(mesh);
    INFO(report.to_string());
    REQUIRE(report.ok());
    CHECK(check.applied > 0);
    CHECK(check.problems.empty());
    for (const std::string& p : check.problems) UNSCOPED_INFO(p);
    CHECK(check.worst < 1e-12);  // every operation keeps each region's integral

    double constant_error = 0, linear_inner = 0, linear_all = 0;
    std::size_t inner = 0, reshaped = 0;
    std::set<std::int64_t> ids;
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
      if (mesh.is_deleted(t)) continue;
      const Point3 c = centroid(mesh, t);
      constant_error = std::max(constant_error, std::fabs(mesh.element_field(t, constant, 0) - 2.5));
      const double error = std::fabs(mesh.element_field(t, lin, 0) - linear(c));
      linear_all = std::max(linear_all, error);
      if (to_region_boundary(c, mesh.region(t)) > 0.2) {
        linear_inner = std::max(linear_inner, error);
        ++inner;
      }
      CHECK(labels.count(mesh.element_field(t, label, 0)) == 1);
      ids.insert(mesh.element_id(t));
      reshaped += mesh.element_id(t) >= first_new_id;
    }
    INFO("constant " << constant_error << ", linear inside " << linear_inner << " (" << inner << " elements), everywhere " << linear_all << "; "
                     << reshaped << " of " << mesh.n_tets() << " tetrahedra new or reshaped");
    CHECK(constant_error < 1e-13);
    CHECK(linear_all < 1e-12);
    const auto [lo, hi] = evomesh_test::range(mesh, step);
    CHECK(lo >= 1.0 - 1e-12);
    CHECK(hi <= 3.0 + 1e-12);
    CHECK(ids.size() == mesh.n_tets());
    CHECK(reshaped > 20);
  }
}

TEST_CASE("20 cycles of a moving inclusion keep the totals of conserved element fields within 1e-12", "[fields][elements][cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh mesh = read_test_mesh("two_volumes.msh");
  const int density = mesh.add_element_field({"density", 1, ElementRule::Conserve});
  const int smooth = mesh.add_element_field({"smooth", 1, ElementRule::ConserveLinear});
  const int momentum = mesh.add_element_field({"momentum", 3, ElementRule::Conserve});
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    const Point3 c = centroid(mesh, t);
    mesh.element_field(t, density, 0) = mesh.region(t) == 11 ? 7.8 : 1.0 + c[0] * c[1];
    mesh.element_field(t, smooth, 0) = 1.5 + std::sin(3 * c[0]) + c[2];
    for (int k = 0; k < 3; ++k) mesh.element_field(t, momentum, k) = c[static_cast<std::size_t>(k)] - 0.4;
  }
  std::vector<std::map<int, double>> before;
  for (int k = 0; k < 3; ++k) before.push_back(totals(mesh, momentum, k));
  EveryOperationTotals check;
  check.mesh = &mesh;
  check.regions = {10, 11};
  check.conserved = {density, smooth};
  check.begin();
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.02, 0.0, 0.0));  // 0.4 in 20 cycles
  DynamicCycle<TetMesh> cycle(mesh, motion, 20, {}, &check);
  REQUIRE(cycle.run());
  REQUIRE(check_mesh(mesh).ok());
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  CHECK(check.applied > 500);
  double change = check.worst;
  for (int k = 0; k < 3; ++k) change = std::max(change, total_change(before[static_cast<std::size_t>(k)], totals(mesh, momentum, k)));
  INFO("largest relative change of a region's total over 20 cycles: " << change);
  CHECK(change < 1e-12);
  const auto [lo, hi] = evomesh_test::range(mesh, density);
  INFO("density in [" << lo << ", " << hi << "] (initially [1, 7.8])");
  CHECK(lo > 0.3);
  CHECK(hi < 7.8 * 1.3);
}

TEST_CASE("transfer_element_fields between two tetrahedral meshes of the same domain: totals and linear fields", "[fields][elements]") {
  evomesh_test::FloatingPointTrap trap;
  TetMesh coarse = read_test_mesh("two_halves.msh");
  const int lin = coarse.add_element_field({"linear", 1, ElementRule::ConserveLinear});
  const int mass = coarse.add_element_field({"mass", 3, ElementRule::Conserve});
  const int label = coarse.add_element_field({"label", 1, ElementRule::Inject});
  for (int t = 0; t < static_cast<int>(coarse.n_tet_slots()); ++t) {
    const Point3 c = centroid(coarse, t);
    coarse.element_field(t, lin, 0) = linear(c);
    for (int k = 0; k < 3; ++k) coarse.element_field(t, mass, k) = 1.0 + std::sin(5 * c[0]) * c[static_cast<std::size_t>(k)];
    coarse.element_field(t, label, 0) = t;
  }
  TetMesh fine = read_test_mesh("two_halves.msh");
  PipelineOptions<TetMesh> options = refine_pipeline<TetMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.12;
  Pipeline<TetMesh>(fine, options).run();
  const ElementTransferReport report = transfer_element_fields(coarse, fine);
  CHECK(report.elements == fine.n_tets());
  CHECK(report.partly_outside == 0);
  const int g_lin = fine.find_element_field("linear"), g_mass = fine.find_element_field("mass"), g_label = fine.find_element_field("label");
  REQUIRE(g_lin >= 0);
  for (int k = 0; k < 3; ++k) CHECK(total_change(totals(coarse, mass, k), totals(fine, g_mass, k)) < 1e-12);
  CHECK(total_change(totals(coarse, lin), totals(fine, g_lin)) < 1e-12);
  double linear_error = 0;
  for (int t = 0; t < static_cast<int>(fine.n_tet_slots()); ++t) {
    if (fine.is_deleted(t)) continue;
    linear_error = std::max(linear_error, std::fabs(fine.element_field(t, g_lin, 0) - linear(centroid(fine, t))));
    const double l = fine.element_field(t, g_label, 0);
    CHECK((l == std::floor(l) && l >= 0 && l < static_cast<double>(coarse.n_tets())));
  }
  CHECK(linear_error < 1e-12);
}
