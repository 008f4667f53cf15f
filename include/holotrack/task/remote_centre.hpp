#pragma once
// A remote centre of motion (RCM, the trocar of minimally invasive surgery, thesis Fig. 1.1): the tool shaft, the
// segment from shaft_start to shaft_end on one link of the chain (the rigid tool), must pass through a point
// fixed in space, the trocar c (base frame). docs/constrained.md derives the two rows of the constraint:
//   e_i(theta) = n_i(theta)' (c - p_1(theta)) = 0,  i = 1, 2,
// with p_1 the shaft start and n_1, n_2 an orthonormal pair orthogonal to the shaft, fixed in the link's frame
// (so they move with it). |e| is the distance from c to the shaft's line.
#include <Eigen/Core>
#include <string>

#include "holotrack/model/robot.hpp"

namespace holotrack::task {

struct RemoteCentre {
  std::string name = "rcm";
  model::PointOnLink shaft_start;                      // p_1, on the tool link
  model::PointOnLink shaft_end;                        // p_2, on the same link
  Eigen::Vector3d trocar_m = Eigen::Vector3d::Zero();  // c, base frame

  static constexpr int rows = 2;
  int frame() const { return shaft_start.frame; }
  // The shaft's unit direction and the two normals n_1, n_2 in the link's frame (an orthonormal triad).
  Eigen::Vector3d axis_in_frame() const;
  Eigen::Vector3d normal_in_frame(int i) const;
};

// Its rules (one link, frame 3 or later, at least 1 mm, finite): task::remote_centre_problem, problem_rules.hpp.

}  // namespace holotrack::task
