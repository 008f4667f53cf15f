#include "holotrack/control/manipulability_model.hpp"

#include <algorithm>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {

TipVolume::TipVolume(const model::Robot& robot, const model::PointOnLink& tip, int rows)
    : robot_(&robot),
      tip_(tip),
      rows_(rows),
      n_(robot.dof()),
      J_(kinematics::Matrix6X::Zero(6, n_)),
      volume_(rows, n_),
      gradient_(Eigen::VectorXd::Zero(n_)) {}

double TipVolume::compute(const kinematics::Workspace& kin, bool with_gradient) {
  kinematics::point_jacobian(*robot_, kin, tip_, J_);
  const double w = volume_.compute(J_.topRows(rows_), with_gradient);  // eq 2.49 on S J_e
  if (!with_gradient) return w;
  // dw/dq_j = w <X, dJ/dq_j> (gram_volume.hpp) over the first rows_ rows: one O(n) contraction of the tip's
  // kinematic Hessian, which is never formed (kinematics/hessian.hpp).
  kinematics::contract_jacobian_derivatives(*robot_, J_, volume_.dual(), gradient_);
  gradient_ *= w;
  return w;
}

ManipulabilityModel::ManipulabilityModel(const task::TrackingProblem& problem, double alpha_b, double alpha_r,
                                         QpDerivatives derivatives, double delta_rad)
    : robot_(problem.robot),
      n_(problem.dof()),
      alpha_b_(problem.constraints.empty() ? 0.0 : alpha_b),
      alpha_r_(alpha_r),
      derivatives_(derivatives),
      delta_(delta_rad),
      tip_volume_(*problem.robot, problem.tip, problem.task_rows()),
      gradient_(Eigen::VectorXd::Zero(n_)),
      exact_gradient_(Eigen::VectorXd::Zero(n_)),
      theta_work_(Eigen::VectorXd::Zero(n_)),
      plus_(Eigen::VectorXd::Zero(n_)),
      minus_(Eigen::VectorXd::Zero(n_)),
      hessian_(Eigen::MatrixXd::Zero(n_, n_)) {
  constrained_.reserve(problem.constraints.size());
  for (const auto& c : problem.constraints) {
    constrained_.emplace_back(*problem.robot, problem.tip, c, problem.position_only);
    inboard_joints_ = std::max(inboard_joints_, c.frame());  // joints 1..b of the outermost constrained link
  }
  inboard_theta_ = Eigen::VectorXd::Zero(n_);
}

const kinematics::Matrix6X& ManipulabilityModel::tip_jacobian() const {
  return constrained_.empty() ? tip_volume_.tip_jacobian() : constrained_.front().tip_jacobian();
}

double ManipulabilityModel::evaluate(const Eigen::Ref<const Eigen::VectorXd>& theta, kinematics::Workspace& kin,
                                     bool with_gradient) {
  kinematics::compute_forward(*robot_, theta, kin);
  ++evaluations_;
  double w = 0.0;
  if (with_gradient) exact_gradient_.setZero();
  if (constrained_.empty()) {
    w = alpha_r_ * tip_volume_.compute(kin, with_gradient);
    if (with_gradient) exact_gradient_ = alpha_r_ * tip_volume_.gradient();
    return w;
  }
  // The finite differences move one or two joints at a time: when joints 1..b are those of the last full
  // computation (at least at the level asked for), only the parts after F_b are recomputed, with identical
  // results (ConstrainedJacobian::compute_outboard).
  const bool outboard_only = inboard_valid_ && (inboard_gradients_ || !with_gradient) &&
                             theta.head(inboard_joints_) == inboard_theta_.head(inboard_joints_);
  if (!outboard_only) {
    inboard_theta_ = theta;
    inboard_gradients_ = with_gradient;
    inboard_valid_ = true;
  }
  const auto level = with_gradient ? manipulability::ConstrainedJacobian::Level::Gradients
                                   : manipulability::ConstrainedJacobian::Level::Indexes;
  for (auto& cj : constrained_) {
    if (outboard_only)
      cj.compute_outboard(kin, level);
    else
      cj.compute(kin, level);
    w += alpha_b_ * cj.w_b() + alpha_r_ * cj.w_r();  // eq 3.27's weighted indexes
    if (with_gradient) exact_gradient_ += alpha_b_ * cj.grad_w_b() + alpha_r_ * cj.grad_w_r();
  }
  return w;
}

void ManipulabilityModel::compute(const Eigen::Ref<const Eigen::VectorXd>& theta, kinematics::Workspace& kin) {
  evaluations_ = 0;
  inboard_valid_ = false;  // the constrained Jacobians may have been computed elsewhere since (constrained() is shared)
  gradient_.setZero();
  hessian_.setZero();
  if (!weighted()) {
    value_ = evaluate(theta, kin, false);
    return;
  }
  const double d = delta_;
  auto& x = theta_work_;
  x = theta;
  if (derivatives_ == QpDerivatives::FiniteDifference) {
    for (int i = 1; i < n_; ++i) {  // joint 1 skipped: W does not depend on it (header)
      x[i] = theta[i] + d;
      plus_[i] = evaluate(x, kin, false);
      x[i] = theta[i] - d;
      minus_[i] = evaluate(x, kin, false);
      gradient_[i] = (plus_[i] - minus_[i]) / (2.0 * d);  // eq 3.25
      x[i] = theta[i] + 2.0 * d;
      const double plus2 = evaluate(x, kin, false);
      x[i] = theta[i] - 2.0 * d;
      const double minus2 = evaluate(x, kin, false);
      x[i] = theta[i];
      hessian_(i, i) = plus2 + minus2;  // the diagonal is finished below, once W(theta) is known
      for (int j = 1; j < i; ++j) {
        // eq 3.26 with eq 3.25 inside: [grad_j(theta + d e_i) - grad_j(theta - d e_i)] / (2 d)
        double sum = 0.0;
        for (int si = -1; si <= 1; si += 2)
          for (int sj = -1; sj <= 1; sj += 2) {
            x[i] = theta[i] + si * d;
            x[j] = theta[j] + sj * d;
            sum += si * sj * evaluate(x, kin, false);
          }
        x[i] = theta[i];
        x[j] = theta[j];
        hessian_(i, j) = hessian_(j, i) = sum / (4.0 * d * d);
      }
    }
    value_ = evaluate(theta, kin, false);  // last, so kin and the constrained Jacobians are at theta
    // Diagonal of eq 3.26 with eq 3.25 inside: [W(theta + 2d e_i) - 2 W(theta) + W(theta - 2d e_i)] / (4 d^2).
    for (int i = 1; i < n_; ++i) hessian_(i, i) = (hessian_(i, i) - 2.0 * value_) / (4.0 * d * d);
    return;
  }
  for (int i = 1; i < n_; ++i) {
    x[i] = theta[i] + d;
    evaluate(x, kin, true);
    plus_ = exact_gradient_;
    x[i] = theta[i] - d;
    evaluate(x, kin, true);
    x[i] = theta[i];
    hessian_.col(i) = (plus_ - exact_gradient_) / (2.0 * d);  // eq 3.26 with the exact gradient
  }
  hessian_.row(0).setZero();
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < i; ++j) hessian_(i, j) = hessian_(j, i) = 0.5 * (hessian_(i, j) + hessian_(j, i));
  value_ = evaluate(theta, kin, true);  // last, so kin and the constrained Jacobians are at theta
  gradient_ = exact_gradient_;
}

}  // namespace holotrack::control
