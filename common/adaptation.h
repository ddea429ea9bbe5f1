// The dimension-free part of static adaptation (paper section 4, eqs 1-4), shared by
// core2d/static_adaptation.h (dual areas) and core3d/static_adaptation.h (dual volumes).
//
// With E's mean E_bar and standard deviation sigma over the mesh (sigma^2 = mean(E^2) - E_bar^2),
// both weighted by the vertices' dual measures (the barycentric dual: a third of each incident
// triangle's area in 2D, a quarter of each incident tetrahedron's volume in 3D, so the statistics are
// those of the field over the domain, not of the vertex count, which adaptation itself changes):
//   refinement, eqs (1)-(2):  e = (E - E_bar - lambda sigma) / sigma;
//                             rho_new = rho / (1 + alpha min(e, 1))   where E > E_bar + lambda sigma
//   coarsening, eqs (3)-(4):  e = (E_bar - mu sigma - E) / sigma;
//                             rho_new = rho (1 + alpha min(e, 1))     where E < E_bar - mu sigma
//   rho_new = rho elsewhere; sigma = 0 changes nothing.
// rho is reduced by at most 1/(1 + alpha) and increased by at most (1 + alpha).
#pragma once

#include <vector>

namespace evomesh {

struct ErrorStatistics {
  double mean = 0.0;   // E_bar, dual-measure weighted
  double sigma = 0.0;  // standard deviation, dual-measure weighted
};

struct AdaptationParameters {
  double lambda = 1.0;  // eq (1): refine where E > E_bar + lambda sigma
  double mu = 1.0;      // eq (3): coarsen where E < E_bar - mu sigma
  double alpha = 1.0;   // eqs (2), (4): rho changes by at most a factor 1 + alpha
};

/// The weighted mean and standard deviation of `values` with `weights` (same size; entries of
/// weight 0 count for nothing). Both 0 when the weights sum to 0.
ErrorStatistics weighted_statistics(const std::vector<double>& weights, const std::vector<double>& values);

/// Eqs (1)-(4) at one point: the new rho from the base rho and E.
double adapted_density(double base_rho, double error, const ErrorStatistics& stats, const AdaptationParameters& parameters);

}  // namespace evomesh
