// The dynamic adaptation cycle (paper sections 5-8), written once for triangles and tetrahedra: move,
// coarsen, enrich, repeated for any homotopic deformation of the domain. "At each stage one is
// operating on a valid (i.e., conforming, space filling and non-overlapping) mesh ... each state
// being obtained from its predecessor by either mesh movement, an edge collapse operation or
// enrichment by point insertion."
//
// The stages of one cycle, in this order and with these names everywhere (reports, frames, viewer;
// common/cycle_stage.h):
//   move      the boundary takes its displacement for this cycle; the interior follows by the chosen
//             scheme (Jacobi eqs 10-11, Laplace eq 5, elasticity eqs 6-9) under the deformation
//             monitor of section 8 (common/mesh_motion.h): sub-steps, never an inverted mesh; a
//             round stops once its smallest sigma_min is below motion.budget_sigma (0.15);
//   coarsen   edge collapse (common/coarsening.h) of the elements the combined deformation, quality
//             and size marker of section 8 chooses (common/coarsening_marker.h);
//   swap      2D: Delaunay swaps (the constrained Delaunay triangulation of the coarsened points);
//             3D: sliver removal by swaps only (edge removal, 3-2, 2-3, 2-2 on flat boundary faces),
//             "it is advantageous to optimize the coarsened mesh prior to the enrichment stage";
//   boundary  boundary enrichment (section 7; core2d/boundary_enrichment.h: stretched boundary edges
//             split on the true curve or at the Hermite midpoint of planar eq 13;
//             core3d/boundary_enrichment.h: faces whose longest edge exceeds twice their shortest,
//             or too long for rho, bisected at the Hermite midpoint of eqs 12-13 or on the exact
//             surface);
//   rho       the length density (common/length_density.h, options.rho): the paper's (the means of
//             the boundary edges, taken when the cycle starts and carried with the boundary, Laplace
//             inside again at each rho stage), the input mesh's own grading carried with the
//             vertices, a uniform size with per-tag spacings, a field, or the caller's rho; then the
//             user's hmin, hmax and gradation bound;
//   enrich    CPI (or, in 2D, Voronoi-segment) insertion to rho through the constrained Delaunay
//             cavity; in 3D followed by sliver removal.
// A move that cannot go all the way (the monitor's smallest step refused after some progress, or the
// deformation budget spent) keeps what it reached; the cycle then coarsens, swaps and enriches as
// usual and moves the rest in a further round of the six stages (at most max_rounds per cycle). A
// move that makes no progress at all fails the cycle (failed(): the mesh is the last valid state).
// Once the cycle's motion is done, settle_rounds further rounds (default 2) run the five stages
// after the move with nothing moved: coarsening and enrichment again bring the region a body has
// left back to rho (CycleRecord::settle_rounds counts them).
//
// The driver is resumable (STYLE rule 8): step() makes exactly one elementary attempt (a movement
// sub-step, a collapse, a swap, a split, an insertion), crossing into the next stage when one is
// finished; the rho stage is one attempt. A listener hears the end of every stage (to write frames).
//
// What each dimension supplies (MeshTraits<Mesh>): the swap, boundary and enrichment operators and
// their options, the element measures of the marker, and where the cycle compacts the mesh (the
// element numbering decides the order in which ties are taken, so these points are part of each
// dimension's measured behaviour: 2D compacts after coarsening and after enrichment, 3D after the
// swaps and after enrichment, then puts split points that fell towards the chord onto the exact
// surfaces).
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/coarsening_marker.h"
#include "common/length_density.h"
#include "common/cycle_stage.h"
#include "common/kept_surfaces.h"
#include "common/mesh_motion.h"
#include "common/motion_common.h"
#include "common/operation_log.h"
#include "common/reference_grading.h"
#include "common/simplex_mesh.h"

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace evomesh {

/// The cycle's default rho: the input's own grading (DensitySource::Input).
inline LengthDensityOptions input_grading() {
  LengthDensityOptions options;
  options.source = DensitySource::Input;
  return options;
}

template <class Mesh>
struct DynamicCycleOptions {
  using Traits = MeshTraits<Mesh>;
  MeshMotionOptions motion = cycle_motion_options();  // the scheme and the monitor (sigma_min >= 0.1,
                                     // smallest step 2^-10, a round stops at sigma_min 0.15)
  double coarsen_sigma = 0.5;        // coarsen where sigma_min of the move fell below this
  double coarsen_angle_deg = Traits::kCoarsenAngleDeg;  // ... or the smallest angle (2D, 20) or
                                     // dihedral angle (3D, 10) fell below this
  CoarseningOptions<Mesh> coarsening = cycle_coarsening_options<Mesh>();  // ... or the element is
                                     // smaller than rho (size_factor, 2D 0.8) or has an edge below
                                     // 0.7 rho (short_edge_factor), and the collapse rules
  typename Traits::SwapOptions swaps;  // the swap stage (3D: sliver removal, insertion forced off)
  typename Traits::BoundaryEnrichmentOptions boundary = Traits::cycle_boundary_options();  // the boundary stage
  LengthDensityOptions rho = input_grading();  // the rho stage (common/length_density.h): the
                                     // source and the user's controls (tag_size, hmin, hmax, hgrad).
                                     // Input (the default: the mesh's own grading, from its edges)
                                     // and Boundary (the paper's) are taken once, from the mesh the
                                     // cycle starts with, and carried (Boundary: on the constrained
                                     // vertices, Laplace inside at every rho stage, best when a body
                                     // travels far; the built-in demos use it), so rho does not
                                     // drift; Uniform, Analytic and Field are evaluated at every rho
                                     // stage; Carried is the caller's rho. Input is
                                     // transported with the boundary from the mesh the first
                                     // cycle started with (common/reference_grading.h), so it does
                                     // not drift either.
  std::shared_ptr<const ReferenceGrading<Mesh>> input_reference;  // with rho_continues and Input:
                                     // the reference of the cycle this one continues (its
                                     // input_reference()); null: this cycle's mesh is the reference
  bool rho_continues = false;        // true: this cycle continues another on the same mesh (a viewer
                                     // stepping one cycle at a time): the mesh's rho is already the
                                     // carried reference, not taken again from the mesh as it is now
  bool keep_rigid_surfaces = false;  // true: the boundary (or interface) of a tag moved rigidly
                                     // keeps its vertices through the cycle's adaptation stages (from
                                     // the end of the move to the end of the cycle's last settling
                                     // round: none collapsed or moved, no edge between two of them
                                     // split; in 3D its faces may still be swapped 2-2 where they
                                     // are coplanar), as a solver's rigid-body patch: the body's area
                                     // or volume to rounding. The price: in 2D a triangle whose
                                     // circumcentre encroaches on the kept boundary is not refined by
                                     // splitting it (the 30-degree bound may fail beside it: 24.0
                                     // degrees measured); in 3D a sliver whose four corners are on a
                                     // kept curved surface is a boundary ear, removed at the end of
                                     // the cycle (core3d/boundary_ear.h: the volume changes by the
                                     // sliver's). Off by default; the sphere-in-box demo sets it;
                                     // `evomesh move --keep-surfaces`
  int max_rounds = 8;                // rounds of the six stages per cycle when a move stops short
  bool one_round = false;            // true: a cycle whose move stops short ends after that round's
                                     // six stages, the rest of its motion left to the caller
                                     // (motion_left(), unfinished_motion()): the distributed cycle
                                     // repartitions between rounds (distributed/distributed_cycle.h)
  int settle_rounds = 2;             // after the cycle's motion is done, rounds of the five stages
                                     // after the move with nothing moved: each brings the region a
                                     // body has left nearer to rho (one coarsen-enrich pass leaves
                                     // it at the fine end of what enrichment accepts; disk-in-duct
                                     // after 7 cycles: 1602 triangles, 1502 with 1, 1439 with 2,
                                     // 1413 meshed there from scratch), at that much more work
  int first_settle_rounds = Traits::kFirstCycleSettleRounds;  // the first cycle of a run (the
                                     // first of this cycle's, without rho_continues) settles this
                                     // many rounds if more: a user's mesh not at the cycle's rho
                                     // (gmsh's NACA 0012 at the paper's rho: median edge 0.95 rho)
                                     // otherwise goes on settling for dozens of cycles, and the
                                     // first cycle's count, the reference of the drift, is off
                                     // their mean (2D 6: 1840 against a mean of 1776 over 500
                                     // cycles, with 2 1900 against 1752; 3D 0, none beyond
                                     // settle_rounds: its meshes are settled by the mesher's coarsen
                                     // passes, core3d/tet_mesher.h, and more was not measured)
  typename Traits::EnrichmentOptions enrichment;  // the enrich stage (CPI by default)
  std::string velocity_field;        // not empty: the mesh velocity of each cycle, a vertex field of
                                     // this name (dim components, MoveWithVertex: it travels with
                                     // the vertices through coarsening and enrichment, new vertices
                                     // interpolate): the displacement of every move round of the
                                     // cycle divided by time_step, reset at each cycle's start. An
                                     // ALE solver reads it after the cycle.
  double time_step = 1.0;            // the solver's time step that the cycle's motion spans (> 0)
  bool velocity_continues = false;   // true: the velocity field is not reset when this cycle
                                     // starts (it continues a cycle whose rounds its caller runs one
                                     // at a time, as the distributed cycle does between repartitions)
  double max_elements = 0.0;         // > 0: the size guard (common/length_density.h,
                                     // require_size_within) on the cycle's first rho, in the
                                     // constructor, and at every rho stage, before enrichment: a
                                     // RequestError when the estimate exceeds it
};

/// Hears the end of every stage of every cycle (the mesh may hold deleted elements).
template <class Mesh>
class CycleListener {
public:
  virtual ~CycleListener() = default;
  virtual void on_stage_end(int cycle, CycleStage stage, const Mesh& mesh) = 0;
};

template <class Mesh>
class DynamicCycle {
public:
  using Traits = MeshTraits<Mesh>;
  using Options = DynamicCycleOptions<Mesh>;

  /// `motion` is the boundary displacement of ONE cycle; `n_cycles` cycles are run. rho is computed
  /// here from options.rho (for Carried it must be set: positive at every vertex of a live element).
  /// Throws std::invalid_argument for impossible size controls (validate_density_options), and
  /// what compute_density throws (a missing or non-positive field).
  DynamicCycle(Mesh& mesh, const BoundaryMotion& motion, int n_cycles, const Options& options = {},
               OperationObserver* observer = nullptr, CycleListener<Mesh>* listener = nullptr);
  ~DynamicCycle();
  /// One elementary attempt; Done when every cycle is over, or the move failed (failed()).
  StepStatus step();
  /// Runs everything; false when a move failed (the mesh is valid, as it was before that sub-step).
  bool run();
  bool failed() const { return failed_; }
  /// With options.one_round: true when the cycle ended with part of its motion still to be done,
  /// which is then unfinished_motion().
  bool motion_left() const { return finished_ && partial_; }
  const BoundaryMotion& unfinished_motion() const { return round_motion_; }
  int cycle() const { return cycle_; }
  CycleStage stage() const { return stage_; }
  const std::vector<CycleRecord>& records() const { return records_; }
  const Options& options() const { return options_; }
  /// The current movement driver during the move stage (nullptr otherwise), for sigma_min views.
  const MeshMover<Mesh>* mover() const { return mover_.get(); }
  /// With DensitySource::Input: the reference grading this cycle evaluates rho from (pass it on in
  /// the options of a cycle that continues this one); null with the other sources.
  const std::shared_ptr<const ReferenceGrading<Mesh>>& input_reference() const { return options_.input_reference; }

private:
  void begin_stage();
  void end_stage();
  void reset_velocity();                              // options.velocity_field = 0 (created if absent)
  void add_velocity(const std::vector<Point3>& start);  // += (position - start) / time_step
  void update_rho();  // the rho stage's work (options.rho)
  StepStatus step_stage();

  Mesh& mesh_;
  BoundaryMotion motion_;          // one cycle's motion
  BoundaryMotion round_motion_;    // what the current round still has to move
  int n_cycles_;
  Options options_;
  OperationObserver* observer_;
  CycleListener<Mesh>* listener_;
  int cycle_ = 0;
  CycleStage stage_ = CycleStage::Move;
  bool stage_started_ = false;
  bool failed_ = false;
  bool finished_ = false;
  bool partial_ = false;  // the current round's move stopped short: another round follows
  int settled_ = 0;       // settling rounds done in this cycle
  bool rho_done_ = false;
  CycleCoarseningMarker<Mesh> marker_;
  typename Traits::BoundaryReference boundary_reference_;  // the boundary when the move began
  std::unique_ptr<MeshMover<Mesh>> mover_;
  std::vector<Point3> reference_positions_;  // kept across the move stage (common/reference_grading.h)
  KeptSurfaces<Mesh> kept_;                  // keep_rigid_surfaces: what the cycle froze
  std::unique_ptr<Coarsener<Mesh>> coarsener_;
  std::unique_ptr<typename Traits::Swapper> swapper_;
  std::unique_ptr<typename Traits::BoundaryEnricher> boundary_;
  std::unique_ptr<typename Traits::Enricher> enricher_;
  std::vector<CycleRecord> records_;
  std::chrono::steady_clock::time_point stage_clock_;
};

}  // namespace evomesh
