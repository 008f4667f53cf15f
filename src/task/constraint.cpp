#include "holotrack/task/constraint.hpp"

#include <Eigen/QR>
#include <cmath>

#include "holotrack/task/problem_rules.hpp"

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

std::optional<RuleProblem> constraint_problem(const HolonomicConstraint& c, bool position_only) {
  const int m = c.rows();
  const int b = c.frame();
  auto at = [](FieldPath path, std::string message) { return RuleProblem{std::move(path), std::move(message)}; };
  if (c.D.cols() != 6) return at({{"D"}}, "expected rows of 6 columns [v; omega]");
  if (m < 1) return at({{"D"}}, "expected at least one row");
  if (!c.D.allFinite()) return at({{"D"}}, "NaN or infinite value");
  if (m >= 6) return at({{"D"}}, "expected m < 6 rows (thesis 2.5), got " + std::to_string(m));
  if (m >= b)
    return at({{"point"}}, "expected m < b (thesis 2.5): " + std::to_string(m) + " rows on frame " + std::to_string(b) +
                               " leave no freedom before the constraint");
  for (int r = 0; r < m; ++r) {
    const auto row = c.D.row(r);
    const FieldPath path{{"D", r}};
    if (std::abs(row.norm() - 1.0) > 1e-9)
      return at(path, "expected a unit row, norm is " + std::to_string(row.norm()));
    const bool displacement = row.tail<3>().isZero(0.0), rotation = row.head<3>().isZero(0.0);
    if (!displacement && !rotation)
      return at(path, "a row is either a displacement (first 3 columns) or a rotation (last 3), not both");
    if (position_only && !displacement) return at(path, "rotation row in a position-only task");
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(c.D.transpose());
  qr.setThreshold(1e-9);
  if (qr.rank() < m) return at({{"D"}}, "rows are linearly dependent");
  if (c.vd.offset.size() != m || c.vd.amplitude.size() != m)
    return at({{"vd"}}, "expected " + std::to_string(m) + " values (one per row of D)");
  if (!c.vd.offset.allFinite() || !c.vd.amplitude.allFinite() || !std::isfinite(c.vd.omega_radps) ||
      !std::isfinite(c.vd.phase_rad))
    return at({{"vd"}}, "NaN or infinite value");
  return std::nullopt;
}

}  // namespace holotrack::task
