// The 3D models of the viewer: where a tetrahedral mesh comes from (the built-in box, a file) and
// the Driver that steps it. No GL.
//
// A Driver (app.h) is the viewer's whole view of an algorithm: step() makes one elementary attempt
// and reports it to the App's EventHistory (an OperationObserver); stage_name(), cycle(),
// n_cycles() and stages_ended() place it; sigma_min() and failed() are optional. The App never
// looks inside. So the 3D dynamic cycle (core3d::DynamicCycle, the API of core2d/dynamic_cycle.h)
// drops in as one more Driver beside Enrichment3DDriver: step() forwards to the cycle's step(),
// stage_name() names its stage, cycle() is its cycle, and its CycleListener::on_stage_end counts the
// stages and, after the enrich stage, calls App::record_cycle_stat(mesh, cycle + 1) for the
// per-cycle plots; a demo name in demo_names() and a branch in App::restart() build it with its
// mesh and motion (the 2D DynamicDriver in app.cpp is the model, 30 lines).
#pragma once

#include "core3d/enrichment.h"
#include "core3d/tet_mesh.h"
#include "viewer/app.h"

#include <memory>

namespace evomesh::viewer {

/// The 3D enrichment of core3d/enrichment.h stepped one attempt at a time, in one cycle of two
/// stages: "enrich" (insertions and boundary splits to rho, paper sections 3 and 7) and "sliver"
/// (sliver removal by edge removal, face swaps and insertions, section 2). rho must be set. When the
/// Enricher is done the mesh is compacted and the cycle's statistics recorded.
class Enrichment3DDriver : public Driver {
public:
  Enrichment3DDriver(App& app, core3d::TetMesh& mesh, const core3d::EnrichmentOptions& options, OperationObserver* observer);
  StepStatus step() override;
  std::string stage_name() const override;
  int cycle() const override { return done_ ? 1 : 0; }
  int n_cycles() const override { return 1; }
  long stages_ended() const override { return stages_ended_; }
  const core3d::Enricher& enricher() const { return enricher_; }

private:
  App& app_;
  core3d::TetMesh& mesh_;
  core3d::Enricher enricher_;
  long stages_ended_ = 0;
  bool done_ = false;
};

/// The enrichment options from the viewer's parameters.
core3d::EnrichmentOptions enrichment_options_3d(const Parameters& params);

/// The box3d demo's mesh: the unit cube in params.box_cells^3 Kuhn cells (core3d/box_mesh.h; tags
/// 1 at x = 0, 2 at x = 1, 3 elsewhere), rho = params.box_rho everywhere.
core3d::TetMesh make_box3d(const Parameters& params);

/// Gives a tetrahedral mesh read from a file its rho: the file's when it has one, else
/// params.file_rho_scale_3d times the density from the boundary (core3d/length_density.h).
void prepare_file_rho_3d(core3d::TetMesh& mesh, const Parameters& params);

}  // namespace evomesh::viewer
