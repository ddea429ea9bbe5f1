// refine, coarsen and swap: the static pipelines of the paper's sections 2 and 3 on a mesh file, run
// by the core (common/pipeline.h) in either dimension; here only the options and the report.
#include "apps/commands.h"
#include "apps/distributed_run.h"
#include "apps/mesh_file.h"
#include "apps/pipeline_report.h"
#include "apps/run_pipeline.h"
#include "apps/progress.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "common/error.h"
#include "core2d/mesh_info.h"
#include "core2d/pipeline.h"
#include "core3d/mesh_info.h"
#include "core3d/pipeline.h"

#include <iostream>

namespace evomesh::app {

namespace {


const std::vector<OptionSpec> kCommonFileOptions = {
    {"report", true, "FILE  write a JSON report (initial/final INFO, counts, stage seconds)"},
    {"msh22", false, "write .msh files as Gmsh 2.2 instead of 4.1"}, {"binary", false, "write binary files: .msh binary, .vtu appended raw zlib-compressed data (the default above 100000 cells)"}, {"ascii", false, "write ASCII files whatever the size"},
    {"reorient", false, "reverse a consistently inverted input mesh instead of refusing it"},
    experimental_3d_option_spec()};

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
  spec.usage =
      "evomesh refine IN OUT [--size H | --size-field NAME | --size-from input|edges|boundary] [--tag-size T=H,...]\n"
      "       [--hmin H] [--hmax H] [--hgrad G] [--hausdorff D] [--method cpi|voronoi] [--report FILE]";
  spec.summary =
      "Adapts a triangle mesh to a length density rho (paper sections 2-3): a Delaunay swap pass, coarsening by\n"
      "edge collapse where the mesh is finer than rho (a triangle whose longest edge is below 0.9 rho), swaps,\n"
      "then enrichment by circumcenter insertion (CPI) through the constrained Delaunay cavity until every\n"
      "triangle has circumradius <= 1.25 rho/sqrt(3) and angles >= 30 degrees (where the termination guard\n"
      "allows). rho: by default the input's own grading (the rho the file carries, else the mean length of\n"
      "the edges at each vertex: --size-from edges), or --size H (uniform), --size-field NAME (a vertex field of\n"
      "the file), --size-from boundary (the paper's: the mean length of the boundary edges at each boundary\n"
      "vertex, spread inside by Laplace's equation); then --tag-size, --hmin, --hmax and the gradation bound\n"
      "--hgrad. The output is constrained Delaunay.\n"
      "A tetrahedral mesh is refined the same way in 3D (circumcenter insertion through the constrained Delaunay\n"
      "cavity, boundary edge splits, then sliver removal: edge removal, 2-3 face swaps, points inside the worst\n"
      "ensembles); --method voronoi is planar only (exit 2). The report then has dihedral angles and the\n"
      "counts before sliver removal.";
  spec.options = size_option_specs();
  spec.options.push_back({"method", true, "cpi|voronoi  point placement: circumcenters (default) or Rebay's Voronoi segments"});
  for (const OptionSpec& o : hausdorff_option_specs()) spec.options.push_back(o);
  spec.options.insert(spec.options.end(), kCommonFileOptions.begin(), kCommonFileOptions.end());
  spec.min_positional = spec.max_positional = 2;
  const auto apply = [](const Args& args, AnyMesh& mesh, OutputFiles& outputs) {
    if (mesh.dim == 3) {
      if (args.get("method", "cpi") != "cpi")
        throw UsageError("refine: --method " + args.get("method") + " is planar only: tetrahedra are refined by circumcenter insertion (cpi)");
      return run_pipeline(args, mesh, mesh.tet, refine_pipeline<core3d::TetMesh>(), false, true, outputs);
    }
    PipelineOptions<core2d::TriMesh> options = refine_pipeline<core2d::TriMesh>();
    options.enrichment.method = placement_method(args);
    run_pipeline(args, mesh, mesh.tri, options, true, true, outputs);
  };
  return {spec, file_command(apply), apply};
}

Command coarsen_command() {
  CommandSpec spec;
  spec.name = "coarsen";
  spec.usage = "evomesh coarsen IN OUT (--size H | --size-field NAME) [--tag-size T=H,...] [--hmin H] [--hmax H] [--hgrad G] [--hausdorff D] [--report FILE]";
  spec.summary =
      "Coarsening only (paper section 2), for teaching: every triangle whose longest edge is below 0.9 H loses\n"
      "its shortest edge by collapse (validity, boundary and 20-degree quality rules), then Delaunay swaps.\n"
      "On a tetrahedral mesh: every tetrahedron whose longest edge is below 1.1 H loses its shortest edge by\n"
      "collapse (exact positivity, link condition, corners and feature edges kept, surface deviation, a 10-degree\n"
      "dihedral bound, no new edge above 1.3 H), then sliver removal by swaps.\n"
      "A collapse moves the boundary or an interface by at most --hausdorff D (default 1e-3 of the domain's\n"
      "diagonal) and at most --hausdorff-ratio R times the new boundary edge (default 0.1).";
  spec.options = size_option_specs();
  spec.options.push_back({"no-swap", false, "skip the Delaunay swaps after the collapses"});
  for (const OptionSpec& o : hausdorff_option_specs()) spec.options.push_back(o);
  spec.options.insert(spec.options.end(), kCommonFileOptions.begin(), kCommonFileOptions.end());
  spec.min_positional = spec.max_positional = 2;
  const auto apply = [](const Args& args, AnyMesh& mesh, OutputFiles& outputs) {
    if (!args.has("size") && !args.has("size-field")) throw UsageError("coarsen: --size H or --size-field NAME is required");
    const auto without_swaps = [&](auto options) {
      if (args.has("no-swap")) options.stages.pop_back();
      return options;
    };
    if (mesh.dim == 3) return run_pipeline(args, mesh, mesh.tet, without_swaps(coarsen_pipeline<core3d::TetMesh>()), true, false, outputs);
    run_pipeline(args, mesh, mesh.tri, without_swaps(coarsen_pipeline<core2d::TriMesh>()), true, false, outputs);
  };
  return {spec, file_command(apply), apply};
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
  spec.options.push_back(field_option_spec());
  spec.min_positional = spec.max_positional = 2;
  const auto apply = [](const Args& args, AnyMesh& mesh, OutputFiles& outputs) {
    if (mesh.dim == 3) return run_pipeline(args, mesh, mesh.tet, swap_pipeline<core3d::TetMesh>(), false, false, outputs);
    run_pipeline(args, mesh, mesh.tri, swap_pipeline<core2d::TriMesh>(), false, false, outputs);
  };
  return {spec, file_command(apply), apply};
}

}  // namespace evomesh::app
