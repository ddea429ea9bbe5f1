// The measurements that validate the surface diffusion against its linear theory (physics/README.md):
// Mullins' decay of a stress-free cosine surface, and the Asaro-Tiller-Grinfeld growth and decay of a
// stressed one, coupled to the P2 elasticity. The physics tests and `evomesh validate
// surface-diffusion` call these same procedures, at their own sizes.
//
// What a rate is
//   The surface is y = H + A cos(k x) on [0, L] with k L = m pi: with the mirror walls at both ends
//   (surface_diffusion.h) a mirror-periodic cosine is an exact mode. Its amplitude after each step is
//   the cosine coefficient (2 / L) int (y - mean) cos(k x) dx of the chain (trapezoidal rule on the
//   chain's own x), and the rate is the least-squares slope of log |A(t)| over the steps: a growth
//   rate of the amplitude, negative for decay.
//
// Mullins (mullins_decay)
//   Only the polyline moves (w = 0, no mesh): L = pi, A k = 0.01, the time T = 0.5 / (B gamma k^4)
//   in `steps` equal steps. The analytic rate is -B gamma k^4.
//
// Asaro-Tiller-Grinfeld (atg_rate)
//   The slab [0, pi / k] x [0, 2 pi / k] (slab_mesh.h; at the depth 2 pi / k the perturbation has
//   decayed to e^(-2 pi) = 0.002: the finite thickness is negligible), top A cos(k x) with A k = 0.01,
//   rollers on the left and the bottom, a roller with the normal displacement eps L on the right:
//   the far-field strain eps = sigma (1 - nu^2) / E of the plane-strain uniaxial stress sigma. Each
//   step solves the elasticity, takes w at the surface vertices (the recovered vertex values), makes
//   one surface diffusion step and rebuilds the structured slab on the moved surface (it moves by
//   less than 1e-3 of A per step: the columns just follow it). The time step makes the scheme's
//   first-order error in the rate 0.1%: dt B k^3 (4 w0 + gamma k) = 0.002 (surface_diffusion.h).
//   The analytic rate is omega(k) = B k^3 (2 (1 - nu^2) sigma^2 / E - gamma k).
//
// The critical wavenumber (fitted_critical_wavenumber)
//   omega / (B k^3) = 4 w0 - gamma k is linear in k: the zero of the least-squares line through the
//   measured omega / (B k^3) is the measured k_c; analytic 2 (1 - nu^2) sigma^2 / (E gamma).
#pragma once

#include "common/point.h"
#include "io/json.h"
#include "physics/surface_diffusion.h"

#include <vector>

namespace evomesh::physics {

/// The cosine amplitude (2 / L) int_0^L (y - mean) cos(k x) dx of a chain spanning [x_0, x_N] = [0, L].
double cosine_amplitude(const std::vector<Point3>& chain, double k);
/// The least-squares slope of log |amplitude| against time (at least two samples).
double fitted_rate(const std::vector<double>& time, const std::vector<double>& amplitude);
/// The zero of the least-squares line through rate[i] / (B k[i]^3) against k[i] (at least two).
double fitted_critical_wavenumber(const std::vector<double>& k, const std::vector<double>& rate, double mobility);

struct MullinsDecayOptions {
  SurfaceDiffusionOptions diffusion;  // B, gamma (the walls stay vertical)
  int vertices = 96;   // N: the chain's edges on [0, pi]
  int steps = 200;     // equal steps to T = 0.5 / (B gamma k^4)
  double stretch = 0.0;  // > 0: uneven spacing x = L (t + stretch sin(2 pi t) / (2 pi)), as an
                         // adapted mesh would have (0.3: edges from 0.7 to 1.3 times the mean)
};

struct MullinsDecay {
  double rate = 0.0;        // measured growth rate of the amplitude (negative: decay)
  double analytic = 0.0;    // -B gamma k^4
  double area_drift = 0.0;  // |sum of the steps' area changes| over A L
};

/// Mullins' decay of y = 1 + A cos(k x) on [0, pi], A k = 0.01 (header essay). k: a whole number
/// (mirror-periodic on [0, pi]).
MullinsDecay mullins_decay(double k, const MullinsDecayOptions& options = {});

struct AtgOptions {
  double young = 1.0;    // E
  double poisson = 0.3;  // nu
  double k_c = 1.0;      // the stress is chosen for this critical wavenumber
  SurfaceDiffusionOptions diffusion;  // B, gamma
  int nx = 32;           // slab cells along x (half a wavelength)
  int ny = 24;           // slab cells along y (two wavelengths deep)
  double grading = 2.5;  // rows finer towards the surface (slab_mesh.h)
  int steps = 4;         // surface diffusion steps the rate is fitted over
  /// sigma such that k_c = 2 (1 - nu^2) sigma^2 / (E gamma).
  double stress() const;
};

/// The measured Asaro-Tiller-Grinfeld rate at wavenumber k (header essay).
double atg_rate(double k, const AtgOptions& options);

/// One wavenumber's measured and analytic rate.
struct RateRow {
  double k = 0.0;
  double measured = 0.0;
  double analytic = 0.0;
};

/// What `evomesh validate surface-diffusion` runs: the Mullins rows (sigma = 0, the same B and
/// gamma), the ATG rows and the fitted k_c.
struct SurfaceDiffusionValidationOptions {
  AtgOptions atg;                      // the material, B, gamma, the slab size, the steps
  std::vector<double> atg_ratios{0.5, 0.75, 1.25, 1.5};  // k / k_c of the ATG rows
  std::vector<double> mullins_k{1.0, 2.0, 3.0};          // the Mullins wavenumbers
  int mullins_vertices = 96;
  int mullins_steps = 200;
  /// The full run (about 10 s): slab 64 x 48, 6 steps, k / k_c = 0.25, 0.5, 0.75, 0.9, 1.1, 1.25,
  /// 1.5, 2; Mullins k = 1..4 with N = 256 and 800 steps.
  static SurfaceDiffusionValidationOptions full();
  /// The quick run (under 1 s): slab 32 x 24, 4 steps, k / k_c = 0.5, 0.75, 1.25, 1.5; Mullins k =
  /// 1, 2, 3 with N = 96 and 200 steps.
  static SurfaceDiffusionValidationOptions quick();
};

struct SurfaceDiffusionValidation {
  double mobility = 1.0, surface_energy = 1.0, young = 1.0, poisson = 0.3, stress = 0.0;
  std::vector<RateRow> mullins;
  std::vector<RateRow> atg;
  double k_c_measured = 0.0, k_c_analytic = 0.0;
};

SurfaceDiffusionValidation validate_surface_diffusion(const SurfaceDiffusionValidationOptions& options);

/// {"params": {"B", "gamma", "E", "nu", "sigma"}, "mullins": [{"k", "measured", "analytic"}, ...],
///  "atg": [...], "k_c": {"measured", "analytic"}}: the shape of `evomesh validate surface-diffusion --json`.
Json to_json(const SurfaceDiffusionValidation& validation);

}  // namespace evomesh::physics
