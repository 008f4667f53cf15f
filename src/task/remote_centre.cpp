#include "holotrack/task/remote_centre.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "holotrack/task/problem_rules.hpp"

namespace holotrack::task {

Eigen::Vector3d RemoteCentre::axis_in_frame() const {
  return (shaft_end.offset_in_frame_m - shaft_start.offset_in_frame_m).normalized();
}

Eigen::Vector3d RemoteCentre::normal_in_frame(int i) const {
  const Eigen::Vector3d s = axis_in_frame();
  const Eigen::Vector3d n1 = s.unitOrthogonal();
  return i == 0 ? n1 : Eigen::Vector3d(s.cross(n1));
}

std::optional<RuleProblem> shaft_problem(const RemoteCentre& rcm) {
  if (rcm.shaft_start.frame != rcm.shaft_end.frame)
    return RuleProblem{{{"shaft_end"}},
                       "expected both shaft points on one link (a rigid tool), got frames " +
                           std::to_string(rcm.shaft_start.frame) + " and " + std::to_string(rcm.shaft_end.frame)};
  const double length_m = (rcm.shaft_end.offset_in_frame_m - rcm.shaft_start.offset_in_frame_m).norm();
  if (!(length_m >= 1e-3))
    return RuleProblem{{{"shaft_end"}},
                       "expected a shaft at least 1 mm long, got " + format_rule_number(1e3 * length_m) + " mm"};
  if (rcm.frame() < RemoteCentre::rows + 1)
    return RuleProblem{{},
                       "expected the shaft on frame 3 or later (its 2 rows need m < b, thesis 2.5), got frame " +
                           std::to_string(rcm.frame())};
  return std::nullopt;
}

std::optional<RuleProblem> remote_centre_problem(const RemoteCentre& rcm, int dof) {
  if (!rcm.shaft_start.offset_in_frame_m.allFinite() || !rcm.shaft_end.offset_in_frame_m.allFinite() ||
      !rcm.trocar_m.allFinite())
    return RuleProblem{{}, "NaN or infinite value"};
  if (auto problem = shaft_problem(rcm)) return problem;
  if (rcm.frame() > dof) return RuleProblem{{}, "the shaft's frame is not on the chain"};
  return std::nullopt;
}

}  // namespace holotrack::task
