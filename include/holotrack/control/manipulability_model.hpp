#pragma once
// The manipulability objective of the QP (eq 3.27) and its quadratic model (eqs 3.22-3.26):
//   W(theta) = alpha_b sum_c w_b^c(theta) + alpha_r sum_c w_r^c(theta)   over the problem's constraints c
// (eqs 2.68-2.69, manipulability::ConstrainedJacobian). With no constraint there is no F_b: W = alpha_r w(S J_e),
// which is w_r with m = 0 (alpha_b is unused).
// Gradient and Hessian in joint space, by one of
//   FiniteDifference: eq 3.25 (2 evaluations of W per joint) and eq 3.26 with eq 3.25 nested inside it,
//                     i.e. H_ij = [W(+i+j) - W(+i-j) - W(-i+j) + W(-i-j)] / (4 delta^2), H_ii from W(+-2 delta e_i);
//   Exact:            the exact gradient, and H's columns from central differences of the exact gradient
//                     at theta +- delta e_i (eq 3.26 with the exact gradient), symmetrised.
// Joint 1 moves the whole chain rigidly and every index here is a volume of Jacobian columns measured in frames
// that move with it, so W does not depend on theta_1: its Hessian row and column (and, with FiniteDifference, its
// gradient entry) are set to 0 and not evaluated (2 (n-1) evaluations instead of 2 n for the gradient).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "holotrack/control/settings.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/gram_volume.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

// w(S J_e) of the tip (S: the first `rows` rows) with its exact gradient; the tip's base Jacobian on the way.
class TipVolume {
 public:
  TipVolume(const model::Robot& robot, const model::PointOnLink& tip, int rows);
  // At the configuration of kin (compute_forward has run). No allocation.
  double compute(const kinematics::Workspace& kin, bool with_gradient);
  const kinematics::Matrix6X& tip_jacobian() const { return J_; }
  const Eigen::VectorXd& gradient() const { return gradient_; }

 private:
  const model::Robot* robot_;
  model::PointOnLink tip_;
  int rows_, n_;
  kinematics::Matrix6X J_;
  manipulability::GramVolume volume_;
  Eigen::VectorXd gradient_;
};

class ManipulabilityModel {
 public:
  // Allocates every buffer. delta_rad > 0 (fd_delta_rad of the settings).
  ManipulabilityModel(const task::TrackingProblem& problem, double alpha_b, double alpha_r, QpDerivatives derivatives,
                      double delta_rad);

  // W, its gradient and Hessian at theta (all 0 when both weights are 0); afterwards kin, every constrained
  // Jacobian and tip_jacobian() are at theta. No allocation, no throw.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& theta, kinematics::Workspace& kin);
  // W at theta, and its exact gradient into exact_gradient() when with_gradient: runs FK into kin. No allocation.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& theta, kinematics::Workspace& kin, bool with_gradient);

  bool weighted() const { return alpha_b_ != 0.0 || alpha_r_ != 0.0; }
  double value() const { return value_; }
  const Eigen::VectorXd& gradient() const { return gradient_; }              // dW/dtheta at theta (n)
  const Eigen::MatrixXd& hessian() const { return hessian_; }                // d2W/dtheta2 at theta (n x n, symmetric)
  const Eigen::VectorXd& exact_gradient() const { return exact_gradient_; }  // from the last evaluate(.., true)
  int evaluations() const { return evaluations_; }                           // W evaluations in the last compute()

  int constraint_count() const { return static_cast<int>(constrained_.size()); }
  const manipulability::ConstrainedJacobian& constrained(int c) const {
    return constrained_[static_cast<std::size_t>(c)];
  }
  const kinematics::Matrix6X& tip_jacobian() const;  // base frame, 6 x n

 private:
  std::shared_ptr<const model::Robot> robot_;
  int n_;
  double alpha_b_, alpha_r_;
  QpDerivatives derivatives_;
  double delta_;
  std::vector<manipulability::ConstrainedJacobian> constrained_;
  TipVolume tip_volume_;
  double value_ = 0.0;
  int evaluations_ = 0;
  Eigen::VectorXd gradient_, exact_gradient_, theta_work_, plus_, minus_;
  // Joints 1..inboard_joints_ (the outermost constrained link's b) of the last full ConstrainedJacobian::compute.
  Eigen::VectorXd inboard_theta_;
  int inboard_joints_ = 0;
  bool inboard_valid_ = false, inboard_gradients_ = false;
  Eigen::MatrixXd hessian_;
};

}  // namespace holotrack::control
