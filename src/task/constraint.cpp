#include "holotrack/task/constraint.hpp"

#include <Eigen/QR>
#include <cmath>

#include "holotrack/error.hpp"

namespace holotrack::task {

ConstraintVelocity ConstraintVelocity::zero(int rows) {
  return {Eigen::VectorXd::Zero(rows), Eigen::VectorXd::Zero(rows), 0.0, 0.0};
}

bool ConstraintVelocity::is_scleronomic() const { return amplitude.isZero(0.0) || omega_radps == 0.0; }

void ConstraintVelocity::evaluate(double t_s, Eigen::Ref<Eigen::VectorXd> vd) const {
  vd = offset + amplitude * std::sin(omega_radps * t_s + phase_rad);
}

void ConstraintVelocity::integrate(double t0_s, double t1_s, Eigen::Ref<Eigen::VectorXd> displacement) const {
  const double dt = t1_s - t0_s;
  if (omega_radps == 0.0) {
    displacement = (offset + amplitude * std::sin(phase_rad)) * dt;
    return;
  }
  // int sin(w t + phi) dt = (cos(w t0 + phi) - cos(w t1 + phi)) / w
  const double s = (std::cos(omega_radps * t0_s + phase_rad) - std::cos(omega_radps * t1_s + phase_rad)) / omega_radps;
  displacement = offset * dt + amplitude * s;
}

void validate(const HolonomicConstraint& c, bool position_only, const std::string& source) {
  const std::string key = "constraints." + c.name;
  const int m = c.rows();
  const int b = c.frame();
  if (c.D.cols() != 6) throw Error({source, 0, key + ".D"}, "expected rows of 6 columns [v; omega]");
  if (m < 1) throw Error({source, 0, key + ".D"}, "expected at least one row");
  if (!c.D.allFinite()) throw Error({source, 0, key + ".D"}, "NaN or infinite value");
  if (m >= 6) throw Error({source, 0, key + ".D"}, "expected m < 6 rows (thesis 2.5), got " + std::to_string(m));
  if (m >= b)
    throw Error({source, 0, key}, "expected m < b (thesis 2.5): " + std::to_string(m) + " rows on frame " +
                                      std::to_string(b) + " leave no freedom before the constraint");
  for (int r = 0; r < m; ++r) {
    const auto row = c.D.row(r);
    const std::string rkey = key + ".D[" + std::to_string(r + 1) + "]";
    if (std::abs(row.norm() - 1.0) > 1e-9)
      throw Error({source, 0, rkey}, "expected a unit row, norm is " + std::to_string(row.norm()));
    const bool displacement = row.tail<3>().isZero(0.0), rotation = row.head<3>().isZero(0.0);
    if (!displacement && !rotation)
      throw Error({source, 0, rkey},
                  "a row is either a displacement (first 3 columns) or a rotation (last 3), not both");
    if (position_only && !displacement) throw Error({source, 0, rkey}, "rotation row in a position-only task");
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(c.D.transpose());
  qr.setThreshold(1e-9);
  if (qr.rank() < m) throw Error({source, 0, key + ".D"}, "rows are linearly dependent");
  if (c.vd.offset.size() != m || c.vd.amplitude.size() != m)
    throw Error({source, 0, key + ".vd"}, "expected " + std::to_string(m) + " values (one per row of D)");
  if (!c.vd.offset.allFinite() || !c.vd.amplitude.allFinite() || !std::isfinite(c.vd.omega_radps) ||
      !std::isfinite(c.vd.phase_rad))
    throw Error({source, 0, key + ".vd"}, "NaN or infinite value");
}

}  // namespace holotrack::task
