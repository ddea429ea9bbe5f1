// refine, coarsen and swap: the static operators of the paper's sections 2 and 3 on a mesh file.
#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "apps/report.h"
#include "core2d/coarsening.h"
#include "common/error.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/enrichment.h"
#include "core2d/length_density.h"
#include "core2d/mesh_info.h"
#include "apps/static_3d.h"
#include "core3d/mesh_info.h"

#include <iostream>

namespace evomesh::app {

namespace {

AnyMesh load_any(const Args& args) {
  AnyMesh mesh = load_mesh(args.positional()[0], args.has("reorient"), args.quiet());
  format_from_path(args.positional()[1]);  // refuse an unknown output type before any work
  return mesh;
}

// rho from the options: --size H (uniform), --size-field NAME (a vertex field of the file), or the
// paper's rho from the boundary (mean boundary edge lengths, Laplace inside).
std::string set_rho(core2d::TriMesh& mesh, const Args& args) {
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

CoarseningOptions<core2d::TriMesh> coarsening_options(const Args& args) {
  CoarseningOptions<core2d::TriMesh> options;
  options.collapse.hausdorff = args.get_double("hausdorff", options.collapse.hausdorff);
  if (!(options.collapse.hausdorff >= 0)) throw UsageError("--hausdorff must be >= 0");
  return options;
}

const OptionSpec kHausdorffOption = {"hausdorff", true,
                                     "D  a collapse may move the boundary by at most D times the new boundary edge's length (default 0.1; 0: only straight runs)"};

void finish(const Args& args, const AnyMesh& mesh, Report& report, const MeshInfo& final_info) {
  if (!final_info.valid) throw InternalError("the result is not a valid mesh: " + final_info.problems.front());
  report.set_final(final_info);
  save_mesh(args.positional()[1], mesh, args.has("msh22"));
  report.write(args.get("report"));
  if (!args.quiet())
    std::cout << args.positional()[1] << ": " << final_info.elements << (mesh.dim == 3 ? " tetrahedra, " : " triangles, ") << final_info.vertices
              << (mesh.dim == 3 ? " vertices, dihedral angles " : " vertices, angles ") << final_info.min_angle_deg << " to "
              << final_info.max_angle_deg << " degrees\n";
}

const std::vector<OptionSpec> kCommonFileOptions = {
    {"report", true, "FILE  write a JSON report (initial/final INFO, counts, stage seconds)"},
    {"msh22", false, "write .msh files as Gmsh 2.2 instead of 4.1"},
    {"reorient", false, "reverse a consistently inverted input mesh instead of refusing it"}};

}  // namespace

core2d::PlacementMethod placement_method(const Args& args) {
  const std::string method = args.get("method", "cpi");
  if (method == "cpi") return core2d::PlacementMethod::Circumcenter;
  if (method == "voronoi") return core2d::PlacementMethod::VoronoiSegment;
  throw UsageError("unknown --method '" + method + "' (available: cpi, voronoi)");
}

Command refine_command() {
  CommandSpec spec;
  spec.name = "refine";
  spec.usage = "evomesh refine IN OUT [--size H | --size-field NAME] [--method cpi|voronoi] [--report FILE]";
  spec.summary =
      "Adapts a triangle mesh to a length density rho (paper sections 2-3): a Delaunay swap pass, coarsening by\n"
      "edge collapse where the mesh is finer than rho (a triangle whose longest edge is below 0.9 rho), swaps,\n"
      "then enrichment by circumcenter insertion (CPI) through the constrained Delaunay cavity until every\n"
      "triangle has circumradius <= 1.25 rho/sqrt(3) and angles >= 30 degrees (where the termination guard\n"
      "allows). rho: --size H (uniform), --size-field NAME (a vertex field of the file), or, by default, the\n"
      "paper's: the mean length of the boundary edges at each boundary vertex, spread inside by Laplace's\n"
      "equation. The output is constrained Delaunay.\n"
      "A tetrahedral mesh is refined the same way in 3D (circumcenter insertion through the constrained Delaunay\n"
      "cavity, boundary edge splits, then sliver removal: edge removal, 2-3 face swaps, points inside the worst\n"
      "ensembles); --method voronoi is planar only (exit 2). The report then has dihedral angles and the\n"
      "counts before sliver removal.";
  spec.options = {{"size", true, "H  uniform target edge length"},
                  {"size-field", true, "NAME  target edge lengths from the vertex field NAME"},
                  {"method", true, "cpi|voronoi  point placement: circumcenters (default) or Rebay's Voronoi segments"},
                  kHausdorffOption};
  spec.options.insert(spec.options.end(), kCommonFileOptions.begin(), kCommonFileOptions.end());
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            AnyMesh mesh = load_any(args);
            if (mesh.dim == 3) {
              Report report;
              report.set_initial(core3d::mesh_info(mesh.tet));
              refine_3d(args, mesh, report);
              finish(args, mesh, report, core3d::mesh_info(mesh.tet));
              return 0;
            }
            core2d::EnrichmentOptions enrichment;
            enrichment.method = placement_method(args);
            core2d::TriMesh& m = mesh.tri;
            Report report;
            report.set_initial(core2d::mesh_info(m));
            auto t = std::chrono::steady_clock::now();
            std::size_t swaps = core2d::make_delaunay(m);
            report.seconds("swap", seconds_since(t));
            t = std::chrono::steady_clock::now();
            report.root()["rho"] = set_rho(m, args);
            report.seconds("rho", seconds_since(t));
            t = std::chrono::steady_clock::now();
            Coarsener coarsener(m, coarsening_options(args));
            coarsener.run();
            swaps += core2d::make_delaunay(m);
            report.seconds("coarsen", seconds_since(t));
            t = std::chrono::steady_clock::now();
            core2d::Enricher enricher(m, enrichment);
            enricher.run();
            m.compact();
            report.seconds("enrich", seconds_since(t));
            report.count("swaps", swaps + enricher.n_swaps());
            report.count("collapses", coarsener.n_collapses());
            report.count("insertions", enricher.n_insertions());
            report.count("boundary_splits", enricher.n_boundary_splits());
            report.count("refused", coarsener.n_refused() + enricher.n_refused());
            finish(args, mesh, report, core2d::mesh_info(m));
            return 0;
          }};
}

Command coarsen_command() {
  CommandSpec spec;
  spec.name = "coarsen";
  spec.usage = "evomesh coarsen IN OUT --size H [--report FILE]";
  spec.summary =
      "Coarsening only (paper section 2), for teaching: every triangle whose longest edge is below 0.9 H loses\n"
      "its shortest edge by collapse (validity, boundary and 20-degree quality rules), then Delaunay swaps.\n"
      "On a tetrahedral mesh: every tetrahedron whose longest edge is below 1.1 H loses its shortest edge by\n"
      "collapse (exact positivity, link condition, corners and feature edges kept, surface deviation, a 10-degree\n"
      "dihedral bound, no new edge above 1.3 H), then sliver removal by swaps.";
  spec.options = {{"size", true, "H  target edge length"}, {"no-swap", false, "skip the Delaunay swaps after the collapses"}, kHausdorffOption};
  spec.options.insert(spec.options.end(), kCommonFileOptions.begin(), kCommonFileOptions.end());
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            if (!args.has("size")) throw UsageError("coarsen: --size H is required");
            AnyMesh mesh = load_any(args);
            if (mesh.dim == 3) {
              Report report;
              report.set_initial(core3d::mesh_info(mesh.tet));
              coarsen_3d(args, mesh, report);
              finish(args, mesh, report, core3d::mesh_info(mesh.tet));
              return 0;
            }
            core2d::TriMesh& m = mesh.tri;
            Report report;
            report.set_initial(core2d::mesh_info(m));
            set_rho(m, args);
            auto t = std::chrono::steady_clock::now();
            Coarsener coarsener(m, coarsening_options(args));
            coarsener.run();
            report.seconds("coarsen", seconds_since(t));
            t = std::chrono::steady_clock::now();
            const std::size_t swaps = args.has("no-swap") ? 0 : core2d::make_delaunay(m);
            report.seconds("swap", seconds_since(t));
            m.compact();
            report.count("collapses", coarsener.n_collapses());
            report.count("refused", coarsener.n_refused());
            report.count("swaps", swaps);
            finish(args, mesh, report, core2d::mesh_info(m));
            return 0;
          }};
}

Command swap_command() {
  CommandSpec spec;
  spec.name = "swap";
  spec.usage = "evomesh swap IN OUT [--report FILE]";
  spec.summary =
      "Delaunay swaps only (paper section 2): swaps the diagonal of every convex quadrilateral whose fourth\n"
      "point lies strictly inside the circumcircle of the other three (exact incircle), until the mesh is the\n"
      "constrained Delaunay triangulation of its vertices. Boundary edges are never swapped.\n"
      "On a tetrahedral mesh: sliver removal by swaps only (edge removal, 3-2 and 2-3), worst radius ratio\n"
      "first, each swap done only when it raises the worst quality of the tetrahedra it replaces.";
  spec.options = kCommonFileOptions;
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            AnyMesh mesh = load_any(args);
            if (mesh.dim == 3) {
              Report report;
              report.set_initial(core3d::mesh_info(mesh.tet));
              swap_3d(args, mesh, report);
              finish(args, mesh, report, core3d::mesh_info(mesh.tet));
              return 0;
            }
            core2d::TriMesh& m = mesh.tri;
            Report report;
            report.set_initial(core2d::mesh_info(m));
            auto t = std::chrono::steady_clock::now();
            const std::size_t swaps = core2d::make_delaunay(m);
            report.seconds("swap", seconds_since(t));
            report.count("swaps", swaps);
            finish(args, mesh, report, core2d::mesh_info(m));
            return 0;
          }};
}

}  // namespace evomesh::app
