// Element fields through every operator in 2D (common/element_transfer.h, the rules of
// common/field_set.h), with the validity checker and the totals after every operation:
//  - on straight boundaries (two squares, tests/data/core2d/two_squares.geo) refine, coarsen and
//    swap keep each region's integral of a Conserve and a ConserveLinear field to round-off, a
//    constant stays constant, ConserveLinear reproduces a linear field away from the boundary and
//    keeps a step inside its [min, max], Inject gives only old values;
//  - over 20 cycles of a moving body (gmsh's circular inclusion, whose interface is curved) the
//    total of a conserved field stays equal to its initial value within 1e-12 relative: the
//    movement keeps each element's integral, the operators each patch's;
//  - mesh-to-mesh transfer keeps totals and linear fields, and its measured order is 1 for conserve
//    and 2 for conserve-linear (L1, a smooth field between two non-nested meshes of the square).
#include "common/dynamic_cycle.h"
#include "common/element_transfer.h"
#include "common/moved_fields.h"
#include "common/pipeline.h"
#include "core2d/check.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_motion.h"
#include "core2d/pipeline.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/tri_mesh.h"

#include <catch2/catch.hpp>

#include "tests/support/element_fields.h"
#include "tests/support/floating_point_trap.h"
#include "tests/support/user_mesh_2d.h"

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;
using evomesh_test::centroid;
using evomesh_test::total_change;
using evomesh_test::totals;

namespace {

double linear(const Point3& p) { return 1.0 + 0.3 * p[0] - 0.2 * p[1]; }

// Checks, after every applied operation, the mesh (valid, regions kept) and the totals of the
// conserved fields `conserved` against their values at the start.
struct EveryOperationTotals : evomesh_test::EveryOperation {
  std::vector<int> conserved;
  std::vector<std::map<int, double>> start;
  double worst = 0;
  void begin() {
    start.clear();
    for (int f : conserved) start.push_back(totals(*mesh, f));
  }
  std::string first_change;
  void on_operation(const OperationEvent& event) override {
    EveryOperation::on_operation(event);
    if (!event.applied() || event.kind == OperationKind::MoveSubstep) return;
    for (std::size_t k = 0; k < conserved.size(); ++k) {
      const double change = total_change(start[k], totals(*mesh, conserved[k]));
      if (change > 1e-13 && first_change.empty()) first_change = std::string(event.stage) + " " + std::to_string(static_cast<int>(event.kind));
      worst = std::max(worst, change);
    }
  }
};

// The distance from p to the boundary of the square of region r ([0,1]^2 or [1,2]x[0,1]).
double to_region_boundary(const Point3& p, int region) {
  const double x0 = region == 1 ? 0.0 : 1.0;
  return std::min({p[0] - x0, x0 + 1.0 - p[0], p[1], 1.0 - p[1]});
}

}  // namespace

TEST_CASE("element fields through refine, coarsen and swap on straight boundaries: totals, constants, linear fields, bounds", "[fields][elements]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh input = evomesh_test::read_test_mesh("two_squares.msh");
  for (const char* recipe : {"refine", "coarsen", "swap"}) {
    INFO(recipe);
    const std::string how = recipe;
    TriMesh mesh = input;
    if (how == "swap") {  // every interior vertex moved by up to 0.3 of its shortest edge: far from Delaunay
      std::mt19937 random(7);
      std::uniform_real_distribution<double> offset(-0.3, 0.3);
      for (VertexHandle v : mesh.vertices()) {
        if (mesh.is_boundary(v) || mesh.is_constrained(v)) continue;
        double shortest = 1e300;
        for (HalfedgeHandle h : mesh.voh_range(v)) shortest = std::min(shortest, mesh.calc_edge_length(h));
        mesh.set_point(v, mesh.point(v) + Vec3(offset(random) * shortest, offset(random) * shortest, 0));
      }
      REQUIRE(check_mesh(mesh).ok());
    }
    const int constant = mesh.add_element_field({"constant", 1, ElementRule::Conserve});
    const int lin = mesh.add_element_field({"linear", 1, ElementRule::ConserveLinear});
    const int lin1 = mesh.add_element_field({"linear first order", 1, ElementRule::Conserve});
    const int step = mesh.add_element_field({"step", 1, ElementRule::ConserveLinear});
    const int label = mesh.add_element_field({"label", 1, ElementRule::Inject});
    const int scratch = mesh.add_element_field({"scratch", 1, ElementRule::Recompute});
    std::set<double> labels;
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
      const Point3 c = centroid(mesh, e);
      mesh.element_field(e, constant, 0) = 2.5;
      mesh.element_field(e, lin, 0) = mesh.element_field(e, lin1, 0) = linear(c);
      mesh.element_field(e, step, 0) = c[0] < 0.7 || (c[0] > 1.4 && c[1] > 0.5) ? 1.0 : 3.0;
      mesh.element_field(e, label, 0) = e;
      mesh.element_field(e, scratch, 0) = 1.0;
      labels.insert(e);
    }
    const std::int64_t first_new_id = mesh.next_element_id();
    EveryOperationTotals check;
    check.mesh = &mesh;
    check.regions = {1, 2};
    check.conserved = {constant, lin, lin1, step};
    check.begin();
    PipelineOptions<TriMesh> options = how == "refine" ? refine_pipeline<TriMesh>() : how == "coarsen" ? coarsen_pipeline<TriMesh>() : swap_pipeline<TriMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = how == "refine" ? 0.03 : 0.2;
    Pipeline<TriMesh> pipeline(mesh, options, &check);
    pipeline.run();
    CHECK(check.applied > 0);
    CHECK(check.problems.empty());
    for (const std::string& p : check.problems) UNSCOPED_INFO(p);
    CHECK(check.worst < 1e-13);  // every operation keeps each region's integral

    double constant_error = 0, linear_inner = 0, linear_all = 0;
    std::size_t inner = 0, recomputed = 0, reshaped = 0;
    std::set<std::int64_t> ids;
    for (FaceHandle f : mesh.faces()) {
      const int e = f.idx();
      const Point3 c = centroid(mesh, e);
      constant_error = std::max(constant_error, std::fabs(mesh.element_field(e, constant, 0) - 2.5));
      const double error = std::fabs(mesh.element_field(e, lin, 0) - linear(c));
      linear_all = std::max(linear_all, error);
      if (to_region_boundary(c, mesh.region(f)) > 0.25) {
        linear_inner = std::max(linear_inner, error);
        ++inner;
      }
      CHECK(labels.count(mesh.element_field(e, label, 0)) == 1);
      recomputed += mesh.element_field(e, scratch, 0) == 0.0;
      ids.insert(mesh.element_id(e));
      reshaped += mesh.element_id(e) >= first_new_id;
    }
    INFO(reshaped << " of " << mesh.n_faces() << " elements new or reshaped");
    CHECK(reshaped > (how == "swap" ? 20u : 100u));
    INFO("constant " << constant_error << ", linear inside " << linear_inner << " (" << inner << " elements), everywhere " << linear_all);
    CHECK(constant_error < 1e-14);
    CHECK(inner > 20);
    CHECK(linear_inner < 1e-12);
    CHECK(linear_all < 0.05);
    const auto [lo, hi] = evomesh_test::range(mesh, step);
    CHECK(lo >= 1.0 - 1e-12);
    CHECK(hi <= 3.0 + 1e-12);
    CHECK(recomputed > 0);            // the new elements
    CHECK(ids.size() == mesh.n_faces());  // stable ids stay unique
  }
}

TEST_CASE("20 cycles of a moving inclusion keep the total of a conserved element field within 1e-12", "[fields][elements][cycle]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  const int density = mesh.add_element_field({"density", 1, ElementRule::Conserve});
  const int smooth = mesh.add_element_field({"smooth", 1, ElementRule::ConserveLinear});
  const int momentum = mesh.add_element_field({"momentum", 2, ElementRule::Conserve});
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
    const Point3 c = centroid(mesh, e);
    mesh.element_field(e, density, 0) = mesh.region(FaceHandle(e)) == 11 ? 7.8 : 1.0 + c[0] * c[1];
    mesh.element_field(e, smooth, 0) = 1.5 + std::sin(3 * c[0]) + c[1];
    mesh.element_field(e, momentum, 0) = c[1] - 0.4;  // both signs: the correction shifts instead of scaling
    mesh.element_field(e, momentum, 1) = 0.5 - c[0];
  }
  const auto d0 = totals(mesh, density), s0 = totals(mesh, smooth), m0 = totals(mesh, momentum, 0), m1 = totals(mesh, momentum, 1);
  EveryOperationTotals check;
  check.mesh = &mesh;
  check.regions = {10, 11};
  check.conserved = {density, smooth};
  check.begin();
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.01, 0.005));  // the inclusion, 0.2 along x in 20 cycles
  DynamicCycle<TriMesh> cycle(mesh, motion, 20, {}, &check);
  REQUIRE(cycle.run());
  CHECK(check.problems.empty());
  for (const std::string& p : check.problems) UNSCOPED_INFO(p);
  CHECK(check.applied > 500);
  const double change = std::max({total_change(d0, totals(mesh, density)), total_change(s0, totals(mesh, smooth)),
                                  total_change(m0, totals(mesh, momentum, 0)), total_change(m1, totals(mesh, momentum, 1))});
  INFO("largest relative change of a region's total over 20 cycles: " << change << "; first at " << check.first_change);
  CHECK(change < 1e-12);
  // The movement keeps each element's integral, so a density changes with its element's area (the
  // documented choice: the content moves with the element); it stays positive (scaled, never shifted).
  const auto [lo, hi] = evomesh_test::range(mesh, density);
  INFO("density in [" << lo << ", " << hi << "] (initially [1, 7.8])");
  CHECK(lo > 0.3);
  CHECK(hi < 7.8 * 1.3);
}

TEST_CASE("the movement keeps each element's integral of a conserved field, inject fields keep their values", "[fields][elements][motion]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = evomesh_test::read_test_mesh("inclusion.msh");
  const int density = mesh.add_element_field({"density", 1, ElementRule::Conserve});
  const int label = mesh.add_element_field({"label", 1, ElementRule::Inject});
  std::vector<double> content(mesh.n_faces());
  for (FaceHandle f : mesh.faces()) {
    mesh.element_field(f.idx(), density, 0) = 1.0 + 0.01 * f.idx();
    mesh.element_field(f.idx(), label, 0) = f.idx();
    content[static_cast<std::size_t>(f.idx())] = mesh.element_field(f.idx(), density, 0) * mesh.element_measure(f.idx());
  }
  BoundaryMotion motion;
  motion.set(5, TagMotion::translation_by(0.15, 0.05));
  MeshMover mover(mesh, motion);
  REQUIRE(mover.run());
  REQUIRE(check_mesh(mesh).ok());
  double worst = 0;
  std::size_t changed = 0;
  for (FaceHandle f : mesh.faces()) {
    const double now = mesh.element_field(f.idx(), density, 0) * mesh.element_measure(f.idx());
    worst = std::max(worst, std::fabs(now - content[static_cast<std::size_t>(f.idx())]) / content[static_cast<std::size_t>(f.idx())]);
    changed += mesh.element_field(f.idx(), density, 0) != 1.0 + 0.01 * f.idx();
    CHECK(mesh.element_field(f.idx(), label, 0) == f.idx());
  }
  CHECK(worst < 1e-14);
  CHECK(changed > 100);
}

TEST_CASE("transfer_element_fields between two meshes of the same domain: totals, constants and linear fields", "[fields][elements]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh coarse = evomesh_test::read_test_mesh("two_squares.msh");
  const int constant = coarse.add_element_field({"constant", 1, ElementRule::Conserve});
  const int lin = coarse.add_element_field({"linear", 1, ElementRule::ConserveLinear});
  const int mass = coarse.add_element_field({"mass", 2, ElementRule::Conserve});
  const int label = coarse.add_element_field({"label", 1, ElementRule::Inject});
  for (FaceHandle f : coarse.faces()) {
    const Point3 c = centroid(coarse, f.idx());
    coarse.element_field(f.idx(), constant, 0) = -4.0;
    coarse.element_field(f.idx(), lin, 0) = linear(c);
    coarse.element_field(f.idx(), mass, 0) = 1.0 + std::sin(5 * c[0]) * c[1];
    coarse.element_field(f.idx(), mass, 1) = f.idx() % 7;
    coarse.element_field(f.idx(), label, 0) = f.idx();
  }
  TriMesh fine = evomesh_test::read_test_mesh("two_squares.msh");
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.025;
  Pipeline<TriMesh>(fine, options).run();
  const ElementTransferReport report = transfer_element_fields(coarse, fine);
  CHECK(report.elements == fine.n_faces());
  CHECK(report.partly_outside == 0);
  const int g_constant = fine.find_element_field("constant"), g_lin = fine.find_element_field("linear");
  const int g_mass = fine.find_element_field("mass"), g_label = fine.find_element_field("label");
  REQUIRE(g_constant >= 0);
  REQUIRE(g_label >= 0);
  CHECK(fine.element_field_info(g_lin).rule == ElementRule::ConserveLinear);
  // Both meshes cover the two squares exactly: the integrals agree per region.
  CHECK(total_change(totals(coarse, mass, 0), totals(fine, g_mass, 0)) < 1e-13);
  CHECK(total_change(totals(coarse, mass, 1), totals(fine, g_mass, 1)) < 1e-13);
  CHECK(total_change(totals(coarse, lin), totals(fine, g_lin)) < 1e-13);
  double constant_error = 0, linear_error = 0;
  for (FaceHandle f : fine.faces()) {
    constant_error = std::max(constant_error, std::fabs(fine.element_field(f.idx(), g_constant, 0) + 4.0));
    linear_error = std::max(linear_error, std::fabs(fine.element_field(f.idx(), g_lin, 0) - linear(centroid(fine, f.idx()))));
    const double l = fine.element_field(f.idx(), g_label, 0);
    CHECK((l == std::floor(l) && l >= 0 && l < static_cast<double>(coarse.n_faces())));
  }
  CHECK(constant_error < 1e-14);
  CHECK(linear_error < 1e-12);
  // And back: the coarse mesh from the fine one keeps the totals too.
  TriMesh back = evomesh_test::read_test_mesh("two_squares.msh");
  transfer_element_fields(fine, back, {"mass"});
  CHECK(back.find_element_field("linear") < 0);
  CHECK(total_change(totals(coarse, mass, 0), totals(back, back.find_element_field("mass"), 0)) < 1e-13);
  CHECK_THROWS_WITH(transfer_element_fields(fine, back, {"nothing"}), Catch::Contains("no element field 'nothing'") && Catch::Contains("(element fields: constant (1)"));
}

namespace {

// The mean of f over the triangle x (Dunavant's degree-4 rule: exact for quartics).
template <class F>
double triangle_mean(const std::array<Point3, 3>& x, F f) {
  const double a[2] = {0.445948490915965, 0.091576213509771}, w[2] = {0.223381589678011, 0.109951743655322};
  double sum = 0;
  for (int k = 0; k < 2; ++k) {
    const double b = 1 - 2 * a[k];
    const double l[3][3] = {{a[k], a[k], b}, {a[k], b, a[k]}, {b, a[k], a[k]}};
    for (const auto& li : l) {
      Point3 p{0, 0, 0};
      for (int i = 0; i < 3; ++i) p = add(p, times(li[i], x[static_cast<std::size_t>(i)]));
      sum += w[k] * f(p);
    }
  }
  return sum;
}

// The L1 error of the transfer of f's cell means from an n x n union-jack mesh of the unit square to
// a (3n/2 + 1)^2 mesh of one-way diagonals (the two never nest), under `rule`.
double transfer_error(int n, ElementRule rule) {
  auto f = [](const Point3& p) { return std::sin(2 * p[0]) * std::cos(3 * p[1]) + p[0] * p[1]; };
  auto corners = [](const TriMesh& mesh, FaceHandle t) {
    std::array<Point3, 3> x;
    const auto v = mesh.element_vertices(t.idx());
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = mesh.position(v[static_cast<std::size_t>(i)]);
    return x;
  };
  RectangleOptions source_options;
  source_options.nx = source_options.ny = n;
  TriMesh source = make_rectangle_mesh(source_options);
  const int u = source.add_element_field({"u", 1, rule});
  for (FaceHandle t : source.faces()) source.element_field(t.idx(), u, 0) = triangle_mean(corners(source, t), f);
  RectangleOptions target_options;
  target_options.nx = target_options.ny = 3 * n / 2 + 1;
  target_options.alternate = false;
  TriMesh target = make_rectangle_mesh(target_options);
  transfer_element_fields(source, target);
  const int g = target.find_element_field("u");
  double error = 0;
  for (FaceHandle t : target.faces())
    error += std::fabs(target.element_field(t.idx(), g, 0) - triangle_mean(corners(target, t), f)) * target.element_measure(t.idx());
  return error;
}

}  // namespace

TEST_CASE("the measured accuracy order of the element rules: conserve first, conserve-linear second", "[fields][elements]") {
  evomesh_test::FloatingPointTrap trap;
  for (ElementRule rule : {ElementRule::Conserve, ElementRule::ConserveLinear}) {
    std::vector<double> errors;
    for (int n : {8, 16, 32, 64}) errors.push_back(transfer_error(n, rule));
    const double order = std::log2(errors[2] / errors[3]);
    INFO(to_string(rule) << ": L1 errors " << errors[0] << " " << errors[1] << " " << errors[2] << " " << errors[3] << ", order "
                         << std::log2(errors[0] / errors[1]) << " " << std::log2(errors[1] / errors[2]) << " " << order);
    CHECK(order > (rule == ElementRule::Conserve ? 0.9 : 1.8));
    CHECK(order < (rule == ElementRule::Conserve ? 1.3 : 2.4));
  }
}
