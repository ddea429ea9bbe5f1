// `evomesh mesh FILE OUT`: a user's boundary (segments in 2D, a closed surface in 3D) meshed and
// refined. The reader (io/boundary_input.h) gives the boundary and its file's seeds; the options add
// seeds; the core triangulates (core2d/boundary_triangulation.h, core3d/surface_tetrahedralization.h)
// with every input facet recovered; the mesh is built as a file's mesh would be (regions,
// interfaces, corners, curves); then the refine pipeline without coarsening (so no input vertex
// goes): rho, swaps, enrichment (and sliver removal in 3D), by default at the paper's rho from the
// boundary spacing, or at the size options of `refine`.
#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "apps/run_pipeline.h"
#include "apps/size_options.h"
#include "common/error.h"
#include "core2d/boundary_triangulation.h"
#include "core2d/pipeline.h"
#include "core3d/pipeline.h"
#include "core3d/surface_tetrahedralization.h"
#include "io/boundary_input.h"
#include "io/json.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace evomesh::app {

namespace {

double seed_number(const std::string& text, const std::string& option) {
  double x = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, x);
  if (ec != std::errc() || p != end || !std::isfinite(x)) throw UsageError(option + ": '" + text + "' is not a finite number");
  return x;
}

// "--hole X,Y[,Z]" and "--region X,Y[,Z]:TAG", each repeatable.
RegionSeeds option_seeds(const Args& args, int dim) {
  RegionSeeds seeds;
  for (const char* name : {"hole", "region"})
    for (const std::string& value : args.get_all(name)) {
      const bool hole = std::string(name) == "hole";
      const std::string option = std::string("--") + name + " " + value;
      std::string point = value;
      RegionSeed seed;
      seed.hole = hole;
      seed.origin = option;
      seed.option = true;  // a bad one is an impossible option: exit 2 (common/region_seeds.h)
      if (!hole) {
        const auto colon = value.rfind(':');
        if (colon == std::string::npos) throw UsageError(option + ": expected X,Y" + (dim == 3 ? ",Z" : "") + ":TAG");
        const double tag = seed_number(value.substr(colon + 1), option);
        if (tag != std::floor(tag) || std::fabs(tag) > 2147483647.0) throw UsageError(option + ": the region's tag must be an integer");
        seed.tag = static_cast<int>(tag);
        point = value.substr(0, colon);
      }
      std::vector<double> xs;
      for (std::size_t start = 0;;) {
        const auto comma = point.find(',', start);
        xs.push_back(seed_number(point.substr(start, comma == std::string::npos ? std::string::npos : comma - start), option));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      if (xs.size() != static_cast<std::size_t>(dim) && !(dim == 2 && xs.size() == 3 && xs[2] == 0))
        throw UsageError(option + ": a point of " + std::to_string(dim) + " coordinates (" + (dim == 3 ? "X,Y,Z" : "X,Y") + ") is expected");
      seed.p = {xs[0], xs[1], xs.size() > 2 ? xs[2] : 0.0};
      seeds.push_back(seed);
    }
  return seeds;
}

}  // namespace

int run_mesh_file(const Args& args) {
  const std::string path = args.positional()[0];
  const std::string out = args.positional()[1];
  OutputFiles outputs;
  outputs.input(path, "the input");
  declare_files(outputs, args, 0, 1, false);
  std::vector<std::string> warnings;
  BoundaryInput input = read_boundary(path, warnings);
  const int dim = input.data.dim;
  RegionSeeds seeds = input.seeds;
  for (RegionSeed& s : option_seeds(args, dim)) seeds.push_back(std::move(s));
  if (dim == 3 && args.get("method", "cpi") != "cpi")
    throw UsageError("mesh: --method " + args.get("method") + " is planar only: tetrahedra are refined by circumcenter insertion (cpi)");

  std::vector<std::pair<std::string, Json>> extra;
  Json in = Json::object();
  in["file"] = path;
  in["dimension"] = dim;
  in["points"] = input.data.n_points();
  in[dim == 2 ? "segments" : "triangles"] = input.data.n_facets();
  in["seeds"] = seeds.size();
  const auto t0 = std::chrono::steady_clock::now();
  MeshData cells;
  Json triangulation = Json::object();
  if (dim == 2) {
    core2d::BoundaryTriangulationReport r;
    cells = core2d::triangulate_segments(input.data, seeds, warnings, &r);
    triangulation["regions"] = r.n_regions;
    triangulation["triangles"] = r.n_triangles;
  } else {
    core3d::SurfaceTetrahedralizationReport r;
    cells = core3d::tetrahedralize_surface(input.data, seeds, warnings, {}, &r);
    triangulation["regions"] = r.n_regions;
    triangulation["tetrahedra"] = r.n_tets;
    triangulation["steiner_points"] = r.n_steiner_points;
  }
  triangulation["seconds"] = seconds_since(t0);
  extra.emplace_back("input", in);
  extra.emplace_back("triangulation", triangulation);
  extra.emplace_back("curved", args.has("curved"));
  AnyMesh mesh = build_mesh(std::move(cells), false, warnings);
  print_warnings(warnings, args.quiet());
  require_valid_input(mesh, path);
  if (dim == 2) {
    if (!args.has("curved")) core2d::keep_curves_on_polylines(mesh.tri);
    PipelineOptions<core2d::TriMesh> options = refine_pipeline<core2d::TriMesh>();
    options.stages = {PipelineStage::Rho, PipelineStage::Swap, PipelineStage::Enrich};
    options.enrichment.method = placement_method(args);
    run_pipeline(args, mesh, mesh.tri, options, false, true, outputs, true, extra);
  } else {
    if (args.has("curved")) core3d::set_flat_surfaces(mesh.tet);  // planes stay planes; the rest Hermite
    else core3d::set_faceted_surfaces(mesh.tet);
    PipelineOptions<core3d::TetMesh> options = refine_pipeline<core3d::TetMesh>();
    run_pipeline(args, mesh, mesh.tet, options, false, true, outputs, true, extra);
  }
  save_mesh(outputs, out, mesh, write_options(args));
  if (!args.quiet()) {
    const MeshInfo info = info_of(mesh);
    std::cout << path << " at " << (args.has("size") ? "H = " + args.get("size") : std::string("rho from the boundary")) << ": " << info.elements
              << (dim == 3 ? " tetrahedra, " : " triangles, ") << info.vertices << (dim == 3 ? " vertices, dihedral angles " : " vertices, angles ")
              << info.smallest_angle_deg() << " to " << info.largest_angle_deg() << " degrees, " << seconds_since(t0) << " s -> " << out << "\n";
  }
  outputs.commit();
  return 0;
}

}  // namespace evomesh::app
