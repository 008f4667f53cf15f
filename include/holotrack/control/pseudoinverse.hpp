#pragma once
// Allocation-free Moore-Penrose pseudo-inverse of a matrix with at most 6 rows (a task Jacobian),
// for x = J^+ y (eq 2.34) and the null-space projection (I - J^+ J) mu (eqs 3.12-3.13, Table 3.4).
//
// Method: a Householder QR of the tall side (J^T = Q R when J is wide, J = Q R when tall), never a Gram
// matrix (no squared conditioning). When the Frobenius condition bound |R|_F |R^-1|_F certifies
// s_min / s_max >= damping_ratio (>= tolerance when damping is off), J^+ and the projector come from Q and
// R^-1 directly (the common, fast case). Otherwise a Jacobi SVD of the small triangular R (at most 6 x 6,
// fixed-capacity storage) gives J = U_J S V_J^T with accurate singular values for the cases below.
//
// At and near singularities, with s_max the largest singular value:
//  * singular values below tolerance * s_max are dropped (rank deficiency; J = 0 gives x = 0);
//  * below eps = damping_ratio * s_max the inverse is damped (damped least squares with variable
//    damping): 1/s becomes s / (s^2 + lambda^2), lambda^2 = (1 - (s_min/eps)^2) eps^2, so lambda grows
//    from 0 (s_min = eps) to eps (s_min -> 0), the filter is continuous at s = eps and |J^+| <= 1/eps.
//    The tracking equality then holds only approximately, J J^+ y != y, in the near-singular direction.
//  * the null-space projector is exact for the kept directions, I - V_k V_k^T (not damped), so a
//    null-space motion never disturbs the task, also near a singularity.
//  * away from singularities (s_min >= eps) both are the exact Moore-Penrose quantities.
//  * a J with NaN or infinite entries gives x = 0 and a zero projection.
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace holotrack::control {

struct PseudoinverseSettings {
  double tolerance = 1e-9;      // singular values below tolerance * s_max are dropped
  double damping_ratio = 1e-3;  // damp when s_min < damping_ratio * s_max; 0 disables damping
};

class Pseudoinverse {
 public:
  static constexpr int max_small_side = 6;

  // For rows x cols matrices, min(rows, cols) <= 6. Allocates every buffer (throws std::invalid_argument on bad sizes).
  Pseudoinverse(int rows, int cols, PseudoinverseSettings settings = {});

  // Factorises J (rows x cols as constructed). No allocation, no throw.
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& J);
  // x = J^+ y (y: rows, x: cols). No allocation.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> x) const;
  // x = (I - J^+ J) mu (mu, x: cols; may alias). No allocation.
  void project_to_null_space(const Eigen::Ref<const Eigen::VectorXd>& mu, Eigen::Ref<Eigen::VectorXd> x) const;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int rank() const { return rank_; }          // singular values kept
  double damping() const { return lambda_; }  // lambda, 0 away from singularities
  bool used_svd() const { return !fast_; }    // the conditioning bound did not suffice
  const PseudoinverseSettings& settings() const { return settings_; }

 private:
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_small_side, max_small_side>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_small_side, 1>;

  PseudoinverseSettings settings_;
  int rows_, cols_, small_, big_;
  bool wide_;
  bool valid_ = false, fast_ = false;
  int rank_ = 0;
  double lambda_ = 0.0;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;                // of the tall side (big x small)
  Small r_;                                                 // its triangular factor R
  Small r_inverse_;                                         // R^-1 (fast path)
  Eigen::JacobiSVD<Small, Eigen::NoQRPreconditioner> svd_;  // R = U S V^T
  SmallVector inverse_filter_, projector_filter_;           // s / (s^2 + lambda^2); 1 for kept, 0 for dropped
  mutable SmallVector small_work_;
  // big x 1 as a matrix: Eigen applies Householder sequences to vector types through heap temporaries,
  // to one-column matrices without.
  mutable Eigen::MatrixXd big_work_;
  mutable Eigen::VectorXd householder_work_;  // 1
};

}  // namespace holotrack::control
