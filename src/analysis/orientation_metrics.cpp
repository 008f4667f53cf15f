// The orientation part of the performance indexes (full pose): eqs 4.2-4.6 on the wrapped RPY error.
#include <cmath>

#include "holotrack/analysis/metrics.hpp"

namespace holotrack::analysis {

OrientationMetrics compute_orientation_metrics(const sim::Log& log) {
  OrientationMetrics m;
  if (!log.has_orientation() || log.rows() == 0) return m;
  m.present = true;
  const Eigen::VectorXd& t = log.t_s;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd e = log.e_rpy_rad.row(axis).transpose();
    const Eigen::VectorXd e2 = e.array().square();
    const Eigen::VectorXd abs_e = e.array().abs();
    m.ise[axis] = trapezoid(t, e2);                                     // eq 4.2
    m.iae[axis] = trapezoid(t, abs_e);                                  // eq 4.3
    m.itae[axis] = trapezoid(t, (t.array() * abs_e.array()).matrix());  // eq 4.4
    m.itse[axis] = trapezoid(t, (t.array() * e2.array()).matrix());     // eq 4.5 (with t)
    m.l2[axis] = std::sqrt(e2.sum());                                   // eq 4.6
    m.max_abs_error_axis_rad[axis] = abs_e.maxCoeff();
  }
  m.max_angle_error_rad = log.angle_error_rad.maxCoeff();
  m.iae_angle = trapezoid(t, log.angle_error_rad);
  return m;
}

}  // namespace holotrack::analysis
