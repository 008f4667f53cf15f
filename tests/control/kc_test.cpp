// Kinematic control (thesis 3.1) and its pseudo-inverse, against independent computations: an SVD-built
// pseudo-inverse, finite differences of forward kinematics (task and constraint velocities), the closed-form
// error dynamics of eq 2.35 / 3.11, and the thesis 4.5 setting on Baxter.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/control/kinematic_control.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/pseudoinverse.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/models.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---------------------------------------------------------------------------------------------
// Independent references
// ---------------------------------------------------------------------------------------------

// Pseudo-inverse from Eigen's JacobiSVD of J itself, dropping singular values below tol * s_max.
MatrixXd reference_pinv(const MatrixXd& J, double tol) {
  Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  MatrixXd P = MatrixXd::Zero(J.cols(), J.rows());
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s[i] >= tol * s[0] && s[0] > 0) P += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / s[i];
  return P;
}

double smallest_singular_ratio(const MatrixXd& J) {
  Eigen::JacobiSVD<MatrixXd> svd(J);
  const auto& s = svd.singularValues();
  return s[0] > 0 ? s[s.size() - 1] / s[0] : 0.0;
}

Eigen::Vector3d tip_position(const task::TrackingProblem& p, const VectorXd& q) {
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  return kinematics::point_position_m(ws, p.tip);
}

Eigen::Vector3d tip_rpy(const task::TrackingProblem& p, const VectorXd& q) {
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  return kinematics::rpy_from_rotation(kinematics::point_rotation(ws, p.tip));
}

// d/dt of [p; rpy] along qdot by central differences. h = 1e-6: truncation ~h^2 |d3 FK| |qdot|^3 ~ 1e-12,
// roundoff ~eps |p| / h ~ 1e-10, so results are good to ~1e-9 (m/s, rad/s) for |qdot| ~ 1.
VectorXd fd_task_rate(const task::TrackingProblem& p, const VectorXd& q, const VectorXd& qdot) {
  const double h = 1e-6;
  VectorXd rate(p.task_rows());
  rate.head<3>() = (tip_position(p, q + h * qdot) - tip_position(p, q - h * qdot)) / (2 * h);
  if (p.task_rows() == 6) {
    const Eigen::Vector3d d = tip_rpy(p, q + h * qdot) - tip_rpy(p, q - h * qdot);
    for (int i = 0; i < 3; ++i) rate[3 + i] = std::remainder(d[i], 2 * std::numbers::pi) / (2 * h);
  }
  return rate;
}

// Twist [v; omega] of a point, expressed in the point's frame, by central differences of its pose (same h).
Eigen::Matrix<double, 6, 1> fd_point_twist(const model::Robot& robot, const model::PointOnLink& point,
                                           const VectorXd& q, const VectorXd& qdot) {
  const double h = 1e-6;
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, q + h * qdot, ws);
  const auto plus = kinematics::point_pose(ws, point);
  kinematics::compute_forward(robot, q - h * qdot, ws);
  const auto minus = kinematics::point_pose(ws, point);
  kinematics::compute_forward(robot, q, ws);
  const Eigen::Matrix3d R = kinematics::point_rotation(ws, point);
  const Eigen::Matrix3d w_hat = (plus.linear() - minus.linear()) / (2 * h) * R.transpose();
  Eigen::Matrix<double, 6, 1> twist;
  twist << R.transpose() * (plus.translation() - minus.translation()) / (2 * h),
      R.transpose() * Eigen::Vector3d(w_hat(2, 1) - w_hat(1, 2), w_hat(0, 2) - w_hat(2, 0), w_hat(1, 0) - w_hat(0, 1)) /
          2;
  return twist;
}

// D V_c - v_d(t) for every constraint, from finite differences of the constraint points.
VectorXd fd_constraint_residual(const task::TrackingProblem& p, const VectorXd& q, const VectorXd& u, double t) {
  VectorXd r(p.constraint_rows());
  int row = 0;
  for (const auto& c : p.constraints) {
    VectorXd vd(c.rows());
    c.vd.evaluate(t, vd);
    r.segment(row, c.rows()) = c.D * fd_point_twist(*p.robot, c.point, q, u) - vd;
    row += c.rows();
  }
  return r;
}

// u_p = K_p (p_d(t) - p(q)) + p_d'(t) from the trajectory and forward kinematics (position rows).
Eigen::Vector3d expected_task_velocity(const task::TrackingProblem& p, const VectorXd& kp, const VectorXd& q,
                                       double t) {
  Eigen::Vector3d pd, vd;
  p.trajectory->evaluate(t, pd, vd);
  return kp.head<3>().cwiseProduct(pd - tip_position(p, q)) + vd;
}

bool strictly_inside_limits(const task::TrackingProblem& p, const VectorXd& q, const VectorXd& u) {
  VectorXd lo(u.size()), hi(u.size());
  control::command_box(p.robot->limits(), q, p.period_s, lo, hi);
  return (u.array() < hi.array() - 1e-12).all() && (u.array() > lo.array() + 1e-12).all();
}

bool inside_limits(const task::TrackingProblem& p, const VectorXd& q, const VectorXd& u) {
  VectorXd lo(u.size()), hi(u.size());
  control::command_box(p.robot->limits(), q, p.period_s, lo, hi);
  const auto& v = p.robot->limits().velocity_max;
  return u.allFinite() && (u.array() <= hi.array()).all() && (u.array() >= lo.array()).all() &&
         (u.cwiseAbs().array() <= v.array()).all();
}

control::KcSettings kc_settings(int rows = 3) {
  control::KcSettings s;
  s.kp_per_s = rows == 3 ? VectorXd(Eigen::Vector3d(2.5, 3.0, 3.75)) : VectorXd::Constant(6, 3.0);  // Table: 4.2 text
  return s;
}

// A random problem: chain of n joints, a trajectory through the tip at q0, optionally one constraint with
// m rows on a random frame b (displacement rows; one rotation row in 6-row tasks), rheonomic v_d.
struct RandomCase {
  task::TrackingProblem problem;
  VectorXd q0;
};

RandomCase random_case(std::mt19937& rng, int n, bool position_only, int m, double period_s = 0.01) {
  RandomCase k;
  auto& p = k.problem;
  p.robot = std::make_shared<const model::Robot>(test::random_chain(rng, n));
  p.tip = test::tip_point(*p.robot);
  p.position_only = position_only;
  p.period_s = period_s;
  k.q0 = test::random_configuration(rng, *p.robot);
  std::normal_distribution<double> g;
  if (m > 0) {
    std::uniform_int_distribution<int> pick_b(m + 1, n - 1);
    task::HolonomicConstraint c;
    c.name = "random";
    c.point = p.robot->point_on_frame("c", pick_b(rng), 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    c.D = MatrixXd::Zero(m, 6);
    for (int r = 0; r < m; ++r) {
      const int block = (!position_only && r == m - 1) ? 3 : 0;
      c.D.row(r).segment<3>(block) = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    }
    c.vd = {0.01 * VectorXd::Random(m), 0.02 * VectorXd::Random(m), 1.3, 0.2};
    p.constraints.push_back(c);
  }
  p.trajectory =
      std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(tip_position(p, k.q0)));
  return k;
}

// ---------------------------------------------------------------------------------------------
// Pseudo-inverse and joint-limit potential
// ---------------------------------------------------------------------------------------------

TEST(Pseudoinverse, MatchesAnSvdPseudoinverseForWideTallAndRankDeficientMatrices) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pick_rows(1, 6), pick_cols(1, 10);
  double worst = 0.0;
  int svd_cases = 0;
  for (int trial = 0; trial < test::scaled_count(400); ++trial) {
    const int rows = pick_rows(rng), cols = std::max(pick_cols(rng), trial % 3 == 0 ? 1 : rows);
    if (std::min(rows, cols) > 6) continue;
    MatrixXd J = MatrixXd::Random(rows, cols);
    if (trial % 4 == 1 && std::min(rows, cols) > 1) {  // exact rank deficiency: rank = min - 1
      const int r = std::min(rows, cols) - 1;
      J = MatrixXd::Random(rows, r) * MatrixXd::Random(r, cols);
    }
    control::Pseudoinverse pinv(rows, cols, {1e-9, 0.0});  // no damping: the exact Moore-Penrose inverse
    pinv.compute(J);
    if (trial % 4 == 1 && std::min(rows, cols) > 1) {
      EXPECT_TRUE(pinv.used_svd());  // the conditioning bound cannot certify a rank-deficient J
      EXPECT_EQ(pinv.rank(), std::min(rows, cols) - 1);
    }
    svd_cases += pinv.used_svd();
    const MatrixXd P = reference_pinv(J, 1e-9);
    const VectorXd y = VectorXd::Random(rows), mu = VectorXd::Random(cols);
    VectorXd x(cols), z(cols);
    pinv.solve(y, x);
    pinv.project_to_null_space(mu, z);
    // Both are backward stable: errors ~ eps cond(J) |J^+| |y|; random matrices here have cond < 1e4.
    const double scale = std::max(1.0, P.norm()) * std::max(1.0, y.norm());
    worst = std::max(worst, (x - P * y).norm() / scale);
    EXPECT_LT((x - P * y).norm(), 1e-10 * scale) << rows << "x" << cols << " trial " << trial;
    EXPECT_LT((z - (mu - P * (J * mu))).norm(), 1e-10 * std::max(1.0, P.norm() * J.norm()) * mu.norm());
    EXPECT_LT((J * z).norm(), 1e-10 * std::max(1.0, J.norm()) * mu.norm());  // in the null space
  }
  EXPECT_GT(svd_cases, 0);
  std::cout << "[ max err  ] |J^+ y - J_svd^+ y| / (|J^+| |y|) = " << worst << " (" << svd_cases << " cases by SVD)\n";
}

TEST(Pseudoinverse, DampsNearSingularitiesAndNeverReturnsNan) {
  // J = diag(1, s): below eps = 1e-3 both directions are damped with lambda^2 = (1 - (s/eps)^2) eps^2, and the
  // small one is dropped below tolerance 1e-9. The projector is exact for the kept directions.
  for (const double s : {1e-2, 1e-3, 5e-4, 1e-6, 1e-12, 0.0}) {
    MatrixXd J = MatrixXd::Zero(2, 4);
    J(0, 0) = 1.0;
    J(1, 1) = s;
    control::Pseudoinverse pinv(2, 4);  // defaults: tolerance 1e-9, damping ratio 1e-3
    pinv.compute(J);
    VectorXd x(4), z(4);
    pinv.solve(Eigen::Vector2d(1.0, 1.0), x);
    const double eps = 1e-3, lambda2 = s < eps ? (1 - (s / eps) * (s / eps)) * eps * eps : 0.0;
    const double expected = s < 1e-9 ? 0.0 : s / (s * s + lambda2);
    EXPECT_NEAR(x[0], 1.0 / (1.0 + lambda2), 1e-15);
    EXPECT_NEAR(x[1], expected, 1e-12 * std::max(1.0, expected)) << "s = " << s;
    EXPECT_LE(std::abs(x[1]), 1.0 / eps * (1 + 1e-12));  // |J^+| <= 1 / eps
    EXPECT_NEAR(pinv.damping(), std::sqrt(lambda2), 1e-18);
    EXPECT_TRUE(x.allFinite());
    pinv.project_to_null_space(VectorXd::Ones(4), z);
    const VectorXd expected_z = (VectorXd(4) << 0.0, s < 1e-9 ? 1.0 : 0.0, 1.0, 1.0).finished();
    EXPECT_LT((z - expected_z).norm(), 1e-15) << "s = " << s;
  }
  control::Pseudoinverse pinv(3, 5);
  VectorXd x(5), z(5);
  pinv.compute(MatrixXd::Zero(3, 5));
  pinv.solve(Eigen::Vector3d(1, 2, 3), x);
  EXPECT_EQ(x, VectorXd::Zero(5));
  pinv.project_to_null_space(VectorXd::Ones(5), z);
  EXPECT_EQ(z, VectorXd::Ones(5));  // J = 0: everything is null space
  MatrixXd bad = MatrixXd::Ones(3, 5);
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  pinv.compute(bad);
  pinv.solve(Eigen::Vector3d(1, 2, 3), x);
  EXPECT_TRUE(x.allFinite());
}

TEST(JointLimitPotential, GradientMatchesCentralDifferencesAndVanishesAtMidRange) {
  std::mt19937 rng(2);
  const auto robot = test::random_chain(rng, 7);
  const auto& limits = robot.limits();
  for (int trial = 0; trial < test::scaled_count(50); ++trial) {
    const VectorXd q = test::random_configuration(rng, robot);
    VectorXd g(7);
    control::joint_limit_potential_gradient(limits, q, g);
    for (int i = 0; i < 7; ++i) {
      VectorXd qp = q, qm = q;
      qp[i] += 1e-5;
      qm[i] -= 1e-5;
      // beta is quadratic: central differences are exact up to roundoff ~eps / h ~ 1e-11.
      EXPECT_NEAR(
          g[i], (control::joint_limit_potential(limits, qp) - control::joint_limit_potential(limits, qm)) / 2e-5, 1e-9);
    }
  }
  const VectorXd mid = 0.5 * (limits.position_lower + limits.position_upper);
  VectorXd g(7);
  control::joint_limit_potential_gradient(limits, mid, g);
  EXPECT_EQ(control::joint_limit_potential(limits, mid), 0.0);
  EXPECT_LT(g.norm(), 1e-15);
  // At theta = theta+ every term is -(1/2)^2 / (2n): beta = -1/8.
  EXPECT_NEAR(control::joint_limit_potential(limits, limits.position_upper), -0.125, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// KC without constraints (eq 2.34)
// ---------------------------------------------------------------------------------------------

TEST(KinematicControl, UnconstrainedCommandIsTheMinimumNormSolutionOfTheTrackingEquality) {
  std::mt19937 rng(3);
  int checked = 0;
  double worst_lib = 0.0, worst_fd = 0.0;
  for (int trial = 0; trial < test::scaled_count(120); ++trial) {
    const bool position_only = trial % 3 != 0;
    std::uniform_int_distribution<int> pick_n(position_only ? 4 : 7, 10);
    auto k = random_case(rng, pick_n(rng), position_only, 0, 0.01);
    const auto& p = k.problem;
    control::KinematicControl kc(p, kc_settings(p.task_rows()));
    const int n = p.dof();
    control::Command cmd(n);
    // A configuration near q0 (the trajectory starts at the tip there, so the error is small).
    const VectorXd q = k.q0 + 0.01 * VectorXd::Random(n);
    const double t = 0.3;
    kc.step(q, t, VectorXd::Zero(n), cmd);
    ASSERT_TRUE(inside_limits(p, q, cmd.u));
    if (kc.velocity_limited() || cmd.info.guard_clipped || !strictly_inside_limits(p, q, cmd.u)) continue;
    // The library's task Jacobian, from an independent SVD: exclude damped (near-singular) cases.
    kinematics::Workspace ws(*p.robot);
    kinematics::compute_forward(*p.robot, q, ws);
    control::TipTask task(p);
    kinematics::Matrix6X Je(6, n);
    kinematics::point_jacobian(*p.robot, ws, p.tip, Je);
    task.evaluate(ws, Je, t);
    if (smallest_singular_ratio(task.jacobian()) < 2e-3) continue;
    ++checked;
    // u_p from the trajectory and FK; the orientation is held at the first step, so its error is 0.
    VectorXd u_p = VectorXd::Zero(p.task_rows());
    u_p.head<3>() = expected_task_velocity(p, kc.settings().kp_per_s, q, t);
    EXPECT_LT((kc.task_velocity() - u_p).norm(), 1e-12);
    // J u = u_p: to 1e-10 with the analytic Jacobian (roundoff of the factorisation), to 1e-7 by FD of FK.
    const double lib = (task.jacobian() * cmd.u - u_p).norm(), fd = (fd_task_rate(p, q, cmd.u) - u_p).norm();
    worst_lib = std::max(worst_lib, lib);
    worst_fd = std::max(worst_fd, fd);
    EXPECT_LT(lib, 1e-10) << "trial " << trial;
    EXPECT_LT(fd, 1e-7) << "trial " << trial;
    EXPECT_LT(cmd.info.tracking_residual_m, 1e-10);
    // Minimum norm: the same as an SVD pseudo-inverse of the task Jacobian.
    EXPECT_LT((cmd.u - reference_pinv(task.jacobian(), 1e-9) * u_p).norm(), 1e-9 * std::max(1.0, cmd.u.norm()));
  }
  EXPECT_GT(checked, test::scaled_count(120) / 3);
  std::cout << "[ max err  ] unconstrained |J u - u_p|: analytic J " << worst_lib << ", FD of FK " << worst_fd << " ("
            << checked << " cases)\n";
}

// In an ideal loop (theta' = u) eq 2.35 gives e' = -K_p e: e(t) = e(0) exp(-K_p t) per axis, whatever p_d(t).
// The discrete loop theta += u T deviates by O(T): Euler's (1 - K T)^k against exp(-K k T) differs by at most
// K T / (2e) |e0| ~ 7e-4 |e0| for K = 3.75, T = 1e-3, plus the second-order motion of FK over a step.
// So the deviation is checked to shrink like T (halving T halves it) and to be below 2e-3 |e0| at T = 1e-3.
TEST(KinematicControl, ClosedLoopErrorDecaysLikeTheClosedFormExponential) {
  auto base = test::thesis_4_5_problem(1e-3, false);
  const VectorXd q0 = test::table_4_2_start();
  const Eigen::Vector3d e0(0.01, -0.02, 0.015);
  const Eigen::Vector3d start = tip_position(base, q0) + e0;  // p_d(0) - p(0) = e0
  base.trajectory = std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(start));
  const auto settings = kc_settings();
  double deviation[2] = {0, 0};
  for (int pass = 0; pass < 2; ++pass) {
    auto p = base;
    p.period_s = pass == 0 ? 1e-3 : 5e-4;
    control::KinematicControl kc(p, settings);
    VectorXd q = q0;
    control::Command cmd(7);
    const int steps = static_cast<int>(std::lround(2.0 / p.period_s));
    for (int k = 0; k <= steps; ++k) {
      const double t = k * p.period_s;
      Eigen::Vector3d pd, vd;
      p.trajectory->evaluate(t, pd, vd);
      const Eigen::Vector3d e = pd - tip_position(p, q);
      const Eigen::Vector3d closed_form = (e0.array() * (-settings.kp_per_s.array() * t).exp()).matrix();
      deviation[pass] = std::max(deviation[pass], (e - closed_form).cwiseAbs().maxCoeff());
      kc.step(q, t, cmd.u, cmd);
      ASSERT_FALSE(kc.velocity_limited() || cmd.info.guard_clipped) << "t = " << t;
      q += p.period_s * cmd.u;
    }
  }
  std::cout << "[ measured ] max |e(t) - e0 exp(-K t)|: " << deviation[0] << " m (T = 1 ms), " << deviation[1]
            << " m (T = 0.5 ms), |e0| = " << e0.norm() << " m\n";
  EXPECT_LT(deviation[0], 2e-3 * e0.norm());
  EXPECT_GT(deviation[0] / deviation[1], 1.6);  // first order in T
  EXPECT_LT(deviation[0] / deviation[1], 2.4);
}

// ---------------------------------------------------------------------------------------------
// KC with constraints (eqs 3.12-3.16)
// ---------------------------------------------------------------------------------------------

TEST(KinematicControl, ThesisSettingMeetsTheConstraintAndTheTrackingEqualityAlongAClosedLoop) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  ASSERT_EQ(p.constraints.front().frame(), 4);
  ASSERT_EQ(p.robot->point_on_link("c", "right_lower_elbow", Eigen::Vector3d::Zero()).frame, 4);  // b = 4
  auto settings = kc_settings();
  settings.k_r = 10.0;  // a Pareto point of thesis 4.5 (k_b = 5 has no effect here, see below)
  settings.k_b = 5.0;
  control::KinematicControl kc(p, settings);
  manipulability::ConstrainedJacobian cj(*p.robot, p.tip, p.constraints.front(), true);
  kinematics::Workspace ws(*p.robot);
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  int unclipped = 0;
  double worst_a = 0.0, worst_fd = 0.0, worst_track = 0.0;
  for (int k = 0; k < 800; ++k) {  // the 40 s of eq 4.9
    const double t = k * p.period_s;
    kc.step(q, t, cmd.u, cmd);
    ASSERT_TRUE(inside_limits(p, q, cmd.u)) << "t = " << t;
    ASSERT_EQ(cmd.info.status, control::StepStatus::Solved);
    if (!kc.velocity_limited() && !cmd.info.guard_clipped) {
      ++unclipped;
      kinematics::compute_forward(*p.robot, q, ws);
      cj.compute(ws, false);
      const double a = std::abs((cj.constraint_rows() * cmd.u.head(4))[0]);
      const double fd = fd_constraint_residual(p, q, cmd.u, t).norm();
      const Eigen::Vector3d u_p = expected_task_velocity(p, settings.kp_per_s, q, t);
      const double track = (cj.tip_jacobian().topRows<3>() * cmd.u - u_p).norm();
      worst_a = std::max(worst_a, a);
      worst_fd = std::max(worst_fd, fd);
      worst_track = std::max(worst_track, track);
      EXPECT_LT(a, 1e-10) << "t = " << t;  // roundoff of Z and A^+ on entries ~1
      EXPECT_LT(fd, 1e-8) << "t = " << t;  // FD of the constraint point (see fd_task_rate)
      EXPECT_LT(track, 1e-10) << "t = " << t;
      EXPECT_LT(cmd.info.constraint_residual, 1e-10);
    }
    q += p.period_s * cmd.u;
  }
  EXPECT_GT(unclipped, 700);
  std::cout << "[ max err  ] Baxter 4.5, 800 steps (" << unclipped << " unclipped): |A u - v_d| " << worst_a << ", FD "
            << worst_fd << " m/s; |J_v u - u_p| " << worst_track << " m/s\n";
}

TEST(KinematicControl, RandomConstrainedChainsMeetBothEqualitiesIncludingRheonomicOnes) {
  std::mt19937 rng(4);
  int checked = 0;
  double worst_c = 0.0, worst_t = 0.0;
  for (int trial = 0; trial < test::scaled_count(150); ++trial) {
    const bool position_only = trial % 2 == 0;
    const int k = position_only ? 3 : 6;
    std::uniform_int_distribution<int> pick_m(1, position_only ? 2 : 3);
    const int m = pick_m(rng);
    std::uniform_int_distribution<int> pick_n(std::max(m + 2, k + m + 1), 11);  // room for the task: n - m > k
    auto rc = random_case(rng, pick_n(rng), position_only, m);
    const auto& p = rc.problem;
    auto settings = kc_settings(k);
    settings.k_r = trial % 3 == 0 ? 0.5 : 0.0;
    settings.k_b = trial % 3 == 1 ? 0.5 : 0.0;
    settings.wb_push = control::WbPushMode::TaskNullSpace;  // keeps both equalities (JointSpace may not)
    settings.k_joint_limits = trial % 4 == 0 ? 0.2 : 0.0;
    control::KinematicControl kc(p, settings);
    const int n = p.dof();
    const VectorXd q = rc.q0 + 0.01 * VectorXd::Random(n);
    const double t = 0.7;
    control::Command cmd(n);
    kc.step(q, t, VectorXd::Zero(n), cmd);
    ASSERT_TRUE(inside_limits(p, q, cmd.u));
    manipulability::ConstrainedJacobian cj(*p.robot, p.tip, p.constraints.front(), position_only);
    kinematics::Workspace ws(*p.robot);
    kinematics::compute_forward(*p.robot, q, ws);
    cj.compute(ws, false);
    if (kc.velocity_limited() || cmd.info.guard_clipped || kc.task_pseudoinverse().damping() > 0 ||
        cj.constraint_conditioning() < 1e-3 || smallest_singular_ratio(cj.constraint_rows()) < 2e-3)
      continue;
    ++checked;
    const double c_err = fd_constraint_residual(p, q, cmd.u, t).norm();
    VectorXd u_p = VectorXd::Zero(k);
    u_p.head<3>() = expected_task_velocity(p, settings.kp_per_s, q, t);  // orientation held: error 0 at the first step
    const double t_err = (fd_task_rate(p, q, cmd.u) - u_p).norm();
    worst_c = std::max(worst_c, c_err);
    worst_t = std::max(worst_t, t_err);
    EXPECT_LT(c_err, 1e-7) << "trial " << trial;  // FD of the constraint point, |u| up to ~2
    EXPECT_LT(t_err, 1e-7) << "trial " << trial;
    EXPECT_LT(cmd.info.constraint_residual, 1e-9);
    EXPECT_LT(cmd.info.tracking_residual_m, 1e-9);
  }
  EXPECT_GT(checked, test::scaled_count(150) / 4);
  std::cout << "[ max err  ] random constrained chains (" << checked << "): FD |D V_c - v_d| " << worst_c
            << ", FD |p' - u_p| " << worst_t << "\n";
}

// Thesis 4.6's rheonomic constraint, v_d = 0.01 sin(t) m/s, with the 4.5 geometry. Eq 3.12 as printed solves
// J_r [u_f; u_b+1..n] = u_p, but u_1..b = Z u_f + A^+ v_d also moves the tip by J_e1 A^+ v_d; holotrack subtracts
// that term. Checked: the tip follows u_p (FD of FK) and the constraint v_d, and the term is far from negligible.
TEST(KinematicControl, RheonomicConstraintKeepsTrackingThanksToTheParticularSolutionTerm) {
  auto p = test::thesis_4_5_problem(0.05, true);
  p.constraints.front().vd = {VectorXd::Zero(1), VectorXd::Constant(1, 0.01), 1.0, 0.0};
  control::KinematicControl kc(p, kc_settings());
  manipulability::ConstrainedJacobian cj(*p.robot, p.tip, p.constraints.front(), true);
  kinematics::Workspace ws(*p.robot);
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  double worst_track = 0, worst_constraint = 0, largest_term = 0;
  for (int k = 0; k < 240; ++k) {  // the 12 s of thesis 4.6
    const double t = k * p.period_s;
    kc.step(q, t, cmd.u, cmd);
    if (!kc.velocity_limited() && !cmd.info.guard_clipped) {
      const Eigen::Vector3d u_p = expected_task_velocity(p, kc.settings().kp_per_s, q, t);
      worst_track = std::max(worst_track, (fd_task_rate(p, q, cmd.u) - u_p).norm());
      worst_constraint = std::max(worst_constraint, fd_constraint_residual(p, q, cmd.u, t).norm());
    }
    kinematics::compute_forward(*p.robot, q, ws);
    cj.compute(ws, false);
    const MatrixXd A = cj.constraint_rows();
    const VectorXd particular =
        A.transpose() * (A * A.transpose()).inverse() * VectorXd::Constant(1, 0.01 * std::sin(t));
    largest_term = std::max(largest_term, (cj.tip_jacobian().topRows<3>().leftCols(4) * particular).norm());
    q += p.period_s * cmd.u;
  }
  std::cout << "[ measured ] thesis 4.6 v_d on the 4.5 geometry: |J_e1 A^+ v_d| up to " << largest_term
            << " m/s (the tip velocity error of eq 3.12 as printed); holotrack: FD |p' - u_p| " << worst_track
            << ", |D V_c - v_d| " << worst_constraint << " m/s\n";
  EXPECT_LT(worst_track, 1e-7);
  EXPECT_LT(worst_constraint, 1e-7);
  EXPECT_GT(largest_term, 1e-3);
}

// In the thesis' setting (b = 4, position-only) null(S J_4) = span(e_4) and dw_b/dtheta_4 = 0: eq 3.13's term is 0.
TEST(KinematicControl, JointSpaceWbPushVanishesInTheThesisSettingButNotInGeneral) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  auto with = kc_settings(), without = kc_settings();
  with.k_b = 1000.0;  // the largest k_b of thesis 4.4
  with.wb_push = control::WbPushMode::JointSpace;
  control::KinematicControl a(p, with), b(p, without);
  VectorXd q = test::table_4_2_start();
  control::Command ca(7), cb(7);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    a.step(q, k * p.period_s, ca.u, ca);
    b.step(q, k * p.period_s, cb.u, cb);
    worst = std::max(worst, (ca.u - cb.u).cwiseAbs().maxCoeff());
    q += p.period_s * ca.u;
  }
  EXPECT_LT(worst, 1e-12);
  // A random chain where null(S J_b) is not spanned by a joint w_b ignores: the term does act.
  std::mt19937 rng(6);
  auto rc = random_case(rng, 9, true, 1);
  auto& c = rc.problem.constraints.front();
  c.point = rc.problem.robot->point_on_frame("c", 6, Eigen::Vector3d(0.05, 0.0, 0.0));
  with.k_b = 1.0;  // small enough to stay inside the velocity limits
  control::KinematicControl ra(rc.problem, with), rb(rc.problem, without);
  control::Command ra_cmd(9), rb_cmd(9);
  ra.step(rc.q0, 0.0, VectorXd::Zero(9), ra_cmd);
  rb.step(rc.q0, 0.0, VectorXd::Zero(9), rb_cmd);
  EXPECT_FALSE(ra.velocity_limited());
  EXPECT_GT((ra_cmd.u - rb_cmd.u).norm(), 1e-6);
  std::cout << "[ max err  ] JointSpace k_b = 1000 vs k_b = 0 on Baxter 4.5: " << worst << " rad/s\n";
}

double w_index(const task::TrackingProblem& p, const VectorXd& q, bool wb) {
  manipulability::ConstrainedJacobian cj(*p.robot, p.tip, p.constraints.front(), p.position_only);
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  cj.compute(ws, false);
  return wb ? cj.w_b() : cj.w_r();
}

// Closed loop of `steps` periods; returns the final configuration and the worst constraint residual.
VectorXd run_loop(const task::TrackingProblem& p, const control::KcSettings& s, int steps, double& worst_constraint) {
  control::KinematicControl kc(p, s);
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  worst_constraint = 0.0;
  for (int k = 0; k < steps; ++k) {
    kc.step(q, k * p.period_s, cmd.u, cmd);
    worst_constraint = std::max(worst_constraint, cmd.info.constraint_residual);
    q += p.period_s * cmd.u;
  }
  return q;
}

TEST(KinematicControl, NullSpaceGainsRaiseTheirIndexOverAShortClosedLoop) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  const int steps = 40;  // 2 s
  double c0 = 0, c1 = 0, c2 = 0;
  const VectorXd q_plain = run_loop(p, kc_settings(), steps, c0);
  auto push_b = kc_settings();
  push_b.k_b = 1000.0;
  push_b.wb_push = control::WbPushMode::TaskNullSpace;
  const VectorXd q_b = run_loop(p, push_b, steps, c1);
  auto push_r = kc_settings();
  push_r.k_r = 10.0;
  const VectorXd q_r = run_loop(p, push_r, steps, c2);
  const double wb0 = w_index(p, q_plain, true), wb1 = w_index(p, q_b, true);
  const double wr0 = w_index(p, q_plain, false), wr1 = w_index(p, q_r, false);
  std::cout << "[ measured ] after 2 s: w_b " << wb0 << " (k_b = 0) -> " << wb1
            << " (k_b = 1000, task null space); w_r " << wr0 << " (k_r = 0) -> " << wr1 << " (k_r = 10)\n";
  EXPECT_GT(wb1, wb0 * 1.01);
  EXPECT_GT(wr1, wr0 * 1.01);
  // The pushes live in the null spaces: the constraint holds in every step (residual at the returned u).
  EXPECT_LT(std::max({c0, c1, c2}), 1e-9);
}

TEST(KinematicControl, StackedConstraintsOnOneLinkAreEachMet) {
  auto p = test::thesis_4_5_problem(0.05, true);
  task::HolonomicConstraint second;
  second.name = "second";
  second.point = p.robot->point_on_frame("c2", 4, Eigen::Vector3d(0.0, 0.08, -0.03));
  second.point.frame_R_point = kinematics::rotation_from_rpy({0.3, -0.2, 0.5});
  second.D = MatrixXd::Zero(1, 6);
  second.D(0, 2) = 1.0;  // z displacement of the second point, in its own (rotated) frame
  second.vd = {VectorXd::Constant(1, 0.01), VectorXd::Constant(1, 0.005), 2.0, 0.0};
  p.constraints.push_back(second);
  control::KinematicControl kc(p, kc_settings());
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double t = k * p.period_s;
    kc.step(q, t, cmd.u, cmd);
    if (!kc.velocity_limited() && !cmd.info.guard_clipped) {
      const VectorXd r = fd_constraint_residual(p, q, cmd.u, t);  // each constraint at its own point
      worst = std::max(worst, r.cwiseAbs().maxCoeff());
      EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
    }
    q += p.period_s * cmd.u;
  }
  std::cout << "[ max err  ] two stacked constraints on frame 4, FD residual " << worst << " m/s\n";
}

TEST(KinematicControl, RejectsConstraintsOnTwoLinksAndInvalidSettings) {
  auto p = test::thesis_4_5_problem(0.05, true);
  auto other = p.constraints.front();
  other.name = "other";
  other.point = p.robot->point_on_frame("c6", 6, Eigen::Vector3d::Zero());
  p.constraints.push_back(other);
  try {
    control::KinematicControl kc(p, kc_settings());
    FAIL() << "expected holotrack::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("KC supports constraints on one link only; use qp or sqp"), std::string::npos)
        << e.what();
  }
  control::MethodSpec spec;
  spec.kind = control::MethodKind::Kc;
  EXPECT_THROW(control::make_controller(p, spec), Error);
  auto q = test::thesis_4_5_problem(0.05, true);
  auto bad = kc_settings();
  bad.kp_per_s = VectorXd::Constant(6, 1.0);  // 6 gains for a 3-row task
  EXPECT_THROW((control::KinematicControl{q, bad}), Error);
  q.period_s = 0.0;  // T = 0 is rejected
  EXPECT_THROW((control::KinematicControl{q, kc_settings()}), Error);
  auto same = test::thesis_4_5_problem(0.05, true);
  same.constraints.push_back(same.constraints.front());
  same.constraints.back().name = "duplicate";
  EXPECT_THROW((control::KinematicControl{same, kc_settings()}), Error);  // stacked rows dependent
}

// ---------------------------------------------------------------------------------------------
// Limits and degenerate inputs
// ---------------------------------------------------------------------------------------------

TEST(KinematicControl, VelocityLimitModesClampEachJointOrScaleTheWholeCommand) {
  auto loose = test::thesis_4_5_problem(0.05, true);
  auto tight = loose;
  model::JointLimits limits = loose.robot->limits();
  limits.velocity_max.setConstant(0.02);
  tight.robot = std::make_shared<const model::Robot>(loose.robot->with_limits(limits));
  auto clamp = kc_settings(), scale = kc_settings();
  scale.velocity_limits = control::VelocityLimitMode::Scale;
  control::KinematicControl raw(loose, clamp), clamped(tight, clamp), scaled(tight, scale);
  std::mt19937 rng(8);
  int limited = 0;
  for (int trial = 0; trial < test::scaled_count(30); ++trial) {
    const VectorXd q = test::table_4_2_start() + 0.2 * VectorXd::Random(7);
    control::Command cr(7), cc(7), cs(7);
    raw.step(q, 3.0 + trial, cr.u, cr);
    clamped.step(q, 3.0 + trial, cc.u, cc);
    scaled.step(q, 3.0 + trial, cs.u, cs);
    // Only the velocity stage may act: the one-period joint-limit box must not bind anywhere.
    if (raw.velocity_limited() || cr.info.guard_clipped || cc.info.guard_clipped || cs.info.guard_clipped) continue;
    if (cr.u.cwiseAbs().maxCoeff() <= 0.02) continue;
    ++limited;
    for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(cc.u[i], std::clamp(cr.u[i], -0.02, 0.02));  // Table 3.4
    const double ratio = (cr.u.array().abs() / 0.02).maxCoeff();
    EXPECT_LT((cs.u - cr.u / ratio).norm(), 1e-15 * cr.u.norm());  // same direction, largest ratio 1
    EXPECT_NEAR(cs.u.cwiseAbs().maxCoeff(), 0.02, 1e-16);
    EXPECT_TRUE(clamped.velocity_limited() && scaled.velocity_limited());
  }
  EXPECT_GT(limited, 0);
}

TEST(KinematicControl, JointsAtALimitAreNotPushedFurtherAndCommandsStayInTheBox) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < test::scaled_count(60); ++trial) {
    const bool constrained = trial % 2 == 0;
    auto rc = random_case(rng, 8, true, constrained ? 1 : 0, 0.05);
    const auto& p = rc.problem;
    auto s = kc_settings();
    s.k_r = 1.0;
    s.k_joint_limits = 1.0;
    control::KinematicControl kc(p, s);
    VectorXd q = test::random_configuration(rng, *p.robot);
    const int j = trial % 8;
    q[j] = trial % 4 < 2 ? p.robot->limits().position_upper[j] : p.robot->limits().position_lower[j];
    control::Command cmd(8);
    kc.step(q, 1.0, cmd.u, cmd);
    EXPECT_TRUE(inside_limits(p, q, cmd.u));
    if (trial % 4 < 2) {
      EXPECT_LE(cmd.u[j], 0.0);
    } else {
      EXPECT_GE(cmd.u[j], 0.0);
    }
    // One period later the joint is still within its range (theta + u T in [theta-, theta+]).
    const VectorXd next = q + p.period_s * cmd.u;
    EXPECT_TRUE((next.array() <= p.robot->limits().position_upper.array() + 1e-12).all());
    EXPECT_TRUE((next.array() >= p.robot->limits().position_lower.array() - 1e-12).all());
  }
}

TEST(KinematicControl, NanAnglesSingularArmAndTinyPeriodGiveFiniteBoundedCommands) {
  for (const bool constrained : {false, true}) {
    auto p = test::thesis_4_5_problem(0.05, constrained);
    auto s = kc_settings();
    s.k_r = 10.0;
    s.k_b = 5.0;
    control::KinematicControl kc(p, s);
    control::Command cmd(7);
    VectorXd q = test::table_4_2_start();
    q[2] = std::numeric_limits<double>::quiet_NaN();
    kc.step(q, 0.0, cmd.u, cmd);
    EXPECT_EQ(cmd.info.status, control::StepStatus::Fallback);
    EXPECT_TRUE(cmd.u.allFinite());
    EXPECT_EQ(cmd.u[2], 0.0);
    kc.step(test::table_4_2_start(), std::numeric_limits<double>::infinity(), cmd.u, cmd);
    EXPECT_EQ(cmd.info.status, control::StepStatus::Fallback);
    EXPECT_TRUE(cmd.u.isZero(0.0));
    // Baxter straight (theta = 0): a singular configuration of the position Jacobian (w_b = 0 exactly).
    const VectorXd straight = VectorXd::Zero(7);
    if (constrained) {
      EXPECT_LT(w_index(p, straight, true), 1e-12);
    }
    for (int k = 0; k < 5; ++k) {
      kc.step(straight, 0.1 * k, cmd.u, cmd);
      EXPECT_TRUE(inside_limits(p, straight, cmd.u)) << cmd.u.transpose();
      // The damped pseudo-inverse cannot meet J u = u_p at the singularity in every direction: such a step
      // is reported Infeasible, or by guard_clipped when the guard changed u; one reported Solved and unclipped
      // meets it.
      EXPECT_TRUE(cmd.info.status == control::StepStatus::Solved || cmd.info.status == control::StepStatus::Infeasible);
      if (cmd.info.status == control::StepStatus::Solved && !cmd.info.guard_clipped) {
        EXPECT_LT(cmd.info.tracking_residual_m, 1e-8);
      }
    }
    // T -> 0 (T = 0 itself is rejected by validate): the box is the velocity limits; no NaN.
    p.period_s = 1e-12;
    control::KinematicControl tiny(p, s);
    tiny.step(test::table_4_2_start(), 0.0, cmd.u, cmd);
    EXPECT_TRUE(inside_limits(p, test::table_4_2_start(), cmd.u));
  }
}

TEST(KinematicControl, FullPoseTaskHoldsTheInitialOrientation) {
  std::mt19937 rng(10);
  auto rc = random_case(rng, 8, false, 0, 0.01);
  const auto& p = rc.problem;
  control::KinematicControl kc(p, kc_settings(6));
  VectorXd q = rc.q0;
  const Eigen::Vector3d rpy0 = tip_rpy(p, q);
  control::Command cmd(8);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {  // 3 s of eq 4.9
    kc.step(q, k * p.period_s, cmd.u, cmd);
    q += p.period_s * cmd.u;
    const Eigen::Vector3d d = tip_rpy(p, q) - rpy0;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(std::remainder(d[i], 2 * std::numbers::pi)));
  }
  EXPECT_LT(worst, 1e-3) << "orientation drift";
  std::cout << "[ measured ] full-pose KC, 3 s of eq 4.9: orientation drift " << worst << " rad\n";
  EXPECT_EQ(std::string(control::to_string(control::MethodKind::Kc)), "kc");
  EXPECT_EQ(std::string(control::to_string(control::MethodKind::Qp)), "qp");
  EXPECT_EQ(std::string(control::to_string(control::MethodKind::Sqp)), "sqp");
  control::MethodSpec spec;
  spec.kind = control::MethodKind::Kc;
  spec.kc = kc_settings(6);
  EXPECT_EQ(control::make_controller(p, spec)->name(), "kc");
}

}  // namespace
}  // namespace holotrack
