#pragma once
// A lower-triangular inverse factor F of a symmetric positive definite B: F' B F = I, i.e. F F' = B^-1 with F the
// Cholesky factor of B^-1. DenseQp::solve_with_inverse_factor takes it in place of its own L^-T; being lower
// triangular, F' a has the trailing zeros of a, which makes adding staircase constraint rows (a row of stage k that
// reaches stages 0..k only, as in a condensed multi-stage program) cheap.
//
// factorise(): from scratch, O(n^3): P B P = L L' (P reverses the order), F = P L^-T P.
// bfgs_update(): F for the BFGS update of B along (s, y) in O(n^2), without B:
//   B+ = B - B s s' B / s'Bs + y y' / s'y   <=>   B+^-1 = V' B^-1 V + rho s s',  V = I - rho y s',  rho = 1 / s'y,
// so B+^-1 = M M' with M = [F - rho s (F'y)', sqrt(rho) s] = [F, 0] + s z', z = [-rho F'y; sqrt(rho)]. M is brought
// back to lower-triangular form by column rotations, the QR update of Golub & Van Loan (Matrix Computations,
// 4th ed., 6.5.1) applied to M': rotations fold z into its first entry (M becomes lower Hessenberg), the rank-one
// term is added to the first column, and rotations clear the superdiagonal.
//
// Real-time use: the constructor allocates; factorise() and bfgs_update() allocate nothing and throw nothing.
#include <Eigen/Core>

namespace holotrack::solvers {

// W = L^-T (upper triangular) for B = L L': L (n x n) holds B's lower triangle on entry and its Cholesky factor on
// exit, W (n x n) receives the inverse, by the column sweep of LINPACK's dtrdi (n^3 / 3 flops). False, W unusable,
// when B is not numerically positive definite (Cholesky fails or a pivot^2 <= 16 n eps max(B_ii)) or not finite.
// DenseQp's start factor and LowerInverseFactor::factorise's. Allocates nothing.
bool cholesky_inverse_transpose(Eigen::Ref<Eigen::MatrixXd> L, Eigen::Ref<Eigen::MatrixXd> W) noexcept;

class LowerInverseFactor {
 public:
  explicit LowerInverseFactor(int n_max);

  // F from B (n = B.rows() <= n_max; the lower triangle of B is read). False, and F unusable, when B is not
  // numerically positive definite (cholesky_inverse_transpose's test).
  bool factorise(const Eigen::Ref<const Eigen::MatrixXd>& B) noexcept;
  // F for the BFGS update of B along step s and gradient change y (size n), which must have s'y > 0
  // (e.g. Powell-damped). False, leaving F unusable, when s'y <= 0 or a diagonal entry of the result is zero or
  // not finite; the caller then factorises again.
  bool bfgs_update(const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;

  int size() const { return n_; }
  // n x n, lower triangular (exact zeros above the diagonal).
  auto matrix() const { return F_.topLeftCorner(n_, n_); }

 private:
  void rotate_columns(int a, int b, int first_row, double c, double s) noexcept;

  int n_max_, n_ = 0;
  Eigen::MatrixXd F_;     // n_max x (n_max + 1): F and the work column of M
  Eigen::MatrixXd work_;  // n_max x n_max: the reversed B and its Cholesky factor
  Eigen::VectorXd z_;
};

}  // namespace holotrack::solvers
