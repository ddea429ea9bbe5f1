// The Schäfer-Turek benchmarks "flow around a cylinder" (Schäfer & Turek 1996, in Flow Simulation
// with High-Performance Computers II, Notes on Numerical Fluid Mechanics 52): the validation of
// navier_stokes.h and the flow of the vortex shedding example (paper section 4).
//
// The case
//  - Domain: the built-in `cylinder-channel` (core2d/planar_domain.h): the channel [0, 2.2] x
//    [0, H], H = 0.41, with a cylinder of diameter D = 0.1 centred at (0.2, 0.2); tags 1 inflow,
//    2 outflow, 3 walls, 4 body (the cylinder is an exact Circle curve).
//  - Fluid: density 1, nu = 1e-3.
//  - Conditions: the parabolic inflow U(0, y) = 4 U_m y (H - y) / H^2, no-slip on the walls and the
//    cylinder, do-nothing on the outflow (the gradient form's natural condition, navier_stokes.h).
//  - 2D-1: U_m = 0.3, steady, Re = U_mean D / nu = 20 (U_mean = 2 U_m / 3 = 0.2).
//    2D-2: U_m = 1.5, Re = 100, periodic vortex shedding.
//  - Measures: c_D = 2 F_D / (U_mean^2 D), c_L = 2 F_L / (U_mean^2 D) (the force on the body by the
//    volume formulation of navier_stokes.h) and Delta p = p(0.15, 0.2) - p(0.25, 0.2), the pressures
//    at the front and back of the cylinder. For 2D-2 also the Strouhal number St = D f / U_mean, f
//    the shedding frequency (the lift's).
//  - Reference intervals (the paper's table of the benchmark's participants, "lower and upper
//    bound"): 2D-1 c_D in [5.57, 5.59], c_L in [0.0104, 0.0110], Delta p in [0.1172, 0.1176];
//    2D-2 c_D,max in [3.22, 3.24], c_L,max in [0.99, 1.01], St in [0.295, 0.305], Delta p (at the
//    start of a lift period plus half a period) in [2.46, 2.50].
//
// The meshes: the project's Delaunay mesher (core2d/delaunay_mesher.h) with a finer spacing on the
// cylinder than on the channel's sides, and rho from the boundary (MesherOptions::rho_from_boundary:
// the Laplace interpolation of the boundary spacings, section 3), so the cells grow smoothly from the
// cylinder to the channel's size. The wake behind the cylinder is refined further, when asked, by a
// size field (SchaeferTurekMeshOptions::wake_size).
#pragma once

#include "core2d/tri_mesh.h"
#include "physics/navier_stokes.h"

#include <vector>

namespace evomesh::physics {

constexpr double kChannelHeight = 0.41;
constexpr double kCylinderDiameter = 0.1;
constexpr int kInflowTag = 1, kOutflowTag = 2, kWallTag = 3, kBodyTag = 4;

struct SchaeferTurekMeshOptions {
  double size = 0.04;           // target edge length of the channel's sides and far field
  double cylinder_size = 0.01;  // spacing on the cylinder (the graded mesh grows from it)
  bool graded = true;           // rho from the boundary spacings (Laplace); false: rho = size
  double wake_size = 0.0;       // > 0: no edge longer than this in the near wake (box behind the
                                // cylinder, x in [0.1, 1.0], y in [0.1, 0.31]) by a second
                                // enrichment with rho = min(rho, wake_size) there
};

/// The mesh of the `cylinder-channel` domain (essay).
core2d::TriMesh make_schaefer_turek_mesh(const SchaeferTurekMeshOptions& options = {});

/// The inflow profile 4 U_m y (H - y) / H^2 along x.
Point3 schaefer_turek_inflow(const Point3& x, double max_inflow);

/// The solver's options for the benchmark with the maximal inflow velocity U_m (0.3 for 2D-1, 1.5
/// for 2D-2), nu = 1e-3.
NavierStokesOptions schaefer_turek_options(double max_inflow);

struct SchaeferTurekMeasures {
  double drag = 0.0, lift = 0.0;  // the force on the body
  double drag_coefficient = 0.0;  // c_D
  double lift_coefficient = 0.0;  // c_L
  double pressure_difference = 0.0;  // Delta p = p(0.15, 0.2) - p(0.25, 0.2)
};

/// The measures of the solver's current state, for the inflow maximum U_m.
SchaeferTurekMeasures measure_schaefer_turek(const NavierStokes& solver, double max_inflow);

/// 2D-2: the periodic state's measures from a time series of (t, c_D, c_L, Delta p). The local
/// maxima are refined by the parabola through the three samples around them; the lift's maximum of
/// each oscillation is the largest between two upward crossings of its mean (a hysteresis of a
/// quarter of the amplitude: the small jumps of the forces at an adaptation are no oscillation);
/// the period is the
/// mean distance of the last `periods` + 1 lift maxima, c_L,max the last maximum's value, c_D,max
/// the largest drag maximum between the last two lift maxima, Delta p interpolated half a period
/// after the second last lift maximum.
struct SheddingSample {
  double time = 0.0, drag_coefficient = 0.0, lift_coefficient = 0.0, pressure_difference = 0.0;
};
struct SheddingMeasures {
  bool periodic = false;             // at least periods + 1 lift maxima were found
  double period = 0.0;               // the mean distance of the last lift maxima
  double strouhal = 0.0;             // D / (period U_mean)
  double max_drag_coefficient = 0.0, max_lift_coefficient = 0.0;  // over the last period
  double pressure_difference = 0.0;  // at the last period's start (a lift maximum) plus half a period
  double drift = 0.0;                // relative change of the last two lift maxima
};
SheddingMeasures measure_shedding(const std::vector<SheddingSample>& samples, double max_inflow, int periods = 2);

}  // namespace evomesh::physics
