// The dimension-free vocabulary of mesh movement (paper sections 6 and 8), shared by the planar and
// the tetrahedral movement stages: the kinds of boundary motion, the schemes and their options, the
// linear solver choice and its report, eq (5)'s diffusivity from element measures and eq (9)'s Lamé
// ratio. One options struct drives both dimensions; the essays are in core2d/mesh_motion.h and
// core3d/mesh_motion.h (the stage), core2d/jacobi_motion.h, laplace_motion.h, elastic_motion.h (the
// schemes) and their core3d counterparts. core2d and core3d name every type here through `using`.
#pragma once

#include <cstddef>
#include <vector>

namespace evomesh {

class MotionExchange;  // common/motion_exchange.h

/// How the vertices of one boundary tag move (core2d/boundary_motion.h, core3d/boundary_motion.h).
enum class TagMotionKind { Fixed, Rigid, Field, Callback };

const char* to_string(TagMotionKind kind);

enum class MotionScheme {
  Jacobi,   // eqs (10)-(11): cheap, limited deformation; the paper's choice inside the dynamic cycle
  Laplace,  // eq (5), P1: exact for linear displacements (tau = 1), components independent
  Elastic,  // eqs (6)-(9), P1 (plane strain in 2D): components coupled, the most robust and expensive
};

const char* to_string(MotionScheme scheme);

/// The sparse linear solver of the Laplace and elastic schemes (core2d/laplace_motion.h and
/// core3d/laplace_motion.h have the measurements behind the defaults).
enum class MotionLinearSolver {
  Auto,                                 // 2D: SparseCholesky (Laplace above 1e5 unknowns:
                                        // ConjugateGradientMultigrid); 3D: ConjugateGradientIncompleteCholesky
                                        // (the fastest measured in each: 3D Cholesky fills in far more)
  SparseCholesky,                       // SimplicialLDLT, AMD ordering, analysed once per stage
  ConjugateGradientIncompleteCholesky,  // CG with Eigen's IncompleteCholesky, warm-started
  ConjugateGradientDiagonal,            // CG with the diagonal preconditioner, warm-started
  ConjugateGradientMultigrid,           // CG with a smoothed-aggregation V-cycle (common/multigrid.h),
                                        // set up once per geometry, warm-started
};

const char* to_string(MotionLinearSolver solver);

/// How the Jacobi scheme reaches the fixed point of eq (11) (the essay in common/jacobi_motion.h).
enum class JacobiSolver {
  Auto,       // Sweeps up to kJacobiSweepsLimit unknowns, Multigrid above (where capped sweeps reach
              // only a band around the moving boundary and the move takes many rounds: W4)
  Sweeps,     // eq (11) itself, capped at max_sweeps: one edge per sweep, so a solve reaches about
              // sqrt(max_sweeps) rings around the moving boundary (the paper's scheme)
  Multigrid,  // the same fixed point, eq (10) = 0 at every interior vertex, as the linear system
              // S_0 phi_0 - sum_k sigma_0k phi_k = 0 solved by CG with the smoothed-aggregation
              // V-cycle (common/multigrid.h): the whole mesh in one solve of about ten iterations
};

const char* to_string(JacobiSolver solver);

/// Interior vertices up to which JacobiSolver::Auto sweeps (2e5 triangles, 1e5 tetrahedra).
inline constexpr std::size_t kJacobiSweepsLimit = 100000;
/// What Auto means for a system of n_unknowns interior vertices.
JacobiSolver resolved_jacobi_solver(JacobiSolver solver, std::size_t n_unknowns);

struct JacobiMotionOptions {
  JacobiSolver solver = JacobiSolver::Auto;
  double relaxation = 1.0;          // eps of eq (11), in (0, 1]: see core2d/jacobi_motion.h for the choice
  double tolerance = 1e-6;          // stop when the residual is <= this times the largest boundary
                                    // displacement component (relative; a length when scaled)
  int max_sweeps = 500;             // sweep cap (>= 1): bounds the cost and the reach of the movement
  bool variable_diffusivity = true; // tau of eq (5) in sigma_0k; false: tau = 1
  double cg_tolerance = 1e-8;       // Multigrid: CG's relative residual (max_sweeps caps its iterations)
  double active_drop = 1e-2;        // in [0, 1/3]: the band of swept rings stops where the updates stay
                                    // below this times the stopping threshold (common/jacobi_sweeps.h); 0
                                    // makes the banded sweeps bit-identical to full sweeps of eq (11)
};

struct JacobiMotionReport {
  int sweeps = 0;          // sweeps done (0 when the boundary displacement is zero: u = 0 inside)
  double residual = 0.0;   // the residual (eq 10, absolute) of the iterate the last sweep started from
  double scale = 0.0;      // the largest boundary displacement component (the tolerance's unit)
  bool converged = true;   // false when max_sweeps was reached before the tolerance
  std::size_t evaluations = 0;  // vertex updates computed over all sweeps (full sweeps: sweeps x unknowns)
  int cg_iterations = 0;   // Multigrid: CG iterations, summed over the components (sweeps stays 0)
};

struct LaplaceMotionOptions {
  bool variable_diffusivity = true;  // tau of eq (5); false: tau = 1 (plain Laplace, exact for linear u)
  int iterations = 1;                // K >= 1 solves, tau recomputed on the moved mesh (section 6's iteration)
  MotionLinearSolver solver = MotionLinearSolver::Auto;  // see MotionLinearSolver
  double tolerance = 1e-10;          // CG: relative residual (a displacement needs no more)
  int max_iterations = 0;            // CG: iteration cap; 0 means Eigen's default (twice the unknowns)
};

struct ElasticMotionOptions {
  double poisson_ratio = 0.3;        // nu of eq (9), in [0, 0.5): lambda / mu = 2 nu / (1 - 2 nu)
  bool variable_diffusivity = true;  // lambda and mu multiplied per element by tau of eq (5); false: constant
  MotionLinearSolver solver = MotionLinearSolver::Auto;  // see MotionLinearSolver
  double tolerance = 1e-10;          // CG: relative residual
  int max_iterations = 0;            // CG: iteration cap; 0 means Eigen's default (twice the unknowns)
};

/// lambda / mu for Poisson's ratio nu, from eq (9): 2 nu / (1 - 2 nu). Precondition: 0 <= nu < 0.5.
double lame_ratio(double poisson_ratio);

/// What one Laplace or elastic solve did.
struct LinearMotionReport {
  std::size_t n_unknowns = 0;        // scalar unknowns (1 per interior vertex for Laplace, d for elasticity)
  MotionLinearSolver solver = MotionLinearSolver::Auto;  // the solver used
  int iterations = 0;                // solves done (the K of LaplaceMotionOptions::iterations)
  int cg_iterations = 0;             // CG iterations of the last solve (0 for the direct solver)
  double residual = 0.0;             // largest |b - K x| / |b| of the last solve's components
  bool converged = true;             // false when CG hit its cap or a factorisation failed
};

/// The options of the movement stage (MeshMover in core2d/mesh_motion.h and core3d/mesh_motion.h).
struct MeshMotionOptions {
  MotionScheme scheme = MotionScheme::Jacobi;  // section 6: "the preferred mesh movement method for use
                                               // in the dynamic adaptation procedure"
  JacobiMotionOptions jacobi;                  // used when scheme == Jacobi
  LaplaceMotionOptions laplace;                // used when scheme == Laplace
  ElasticMotionOptions elastic;                // used when scheme == Elastic
  double sigma_min_limit = 0.1;  // section 8: refuse a sub-step where some sigma_min(A) < this (> 0)
  int max_halvings = 10;         // consecutive halvings before giving up: the smallest fraction tried
                                 // is 2^-10 of the remaining displacement
  bool move_curves = true;       // the exact shapes of rigidly moving tags follow each accepted sub-step
                                 // (2D: the curves of TriMesh::curves(); 3D: TetMesh::surface(tag))
  bool adaptive_steps = true;    // the step control of SubstepControl; false: halve on refusal, try all
                                 // the rest after each accepted sub-step (the simplest control)
  double budget_sigma = 0.0;     // > sigma_min_limit: the stage also stops (Exhausted) once an accepted
                                 // state's smallest sigma_min is below this, its deformation budget
                                 // spent (the dynamic cycle's default: coarsening repairs, the next
                                 // round moves on); 0: move until the halvings run out
  MotionExchange* exchange = nullptr;  // not null: the mesh is one part of a distributed mesh
                                 // (common/motion_exchange.h, not owned): the stage is collective, the
                                 // scheme the Jacobi edge scheme's sweeps (the others are serial)
};

/// The movement options of the dynamic cycles (core2d/dynamic_cycle.h, core3d/dynamic_cycle.h): the
/// defaults with budget_sigma = 0.15, so that a round stops once the mesh has used most of what the
/// monitor allows instead of creeping towards the limit in ever smaller sub-steps.
MeshMotionOptions cycle_motion_options();

/// The sub-step control of the movement stage (the essay in core2d/mesh_motion.h): the fraction f of
/// the remaining displacement the next attempt tries, and the deformation budget. Asserts the
/// options' limits (sigma_min_limit > 0, max_halvings >= 0, budget_sigma 0 or above the limit).
///  accepted:   f <- min(1, 2 f)                    (simplest control: f <- 1)
///  refused:    f <- f theta, theta = 1/2 after an inversion; after a Quality refusal the secant of
///              sigma_min along the step, aimed at the limit plus a quarter of the margin left:
///                 theta = (sigma_now - target) / (sigma_now - sigma_try),  clamped to [1/16, 1/2],
///                 target = limit + (sigma_now - limit) / 4
///              never below 2^-max_halvings; a refusal AT that smallest fraction exhausts the stage.
///  (simplest control: f <- f / 2, exhausted after max_halvings consecutive halvings)
class SubstepControl {
public:
  explicit SubstepControl(const MeshMotionOptions& options);
  double fraction() const { return fraction_; }
  int n_halvings() const { return n_halvings_; }  // consecutive refusals now
  /// An accepted attempt.
  void accepted();
  /// A refused attempt; sigma_now is the smallest sigma_min of the accepted state, sigma_try the
  /// attempt's (0 when inverted). Returns false when the stage is exhausted (no attempt follows).
  bool refused(bool inverted, double sigma_now, double sigma_try);
  /// True when budget_sigma is set and an accepted state's smallest sigma_min is below it.
  bool over_budget(double sigma_now) const { return budget_ > 0.0 && sigma_now < budget_; }

private:
  double limit_;
  double budget_;
  int max_halvings_;
  bool adaptive_;
  double smallest_;
  double fraction_ = 1.0;
  int n_halvings_ = 0;
};

/// eq (5) from the element measures (areas in 2D, volumes in 3D): `measure` holds V per element on
/// entry and tau = 1 + (V_max - V_min) / V on exit. An element whose measure is not positive (an
/// element inverted by a previous solve of the iterated Laplace scheme) is given a hundredth of the
/// smallest positive measure first, which makes it the stiffest; with no positive measure at all
/// every tau is 1. With an exchange (a part of a distributed mesh) V_min, V_max and the smallest
/// positive measure are the whole mesh's (collective).
void diffusivity_from_measures(std::vector<double>& measure, MotionExchange* exchange = nullptr);

}  // namespace evomesh
