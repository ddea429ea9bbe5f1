// Enrichment on features far below the size (issue 27): notches, a thin slit, nearly touching
// boundaries, a 1-degree input angle, a triangle flat to 1e-12. Every run must end (no loop, no
// exhausted work bound), leave a valid mesh after every stage, stay within the stated work bound,
// and meet 30 degrees (CPI) outside the small features' neighbourhoods, as core2d/enrichment.h
// defines them.
//
// The work bound asserted here, stated independently of the enricher's own (which is a cap): a
// domain of area A refined to rho with a feature of size s costs no more than
//     3 * (estimated triangles of rho) + 400 * (1 + log2(max(rho / s, 1)))
// insertions and splits per feature (Ruppert's size optimality: the triangles a graded mesh needs
// around a point feature grow with log(rho / s); see the header). The measured counts are printed
// with -s.
#include "common/element_quality.h"
#include "common/pipeline.h"
#include "core2d/check.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/enrichment.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core2d/planar_domain.h"
#include "io/gmsh.h"
#include "tests/support/floating_point_trap.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace evomesh;
using namespace evomesh::core2d;

namespace {

void require_ok(const TriMesh& mesh, const std::string& when) {
  const CheckReport r = check_mesh(mesh);
  INFO(when << ": " << r.to_string());
  REQUIRE(r.ok());
}

DomainPiece segment(int tag, Vec3 a, Vec3 b) {
  DomainPiece p;
  p.tag = tag;
  p.kind = CurveKind::Segment;
  p.a = a;
  p.b = b;
  return p;
}

// A closed polygon of segments, tag 1.
std::vector<DomainPiece> polygon(const std::vector<Vec3>& corners) {
  std::vector<DomainPiece> loop;
  for (std::size_t i = 0; i < corners.size(); ++i) loop.push_back(segment(1, corners[i], corners[(i + 1) % corners.size()]));
  return loop;
}

PlanarDomain domain_of(const std::string& name, std::vector<std::vector<DomainPiece>> loops) {
  PlanarDomain d;
  d.name = name;
  d.loops = std::move(loops);
  d.tag_names = {{1, "walls"}};
  d.default_size = 0.1;
  return d;
}

// The unit square with a square notch of side s cut into its bottom edge at x = 0.77 (where gmsh's
// mesh of it looped before the fix).
PlanarDomain notch_domain(double s) {
  const double x = 0.77;
  return domain_of("notch", {polygon({Vec3(0, 0, 0), Vec3(x - s / 2, 0, 0), Vec3(x - s / 2, s, 0), Vec3(x + s / 2, s, 0), Vec3(x + s / 2, 0, 0),
                                      Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)})});
}

// A slit of width w and depth 0.3 cut up into the square from its bottom edge at x = 0.5.
PlanarDomain slit_domain(double w) {
  return domain_of("slit", {polygon({Vec3(0, 0, 0), Vec3(0.5 - w / 2, 0, 0), Vec3(0.5 - w / 2, 0.3, 0), Vec3(0.5 + w / 2, 0.3, 0),
                                     Vec3(0.5 + w / 2, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)})});
}

// A disk hole of radius 0.25 whose lowest point is `gap` above the square's bottom edge.
PlanarDomain touching_domain(double gap) {
  DomainPiece circle;
  circle.tag = 1;
  circle.kind = CurveKind::Circle;
  circle.center = Vec3(0.5, 0.25 + gap, 0);
  circle.radius = 0.25;
  circle.angle0 = 0.0;
  circle.sweep = -2.0 * M_PI;  // a hole: clockwise
  return domain_of("touching", {polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}), {circle}});
}

// The unit square less the triangle (0,0), E, (0,1), E at 1 degree above the bottom edge from the
// origin: the domain's angle at the origin is 1 degree.
PlanarDomain wedge_domain(double degrees) {
  const double t = degrees * M_PI / 180.0;
  return domain_of("wedge", {polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5 * std::cos(t), 0.5 * std::sin(t), 0)})});
}

double face_min_angle(const TriMesh& mesh, FaceHandle f, Vec3* centroid) {
  Vec3 p[3];
  int k = 0;
  for (VertexHandle v : mesh.fv_range(f)) p[k++] = mesh.point(v);
  *centroid = (p[0] + p[1] + p[2]) / 3.0;
  return triangle_quality({p[0][0], p[0][1], 0}, {p[1][0], p[1][1], 0}, {p[2][0], p[2][1], 0}).min_angle_deg;
}

// The smallest angle of the triangles none of whose vertices lies within `radius` of a point of
// `centres` (the features' neighbourhood), and the smallest overall.
struct Angles {
  double away = 180.0, overall = 180.0;
};
Angles min_angles(const TriMesh& mesh, const std::vector<Vec3>& centres, double radius) {
  Angles a;
  for (FaceHandle f : mesh.faces()) {
    Vec3 c;
    const double angle = face_min_angle(mesh, f, &c);
    a.overall = std::min(a.overall, angle);
    bool near = false;
    for (VertexHandle v : mesh.fv_range(f))
      for (const Vec3& x : centres) near = near || (mesh.point(v) - x).norm() < radius;
    if (!near) a.away = std::min(a.away, angle);
  }
  return a;
}

struct Run {
  std::size_t work = 0;       // insertions plus splits of the enrich stages
  std::size_t refused = 0;
  std::size_t triangles = 0;
  double seconds = 0;
  double estimate = 0;        // the estimated triangles of rho
  double rho_max = 0;         // the largest rho at the features
};

// Checks the mesh after every stage of the refine pipeline.
struct CheckEveryStage : PipelineListener<TriMesh> {
  void on_stage_end(const PipelineRecord& record, const TriMesh& mesh) override {
    require_ok(mesh, std::string("after stage ") + to_string(record.stage));
  }
};

// The same with check_local over every triangle (items 1-3 of core2d/check.h and the double-precision
// area of item 6, not its floor), for an input that check_mesh refuses for its flatness.
struct CheckLocalEveryStage : PipelineListener<TriMesh> {
  void on_stage_end(const PipelineRecord& record, const TriMesh& mesh) override {
    std::vector<FaceHandle> faces;
    for (FaceHandle f : mesh.faces()) faces.push_back(f);
    const CheckReport r = check_local(mesh, faces);
    INFO("after stage " << to_string(record.stage) << ": " << r.to_string());
    REQUIRE(r.ok());
  }
};

// `evomesh refine IN OUT [--method M]` in-process: the default density (the input's own grading).
Run refine(TriMesh& mesh, PlacementMethod method) {
  PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
  options.rho.source = DensitySource::Input;
  options.enrichment.method = method;
  CheckEveryStage listener;
  Pipeline<TriMesh> pipeline(mesh, options, nullptr, &listener);
  const auto start = std::chrono::steady_clock::now();
  pipeline.run();
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.work = pipeline.totals().insertions + pipeline.totals().boundary_splits;
  r.refused = pipeline.totals().refused;
  r.triangles = mesh.n_faces();
  require_ok(mesh, "after refine");
  return r;
}

// The mesher at size h (rho = h), with its enricher kept to read its counts.
Run mesh_with(const PlanarDomain& domain, double h, PlacementMethod method, TriMesh* out, bool* exhausted) {
  TriMesh mesh = triangulate_boundary(domain, h);
  require_ok(mesh, "boundary triangulation");
  for (VertexHandle v : mesh.vertices()) mesh.set_rho(v, h);
  Run r;
  r.estimate = estimated_elements(mesh);
  EnrichmentOptions options;
  options.method = method;
  Enricher enricher(mesh, options);
  const auto start = std::chrono::steady_clock::now();
  enricher.run();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *exhausted = enricher.exhausted();
  r.work = enricher.n_insertions() + enricher.n_boundary_splits();
  r.refused = enricher.n_refused();
  mesh.compact();
  require_ok(mesh, "after enrichment");
  r.triangles = mesh.n_faces();
  r.rho_max = h;
  *out = std::move(mesh);
  return r;
}

double stated_bound(double estimate, double rho, double feature) {
  return 3.0 * estimate + 400.0 * (1.0 + std::log2(std::max(rho / feature, 1.0)));
}

// The neighbourhood radius of the header for a feature of size s at rho: none when the feature is
// resolved (s >= feature_fraction * rho), else 2 rho.
double neighbourhood(double s, double rho) { return s >= EnrichmentOptions{}.feature_fraction * rho ? 0.0 : 2.0 * rho; }

const char* method_name(PlacementMethod m) { return m == PlacementMethod::Circumcenter ? "cpi" : "voronoi"; }

}  // namespace

TEST_CASE("issue 27: the notch sweep, 1e-1 to 1e-9, meshed and refined, CPI and Voronoi segments", "[enrichment][small-features]") {
  evomesh_test::FloatingPointTrap trap;
  const double h = 0.1;
  for (PlacementMethod method : {PlacementMethod::Circumcenter, PlacementMethod::VoronoiSegment}) {
    for (int e = 1; e <= 9; ++e) {
      const double s = std::pow(10.0, -e);
      DYNAMIC_SECTION(method_name(method) << " notch 1e-" << e) {
        TriMesh mesh;
        bool exhausted = true;
        const Run m = mesh_with(notch_domain(s), h, method, &mesh, &exhausted);
        CHECK_FALSE(exhausted);
        const double bound = stated_bound(m.estimate, h, s);
        const std::vector<Vec3> notch = {Vec3(0.77, 0.5 * s, 0)};
        const double radius = neighbourhood(s, h) + s;
        const Angles a = min_angles(mesh, notch, radius);
        std::printf("notch %-7s 1e-%d  mesh:   %6zu insertions+splits (bound %6.0f) %6zu triangles %.3f s  min angle %.2f away (radius %.3g), %.2f overall\n",
                    method_name(method), e, m.work, bound, m.triangles, m.seconds, a.away, radius, a.overall);
        CHECK(static_cast<double>(m.work) <= bound);
        CHECK(a.away >= 29.999);

        // Refined again with the default density (the input's own grading) through the pipeline.
        const Run r = refine(mesh, method);
        const Angles b = min_angles(mesh, notch, radius);
        std::printf("notch %-7s 1e-%d  refine: %6zu insertions+splits %6zu triangles %.3f s  min angle %.2f away, %.2f overall\n", method_name(method), e,
                    r.work, r.triangles, r.seconds, b.away, b.overall);
        CHECK(static_cast<double>(r.work) <= bound);
        CHECK(b.away >= 29.999);
      }
    }
  }
}

TEST_CASE("issue 27: a thin slit, nearly touching boundaries and a 1-degree input angle end within the work bound", "[enrichment][small-features]") {
  evomesh_test::FloatingPointTrap trap;
  const double h = 0.05;
  struct Case {
    const char* name;
    PlanarDomain domain;
    std::vector<Vec3> features;  // the centres of the neighbourhoods
    double feature;              // the feature's size
    double radius;               // the neighbourhood's radius
    double features_count;       // how many point features the bound counts (a slit: its length in h)
  };
  const double w = 1e-6, gap = 1e-6, degrees = 1.0;
  std::vector<Case> cases;
  {
    std::vector<Vec3> walls;
    for (int k = 0; k <= 6; ++k) walls.push_back(Vec3(0.5, 0.05 * k, 0));  // the slit's wall vertices
    cases.push_back({"slit 1e-6", slit_domain(w), walls, w, 2.0 * h, 7});
  }
  cases.push_back({"touching 1e-6", touching_domain(gap), {Vec3(0.5, 0, 0), Vec3(0.5, gap, 0)}, gap, 2.0 * h, 1});
  // The apex's neighbourhood: the disk whose radius is its longest input edge at the start (h).
  cases.push_back({"1 degree", wedge_domain(degrees), {Vec3(0, 0, 0)}, 0.5 * std::sin(degrees * M_PI / 180.0), h, 1});
  for (PlacementMethod method : {PlacementMethod::Circumcenter, PlacementMethod::VoronoiSegment})
    for (const Case& c : cases) {
      DYNAMIC_SECTION(method_name(method) << " " << c.name) {
        TriMesh mesh;
        bool exhausted = true;
        const Run m = mesh_with(c.domain, h, method, &mesh, &exhausted);
        CHECK_FALSE(exhausted);
        const double bound = 3.0 * m.estimate + c.features_count * 400.0 * (1.0 + std::log2(std::max(h / c.feature, 1.0)));
        const Angles a = min_angles(mesh, c.features, c.radius);
        std::printf("%-8s %-14s mesh:   %6zu insertions+splits (bound %6.0f) %6zu triangles %.3f s  min angle %.2f away (radius %.3g), %.2f overall\n",
                    method_name(method), c.name, m.work, bound, m.triangles, m.seconds, a.away, c.radius, a.overall);
        CHECK(static_cast<double>(m.work) <= bound);
        CHECK(a.away >= 29.999);
        const Run r = refine(mesh, method);
        const Angles b = min_angles(mesh, c.features, c.radius);
        std::printf("%-8s %-14s refine: %6zu insertions+splits %6zu triangles %.3f s  min angle %.2f away, %.2f overall\n", method_name(method), c.name,
                    r.work, r.triangles, r.seconds, b.away, b.overall);
        CHECK(static_cast<double>(r.work) <= bound);
        CHECK(b.away >= 29.999);
      }
    }
}

TEST_CASE("issue 27: gmsh's notch of side 1e-3, read from its file, refines (it looped in Enricher::step)", "[enrichment][small-features]") {
  evomesh_test::FloatingPointTrap trap;
  for (PlacementMethod method : {PlacementMethod::Circumcenter, PlacementMethod::VoronoiSegment}) {
    DYNAMIC_SECTION(method_name(method)) {
      std::vector<std::string> warnings;
      const MeshData data = read_gmsh_file(std::string(EVOMESH_TEST_DATA) + "/core2d/notch_1e-3.msh", warnings);
      TriMesh mesh = TriMesh::from_data(data, warnings);
      require_ok(mesh, "as read");
      const Run r = refine(mesh, method);
      const Angles a = min_angles(mesh, {Vec3(0.77, 0.0005, 0)}, 0.001);
      std::printf("gmsh notch 1e-3 %-7s refine: %zu insertions+splits %zu triangles %.3f s, min angle %.2f away, %.2f overall\n", method_name(method),
                  r.work, r.triangles, r.seconds, a.away, a.overall);
      CHECK(r.work < 5000);
      CHECK(a.away >= 29.999);
    }
  }
}

TEST_CASE("issue 27: a triangle flat to 1e-12 against an interface ends the Voronoi-segment refinement", "[enrichment][small-features][voronoi]") {
  evomesh_test::FloatingPointTrap trap;
  // Two unit squares side by side, regions 1 and 2, the interface x = 1. Vertex 6 lies 1e-12 left
  // of the interface: the triangle (1, 4, 6) on it is flat but positive, and no swap can remove it
  // (its other edges' quadrilaterals are not convex). Its circumcenter lies 1e11 beyond the
  // interface, whose splits towards vertex 6 then come down to the floor: before the fix the
  // refused split was queued again at once, for ever.
  // Such a mesh is below the checker's floor (item 6 of core2d/check.h, 2A / l_max^2 >= 1e-10):
  // check_mesh refuses it, and so does the command at input. The enricher's precondition is the
  // checker's acceptance; what it still owes a mesh it gets anyway is to end, with every triangle
  // usable by its arithmetic (check_local after every stage).
  MeshData data;
  data.dim = 2;
  data.source = "flat.msh";
  data.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {0, 1, 0}, {1 - 1e-12, 0.5, 0}};
  data.elements = {0, 1, 6, 1, 4, 6, 6, 4, 5, 0, 6, 5, 1, 2, 3, 1, 3, 4};
  data.element_tags = {1, 1, 1, 1, 2, 2};
  data.facets = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0, 1, 4};
  data.facet_tags = {1, 1, 1, 1, 1, 1, 2};
  std::vector<std::string> warnings;
  for (PlacementMethod method : {PlacementMethod::VoronoiSegment, PlacementMethod::Circumcenter}) {
    for (double size : {0.0, 0.1}) {
      DYNAMIC_SECTION(method_name(method) << " size " << size) {
        TriMesh mesh = TriMesh::from_data(data, warnings);
        PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
        options.enrichment.method = method;
        if (size > 0) {
          options.rho.source = DensitySource::Uniform;
          options.rho.uniform_length = size;
        } else {
          options.rho.source = DensitySource::Input;
        }
        CHECK_FALSE(check_mesh(mesh).ok());
        CheckLocalEveryStage listener;
        Pipeline<TriMesh> pipeline(mesh, options, nullptr, &listener);
        pipeline.run();
        const PipelineRecord t = pipeline.totals();
        std::printf("flat triangle %-7s size %.2g: %zu insertions+splits, %zu refused, %zu triangles\n", method_name(method), size,
                    t.insertions + t.boundary_splits, t.refused, mesh.n_faces());
        CHECK(t.insertions + t.boundary_splits < 20000);
      }
    }
  }
}

TEST_CASE("issue 27: a pass that reaches its work bound says so in the pipeline's record, the mesh valid", "[enrichment][small-features]") {
  // A work bound far too small for the notch (work_factor 0.01): the pass must end at it with
  // Refusal::Exhausted, exhausted() in the Enrich record (the command turns it into exit 3), and a
  // valid mesh; with the default factor the same refinement is never exhausted.
  evomesh_test::FloatingPointTrap trap;
  std::vector<std::string> warnings;
  const MeshData data = read_gmsh_file(std::string(EVOMESH_TEST_DATA) + "/core2d/notch_1e-3.msh", warnings);
  for (const double factor : {0.01, 8.0}) {
    TriMesh mesh = TriMesh::from_data(data, warnings);
    PipelineOptions<TriMesh> options = refine_pipeline<TriMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = 0.02;
    options.enrichment.work_factor = factor;
    Pipeline<TriMesh> pipeline(mesh, options);
    pipeline.run();
    bool exhausted = false;
    for (const PipelineRecord& r : pipeline.records()) exhausted = exhausted || r.exhausted;
    CHECK(exhausted == (factor < 1));
    require_ok(mesh, "after the pass");
  }
}
