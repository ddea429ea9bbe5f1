// The 3D models of the viewer: where a tetrahedral mesh comes from (the built-in box, a file) and
// the Driver that steps it. No GL.
//
// A Driver (app.h) is the viewer's whole view of an algorithm: step() makes one elementary attempt
// and reports it to the App's EventHistory (an OperationObserver); stage_name(), cycle(),
// n_cycles() and stages_ended() place it; sigma_min() and failed() are optional. The App never
// looks inside. So the 3D dynamic cycle (DynamicCycle<core3d::TetMesh>, the API of core2d/dynamic_cycle.h)
// drops in as one more Driver beside Enrichment3DDriver: step() forwards to the cycle's step(),
// stage_name() names its stage, cycle() is its cycle, and its CycleListener::on_stage_end counts the
// stages and, after the enrich stage, calls App::record_cycle_stat(mesh, cycle + 1) for the
// per-cycle plots; a demo name in demo_names() and a branch in App::restart() build it with its
// mesh and motion (the 2D DynamicDriver in app.cpp is the model, 30 lines). DynamicCycle3DDriver
// below is that Driver; the demo is "sphere-in-box".
#pragma once

#include "core3d/dynamic_cycle.h"
#include "core3d/enrichment.h"
#include "core3d/tet_mesh.h"
#include "viewer/app.h"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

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

/// The 3D dynamic cycle of core3d/dynamic_cycle.h (paper sections 5-8: move, coarsen, swap,
/// boundary, rho, enrich) stepped one attempt at a time. Each cycle is one DynamicCycle<core3d::TetMesh> of
/// one cycle (its further rounds for a partial move included), built when the cycle starts with the
/// options of dynamic_cycle_options_3d(app.params) at that moment: the parameter panel's scheme,
/// Jacobi eps, Poisson's ratio and coarsening thresholds apply from the next cycle on. The size H and
/// the sphere's spacing are those given at construction (they belong to the mesh: a restart changes
/// them). The call that ends a cycle stops there (Applied, with no event): the next cycle is built
/// by the next call, so that "cycle" leaves the App between two cycles, where a change of the
/// parameters applies to the cycle about to start; every other call is one elementary attempt.
///
/// sigma_min(): while the move stage runs, the mover's (by tetrahedron slot); after it, the value of
/// the move kept for every tetrahedron that still has the same four vertices (stable ids, so that it
/// survives compaction), 1 for a tetrahedron made since (the move did not deform it), until the next
/// move. The per-cycle statistics are recorded after the enrich stage of the cycle's last round.
class DynamicCycle3DDriver : public Driver, public CycleListener<core3d::TetMesh> {
public:
  DynamicCycle3DDriver(App& app, core3d::TetMesh& mesh, const BoundaryMotion& motion, int n_cycles, double size,
                       std::map<int, double> tag_size, OperationObserver* observer);
  StepStatus step() override;
  std::string stage_name() const override;
  int cycle() const override { return cycle_; }
  int n_cycles() const override { return n_cycles_; }
  long stages_ended() const override { return stages_ended_; }
  const std::vector<double>* sigma_min() const override;
  bool failed() const override { return failed_; }
  void on_stage_end(int cycle, CycleStage stage, const core3d::TetMesh& mesh) override;

  /// The cycle being stepped (null between cycles and when done).
  const DynamicCycle<core3d::TetMesh>* current() const { return current_.get(); }
  /// The records of the cycles finished so far (one per cycle, common/cycle_stage.h).
  const std::vector<CycleRecord>& records() const { return records_; }
  /// The scheme the current (or last) cycle moves with.
  MotionScheme scheme() const { return scheme_; }

private:
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 4>& k) const;
  };
  std::array<std::int64_t, 4> key(int t) const;

  App& app_;
  core3d::TetMesh& mesh_;
  BoundaryMotion motion_;
  int n_cycles_;
  double size_;
  std::map<int, double> tag_size_;
  OperationObserver* observer_;
  std::unique_ptr<DynamicCycle<core3d::TetMesh>> current_;
  std::vector<CycleRecord> records_;
  MotionScheme scheme_ = MotionScheme::Jacobi;
  int cycle_ = 0;
  bool failed_ = false;
  long stages_ended_ = 0;
  long version_ = 0;                      // step() calls: the mesh may have changed
  std::vector<double> move_sigma_;        // by slot, copied from the mover before each of its steps
  std::unordered_map<std::array<std::int64_t, 4>, double, KeyHash> kept_sigma_;  // after the move, by sorted ids
  mutable std::vector<double> slot_sigma_;  // kept_sigma_ by slot, rebuilt when the mesh changed
  mutable long slot_version_ = -1;
};

/// The 3D dynamic cycle's options from the viewer's parameters: the scheme and its parameters, the
/// coarsening thresholds, the rho stage's spacings (`size` on every tag, `tag_size` where given).
DynamicCycleOptions<core3d::TetMesh> dynamic_cycle_options_3d(const Parameters& params, double size, const std::map<int, double>& tag_size);

/// The sphere-in-box demo (as apps/demo_sphere_in_box.cpp): the built-in domain meshed with size
/// H = params.sphere_h on the walls and 0.4 H on the sphere (tag 4), rho from the boundary. Its
/// motion: the sphere translated 0.5 along x per cycle, params.sphere_cycles cycles (at most 5).
core3d::TetMesh make_sphere_in_box(const Parameters& params);
std::map<int, double> sphere_in_box_tag_size(const Parameters& params);

/// The enrichment options from the viewer's parameters.
core3d::EnrichmentOptions enrichment_options_3d(const Parameters& params);

/// The box3d demo's mesh: the unit cube in params.box_cells^3 Kuhn cells (core3d/box_mesh.h; tags
/// 1 at x = 0, 2 at x = 1, 3 elsewhere), rho = params.box_rho everywhere.
core3d::TetMesh make_box3d(const Parameters& params);

/// Gives a tetrahedral mesh read from a file its rho: the file's when it has one, else
/// params.file_rho_scale_3d times the density from the boundary (core3d/length_density.h).
void prepare_file_rho_3d(core3d::TetMesh& mesh, const Parameters& params);

}  // namespace evomesh::viewer
