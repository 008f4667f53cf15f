#include "holotrack/control/distance_constraints.hpp"

#include <cmath>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {

DistanceConstraints::DistanceConstraints(const task::TrackingProblem& problem, bool active)
    : robot_(problem.robot.get()),
      set_(active ? problem.obstacles : task::ObstacleSet{}),
      distances_(Eigen::VectorXd::Zero(set_.pairs())),
      rows_(Eigen::MatrixXd::Zero(set_.pairs(), problem.dof())),
      J_from_(kinematics::Matrix6X::Zero(6, problem.dof())),
      J_to_(kinematics::Matrix6X::Zero(6, problem.dof())) {}

void DistanceConstraints::compute(const kinematics::Workspace& ws, bool with_rows) {
  const std::size_t m = set_.obstacles.size();
  int k = 0;
  for (const auto& body : set_.bodies) {
    const Eigen::Vector3d p = kinematics::point_position_m(ws, body.from),
                          q = kinematics::point_position_m(ws, body.to);
    if (with_rows) {
      kinematics::point_jacobian(*robot_, ws, body.from, J_from_);
      kinematics::point_jacobian(*robot_, ws, body.to, J_to_);
    }
    for (std::size_t o = 0; o < m; ++o, ++k) {
      const geometry::Nearest nearest = geometry::body_distance(p, q, body.radius_m, set_.obstacles[o].shape);
      distances_[k] = nearest.distance_m;
      if (!with_rows) continue;
      // n' ((1 - s) J_p(from) + s J_p(to)), written out so that no temporary is formed
      auto row = rows_.row(k);
      row.noalias() = (1.0 - nearest.s) * (nearest.normal.transpose() * J_from_.topRows<3>());
      row.noalias() += nearest.s * (nearest.normal.transpose() * J_to_.topRows<3>());
    }
  }
}

void DistanceConstraints::damper_lower_bounds(Eigen::Ref<Eigen::VectorXd> lower) const {
  const double ds = set_.min_distance_m, di = set_.influence_distance_m, xi = set_.damper_speed_mps;
  for (int k = 0; k < pairs(); ++k) {
    const double d = distances_[k];
    lower[k] = d < di ? -xi * (d - ds) / (di - ds) : -INFINITY;
  }
}

}  // namespace holotrack::control
