// The orientation part of the performance indexes (full pose): eqs 4.2-4.6 on the wrapped RPY error.

#include "holotrack/analysis/metrics.hpp"

namespace holotrack::analysis {

OrientationMetrics compute_orientation_metrics(const sim::Log& log) {
  OrientationMetrics m;
  if (!log.has_orientation() || log.rows() == 0) return m;
  m.present = true;
  const Eigen::VectorXd& t = log.t_s;
  const AxisIntegrals rpy = axis_integrals(t, log.e_rpy_rad);  // eqs 4.2-4.6 per RPY angle
  m.ise = rpy.ise, m.iae = rpy.iae, m.itae = rpy.itae, m.itse = rpy.itse, m.l2 = rpy.l2;
  m.max_abs_error_axis_rad = rpy.max_abs;
  m.max_angle_error_rad = log.angle_error_rad.maxCoeff();
  m.iae_angle = trapezoid(t, log.angle_error_rad);
  return m;
}

}  // namespace holotrack::analysis
