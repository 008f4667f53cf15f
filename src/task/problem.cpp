#include "holotrack/task/problem.hpp"

#include <cmath>

#include "holotrack/error.hpp"

namespace holotrack::task {

int TrackingProblem::constraint_rows() const {
  int m = 0;
  for (const auto& c : constraints) m += c.rows();
  return m;
}

void TrackingProblem::validate(const std::string& source) const {
  if (!robot) throw Error({source, 0, "model"}, "no robot");
  if (!trajectory) throw Error({source, 0, "trajectory"}, "no trajectory");
  if (!std::isfinite(period_s) || !(period_s > 0.0))
    throw Error({source, 0, "period_s"}, "expected a sampling period T > 0 s, got " + std::to_string(period_s));
  if (orientation_rpy && position_only)
    throw Error({source, 0, "orientation"}, "a desired orientation needs the full-pose task (position_only: false)");
  for (const auto& c : constraints) task::validate(c, position_only, source);
  obstacles.validate(source);
  if (constraint_rows() >= dof())
    throw Error({source, 0, "constraints"}, "expected fewer constraint rows than joints, got " +
                                                std::to_string(constraint_rows()) + " for " + std::to_string(dof()));
  for (int i = 0; i < dof(); ++i)
    if (!std::isfinite(robot->limits().velocity_max[i]))
      throw Error({source, 0, "limits.velocity_max[" + std::to_string(i + 1) + "]"},
                  "expected a finite velocity limit for joint '" + robot->joint(i).name + "' (the URDF gives none)");
}

}  // namespace holotrack::task
