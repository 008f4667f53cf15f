#pragma once
// The distance constraints of a problem at one configuration (task::ObstacleSet, docs/obstacles.md): the signed
// distance of every (body, obstacle) pair by the closed forms of geometry/shapes.hpp, and its joint-space gradient
//   d' = n' ((1 - s) J_p(from) + s J_p(to)) theta'      (n: unit normal from the obstacle, s: the nearest axis point)
// which is exact wherever the nearest points are unique (the envelope theorem). Setup allocates; compute() does not.
#include <Eigen/Core>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

class DistanceConstraints {
 public:
  // active = false: no pairs (a controller whose problem does not enforce the distances).
  explicit DistanceConstraints(const task::TrackingProblem& problem, bool active = true);

  int pairs() const { return static_cast<int>(distances_.size()); }
  // At the configuration of ws (compute_forward has run). with_rows: also the gradient rows. No allocation.
  void compute(const kinematics::Workspace& ws, bool with_rows);
  const Eigen::VectorXd& distances() const { return distances_; }  // m, one per pair (ObstacleSet::pair_name order)
  const Eigen::MatrixXd& rows() const { return rows_; }            // pairs x n, m per rad
  double min_distance() const { return distances_.size() ? distances_.minCoeff() : INFINITY; }

  // QP velocity damper (Faverjon and Tournassoud 1987; Kanoun, Lamiraux and Wieber 2011):
  //   d' >= -xi (d - d_s) / (d_i - d_s)  for d < d_i, no bound otherwise. Writes the lower sides (m/s).
  void damper_lower_bounds(Eigen::Ref<Eigen::VectorXd> lower) const;

 private:
  const model::Robot* robot_;
  task::ObstacleSet set_;
  Eigen::VectorXd distances_;
  Eigen::MatrixXd rows_;
  kinematics::Matrix6X J_from_, J_to_;
};

}  // namespace holotrack::control
