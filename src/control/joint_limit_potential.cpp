#include "holotrack/control/joint_limit_potential.hpp"

#include <cmath>

namespace holotrack::control {
namespace {

// (theta_i - mid_i) / range_i, or 0 when the range is not a finite positive interval.
double normalised_offset(const model::JointLimits& limits, Eigen::Index i, double theta, double& range) {
  range = limits.position_upper[i] - limits.position_lower[i];
  if (!(std::isfinite(range) && range > 0.0)) return 0.0;
  const double mid = 0.5 * (limits.position_upper[i] + limits.position_lower[i]);
  return (theta - mid) / range;
}

}  // namespace

double joint_limit_potential(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  const auto n = theta.size();
  double sum = 0.0, range = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = normalised_offset(limits, i, theta[i], range);
    sum += x * x;
  }
  return -sum / (2.0 * static_cast<double>(n));  // Table 3.4
}

void joint_limit_potential_gradient(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                    Eigen::Ref<Eigen::VectorXd> gradient) {
  const auto n = theta.size();
  double range = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = normalised_offset(limits, i, theta[i], range);
    gradient[i] = x == 0.0 ? 0.0 : -x / (static_cast<double>(n) * range);
  }
}

}  // namespace holotrack::control
