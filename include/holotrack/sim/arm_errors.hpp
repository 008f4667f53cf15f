#pragma once
// The real arm's kinematic errors against the controller's model: what a kinematic calibration estimates. Each
// moving joint's origin (the translation of F_{i-1} -> F_i at q_i = 0, fixed joints before it folded in, so the
// first also carries the arm's mounting on its base) is off by a vector of three independent N(0, link_error_m^2)
// components in F_{i-1}, and each revolute joint's zero by N(0, joint_offset_rad^2) (the arm is at q_i + delta_i
// when its encoder reads q_i). The tool after the last joint is the model's.
#include <Eigen/Core>

#include "holotrack/model/robot.hpp"

namespace holotrack::sim {

struct ArmErrors {
  double link_error_m = 0.0;      // std of each component of each joint origin's translation error
  double joint_offset_rad = 0.0;  // std of each revolute joint's zero-offset error
  unsigned seed = 1;              // the draws' key (the plant's seed)
  bool any() const { return link_error_m > 0.0 || joint_offset_rad > 0.0; }
};

// The unit-variance draws behind the errors, a pure function of (seed, joint, component): column i of the 4 x n
// result is joint i's (x, y, z) origin error and zero-offset error for unit standard deviations. Counter-based
// (SplitMix64 of the key, Box-Muller), so the same seed gives the same arm wherever it is drawn and whatever the
// standard deviations.
Eigen::Matrix4Xd unit_arm_errors(unsigned seed, int dof);

// The arm: robot with the errors above (allocates). With no error (any() false) a copy of robot.
model::Robot perturbed_arm(const model::Robot& robot, const ArmErrors& errors);

}  // namespace holotrack::sim
