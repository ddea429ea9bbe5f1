// The crack nucleation example (paper section 9, figures 14-15), driven by its physics: a bar under
// lateral tension with a small smooth depression in its upper surface. The stress makes material
// migrate along the surface away from the strain energy concentrated at the bottom of the dip
// (surface_diffusion.h: mu = w + gamma kappa, v_n = B mu_ss), the dip deepens, the concentration
// grows, and the defect evolves into a crack-like groove. "Static adaptation is driven by an error
// estimator formed by the strain energy while dynamic adaptation is needed to follow the development
// of the crack" (section 4).
//
// The bar (the defaults are the demo's, `evomesh demo crack-nucleation`)
//
//   (0,H) +-------------------\__/-------------------+ (L,H)   top, tag 4: free, moved by surface
//         |                   depression               |        diffusion; y = H - d exp(-((x - L/2)/W)^2)
//   left  |  <-- u.n = eps L/2     sigma      eps L/2 --> | right  tags 1, 2: rollers pulled apart
//  tag 1  |                                            | tag 2  (elasticity); walls that slide (mesh)
//   (0,0) +--------------------------------------------+ (L,0)   bottom, tag 3: roller u_y = 0
//
//   Plane strain, E, nu; the rollers give the far-field uniaxial stress sigma along x with the
//   strain eps = sigma (1 - nu^2) / E. In units where k_c = 2 (1 - nu^2) sigma^2 / (E gamma) = 1 and
//   B = gamma = 1: lengths in 1/k_c, times in 1/(B gamma k_c^4). The fastest linear mode has k =
//   3/4 and grows at 27/256 = 0.105. The dip of width W = 2 (W k_c = 2) has most of its spectrum
//   below k_c: after a first fill of 1.4% (t < 0.5: its components above k_c decay first) it grows,
//   raising shoulders and side lobes around it, and the stress concentration at its bottom turns the
//   growth into a finite-time sharpening (depth 0.1 -> 0.46 at t = 20, 0.91 at t = 21.57).
//   L = 32 and H = 8 keep the walls and the bottom far from it (e^(-3/4 H) = 0.0025).
//
// One time step (CrackNucleation::step)
//   1. The elastic solution on the current mesh is at hand (solve_elasticity, P2, direct solve):
//      the recovered strain energy density w at every vertex.
//   2. Surface step: the top's chain (boundary_chain), w on it, and Mullins steps
//      (surface_diffusion_step) combined by Richardson extrapolation: one step of dt and two of
//      dt / 2, the second of these with w solved again on a copy of the mesh whose surface vertices
//      stand at the half step (only they move: by less than max_step_ratio / 2 of their edges), and
//          X + d = 2 (X + d_1/2 + d_2/2) - (X + d_full).
//      The semi-implicit step is first order in time (its rate error is (a + b) / 2, surface_
//      diffusion.h: 6% in the depth at t = 20 with dt = 0.05 here); the combination is second order
//      and keeps the implicit step's damping of short waves (the amplification 2 / (1 + b/2)^2 -
//      1 / (1 + b) -> 0), at one more elasticity solve per step. dt is max_time_step (cut to end at
//      end_time), shortened (by 0.9 max_step_ratio / step_ratio, again if need be) until the largest
//      vertex move is below max_step_ratio of the vertex's shorter edge (the geometry of a step is
//      explicit, and the tip's edges shrink as it sharpens).
//   3. Sizes (static adaptation, paper eqs 1-4 with E = w): at a surface vertex the shape's size
//      min(surface_size, curvature_size / |kappa|) (curvature_size radians of turning per edge),
//      refined by eq (2) where w is high (the bottom of the groove) and never coarsened; in the bulk
//      far_size, refined by eq (2) where w is high (around the tip) and coarsened by eq (4) where it
//      is low (beside the groove, which shields the bulk); everywhere no more than a surface vertex's
//      size grown by (gradation - 1) per unit of Euclidean distance. The statistics of w are the
//      dual-area ones over the bar (common/adaptation.h). The result is the vertex field
//      "target_size" (MoveWithVertex), the rho source of the cycle (DensitySource::Field) with hmin =
//      min_size, hmax = 2 far_size and the gradation bound `gradation` along the edges. Sizes that
//      depend on the surface and w alone (not on the mesh's edge paths) leave a mesh that fits them
//      alone from one step to the next.
//   4. Motion (dynamic adaptation): the surface displacement per vertex goes into the vector field
//      "surface_motion" (write_chain_displacement); the top moves with it (TagMotion::from_field),
//      the side walls slide (their vertices follow the top corners along the walls, linearly in y;
//      TagMotion::from_field(...).slide()), the bottom is fixed; one DynamicCycle (move, coarsen,
//      swap, boundary, rho, enrich; common/dynamic_cycle.h, no settling rounds: the next step follows)
//      moves the interior and adapts the mesh to the new target_size. Its collapses may move the
//      boundary by at most surface_deviation, and its size marker is coarsen_size_factor (below).
//   5. Solve the elasticity on the new mesh (for the next step, and for the state's measures).
// Fields on the mesh, for the frames: "displacement" (u, from the last solve), "energy_density"
// (w), "target_size", "surface_motion".
//
// The measures of a state (measure_crack)
//   depth          the greatest distance of the surface below its far-field level H, the level of
//                  the undisturbed flat surface (the side lobes that the growing dip raises and
//                  lowers around it reach the walls in time: the ends are no reference)
//   tip            the deepest surface vertex; tip_curvature the discrete curvature there
//                  (chain_curvature: negative, the tip is concave), tip_radius = 1 / |tip_curvature|,
//                  tip_edge the mean length of the tip's two surface edges
//   densities      triangles per unit area (count over their area) of the triangles whose centroids
//                  lie within the initial width W of the tip (near) and farther than the bar height
//                  H from it (far); tip_density_ratio = near / far
//
// The stop rule (CrackStop)
//   the time reaches end_time; or the tip's radius of curvature falls below tip_resolution times
//   its local mesh size (tip_radius < tip_resolution * tip_edge): the curvature sizing keeps the tip
//   at about 13 edges per radius (curvature_size 0.15, halved by eq 2) until min_size binds, so this
//   fires once the groove is sharper than the mesh may resolve (radius ~ tip_resolution * min_size
//   = 0.02), where a crack has nucleated and a continuum surface model with a smooth surface stops
//   describing it; or max_steps steps; or a move the cycle could not make (MoveFailed: the mesh is
//   the last valid state).
#pragma once

#include "common/adaptation.h"
#include "common/operation_log.h"
#include "common/point.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/tri_mesh.h"
#include "physics/elasticity.h"
#include "physics/surface_diffusion.h"

#include <cstddef>
#include <vector>

namespace evomesh::physics {

struct CrackNucleationOptions {
  // The material and the load (plane strain).
  double young = 1.0;     // E
  double poisson = 0.3;   // nu
  double stress = 0.7412493166611012;  // far-field sigma along x: sqrt(E gamma / (2 (1 - nu^2))),
                                       // so that k_c = 2 (1 - nu^2) sigma^2 / (E gamma) = 1
  SurfaceDiffusionOptions diffusion;   // B = 1, gamma = 1, vertical walls
  // The bar and its depression.
  double length = 32.0;   // L
  double height = 8.0;    // H
  double depth = 0.1;     // d: the dip's initial depth (d k_c = 0.1)
  double width = 2.0;     // W: y = H - d exp(-((x - L/2) / W)^2) (W k_c = 2)
  // The sizes (edge lengths; header essay, step 3).
  double far_size = 2.0;        // the bulk's base length density (H / 4)
  double surface_size = 0.125;  // the top's base spacing (W / 16)
  double curvature_size = 0.15; // on the top, rho <= curvature_size / |kappa| (radians per edge)
  double min_size = 0.005;      // hmin
  double gradation = 1.3;       // hgrad: neighbouring edges differ by at most this factor
  double surface_deviation = 1e-4;  // a collapse may move the boundary by at most this (the
                                // cycle's collapse.hausdorff; the core's default, 1e-3 of the bar's
                                // diagonal and 10% of the new edge, would let each collapse on the
                                // groove move the surface by a sizeable part of its depth: noise that
                                // the instability then amplifies)
  double coarsen_size_factor = 0.7;  // the cycle's size marker (coarsening.size_factor): a triangle
                                // is too small when its longest edge is below this times rho. The
                                // core's 0.9 suits a cycle per body move; remeshed at every time
                                // step, the graded layer under the surface churned with it (measured:
                                // 4x the collapses and 6x the insertions of 0.7 per step, each a
                                // small change of w at the surface)
  AdaptationParameters energy;  // eqs 1-4 with E = w: lambda = mu = alpha = 1
  // The time steps and the stop rule.
  double max_time_step = 0.1;   // the surface step's length before the step-ratio reductions
  double max_step_ratio = 0.1;  // the largest surface vertex move over its shorter edge
  bool extrapolate = true;      // Richardson extrapolation of the surface step (second order in
                                // time, one more elasticity solve per step); false: one
                                // semi-implicit step (first order)
  double end_time = 60.0;       // stop at this time
  int max_steps = 5000;         // ... or after this many steps
  double tip_resolution = 4.0;  // ... or once tip_radius < tip_resolution * tip_edge
  // The dynamic cycle (the driver sets its rho, settle_rounds, max_elements and the collapses'
  // hausdorff and size_factor from the options above).
  DynamicCycleOptions<core2d::TriMesh> cycle;
  double max_elements = 2e5;    // the cycle's size guard

  /// k_c = 2 (1 - nu^2) sigma^2 / (E gamma).
  double critical_wavenumber() const;
  /// The far-field strain along x, sigma (1 - nu^2) / E.
  double strain() const;
};

/// The bar of the header with its depression (tags 1 left, 2 right, 3 bottom, 4 top; the SlabTag
/// numbers), meshed by the constrained Delaunay mesher at far_size with the top at surface_size.
core2d::TriMesh make_crack_bar(const CrackNucleationOptions& options);

/// The elasticity problem of the bar: the material, rollers on the sides pulled apart by eps L / 2
/// each, a roller on the bottom, the top free.
ElasticityOptions crack_elasticity(const CrackNucleationOptions& options);

/// Step 3 of the header: writes the vertex field "target_size" (added when missing, rule
/// MoveWithVertex) from the surface's shape, eqs 1-4 with E = solution.vertex_energy_density and the
/// Euclidean gradation from the surface. Returns its index.
int write_target_size(core2d::TriMesh& mesh, const ElasticSolution& solution, const CrackNucleationOptions& options);

/// Step 4's data: the chain's displacement at the top's vertices and, at the side walls' other
/// vertices, the top corner's vertical displacement scaled by y / y_corner, into the vector field
/// `name`. Returns its index.
int write_surface_motion(core2d::TriMesh& mesh, const std::vector<core2d::VertexHandle>& chain, const std::vector<Point3>& displacement,
                         const std::string& name);

/// The cycle's boundary motion: the top (tag 4) by the field `name`, the sides (1, 2) by it too,
/// sliding; the bottom fixed.
BoundaryMotion crack_motion(const std::string& name);

/// A surface move: the displacement of every chain vertex over one time step.
struct SurfaceMove {
  std::vector<Point3> displacement;
  bool valid = true;  // false: the half step's geometry would invert a triangle (shorten dt)
};

/// Step 2 with Richardson extrapolation (header essay): from the chain X with w = the solution's,
/// the full semi-implicit step `full` (length dt, already made) and two half steps, the second with
/// w solved on a copy of the mesh whose chain vertices stand at the half step:
///     X + d = 2 (X + d_1/2 + d_2/2) - (X + d_full).
SurfaceMove extrapolated_surface_step(const core2d::TriMesh& mesh, const std::vector<core2d::VertexHandle>& chain,
                                      const SurfaceDiffusionStep& full, const ElasticSolution& solution, double dt,
                                      const CrackNucleationOptions& options, const ElasticityOptions& elasticity);
/// max_i |displacement_i| / min(l_{i-1/2}, l_{i+1/2}) (SurfaceDiffusionStep::step_ratio of any move).
double surface_step_ratio(const std::vector<Point3>& chain, const std::vector<Point3>& displacement);
/// The solid's exact area change when the chain moves by `displacement` (polygon areas down the
/// end walls, as SurfaceDiffusionStep::area_change).
double chain_area_change(const std::vector<Point3>& chain, const std::vector<Point3>& displacement, const SurfaceDiffusionOptions& options);

/// The measures of a state (header essay).
struct CrackState {
  double time = 0.0;
  double depth = 0.0;          // below the far-field level
  double level = 0.0;          // the far-field level H
  Point3 tip{0, 0, 0};         // the deepest surface vertex
  double tip_curvature = 0.0;  // negative: concave
  double tip_radius = 0.0;     // 1 / |tip_curvature|
  double tip_edge = 0.0;       // the mean length of the tip's two surface edges
  double tip_energy_density = 0.0;  // w at the tip (0 when no solution was given)
  double max_energy_density = 0.0;  // the largest recovered w
  std::size_t elements = 0;
  std::size_t surface_vertices = 0;
  double near_density = 0.0;   // triangles per unit area within W of the tip
  double far_density = 0.0;    // ... farther than H from it
  double tip_density_ratio = 0.0;
};

/// Measures the mesh (the top's chain, the triangles around the tip); `solution` may be null.
CrackState measure_crack(const core2d::TriMesh& mesh, const CrackNucleationOptions& options, const ElasticSolution* solution);

/// Why the run stopped (Running while it goes on).
enum class CrackStop { Running, Time, TipResolution, Steps, MoveFailed };
const char* to_string(CrackStop stop);

/// What one time step did.
struct CrackStepRecord {
  int step = 0;               // 1-based
  double time_step = 0.0;     // dt taken
  int reductions = 0;         // times max_time_step was shortened for the step ratio
  double step_ratio = 0.0;    // of the surface step taken
  double area_change = 0.0;   // the surface step's exact area change (polygon)
  CycleRecord cycle;          // the dynamic cycle's counts and seconds
  double solve_seconds = 0.0;    // the solve on the new mesh (step 5)
  double surface_seconds = 0.0;  // step 2, with the half step's solve
  double cycle_seconds = 0.0;    // steps 3-4
  CrackState state;           // after the step
};

/// The resumable driver (STYLE rule 8): step() is one time step, run() the loop until the stop rule.
class CrackNucleation {
public:
  /// Builds the bar, solves, adapts it once to the initial sizes (a cycle with nothing moved) and
  /// solves again: the state at time 0. `observer` hears every elementary operation of the cycles,
  /// `listener` the end of every stage of every cycle (the initial one included).
  explicit CrackNucleation(const CrackNucleationOptions& options = {}, OperationObserver* observer = nullptr,
                           CycleListener<core2d::TriMesh>* listener = nullptr);
  /// The same from a given bar mesh (tags as make_crack_bar's).
  CrackNucleation(core2d::TriMesh mesh, const CrackNucleationOptions& options, OperationObserver* observer = nullptr,
                  CycleListener<core2d::TriMesh>* listener = nullptr);
  /// One time step (header essay); Done once stopped (stop() says why).
  StepStatus step();
  /// Steps until the stop rule.
  void run();

  const core2d::TriMesh& mesh() const { return mesh_; }
  const ElasticSolution& solution() const { return solution_; }
  const CrackState& initial() const { return initial_; }
  const CrackState& state() const { return state_; }
  const std::vector<CrackStepRecord>& records() const { return records_; }
  const CrackNucleationOptions& options() const { return options_; }
  CrackStop stop() const { return stop_; }
  bool done() const { return stop_ != CrackStop::Running; }
  double time() const { return state_.time; }

private:
  void solve();
  void record_fields();
  CrackStop stop_rule(int steps) const;
  DynamicCycleOptions<core2d::TriMesh> cycle_options(int settle_rounds) const;

  CrackNucleationOptions options_;
  OperationObserver* observer_;
  CycleListener<core2d::TriMesh>* listener_;
  core2d::TriMesh mesh_;
  ElasticityOptions elasticity_;
  ElasticSolution solution_;
  CrackState initial_, state_;
  std::vector<CrackStepRecord> records_;
  CrackStop stop_ = CrackStop::Running;
  double last_solve_seconds_ = 0.0;
};

}  // namespace evomesh::physics
