// adapt: static adaptation of a mesh to a vertex field (paper section 4), run by the core
// (common/static_adaptation.h) in either dimension.
#include "apps/commands.h"
#include "apps/mesh_file.h"
#include "apps/progress.h"
#include "apps/pipeline_report.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "apps/distributed_run.h"
#include "common/error.h"
#include "common/field_set.h"
#include "core2d/static_adaptation.h"
#include "core3d/static_adaptation.h"

#include <cmath>
#include <iostream>

namespace evomesh::app {

namespace {

template <class Mesh>
void adapt(const Args& args, Mesh& m, const StaticAdaptationOptions<Mesh>& options, OutputFiles& outputs) {
  const int field = m.find_field(args.get("error"));
  if (field < 0 || m.field_info(field).components != 1)
    throw InputError(args.positional()[0], 0, "no scalar vertex field '" + args.get("error") + "' for the error estimator" + field_list(m));
  Report report;
  report.set_initial(mesh_info_of(m));
  auto t = std::chrono::steady_clock::now();
  const LengthDensityOptions rho = size_options(args, m);
  compute_density(m, rho);
  // The size guard on the base rho divided by 1 + alpha everywhere: no pass refines further (eqs 1-2
  // divide the base rho by at most 1 + alpha, never compounded).
  try {
    require_estimate_within(estimated_elements(m) * std::pow(1.0 + options.parameters.alpha, Mesh::dim), max_elements(args, Mesh::dim), Mesh::dim);
  } catch (const RequestError& e) {
    throw_size_refusal(e);
  }
  report.root()["rho"] = to_string(rho.source);
  report.seconds("rho", seconds_since(t));
  t = std::chrono::steady_clock::now();
  ErrorSource source;
  source.field = args.get("error");
  Progress progress(args, "adapt");
  if (partitions_in_run() > 1) require_distributed_dimension(args, Mesh::dim);
  const AdaptationCounts counts = partitions_in_run() > 1 ? adapt_distributed_passes(m, source.field, options, report)  // under mpirun
                                                          : adapt_to_error(m, source, options, progress.observer());
  progress.finish();
  report.seconds("adapt", seconds_since(t));
  report.count("collapses", counts.collapses);
  report.count("swaps", counts.swaps);
  report.count("insertions", counts.insertions);
  report.count("boundary_splits", counts.boundary_splits);
  report.count("refused", counts.refused);
  const MeshInfo info = mesh_info_of(m);
  if (!info.valid) throw InternalError("the result is not a valid mesh: " + info.problems.front());
  report.set_final(info);
  report.write(outputs, args.get("report"));
}

}  // namespace

Command adapt_command() {
  CommandSpec spec;
  spec.name = "adapt";
  spec.usage =
      "evomesh adapt IN OUT --error NAME [--lambda L] [--mu M] [--alpha A] [--passes K] [--report FILE]\n"
      "       [--size H | --size-field NAME | --size-from input|edges|boundary] [--tag-size T=H,...] [--hmin H] [--hmax H] [--hgrad G]";
  spec.summary =
      "Static adaptation (paper section 4) to the vertex field NAME as error estimator E: with E's mean and\n"
      "standard deviation (weighted by the vertices' dual areas), rho is divided by 1 + alpha min(e, 1) where E\n"
      "exceeds mean + lambda sigma (eqs 1-2) and multiplied by it where E is below mean - mu sigma (eqs 3-4),\n"
      "applied to the base rho at every pass; each pass then coarsens, swaps and enriches. The base rho is the\n"
      "input's own grading by default (--size H uniform, --size-field NAME, --size-from boundary the paper's;\n"
      "--tag-size, --hmin, --hmax, --hgrad bound it). Defaults lambda = 1, mu = 1, alpha = 1, passes = 3.";
  spec.options = {{"error", true, "NAME  the scalar vertex field to adapt to"},
                  {"lambda", true, "L  refinement threshold, in standard deviations above the mean (default 1)"},
                  {"mu", true, "M  coarsening threshold, in standard deviations below the mean (default 1)"},
                  {"alpha", true, "A  rho changes by at most a factor 1 + A (default 1)"},
                  {"passes", true, "K  adaptation passes (default 3)"},
                  {"method", true, "cpi|voronoi  point placement"},
                  {"report", true, "FILE  write a JSON report"},
                  {"msh22", false, "write .msh files as Gmsh 2.2"}, {"binary", false, "write binary files: .msh binary, .vtu appended raw zlib-compressed data (the default above 100000 cells)"}, {"ascii", false, "write ASCII files whatever the size"},
                  {"reorient", false, "reverse a consistently inverted input mesh"}};
  for (const auto& specs : {size_option_specs(), hausdorff_option_specs()}) spec.options.insert(spec.options.end(), specs.begin(), specs.end());
  spec.options.push_back(experimental_3d_option_spec());
  spec.min_positional = spec.max_positional = 2;
  const auto apply = [](const Args& args, AnyMesh& mesh, OutputFiles& outputs) {
            if (!args.has("error")) throw UsageError("adapt: --error NAME is required");
            StaticAdaptationOptions<core2d::TriMesh> options;
            options.parameters.lambda = args.get_double("lambda", 1.0);
            options.parameters.mu = args.get_double("mu", 1.0);
            options.parameters.alpha = args.get_double("alpha", 1.0);
            const long passes = args.get_int("passes", 3);
            if (passes < 1 || passes > 100) throw UsageError("adapt: --passes must be between 1 and 100");
            if (!(options.parameters.alpha > 0)) throw UsageError("adapt: --alpha must be positive");
            options.passes = static_cast<int>(passes);
            options.enrichment.method = placement_method(args);
            set_hausdorff_options(args, options.coarsening.collapse);
            drop_element_fields(mesh, args.positional()[0], args.quiet());
            set_field_rules(mesh, args.get("field"), args.positional()[0]);
            if (mesh.dim == 3) {
              if (args.get("method", "cpi") != "cpi") throw UsageError("adapt: --method " + args.get("method") + " is planar only (3D: cpi)");
              StaticAdaptationOptions<core3d::TetMesh> options3;
              options3.parameters = options.parameters;
              options3.passes = options.passes;
              set_hausdorff_options(args, options3.coarsening.collapse);
              return adapt(args, mesh.tet, options3, outputs);
            }
            adapt(args, mesh.tri, options, outputs);
          };
  return {spec, file_command(apply), apply};
}

}  // namespace evomesh::app
