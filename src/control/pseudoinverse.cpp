#include "holotrack/control/pseudoinverse.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace holotrack::control {

Pseudoinverse::Pseudoinverse(int rows, int cols, PseudoinverseSettings settings)
    : settings_(settings),
      rows_(rows),
      cols_(cols),
      small_(std::clamp(std::min(rows, cols), 1, int(max_small_side))),
      big_(std::max({rows, cols, 1})),
      wide_(rows <= cols),
      qr_(big_, small_),
      r_(Small::Zero(small_, small_)),
      r_inverse_(Small::Zero(small_, small_)),
      svd_(small_, small_, Eigen::ComputeFullU | Eigen::ComputeFullV),
      inverse_filter_(SmallVector::Zero(small_)),
      projector_filter_(SmallVector::Zero(small_)),
      small_work_(SmallVector::Zero(small_)),
      big_work_(Eigen::MatrixXd::Zero(big_, 1)),
      householder_work_(Eigen::VectorXd::Zero(1)) {
  if (rows < 1 || cols < 1 || std::min(rows, cols) > max_small_side)
    throw std::invalid_argument("Pseudoinverse: need rows, cols >= 1 and min(rows, cols) <= 6");
  if (!(settings.tolerance > 0.0 && settings.tolerance < 1.0) ||
      !(settings.damping_ratio >= 0.0 && settings.damping_ratio < 1.0))
    throw std::invalid_argument("Pseudoinverse: tolerance in (0, 1) and damping_ratio in [0, 1) expected");
}

void Pseudoinverse::compute(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  valid_ = J.allFinite();
  fast_ = false;
  rank_ = 0;
  lambda_ = 0.0;
  inverse_filter_.setZero();
  projector_filter_.setZero();
  if (!valid_) return;
  if (wide_)
    qr_.compute(J.transpose());  // J^T = Q R, J = R^T Q^T
  else
    qr_.compute(J);  // J = Q R
  r_ = qr_.matrixQR().topLeftCorner(small_, small_).triangularView<Eigen::Upper>();
  // Fast path: s_min / s_max >= 1 / (|R|_F |R^-1|_F), so a small bound certifies the exact inverse.
  if ((r_.diagonal().array() != 0.0).all()) {
    r_inverse_.setIdentity();
    r_.triangularView<Eigen::Upper>().solveInPlace(r_inverse_);
    const double threshold = settings_.damping_ratio > 0.0 ? settings_.damping_ratio : settings_.tolerance;
    const double bound = 1.0 / (r_.norm() * r_inverse_.norm());
    if (std::isfinite(bound) && bound >= threshold) {
      fast_ = true;
      rank_ = small_;
      return;
    }
  }
  svd_.compute(r_, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd_.singularValues();
  const double sigma_max = s[0], sigma_min = s[small_ - 1];
  if (!(sigma_max > 0.0)) return;  // J = 0: everything dropped
  const double eps = settings_.damping_ratio * sigma_max;
  const double lambda2 = sigma_min < eps ? (1.0 - (sigma_min / eps) * (sigma_min / eps)) * eps * eps : 0.0;
  lambda_ = std::sqrt(lambda2);
  for (int i = 0; i < small_; ++i) {
    if (s[i] < settings_.tolerance * sigma_max) continue;  // dropped
    ++rank_;
    inverse_filter_[i] = s[i] / (s[i] * s[i] + lambda2);
    projector_filter_[i] = 1.0;  // exact projector: null-space motion never leaks into the task
  }
}

void Pseudoinverse::solve(const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> x) const {
  if (!valid_) {
    x.setZero();
    return;
  }
  if (fast_) {
    if (wide_) {
      // J = R^T Q^T: x = Q [R^-T y; 0].
      big_work_.col(0).head(small_).noalias() = r_inverse_.transpose() * y;
      big_work_.col(0).tail(big_ - small_).setZero();
      qr_.householderQ().applyThisOnTheLeft(big_work_, householder_work_);
      x = big_work_.col(0);
    } else {
      // J = Q R: x = R^-1 (Q^T y)_1..small.
      big_work_ = y;
      qr_.householderQ().adjoint().applyThisOnTheLeft(big_work_, householder_work_);
      x.noalias() = r_inverse_ * big_work_.col(0).head(small_);
    }
    return;
  }
  const auto& U = svd_.matrixU();
  const auto& V = svd_.matrixV();
  if (wide_) {
    // J = V S U^T Q^T: x = Q [U F V^T y; 0].
    small_work_.noalias() = V.transpose() * y;
    small_work_.array() *= inverse_filter_.array();
    big_work_.col(0).head(small_).noalias() = U * small_work_;
    big_work_.col(0).tail(big_ - small_).setZero();
    qr_.householderQ().applyThisOnTheLeft(big_work_, householder_work_);
    x = big_work_.col(0);
  } else {
    // J = Q U S V^T: x = V F U^T (Q^T y)_1..small.
    big_work_ = y;
    qr_.householderQ().adjoint().applyThisOnTheLeft(big_work_, householder_work_);
    small_work_.noalias() = U.transpose() * big_work_.col(0).head(small_);
    small_work_.array() *= inverse_filter_.array();
    x.noalias() = V * small_work_;
  }
}

void Pseudoinverse::project_to_null_space(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                          Eigen::Ref<Eigen::VectorXd> x) const {
  if (!valid_) {
    x.setZero();
    return;
  }
  if (fast_) {
    if (wide_) {
      // J^+ J = Q1 Q1^T.
      big_work_ = mu;
      qr_.householderQ().adjoint().applyThisOnTheLeft(big_work_, householder_work_);
      big_work_.col(0).tail(big_ - small_).setZero();
      qr_.householderQ().applyThisOnTheLeft(big_work_, householder_work_);
      x = mu - big_work_.col(0);
    } else {
      x.setZero();  // full column rank: the null space is {0}
    }
    return;
  }
  const auto& U = svd_.matrixU();
  const auto& V = svd_.matrixV();
  if (wide_) {
    // J^+ J = Q [U P U^T 0; 0 0] Q^T, P = 1 on kept directions.
    big_work_ = mu;
    qr_.householderQ().adjoint().applyThisOnTheLeft(big_work_, householder_work_);
    small_work_.noalias() = U.transpose() * big_work_.col(0).head(small_);
    small_work_.array() *= projector_filter_.array();
    big_work_.col(0).head(small_).noalias() = U * small_work_;
    big_work_.col(0).tail(big_ - small_).setZero();
    qr_.householderQ().applyThisOnTheLeft(big_work_, householder_work_);
    x = mu - big_work_.col(0);
  } else {
    // J^+ J = V P V^T (cols x cols, small = cols).
    small_work_.noalias() = V.transpose() * mu;
    small_work_.array() *= projector_filter_.array();
    big_work_.col(0).head(small_).noalias() = V * small_work_;
    x = mu - big_work_.col(0).head(small_);
  }
}

}  // namespace holotrack::control
