#pragma once
// The reference the running metrics are checked against: every metric of a whole in-memory Log computed with
// whole-array Eigen expressions (e.array().square().sum(), diff.square().mean(), colwise().norm().maxCoeff(), a
// sort for the solve-time order statistics), as compute_metrics did before analysis::MetricsSink; and a log.csv
// read back into a Log (%.17g reads back to the same doubles), for a second pass over a streamed run's file.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/sim/log.hpp"

namespace holotrack::test {

inline analysis::ConstraintError whole_constraint_error(const Eigen::MatrixXd& vc, const Eigen::MatrixXd& vd) {
  analysis::ConstraintError out;
  if (vc.size() == 0) return out;
  const Eigen::ArrayXXd diff = (vc - vd).array();
  out.max_abs = diff.abs().maxCoeff();
  out.rms = std::sqrt(diff.square().mean());
  return out;
}

inline analysis::AxisIntegrals whole_axis_integrals(const Eigen::VectorXd& t, const Eigen::Matrix3Xd& errors) {
  analysis::AxisIntegrals out;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd e = errors.row(axis).transpose();
    const Eigen::VectorXd e2 = e.array().square();
    const Eigen::VectorXd abs_e = e.array().abs();
    out.ise[axis] = analysis::trapezoid(t, e2);
    out.iae[axis] = analysis::trapezoid(t, abs_e);
    out.itae[axis] = analysis::trapezoid(t, (t.array() * abs_e.array()).matrix());
    out.itse[axis] = analysis::trapezoid(t, (t.array() * e2.array()).matrix());
    out.l2[axis] = std::sqrt(e2.sum());
    out.max_abs[axis] = abs_e.maxCoeff();
  }
  return out;
}

inline analysis::Metrics whole_array_metrics(const sim::Log& log) {
  analysis::Metrics m;
  const int rows = log.rows();
  m.rows = rows;
  const Eigen::VectorXd& t = log.t_s;
  m.duration_s = t[rows - 1] - t[0];
  const analysis::AxisIntegrals position = whole_axis_integrals(t, log.e_m);
  m.ise = position.ise, m.iae = position.iae, m.itae = position.itae, m.itse = position.itse, m.l2 = position.l2;
  m.max_abs_error_axis_m = position.max_abs;
  m.max_abs_error_m = m.max_abs_error_axis_m.maxCoeff();
  m.max_error_norm_m = log.e_m.colwise().norm().maxCoeff();
  m.max_abs_error_without_offset_m = (log.e_m + log.d_m).cwiseAbs().maxCoeff();
  m.W_b = analysis::trapezoid(t, log.w_b);
  m.W_r = analysis::trapezoid(t, log.w_r);
  m.vc = whole_constraint_error(log.vc, log.vd);
  m.vc_end = whole_constraint_error(log.vc_end, log.vd);
  m.vc_plant = whole_constraint_error(log.vc_plant, log.vd);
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
  std::vector<double> sorted(log.solve_us.data(), log.solve_us.data() + rows);
  std::sort(sorted.begin(), sorted.end());
  const auto n = sorted.size();
  m.solve_us.median_us = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  m.solve_us.p99_us = sorted[std::clamp<std::size_t>(rank, 1, n) - 1];
  m.solve_us.max_us = sorted.back();
  for (const auto status : log.status) ++m.status_counts[static_cast<std::size_t>(status)];
  for (const auto clipped : log.guard_clipped) m.guard_clipped_steps += clipped ? 1 : 0;
  m.iterations_max = log.iterations.maxCoeff();
  if (log.has_orientation()) {
    analysis::OrientationMetrics& o = m.orientation;
    o.present = true;
    const analysis::AxisIntegrals rpy = whole_axis_integrals(t, log.e_rpy_rad);
    o.ise = rpy.ise, o.iae = rpy.iae, o.itae = rpy.itae, o.itse = rpy.itse, o.l2 = rpy.l2;
    o.max_abs_error_axis_rad = rpy.max_abs;
    o.max_angle_error_rad = log.angle_error_rad.maxCoeff();
    o.iae_angle = analysis::trapezoid(t, log.angle_error_rad);
  }
  m.obstacles.names = log.distance_names;
  m.obstacles.required_m = log.min_distance_m;
  if (log.distance_m.rows() > 0) {
    for (Eigen::Index k = 0; k < log.distance_m.rows(); ++k)
      m.obstacles.min_distance_m.push_back(log.distance_m.row(k).minCoeff());
    m.obstacles.min_over_pairs_m =
        *std::min_element(m.obstacles.min_distance_m.begin(), m.obstacles.min_distance_m.end());
    for (int r = 0; r < rows; ++r)
      if (log.distance_m.col(r).minCoeff() < m.obstacles.required_m - 1e-4) ++m.obstacles.rows_below_required;
  }
  return m;
}

// Every figure of two Metrics equal bit for bit (EXPECT_EQ on doubles: the same bits or both the same value).
inline void expect_same_metrics(const analysis::Metrics& a, const analysis::Metrics& b, const std::string& what) {
  SCOPED_TRACE(what);
  auto same3 = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) { return x == y; };
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_TRUE(same3(a.ise, b.ise) && same3(a.iae, b.iae) && same3(a.itae, b.itae) && same3(a.itse, b.itse));
  EXPECT_TRUE(same3(a.l2, b.l2)) << a.l2.transpose() << " vs " << b.l2.transpose();
  EXPECT_TRUE(same3(a.max_abs_error_axis_m, b.max_abs_error_axis_m));
  EXPECT_EQ(a.max_abs_error_m, b.max_abs_error_m);
  EXPECT_EQ(a.max_error_norm_m, b.max_error_norm_m);
  EXPECT_EQ(a.max_abs_error_without_offset_m, b.max_abs_error_without_offset_m);
  EXPECT_EQ(a.W_b, b.W_b);
  EXPECT_EQ(a.W_r, b.W_r);
  for (auto [x, y] : {std::pair{a.vc, b.vc}, std::pair{a.vc_end, b.vc_end}, std::pair{a.vc_plant, b.vc_plant}}) {
    EXPECT_EQ(x.max_abs, y.max_abs);
    EXPECT_EQ(x.rms, y.rms);
  }
  EXPECT_EQ(a.max_abs_drift, b.max_abs_drift);
  EXPECT_EQ(a.final_abs_drift, b.final_abs_drift);
  EXPECT_EQ(a.rms_drift, b.rms_drift);
  EXPECT_EQ(a.max_rcm_error_m, b.max_rcm_error_m);
  EXPECT_EQ(a.rms_rcm_error_m, b.rms_rcm_error_m);
  EXPECT_EQ(a.min_joint_margin_rad, b.min_joint_margin_rad);
  EXPECT_EQ(a.max_velocity_ratio, b.max_velocity_ratio);
  EXPECT_EQ(a.max_abs_command_radps, b.max_abs_command_radps);
  EXPECT_EQ(a.rms_command_change_radps, b.rms_command_change_radps);
  EXPECT_EQ(a.solve_us.median_us, b.solve_us.median_us);
  EXPECT_EQ(a.solve_us.p99_us, b.solve_us.p99_us);
  EXPECT_EQ(a.solve_us.max_us, b.solve_us.max_us);
  EXPECT_EQ(a.status_counts, b.status_counts);
  EXPECT_EQ(a.guard_clipped_steps, b.guard_clipped_steps);
  EXPECT_EQ(a.iterations_max, b.iterations_max);
  EXPECT_EQ(a.orientation.present, b.orientation.present);
  EXPECT_TRUE(same3(a.orientation.ise, b.orientation.ise) && same3(a.orientation.iae, b.orientation.iae) &&
              same3(a.orientation.itae, b.orientation.itae) && same3(a.orientation.itse, b.orientation.itse) &&
              same3(a.orientation.l2, b.orientation.l2) &&
              same3(a.orientation.max_abs_error_axis_rad, b.orientation.max_abs_error_axis_rad));
  EXPECT_EQ(a.orientation.max_angle_error_rad, b.orientation.max_angle_error_rad);
  EXPECT_EQ(a.orientation.iae_angle, b.orientation.iae_angle);
  EXPECT_EQ(a.obstacles.names, b.obstacles.names);
  EXPECT_EQ(a.obstacles.min_distance_m, b.obstacles.min_distance_m);
  EXPECT_EQ(a.obstacles.min_over_pairs_m, b.obstacles.min_over_pairs_m);
  EXPECT_EQ(a.obstacles.required_m, b.obstacles.required_m);
  EXPECT_EQ(a.obstacles.rows_below_required, b.obstacles.rows_below_required);
}

}  // namespace holotrack::test
