#pragma once
// The last line of defence of every method: u is projected into the velocity limits and the
// one-period joint-limit box theta^- <= theta + u T <= theta^+ (eqs 3.28c-d, 3.84c-d); NaN becomes 0.
#include <Eigen/Core>

#include "holotrack/model/robot.hpp"

namespace holotrack::control {

// Per-joint bounds on u for this period: lower_i = max(-v_i, (theta^-_i - theta_i)/T), upper likewise.
// When theta is already outside its range the box is emptied towards the range (the joint may only move
// back, at most at its velocity limit). NaN theta gives the box [0, 0] for that joint.
void command_box(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta, double period_s,
                 Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper);

// Clips u into the box (NaN -> 0 then clipped). Returns true when u changed by more than 1e-12.
bool guard_command(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta, double period_s,
                   Eigen::Ref<Eigen::VectorXd> u);

}  // namespace holotrack::control
