// The static pipeline of a command on a mesh file, in either dimension: the size options, the
// progress line, the stage report, the work bound's refusal and the final validity check
// (refine, coarsen and swap in apps/cmd_refine.cpp; mesh FILE in apps/cmd_mesh_file.cpp).
#pragma once

#include "apps/args.h"
#include "apps/distributed_run.h"
#include "apps/mesh_file.h"
#include "apps/output_files.h"
#include "apps/pipeline_report.h"
#include "apps/progress.h"
#include "apps/report.h"
#include "apps/size_options.h"
#include "common/error.h"
#include "common/pipeline.h"

#include <string>
#include <utility>
#include <vector>

namespace evomesh::app {

// Runs the pipeline on the mesh of either dimension and writes the report. rho from the size options
// (apps/size_options.h); with boundary_by_default and none of them given, the paper's rho from the
// boundary instead of the input's grading.
template <class Mesh>
void run_pipeline(const Args& args, AnyMesh& any, Mesh& mesh, PipelineOptions<Mesh> options, bool collapses, bool insertions, OutputFiles& outputs,
                  bool boundary_by_default = false, const std::vector<std::pair<std::string, Json>>& extra = {}) {
  drop_element_fields(any, args.positional()[0], args.quiet());
  set_field_rules(any, args.get("field"), args.positional()[0]);
  Report report;
  for (const auto& [key, value] : extra) report.root()[key] = value;
  report.set_initial(mesh_info_of(mesh));
  set_hausdorff_options(args, options.coarsening.collapse);
  options.rho = size_options(args, mesh);
  if (boundary_by_default && size_sources(args) == 0) options.rho.source = DensitySource::Boundary;
  if (insertions) {
    report.root()["rho"] = to_string(options.rho.source);
    options.max_elements = max_elements(args, Mesh::dim);
  }
  if (partitions_in_run() > 1) {  // under mpirun (apps/distributed_run.h)
    require_distributed_dimension(args, Mesh::dim);
    run_pipeline_distributed(mesh, options, report);
    set_field_rules(any, args.get("field"), args.positional()[0]);
    const MeshInfo info = mesh_info_of(mesh);
    if (!info.valid) throw InternalError("the gathered mesh is not valid: " + info.problems.front());
    report.set_final(info);
    report.write(outputs, args.get("report"));
    return;
  }
  PipelineReport<Mesh> listener(report, args.verbose() && !args.quiet());
  Progress progress(args, insertions ? "refine" : collapses ? "coarsen" : "swap");
  Pipeline<Mesh> pipeline(mesh, options, progress.observer(), &listener);
  try {
    pipeline.run();
  } catch (const RequestError& e) {  // the size guard, before any insertion
    progress.finish();
    throw_size_refusal(e);
  }
  progress.finish();
  for (const PipelineRecord& r : pipeline.records())
    if (r.exhausted)
      throw Incomplete("the enrichment reached its work bound (" + std::to_string(r.insertions + r.boundary_splits) +
                       " insertions and splits) with triangles still to refine: features far below the size make the mesh "
                       "grow without end (core2d/enrichment.h); nothing was written");
  listener.write_counts(collapses, insertions);
  const MeshInfo info = mesh_info_of(mesh);
  if (!info.valid) throw InternalError("the result is not a valid mesh: " + info.problems.front());
  report.set_final(info);
  report.write(outputs, args.get("report"));
}

}  // namespace evomesh::app
