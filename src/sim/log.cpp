#include <cmath>

#include "holotrack/sim/run.hpp"

namespace holotrack::sim {

Log::Log(int rows, int dof, int constraint_rows, bool remote_centre)
    : velocity_max(Eigen::VectorXd::Zero(dof)),
      t_s(Eigen::VectorXd::Zero(rows)),
      pd_m(Eigen::Matrix3Xd::Zero(3, rows)),
      pe_m(Eigen::Matrix3Xd::Zero(3, rows)),
      pm_m(Eigen::Matrix3Xd::Zero(3, rows)),
      e_m(Eigen::Matrix3Xd::Zero(3, rows)),
      d_m(Eigen::Matrix3Xd::Zero(3, rows)),
      vc(Eigen::MatrixXd::Zero(constraint_rows, rows)),
      vc_end(Eigen::MatrixXd::Zero(constraint_rows, rows)),
      vc_plant(Eigen::MatrixXd::Zero(constraint_rows, rows)),
      vd(Eigen::MatrixXd::Zero(constraint_rows, rows)),
      drift(Eigen::MatrixXd::Zero(constraint_rows, rows)),
      rcm_error_m(Eigen::VectorXd::Zero(remote_centre ? rows : 0)),
      w_b(Eigen::VectorXd::Zero(rows)),
      w_r(Eigen::VectorXd::Zero(rows)),
      theta_rad(Eigen::MatrixXd::Zero(dof, rows)),
      theta_meas_rad(Eigen::MatrixXd::Zero(dof, rows)),
      u_radps(Eigen::MatrixXd::Zero(dof, rows)),
      status(static_cast<std::size_t>(rows), control::StepStatus::Solved),
      iterations(Eigen::VectorXi::Zero(rows)),
      solve_us(Eigen::VectorXd::Zero(rows)),
      tracking_residual_m(Eigen::VectorXd::Zero(rows)),
      constraint_residual(Eigen::VectorXd::Zero(rows)),
      guard_clipped(static_cast<std::size_t>(rows), 0),
      min_joint_margin_rad(Eigen::VectorXd::Zero(rows)) {}

int row_count(double duration_s, double period_s) {
  if (!(period_s > 0.0) || !(duration_s >= 0.0) || !std::isfinite(duration_s / period_s)) return 1;
  return static_cast<int>(std::floor(duration_s / period_s + 1e-9)) + 1;
}

}  // namespace holotrack::sim
