#include "holotrack/control/command_guard.hpp"

#include <algorithm>
#include <cmath>

namespace holotrack::control {
namespace {

struct Interval {
  double lower, upper;
};

Interval joint_box(const model::JointLimits& limits, Eigen::Index i, double theta, double period_s) {
  const double v = limits.velocity_max[i];
  if (!std::isfinite(theta)) return {0.0, 0.0};
  if (!(std::isfinite(period_s) && period_s > 0.0)) return {-v, v};
  const double lo = std::max(-v, (limits.position_lower[i] - theta) / period_s);
  const double hi = std::min(v, (limits.position_upper[i] - theta) / period_s);
  if (lo <= hi) return {lo, hi};
  // Outside the range (or a range narrower than one period can honour): move back as fast as allowed.
  if (theta > limits.position_upper[i]) return {std::max(-v, hi), std::max(-v, hi)};
  if (theta < limits.position_lower[i]) return {std::min(v, lo), std::min(v, lo)};
  return {0.0, 0.0};
}

}  // namespace

void command_box(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta, double period_s,
                 Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const Interval box = joint_box(limits, i, theta[i], period_s);
    lower[i] = box.lower;
    upper[i] = box.upper;
  }
}

bool guard_command(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta, double period_s,
                   Eigen::Ref<Eigen::VectorXd> u) {
  bool changed = false;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const Interval box = joint_box(limits, i, theta[i], period_s);
    const double original = u[i];
    u[i] = std::clamp(std::isfinite(original) ? original : 0.0, box.lower, box.upper);
    if (!(std::abs(u[i] - original) <= 1e-12)) changed = true;  // also true for NaN input
  }
  return changed;
}

}  // namespace holotrack::control
