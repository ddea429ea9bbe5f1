#include "common/motion_common.h"
#include "common/motion_exchange.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh {

const char* to_string(TagMotionKind kind) {
  switch (kind) {
    case TagMotionKind::Fixed: return "fixed";
    case TagMotionKind::Rigid: return "rigid";
    case TagMotionKind::Field: return "field";
    case TagMotionKind::Callback: return "callback";
  }
  return "?";
}

const char* to_string(MotionScheme scheme) {
  switch (scheme) {
    case MotionScheme::Jacobi: return "jacobi";
    case MotionScheme::Laplace: return "laplace";
    case MotionScheme::Elastic: return "elastic";
  }
  return "?";
}

const char* to_string(MotionLinearSolver solver) {
  switch (solver) {
    case MotionLinearSolver::Auto: return "auto";
    case MotionLinearSolver::SparseCholesky: return "sparse-cholesky";
    case MotionLinearSolver::ConjugateGradientIncompleteCholesky: return "cg-incomplete-cholesky";
    case MotionLinearSolver::ConjugateGradientDiagonal: return "cg-diagonal";
    case MotionLinearSolver::ConjugateGradientMultigrid: return "cg-multigrid";
  }
  return "?";
}

const char* to_string(JacobiSolver solver) {
  switch (solver) {
    case JacobiSolver::Auto: return "auto";
    case JacobiSolver::Sweeps: return "sweeps";
    case JacobiSolver::Multigrid: return "multigrid";
  }
  return "?";
}

MeshMotionOptions cycle_motion_options() {
  MeshMotionOptions options;
  options.budget_sigma = 0.15;
  return options;
}

SubstepControl::SubstepControl(const MeshMotionOptions& options)
    : limit_(options.sigma_min_limit),
      budget_(options.budget_sigma),
      max_halvings_(options.max_halvings),
      adaptive_(options.adaptive_steps),
      smallest_(std::ldexp(1.0, -options.max_halvings)) {
  EVOMESH_ASSERT_MSG(options.sigma_min_limit > 0.0, "sigma_min_limit must be positive");
  EVOMESH_ASSERT(options.max_halvings >= 0);
  EVOMESH_ASSERT_MSG(options.budget_sigma == 0.0 || options.budget_sigma > options.sigma_min_limit,
                     "budget_sigma is 0 or above sigma_min_limit");
}

void SubstepControl::accepted() {
  n_halvings_ = 0;
  fraction_ = adaptive_ ? std::min(1.0, 2.0 * fraction_) : 1.0;
}

bool SubstepControl::refused(bool inverted, double sigma_now, double sigma_try) {
  if (!adaptive_) {
    if (n_halvings_ >= max_halvings_) return false;
    ++n_halvings_;
    fraction_ *= 0.5;
    return true;
  }
  if (fraction_ <= smallest_) return false;
  double theta = 0.5;
  if (!inverted && sigma_try > 0.0 && sigma_now > limit_ && sigma_try < sigma_now) {
    const double target = limit_ + 0.25 * (sigma_now - limit_);
    theta = std::clamp((sigma_now - target) / (sigma_now - sigma_try), 1.0 / 16.0, 0.5);
  }
  ++n_halvings_;
  fraction_ = std::max(fraction_ * theta, smallest_);
  return true;
}

double lame_ratio(double poisson_ratio) {
  EVOMESH_ASSERT_MSG(poisson_ratio >= 0.0 && poisson_ratio < 0.5, "Poisson's ratio must be in [0, 0.5)");
  return 2.0 * poisson_ratio / (1.0 - 2.0 * poisson_ratio);  // eq (9) solved for lambda / mu
}

void diffusivity_from_measures(std::vector<double>& measure, MotionExchange* exchange) {
  double smallest_positive = std::numeric_limits<double>::infinity();
  for (double v : measure)
    if (v > 0.0) smallest_positive = std::min(smallest_positive, v);
  if (exchange) smallest_positive = exchange->min(smallest_positive);
  if (!std::isfinite(smallest_positive)) {  // no positive element at all: no scale to compare with
    std::fill(measure.begin(), measure.end(), 1.0);
    return;
  }
  const double floor = 0.01 * smallest_positive;
  double v_min = std::numeric_limits<double>::infinity(), v_max = 0.0;
  for (double& v : measure) {
    if (!(v > 0.0)) v = floor;
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  if (exchange) {
    v_min = exchange->min(v_min);
    v_max = exchange->max(v_max);
  }
  const double spread = v_max - v_min;
  for (double& v : measure) v = 1.0 + spread / v;  // eq (5)
}

}  // namespace evomesh
