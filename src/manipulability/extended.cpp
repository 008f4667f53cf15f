// Extended manipulability with joint-limit penalties (eqs 2.62-2.66, from [77]).
#include <algorithm>
#include <cmath>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_range(double q, double lower, double upper, bool allow_locked) {
  if (std::isnan(q) || std::isnan(lower) || std::isnan(upper) || lower > upper || (!allow_locked && lower == upper))
    throw Error({"", 0, "joint_limits"}, "expected lower " + std::string(allow_locked ? "<=" : "<") +
                                             " upper and a number q, got lower " + std::to_string(lower) + ", upper " +
                                             std::to_string(upper) + ", q " + std::to_string(q));
}

}  // namespace

double joint_limit_potential(double q, double lower, double upper) {
  check_range(q, lower, upper, false);
  if (q <= lower || q >= upper) return kInf;
  const double range = upper - lower;
  return range * range / (4.0 * (upper - q) * (q - lower));
}

double joint_limit_potential_gradient(double q, double lower, double upper) {
  check_range(q, lower, upper, false);
  if (q <= lower) return -kInf;
  if (q >= upper) return kInf;
  const double range = upper - lower, a = upper - q, b = q - lower;
  return range * range * (2.0 * q - upper - lower) / (4.0 * a * a * b * b);  // eq 2.62, numerator corrected
}

JointLimitPenalty joint_limit_penalties(double q, double lower, double upper) {
  check_range(q, lower, upper, true);
  if (lower == upper) return {0.0, 0.0};  // a locked joint cannot move either way
  const double penalty = 1.0 / std::sqrt(1.0 + std::abs(joint_limit_potential_gradient(q, lower, upper)));
  if (std::abs(q - lower) > std::abs(upper - q)) return {1.0, penalty};  // eqs 2.63-2.64: nearer the upper limit
  return {penalty, 1.0};
}

void extended_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& lower,
                       const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::MatrixXd> J_em) {
  const Eigen::Index n = J.cols();
  if (q.size() != n || qd.size() != n || lower.size() != n || upper.size() != n || J_em.rows() != J.rows() ||
      J_em.cols() != n)
    throw Error({"", 0, "extended_jacobian"},
                "expected q, qd, lower, upper of size " + std::to_string(n) + " and J_em of the size of J");
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimitPenalty p = joint_limit_penalties(q[i], lower[i], upper[i]);
    const double factor = qd[i] < 0.0 ? p.negative : qd[i] > 0.0 ? p.positive : std::min(p.negative, p.positive);
    J_em.col(i) = factor * J.col(i);  // eq 2.65, column i: the penalty belongs to joint i
  }
}

double extended_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& lower,
                               const Eigen::Ref<const Eigen::VectorXd>& upper) {
  Eigen::MatrixXd J_em(J.rows(), J.cols());
  extended_jacobian(J, q, qd, lower, upper, J_em);
  return yoshikawa(J_em);  // eq 2.66
}

}  // namespace holotrack::manipulability
