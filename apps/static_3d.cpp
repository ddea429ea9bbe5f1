#include "apps/static_3d.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/coarsening.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/mesh_info.h"
#include "core3d/sliver_removal.h"

#include <algorithm>
#include <limits>

namespace evomesh::app {

std::string set_rho_3d(core3d::TetMesh& mesh, const Args& args) {
  if (args.has("size") && args.has("size-field")) throw UsageError("--size and --size-field exclude each other");
  if (args.has("size")) {
    const double h = args.get_double("size", 0);
    if (!(h > 0)) throw UsageError("--size must be positive");
    set_uniform_density(mesh, h);
    return "uniform";
  }
  if (args.has("size-field")) {
    set_density_from_field(mesh, args.get("size-field"));
    return "field";
  }
  compute_boundary_density(mesh);
  return "boundary";
}

Json dihedral_summary(const core3d::TetMesh& mesh) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  std::size_t below = 0, above = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto p = mesh.tet_points(t);
    const TetrahedronQuality q = tetrahedron_quality(p[0], p[1], p[2], p[3]);
    lo = std::min(lo, q.min_dihedral_deg);
    hi = std::max(hi, q.max_dihedral_deg);
    below += q.min_dihedral_deg < 10.0;
    above += q.max_dihedral_deg > 170.0;
  }
  Json j = Json::object();
  j["elements"] = mesh.n_tets();
  j["min_dihedral_deg"] = mesh.n_tets() ? lo : 0.0;
  j["max_dihedral_deg"] = hi;
  j["tets_below_10_deg"] = below;
  j["tets_above_170_deg"] = above;
  return j;
}

// Sliver removal (swaps, then point insertion where allowed) with its counts in the report.
void remove_slivers_3d(core3d::TetMesh& m, Report& report, bool insert_points) {
  report.root()["before_sliver_removal"] = dihedral_summary(m);
  const auto t = std::chrono::steady_clock::now();
  core3d::SliverRemovalOptions options;
  options.insert_points = insert_points;
  core3d::SliverRemover slivers(m, options);
  slivers.run();
  report.seconds("sliver", seconds_since(t));
  report.count("edge_removals", slivers.n_edge_removals());
  report.count("face_swaps", slivers.n_face_swaps());
  report.count("sliver_insertions", slivers.n_insertions());
  report.count("boundary_swaps", slivers.n_boundary_swaps());
  report.count("smoothings", slivers.n_smoothings());
  report.count("sliver_refused", slivers.n_refused());
}

int refine_3d(const Args& args, AnyMesh& mesh, Report& report) {
  if (args.get("method", "cpi") != "cpi")
    throw UsageError("refine: --method " + args.get("method") + " is planar only: tetrahedra are refined by circumcenter insertion (cpi)");
  core3d::TetMesh& m = mesh.tet;
  auto t = std::chrono::steady_clock::now();
  report.root()["rho"] = set_rho_3d(m, args);
  report.seconds("rho", seconds_since(t));
  t = std::chrono::steady_clock::now();
  core3d::EnrichmentOptions options;
  options.remove_slivers = false;
  core3d::Enricher enricher(m, options);
  enricher.run();
  report.seconds("enrich", seconds_since(t));
  report.count("insertions", enricher.n_insertions());
  report.count("boundary_splits", enricher.n_boundary_splits());
  report.count("refused", enricher.n_refused());
  remove_slivers_3d(m, report, true);
  m.compact();
  return 0;
}

int coarsen_3d(const Args& args, AnyMesh& mesh, Report& report) {
  core3d::TetMesh& m = mesh.tet;
  set_rho_3d(m, args);
  const auto t = std::chrono::steady_clock::now();
  CoarseningOptions<core3d::TetMesh> options;
  options.collapse.hausdorff = args.get_double("hausdorff", options.collapse.hausdorff);
  if (!(options.collapse.hausdorff >= 0)) throw UsageError("--hausdorff must be >= 0");
  Coarsener coarsener(m, options);
  coarsener.run();
  report.seconds("coarsen", seconds_since(t));
  report.count("collapses", coarsener.n_collapses());
  report.count("refused", coarsener.n_refused());
  if (!args.has("no-swap")) remove_slivers_3d(m, report, false);  // swaps only: no vertex comes back
  m.compact();
  return 0;
}

int adapt_3d(const Args& args, AnyMesh& mesh, const StaticAdaptationOptions<core3d::TetMesh>& options) {
  core3d::TetMesh& m = mesh.tet;
  const int field = m.find_field(args.get("error"));
  if (field < 0 || m.field_info(field).components != 1)
    throw InputError(args.positional()[0], 0, "no scalar vertex field '" + args.get("error") + "' (the error estimator)");
  Report report;
  report.set_initial(core3d::mesh_info(m));
  auto t = std::chrono::steady_clock::now();
  if (args.has("size")) {
    const double h = args.get_double("size", 0);
    if (!(h > 0)) throw UsageError("adapt: --size must be positive");
    set_uniform_density(m, h);
  } else {
    compute_boundary_density(m);
  }
  report.seconds("rho", seconds_since(t));
  t = std::chrono::steady_clock::now();
  ErrorSource source;
  source.field = args.get("error");
  const AdaptationCounts counts = adapt_to_error(m, source, options);
  report.seconds("adapt", seconds_since(t));
  report.count("collapses", counts.collapses);
  report.count("swaps", counts.swaps);
  report.count("insertions", counts.insertions);
  report.count("boundary_splits", counts.boundary_splits);
  report.count("refused", counts.refused);
  m.compact();
  const MeshInfo info = core3d::mesh_info(m);
  if (!info.valid) throw InternalError("the result is not a valid mesh: " + info.problems.front());
  report.set_final(info);
  save_mesh(args.positional()[1], mesh, args.has("msh22"));
  report.write(args.get("report"));
  if (!args.quiet())
    std::cout << args.positional()[1] << ": " << info.elements << " tetrahedra, dihedral angles " << info.min_angle_deg << " to "
              << info.max_angle_deg << " degrees\n";
  return 0;
}

int swap_3d(const Args& args, AnyMesh& mesh, Report& report) {
  (void)args;
  core3d::TetMesh& m = mesh.tet;
  if (!m.has_rho()) compute_boundary_density(m);  // the insertion guard is not used: swaps only
  remove_slivers_3d(m, report, false);
  m.compact();
  return 0;
}

}  // namespace evomesh::app
