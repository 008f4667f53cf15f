#include "holotrack/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace holotrack::analysis {
namespace {

ConstraintError constraint_error(const Eigen::MatrixXd& vc, const Eigen::MatrixXd& vd) {
  ConstraintError out;
  if (vc.size() == 0) return out;
  const Eigen::ArrayXXd diff = (vc - vd).array();
  out.max_abs = diff.abs().maxCoeff();
  out.rms = std::sqrt(diff.square().mean());
  return out;
}

}  // namespace

double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& f) {
  double sum = 0.0;
  for (Eigen::Index k = 0; k + 1 < t.size(); ++k) sum += 0.5 * (t[k + 1] - t[k]) * (f[k] + f[k + 1]);
  return sum;
}

AxisIntegrals axis_integrals(const Eigen::VectorXd& t, const Eigen::Matrix3Xd& errors) {
  AxisIntegrals out;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd e = errors.row(axis).transpose();
    const Eigen::VectorXd e2 = e.array().square();
    const Eigen::VectorXd abs_e = e.array().abs();
    out.ise[axis] = trapezoid(t, e2);                                     // eq 4.2
    out.iae[axis] = trapezoid(t, abs_e);                                  // eq 4.3
    out.itae[axis] = trapezoid(t, (t.array() * abs_e.array()).matrix());  // eq 4.4
    out.itse[axis] = trapezoid(t, (t.array() * e2.array()).matrix());     // eq 4.5 (with t)
    out.l2[axis] = std::sqrt(e2.sum());                                   // eq 4.6
    out.max_abs[axis] = abs_e.size() > 0 ? abs_e.maxCoeff() : 0.0;
  }
  return out;
}

SolveTimeStats solve_time_stats(const Eigen::Ref<const Eigen::VectorXd>& solve_us) {
  SolveTimeStats out;
  const auto n = static_cast<std::size_t>(solve_us.size());
  if (n == 0) return out;
  std::vector<double> sorted(solve_us.data(), solve_us.data() + n);
  std::sort(sorted.begin(), sorted.end());
  out.median_us = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  out.p99_us = sorted[std::clamp<std::size_t>(rank, 1, n) - 1];
  out.max_us = sorted.back();
  return out;
}

Metrics compute_metrics(const sim::Log& log) {
  Metrics m;
  const int rows = log.rows();
  m.rows = rows;
  if (rows == 0) return m;
  const Eigen::VectorXd& t = log.t_s;
  m.duration_s = t[rows - 1] - t[0];
  const AxisIntegrals position = axis_integrals(t, log.e_m);  // eqs 4.2-4.6
  m.ise = position.ise, m.iae = position.iae, m.itae = position.itae, m.itse = position.itse, m.l2 = position.l2;
  m.max_abs_error_axis_m = position.max_abs;
  m.max_abs_error_m = m.max_abs_error_axis_m.maxCoeff();
  m.max_error_norm_m = log.e_m.colwise().norm().maxCoeff();
  m.max_abs_error_without_offset_m = (log.e_m + log.d_m).cwiseAbs().maxCoeff();
  m.W_b = trapezoid(t, log.w_b);  // eq 4.13
  m.W_r = trapezoid(t, log.w_r);  // eq 4.14
  m.vc = constraint_error(log.vc, log.vd);
  m.vc_end = constraint_error(log.vc_end, log.vd);
  m.vc_plant = constraint_error(log.vc_plant, log.vd);
  if (log.drift.size() > 0) {
    m.max_abs_drift = log.drift.cwiseAbs().maxCoeff();
    m.final_abs_drift = log.drift.col(rows - 1).cwiseAbs().maxCoeff();
    m.rms_drift = std::sqrt(log.drift.squaredNorm() / static_cast<double>(log.drift.size()));
  }
  if (log.rcm_error_m.size() > 0) {
    m.max_rcm_error_m = log.rcm_error_m.maxCoeff();
    m.rms_rcm_error_m = std::sqrt(log.rcm_error_m.squaredNorm() / static_cast<double>(log.rcm_error_m.size()));
  }
  m.min_joint_margin_rad = log.min_joint_margin_rad.minCoeff();
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < log.dof(); ++i)
      m.max_velocity_ratio = std::max(m.max_velocity_ratio, std::abs(log.u_radps(i, k)) / log.velocity_max[i]);
  m.max_abs_command_radps = log.u_radps.cwiseAbs().maxCoeff();
  if (rows > 1) {
    const auto change = log.u_radps.rightCols(rows - 1) - log.u_radps.leftCols(rows - 1);
    m.rms_command_change_radps = std::sqrt(change.squaredNorm() / static_cast<double>(rows - 1));
  }
  m.solve_us = solve_time_stats(log.solve_us);
  for (const auto status : log.status) ++m.status_counts[static_cast<std::size_t>(status)];
  for (const auto clipped : log.guard_clipped) m.guard_clipped_steps += clipped ? 1 : 0;
  m.iterations_max = log.iterations.size() > 0 ? log.iterations.maxCoeff() : 0;
  m.orientation = compute_orientation_metrics(log);
  m.obstacles = compute_obstacle_metrics(log);
  return m;
}

}  // namespace holotrack::analysis
