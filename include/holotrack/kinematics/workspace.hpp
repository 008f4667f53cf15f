#pragma once
// Every buffer the kinematics algorithms need, sized once for a Robot (model and data apart).
#include <Eigen/Core>
#include <vector>

#include "holotrack/model/robot.hpp"

namespace holotrack::kinematics {

using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct Workspace {
  explicit Workspace(const model::Robot& robot);

  Eigen::VectorXd q;                          // the configuration the frames below belong to
  std::vector<Eigen::Matrix3d> base_R_frame;  // orientation of F_0..F_n in the base frame
  Eigen::Matrix3Xd base_p_frame_m;            // origins of F_0..F_n in the base frame (3 x (n+1))
  Eigen::Matrix3Xd base_axis;                 // unit joint axes z_1..z_n in the base frame (3 x n)
  bool forward_valid = false;                 // compute_forward() ran for q
};

}  // namespace holotrack::kinematics
