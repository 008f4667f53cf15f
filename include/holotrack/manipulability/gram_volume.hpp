#pragma once
// w = sqrt(det(G)) with G the Gram matrix of the smaller side of J (J J^T when J is wide, J^T J when tall),
// and the matrix X with dw = w <X, dJ>_F, so that every partial derivative is one Frobenius product.
// This is eq 2.49 for wide J; for a tall J (more task rows than freedoms) det(J J^T) = 0 identically
// and the volume of the columns, sqrt(det(J^T J)), is the meaningful index.
// Computed from a Householder QR of the tall side, M = Q1 R: w = |prod R_ii| and X = (R^-1 Q1^T)^(T),
// so w X stays bounded near singularities (w / R_kk = the product of the other pivots) instead of
// squaring the conditioning as a factorisation of G would. Three-row Gram matrices with
// det(G) > 1e-3 (tr G / 3)^3 (well conditioned, where squaring costs little) take a closed-form path.
#include <Eigen/Core>
#include <Eigen/QR>

namespace holotrack::manipulability {

class GramVolume {
 public:
  GramVolume(int rows, int cols);
  // Returns w; when with_dual, dual() holds X (rows x cols). An exactly zero pivot gives w = 0 and X = 0.
  // No allocation.
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J, bool with_dual);
  const Eigen::MatrixXd& dual() const { return dual_; }
  // dw for a derivative dJ of J: w * <X, dJ>_F.
  double derivative(double w, const Eigen::Ref<const Eigen::MatrixXd>& dJ) const { return w * dual_.cwiseProduct(dJ).sum(); }

 private:
  bool wide_;
  int small_, big_;
  Eigen::MatrixXd qr_;     // Householder QR of the tall side (big x small), reflectors below the diagonal
  Eigen::VectorXd tau_;
  Eigen::MatrixXd q1_t_;  // Q1^T, then R^-1 Q1^T (small x big)
  Eigen::MatrixXd q1_;    // Q1 (big x small)
  Eigen::MatrixXd dual_;
};

}  // namespace holotrack::manipulability
