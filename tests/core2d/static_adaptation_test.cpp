// Static adaptation (paper section 4, eqs 1-4).
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/mesh_info.h"
#include "core2d/rectangle_mesh.h"
#include "core2d/static_adaptation.h"

#include "core2d/pipeline.h"

#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"
#include "tests/support/same_mesh.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

TEST_CASE("eqs 1-4 on hand-computed values", "[static]") {
  evomesh_test::FloatingPointTrap trap;
  const ErrorStatistics s{1.0, 2.0};
  const AdaptationParameters p{1.0, 1.0, 1.0};
  // Refinement threshold E_bar + lambda sigma = 3.
  CHECK(adapted_density(0.3, 4.0, s, p) == Approx(0.3 / 1.5));   // e = (4 - 1 - 2)/2 = 0.5
  CHECK(adapted_density(0.3, 10.0, s, p) == Approx(0.3 / 2.0));  // e = 3.5, min(e, 1) = 1
  CHECK(adapted_density(0.3, 3.0, s, p) == 0.3);                 // not above the threshold
  // Coarsening threshold E_bar - mu sigma = -1.
  CHECK(adapted_density(0.3, -2.0, s, p) == Approx(0.3 * 1.5));  // e = (1 - 2 + 2)/2 = 0.5
  CHECK(adapted_density(0.3, -9.0, s, p) == Approx(0.3 * 2.0));  // e = 4 -> 1
  CHECK(adapted_density(0.3, -1.0, s, p) == 0.3);
  // lambda, mu, alpha.
  const AdaptationParameters q{0.5, 2.0, 3.0};
  CHECK(adapted_density(1.0, 2.5, s, q) == Approx(1.0 / (1.0 + 3.0 * 0.25)));  // e = (2.5 - 1 - 1)/2
  CHECK(adapted_density(1.0, -4.0, s, q) == Approx(1.0 * (1.0 + 3.0 * 0.5)));  // e = (1 - 4 + 4)/2
  // sigma = 0 changes nothing.
  CHECK(adapted_density(0.7, 100.0, ErrorStatistics{5.0, 0.0}, p) == 0.7);
}

TEST_CASE("the statistics are weighted by dual areas", "[static]") {
  evomesh_test::FloatingPointTrap trap;
  RectangleOptions o;
  o.nx = 10;
  o.ny = 7;
  const TriMesh mesh = make_rectangle_mesh(o);
  std::vector<double> x(mesh.n_vertices()), c(mesh.n_vertices(), 2.5);
  for (VertexHandle v : mesh.vertices()) x[static_cast<std::size_t>(v.idx())] = mesh.point(v)[0];
  // The dual-area mean of a linear function is its exact mean over the domain.
  CHECK(error_statistics(mesh, x).mean == Approx(0.5).epsilon(1e-13));
  const ErrorStatistics sc = error_statistics(mesh, c);
  CHECK(sc.mean == Approx(2.5));
  CHECK(sc.sigma == Approx(0.0).margin(1e-7));
}

TEST_CASE("adaptation to a Gaussian refines its core at least 3x, keeps quality and validity", "[static]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh mesh = mesh_domain(builtin_domain("square"), MesherOptions{0.05, 0, true, {}});
  const Vec3 centre(0.5, 0.5, 0);
  ErrorSource source;
  source.function = [&](const Point3& p) { return std::exp(-(Vec3(p[0], p[1], p[2]) - centre).sqrnorm() / (0.1 * 0.1)); };
  const AdaptationCounts counts = adapt_to_error(mesh, source);
  const CheckReport r = check_mesh(mesh);
  INFO(r.to_string());
  REQUIRE(r.ok());
  CHECK(counts.insertions > 0);
  CHECK(mesh.find_field("evomesh:base_rho") < 0);
  const MeshInfo info = mesh_info(mesh);
  CHECK(info.min_angle_deg >= 25.0);
  // Element density (triangles per unit area) near the centre and far from it.
  auto density = [&](const Vec3& at, double radius) {
    double area = 0, count = 0;
    for (FaceHandle f : mesh.faces()) {
      Vec3 c(0, 0, 0);
      for (VertexHandle v : mesh.fv_range(f)) c += mesh.point(v) / 3.0;
      if ((c - at).norm() < radius) count += 1;
    }
    area = M_PI * radius * radius;
    return count / area;
  };
  const double near = density(centre, 0.05), far = density(Vec3(0.12, 0.12, 0), 0.08);
  INFO("density near " << near << " far " << far);
  CHECK(near >= 3.0 * far);
}

// STYLE rule 8: step() makes one elementary attempt, run() loops over it, and the two give the same mesh.
TEST_CASE("static adaptation: stepping and running give the same mesh, through every stage of every pass", "[static]") {
  evomesh_test::FloatingPointTrap trap;
  const TriMesh start = mesh_domain(builtin_domain("square"), MesherOptions{0.08, 0, true, {}});
  ErrorSource source;
  source.function = [](const Point3& p) { return std::exp(-((p[0] - 0.3) * (p[0] - 0.3) + (p[1] - 0.6) * (p[1] - 0.6)) / 0.01); };
  StaticAdaptationOptions<TriMesh> options;
  options.passes = 2;
  TriMesh ran = start, stepped = start;
  const AdaptationCounts counts = adapt_to_error(ran, source, options);
  struct StageLog : AdaptationListener<TriMesh> {
    std::vector<std::pair<int, AdaptationStage>> ends;
    std::vector<std::string> problems;
    void on_stage_end(int pass, AdaptationStage stage, const TriMesh& mesh) override {
      ends.emplace_back(pass, stage);
      const CheckReport r = check_mesh(mesh);
      if (!r.ok()) problems.push_back(r.to_string());
    }
  } log;
  StaticAdaptation adaptation(stepped, source, options, nullptr, &log);
  std::size_t attempts = 0;
  std::vector<AdaptationStage> stages_seen;
  while (adaptation.step() != StepStatus::Done) {
    ++attempts;
    if (stages_seen.empty() || stages_seen.back() != adaptation.stage()) stages_seen.push_back(adaptation.stage());
  }
  CHECK(adaptation.done());
  CHECK(adaptation.pass() == 2);
  CHECK(evomesh_test::mesh_difference(ran, stepped) == "");
  CHECK(adaptation.counts().insertions == counts.insertions);
  CHECK(adaptation.counts().collapses == counts.collapses);
  CHECK(attempts >= counts.insertions + counts.collapses + 2);  // at least: every operation and one estimate per pass
  CHECK(stages_seen.front() == AdaptationStage::Estimate);
  CHECK(stepped.find_field("evomesh:base_rho") < 0);
  // The listener hears each stage of each pass end once, in order, on a valid mesh.
  const AdaptationStage order[] = {AdaptationStage::Estimate, AdaptationStage::Coarsen, AdaptationStage::Swap,
                                   AdaptationStage::Enrich};
  REQUIRE(log.ends.size() == 8);
  for (std::size_t i = 0; i < log.ends.size(); ++i) {
    CHECK(log.ends[i].first == int(i / 4));
    CHECK(log.ends[i].second == order[i % 4]);
  }
  CHECK(log.problems.empty());
  const CheckReport r = check_mesh(stepped);
  INFO(r.to_string());
  CHECK(r.ok());
}

TEST_CASE("the refine pipeline: swap, rho, coarsen, swap, enrich, and stepping and running agree", "[static][pipeline]") {
  evomesh_test::FloatingPointTrap trap;
  TriMesh start = mesh_domain(builtin_domain("disk-in-duct"), MesherOptions{0.1});
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  REQUIRE(options.stages == std::vector<PipelineStage>{PipelineStage::Swap, PipelineStage::Rho, PipelineStage::Coarsen, PipelineStage::Swap,
                                                       PipelineStage::Enrich});
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = 0.06;
  TriMesh ran = start, stepped = start;
  Pipeline pipeline(ran, options);
  pipeline.run();
  REQUIRE(pipeline.records().size() == 5);
  CHECK(pipeline.records()[4].insertions > 0);
  Pipeline stepper(stepped, options);
  while (stepper.step() != StepStatus::Done) {
  }
  CHECK(evomesh_test::mesh_difference(ran, stepped) == "");
  const CheckReport r = check_mesh(stepped);
  INFO(r.to_string());
  CHECK(r.ok());
  // To rho: a mean edge within 15% of 0.06 (as refine to H promises).
  double sum = 0;
  std::size_t n = 0;
  for (EdgeHandle e : stepped.edges()) {
    sum += stepped.calc_edge_length(e);
    ++n;
  }
  CHECK(sum / static_cast<double>(n) == Approx(0.06).epsilon(0.15));
}

