// The movement stage of a tetrahedral mesh (paper sections 5, 6 and 8): move the boundary by its
// prescribed displacement, extend the displacement inside with one of the schemes, and monitor the
// deformation so that the mesh is never left inverted. The 3D counterpart of core2d/mesh_motion.h:
// the same driver, the same options (MeshMotionOptions), the same events.
//
// The deformation monitor (section 8)
//  Every tetrahedron is compared with ITSELF AT THE START OF THE STAGE through its deformation matrix
//  A = T~ T^{-1} (eqs 14-18, common/deformation.h), T = (x1 - x0, x2 - x0, x3 - x0) the edge
//  matrix of eq (14) at the stage start (n = 0) and T~ the same of the moved tetrahedron: the three
//  singular values of A are its principal stretches. A sub-step is refused when some tetrahedron is
//  inverted or flat (exact orient3d of the moved corners not Positive) or when some sigma_min(A)
//  falls below the limit 0.1 ("it seems prudent to repeat the mesh movement with a smaller boundary
//  deformation if any of singular values falls below 0.1").
//
// The driver (resumable, STYLE rule 8: step() is one attempt, run() loops over step())
//  State: the motion parameter s reached so far (boundary_motion.h: the boundary is at x0 + d(s)) and
//  the fraction f of the remaining displacement the next attempt tries (1 at first).
//
//      attempt:  s' = s + f (1 - s)   (s' = 1 exactly when f = 1)
//                boundary vertices -> x0 + d(s'), exactly; interior: the scheme's displacement for
//                the boundary displacement x0 + d(s') - x (x the current points), first guess the
//                previous attempt's interior displacement scaled to the new step;
//                every tetrahedron checked against the stage start, on candidate points (the mesh is
//                written only when they pass)
//      refused:  the mesh is untouched (Refusal Inversion/Quality), f shrinks (SubstepControl in
//                common/motion_common.h): f / 2 after an inversion; after a Quality refusal
//                the secant of sigma_min along the step aimed at the limit plus a quarter of the
//                margin left, clamped to [f / 16, f / 2]; never below 2^-max_halvings
//                when the refused f was already that smallest fraction: the driver stops,
//                failed() is true, the event carries Refusal::Exhausted, the mesh is the last
//                accepted state
//      applied:  s <- s', f <- min(1, 2 f) (what just passed, twice), the scheme recomputes its
//                coefficients on the moved mesh, the exact
//                shapes of rigidly moving tags are set to their position at s (when move_curves:
//                TetMesh::set_surface with moved_surface), sigma_min() is updated; done when s = 1
//
//      budget:   with budget_sigma > 0 (the dynamic cycles: 0.15) an applied sub-step whose smallest
//                sigma_min is below budget_sigma also ends the stage (failed(), budget_spent()):
//                the cycle coarsens and enriches and moves the rest in another round instead of
//                creeping towards the limit in ever smaller sub-steps
//  (options.adaptive_steps = false: the simplest control, f <- f / 2 on every refusal, Exhausted
//  after max_halvings halvings in a row, f <- 1 after every applied sub-step.) Why: with a scheme of
//  limited reach (Jacobi) the feasible step is a small fraction of the rest, and the simplest control
//  paid log2(1/f) refused solves for every applied one: the W4 cycle at 1e6 triangles took 36 solves
//  instead of several hundred (bench/README.md).
//
//  Every attempt emits one OperationEvent (kind MoveSubstep, stage "move") to the optional observer:
//  refusal Applied, Inversion, Quality or Exhausted; point = {f, s', smallest sigma_min of the attempt
//  (0 when inverted)}; vertices = the stable ids of the four corners of the offending tetrahedron of a
//  refused attempt (the first inverted one, else the one with the smallest sigma_min), -1 otherwise.
//
// What the caller must know
//  - The schemes are built for the connectivity at construction: do not insert, swap or compact while
//    a MeshMover is alive, and move no point yourself between steps. Deleted tetrahedron slots are
//    skipped (sigma_min() reports 1 for them).
//  - sigma_min() is relative to the stage start, by tetrahedron slot: the deformation measure that
//    coarsening combines with the quality measure (section 8).
//  - A failed stage leaves the boundary at x0 + d(s) with s = reached() < 1: the rest of the motion is
//    still to be done, by a new stage with remaining_motion(motion, reached()) (boundary_motion.h;
//    exact for rigid motions), after the mesh has been adapted.
//  - User fields keep their values (movement creates and removes nothing).
#pragma once

#include "common/motion_common.h"
#include "common/operation_log.h"
#include "core3d/boundary_motion.h"
#include "core3d/elastic_motion.h"
#include "core3d/jacobi_motion.h"
#include "core3d/laplace_motion.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <vector>

namespace evomesh::core3d {

using evomesh::MeshMotionOptions;  // (common/motion_common.h)
using evomesh::cycle_motion_options;
using evomesh::MotionScheme;

/// The resumable movement stage (see the header essay).
class MeshMover {
public:
  /// Builds the chosen scheme on the connectivity of `mesh` and records the stage start (points,
  /// exact shapes, the inverse reference edge matrices). `motion` is copied. The mesh must be valid
  /// (every live tetrahedron positive; asserted on the floating-point determinant).
  MeshMover(TetMesh& mesh, const BoundaryMotion& motion, const MeshMotionOptions& options = {},
            OperationObserver* observer = nullptr);
  ~MeshMover();
  MeshMover(const MeshMover&) = delete;
  MeshMover& operator=(const MeshMover&) = delete;

  /// Exactly one movement sub-step attempt (Applied or Refused), or Done when the stage is over
  /// (the whole displacement applied, or failed()).
  StepStatus step();
  /// Steps until Done; true when the whole displacement was applied (!failed()).
  bool run();

  bool done() const { return done_; }
  /// True when the driver gave up (max_halvings consecutive halvings without success).
  bool failed() const { return failed_; }
  /// Refusal::Exhausted when failed(), Applied otherwise.
  Refusal failure() const { return failed_ ? Refusal::Exhausted : Refusal::Applied; }
  /// Why the last refused attempt was refused (Inversion or Quality; Applied when none was).
  Refusal last_refusal() const { return last_refusal_; }

  /// The motion parameter s of the last accepted state (1: the whole prescribed displacement).
  double reached() const { return reached_; }
  /// The fraction of the remaining displacement the next attempt will try.
  double fraction() const { return control_.fraction(); }
  std::size_t n_substeps() const { return n_substeps_; }  // accepted attempts
  std::size_t n_attempts() const { return n_attempts_; }  // all attempts
  int n_halvings() const { return control_.n_halvings(); }  // consecutive refusals now
  /// True when the stage stopped because budget_sigma was reached (failed() is true too).
  bool budget_spent() const { return budget_spent_; }

  /// sigma_min of the deformation matrix of every tetrahedron (by slot) in the last accepted state,
  /// relative to the stage start (1 at the start, and for deleted slots).
  const std::vector<double>& sigma_min() const { return sigma_min_; }
  /// The same for sigma_max (the strongest stretch).
  const std::vector<double>& sigma_max() const { return sigma_max_; }
  /// The smallest of sigma_min() over the live tetrahedra.
  double min_sigma() const { return min_sigma_; }

  /// The points at the stage start, by vertex.
  const std::vector<Point3>& start_positions() const { return start_; }
  /// The boundary rule of the stage (which vertex slides how).
  const ResolvedBoundaryMotion& resolved_motion() const { return resolved_; }
  /// What the scheme reported for the last attempt (the one that matches the scheme).
  const JacobiMotionReport& last_jacobi_report() const { return last_jacobi_; }
  const LinearMotionReport& last_linear_report() const { return last_linear_; }
  const MeshMotionOptions& options() const { return options_; }

private:
  struct Check {
    bool inverted = false;
    double min_sigma = 1.0;
    int worst_tet = -1;  // tet k of the offending (or smallest sigma) element
  };
  Check check_attempt();
  void solve_interior();
  void emit(Refusal refusal, double fraction, double s_try, const Check& check);

  TetMesh& mesh_;
  BoundaryMotion motion_;
  ResolvedBoundaryMotion resolved_;  // the boundary rule, applied once per stage
  MeshMotionOptions options_;
  OperationObserver* observer_;
  SubstepControl control_;

  std::unique_ptr<JacobiMotion> jacobi_;
  std::unique_ptr<LaplaceMotion> laplace_;
  std::unique_ptr<ElasticMotion> elastic_;
  const MotionTopology* topology_ = nullptr;

  std::vector<Point3> start_;                 // stage-start points, by vertex
  std::map<int, SurfaceShape> start_surfaces_;
  std::vector<std::array<double, 9>> reference_inverse_;  // T^{-1} of tet k at the start, row-major
  std::vector<Point3> current_;               // the points of the last accepted state
  std::vector<Point3> candidate_;             // the points of the attempt
  std::vector<Point3> boundary_;              // d(s') of the attempt
  std::vector<Point3> displacement_;          // the attempt's displacement from current_
  std::vector<Point3> previous_;              // the previous attempt's displacement (the first guess)
  double previous_step_ = 0.0;                // its s' - s
  std::vector<double> sigma_min_, sigma_max_;                  // by slot, last accepted state
  std::vector<double> attempt_sigma_min_, attempt_sigma_max_;  // by tet k, the attempt

  double reached_ = 0.0;
  double min_sigma_ = 1.0;
  std::size_t n_substeps_ = 0;
  std::size_t n_attempts_ = 0;
  bool done_ = false;
  bool failed_ = false;
  bool budget_spent_ = false;
  Refusal last_refusal_ = Refusal::Applied;
  JacobiMotionReport last_jacobi_;
  LinearMotionReport last_linear_;
};

}  // namespace evomesh::core3d
