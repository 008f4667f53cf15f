// The metrics of a run row by row (running_metrics.hpp): what compute_metrics computes, as running sums.
#include <algorithm>
#include <cmath>

#include "holotrack/analysis/running_metrics.hpp"

namespace holotrack::analysis {
namespace {

// A row counts as below d_s when a pair is closer than d_s by more than this (m): the velocity damper approaches d_s
// asymptotically and the SQP meets d >= d_s to its tolerance, so rounding must not count.
constexpr double kBelowTolerance_m = 1e-4;

// The first value, then the larger (smaller) one: maxCoeff (minCoeff) of the values fed, NaN aside.
void keep_max(double& m, double x, bool first) { m = first ? x : std::max(m, x); }
void keep_min(double& m, double x, bool first) { m = first ? x : std::min(m, x); }

}  // namespace

ConstraintError MetricsSink::ErrorSums::value(std::int64_t count) const {
  ConstraintError out;
  if (squares.count() == 0) return out;
  out.max_abs = max_abs;
  out.rms = std::sqrt(squares.value() / static_cast<double>(count));
  return out;
}

MetricsSink::MetricsSink(SampleStore* solve_times) : samples_(solve_times ? solve_times : &own_samples_) {}

void MetricsSink::begin(const sim::LogHeader& header) {
  header_ = header;
  u_prev_ = Eigen::VectorXd::Zero(header.dof);
  min_distance_m_.assign(header.distance_names.size(), 0.0);
}

void MetricsSink::record(const sim::LogRow& row) {
  const bool first = rows_ == 0;
  if (first) t_first_s_ = row.t_s;
  t_last_s_ = row.t_s;
  position_.add(row.t_s, row.e_m);  // eqs 4.2-4.6
  keep_max(max_error_norm_m_, Eigen::Map<const Eigen::Matrix3Xd>(row.e_m.data(), 3, 1).colwise().norm()(0), first);
  keep_max(max_abs_error_without_offset_m_, (row.e_m + row.d_m).cwiseAbs().maxCoeff(), first);
  w_b_.add(row.t_s, row.w_b);  // eq 4.13
  w_r_.add(row.t_s, row.w_r);  // eq 4.14
  // v_c - v_d over the constraint rows, in the order of the log's column-major arrays.
  auto errors = [&](ErrorSums& sums, const Eigen::VectorXd& v, const Eigen::VectorXd* reference) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const double d = reference ? v[i] - (*reference)[i] : v[i];
      keep_max(sums.max_abs, std::abs(d), sums.squares.count() == 0);
      sums.squares.add(d * d);
    }
  };
  errors(vc_, row.vc, &row.vd);
  errors(vc_end_, row.vc_end, &row.vd);
  errors(vc_plant_, row.vc_plant, &row.vd);
  errors(drift_, row.drift, nullptr);
  if (row.drift.size() > 0) final_abs_drift_ = row.drift.cwiseAbs().maxCoeff();
  if (header_.remote_centre) {
    keep_max(rcm_.max_abs, row.rcm_error_m, rcm_.squares.count() == 0);  // a distance: its own maximum
    rcm_.squares.add(row.rcm_error_m * row.rcm_error_m);
  }
  keep_min(min_joint_margin_rad_, row.min_joint_margin_rad, first);
  for (int i = 0; i < header_.dof; ++i)
    max_velocity_ratio_ = std::max(max_velocity_ratio_, std::abs(row.u_radps[i]) / header_.velocity_max[i]);
  if (header_.dof > 0) keep_max(max_abs_command_radps_, row.u_radps.cwiseAbs().maxCoeff(), first);
  if (!first) errors(command_change_, row.u_radps, &u_prev_);
  u_prev_ = row.u_radps;
  samples_->add(row.solve_us);
  ++status_counts_[static_cast<std::size_t>(row.status)];
  guard_clipped_steps_ += row.guard_clipped ? 1 : 0;
  iterations_max_ = first ? row.iterations : std::max(iterations_max_, row.iterations);
  if (header_.orientation) {
    orientation_.add(row.t_s, row.e_rpy_rad);  // eqs 4.2-4.6 per RPY angle
    keep_max(max_angle_error_rad_, row.angle_error_rad, first);
    angle_iae_.add(row.t_s, row.angle_error_rad);
  }
  if (row.distance_m.size() > 0) {
    for (Eigen::Index k = 0; k < row.distance_m.size(); ++k)
      keep_min(min_distance_m_[static_cast<std::size_t>(k)], row.distance_m[k], first);
    if (row.distance_m.minCoeff() < header_.min_distance_m - kBelowTolerance_m) ++rows_below_required_;
  }
  ++rows_;
}

void MetricsSink::end(int, bool) {}

Metrics MetricsSink::metrics() const {
  Metrics m;
  m.rows = rows_;
  if (rows_ == 0) return m;
  m.duration_s = t_last_s_ - t_first_s_;
  const AxisIntegrals position = position_.value();
  m.ise = position.ise, m.iae = position.iae, m.itae = position.itae, m.itse = position.itse, m.l2 = position.l2;
  m.max_abs_error_axis_m = position.max_abs;
  m.max_abs_error_m = m.max_abs_error_axis_m.maxCoeff();
  m.max_error_norm_m = max_error_norm_m_;
  m.max_abs_error_without_offset_m = max_abs_error_without_offset_m_;
  m.W_b = w_b_.value();
  m.W_r = w_r_.value();
  m.vc = vc_.value(vc_.squares.count());
  m.vc_end = vc_end_.value(vc_end_.squares.count());
  m.vc_plant = vc_plant_.value(vc_plant_.squares.count());
  if (drift_.squares.count() > 0) {
    const ConstraintError drift = drift_.value(drift_.squares.count());
    m.max_abs_drift = drift.max_abs;
    m.final_abs_drift = final_abs_drift_;
    m.rms_drift = drift.rms;
  }
  if (rcm_.squares.count() > 0) {
    const ConstraintError rcm = rcm_.value(rcm_.squares.count());
    m.max_rcm_error_m = rcm.max_abs;
    m.rms_rcm_error_m = rcm.rms;
  }
  m.min_joint_margin_rad = min_joint_margin_rad_;
  m.max_velocity_ratio = max_velocity_ratio_;
  m.max_abs_command_radps = max_abs_command_radps_;
  if (rows_ > 1) m.rms_command_change_radps = command_change_.value(rows_ - 1).rms;  // mean over k >= 1 only
  m.solve_us = solve_time_stats(*samples_);
  m.status_counts = status_counts_;
  m.guard_clipped_steps = guard_clipped_steps_;
  m.iterations_max = iterations_max_;
  if (header_.orientation) {
    OrientationMetrics& o = m.orientation;
    o.present = true;
    const AxisIntegrals rpy = orientation_.value();
    o.ise = rpy.ise, o.iae = rpy.iae, o.itae = rpy.itae, o.itse = rpy.itse, o.l2 = rpy.l2;
    o.max_abs_error_axis_rad = rpy.max_abs;
    o.max_angle_error_rad = max_angle_error_rad_;
    o.iae_angle = angle_iae_.value();
  }
  ObstacleMetrics& obstacles = m.obstacles;
  obstacles.names = header_.distance_names;
  obstacles.required_m = header_.min_distance_m;
  if (!min_distance_m_.empty()) {
    obstacles.min_distance_m = min_distance_m_;
    obstacles.min_over_pairs_m = *std::min_element(min_distance_m_.begin(), min_distance_m_.end());
    obstacles.rows_below_required = rows_below_required_;
  }
  return m;
}

}  // namespace holotrack::analysis
