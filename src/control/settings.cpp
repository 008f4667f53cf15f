#include "holotrack/control/settings.hpp"

#include <cmath>

#include "holotrack/error.hpp"

namespace holotrack::control {
namespace {

void require(bool ok, const std::string& source, const std::string& key, const std::string& expected, double got) {
  if (!ok) throw Error({source, 0, key}, "expected " + expected + ", got " + std::to_string(got));
}

bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

void KcSettings::validate(int task_rows, const std::string& source, const std::string& key) const {
  if (kp_per_s.size() != task_rows)
    throw Error({source, 0, key + ".kp_per_s"}, "expected " + std::to_string(task_rows) + " gains (one per task row), got " +
                                                    std::to_string(kp_per_s.size()));
  for (Eigen::Index i = 0; i < kp_per_s.size(); ++i)
    require(std::isfinite(kp_per_s[i]) && kp_per_s[i] > 0.0, source, key + ".kp_per_s", "gains > 0", kp_per_s[i]);
  require(std::isfinite(k_b), source, key + ".k_b", "a finite gain", k_b);
  require(std::isfinite(k_r), source, key + ".k_r", "a finite gain", k_r);
  require(finite_nonnegative(k_joint_limits), source, key + ".k_joint_limits", "a gain >= 0", k_joint_limits);
  require(pinv_tolerance > 0.0 && pinv_tolerance < 1.0, source, key + ".pinv_tolerance", "a value in (0, 1)", pinv_tolerance);
}

void QpSettings::validate(const std::string& source, const std::string& key) const {
  require(finite_nonnegative(k1_per_s), source, key + ".k1_per_s", "a gain >= 0", k1_per_s);
  require(finite_nonnegative(alpha_b), source, key + ".alpha_b", "a weight >= 0", alpha_b);
  require(finite_nonnegative(alpha_r), source, key + ".alpha_r", "a weight >= 0", alpha_r);
  require(std::isfinite(fd_delta_rad) && fd_delta_rad > 0.0, source, key + ".fd_delta_rad", "delta > 0", fd_delta_rad);
  require(std::isfinite(regularization) && regularization > 0.0, source, key + ".regularization", "a value > 0", regularization);
}

void SqpSettings::validate(const std::string& source, const std::string& key) const {
  require(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0, source, key + ".alpha", "alpha in [0, 1]", alpha);
  require(std::isfinite(epsilon_radps) && epsilon_radps > 0.0, source, key + ".epsilon_radps", "epsilon > 0", epsilon_radps);
  require(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0, source, key + ".tolerance", "a tolerance in (0, 1)", tolerance);
  require(max_iterations >= 1, source, key + ".max_iterations", "at least 1", max_iterations);
  require(finite_nonnegative(time_budget_us), source, key + ".time_budget_us", "a budget >= 0 us", time_budget_us);
  require(finite_nonnegative(smoothing_weight), source, key + ".smoothing_weight", "a weight >= 0", smoothing_weight);
  require(horizon >= 1 && horizon <= 50, source, key + ".horizon", "a horizon of 1 to 50 periods", horizon);
  require(std::isfinite(horizon_metric) && horizon_metric > 0.0, source, key + ".horizon_metric", "a metric > 0", horizon_metric);
  require(std::isfinite(tracking_gain_per_s) && tracking_gain_per_s >= 0.0, source, key + ".tracking_gain_per_s",
          "a gain >= 0 1/s", tracking_gain_per_s);
  require(std::isfinite(latency_s) && latency_s >= 0.0 && latency_s <= 1.0, source, key + ".latency_s", "a latency in [0, 1] s",
          latency_s);
  require(finite_nonnegative(objective.thesis), source, key + ".objective.thesis", "a weight >= 0", objective.thesis);
  require(finite_nonnegative(objective.tip_manipulability), source, key + ".objective.tip_manipulability", "a weight >= 0",
          objective.tip_manipulability);
  require(finite_nonnegative(objective.joint_limit_distance), source, key + ".objective.joint_limit_distance", "a weight >= 0",
          objective.joint_limit_distance);
  require(finite_nonnegative(objective.velocity_norm), source, key + ".objective.velocity_norm", "a weight >= 0",
          objective.velocity_norm);
  require(finite_nonnegative(objective.relative_manipulability), source, key + ".objective.relative_manipulability",
          "a weight >= 0", objective.relative_manipulability);
  const auto weight = [&](const char* name, double value) {
    require(finite_nonnegative(value), source, key + ".objective." + name, "a weight >= 0", value);
  };
  weight("min_semi_axis", objective.min_semi_axis);
  weight("inverse_condition", objective.inverse_condition);
  weight("polytope_volume", objective.polytope_volume);
  weight("extended_manipulability", objective.extended_manipulability);
  weight("null_space_manipulability", objective.null_space_manipulability);
  weight("avoidance", objective.avoidance);
  if (objective.null_space_manipulability > 0.0) {
    if (objective.failed_joints.empty())
      throw Error({source, 0, key + ".objective.failed_joints"},
                  "expected at least one failed joint for null_space_manipulability, got none");
    for (std::size_t i = 0; i < objective.failed_joints.size(); ++i) {
      const int j = objective.failed_joints[i];
      if (j < 0) throw Error({source, 0, key + ".objective.failed_joints"}, "expected joint indices >= 0, got " + std::to_string(j));
      for (std::size_t l = 0; l < i; ++l)
        if (objective.failed_joints[l] == j)
          throw Error({source, 0, key + ".objective.failed_joints"}, "expected distinct joints, got " + std::to_string(j) + " twice");
    }
  }
  if (objective.avoidance > 0.0) {
    if (objective.avoidance_link.empty())
      throw Error({source, 0, key + ".objective.avoidance_point"}, "expected the link of the avoidance point, got none");
    if (!objective.avoidance_offset_m.allFinite())
      throw Error({source, 0, key + ".objective.avoidance_point"}, "expected a finite offset of the avoidance point");
  }
}

}  // namespace holotrack::control
