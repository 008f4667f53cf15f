// The constrained Jacobian (thesis 2.5, holotrack's consistent reading) against independent computations:
// finite differences of point motion, an SVD-built projector, and finite differences of w_b and w_r.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

struct Case {
  model::Robot robot;
  model::PointOnLink tip;
  task::HolonomicConstraint constraint;
  bool position_only;
};

task::HolonomicConstraint thesis_constraint(const model::Robot& robot) {
  task::HolonomicConstraint c;
  c.name = "plane";
  c.point = robot.point_on_frame("c", 4, Eigen::Vector3d(0.05, 0.0, 0.0));  // thesis 4.3: L_c = 50 mm from F_4
  c.D = Eigen::MatrixXd::Zero(1, 6);
  c.D(0, 0) = 1.0;  // eq 4.10
  c.vd = task::ConstraintVelocity::zero(1);
  return c;
}

// A random chain with m random unit displacement rows (or rotation rows when full pose) at a random frame b > m.
Case random_case(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick_n(4, 14);
  const int n = pick_n(rng);
  auto robot = test::random_chain(rng, n);
  std::bernoulli_distribution coin(0.5);
  const bool position_only = coin(rng);
  std::uniform_int_distribution<int> pick_m(1, position_only ? 2 : 3);
  const int m = pick_m(rng);
  std::uniform_int_distribution<int> pick_b(m + 1, n);
  const int b = pick_b(rng);
  std::normal_distribution<double> g;
  task::HolonomicConstraint c;
  c.name = "random";
  c.point = robot.point_on_frame("c", b, 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  c.D = Eigen::MatrixXd::Zero(m, 6);
  for (int r = 0; r < m; ++r) {
    const int block = (!position_only && r == m - 1) ? 3 : 0;  // one rotation row in full-pose cases
    c.D.row(r).segment<3>(block) = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  }
  c.vd = task::ConstraintVelocity::zero(m);
  return {robot, test::tip_point(robot), c, position_only};
}

// Twist of the constraint point in F_c by central differences of its pose along qdot.
Eigen::Matrix<double, 6, 1> fd_point_twist_in_point_frame(const Case& k, const Eigen::VectorXd& q,
                                                          const Eigen::VectorXd& qdot) {
  const double h = 1e-6;
  kinematics::Workspace ws(k.robot);
  kinematics::compute_forward(k.robot, q + h * qdot, ws);
  const auto plus = kinematics::point_pose(ws, k.constraint.point);
  kinematics::compute_forward(k.robot, q - h * qdot, ws);
  const auto minus = kinematics::point_pose(ws, k.constraint.point);
  kinematics::compute_forward(k.robot, q, ws);
  const Eigen::Matrix3d R = kinematics::point_rotation(ws, k.constraint.point);
  const Eigen::Vector3d v = (plus.translation() - minus.translation()) / (2 * h);
  const Eigen::Matrix3d dR = (plus.linear() - minus.linear()) / (2 * h);
  const Eigen::Matrix3d w_hat = dR * R.transpose();
  const Eigen::Vector3d w(w_hat(2, 1) - w_hat(1, 2), w_hat(0, 2) - w_hat(2, 0), w_hat(1, 0) - w_hat(0, 1));
  Eigen::Matrix<double, 6, 1> twist;
  twist << R.transpose() * v, R.transpose() * (0.5 * w);
  return twist;
}

double relative_error(double a, double b, double floor) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

TEST(ConstrainedJacobian, ConstraintRowsEqualFiniteDifferenceOfConstrainedPointVelocity) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < test::scaled_count(300); ++trial) {
    const Case k = random_case(rng);
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    kinematics::Workspace ws(k.robot);
    kinematics::compute_forward(k.robot, q, ws);
    manipulability::ConstrainedJacobian cj(k.robot, k.tip, k.constraint, k.position_only);
    cj.compute(ws, false);
    const Eigen::VectorXd qdot = Eigen::VectorXd::Random(k.robot.dof());
    Eigen::VectorXd qdot_b = Eigen::VectorXd::Zero(k.robot.dof());
    qdot_b.head(cj.b()) = qdot.head(cj.b());
    // Central differences with h = 1e-6: truncation ~h^2 |d3p| ~ 1e-12, roundoff ~ 1e-16/h ~ 1e-10 m/s.
    const Eigen::VectorXd expected = k.constraint.D * fd_point_twist_in_point_frame(k, q, qdot_b);
    const Eigen::VectorXd actual = cj.constraint_rows() * qdot.head(cj.b());
    EXPECT_LT((expected - actual).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
  }
}

TEST(ConstrainedJacobian, VelocitiesBuiltFromTheNullBasisKeepTheConstraintAndMapThroughJr) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < test::scaled_count(300); ++trial) {
    const Case k = random_case(rng);
    const int n = k.robot.dof();
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    kinematics::Workspace ws(k.robot);
    kinematics::compute_forward(k.robot, q, ws);
    manipulability::ConstrainedJacobian cj(k.robot, k.tip, k.constraint, k.position_only);
    cj.compute(ws, false);
    const int b = cj.b(), m = cj.m();
    if (cj.constraint_conditioning() < 1e-6) continue;  // degenerate rows: null space is larger than b - m
    const Eigen::VectorXd uf = Eigen::VectorXd::Random(b - m), urest = Eigen::VectorXd::Random(n - b);
    const Eigen::VectorXd vd = Eigen::VectorXd::Random(m);
    Eigen::VectorXd particular(b);
    cj.apply_pseudoinverse(vd, particular);
    Eigen::VectorXd qdot(n);
    qdot.head(b) = cj.null_basis() * uf + particular;  // theta'_1..b = Z u_f + A^+ v_d
    qdot.tail(n - b) = urest;
    // D V_c = v_d by construction; 1e-10 covers the QR's rounding on entries of order 1.
    EXPECT_LT((cj.constraint_rows() * qdot.head(b) - vd).cwiseAbs().maxCoeff(), 1e-10);
    // Orthonormal basis.
    EXPECT_LT((cj.null_basis().transpose() * cj.null_basis() - Eigen::MatrixXd::Identity(b - m, b - m)).norm(), 1e-12);
    // Scleronomic: V_e = J_r [u_f; u_rest].
    Eigen::VectorXd qdot0 = qdot;
    qdot0.head(b) = cj.null_basis() * uf;
    Eigen::VectorXd reduced(n - m);
    reduced << uf, urest;
    const int rows = cj.task_rows();
    const Eigen::VectorXd Ve = cj.tip_jacobian().topRows(rows) * qdot0;
    EXPECT_LT((Ve - cj.constrained_jacobian() * reduced).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ConstrainedJacobian, WrIsInvariantUnderChangeOfNullBasisAndEqualsProjectorForm) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Case k = random_case(rng);
    const int n = k.robot.dof();
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    kinematics::Workspace ws(k.robot);
    kinematics::compute_forward(k.robot, q, ws);
    manipulability::ConstrainedJacobian cj(k.robot, k.tip, k.constraint, k.position_only);
    cj.compute(ws, false);
    const int b = cj.b(), m = cj.m(), rows = cj.task_rows();
    if (cj.constraint_conditioning() < 1e-6) continue;
    // Another orthonormal basis of null(A): from an SVD (independent of the QR path), rotated randomly.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(cj.constraint_rows(), Eigen::ComputeFullV);
    const Eigen::MatrixXd Z_svd = svd.matrixV().rightCols(b - m);
    const Eigen::MatrixXd Qr = Eigen::MatrixXd::Random(b - m, b - m).householderQr().householderQ();
    Eigen::MatrixXd Jr(rows, n - m);
    const auto Je = cj.tip_jacobian().topRows(rows);
    Jr << Je.leftCols(b) * Z_svd * Qr, Je.rightCols(n - b);
    const Eigen::MatrixXd G =
        rows <= n - m ? Eigen::MatrixXd(Jr * Jr.transpose()) : Eigen::MatrixXd(Jr.transpose() * Jr);
    const double w_expected = std::sqrt(std::max(0.0, G.determinant()));
    // Near a singularity both are roundoff: the determinant of a 6 x 6 Gram matrix with entries ~1 carries
    // an absolute error ~6! eps ~ 1e-13, i.e. ~3e-7 on its square root, hence the absolute floor.
    EXPECT_LE(std::abs(cj.w_r() - w_expected), 1e-9 * std::max(cj.w_r(), w_expected) + 5e-7)
        << "trial " << trial << " w_r " << cj.w_r() << " expected " << w_expected << " rows " << rows << " n-m "
        << n - m;
  }
}

// Fourth-order central differences, f' = (-f(+2h) + 8 f(+h) - 8 f(-h) + f(-2h)) / 12h. Truncation is
// ~h^4/30 |f^(5)|, large only where the constraint row A nearly vanishes and null(A) turns fast; roundoff
// is ~(cond(G) eps |w|) / h. No single h suits every configuration, so the stencil is taken at
// h = 1e-3, 1e-4 and 2e-5 and the analytic value must match the best of them: a wrong gradient matches none.
// Each component must match to 1e-6 of the gradient's largest component (the gradient is compared as a
// vector: a zero component is judged on that scale, since its FD value is pure roundoff).
struct Indexes {
  double w_b, w_r;
};

Indexes fd_derivative(const Case& k, manipulability::ConstrainedJacobian& cj, kinematics::Workspace& ws,
                      const Eigen::VectorXd& q, int j, double h) {
  const double weights[4] = {-1.0, 8.0, -8.0, 1.0}, steps[4] = {2.0, 1.0, -1.0, -2.0};
  Indexes d{0.0, 0.0};
  for (int s = 0; s < 4; ++s) {
    Eigen::VectorXd qs = q;
    qs[j] += steps[s] * h;
    kinematics::compute_forward(k.robot, qs, ws);
    cj.compute(ws, false);
    d.w_b += weights[s] * cj.w_b() / (12 * h);
    d.w_r += weights[s] * cj.w_r() / (12 * h);
  }
  return d;
}

bool expect_gradients_match(const Case& k, const Eigen::VectorXd& q) {
  const int n = k.robot.dof();
  kinematics::Workspace ws(k.robot);
  manipulability::ConstrainedJacobian cj(k.robot, k.tip, k.constraint, k.position_only);
  kinematics::compute_forward(k.robot, q, ws);
  cj.compute(ws, true);
  const Eigen::VectorXd gb = cj.grad_w_b(), gr = cj.grad_w_r();
  const double wb = cj.w_b(), wr = cj.w_r();
  // w = sqrt(det) has a kink where it reaches 0; a stencil that may straddle it says nothing, and
  // below 1e-6 (link lengths ~0.3 m) w is within a few orders of magnitude of its own roundoff.
  if (wb <= 20e-3 * gb.lpNorm<1>() || wr <= 20e-3 * gr.lpNorm<1>() || wb < 1e-6 || wr < 1e-6) return false;
  // Near a stationary point (|grad| < 1e-3 w) the FD roundoff ~eps cond(G) w / h sets the scale instead.
  const double scale_b = std::max(gb.cwiseAbs().maxCoeff(), 1e-3 * wb),
               scale_r = std::max(gr.cwiseAbs().maxCoeff(), 1e-3 * wr);
  for (int j = 0; j < n; ++j) {
    double err_b = INFINITY, err_r = INFINITY, lo_b = INFINITY, hi_b = -INFINITY, lo_r = INFINITY, hi_r = -INFINITY;
    for (double h : {1e-3, 1e-4, 2e-5}) {
      const Indexes fd = fd_derivative(k, cj, ws, q, j, h);
      err_b = std::min(err_b, relative_error(gb[j], fd.w_b, scale_b));
      err_r = std::min(err_r, relative_error(gr[j], fd.w_r, scale_r));
      lo_b = std::min(lo_b, fd.w_b), hi_b = std::max(hi_b, fd.w_b), lo_r = std::min(lo_r, fd.w_r),
      hi_r = std::max(hi_r, fd.w_r);
    }
    // The spread of the three estimates measures the FD's own error; it widens the bound only where the
    // stencils themselves disagree (ill-conditioned Gram matrices), and never beyond 1e-4 of the scale.
    EXPECT_LT(err_b, 1e-6 + std::min(1e-4, (hi_b - lo_b) / scale_b)) << "dw_b/dq_" << j + 1 << " = " << gb[j];
    EXPECT_LT(err_r, 1e-6 + std::min(1e-4, (hi_r - lo_r) / scale_r)) << "dw_r/dq_" << j + 1 << " = " << gr[j];
  }
  return true;
}

TEST(ConstrainedJacobian, GradientsMatchFiniteDifferencesOnBaxterThesisConstraint) {
  const auto robot = test::baxter_thesis();
  const Case k{robot, test::tip_point(robot), thesis_constraint(robot), true};
  std::mt19937 rng(14);
  int checked = 0;
  for (int trial = 0; trial < test::scaled_count(1000); ++trial)
    checked += expect_gradients_match(k, test::random_configuration(rng, robot));
  EXPECT_GT(checked, test::scaled_count(900));  // only stencils across w = 0 are skipped
}

TEST(ConstrainedJacobian, GradientsMatchFiniteDifferencesOnRandomChains) {
  std::mt19937 rng(15);
  int checked = 0;
  for (int trial = 0; trial < test::scaled_count(300); ++trial) {
    const Case k = random_case(rng);
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    kinematics::Workspace ws(k.robot);
    kinematics::compute_forward(k.robot, q, ws);
    manipulability::ConstrainedJacobian probe(k.robot, k.tip, k.constraint, k.position_only);
    probe.compute(ws, false);
    if (probe.constraint_conditioning() < 1e-3) continue;  // degenerate constraint rows: null(A) jumps
    checked += expect_gradients_match(k, q);
  }
  EXPECT_GT(checked, test::scaled_count(150));  // most random cases are well-conditioned
}

}  // namespace
}  // namespace holotrack
