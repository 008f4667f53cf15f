#include "holotrack/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "holotrack/analysis/running_metrics.hpp"

namespace holotrack::analysis {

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
  MetricsSink sink;
  sink.begin(sim::header_of(log));
  sim::LogRow row(sim::header_of(log));
  for (int k = 0; k < log.rows(); ++k) {
    sim::read_row(log, k, row);
    sink.record(row);
  }
  sink.end(log.rows(), log.partial);
  return sink.metrics();
}

}  // namespace holotrack::analysis
