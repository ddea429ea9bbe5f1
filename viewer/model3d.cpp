#include "viewer/model3d.h"

#include "core3d/box_mesh.h"
#include "core3d/length_density.h"

namespace evomesh::viewer {

Enrichment3DDriver::Enrichment3DDriver(App& app, core3d::TetMesh& mesh, const core3d::EnrichmentOptions& options, OperationObserver* observer)
    : app_(app), mesh_(mesh), enricher_(mesh, options, observer, "enrich") {}

StepStatus Enrichment3DDriver::step() {
  if (done_) return StepStatus::Done;
  const bool refining = !enricher_.removing_slivers();
  const StepStatus s = enricher_.step();
  // The Enricher crosses into sliver removal within the call that finds its queue empty.
  if (refining && enricher_.removing_slivers()) ++stages_ended_;
  if (s == StepStatus::Done) {
    ++stages_ended_;
    done_ = true;
    mesh_.compact();
    app_.record_cycle_stat(mesh_, 1);
  }
  return s;
}

std::string Enrichment3DDriver::stage_name() const {
  if (done_) return "done";
  return enricher_.removing_slivers() ? "sliver" : "enrich";
}

core3d::EnrichmentOptions enrichment_options_3d(const Parameters& params) {
  core3d::EnrichmentOptions o;
  o.max_radius_edge = params.max_radius_edge;
  o.sliver.max_dihedral_deg = params.sliver_max_dihedral;
  o.sliver.min_dihedral_deg = params.sliver_min_dihedral;
  return o;
}

core3d::TetMesh make_box3d(const Parameters& params) {
  core3d::BoxOptions box;
  box.nx = box.ny = box.nz = params.box_cells;
  core3d::TetMesh mesh = core3d::make_box_mesh(box);
  core3d::set_uniform_density(mesh, params.box_rho);
  return mesh;
}

void prepare_file_rho_3d(core3d::TetMesh& mesh, const Parameters& params) {
  if (mesh.has_rho()) return;
  core3d::compute_boundary_density(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, params.file_rho_scale_3d * mesh.rho(v));
}

}  // namespace evomesh::viewer
