#include "holotrack/control/constraint_feedback.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::control {

ConstraintDrift::ConstraintDrift(const task::TrackingProblem& problem)
    : drift_(Eigen::VectorXd::Zero(problem.constraint_rows())),
      vd_integral_(Eigen::VectorXd::Zero(problem.constraint_rows())),
      shortfall_(Eigen::VectorXd::Zero(problem.constraint_rows())) {
  int row = 0;
  points_.reserve(problem.constraints.size());
  for (const auto& c : problem.constraints) {
    points_.push_back(Point{&c, row});
    row += c.rows();
  }
}

void ConstraintDrift::reset() {
  started_ = false;
  drift_.setZero();
  for (auto& point : points_) point.delta.setZero();
}

void ConstraintDrift::end_of_period_target(double k_c_per_s, double period_s,
                                           const Eigen::Ref<const Eigen::VectorXd>& drift,
                                           const Eigen::Ref<const Eigen::VectorXd>& vd_integral,
                                           Eigen::Ref<Eigen::VectorXd> vd) const {
  if (k_c_per_s == 0.0) return;
  vd += k_c_per_s * vd_integral;
  add_correction(k_c_per_s, drift, vd);
  vd /= 1.0 + k_c_per_s * period_s;
}

void ConstraintDrift::add_correction(double k_c_per_s, const Eigen::Ref<const Eigen::VectorXd>& drift,
                                     Eigen::Ref<Eigen::VectorXd> out) const {
  if (k_c_per_s == 0.0) return;
  for (const auto& point : points_)
    for (int r = 0; r < point.constraint->rows(); ++r) {
      const bool rotation = point.constraint->D.row(r).head<3>().isZero(0.0);
      const double cap = rotation ? max_correction_radps : max_correction_mps;
      out[point.row + r] += std::clamp(k_c_per_s * drift[point.row + r], -cap, cap);
    }
}

void ConstraintDrift::update(const kinematics::Workspace& kin, double t_s) {
  const bool integrate = started_ && std::isfinite(t_s) && t_s > t_prev_s_;
  if (!integrate) reset();
  for (auto& point : points_) {
    const task::HolonomicConstraint& c = *point.constraint;
    const int m = c.rows();
    const Eigen::Vector3d p = kinematics::point_position_m(kin, c.point);
    const Eigen::Matrix3d R = kinematics::point_rotation(kin, c.point);
    if (integrate) {
      // The constrained displacement over the step, in F_c coordinates (eq 2.41 integrated over dt).
      Eigen::Matrix<double, 6, 1> dx;
      const Eigen::Matrix3d Rm = 0.5 * (point.R + R);
      dx.head<3>().noalias() = Rm.transpose() * (p - point.p);
      const Eigen::AngleAxisd turn(Eigen::Matrix3d(point.R.transpose() * R));
      dx.tail<3>() = turn.angle() * turn.axis();
      auto vd_int = vd_integral_.segment(point.row, m);
      auto shortfall = shortfall_.segment(point.row, m);
      c.vd.integrate(t_prev_s_, t_s, vd_int);
      shortfall = vd_int;
      shortfall.noalias() -= c.D * dx;
      // delta += blkdiag(Rm, Rm) D' shortfall
      Eigen::Matrix<double, 6, 1> local;
      local.noalias() = c.D.transpose() * shortfall;
      point.delta.head<3>() += Rm * local.head<3>();
      point.delta.tail<3>() += Rm * local.tail<3>();
    }
    point.p = p;
    point.R = R;
    Eigen::Matrix<double, 6, 1> local;
    local.head<3>().noalias() = R.transpose() * point.delta.head<3>();
    local.tail<3>().noalias() = R.transpose() * point.delta.tail<3>();
    drift_.segment(point.row, m).noalias() = c.D * local;
  }
  t_prev_s_ = t_s;
  started_ = std::isfinite(t_s);
}

}  // namespace holotrack::control
