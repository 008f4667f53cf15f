#include "holotrack/task/waypoint_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/task/problem_rules.hpp"

namespace holotrack::task {

WaypointTrajectory::WaypointTrajectory(const std::vector<Waypoint>& waypoints, const Eigen::Vector3d& origin_m) {
  auto key = [](std::size_t k) { return "waypoints[" + std::to_string(k + 1) + "]"; };
  for (std::size_t k = 0; k < waypoints.size(); ++k)
    if (!std::isfinite(waypoints[k].t_s) || !waypoints[k].position_m.allFinite())
      throw Error({"", 0, key(k)}, "expected finite time and position");
  if (const auto bad = waypoints_problem(waypoints))
    throw Error({"", 0, bad->row ? key(*bad->row) : "waypoints"}, bad->message);
  const auto n = static_cast<Eigen::Index>(waypoints.size());
  t_.resize(waypoints.size());
  p_.resize(3, n);
  accel_ = Eigen::Matrix3Xd::Zero(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    t_[static_cast<std::size_t>(k)] = waypoints[static_cast<std::size_t>(k)].t_s;
    p_.col(k) = origin_m + waypoints[static_cast<std::size_t>(k)].position_m;
  }
  if (n < 2) return;

  // Second derivatives M_k of the clamped cubic spline (s'(t_0) = s'(t_{n-1}) = 0): the tridiagonal system
  //   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (d_k - d_{k-1}),  d_k = (p_{k+1} - p_k) / h_k,
  // with the end rows 2 h_0 M_0 + h_0 M_1 = 6 d_0 and h_{n-2} M_{n-2} + 2 h_{n-2} M_{n-1} = -6 d_{n-2}.
  // Strictly diagonally dominant, so the Thomas algorithm needs no pivoting.
  std::vector<double> h(static_cast<std::size_t>(n - 1));
  for (Eigen::Index k = 0; k + 1 < n; ++k)
    h[static_cast<std::size_t>(k)] = t_[static_cast<std::size_t>(k + 1)] - t_[static_cast<std::size_t>(k)];
  auto H = [&](Eigen::Index k) { return h[static_cast<std::size_t>(k)]; };
  Eigen::VectorXd sub(n), diag(n), sup(n);
  Eigen::Matrix3Xd rhs(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const bool first = k == 0, last = k == n - 1;
    sub[k] = first ? 0.0 : H(k - 1);
    sup[k] = last ? 0.0 : H(k);
    diag[k] = 2.0 * ((first ? 0.0 : H(k - 1)) + (last ? 0.0 : H(k)));
    const Eigen::Vector3d d_right =
        last ? Eigen::Vector3d::Zero() : Eigen::Vector3d((p_.col(k + 1) - p_.col(k)) / H(k));
    const Eigen::Vector3d d_left =
        first ? Eigen::Vector3d::Zero() : Eigen::Vector3d((p_.col(k) - p_.col(k - 1)) / H(k - 1));
    rhs.col(k) = 6.0 * (d_right - d_left);  // end slopes are zero, so the end rows have the same form
  }
  for (Eigen::Index k = 1; k < n; ++k) {
    const double factor = sub[k] / diag[k - 1];
    diag[k] -= factor * sup[k - 1];
    rhs.col(k) -= factor * rhs.col(k - 1);
  }
  accel_.col(n - 1) = rhs.col(n - 1) / diag[n - 1];
  for (Eigen::Index k = n - 2; k >= 0; --k) accel_.col(k) = (rhs.col(k) - sup[k] * accel_.col(k + 1)) / diag[k];
}

void WaypointTrajectory::evaluate(double t_s, Eigen::Ref<Eigen::Vector3d> position_m,
                                  Eigen::Ref<Eigen::Vector3d> velocity_mps) const {
  const auto n = static_cast<Eigen::Index>(t_.size());
  if (n == 1 || !(t_s > t_.front()) || t_s >= t_.back()) {  // held outside the knots (NaN t: the first point)
    position_m = (n > 1 && t_s >= t_.back()) ? p_.col(n - 1) : p_.col(0);
    velocity_mps.setZero();
    return;
  }
  // The interval [t_k, t_{k+1}) holding t_s.
  const auto k = static_cast<Eigen::Index>(std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin()) - 1;
  const double t0 = t_[static_cast<std::size_t>(k)], h = t_[static_cast<std::size_t>(k + 1)] - t0;
  const double b = (t_s - t0) / h, a = 1.0 - b;
  // s = a p_k + b p_{k+1} + ((a^3 - a) M_k + (b^3 - b) M_{k+1}) h^2 / 6, and its derivative in t.
  position_m = a * p_.col(k) + b * p_.col(k + 1) +
               ((a * a * a - a) * accel_.col(k) + (b * b * b - b) * accel_.col(k + 1)) * (h * h / 6.0);
  velocity_mps = (p_.col(k + 1) - p_.col(k)) / h +
                 ((1.0 - 3.0 * a * a) * accel_.col(k) + (3.0 * b * b - 1.0) * accel_.col(k + 1)) * (h / 6.0);
}

}  // namespace holotrack::task
