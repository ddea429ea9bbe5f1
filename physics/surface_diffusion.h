// Mullins surface diffusion of an open boundary polyline driven by the strain energy: how the upper
// surface of the solid moves in the crack nucleation example (paper section 9: "this stress field
// causes material to migrate along the upper surface and away from the region of highest strain
// energy at the tip of the defect").
//
// The law
//   mu = w + gamma kappa            the surface chemical potential per unit volume: w the strain
//                                   energy density at the surface (elasticity.h), gamma the surface
//                                   energy, kappa the curvature, positive where the solid is convex;
//   v_n = B d^2 mu / ds^2           the outward normal velocity (Mullins 1957), B the mobility, s the
//                                   arc length: the surface flux -B dmu/ds carries matter from high
//                                   mu to low mu, and its divergence moves the surface.
// The enclosed area is conserved: int v_n ds = B [dmu/ds] = 0 with zero flux at the ends.
//
// The chain
//   X_0 .. X_N, the surface vertices in the order of the boundary halfedges (the solid on the right,
//   the outward normal on the left of travel: the upper surface of a slab runs from x = 0 to x = L).
//   Both ends lie on mirror walls (the rollers of the slab's sides): the surface continues as its
//   mirror image beyond them, so the slope there is zero (the surface meets the wall at a right
//   angle), the flux through the wall is zero and the end vertex moves along the wall. The mirror at
//   X_0 reflects across the line through X_0 along `start_wall` (a unit vector along the wall), and
//   the ghost vertex X_-1 = X_0 + R (X_1 - X_0), R v = 2 (v . w) w - v; likewise at X_N. A mirror-
//   periodic cosine h = A cos(k x) with k L = m pi is then an exact mode of the problem.
//
// The discretisation (vertices i = 0..N; i +- 1/2 the edges; ghosts at the ends)
//   edge lengths   l_{i+1/2} = |X_{i+1} - X_i|
//   normal         N_i = J (X_{i+1} - X_{i-1}) / 2 (J the quarter turn counter-clockwise),
//                  n_i = N_i / |N_i|, the dual length m_i = |N_i| (half of it at an end vertex: half
//                  of its mirrored cell is the domain's). N_i is the first variation of the solid's
//                  area with X_i, so sum_i m_i d_i is the area swept by normal displacements d_i n_i
//                  to first order.
//   curvature      kappa_i = -2 (X_i - X_{i-1}) x (X_{i+1} - X_i) / (l_- l_+ |X_{i+1} - X_{i-1}|),
//                  Menger's: the inverse radius of the circle through the three points, exact on a
//                  circle whatever the spacing (the same circle as TriMesh::curve_normal).
//   d^2/ds^2       D2 = M^-1 S: (S f)_i = (f_{i+1} - f_i) / l_{i+1/2} - (f_i - f_{i-1}) / l_{i-1/2},
//                  the end fluxes zero; M = diag(m_i); S is symmetric, negative semi-definite, and
//                  1^T S = 0 (conservation).
//   time step      semi-implicit: the curvature after the step is linearised, kappa(X + d n) ~
//                  kappa - D2 d (the leading part of its first variation -d_ss - kappa^2 d), and taken
//                  implicitly; w and the rest of the curvature explicitly:
//                      d = dt B D2 (w^n + gamma (kappa^n - D2 d)),   i.e.
//                      (M + dt B gamma S M^-1 S) d = dt B S (w^n + gamma kappa^n),
//                  a symmetric positive definite pentadiagonal system (S M^-1 S = S^T M^-1 S >= 0),
//                  solved by sparse LDLT. The vertices move by d_i n_i.
//   conservation   1^T (M + dt B gamma S M^-1 S) = 1^T M, so sum_i m_i d_i = dt B 1^T S mu = 0: the
//                  area swept vanishes to first order in d; what remains is the O(d^2 kappa) of moving
//                  a polygon's vertices along their normals (measured: physics/README.md).
//
// The time step
//   For a mode h = A cos(k x) of a flat surface under uniform stress (linear theory, w = w0 -
//   4 k w0 h: physics/README.md), one step multiplies A by
//       g(k) = (1 + a) / (1 + b),   a = dt B 4 w0 k^3 (explicit),  b = dt B gamma k^4 (implicit).
//   Every mode above k_c = 4 w0 / gamma decays, whatever dt (the fourth-order term is implicit): no
//   stability limit from the mesh spacing, where explicit Euler needs dt < h^4 / (8 B gamma). The
//   curvature's omitted -kappa^2 d is explicit but harmless for the same reason: on a resolved
//   surface the short modes that an explicit term could destabilise have k >> kappa, where the
//   implicit gamma k^4 dominates the explicit gamma k^2 kappa^2.
//   Accuracy: log g = (a - b)(1 - (a + b) / 2 + ...), so the rate of a mode is off by the relative
//   (a + b) / 2, the SUM of its two parts (near k_c they cancel in the rate but not in the error):
//       dt B k^3 (4 w0 + gamma k) <= 2 eps   for a relative error eps at wavenumber k;
//   the physics tests take 0.002 (eps = 0.1%). The geometry (normals, lengths, kappa^n) is explicit
//   too: SurfaceDiffusionStep::step_ratio = max_i |d_i| / min(l_{i-1/2}, l_{i+1/2}) is the caller's
//   check. Measured on a deep Gaussian groove (slopes up to 2.6, tests/physics): at 100 times the
//   explicit limit (step ratio 0.44) its depth is within 0.14% of a 10-times run and its area kept
//   to 0.05%; at 1000 times (step ratio 9) still stable, depth within 1.3%, area 0.4%. Keep the
//   ratio below ~0.2 where the area matters (its error grows with the ratio).
#pragma once

#include "common/point.h"
#include "core2d/tri_mesh.h"

#include <string>
#include <vector>

namespace evomesh::physics {

struct SurfaceDiffusionOptions {
  double mobility = 1.0;        // B (> 0)
  double surface_energy = 1.0;  // gamma (>= 0)
  Point3 start_wall{0, 1, 0};   // the mirror wall at the chain's first vertex: a unit vector along it,
                                // pointing out of the solid (a slab's vertical sides: (0, 1))
  Point3 end_wall{0, 1, 0};     // the same at the last vertex
};

/// One step of the header's scheme: the state it started from and the move it makes.
struct SurfaceDiffusionStep {
  std::vector<Point3> normal;               // n_i, the unit outward normal (along the wall at the ends)
  std::vector<double> dual_length;          // m_i
  std::vector<double> curvature;            // kappa^n_i
  std::vector<double> chemical_potential;   // mu^n_i = w_i + gamma kappa^n_i
  std::vector<double> normal_displacement;  // d_i
  std::vector<Point3> displacement;         // d_i n_i: where each chain vertex moves
  double area_change = 0.0;   // the solid's exact area after minus before (polygon area)
  double step_ratio = 0.0;    // max_i |d_i| / min(l_{i-1/2}, l_{i+1/2})
};

/// The discrete curvature kappa_i of the header at every chain vertex (mirror ghosts at the ends).
/// Precondition: chain.size() >= 2, no two consecutive vertices equal.
std::vector<double> chain_curvature(const std::vector<Point3>& chain, const SurfaceDiffusionOptions& options);

/// One semi-implicit step of length dt from the chain `chain` with the strain energy density
/// energy_density[i] at X_i (zero for pure Mullins diffusion). The chain itself is not moved: add
/// step.displacement to it, or hand it to the mesh (write_chain_displacement and a Field motion).
/// Preconditions: chain.size() >= 2 and == energy_density.size(), dt >= 0, B > 0, gamma >= 0.
SurfaceDiffusionStep surface_diffusion_step(const std::vector<Point3>& chain, const std::vector<double>& energy_density,
                                            double dt, const SurfaceDiffusionOptions& options);

/// The chain of boundary vertices of the edges tagged `tag`, in the order of the boundary halfedges
/// (the outward normal on the left: a slab's top from x = 0 to x = L), ends included. Empty when
/// those edges are not one open chain (none, a closed loop, several pieces): a refusal, not an error.
std::vector<core2d::VertexHandle> boundary_chain(const core2d::TriMesh& mesh, int tag);
/// The positions of those vertices.
std::vector<Point3> chain_points(const core2d::TriMesh& mesh, const std::vector<core2d::VertexHandle>& chain);
/// The recovered strain energy density (ElasticSolution::vertex_energy_density) at the chain's vertices.
std::vector<double> chain_values(const std::vector<double>& per_vertex, const std::vector<core2d::VertexHandle>& chain);

/// Writes displacement[i] at chain[i] into the vector vertex field `name` (added with 2 components
/// and rule Recompute when the mesh has none) and zero at every other vertex: the data of a
/// TagMotion::from_field(name) for the surface's tag in the dynamic cycle. Returns the field index.
int write_chain_displacement(core2d::TriMesh& mesh, const std::vector<core2d::VertexHandle>& chain,
                             const std::vector<Point3>& displacement, const std::string& name);

/// Linear stability of a flat surface under the plane-strain uniaxial stress `stress` along it
/// (Asaro-Tiller, Grinfeld): h = A cos(k x) grows at omega(k) = B k^3 (2 (1 - nu^2) sigma^2 / E -
/// gamma k) (Mullins' decay -B gamma k^4 without stress).
double linear_growth_rate(double k, const SurfaceDiffusionOptions& options, double young, double poisson, double stress);
/// Where that rate vanishes: k_c = 2 (1 - nu^2) sigma^2 / (E gamma).
double critical_wavenumber(const SurfaceDiffusionOptions& options, double young, double poisson, double stress);

}  // namespace evomesh::physics
