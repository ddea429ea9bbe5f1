#include "common/adaptation.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace evomesh {

ErrorStatistics weighted_statistics(const std::vector<double>& weights, const std::vector<double>& values) {
  EVOMESH_ASSERT(weights.size() == values.size());
  double total = 0, sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] == 0.0) continue;
    total += weights[i];
    sum += weights[i] * values[i];
    sum2 += weights[i] * values[i] * values[i];
  }
  ErrorStatistics s;
  if (!(total > 0)) return s;
  s.mean = sum / total;
  s.sigma = std::sqrt(std::max(0.0, sum2 / total - s.mean * s.mean));  // the paper's sigma^2 = mean(E^2) - E_bar^2
  return s;
}

double adapted_density(double base_rho, double error, const ErrorStatistics& stats, const AdaptationParameters& p) {
  const double sigma = stats.sigma;
  if (!(sigma > 0)) return base_rho;  // a uniform estimator: nothing to adapt to
  if (error > stats.mean + p.lambda * sigma) {
    const double e = (error - stats.mean - p.lambda * sigma) / sigma;  // eq (1)
    return base_rho / (1.0 + p.alpha * std::min(e, 1.0));              // eq (2)
  }
  if (error < stats.mean - p.mu * sigma) {
    const double e = (stats.mean - p.mu * sigma - error) / sigma;  // eq (3)
    return base_rho * (1.0 + p.alpha * std::min(e, 1.0));          // eq (4)
  }
  return base_rho;
}

}  // namespace evomesh
