#pragma once
// w = sqrt(det(G)) with G the Gram matrix of the smaller side of J (J J^T when J is wide, J^T J when tall),
// and the matrix X with dw = w <X, dJ>_F, so that every partial derivative is one Frobenius product.
// This is eq 2.49 for wide J; for a tall J (more task rows than freedoms) det(J J^T) = 0 identically
// and the volume of the columns, sqrt(det(J^T J)), is the meaningful index.
// The one implementation of the volume and its gradient weights in holotrack (Yoshikawa's index of
// indexes.hpp is this class with a rank tolerance): a Householder QR of the tall side, M = Q1 R, gives
// w = |prod R_ii| and the weighted dual G = w X = sign(det R) adj(R) Q1^T (wide; its transpose for tall),
// with the adjugate of the triangular R formed without any division, so G stays bounded and continuous at
// and across singularities instead of squaring the conditioning as a factorisation of G would.
// X = G / w where w > 0. Three-row Gram matrices with det(G) > 1e-3 (tr G / 3)^3 (well conditioned, where
// squaring costs little) take a closed-form path for w and X.
#include <Eigen/Core>

namespace holotrack::manipulability {

class GramVolume {
 public:
  GramVolume() : GramVolume(0, 0) {}
  GramVolume(int rows, int cols);
  int rows() const { return wide_ ? small_ : big_; }
  int cols() const { return wide_ ? big_ : small_; }

  // Returns w; when with_dual, dual() holds X (rows x cols). An exactly zero pivot gives w = 0 and X = 0.
  // No allocation.
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J, bool with_dual);
  const Eigen::MatrixXd& dual() const { return dual_; }
  // dw for a derivative dJ of J: w * <X, dJ>_F.
  double derivative(double w, const Eigen::Ref<const Eigen::MatrixXd>& dJ) const {
    return w * dual_.cwiseProduct(dJ).sum();
  }

  // The QR route only, with G = w X: returns w = |prod R_ii|, or 0 when some |R_ii| <= rank_tolerance (rank
  // deficient to working precision); when with_weights, tall_side_weights() holds G laid out along the tall
  // side (G^T for wide J, G for tall J: big x small), computed from the adjugate whatever w is, so that
  // dw = <G, dJ>_F is the exact gradient for w > 0 and its one-sided limit at a rank-(k-1) J (indexes.hpp,
  // yoshikawa_with_gradient). No allocation.
  double compute_weighted(const Eigen::Ref<const Eigen::MatrixXd>& J, double rank_tolerance, bool with_weights);
  const Eigen::MatrixXd& tall_side_weights() const { return q1_adj_; }

 private:
  double factor(const Eigen::Ref<const Eigen::MatrixXd>& J);  // QR of the tall side into qr_, tau_; |prod R_ii|
  void weights();                                             // q1_adj_ from qr_, tau_

  bool wide_;
  int small_, big_;
  Eigen::MatrixXd qr_;  // Householder QR of the tall side (big x small), reflectors below the diagonal
  Eigen::VectorXd tau_;
  Eigen::MatrixXd adjugate_;  // adj(R), small x small, upper triangular
  Eigen::MatrixXd q1_adj_;    // sign(det R) Q1 adj(R)^T (big x small): G^T for wide J, G for tall
  Eigen::MatrixXd dual_;      // X (rows x cols)
};

}  // namespace holotrack::manipulability
