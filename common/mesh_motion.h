// The movement stage of the dynamic cycle (paper sections 5, 6 and 8), written once for triangles and
// tetrahedra: move the boundary by its prescribed displacement, extend the displacement inside with
// one of the schemes (jacobi_motion.h, laplace_motion.h, elastic_motion.h), and monitor the
// deformation so that the mesh is never left inverted.
//
// The deformation monitor (section 8)
//  "The extent of boundary deformation that can be tolerated during the mesh movement stage is not
//  known a priori." Every element is compared with ITSELF AT THE START OF THE STAGE through its
//  deformation matrix A = T~ T^{-1} (eqs 14-18, common/deformation.h), T = (x1 - x0, ..., x_d - x0)
//  the edge matrix of eq (14) at the stage start and T~ the same of the moved element: the singular
//  values of A are its principal stretches. A sub-step is refused when some element is inverted or
//  flat (exact orient2d / orient3d of the moved corners not Positive) or when some sigma_min(A)
//  falls below the limit 0.1 ("it seems prudent to repeat the mesh movement with a smaller boundary deformation if any of
//  singular values falls below 0.1").
//
// The driver (resumable, STYLE rule 8: step() is one attempt, run() loops over step())
//  State: the motion parameter s reached so far (common/boundary_motion.h: the boundary is at x0 + d(s)) and
//  the fraction f of the remaining displacement the next attempt tries (1 at first).
//
//      attempt:  s' = s + f (1 - s)   (s' = 1 exactly when f = 1)
//                boundary vertices -> x0 + d(s'), exactly; interior: the scheme's displacement for
//                the boundary displacement x0 + d(s') - x (x the current points), first guess the
//                previous attempt's interior displacement scaled to the new step
//                every element checked against the stage start
//                (on candidate points: the mesh is written only when they pass)
//      refused:  the mesh is untouched (Refusal Inversion/Quality), f shrinks (SubstepControl in
//                common/motion_common.h): f / 2 after an inversion; after a Quality refusal the
//                secant of sigma_min along the step aimed at the limit plus a quarter of the margin
//                left, clamped to [f / 16, f / 2]; never below 2^-max_halvings; when the refused f
//                was already that smallest fraction the driver stops,
//                failed() is true, the event carries Refusal::Exhausted, the mesh is the last
//                accepted state
//      applied:  s <- s', f <- min(1, 2 f) (what just passed, twice), the scheme recomputes its
//                coefficients on the moved mesh, the exact boundary shapes of rigidly moving tags
//                (2D: the curves, 3D: the surfaces) are set to their position at s (when
//                move_curves), sigma_min() is updated; done when s = 1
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
//  Every attempt emits one OperationEvent (kind MoveSubstep, stage "move") to the optional
//  observer: refusal None (applied), Inversion, Quality or Exhausted; point = {f, s', smallest sigma_min of
//  the attempt (0 when inverted)}; vertices = the stable ids of the corners of the offending element
//  of a refused attempt (the first inverted one, else the one with the smallest sigma_min), -1
//  otherwise.
//
// What the cycle must know
//  - The schemes are built for the connectivity of the mesh at construction: do not coarsen, swap or
//    insert while a MeshMover is alive (make a new one for the next cycle), and move no point
//    yourself between steps: the driver keeps the accepted points. The mesh may hold deleted
//    elements (they are skipped, and sigma_min() reports 1 for them); compact only after the stage
//    (sigma_min() is by element slot of the mesh as it was).
//  - Cost per attempt on a 1e6-triangle mesh: the boundary evaluation and the check of every element
//    about 20 ms, plus the scheme (Jacobi: 3-6 ms per sweep, up to max_sweeps; Laplace: 0.1-0.2 s per
//    solve and 4-8 s per accepted sub-step for the factorisation; elasticity about ten times that).
//  - sigma_min() is relative to the stage start, per element slot: the deformation measure coarsening
//    combines with the quality measure (section 8).
//  - A failed stage leaves the boundary at x0 + d(s) with s = reached() < 1: the rest of the motion
//    is still to be done (after coarsening and enrichment, by a new stage with
//    remaining_motion(motion, reached()), common/boundary_motion.h; exact for rigid motions).
//  - User fields follow their rules when the stage ends (done, failed or not): an Interpolate field
//    (a field of space) takes at each moved vertex its value at the new position in the mesh as it
//    was at the stage start (common/moved_fields.h: exact for a linear field); MoveWithVertex,
//    KeepSurvivor and Recompute fields keep the vertex's value; rho is carried with the vertex.
//
// Per dimension (MeshTraits<Mesh>, core2d/mesh_traits.h and core3d/mesh_traits.h): which boundary
// vertex takes which motion (ResolvedBoundaryMotion) and the exact shapes that follow rigid motions.
#pragma once

#include "common/boundary_motion.h"
#include "common/elastic_motion.h"
#include "common/jacobi_motion.h"
#include "common/laplace_motion.h"
#include "common/motion_common.h"
#include "common/operation_log.h"
#include "common/point.h"
#include "common/simplex.h"
#include "common/simplex_mesh.h"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace evomesh {

/// The resumable movement stage (see the header essay), for a mesh of common/simplex_mesh.h.
template <class Mesh>
class MeshMover {
public:
  static constexpr int dim = Mesh::dim;
  using Traits = MeshTraits<Mesh>;

  /// Builds the chosen scheme on the connectivity of `mesh` and records the stage start (points,
  /// exact shapes, the inverse reference edge matrices). `motion` is copied. The mesh must be valid
  /// (every live element positive; asserted on the floating-point determinant).
  MeshMover(Mesh& mesh, const BoundaryMotion& motion, const MeshMotionOptions& options = {}, OperationObserver* observer = nullptr);
  ~MeshMover();
  MeshMover(const MeshMover&) = delete;
  MeshMover& operator=(const MeshMover&) = delete;

  /// Exactly one movement sub-step attempt (Applied or Refused), or Done when the stage is over
  /// (the whole displacement applied, or failed()).
  StepStatus step();
  /// Steps until Done; true when the whole displacement was applied (!failed()).
  bool run();

  bool done() const { return done_; }
  /// True when the driver gave up (the smallest fraction refused, or the budget spent).
  bool failed() const { return failed_; }
  /// Refusal::Exhausted when failed(), None otherwise.
  Refusal failure() const { return failed_ ? Refusal::Exhausted : Refusal::None; }
  /// Why the last refused attempt was refused (Inversion or Quality; None when none was).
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

  /// sigma_min of the deformation matrix of every element (by slot) in the last accepted state,
  /// relative to the stage start (1 at the start, and for deleted slots).
  const std::vector<double>& sigma_min() const { return sigma_min_; }
  /// The same for sigma_max (the strongest stretch).
  const std::vector<double>& sigma_max() const { return sigma_max_; }
  /// The smallest of sigma_min() over the live elements.
  double min_sigma() const { return min_sigma_; }

  /// The points at the stage start, by vertex.
  const std::vector<Point3>& start_positions() const { return start_; }
  /// The boundary rule of the stage (which vertex slides how).
  const typename Traits::ResolvedBoundaryMotion& resolved_motion() const { return resolved_; }
  /// What the scheme reported for the last attempt (the one that matches the scheme).
  const JacobiMotionReport& last_jacobi_report() const { return last_jacobi_; }
  const LinearMotionReport& last_linear_report() const { return last_linear_; }
  const MeshMotionOptions& options() const { return options_; }

private:
  struct Check {
    bool inverted = false;
    double min_sigma = 1.0;
    int worst_element = -1;  // element k of the offending (or smallest sigma) element
  };
  Check check_attempt();
  Check check_everywhere();  // check_attempt, its verdict reduced over the parts (with an exchange)
  void solve_interior();
  void update_scheme();
  void emit(Refusal refusal, double fraction, double s_try, const Check& check);
  const MotionTopology<dim>& topology() const;

  Mesh& mesh_;
  BoundaryMotion motion_;
  typename Traits::ResolvedBoundaryMotion resolved_;  // the boundary rule, applied once per stage
  MeshMotionOptions options_;
  OperationObserver* observer_;
  SubstepControl control_;

  std::unique_ptr<JacobiMotion<dim>> jacobi_;
  std::unique_ptr<LaplaceMotion<dim>> laplace_;
  std::unique_ptr<ElasticMotion<dim>> elastic_;

  std::vector<Point3> start_;                 // stage-start points, by vertex
  typename Traits::Shapes start_shapes_;      // the exact boundary shapes at the stage start
  std::vector<std::array<double, dim * dim>> reference_inverse_;  // T^{-1} of element k at the start
  std::vector<Point3> current_;               // the points of the last accepted state
  std::vector<Point3> candidate_;             // the points of the attempt
  std::vector<Point3> boundary_;              // d(s') of the attempt
  std::vector<Point3> displacement_;          // the attempt's displacement from current_
  std::vector<Point3> previous_;              // the previous attempt's displacement (the first guess)
  double previous_step_ = 0.0;                // its s' - s
  std::vector<double> sigma_min_, sigma_max_;                  // by slot, last accepted state
  std::vector<double> attempt_sigma_min_, attempt_sigma_max_;  // by element k, the attempt

  double reached_ = 0.0;
  double min_sigma_ = 1.0;
  std::size_t n_substeps_ = 0;
  std::size_t n_attempts_ = 0;
  bool done_ = false;
  bool failed_ = false;
  bool budget_spent_ = false;
  Refusal last_refusal_ = Refusal::None;
  JacobiMotionReport last_jacobi_;
  LinearMotionReport last_linear_;
};

}  // namespace evomesh
