#pragma once
// Exact, allocation-free gradients of the manipulability indexes of indexes.hpp (thesis 2.6), for objectives
// of the SQP (control/index_objectives.hpp, docs/methods.md "SQP objectives").
//
// Every index here is a function f(J(q)) (plus q itself for the joint-limit penalties), and every gradient is
// written as df/dq_j = <X, dJ/dq_j>_F (+ an explicit term in q), with X a k x n matrix formed once: the n
// derivatives are then one contraction (contract_derivatives). J is k x n (the rows already selected, e.g.
// J.topRows(3) for position only), dJ is k x n*n with block j = dJ/dq_j of the same rows
// (kinematics::point_jacobian_derivatives).
// Each class holds the buffers of one size (rows, joints), set in its constructor: compute() allocates nothing
// and throws nothing. A size mismatch (a programming error) returns NaN and fills grad with NaN.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <span>
#include <vector>

#include "holotrack/manipulability/gram_volume.hpp"

namespace holotrack::manipulability {

// grad_j = <X, dJ_j>_F over the k rows and n columns of X (dJ: k x n*n, block j = dJ/dq_j). No allocation.
void contract_derivatives(const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                          Eigen::Ref<Eigen::VectorXd> grad);

// ---------------------------------------------------------------------------------------------
// Velocity ellipsoid axes (thesis 2.6, [69]): the semi-axes are the singular values sigma_1 >= ... >= sigma_k
// of J (k <= n). For a simple singular value sigma_i with singular vectors u_i, v_i (J v_i = sigma_i u_i),
//   d sigma_i / dq_j = u_i^T (dJ/dq_j) v_i,   i.e. X = u_i v_i^T.
// At a repeated singular value (sigma_i = sigma_i+1) sigma_i is not differentiable: the smallest is then the
// minimum of two smooth branches, with a kink. The SVD returns one pair of the (rotatable) singular vectors,
// and the result is the derivative along one branch: a one-sided derivative and an element of the Clarke
// generalized gradient, bounded, never NaN. At sigma_min = 0 (a singularity) the same holds for |.|.
// Three rows and up to 64 joints (the position task): a Householder QR J^T = Q R in fixed-capacity storage and the
// 3 x 3 SVD R^T = U S W^T, so J = U S (Q W)^T without squaring J (3x faster than the general k x n Jacobi SVD);
// otherwise Eigen's JacobiSVD of J.
// ---------------------------------------------------------------------------------------------
class EllipsoidAxisGradient {
 public:
  EllipsoidAxisGradient(int rows, int cols);
  // sigma_min = sigma_k (the smallest semi-axis; 0 when k > n) and its gradient.
  double min_semi_axis(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                       Eigen::Ref<Eigen::VectorXd> grad);
  // 1 / cond = sigma_min / sigma_max in [0, 1] (1: an isotropic ellipsoid), and its gradient
  // (d sigma_min sigma_max - sigma_min d sigma_max) / sigma_max^2. 0 with a zero gradient when J = 0.
  double inverse_condition(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                           Eigen::Ref<Eigen::VectorXd> grad);

 private:
  bool decompose(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                 const Eigen::Ref<Eigen::VectorXd>& grad);
  static constexpr int kMaxTallRows = 64;
  using Tall = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, kMaxTallRows, 3>;
  bool three_rows() const { return rows_ == 3 && cols_ >= 3 && cols_ <= kMaxTallRows; }
  // Singular value i and its vectors (u_i, v_i) from whichever decomposition ran.
  double sigma(int i) const;
  void add_outer(double scale, int i);  // X += scale u_i v_i^T

  int rows_, cols_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
  Tall tall_, right_;  // J^T and its QR; the right singular vectors Q [W; 0]
  Eigen::HouseholderQR<Tall> qr_;
  Eigen::JacobiSVD<Eigen::Matrix3d> small_svd_;
  Eigen::Matrix<double, 1, 3> householder_work_;
  Eigen::MatrixXd J_, X_;
};

// ---------------------------------------------------------------------------------------------
// Volume of the manipulability polytope (eqs 2.52-2.54) for symmetric joint-velocity limits, in closed form.
// The image of the box |qd_i| <= qd_max_i under J is the zonotope sum_i [-qd_max_i J_:i, qd_max_i J_:i], the
// Minkowski sum of n segments with generators g_i = 2 qd_max_i J_:i, and its k-volume is
//   vol = sum over the k-subsets S of the joints of |det [g_S]|        (k = 3, n = 7: 35 subsets)
// (the zonotope tiles into one parallelotope per subset). Its gradient is a sum of cofactors:
//   d|det G_S| = sign(det G_S) <cof(G_S), dG_S>,  dG_S = 2 diag(qd_max_S) applied to dJ_:S.
// The volume is continuous but only piecewise smooth: |det G_S| has a kink where the k generators of S become
// linearly dependent (a face of the zonotope appears or vanishes); there the subset contributes 0 to the
// gradient (a one-sided choice, bounded). k = 2 or 3 (the planar and the position tasks); other k give NaN.
// Units: those of the rows of J times velocity, to the power k ((m/s)^3 for position rows of revolute joints).
// ---------------------------------------------------------------------------------------------
class ZonotopeVolumeGradient {
 public:
  ZonotopeVolumeGradient(int rows, int cols);
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& qd_max,
                 const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad);

 private:
  int rows_, cols_;
  Eigen::MatrixXd G_, X_;  // generators g_i (k x n), and the weights of the cofactors (k x n)
};

// ---------------------------------------------------------------------------------------------
// Extended manipulability w_em = w(J diag(p(q))) (eqs 2.62-2.66) with its gradient by the chain rule:
//   dw_em/dq_j = <G diag(p), dJ_j> + p'_j <G_:j, J_:j>,   G = w_em (J_em J_em^T)^-1 J_em (yoshikawa_with_gradient)
// The penalty of joint i depends on the side it moves to (eqs 2.63-2.64). Here it is the conservative side,
// min(p^-, p^+) = 1 / sqrt(1 + |h(q_i)|), the value extended_manipulability gives at qd = 0: in the SQP qd = u
// is the unknown, and a penalty chosen by the sign of u would make the objective discontinuous in u wherever a
// component of u changes sign. The index is then a function of q alone, continuous, and smooth except where
// h = 0 (mid-range, where |h| has a kink: the gradient of p is taken 0 there, its one-sided mean).
//   p'(q) = -sign(h) h' / (2 (1 + |h|)^(3/2)),   h' = dh/dq = (q+ - q-)^2 (a b + (2q - q+ - q-)^2) / (2 a^3 b^3),
// a = q+ - q, b = q - q-. At or beyond a limit, and for a locked joint, p = 0 and p' = 0; a joint with an
// infinite range (continuous) has p = 1.
// ---------------------------------------------------------------------------------------------
class ExtendedManipulabilityGradient {
 public:
  ExtendedManipulabilityGradient(int rows, int cols);
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                 const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& lower,
                 const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> grad);
  // The conservative penalty p(q) and dp/dq of one joint (above).
  static void penalty(double q, double lower, double upper, double& p, double& dp);

 private:
  int rows_, cols_;
  GramVolume volume_;
  Eigen::MatrixXd J_em_, X_;
  Eigen::VectorXd p_, dp_;
};

// ---------------------------------------------------------------------------------------------
// Null-space manipulability after joint failures w_rm = w(J_wrm) / w(J) (eq 2.67 as read in indexes.hpp),
// J_wrm = J without the columns F of the failed joints. From the two Yoshikawa gradients (G = w (J J^T)^-1 J):
//   dw_rm = (<G_wrm, dJ_wrm> - w_rm <G, dJ>) / w(J),
// with G_wrm placed in the healthy columns (zero in F). 0 with a zero gradient where J is rank-deficient (control
// already lost) or |F| > n - k; it is smooth wherever both J and J_wrm have full row rank.
// ---------------------------------------------------------------------------------------------
class NullSpaceManipulabilityGradient {
 public:
  // failed: distinct joint indices 0..cols-1 (checked here, outside the hot path: throws holotrack::Error).
  NullSpaceManipulabilityGradient(int rows, int cols, std::span<const int> failed);
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                 Eigen::Ref<Eigen::VectorXd> grad);

 private:
  int rows_, cols_;
  std::vector<int> healthy_;
  GramVolume full_, reduced_;
  Eigen::MatrixXd J_wrm_, X_;
};

// ---------------------------------------------------------------------------------------------
// Avoidance manipulability (eqs 2.56-2.61) as one smooth scalar: the squared Frobenius norm of
// M_i = J_Ai (I - J_e^+ J_e) (eq 2.60),
//   a = ||M_i||_F^2 = trace(J_Ai P J_Ai^T) = sum of the squared singular values of M_i,   P = I - J_e^+ J_e,
// the mean squared speed of the link point over unit joint motions that leave the end effector still. Not the
// product of the singular values (a volume): rank(M_i) <= n - k is often below the point's rows (Baxter, full
// pose: n - k = 1), which makes any product identically 0; and not sigma_min(M_i), which has kinks. The trace
// is smooth wherever J_e has full row rank. With Y = (J_e J_e^T)^-1 J_e = (J_e^+)^T and
// dP = -(J_e^+ dJ_e P) - (J_e^+ dJ_e P)^T:
//   da = 2 <M_i, dJ_Ai> - 2 <Y J_Ai^T M_i, dJ_e>.
// J_e J_e^T is factored by Cholesky (k <= 6 rows): where it is not positive definite (J_e rank-deficient to
// working precision) the value is 0 with a zero gradient; near such a point the gradient grows like 1 / sigma_min.
// ---------------------------------------------------------------------------------------------
class AvoidanceGradient {
 public:
  AvoidanceGradient(int link_rows, int end_rows, int cols);
  double compute(const Eigen::Ref<const Eigen::MatrixXd>& J_link, const Eigen::Ref<const Eigen::MatrixXd>& dJ_link,
                 const Eigen::Ref<const Eigen::MatrixXd>& J_end, const Eigen::Ref<const Eigen::MatrixXd>& dJ_end,
                 Eigen::Ref<Eigen::VectorXd> grad);

 private:
  int link_rows_, end_rows_, cols_;
  Eigen::LLT<Eigen::MatrixXd> gram_;
  Eigen::MatrixXd gram_matrix_, Y_, M_, link_weight_, end_weight_, small_;
  Eigen::VectorXd work_;
};

}  // namespace holotrack::manipulability
