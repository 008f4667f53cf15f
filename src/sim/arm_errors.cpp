// The real arm's joint-origin and zero-offset errors (include/holotrack/sim/arm_errors.hpp).
#include "holotrack/sim/arm_errors.hpp"

#include "holotrack/sim/keyed_uniform.hpp"

#include <cmath>
#include <cstdint>
#include <Eigen/Geometry>

namespace holotrack::sim {
namespace {

// Uniform on [0, 1) keyed by (seed, joint, word): 53 bits of SplitMix64 applied word by word.
double arm_uniform(unsigned seed, int joint, int word) {
  constexpr std::uint64_t kArmStream = 0x61726d;  // "arm": apart from the plant's noise and offset streams
  return keyed_uniform({kArmStream ^ (static_cast<std::uint64_t>(seed) << 24), static_cast<std::uint64_t>(joint),
                        static_cast<std::uint64_t>(word)});
}

}  // namespace

Eigen::Matrix4Xd unit_arm_errors(unsigned seed, int dof) {
  Eigen::Matrix4Xd z(4, dof);
  for (int i = 0; i < dof; ++i)
    for (int k = 0; k < 4; ++k) {  // Box-Muller of two uniforms per value
      const double u1 = arm_uniform(seed, i, 2 * k), u2 = arm_uniform(seed, i, 2 * k + 1);
      z(k, i) = std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * M_PI * u2);
    }
  return z;
}

model::Robot perturbed_arm(const model::Robot& robot, const ArmErrors& errors) {
  if (!errors.any()) return robot;
  const Eigen::Matrix4Xd z = unit_arm_errors(errors.seed, robot.dof());
  std::vector<model::Joint> joints = robot.joints();
  for (int i = 0; i < robot.dof(); ++i) {
    model::Joint& joint = joints[static_cast<std::size_t>(i)];
    joint.parent_T_joint.translation() += errors.link_error_m * z.col(i).head<3>();
    if (joint.type == model::JointType::Revolute)  // T(q + delta) = (parent_T_joint Rot(axis, delta)) Rot(axis, q)
      joint.parent_T_joint.rotate(Eigen::AngleAxisd(errors.joint_offset_rad * z(3, i), joint.axis_in_joint));
  }
  return model::Robot(robot.name(), std::move(joints), robot.links(), robot.limits(), robot.source());
}

}  // namespace holotrack::sim
