#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "common/error.h"
#include "io/format_support.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "core2d/delaunay_mesher.h"
#include "core2d/mesh_traits.h"
#include "core3d/mesh_traits.h"
#include "core2d/mesh_info.h"
#include "apps/pipeline_report.h"
#include "core3d/pipeline.h"
#include "core3d/mesh_info.h"
#include "core3d/tet_mesher.h"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace evomesh::app {

namespace {

// The size guard of `mesh` (apps/size_options.h): the domain's measure at uniform rho H, the
// constants of estimated_elements (common/length_density.h).
void guard_domain_size(const Args& args, double measure, double size, int dim) {
  const double n = (dim == 3 ? core3d::kElementsPerDensityUnit3 : core2d::kElementsPerDensityUnit2) * measure / std::pow(size, dim);
  try {
    require_estimate_within(n, max_elements(args, dim), dim);
  } catch (const RequestError& e) {
    throw_size_refusal(e);
  }
}

// The area of a planar domain: its loops sampled (256 points a piece; arcs and polylines are convex
// enough at that for the guard's estimate).
double domain_area(const core2d::PlanarDomain& domain) {
  double area = 0;
  for (const auto& loop : domain.loops)
    for (const auto& piece : loop)
      for (int k = 0; k < 256; ++k) {
        const auto p = piece.at(k / 256.0), q = piece.at((k + 1) / 256.0);
        area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
      }
  return std::fabs(area);
}

// A built-in 3D domain, with the sliver counts before and after sliver removal in the report.
int mesh_3d(const Args& args) {
  const core3d::SolidDomain domain = core3d::builtin_domain(args.positional()[0]);
  const std::string out = args.positional()[1];
  OutputFiles outputs;
  declare_files(outputs, args, 0, 1, false);
  if (args.get("method", "cpi") != "cpi")
    throw UsageError("mesh: --method " + args.get("method") + " is planar only: tetrahedra are refined by circumcenter insertion (cpi)");
  core3d::MesherOptions options;
  options.size = args.get_double("size", domain.default_size);
  if (!(options.size > 0)) throw UsageError("mesh: --size must be positive");
  require_usable_size(options.size, "--size");
  guard_domain_size(args, domain.volume, options.size, 3);
  options.enrichment.remove_slivers = false;  // run below, to report before and after
  const auto t0 = std::chrono::steady_clock::now();
  AnyMesh mesh;
  mesh.dim = 3;
  core3d::MesherReport counts;
  mesh.tet = core3d::mesh_domain(domain, options, nullptr, &counts);
  const double enrich_seconds = seconds_since(t0);
  Report report;
  report.root()["domain"] = domain.name;
  report.root()["size"] = options.size;
  report.count("initial_vertices", counts.n_initial_vertices);
  report.count("initial_tets", counts.n_initial_tets);
  report.count("insertions", counts.n_insertions);
  report.count("boundary_splits", counts.n_boundary_splits);
  report.count("refused", counts.n_refused);
  report.seconds("mesh", enrich_seconds);
  // Sliver removal as the refine pipeline's last stage (core3d/pipeline.h), reported before and after.
  PipelineOptions<core3d::TetMesh> slivers;
  slivers.stages = {PipelineStage::Slivers};
  PipelineReport<core3d::TetMesh> listener(report);
  Pipeline<core3d::TetMesh> pipeline(mesh.tet, slivers, nullptr, &listener);
  pipeline.run();
  listener.write_counts(false, false);
  const double seconds = seconds_since(t0);
  const MeshInfo info = core3d::mesh_info(mesh.tet);
  if (!info.valid) throw InternalError("the mesher produced an invalid mesh: " + info.problems.front());
  report.set_final(info);
  save_mesh(outputs, out, mesh, write_options(args));
  report.write(outputs, args.get("report"));
  if (!args.quiet())
    std::cout << domain.name << " at H = " << options.size << ": " << info.elements << " tetrahedra, " << info.vertices << " vertices, dihedral angles "
              << info.min_dihedral_deg << " to " << info.max_dihedral_deg << " degrees, " << seconds << " s -> " << out << "\n";
  outputs.commit();
  return 0;
}

}  // namespace

Command mesh_command() {
  CommandSpec spec;
  spec.name = "mesh";
  spec.usage =
      "evomesh mesh DOMAIN OUT [--size H] [--method cpi|voronoi] [--report FILE] [--msh22]\n"
      "       evomesh mesh FILE OUT [--size H | --size-from boundary|edges] [--tag-size T=H,...] [--hmin H] [--hmax H]\n"
      "       [--hgrad G] [--hole X,Y[,Z]]... [--region X,Y[,Z]:TAG]... [--curved] [--method cpi|voronoi] [--report FILE]";
  std::string names;
  for (const std::string& n : core2d::builtin_domain_names()) names += (names.empty() ? "" : ", ") + n;
  std::string names3;
  for (const std::string& n : core3d::builtin_domain_names()) names3 += (names3.empty() ? "" : ", ") + n;
  spec.summary =
      "Meshes a built-in domain (" + names + ") with the constrained Delaunay mesher: the boundary is\n"
      "discretized at spacing H on its exact curves, triangulated, and enriched by circumcenter insertion\n"
      "(paper section 3) until every triangle has circumradius <= 1.25 H / sqrt(3) and every angle >= 30\n"
      "degrees where the termination guard allows. H is a target edge length; without --size, the domain's\n"
      "default.\n"
      "3D domains (" + names3 + "): a coarse conforming tetrahedral mesh built in code (Kuhn cells; an O-grid\n"
      "of hexahedra around the sphere, 12 tetrahedra each), enriched to H by circumcenter insertion through the\n"
      "constrained Delaunay cavity with boundary splits on the exact surfaces, then sliver removal (edge\n"
      "removal, face swaps, 2-2 boundary swaps, point insertion, vertex smoothing). --method voronoi is planar\n"
      "only.\n"
      "A FILE instead of a domain is a user's boundary: segments (2D: .msh or Medit lines, Triangle's .poly) or a\n"
      "closed triangulated surface (3D: .msh or Medit triangles, STL, TetGen's .poly or .smesh), with their tags.\n"
      "It is triangulated (constrained Delaunay in 2D; conforming Delaunay in 3D, input facets split by Steiner\n"
      "points where they must be, never lost), holes and regions decided by the seeds (the .poly lists, --hole,\n"
      "--region) or else by nesting (a component inside an odd number of boundaries is kept, an even number a\n"
      "hole), segments between two kept regions becoming interfaces; then refined without coarsening, so every\n"
      "input vertex stays: by default to the paper's rho from the boundary spacing, or to --size and the size\n"
      "options of refine. New boundary points lie on the input's segments or facets, or with --curved on the\n"
      "Hermite curve or surface through them (paper eqs 12-13).";
  for (const OptionSpec& o : size_option_specs())
    if (o.name != "size-field" && o.name != "size-file" && o.name != "field") spec.options.push_back(o);
  spec.options.insert(spec.options.end(),
                      {{"report", true, "FILE  write a JSON report (initial/final INFO, counts, stage seconds)"},
                       {"method", true, "cpi|voronoi  point placement: circumcenters (default) or Rebay's Voronoi segments"},
                       {"hole", true, "X,Y[,Z]  FILE: the component holding this point is a hole (repeatable)"},
                       {"region", true, "X,Y[,Z]:TAG  FILE: the component holding this point is kept as region TAG (repeatable)"},
                       {"curved", false, "FILE: new boundary points on the Hermite curve or surface through the input's (eqs 12-13), not on its segments or facets"},
                       {"msh22", false, "write .msh files as Gmsh 2.2 instead of 4.1"},
                       {"binary", false, "write binary files: .msh binary, .vtu appended raw zlib-compressed data (the default above 100000 cells)"},
                       {"ascii", false, "write ASCII files whatever the size"}});
  spec.min_positional = spec.max_positional = 2;
  return {spec, [](const Args& args) {
            const std::vector<std::string> solids = core3d::builtin_domain_names(), planar = core2d::builtin_domain_names();
            const std::string& what = args.positional()[0];
            const bool builtin = std::find(solids.begin(), solids.end(), what) != solids.end() || std::find(planar.begin(), planar.end(), what) != planar.end();
            if (!builtin && (what.find('.') != std::string::npos || what.find('/') != std::string::npos)) return run_mesh_file(args);
            for (const char* option : {"size-from", "tag-size", "hmin", "hmax", "hgrad", "hole", "region", "curved"})
              if (args.has(option))
                throw UsageError(std::string("mesh: --") + option + " is for a user's boundary file, not a built-in domain (" + what + ")");
            if (std::find(solids.begin(), solids.end(), what) != solids.end()) return mesh_3d(args);
            const core2d::PlanarDomain domain = core2d::builtin_domain(args.positional()[0]);
            const std::string out = args.positional()[1];
            OutputFiles outputs;
            declare_files(outputs, args, 0, 1, false);
            core2d::MesherOptions options;
            options.size = args.get_double("size", domain.default_size);
            if (!(options.size > 0)) throw UsageError("mesh: --size must be positive");
  require_usable_size(options.size, "--size");
            guard_domain_size(args, domain_area(domain), options.size, 2);
            options.enrichment.method = placement_method(args);
            OperationCounter counter;
            const auto t0 = std::chrono::steady_clock::now();
            AnyMesh mesh;
            mesh.dim = 2;
            mesh.tri = core2d::mesh_domain(domain, options, &counter);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const MeshInfo info = core2d::mesh_info(mesh.tri);
            if (!info.valid) throw InternalError("the mesher produced an invalid mesh: " + info.problems.front());
            save_mesh(outputs, out, mesh, write_options(args));
            if (args.has("report")) {
              Json report = Json::object();
              report["ok"] = true;
              report["domain"] = domain.name;
              report["size"] = options.size;
              report["final"] = info.to_json();
              Json counts = Json::object();
              counts["insertions"] = counter.applied(OperationKind::Insertion);
              counts["boundary_splits"] = counter.applied(OperationKind::BoundarySplit);
              counts["refused"] = counter.refused(OperationKind::Insertion) + counter.refused(OperationKind::BoundarySplit);
              report["counts"] = counts;
              Json stages = Json::object();
              stages["mesh"] = seconds;
              report["stage_seconds"] = stages;
              outputs.write_text(args.get("report"), report.dump() + "\n");
            }
            if (!args.quiet())
              std::cout << domain.name << " at H = " << options.size << ": " << info.elements << " triangles, " << info.vertices
                        << " vertices, angles " << info.min_angle_deg << " to " << info.max_angle_deg << " degrees, " << seconds << " s -> " << out << "\n";
            outputs.commit();
            return 0;
          },
          {}};
}

}  // namespace evomesh::app
