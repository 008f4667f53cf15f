#include <algorithm>
#include <cmath>
#include <limits>

#include "holotrack/sim/log.hpp"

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

std::int64_t row_count_wide(double duration_s, double period_s) {
  if (!(period_s > 0.0) || !(duration_s >= 0.0) || !std::isfinite(duration_s / period_s)) return 1;
  const double rows = std::floor(duration_s / period_s + 1e-9) + 1.0;
  constexpr double cap = 9.0e18;  // below INT64_MAX: the conversion is defined
  return rows < cap ? static_cast<std::int64_t>(rows) : static_cast<std::int64_t>(cap);
}

int row_count(double duration_s, double period_s) {
  return static_cast<int>(
      std::min<std::int64_t>(row_count_wide(duration_s, period_s), std::numeric_limits<int>::max()));
}

LogHeader header_of(const Log& log) {
  LogHeader h;
  h.label = log.label;
  h.controller = log.controller;
  h.plant = log.plant;
  h.period_s = log.period_s;
  h.joint_names = log.joint_names;
  h.velocity_max = log.velocity_max;
  h.dof = log.dof();
  h.constraint_rows = log.constraint_rows();
  h.remote_centre = log.has_remote_centre();
  h.orientation = log.has_orientation();
  h.distance_names = log.distance_names;
  h.min_distance_m = log.min_distance_m;
  h.rows = log.rows();
  return h;
}

Log make_log(const LogHeader& h) {
  Log log(h.rows, h.dof, h.constraint_rows, h.remote_centre);
  if (h.orientation) {
    log.rpy_d_rad.setZero(3, h.rows);
    log.rpy_e_rad.setZero(3, h.rows);
    log.e_rpy_rad.setZero(3, h.rows);
    log.angle_error_rad.setZero(h.rows);
  }
  log.distance_m.setZero(static_cast<Eigen::Index>(h.distance_names.size()), h.rows);
  log.distance_names = h.distance_names;
  log.min_distance_m = h.min_distance_m;
  log.label = h.label;
  log.controller = h.controller;
  log.plant = h.plant;
  log.period_s = h.period_s;
  log.joint_names = h.joint_names;
  log.velocity_max = h.velocity_max;
  return log;
}

LogRow::LogRow(const LogHeader& h)
    : pd_m(Eigen::Vector3d::Zero()),
      pe_m(Eigen::Vector3d::Zero()),
      pm_m(Eigen::Vector3d::Zero()),
      e_m(Eigen::Vector3d::Zero()),
      d_m(Eigen::Vector3d::Zero()),
      vc(Eigen::VectorXd::Zero(h.constraint_rows)),
      vc_end(Eigen::VectorXd::Zero(h.constraint_rows)),
      vc_plant(Eigen::VectorXd::Zero(h.constraint_rows)),
      vd(Eigen::VectorXd::Zero(h.constraint_rows)),
      drift(Eigen::VectorXd::Zero(h.constraint_rows)),
      theta_rad(Eigen::VectorXd::Zero(h.dof)),
      theta_meas_rad(Eigen::VectorXd::Zero(h.dof)),
      u_radps(Eigen::VectorXd::Zero(h.dof)),
      rpy_d_rad(Eigen::Vector3d::Zero()),
      rpy_e_rad(Eigen::Vector3d::Zero()),
      e_rpy_rad(Eigen::Vector3d::Zero()),
      distance_m(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(h.distance_names.size()))) {}

void read_row(const Log& log, int k, LogRow& row) noexcept {
  const auto i = static_cast<std::size_t>(k);
  row.t_s = log.t_s[k];
  row.pd_m = log.pd_m.col(k);
  row.pe_m = log.pe_m.col(k);
  row.pm_m = log.pm_m.col(k);
  row.e_m = log.e_m.col(k);
  row.d_m = log.d_m.col(k);
  row.vc = log.vc.col(k);
  row.vc_end = log.vc_end.col(k);
  row.vc_plant = log.vc_plant.col(k);
  row.vd = log.vd.col(k);
  row.drift = log.drift.col(k);
  if (log.has_remote_centre()) row.rcm_error_m = log.rcm_error_m[k];
  row.w_b = log.w_b[k];
  row.w_r = log.w_r[k];
  row.theta_rad = log.theta_rad.col(k);
  row.theta_meas_rad = log.theta_meas_rad.col(k);
  row.u_radps = log.u_radps.col(k);
  row.status = log.status[i];
  row.iterations = log.iterations[k];
  row.solve_us = log.solve_us[k];
  row.tracking_residual_m = log.tracking_residual_m[k];
  row.constraint_residual = log.constraint_residual[k];
  row.guard_clipped = log.guard_clipped[i] != 0;
  row.min_joint_margin_rad = log.min_joint_margin_rad[k];
  if (log.has_orientation()) {
    row.rpy_d_rad = log.rpy_d_rad.col(k);
    row.rpy_e_rad = log.rpy_e_rad.col(k);
    row.e_rpy_rad = log.e_rpy_rad.col(k);
    row.angle_error_rad = log.angle_error_rad[k];
  }
  row.distance_m = log.distance_m.col(k);
}

void write_row(const LogRow& row, Log& log, int k) noexcept {
  const auto i = static_cast<std::size_t>(k);
  log.t_s[k] = row.t_s;
  log.pd_m.col(k) = row.pd_m;
  log.pe_m.col(k) = row.pe_m;
  log.pm_m.col(k) = row.pm_m;
  log.e_m.col(k) = row.e_m;
  log.d_m.col(k) = row.d_m;
  log.vc.col(k) = row.vc;
  log.vc_end.col(k) = row.vc_end;
  log.vc_plant.col(k) = row.vc_plant;
  log.vd.col(k) = row.vd;
  log.drift.col(k) = row.drift;
  if (log.has_remote_centre()) log.rcm_error_m[k] = row.rcm_error_m;
  log.w_b[k] = row.w_b;
  log.w_r[k] = row.w_r;
  log.theta_rad.col(k) = row.theta_rad;
  log.theta_meas_rad.col(k) = row.theta_meas_rad;
  log.u_radps.col(k) = row.u_radps;
  log.status[i] = row.status;
  log.iterations[k] = row.iterations;
  log.solve_us[k] = row.solve_us;
  log.tracking_residual_m[k] = row.tracking_residual_m;
  log.constraint_residual[k] = row.constraint_residual;
  log.guard_clipped[i] = row.guard_clipped ? 1 : 0;
  log.min_joint_margin_rad[k] = row.min_joint_margin_rad;
  if (log.has_orientation()) {
    log.rpy_d_rad.col(k) = row.rpy_d_rad;
    log.rpy_e_rad.col(k) = row.rpy_e_rad;
    log.e_rpy_rad.col(k) = row.e_rpy_rad;
    log.angle_error_rad[k] = row.angle_error_rad;
  }
  log.distance_m.col(k) = row.distance_m;
}

}  // namespace holotrack::sim
