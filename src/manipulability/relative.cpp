// Relative manipulability (eq 2.51) and the chain length l_w it is scaled by.
#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {

double relative_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, double chain_length_m) {
  if (J.rows() == 0) throw Error({"", 0, "relative_manipulability"}, "expected a Jacobian with rows, got 0");
  if (!(chain_length_m > 0.0) || !std::isfinite(chain_length_m))
    throw Error({"", 0, "relative_manipulability"},
                "expected a chain length > 0 m, got " + std::to_string(chain_length_m));
  // det(J J^T)^(1/k) = w^(2/k): the k-th root, k = rows (see the header for why not the n-th root).
  const double w = yoshikawa(J);
  const double k = static_cast<double>(J.rows());
  return std::pow(w, 2.0 / k) / (chain_length_m * chain_length_m);  // eq 2.51
}

double chain_length_m(const model::Robot& robot, const model::PointOnLink& point) {
  if (point.frame < 0 || point.frame > robot.dof())
    throw Error({robot.source(), 0, point.name},
                "expected a frame 0.." + std::to_string(robot.dof()) + ", got " + std::to_string(point.frame));
  // l_w = sum_i l_wi (eq 2.51) with l_wi = |o_i - o_{i-1}| at q = 0 for joints 2..f, plus the tool.
  double length = point.offset_in_frame_m.norm();
  for (int i = 1; i < point.frame; ++i) length += robot.joint(i).parent_T_joint.translation().norm();
  return length;
}

}  // namespace holotrack::manipulability
