// bench_evomesh: one evomesh workload per process, one JSON object on stdout (the driver
// bench/run_bench.py collects them). See bench/README.md for the workloads.
//
//   bench_evomesh refine-square   --size H            W1 (and the scaling runs)
//   bench_evomesh refine-duct     --size H            W2
//   bench_evomesh delaunay-points --points N          W3 (Hilbert-sorted cavity insertion)
//   bench_evomesh cycle-duct      --size H --scheme S W4 (S: jacobi, laplace, elastic; for experiments:
//                                 --max-sweeps N, --budget-sigma B, --solver auto|multigrid,
//                                 --jacobi-solver auto|sweeps|multigrid)
//   bench_evomesh cycle-sphere    --size H --scheme S W9, one 3D DynamicCycle of sphere-in-box (the
//                                 demo's mesh and rho at H), the sphere moved 0.5
//   bench_evomesh motion-jacobi   --size H            W5, one Jacobi sweep on the W1 mesh
//   bench_evomesh motion-laplace  --size H            W5, one variable-diffusivity Laplace solve
//   bench_evomesh refine-cube     --size H            W6, the built-in box (unit cube) to rho = H
//   bench_evomesh rho-duct        --size H --solver S  rho from the boundary (section 3) on the W2
//                                 mesh at H (S: auto, ldlt, cg-ic, cg-diagonal, cg-multigrid)
//   bench_evomesh sliver-removal  --domain D --size H [--x1 X]  a built-in 3D domain (box,
//                                 sphere-in-box; cut at x = X) refined to H, then the SliverRemover,
//                                 each timed, the dihedral angles before and after
//   bench_evomesh read-vtu        --size H            the W1 mesh at H written as .vtu in ASCII and in
//                                 appended raw + zlib (write_mesh with Encoding::Binary), then
//                                 read_vtu_file timed on each (the files in the page cache)
//   bench_evomesh mesh-boundary   --size H            W7, `evomesh mesh FILE` on a boundary of 1e4
//                                 segments (gear_boundary): triangulate_segments, from_data, the
//                                 refine pipeline without coarsening at rho = H
//   bench_evomesh mesh-surface    --size H            W8, `evomesh mesh FILE` on a closed surface of ~8e4
//                                 triangles (icosphere level 6): tetrahedralize_surface, from_data, the
//                                 3D refine pipeline (rho = H, enrichment, sliver removal)
// Common: --runs N (timed runs, default 3), --no-warmup. Benchmarks, not tests: nothing is asserted.
#include "bench/bench_common.h"
#include "bench/boundaries.h"
#include "bench/hilbert_sort.h"

#include "common/element_quality.h"
#include "core2d/boundary_motion.h"
#include "core2d/boundary_triangulation.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/mesh_motion.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core2d/planar_domain.h"
#include "core2d/point_location.h"
#include "core2d/vertex_insert.h"
#include "core3d/box_mesh.h"
#include "core3d/dynamic_cycle.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/mesh_info.h"
#include "core3d/sliver_removal.h"
#include "core3d/pipeline.h"
#include "core3d/solid_domain.h"
#include "core3d/surface_tetrahedralization.h"
#include "core3d/tet_mesher.h"
#include "io/mesh_io.h"
#include "io/vtu.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include <unistd.h>

using namespace evomesh;
using namespace evomesh::bench;

namespace {

struct Quality {
  double elements = 0, min_angle = 0, max_angle = 0;
  bool valid = true;
};

Quality quality_of(const core2d::TriMesh& mesh) {
  const MeshInfo info = core2d::mesh_info(mesh);
  return {static_cast<double>(info.elements), info.min_angle_deg, info.max_angle_deg, info.valid};
}

Record& finish(Record& r, const Quality& q, const std::vector<Timed>& seconds, long rss0) {
  r.timing(q.elements, seconds, rss0).num("min_angle_deg", q.min_angle).num("max_angle_deg", q.max_angle).raw("valid", q.valid ? "true" : "false");
  return r;
}

Record refine(const std::string& workload, const std::string& domain, const Args& a, long rss0) {
  const double h = a.num("size", 0.05);
  const int runs = static_cast<int>(a.num("runs", 3));
  Quality q;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    const core2d::PlanarDomain d = core2d::builtin_domain(domain);
    const Timed t0 = Timed::now();
    core2d::TriMesh mesh = core2d::mesh_domain(d, core2d::MesherOptions(h));
    const Timed t = Timed::now() - t0;
    if (--left == 0) q = quality_of(mesh);
    return t;
  });
  Record r;
  r.str("workload", workload).str("tool", "evomesh").str("domain", domain).num("size", h);
  return finish(r, q, seconds, rss0);
}

// W7: what `evomesh mesh FILE --size H` does after reading the file (apps/cmd_mesh_file.cpp).
Record mesh_boundary(const Args& a, long rss0) {
  const double h = a.num("size", 0.0026);
  const int runs = static_cast<int>(a.num("runs", 3));
  MeshData boundary;
  boundary.dim = 2;
  boundary.source = "gear";
  for (const auto& loop : gear_boundary(static_cast<int>(a.num("outer", 8000)), static_cast<int>(a.num("hole", 2000)))) {
    const auto first = static_cast<std::int32_t>(boundary.points.size());
    for (std::size_t i = 0; i < loop.size(); ++i) {
      boundary.points.push_back({loop[i].first, loop[i].second, 0});
      boundary.facets.push_back(first + static_cast<std::int32_t>(i));
      boundary.facets.push_back(first + static_cast<std::int32_t>((i + 1) % loop.size()));
      boundary.facet_tags.push_back(first == 0 ? 1 : 2);
    }
  }
  const RegionSeeds seeds{{{0, 0, 0}, true, 0, "the hole"}};
  Quality q;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    const Timed t0 = Timed::now();
    std::vector<std::string> warnings;
    core2d::TriMesh mesh = core2d::TriMesh::from_data(core2d::triangulate_segments(boundary, seeds, warnings), warnings);
    core2d::keep_curves_on_polylines(mesh);
    PipelineOptions<core2d::TriMesh> options = refine_pipeline<core2d::TriMesh>();
    options.stages = {PipelineStage::Rho, PipelineStage::Swap, PipelineStage::Enrich};
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = h;
    Pipeline<core2d::TriMesh>(mesh, options).run();
    const Timed t = Timed::now() - t0;
    if (--left == 0) q = quality_of(mesh);
    return t;
  });
  Record r;
  r.str("workload", "mesh-boundary").str("tool", "evomesh").num("size", h).num("boundary_segments", static_cast<double>(boundary.n_facets()));
  return finish(r, q, seconds, rss0);
}

Record delaunay_points(const Args& a, long rss0) {
  const auto n = static_cast<std::size_t>(a.num("points", 1e6));
  const int runs = static_cast<int>(a.num("runs", 3));
  Quality q;
  std::size_t skipped = 0;
  double sort_s = 0, steps = 0;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto points0 = uniform_points(n, 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    auto points = points0;
    const Timed t0 = Timed::now();
    hilbert_sort(points);
    const Timed t1 = Timed::now();
    // The unit square's 4 corners, triangulated (2 triangles), then every point through the cavity,
    // the mesh's arrays reserved for the result (n + 4 vertices, 3n + 5 edges, 2n + 2 faces) as CGAL's
    // range insertion does for its own.
    core2d::TriMesh mesh = core2d::triangulate_boundary(core2d::builtin_domain("square"), 1.0);
    mesh.reserve(points.size() + 8, 3 * points.size() + 8, 2 * points.size() + 8);
    core2d::CavityInserter inserter(mesh);
    core2d::FaceHandle last = *mesh.faces_begin();
    std::size_t skip = 0, walk = 0;
    for (const auto& xy : points) {
      const core2d::Vec3 p(xy.first, xy.second, 0.0);
      const core2d::Location loc = core2d::locate_point(mesh, p, last);
      walk += loc.steps;
      if (loc.kind == core2d::LocationKind::OnVertex || loc.kind == core2d::LocationKind::Outside ||
          inserter.find_cavity(p, loc.face) != Refusal::None) {
        ++skip;
        continue;
      }
      inserter.insert(p);
      last = inserter.new_faces().front();
    }
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      q = quality_of(mesh);
      skipped = skip;
      sort_s = (t1 - t0).wall;
      steps = static_cast<double>(walk) / static_cast<double>(points.size());
    }
    return t;
  });
  Record r;
  r.str("workload", "delaunay-points").str("tool", "evomesh").num("points", static_cast<double>(n)).num("size", static_cast<double>(n));
  r.str("method", "triangulate_boundary(unit square) + Hilbert sort (2^16 grid, no BRIO) + locate_point from the last fan + CavityInserter");
  finish(r, q, seconds, rss0);
  return r.num("skipped_points", static_cast<double>(skipped)).num("sort_seconds", sort_s).num("mean_walk_steps", steps);
}

MotionScheme scheme_of(const std::string& s) {
  if (s == "laplace") return MotionScheme::Laplace;
  if (s == "elastic") return MotionScheme::Elastic;
  return MotionScheme::Jacobi;
}

// The stage split and counts of a cycle record (W4 and the 3D cycle).
void cycle_details(Record& r, const CycleRecord& rec, double initial_elements, double mesh_s, bool failed) {
  std::string st = "{";
  for (int s = 0; s < kCycleStages; ++s) {
    char b[96];
    std::snprintf(b, sizeof b, "%s\"%s\": %.6g", s ? ", " : "", to_string(static_cast<CycleStage>(s)), rec.stage_seconds[static_cast<std::size_t>(s)]);
    st += b;
  }
  r.raw("stage_seconds", st + "}").num("adaptation_share", rec.adaptation_share());
  r.num("initial_elements", initial_elements).num("initial_mesh_seconds", mesh_s).num("substeps", static_cast<double>(rec.substeps));
  r.num("rounds", rec.rounds).num("collapses", static_cast<double>(rec.collapses)).num("insertions", static_cast<double>(rec.insertions));
  r.num("sigma_min", rec.sigma_min).raw("move_failed", failed ? "true" : "false");
}

Record cycle_duct(const Args& a, long rss0) {
  const double h = a.num("size", 0.006);
  const std::string scheme = a.str("scheme", "jacobi");
  const int runs = static_cast<int>(a.num("runs", 3));
  const double t_mesh0 = now_seconds();
  const core2d::TriMesh initial = core2d::mesh_domain(core2d::builtin_domain("disk-in-duct"), core2d::MesherOptions(h));
  const double mesh_s = now_seconds() - t_mesh0;
  const double initial_elements = static_cast<double>(initial.n_live_faces());
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0));  // the disk, one diameter
  DynamicCycleOptions<core2d::TriMesh> options;
  options.motion.scheme = scheme_of(scheme);
  // A cycle of a run, not its first: the first cycle of a 2D run settles six rounds to bring a mesh
  // the cycle did not make to the cycle's density (common/dynamic_cycle.h), which W4 does not time.
  options.first_settle_rounds = 0;
  if (a.str("jacobi-solver", "auto") == "multigrid") options.motion.jacobi.solver = JacobiSolver::Multigrid;
  if (a.str("jacobi-solver", "auto") == "sweeps") options.motion.jacobi.solver = JacobiSolver::Sweeps;
  if (a.has("max-sweeps")) options.motion.jacobi.max_sweeps = static_cast<int>(a.num("max-sweeps", 500));
  if (a.has("budget-sigma")) options.motion.budget_sigma = a.num("budget-sigma", 0.15);
  if (a.str("solver", "auto") == "multigrid") options.motion.elastic.solver = options.motion.laplace.solver = MotionLinearSolver::ConjugateGradientMultigrid;
  Quality q;
  CycleRecord rec;
  bool failed = false;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    core2d::TriMesh mesh = initial;
    const Timed t0 = Timed::now();
    DynamicCycle<core2d::TriMesh> cycle(mesh, motion, 1, options);
    const bool ok = cycle.run();
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      q = quality_of(mesh);
      if (!cycle.records().empty()) rec = cycle.records().front();
      failed = !ok;
    }
    return t;
  });
  Record r;
  r.str("workload", "cycle-duct").str("tool", "evomesh").str("scheme", scheme).num("size", h);
  finish(r, q, seconds, rss0);
  cycle_details(r, rec, initial_elements, mesh_s, failed);
  return r;
}

// The 3D cycle: one DynamicCycle of sphere-in-box (the demo's mesh and rho, built here as
// demos/demos.cpp does: the bench links the core only), the sphere moved 0.5 (one diameter).
Record cycle_sphere(const Args& a, long rss0) {
  const double h = a.num("size", 0.055);
  const std::string scheme = a.str("scheme", "jacobi");
  const int runs = static_cast<int>(a.num("runs", 3));
  const double t_mesh0 = now_seconds();
  core3d::MesherOptions mesher(h, h);
  mesher.tag_size = {{4, 0.4 * h}};
  mesher.rho_from_boundary = true;
  mesher.coarsen_to_rho = true;
  const core3d::TetMesh initial = core3d::mesh_domain(core3d::builtin_domain("sphere-in-box"), mesher);
  const double mesh_s = now_seconds() - t_mesh0;
  const double initial_elements = static_cast<double>(initial.n_tets());
  BoundaryMotion motion;
  motion.set(4, TagMotion::translation_by(0.5, 0.0, 0.0));
  DynamicCycleOptions<core3d::TetMesh> options;
  options.motion.scheme = scheme_of(scheme);
  if (a.str("solver", "auto") == "multigrid") options.motion.elastic.solver = options.motion.laplace.solver = MotionLinearSolver::ConjugateGradientMultigrid;
  options.rho.source = DensitySource::Uniform;
  options.rho.uniform_length = h;
  options.rho.tag_size = mesher.tag_size;
  MeshInfo info;
  CycleRecord rec;
  bool failed = false;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    core3d::TetMesh mesh = initial;
    const Timed t0 = Timed::now();
    DynamicCycle<core3d::TetMesh> cycle(mesh, motion, 1, options);
    const bool ok = cycle.run();
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      info = core3d::mesh_info(mesh);
      if (!cycle.records().empty()) rec = cycle.records().front();
      failed = !ok;
    }
    return t;
  });
  Record r;
  r.str("workload", "cycle-sphere").str("tool", "evomesh").str("scheme", scheme).num("size", h);
  r.timing(static_cast<double>(info.elements), seconds, rss0);
  r.num("min_dihedral_deg", info.min_dihedral_deg).num("max_dihedral_deg", info.max_dihedral_deg).raw("valid", info.valid ? "true" : "false");
  cycle_details(r, rec, initial_elements, mesh_s, failed);
  return r;
}

Record motion(const std::string& kernel, const Args& a, long rss0) {
  const double h = a.num("size", 0.0015);
  const int runs = static_cast<int>(a.num("runs", 3));
  const core2d::TriMesh mesh = core2d::mesh_domain(core2d::builtin_domain("square"), core2d::MesherOptions(h));
  BoundaryMotion bm;
  bm.set(2, TagMotion::translation_by(0.1, 0.0));  // the right wall pushed out by 0.1
  const std::vector<Point3> boundary = boundary_displacement(mesh, bm, 1.0);
  double setup = 0, solve = 0;
  double detail = 0;
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    std::vector<Point3> u = boundary;
    const Timed t0 = Timed::now();
    Timed t1 = t0;
    if (kernel == "jacobi") {
      JacobiMotionOptions o;
      o.max_sweeps = 1;
      o.tolerance = 0.0;
      JacobiMotion m(mesh, o);
      t1 = Timed::now();
      detail = m.solve(u).sweeps;
    } else {
      LaplaceMotionOptions o;  // variable diffusivity, 1 solve, sparse Cholesky
      LaplaceMotion m(mesh, o);
      t1 = Timed::now();
      detail = static_cast<double>(m.solve(u).n_unknowns);
    }
    const Timed t2 = Timed::now();
    setup = (t1 - t0).wall;
    solve = (t2 - t1).wall;
    return kernel == "jacobi" ? t2 - t1 : t2 - t0;
  });
  const Quality q = quality_of(mesh);
  Record r;
  r.str("workload", "motion").str("tool", "evomesh").str("kernel", kernel == "jacobi" ? "jacobi-sweep" : "laplace-solve").num("size", h);
  finish(r, q, seconds, rss0);
  r.num("setup_seconds", setup).num("solve_seconds", solve);
  if (kernel == "jacobi") r.num("sweeps", detail).str("timed", "solve() with max_sweeps = 1 (construction excluded)");
  else r.num("unknowns", detail).str("timed", "construction (assembly + AMD + LDLT factorisation) + one solve");
  r.str("angles_of", "the W1 mesh (the solve writes a displacement, the mesh is unchanged)");
  return r;
}

// W6: the built-in box (the unit cube as 4 x 4 x 4 Kuhn cells, core3d/box_mesh.h) refined to the
// uniform rho = H by core3d::Enricher with its defaults (Delaunay refinement, then sliver removal,
// then smoothing to rho; `--smooth-to-rho 0` leaves the last out, `--delaunay-guard G` sets
// EnrichmentOptions::delaunay_guard, `--size-sweeps N` and `--size-iterations K` the smoothing's
// sweeps and compass iterations). Timed: the box, rho, the
// enrichment, the sliver removal and the smoothing, and the compaction. size_share: the share of the
// tetrahedra's edges within [0.7, 1.4] H (an edge once per tetrahedron holding it).
Record refine_cube(const Args& a, long rss0) {
  const double h = a.num("size", 0.022);
  const int runs = static_cast<int>(a.num("runs", 3));
  core3d::EnrichmentOptions options;
  options.smooth_to_rho = a.num("smooth-to-rho", 1) != 0;
  options.delaunay_guard = a.num("delaunay-guard", options.delaunay_guard);
  options.size.sweeps = static_cast<int>(a.num("size-sweeps", options.size.sweeps));
  options.size.vertex.max_iterations = static_cast<int>(a.num("size-iterations", options.size.vertex.max_iterations));
  MeshInfo info;
  double insertions = 0, splits = 0, refused = 0, refinement_seconds = 0, size_seconds = 0, size_moves = 0, share = 0;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    const Timed t0 = Timed::now();
    core3d::TetMesh mesh = core3d::make_box_mesh();
    set_uniform_density(mesh, h);
    core3d::Enricher enricher(mesh, options);
    double t_slivers = 0, t_sizes = 0;
    while (enricher.step() != StepStatus::Done) {
      if (enricher.removing_slivers() && t_slivers == 0) t_slivers = now_seconds();
      if (enricher.smoothing_to_rho() && t_sizes == 0) t_sizes = now_seconds();
    }
    const double t_end = now_seconds();
    mesh.compact();
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      info = core3d::mesh_info(mesh);
      insertions = static_cast<double>(enricher.n_insertions());
      splits = static_cast<double>(enricher.n_boundary_splits());
      refused = static_cast<double>(enricher.n_refused());
      refinement_seconds = t_slivers > 0 ? t_slivers - t0.wall : t.wall;
      size_seconds = t_sizes > 0 ? t_end - t_sizes : 0.0;
      size_moves = static_cast<double>(enricher.n_size_moves());
      std::size_t in = 0, all = 0;
      for (int k = 0; k < static_cast<int>(mesh.n_tet_slots()); ++k) {
        const auto x = mesh.tet_points(k);
        for (const auto& e : tet_edge_vertices) {
          const Point3& p = x[static_cast<std::size_t>(e[0])];
          const Point3& q = x[static_cast<std::size_t>(e[1])];
          const double r = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])) / h;
          ++all;
          in += r >= 0.7 && r <= 1.4;
        }
      }
      share = static_cast<double>(in) / static_cast<double>(all);
    }
    return t;
  });
  Record r;
  r.str("workload", "refine-cube").str("tool", "evomesh").num("size", h);
  r.timing(static_cast<double>(info.elements), seconds, rss0);
  r.num("min_dihedral_deg", info.min_dihedral_deg).num("max_dihedral_deg", info.max_dihedral_deg).raw("valid", info.valid ? "true" : "false");
  r.num("vertices", static_cast<double>(info.vertices)).num("insertions", insertions).num("boundary_splits", splits).num("refused", refused);
  r.num("refinement_seconds", refinement_seconds).num("sliver_removal_seconds", (seconds.back().wall - refinement_seconds - size_seconds));
  r.num("size_smoothing_seconds", size_seconds).num("size_moves", size_moves).num("size_share", share);
  r.str("method", options.smooth_to_rho ? "core3d::make_box_mesh (4x4x4 Kuhn cells) + set_uniform_density(H) + core3d::Enricher (refinement, sliver removal, smoothing to rho) + compact"
                                        : "core3d::make_box_mesh (4x4x4 Kuhn cells) + set_uniform_density(H) + core3d::Enricher (refinement, then sliver removal; no smoothing to rho) + compact");
  return r;
}

// W8: what `evomesh mesh FILE --size H` does in 3D after reading the file (apps/cmd_mesh_file.cpp).
Record mesh_surface(const Args& a, long rss0) {
  const double h = a.num("size", 0.03);
  const int runs = static_cast<int>(a.num("runs", 3));
  const Surface sphere = icosphere(static_cast<int>(a.num("level", 6)));
  MeshData surface;
  surface.dim = 3;
  surface.source = "icosphere";
  surface.points = sphere.points;
  for (const auto& t : sphere.triangles) {
    surface.facets.insert(surface.facets.end(), t.begin(), t.end());
    surface.facet_tags.push_back(1);
  }
  MeshInfo info;
  double tetrahedralization_seconds = 0, steiner = 0;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    const Timed t0 = Timed::now();
    std::vector<std::string> warnings;
    core3d::SurfaceTetrahedralizationReport report;
    const MeshData cells = core3d::tetrahedralize_surface(surface, {}, warnings, {}, &report);
    const double t_cells = now_seconds() - t0.wall;
    core3d::TetMesh mesh = core3d::TetMesh::from_data(cells, warnings);
    core3d::set_faceted_surfaces(mesh);
    PipelineOptions<core3d::TetMesh> options = refine_pipeline<core3d::TetMesh>();
    options.rho.source = DensitySource::Uniform;
    options.rho.uniform_length = h;
    Pipeline<core3d::TetMesh>(mesh, options).run();
    const Timed t = Timed::now() - t0;
    if (--left == 0) {
      info = core3d::mesh_info(mesh);
      tetrahedralization_seconds = t_cells;
      steiner = static_cast<double>(report.n_steiner_points);
    }
    return t;
  });
  Record r;
  r.str("workload", "mesh-surface").str("tool", "evomesh").num("size", h).num("surface_triangles", static_cast<double>(surface.n_facets()));
  r.timing(static_cast<double>(info.elements), seconds, rss0);
  r.num("min_dihedral_deg", info.min_dihedral_deg).num("max_dihedral_deg", info.max_dihedral_deg).raw("valid", info.valid ? "true" : "false");
  r.num("vertices", static_cast<double>(info.vertices)).num("tetrahedralization_seconds", tetrahedralization_seconds).num("steiner_points", steiner);
  return r;
}

// The rho solve of section 3 alone (the dynamic cycle's Rho stage): boundary means, then the
// interior Laplace problem, on the disk-in-duct mesh at H (meshing not timed). The mesher leaves
// rho = H everywhere, which is CG's initial guess.
Record rho_duct(const Args& a, long rss0) {
  const double h = a.num("size", 0.006);
  const int runs = static_cast<int>(a.num("runs", 3));
  const std::string name = a.str("solver", "auto");
  LaplaceOptions options;
  if (name == "ldlt") options.solver = LaplaceSolver::SparseCholesky;
  else if (name == "cg-ic") options.solver = LaplaceSolver::ConjugateGradientIncompleteCholesky;
  else if (name == "cg-diagonal") options.solver = LaplaceSolver::ConjugateGradientDiagonal;
  else if (name == "cg-multigrid") options.solver = LaplaceSolver::ConjugateGradientMultigrid;
  const core2d::TriMesh mesh = core2d::mesh_domain(core2d::builtin_domain("disk-in-duct"), core2d::MesherOptions(h));
  LaplaceReport report;
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    core2d::TriMesh m = mesh;
    const Timed t0 = Timed::now();
    report = compute_boundary_density(m, options);
    return Timed::now() - t0;
  });
  Record r;
  r.str("workload", "rho-duct").str("tool", "evomesh").num("size", h).num("triangles", static_cast<double>(mesh.n_faces()));
  r.timing(static_cast<double>(report.n_unknowns), seconds, rss0);
  r.str("solver", to_string(report.solver)).num("iterations", report.iterations).num("residual", report.residual);
  r.raw("converged", report.converged ? "true" : "false").num("n_clamped", static_cast<double>(report.n_clamped));
  return r;
}

// The 3D refinement and sliver removal measured apart (what the 3D tests printed before they only
// asserted): the domain's initial mesh and rho (mesh_domain without enrichment), the Enricher without
// its sliver removal, compaction, then the SliverRemover. Timed: the refinement (with the
// compaction) and the sliver removal; the initial mesh is not. `--x1 X` moves the domain's x = 1
// face (the box's, or sphere-in-box's outflow at 4) to x = X, as the sliver test keeps only the
// sphere's near field.
Record sliver_removal(const Args& a, long rss0) {
  const std::string name = a.str("domain", "box");
  const double h = a.num("size", 0.05);
  const int runs = static_cast<int>(a.num("runs", 3));
  core3d::SolidDomain domain = core3d::builtin_domain(name);
  if (a.has("x1")) {
    domain.hi[0] = a.num("x1", domain.hi[0]);
    domain.patches[1].shape.point = domain.hi;  // the x = hi plane, tag 2
    domain.surfaces[2] = domain.patches[1].shape;
  }
  const double sphere = domain.kind == core3d::SolidKind::SphereInBox ? 4.0 / 3.0 * M_PI * std::pow(domain.sphere_radius, 3) : 0.0;
  const double exact_volume = (domain.hi[0] - domain.lo[0]) * (domain.hi[1] - domain.lo[1]) * (domain.hi[2] - domain.lo[2]) - sphere;
  core3d::MesherOptions initial_options(h);
  initial_options.enrich = false;
  const core3d::TetMesh initial = core3d::mesh_domain(domain, initial_options);
  MeshInfo before, after;
  double refinement_seconds = 0, sliver_seconds = 0, volume = 0;
  std::size_t insertions = 0, splits = 0, refused = 0, over_size_bound = 0;
  std::size_t edge_removals = 0, boundary_swaps = 0, face_swaps = 0, sliver_insertions = 0, smoothings = 0, sliver_refused = 0;
  int passes = 0;
  int left = runs + (a.has("no-warmup") ? 0 : 1);
  const auto seconds = repeat(runs, !a.has("no-warmup"), [&]() {
    core3d::TetMesh mesh = initial;
    const Timed t0 = Timed::now();
    core3d::EnrichmentOptions options;
    options.remove_slivers = false;
    options.smooth_to_rho = false;  // the refinement alone
    core3d::Enricher enricher(mesh, options);
    enricher.run();
    const Timed t1 = Timed::now();
    std::size_t over = 0;  // tetrahedra whose circumradius is still above the size bound
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
      if (!mesh.is_deleted(t)) {
        const auto x = mesh.tet_points(t);
        over += tetrahedron_quality(x[0], x[1], x[2], x[3]).circumradius > enricher.size_bound(t) * (1 + 1e-12);
      }
    const Timed t2 = Timed::now();
    mesh.compact();
    const Timed refined = (t1 - t0) + (Timed::now() - t2);
    const bool last = --left == 0;
    if (last) before = core3d::mesh_info(mesh);
    const Timed t3 = Timed::now();
    core3d::SliverRemover remover(mesh);
    remover.run();
    const Timed removed = Timed::now() - t3;
    if (last) {
      after = core3d::mesh_info(mesh);
      refinement_seconds = refined.wall;
      sliver_seconds = removed.wall;
      insertions = enricher.n_insertions();
      splits = enricher.n_boundary_splits();
      refused = enricher.n_refused();
      over_size_bound = over;
      edge_removals = remover.n_edge_removals();
      boundary_swaps = remover.n_boundary_swaps();
      face_swaps = remover.n_face_swaps();
      sliver_insertions = remover.n_insertions();
      smoothings = remover.n_smoothings();
      sliver_refused = remover.n_refused();
      passes = remover.n_passes();
      volume = 0;
      for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
        if (!mesh.is_deleted(t)) volume += mesh.element_measure(t);
    }
    return refined + removed;
  });
  Record r;
  r.str("workload", "sliver-removal").str("tool", "evomesh").str("domain", name).num("size", h).num("x1", domain.hi[0]);
  r.timing(static_cast<double>(after.elements), seconds, rss0);
  r.num("refinement_seconds", refinement_seconds).num("sliver_removal_seconds", sliver_seconds);
  r.num("initial_vertices", static_cast<double>(initial.n_vertices())).num("initial_tets", static_cast<double>(initial.n_tets()));
  r.num("insertions", static_cast<double>(insertions)).num("boundary_splits", static_cast<double>(splits)).num("refused", static_cast<double>(refused));
  r.num("tets_over_size_bound", static_cast<double>(over_size_bound));
  r.num("tets_before", static_cast<double>(before.elements)).num("min_dihedral_before_deg", before.min_dihedral_deg).num("max_dihedral_before_deg", before.max_dihedral_deg);
  r.num("tets_below_10_deg_before", static_cast<double>(before.tets_below_10_deg)).num("tets_above_170_deg_before", static_cast<double>(before.tets_above_170_deg));
  r.num("min_dihedral_deg", after.min_angle_deg).num("max_dihedral_deg", after.max_angle_deg);
  r.num("tets_below_10_deg", static_cast<double>(after.tets_below_10_deg)).num("tets_above_170_deg", static_cast<double>(after.tets_above_170_deg));
  r.num("edge_removals", static_cast<double>(edge_removals)).num("boundary_swaps", static_cast<double>(boundary_swaps)).num("face_swaps", static_cast<double>(face_swaps));
  r.num("sliver_insertions", static_cast<double>(sliver_insertions)).num("smoothings", static_cast<double>(smoothings)).num("sliver_refused", static_cast<double>(sliver_refused));
  r.num("sliver_passes", passes).num("volume", volume).num("exact_volume", exact_volume).raw("valid", after.valid ? "true" : "false");
  r.str("method", "mesh_domain(enrich = false) + core3d::Enricher (remove_slivers = false) + compact, then core3d::SliverRemover");
  return r;
}

// The .vtu decode alone: the W1 mesh at H (meshing and writing not timed) written to a temporary
// directory as ASCII (write_vtu, 17 significant digits) and as appended raw + zlib (write_mesh with
// Encoding::Binary: what `evomesh convert IN OUT --binary` writes), each read once to fill the page
// cache (the warm-up), then `runs` timed read_vtu_file calls per file, alternating; medians.
Record read_vtu(const Args& a, long rss0) {
  namespace fs = std::filesystem;
  const double h = a.num("size", 0.0015);
  const int runs = static_cast<int>(a.num("runs", 3));
  const double t_mesh0 = now_seconds();
  const MeshData mesh = core2d::mesh_domain(core2d::builtin_domain("square"), core2d::MesherOptions(h)).to_data();
  const double mesh_s = now_seconds() - t_mesh0;
  const fs::path dir = fs::temp_directory_path() / ("evomesh-bench-read-vtu-" + std::to_string(static_cast<long>(::getpid())));
  fs::create_directories(dir);
  const std::string ascii = (dir / "ascii.vtu").string(), binary = (dir / "binary.vtu").string();
  double ascii_bytes = 0, binary_bytes = 0, elements = 0;
  std::vector<Timed> ta, tb;
  try {
    WriteOptions wa, wb;
    wa.encoding = Encoding::Ascii;
    wb.encoding = Encoding::Binary;
    write_mesh(ascii, mesh, wa);
    write_mesh(binary, mesh, wb);
    ascii_bytes = static_cast<double>(fs::file_size(ascii));
    binary_bytes = static_cast<double>(fs::file_size(binary));
    auto once = [&](const std::string& path) {
      std::vector<std::string> warnings;
      const Timed t0 = Timed::now();
      const MeshData m = read_vtu_file(path, warnings);
      const Timed t = Timed::now() - t0;
      elements = static_cast<double>(m.n_elements());
      return t;
    };
    if (!a.has("no-warmup")) {
      once(ascii);
      once(binary);
    }
    for (int i = 0; i < runs; ++i) {
      ta.push_back(once(ascii));
      tb.push_back(once(binary));
    }
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  fs::remove_all(dir);
  auto walls = [](const std::vector<Timed>& t) {
    std::vector<double> v;
    for (const Timed& x : t) v.push_back(x.wall);
    return v;
  };
  auto cpus = [](const std::vector<Timed>& t) {
    std::vector<double> v;
    for (const Timed& x : t) v.push_back(x.cpu);
    return v;
  };
  const double as = median(walls(ta)), bs = median(walls(tb));
  Record r;
  r.str("workload", "read-vtu").str("tool", "evomesh").str("domain", "square").num("size", h);
  r.timing(elements, tb, rss0);  // seconds, cpu_seconds: the binary read
  r.num("ascii_seconds", as).num("binary_seconds", bs).num("binary_over_ascii", as > 0 ? bs / as : 0.0);
  r.num("ascii_cpu_seconds", median(cpus(ta))).num("binary_cpu_seconds", median(cpus(tb)));
  r.list("ascii_runs_seconds", walls(ta)).list("binary_runs_seconds", walls(tb));
  r.num("ascii_bytes", ascii_bytes).num("binary_bytes", binary_bytes).num("points", static_cast<double>(mesh.n_points()));
  r.num("mesh_seconds", mesh_s);
  r.str("method", "read_vtu_file (file read + XML + decode + assemble) of write_mesh's ASCII and Encoding::Binary (appended raw + zlib) files, in the page cache; seconds = binary");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const long rss0 = status_kb("VmRSS");
  const Args a(argc, argv);
  try {
    Record r;
    if (a.workload == "refine-square") r = refine(a.str("name", "refine-square"), "square", a, rss0);
    else if (a.workload == "refine-duct") r = refine("refine-duct", "disk-in-duct", a, rss0);
    else if (a.workload == "delaunay-points") r = delaunay_points(a, rss0);
    else if (a.workload == "mesh-boundary") r = mesh_boundary(a, rss0);
    else if (a.workload == "mesh-surface") r = mesh_surface(a, rss0);
    else if (a.workload == "cycle-duct") r = cycle_duct(a, rss0);
    else if (a.workload == "cycle-sphere") r = cycle_sphere(a, rss0);
    else if (a.workload == "motion-jacobi") r = motion("jacobi", a, rss0);
    else if (a.workload == "motion-laplace") r = motion("laplace", a, rss0);
    else if (a.workload == "refine-cube") r = refine_cube(a, rss0);
    else if (a.workload == "rho-duct") r = rho_duct(a, rss0);
    else if (a.workload == "sliver-removal") r = sliver_removal(a, rss0);
    else if (a.workload == "read-vtu") r = read_vtu(a, rss0);
    else {
      std::fprintf(stderr, "usage: bench_evomesh refine-square|refine-duct|delaunay-points|mesh-boundary|mesh-surface|cycle-duct|cycle-sphere|motion-jacobi|motion-laplace|refine-cube|rho-duct|sliver-removal|read-vtu [--size H] [--points N] [--scheme S] [--max-sweeps N] [--budget-sigma B] [--solver auto|multigrid] [--domain D] [--x1 X] [--runs N] [--no-warmup]\n");
      return 2;
    }
    std::cout << r.json() << std::endl;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_evomesh %s: %s\n", a.workload.c_str(), e.what());
    return 1;
  }
  return 0;
}
