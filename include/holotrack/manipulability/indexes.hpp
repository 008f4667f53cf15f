#pragma once
// Manipulability indexes of thesis section 2.6 (eqs 2.49-2.67) and the analytic gradient of w.
//
// Every function takes the Jacobian block already selected: the caller passes J.topRows<3>() for
// position only (the selection S of eq 4.1), or all 6 rows. J is k x n (k task rows, n joints).
// The hot functions (yoshikawa_with_gradient, yoshikawa_squared_with_gradient, point_manipulability)
// never throw and never allocate once the ManipulabilityWorkspace has the right sizes; the others
// validate their inputs and throw holotrack::Error.
#include <Eigen/Core>
#include <span>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/gram_volume.hpp"
#include "holotrack/model/robot.hpp"

namespace holotrack::manipulability {

// ---------------------------------------------------------------------------------------------
// Yoshikawa manipulability w = sqrt(det(J J^T)) (eq 2.49) and w^2 (eq 2.50).
//
// Computed from the Householder QR of J^T = Q R (R is k x k): J J^T = R^T R, so w = |prod R_ii|.
// This never forms J J^T (no squaring of the condition number) and never produces NaN.
// w = 0 when k > n (J J^T has rank <= n < k) and when some |R_ii| <= n * eps * ||J||_F, i.e. J is
// rank-deficient to working precision (those w would be rounding noise, below ~1e-14 ||J||^k).
// ---------------------------------------------------------------------------------------------

// Buffers of the gradient path, for k rows and n joints. resize() allocates only when the sizes
// change, so keep one workspace per row selection (position, pose) to stay allocation-free.
class ManipulabilityWorkspace {
 public:
  ManipulabilityWorkspace() = default;
  ManipulabilityWorkspace(int rows, int dof) { resize(rows, dof); }
  void resize(int rows, int dof);
  int rows() const { return rows_; }
  int dof() const { return dof_; }

  // The QR of J^T, w and G = w (J J^T)^-1 J = sign(det R) adj(R) Q^T (GramVolume::compute_weighted).
  GramVolume volume;
  kinematics::Matrix6X jacobian;              // 6 x n, for point_manipulability
  kinematics::Matrix6X jacobian_derivatives;  // 6 x n*n, block j = dJ/dq_j

 private:
  int rows_ = -1;
  int dof_ = -1;
};

// w and w^2 of any k x n matrix (allocates; for analysis, not for control steps).
double yoshikawa(const Eigen::Ref<const Eigen::MatrixXd>& J);
double yoshikawa_squared(const Eigen::Ref<const Eigen::MatrixXd>& J);
// w only, into a caller's workspace: no allocation when ws has sizes (k, n), no throw.
double yoshikawa(const Eigen::Ref<const Eigen::MatrixXd>& J, ManipulabilityWorkspace& ws);

// w and dw/dq (eq 2.49 differentiated): dw/dq_j = w trace((J J^T)^-1 dJ_j J^T), dJ is k x n*n with
// block j = the same row selection of dJ/dq_j (kinematics::point_jacobian_derivatives).
// Evaluated as <G, dJ_j>_F with G = w (J J^T)^-1 J = sign(det R) adj(R) Q^T, where the adjugate of
// the triangular R is formed without any division. So the formula is continuous up to and at
// singularities and never divides by w:
//  * near a singularity it is the exact gradient (it does not blow up: |dw/dq| stays bounded), to a
//    relative accuracy ~ eps cond(J): the problem's own conditioning (the direction of the smallest
//    singular vector couples to null(J) with gap sigma_min), shared by any method;
//  * at an exact rank-(k-1) J, w is not differentiable (a cone, like |x|); the result is then the
//    limit of gradients approached from one side, a valid element of the Clarke generalized
//    gradient, of magnitude prod(nonzero sigma) |d sigma_min|; at rank <= k-2 it is exactly 0;
//  * k > n: w is identically 0 and so is the gradient.
// Sizes: grad.size() == n, dJ is k x n*n. No allocation when ws has sizes (k, n), no throw; a size
// mismatch (a programming error) returns NaN and fills grad with NaN.
double yoshikawa_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                               Eigen::Ref<Eigen::VectorXd> grad, ManipulabilityWorkspace& ws);
// w^2 and its gradient 2 w dw/dq (eq 2.50). w^2 is smooth everywhere; its gradient is exactly 0
// where w = 0 (a minimum), and the result tends to 0 continuously there.
double yoshikawa_squared_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                       const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad,
                                       ManipulabilityWorkspace& ws);

// Which rows of a point's 6 x n geometric Jacobian [v; omega] enter the index.
enum class JacobianRows { Position, Pose };  // top 3 rows (eq 4.1's S), or all 6
const char* to_string(JacobianRows rows);
inline int row_count(JacobianRows rows) { return rows == JacobianRows::Position ? 3 : 6; }

// w of a point on the robot at q, and dw/dq into grad when grad.size() == dof (pass an empty
// vector, e.g. Eigen::VectorXd(), to skip the derivative). Runs compute_forward, point_jacobian and
// (for the gradient) point_jacobian_derivatives into kin and ws. No allocation after ws is sized
// (ws.resize(row_count(rows), robot.dof()), or the first call), no throw.
double point_manipulability(const model::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                            kinematics::Workspace& kin, const model::PointOnLink& point, JacobianRows rows,
                            Eigen::Ref<Eigen::VectorXd> grad, ManipulabilityWorkspace& ws);

// ---------------------------------------------------------------------------------------------
// Velocity and force ellipsoids (thesis 2.6, from [69]).
// Velocity: {J qd : |qd| <= 1}; semi-axes sqrt(eig(J J^T)) = singular values of J.
// Force: {f : |J^T f| <= 1}; semi-axes sqrt(eig((J J^T)^-1)) = 1 / singular values (+inf along a
// singular direction). Directions: the eigenvectors of J J^T (left singular vectors of J), unit
// columns, directions.col(i) belongs to semi_axes[i]. Computed with an SVD of J (the same
// eigen-decomposition, without squaring); k x k directions, also when k > n (zero axes).
// ---------------------------------------------------------------------------------------------
struct Ellipsoid {
  Eigen::VectorXd semi_axes;   // k values, sorted descending (major axis first)
  Eigen::MatrixXd directions;  // k x k, orthonormal columns in the task frame of J
};
Ellipsoid velocity_ellipsoid(const Eigen::Ref<const Eigen::MatrixXd>& J);
Ellipsoid force_ellipsoid(const Eigen::Ref<const Eigen::MatrixXd>& J);

// ---------------------------------------------------------------------------------------------
// Relative manipulability (eq 2.51): w_n = det(J J^T)^(1/k) / l_w^2.
// The thesis writes the n-th root with n the number of joints. For a k x n Jacobian of position
// rows of revolute joints every singular value is a length, det(J J^T) is a k x k determinant with
// units length^(2k), so only its k-th root (the geometric mean of the sigma_i^2) has units length^2
// and, over l_w^2, is dimensionless and independent of the number of joints as the thesis intends.
// With n != k the printed n-th root has units length^(2k/n) (e.g. Baxter, k = 3, n = 7: m^(6/7)).
// Angular rows (rad/s per rad/s) and prismatic columns are dimensionless, so with those the index
// is a heuristic, not dimensionless.
// ---------------------------------------------------------------------------------------------
double relative_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, double chain_length_m);
// l_w for a point: the sum of the joint-to-joint distances |parent_T_joint.translation()| of joints
// 2..f (the joints before the point's frame f) plus the tool offset |point.offset_in_frame_m|.
// The URDF chain has no DH a_i, d_i; sqrt(a_i^2 + d_i^2) is the distance between consecutive DH
// frames, the same thing as these offsets. The mount of joint 1 on the base is left out: J depends
// only on p - o_i, so that offset is not part of the arm and would make w_n depend on where the base
// frame is drawn. Prismatic strokes are not included (geometry at q = 0).
double chain_length_m(const model::Robot& robot, const model::PointOnLink& point);

// ---------------------------------------------------------------------------------------------
// Manipulability polytope (eqs 2.52-2.54): the image under J (k rows, 2 <= k <= 6) of the joint
// velocity box [qd_min, qd_max]. The box has 2^n vertices (the printed "2n" rows of eq 2.52 and
// R^{2n x 6} of eq 2.54 should read 2^n); their images are the columns of the k x 2^n vertex
// matrix (eq 2.53), and the volume is that of their convex hull (Qhull). The image is a zonotope.
// Volume units: those of the rows of J times velocity, to the power k. A hull of rank < k (J
// rank-deficient to 1e-12 relative) has volume 0. n <= 20 (2^20 points); throws holotrack::Error.
// ---------------------------------------------------------------------------------------------
Eigen::MatrixXd velocity_polytope_vertices(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd_min,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd_max);
double velocity_polytope_volume(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_min,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_max);
// Symmetric limits -qd_max .. qd_max (model::JointLimits::velocity_max).
double velocity_polytope_volume(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_max);

// ---------------------------------------------------------------------------------------------
// Avoidance manipulability (eqs 2.56-2.61): M_i = J_Ai (I - J_Ae^+ J_Ae) (eq 2.60), m x n, with
// J_Ai the Jacobian of a point on link i (zero columns after link i, as point_jacobian gives) and
// J_Ae that of the end effector. rank(M_i) is the avoidance dimension, its singular values the
// avoidance ability. (Eq 2.61 prints M^+ M^+, which is defined only for m = n; the ellipsoid is
// dp^T (M^+)^T M^+ dp <= 1, i.e. semi-axes sigma_i(M) along its left singular vectors.)
// I - J_Ae^+ J_Ae = V_0 V_0^T with V_0 an orthonormal basis of null(J_Ae) from its SVD (rank of J_Ae:
// singular values > max(k, n) eps sigma_max(J_Ae)). M = (J_Ai V_0) V_0^T, so sigma(M) = sigma(J_Ai V_0)
// padded with zeros and rank(M) <= dim null(J_Ae) structurally. Rank of M counts the singular values
// > max(m, n) eps ||J_Ai||_2 (the rounding level of J_Ai V_0).
// ---------------------------------------------------------------------------------------------
struct AvoidanceManipulability {
  Eigen::VectorXd singular_values;  // min(m, n) values of M_i, descending
  int rank = 0;                     // avoidance dimension
  double rank_tolerance = 0.0;      // the threshold used for rank
};
Eigen::MatrixXd avoidance_matrix(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                                 const Eigen::Ref<const Eigen::MatrixXd>& J_end);
AvoidanceManipulability avoidance_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& J_end);

// ---------------------------------------------------------------------------------------------
// Extended manipulability with joint-limit penalties (eqs 2.62-2.66, from [77]).
// Potential P(q) = (q+ - q-)^2 / (4 (q+ - q)(q - q-)) (1 at mid-range, +inf at a limit) and its
// derivative h = dP/dq = (q+ - q-)^2 (2q - q+ - q-) / (4 (q+ - q)^2 (q - q-)^2). Eq 2.62 prints
// (q - q-)^2 in the numerator instead of (q+ - q-)^2: that is not the derivative of P, and it
// cancels the blow-up at the lower limit (the test shows both numerically).
// h has units 1/rad (1/m prismatic), so 1 + |h| mixes units, as in [77].
// ---------------------------------------------------------------------------------------------
double joint_limit_potential(double q, double lower, double upper);
double joint_limit_potential_gradient(double q, double lower, double upper);  // h, eq 2.62 corrected
struct JointLimitPenalty {
  double negative = 1.0;  // p^-, applied when qd < 0 (eq 2.63)
  double positive = 1.0;  // p^+, applied when qd > 0 (eq 2.64)
};
// The half nearer to a limit gets 1/sqrt(1 + |h|) in the direction towards that limit, the other 1.
// At or beyond a limit (or for a locked joint, upper == lower) the penalty is 0.
JointLimitPenalty joint_limit_penalties(double q, double lower, double upper);
// J_em (eq 2.65) = J diag(p_i): p_i = p^- if qd_i < 0, p^+ if qd_i > 0, min(p^-, p^+) if qd_i = 0
// (at rest the joint may be asked to move either way; the conservative choice). Eq 2.65 indexes
// J_em(i, j) with i the ROW, but the penalty p_i belongs to joint i, whose effect on the task is
// COLUMN i of J (J has k task rows and n joint columns; a row-wise reading would penalize task
// coordinates by joint limits and leave joints k+1..n unpenalized). Column scaling is the Jacobian
// of the same arm with joint i slowed down by p_i.
void extended_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& lower,
                       const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::MatrixXd> J_em);
// w_em = sqrt(det(J_em J_em^T)) (eq 2.66). 0 <= w_em <= w (every p_i <= 1), w_em = w at mid-range.
double extended_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& lower,
                               const Eigen::Ref<const Eigen::VectorXd>& upper);

// ---------------------------------------------------------------------------------------------
// Null-space manipulability after joint failures (eq 2.67, from Roberts & Maciejewski [66]).
// J_wrm is J with the columns of the failed joints F removed. Eq 2.67 prints
// sqrt(det(N(J_wrm) N(J_wrm^T))), a product of an (n-f) x . and a k x . null-space basis, which is
// not defined as written. The measure of [66] that ranges in [0, 1] is
//     w_rm = sqrt(det(N_F N_F^T)) = w(J_wrm) / w(J),
// with N an orthonormal basis of null(J) of the healthy arm (n x (n-k)) and N_F its rows F (f x (n-k)).
// The two forms are equal: det(J_wrm J_wrm^T) = det(J J^T - J_F J_F^T)
//   = det(J J^T) det(I - J_F^T (J J^T)^-1 J_F) = det(J J^T) det(N_F N_F^T),
// because J^T (J J^T)^-1 J = I - N N^T. The singular values of N_F are the cosines of the principal
// angles between the failed joints' coordinate directions and null(J), so w_rm is their product:
//  * 1 when the failed joints only produce self-motion (their columns of J are zero: e_i in null(J));
//  * 0 when J_wrm is rank-deficient (end-effector control lost), in particular when f > n - k.
// Requires a full-row-rank healthy J (sigma_min > max(k, n) eps sigma_max); otherwise returns 0
// (control already lost). Failed indices must be distinct and in 0..n-1; throws holotrack::Error.
// ---------------------------------------------------------------------------------------------
Eigen::MatrixXd remove_joint_columns(const Eigen::Ref<const Eigen::MatrixXd>& J, std::span<const int> failed);
double null_space_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, std::span<const int> failed);

}  // namespace holotrack::manipulability
