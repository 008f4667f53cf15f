// QP trajectory tracking (thesis 3.2) against independent computations: a literal implementation of
// eqs 3.25-3.26, finite differences of the indexes and of the motion, KKT conditions solved here for the
// active set, brute-force active-set enumeration, NLopt's SLSQP, and the Taylor expansion of W(theta + u T).
#include <gtest/gtest.h>
#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/manipulability_model.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/qp_control.hpp"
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

control::QpSettings qp_settings(double alpha_b, double alpha_r,
                                control::QpDerivatives d = control::QpDerivatives::FiniteDifference) {
  control::QpSettings s;
  s.alpha_b = alpha_b;
  s.alpha_r = alpha_r;
  s.derivatives = d;
  return s;
}

// W = alpha_b sum w_b + alpha_r sum w_r from ConstrainedJacobian values only (no gradients), or alpha_r w(S J_e).
double objective_w(const task::TrackingProblem& p, double alpha_b, double alpha_r, const VectorXd& q) {
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  if (p.constraints.empty()) {
    kinematics::Matrix6X J(6, p.dof());
    kinematics::point_jacobian(*p.robot, ws, p.tip, J);
    const MatrixXd Js = J.topRows(p.task_rows());
    return alpha_r * std::sqrt(std::max(0.0, (Js * Js.transpose()).determinant()));
  }
  double w = 0.0;
  for (const auto& c : p.constraints) {
    manipulability::ConstrainedJacobian cj(*p.robot, p.tip, c, p.position_only);
    cj.compute(ws, false);
    w += alpha_b * cj.w_b() + alpha_r * cj.w_r();
  }
  return w;
}

// Eqs 3.25-3.26 as printed, over every joint (joint 1 included).
void literal_eq_3_25_3_26(const task::TrackingProblem& p, double ab, double ar, const VectorXd& q, double d,
                          VectorXd& grad, MatrixXd& H) {
  const int n = p.dof();
  auto gradient = [&](const VectorXd& x) {
    VectorXd g(n);
    for (int i = 0; i < n; ++i) {
      VectorXd xp = x, xm = x;
      xp[i] += d;
      xm[i] -= d;
      g[i] = (objective_w(p, ab, ar, xp) - objective_w(p, ab, ar, xm)) / (2 * d);  // eq 3.25
    }
    return g;
  };
  grad = gradient(q);
  H.resize(n, n);
  for (int i = 0; i < n; ++i) {
    VectorXd qp = q, qm = q;
    qp[i] += d;
    qm[i] -= d;
    H.row(i) = (gradient(qp) - gradient(qm)).transpose() / (2 * d);  // eq 3.26
  }
}

task::TrackingProblem random_problem(std::mt19937& rng, int n, int constraints, double period_s = 0.05) {
  task::TrackingProblem p;
  p.robot = std::make_shared<const model::Robot>(test::random_chain(rng, n));
  p.tip = test::tip_point(*p.robot);
  p.position_only = true;
  p.period_s = period_s;
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> pick_b(2, n - 1);
  for (int c = 0; c < constraints; ++c) {
    task::HolonomicConstraint hc;
    hc.name = "c" + std::to_string(c);
    hc.point = p.robot->point_on_frame("c", pick_b(rng), 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    hc.D = MatrixXd::Zero(1, 6);
    hc.D.row(0).head<3>() = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    hc.vd = {VectorXd::Constant(1, 0.005), VectorXd::Constant(1, 0.01), 1.0, 0.0};
    p.constraints.push_back(hc);
  }
  return p;
}

void set_trajectory_through_tip(task::TrackingProblem& p, const VectorXd& q) {
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, p.tip)));
}

// ---------------------------------------------------------------------------------------------
// The quadratic model (eqs 3.22-3.26)
// ---------------------------------------------------------------------------------------------

TEST(ManipulabilityModel, FiniteDifferenceModeIsEqs325And326AsPrinted) {
  std::mt19937 rng(21);
  double worst_g = 0, worst_h = 0;
  for (int trial = 0; trial < test::scaled_count(6); ++trial) {
    auto p = trial == 0 ? test::thesis_4_5_problem() : random_problem(rng, 7, trial % 3);
    const VectorXd q = trial == 0 ? test::table_4_2_start() : test::random_configuration(rng, *p.robot);
    control::ManipulabilityModel model(p, 1.0, 0.7, control::QpDerivatives::FiniteDifference, 0.01);
    kinematics::Workspace ws(*p.robot);
    model.compute(q, ws);
    VectorXd g;
    MatrixXd H;
    literal_eq_3_25_3_26(p, 1.0, 0.7, q, 0.01, g, H);
    // The same differences in another order: agreement to roundoff, eps |W| / delta^2 ~ 1e-12 relative.
    const double scale_g = std::max(g.cwiseAbs().maxCoeff(), 1e-12), scale_h = std::max(H.cwiseAbs().maxCoeff(), 1e-12);
    worst_g = std::max(worst_g, (model.gradient() - g).cwiseAbs().maxCoeff() / scale_g);
    worst_h = std::max(worst_h, (model.hessian() - H).cwiseAbs().maxCoeff() / scale_h);
    EXPECT_LT((model.gradient() - g).cwiseAbs().maxCoeff(), 1e-9 * scale_g) << "trial " << trial;
    EXPECT_LT((model.hessian() - H).cwiseAbs().maxCoeff(), 1e-8 * scale_h) << "trial " << trial;
    EXPECT_NEAR(model.value(), objective_w(p, 1.0, 0.7, q), 1e-14);
  }
  std::cout << "[ max err  ] FD model vs literal eqs 3.25-3.26: gradient " << worst_g << ", Hessian " << worst_h
            << " (relative)\n";
}

TEST(ManipulabilityModel, IndexesDoNotDependOnTheFirstJoint) {
  // The reason the model skips joint 1: a rigid motion of the whole chain leaves every volume unchanged.
  std::mt19937 rng(22);
  for (int trial = 0; trial < test::scaled_count(40); ++trial) {
    auto p = random_problem(rng, 6, trial % 3);
    const VectorXd q = test::random_configuration(rng, *p.robot);
    VectorXd q1 = q;
    q1[0] = -q[0] + 0.5;  // large change (prismatic first joints included: range 0.6 m)
    const double w0 = objective_w(p, 1.0, 1.0, q), w1 = objective_w(p, 1.0, 1.0, q1);
    EXPECT_NEAR(w0, w1, 1e-12 * std::max(1.0, w0)) << "trial " << trial;
  }
}

TEST(ManipulabilityModel, ExactModeMatchesIndependentDifferencesOfW) {
  std::mt19937 rng(23);
  double worst_g = 0, worst_h = 0;
  for (int trial = 0; trial < test::scaled_count(8); ++trial) {
    auto p = trial == 0 ? test::thesis_4_5_problem() : random_problem(rng, 7, 1 + trial % 2);
    const VectorXd q = trial == 0 ? test::table_4_2_start() : test::random_configuration(rng, *p.robot);
    control::ManipulabilityModel model(p, 0.8, 1.2, control::QpDerivatives::Exact, 1e-4);
    kinematics::Workspace ws(*p.robot);
    model.compute(q, ws);
    const int n = p.dof();
    // Fourth-order central differences of W values, h = 1e-3: truncation h^4 |W^(5)| ~ 1e-12, roundoff eps W / h ~
    // 1e-13. The Hessian by the second-order 4-point stencil at h and h/2, Richardson-extrapolated (4 H(h/2) - H(h)) /
    // 3: truncation O(h^4), roundoff ~eps W / (h/2)^2 ~ 1e-9 W.
    VectorXd g(n);
    MatrixXd H(n, n);
    const double h = 1e-3;
    auto W = [&](const VectorXd& x) { return objective_w(p, 0.8, 1.2, x); };
    auto mixed = [&](int i, int j, double s) {
      VectorXd e = VectorXd::Zero(n), f = VectorXd::Zero(n);
      e[i] = s;
      f[j] = s;
      return (W(q + e + f) - W(q + e - f) - W(q - e + f) + W(q - e - f)) / (4 * s * s);
    };
    for (int i = 0; i < n; ++i) {
      VectorXd e = VectorXd::Zero(n);
      e[i] = h;
      g[i] = (-W(q + 2 * e) + 8 * W(q + e) - 8 * W(q - e) + W(q - 2 * e)) / (12 * h);
      for (int j = 0; j <= i; ++j) H(i, j) = H(j, i) = (4 * mixed(i, j, h / 2) - mixed(i, j, h)) / 3;
    }
    const double scale_g = std::max(g.cwiseAbs().maxCoeff(), 1e-9), scale_h = std::max(H.cwiseAbs().maxCoeff(), 1e-9);
    worst_g = std::max(worst_g, (model.gradient() - g).cwiseAbs().maxCoeff() / scale_g);
    worst_h = std::max(worst_h, (model.hessian() - H).cwiseAbs().maxCoeff() / scale_h);
    EXPECT_LT((model.gradient() - g).cwiseAbs().maxCoeff(), 1e-6 * scale_g) << "trial " << trial;
    // Model: central differences of the exact gradient, delta = 1e-4 (error ~delta^2 |W^(4)| ~ 1e-8 relative); the
    // reference above is good to ~3e-6 relative (observed), hence 3e-5.
    EXPECT_LT((model.hessian() - H).cwiseAbs().maxCoeff(), 3e-5 * scale_h) << "trial " << trial;
  }
  std::cout << "[ max err  ] exact model vs differences of W: gradient " << worst_g << ", Hessian " << worst_h
            << " (relative)\n";
}

// W(theta + u T) = W + T grad' u + T^2/2 u' H u + O(T^3): the expansion the QP objective is built on (the rate
// form divides by T). The remainder must shrink 8x when T halves; eq 3.22 read literally (no T) would not
// even be consistent in its first two terms.
TEST(ManipulabilityModel, PredictsTheChangeOfWOverOnePeriodToThirdOrder) {
  const auto p = test::thesis_4_5_problem();
  control::ManipulabilityModel model(p, 1.0, 1.0, control::QpDerivatives::Exact, 1e-4);
  kinematics::Workspace ws(*p.robot);
  const VectorXd q = test::table_4_2_start();
  model.compute(q, ws);
  const VectorXd u = (VectorXd(7) << 0.3, -0.2, 0.5, 0.1, -0.4, 0.6, 0.2).finished();
  double previous = 0.0;
  for (const double T : {0.2, 0.1, 0.05}) {
    const double actual = objective_w(p, 1.0, 1.0, q + u * T) - objective_w(p, 1.0, 1.0, q);
    const double predicted = T * model.gradient().dot(u) + 0.5 * T * T * u.dot(model.hessian() * u);
    const double remainder = std::abs(actual - predicted);
    std::cout << "[ measured ] T = " << T << ": dW = " << actual << ", quadratic model remainder " << remainder << "\n";
    if (previous > 0) {
      EXPECT_GT(previous / remainder, 6.0);  // ~8 for a third-order remainder
      EXPECT_LT(previous / remainder, 10.0);
    }
    previous = remainder;
  }
}

// ---------------------------------------------------------------------------------------------
// The QP (eqs 3.27-3.28) and its solution
// ---------------------------------------------------------------------------------------------

struct Kkt {
  double stationarity = 0, equality = 0, bound = 0, sign = 0;
};

// KKT residuals of min 0.5 u'Hu + g'u s.t. E u = e, l <= u <= h at u, with the multipliers solved here:
// H u + g = E' lambda + sum_active mu_i e_i (least squares over the active set found from u), mu_i >= 0 at l, <= 0 at
// h.
Kkt kkt(const MatrixXd& H, const VectorXd& g, const MatrixXd& E, const VectorXd& e, const VectorXd& lo,
        const VectorXd& hi, const VectorXd& u) {
  const int n = static_cast<int>(u.size()), m = static_cast<int>(E.rows());
  std::vector<int> active;
  for (int i = 0; i < n; ++i)
    if (u[i] <= lo[i] + 1e-9 || u[i] >= hi[i] - 1e-9) active.push_back(i);
  MatrixXd N(n, m + static_cast<int>(active.size()));
  N.leftCols(m) = E.transpose();
  for (std::size_t a = 0; a < active.size(); ++a) N.col(m + static_cast<int>(a)) = VectorXd::Unit(n, active[a]);
  const VectorXd grad = H * u + g;
  const VectorXd lambda = N.completeOrthogonalDecomposition().solve(grad);
  Kkt r;
  r.stationarity = (N * lambda - grad).cwiseAbs().maxCoeff();
  r.equality = m > 0 ? (E * u - e).cwiseAbs().maxCoeff() : 0.0;
  r.bound = std::max((lo - u).maxCoeff(), (u - hi).maxCoeff());
  for (std::size_t a = 0; a < active.size(); ++a) {
    const int i = active[a];
    const double mu = lambda[m + static_cast<int>(a)];
    if (lo[i] == hi[i]) continue;  // a fixed joint: either sign
    r.sign = std::max(r.sign, u[i] <= lo[i] + 1e-9 ? -mu : mu);
  }
  return r;
}

TEST(QpControl, KktConditionsHoldAlongTheThesisClosedLoopAndOnRandomChains) {
  struct Run {
    task::TrackingProblem problem;
    VectorXd q0;
    control::QpSettings settings;
    int steps;
  };
  std::vector<Run> runs;
  for (const auto d : {control::QpDerivatives::FiniteDifference, control::QpDerivatives::Exact})
    runs.push_back({test::thesis_4_5_problem(0.05, true), test::table_4_2_start(), qp_settings(1.0, 1.0, d), 200});
  runs.push_back(
      {test::thesis_4_5_problem(0.012, true), test::table_4_2_start(), qp_settings(2.0, 0.2), 200});  // thesis T
  std::mt19937 rng(24);
  for (int trial = 0; trial < test::scaled_count(6); ++trial) {
    auto p = random_problem(rng, 8, trial % 3, 0.02);
    const VectorXd q0 = 0.5 * test::random_configuration(rng, *p.robot);
    set_trajectory_through_tip(p, q0);
    runs.push_back(
        {p, q0,
         qp_settings(0.5, 0.5, trial % 2 ? control::QpDerivatives::Exact : control::QpDerivatives::FiniteDifference),
         30});
  }
  Kkt worst;
  int solved = 0, total = 0;
  for (const auto& run : runs) {
    control::QpControl qp(run.problem, run.settings);
    const int n = run.problem.dof();
    VectorXd q = run.q0;
    control::Command cmd(n);
    for (int k = 0; k < run.steps; ++k) {
      const double t = k * run.problem.period_s;
      qp.step(q, t, cmd.u, cmd);
      ++total;
      ASSERT_TRUE(cmd.u.allFinite());
      if (cmd.info.status == control::StepStatus::Solved) {
        ++solved;
        const Kkt r = kkt(qp.hessian(), qp.gradient(), qp.equality_matrix(), qp.equality_rhs(), qp.lower_bounds(),
                          qp.upper_bounds(), cmd.u);
        // Scales: H up to ~1e2 (T alpha |H_W| and 1e-6 floor), u up to ~2 rad/s, the solver's tolerance 1e-9.
        EXPECT_LT(r.equality, 1e-8) << "step " << k;
        EXPECT_LT(r.bound, 1e-12) << "step " << k;  // the guard projects into the box
        EXPECT_LT(r.stationarity, 1e-8 * std::max(1.0, qp.hessian().norm())) << "step " << k;
        EXPECT_LT(r.sign, 1e-8) << "step " << k;
        worst = {std::max(worst.stationarity, r.stationarity), std::max(worst.equality, r.equality),
                 std::max(worst.bound, r.bound), std::max(worst.sign, r.sign)};
        EXPECT_LT(cmd.info.tracking_residual_m, 1e-8);
        EXPECT_LT(cmd.info.constraint_residual, 1e-8);
      }
      // The objective is the convexified model: eigenvalues max(l, regularization) of -T H_W, same eigenvectors.
      Eigen::SelfAdjointEigenSolver<MatrixXd> em(qp.model_hessian()), eh(qp.hessian());
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(eh.eigenvalues()[i], std::max(em.eigenvalues()[i], run.settings.regularization),
                    1e-12 * std::max(1.0, em.eigenvalues().cwiseAbs().maxCoeff()));
      EXPECT_LT((qp.hessian() * qp.model_hessian() - qp.model_hessian() * qp.hessian()).norm(),
                1e-12 * std::max(1.0, qp.model_hessian().squaredNorm()));
      EXPECT_LT((qp.model_hessian() + run.problem.period_s * qp.model().hessian()).norm(),
                1e-15 * std::max(1.0, qp.model_hessian().norm()));
      EXPECT_EQ(qp.gradient(), -qp.model().gradient());
      q += run.problem.period_s * cmd.u;
    }
  }
  EXPECT_GT(solved, total * 3 / 4);
  std::cout << "[ max err  ] QP KKT over " << solved << "/" << total << " solved steps: stationarity "
            << worst.stationarity << ", equality " << worst.equality << ", bounds " << worst.bound
            << ", multiplier sign " << worst.sign << "\n";
}

TEST(QpControl, EqualitiesAreTheTrackingAndConstraintVelocitiesOfTheMotion) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  control::QpControl qp(p, qp_settings(1.0, 1.0));
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  double worst_t = 0, worst_c = 0;
  const double h = 1e-6;  // central differences of FK: ~1e-9 accuracy (see kc_test)
  for (int k = 0; k < 100; ++k) {
    const double t = k * p.period_s;
    qp.step(q, t, cmd.u, cmd);
    if (cmd.info.status == control::StepStatus::Solved) {
      kinematics::Workspace ws(*p.robot);
      auto tip = [&](const VectorXd& x) {
        kinematics::compute_forward(*p.robot, x, ws);
        return Eigen::Vector3d(kinematics::point_position_m(ws, p.tip));
      };
      Eigen::Vector3d pd, vd;
      p.trajectory->evaluate(t, pd, vd);
      const Eigen::Vector3d rate = (tip(q + h * cmd.u) - tip(q - h * cmd.u)) / (2 * h);
      const Eigen::Vector3d target = vd + qp.settings().k1_per_s * (pd - tip(q));  // eq 3.28a
      worst_t = std::max(worst_t, (rate - target).norm());
      const auto& c = p.constraints.front();
      kinematics::compute_forward(*p.robot, q + h * cmd.u, ws);
      const Eigen::Vector3d cp = kinematics::point_position_m(ws, c.point);
      kinematics::compute_forward(*p.robot, q - h * cmd.u, ws);
      const Eigen::Vector3d cm = kinematics::point_position_m(ws, c.point);
      kinematics::compute_forward(*p.robot, q, ws);
      const Eigen::Vector3d vc = kinematics::point_rotation(ws, c.point).transpose() * (cp - cm) / (2 * h);
      worst_c = std::max(worst_c, std::abs(vc.x()));  // D = [1 0 0 0 0 0], v_d = 0 (eq 3.28b)
    }
    q += p.period_s * cmd.u;
  }
  EXPECT_LT(worst_t, 1e-7);
  EXPECT_LT(worst_c, 1e-7);
  std::cout << "[ max err  ] QP equalities by FD of FK: tracking " << worst_t << ", constraint " << worst_c << " m/s\n";
}

// Brute force: every assignment of the 7 joints to {free, lower, upper} (3^7 = 2187), the equality-constrained
// QP on the free ones solved directly; the feasible candidate of least objective is the optimum of the convex QP.
// The minimiser of 1/2 u'Hu + g'u subject to E u = e and lo <= u <= hi by enumerating every bound state of every
// joint (free, at lower, at upper: 3^n KKT systems), keeping the feasible point of least objective. Returns an empty
// vector when no state is feasible.
VectorXd brute_force_qp(const MatrixXd& H, const VectorXd& g, const MatrixXd& E, const VectorXd& e, const VectorXd& lo,
                        const VectorXd& hi) {
  const int n = static_cast<int>(H.rows()), m = static_cast<int>(E.rows());
  int states = 1;
  for (int i = 0; i < n; ++i) states *= 3;
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_u;
  for (int code = 0; code < states; ++code) {
    std::vector<int> state(n);
    for (int i = 0, c = code; i < n; ++i, c /= 3) state[i] = c % 3;  // 0 free, 1 lower, 2 upper
    VectorXd u = VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0)
        free.push_back(i);
      else
        u[i] = state[i] == 1 ? lo[i] : hi[i];
    }
    const int f = static_cast<int>(free.size());
    MatrixXd K = MatrixXd::Zero(f + m, f + m);
    VectorXd r(f + m);
    for (int a = 0; a < f; ++a) {
      for (int b = 0; b < f; ++b) K(a, b) = H(free[a], free[b]);
      for (int j = 0; j < m; ++j) K(a, f + j) = K(f + j, a) = E(j, free[a]);
      r[a] = -g[free[a]] - H.row(free[a]).dot(u);
    }
    r.tail(m) = e - E * u;
    Eigen::FullPivLU<MatrixXd> lu(K);
    if (lu.rank() < f + m) continue;
    const VectorXd x = lu.solve(r);
    for (int a = 0; a < f; ++a) u[free[a]] = x[a];
    if ((u - lo).minCoeff() < -1e-9 || (hi - u).minCoeff() < -1e-9 || (E * u - e).cwiseAbs().maxCoeff() > 1e-8)
      continue;
    const double obj = 0.5 * u.dot(H * u) + g.dot(u);
    if (obj < best) {
      best = obj;
      best_u = u;
    }
  }
  return best_u;
}

TEST(QpControl, MatchesBruteForceActiveSetEnumeration) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  control::QpControl qp(p, qp_settings(1.0, 1.0, control::QpDerivatives::Exact));
  VectorXd q = test::table_4_2_start();
  control::Command cmd(7);
  int compared = 0;
  double worst_u = 0;
  for (int k = 0; k < 120; ++k) {
    qp.step(q, k * p.period_s, cmd.u, cmd);
    if (k % 20 == 0 && cmd.info.status == control::StepStatus::Solved) {
      const MatrixXd& H = qp.hessian();
      const VectorXd& g = qp.gradient();
      const VectorXd best_u =
          brute_force_qp(H, g, qp.equality_matrix(), qp.equality_rhs(), qp.lower_bounds(), qp.upper_bounds());
      ASSERT_GT(best_u.size(), 0);
      ++compared;
      const double best = 0.5 * best_u.dot(H * best_u) + g.dot(best_u);
      const double ours = 0.5 * cmd.u.dot(H * cmd.u) + g.dot(cmd.u);
      // The minimiser of a strictly convex QP is unique; both are solved to ~1e-12 in objective.
      EXPECT_NEAR(ours, best, 1e-10 * std::max(1.0, std::abs(best))) << "step " << k;
      EXPECT_LT((cmd.u - best_u).norm(), 1e-6) << "step " << k;
      worst_u = std::max(worst_u, (cmd.u - best_u).norm());
    }
    q += p.period_s * cmd.u;
  }
  EXPECT_GE(compared, 4);
  std::cout << "[ max err  ] QP vs brute force (" << compared << " states): |u - u_bf| " << worst_u << "\n";
}

// velocity_weight w_v adds w_v |u|^2 to the objective: at the same state, the weighted controller's command is the
// brute-force minimiser of the unweighted controller's QP plus w_v |u|^2, and it is shorter than the unweighted one.
TEST(QpControl, VelocityWeightAddsTheSquaredNormOfTheCommand) {
  const auto p = test::thesis_4_5_problem(0.05, true);
  const control::QpSettings plain = qp_settings(2.0, 0.2, control::QpDerivatives::Exact);
  control::QpSettings weighted = plain;
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.05);
  int compared = 0;
  for (const double w_v : {0.001, 0.01, 0.1}) {
    weighted.velocity_weight = w_v;
    for (int trial = 0; trial < 4; ++trial) {
      VectorXd q = test::table_4_2_start();
      for (int i = 0; i < 7; ++i) q[i] += jitter(rng);
      control::QpControl qp0(p, plain), qpw(p, weighted);
      control::Command c0(7), cw(7);
      const double t_s = 0.5 * trial;
      qp0.step(q, t_s, c0.u, c0);
      qpw.step(q, t_s, cw.u, cw);
      if (c0.info.status != control::StepStatus::Solved || cw.info.status != control::StepStatus::Solved) continue;
      // The quadratic model of W is the same; only H gains 2 w_v I (eq 3.27 + w_v |u|^2).
      const MatrixXd H = qp0.hessian() + 2.0 * w_v * MatrixXd::Identity(7, 7);
      EXPECT_LT((qpw.hessian() - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
      const VectorXd best = brute_force_qp(H, qp0.gradient(), qp0.equality_matrix(), qp0.equality_rhs(),
                                           qp0.lower_bounds(), qp0.upper_bounds());
      ASSERT_GT(best.size(), 0);
      // Both solve the same strictly convex QP to ~1e-12; 1e-6 rad/s leaves room for its conditioning.
      EXPECT_LT((cw.u - best).norm(), 1e-6) << "w_v " << w_v << " trial " << trial;
      EXPECT_LE(cw.u.norm(), c0.u.norm() + 1e-9);
      ++compared;
    }
  }
  EXPECT_GE(compared, 8);
}

struct NloptQp {
  const MatrixXd* H;
  const VectorXd* g;
  const MatrixXd* E;
  const VectorXd* e;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  const auto* qp = static_cast<const NloptQp*>(data);
  const Eigen::Map<const VectorXd> u(x, n);
  const VectorXd Hu = *qp->H * u;
  if (grad) Eigen::Map<VectorXd>(grad, n) = Hu + *qp->g;
  return 0.5 * u.dot(Hu) + qp->g->dot(u);
}

void nlopt_equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto* qp = static_cast<const NloptQp*>(data);
  const Eigen::Map<const VectorXd> u(x, n);
  Eigen::Map<VectorXd>(result, m) = *qp->E * u - *qp->e;
  if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = *qp->E;
}

TEST(QpControl, MatchesNloptSlsqpOnRandomChains) {
  std::mt19937 rng(25);
  int compared = 0;
  double worst = 0;
  for (int trial = 0; trial < test::scaled_count(12); ++trial) {
    auto p = random_problem(rng, 6 + trial % 4, trial % 3, 0.05);
    const VectorXd q = 0.5 * test::random_configuration(rng, *p.robot);
    set_trajectory_through_tip(p, q);
    // A regularisation of 1e-2 keeps the QP well conditioned for SLSQP (its own stopping tests are loose).
    auto s = qp_settings(0.5, 0.5, control::QpDerivatives::Exact);
    s.regularization = 1e-2;
    control::QpControl qp(p, s);
    const int n = p.dof();
    control::Command cmd(n);
    qp.step(q, 0.4, VectorXd::Zero(n), cmd);
    if (cmd.info.status != control::StepStatus::Solved) continue;
    NloptQp data{&qp.hessian(), &qp.gradient(), &qp.equality_matrix(), &qp.equality_rhs()};
    nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n));
    nlopt_set_min_objective(opt, nlopt_objective, &data);
    const unsigned m = static_cast<unsigned>(qp.equality_matrix().rows());
    std::vector<double> tol(m, 1e-12);
    nlopt_add_equality_mconstraint(opt, m, nlopt_equalities, &data, tol.data());
    nlopt_set_lower_bounds(opt, qp.lower_bounds().data());
    nlopt_set_upper_bounds(opt, qp.upper_bounds().data());
    nlopt_set_xtol_rel(opt, 1e-14);
    nlopt_set_ftol_rel(opt, 1e-16);
    nlopt_set_maxeval(opt, 2000);
    VectorXd x = 0.5 * (qp.lower_bounds() + qp.upper_bounds());
    double f = 0;
    const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    if (result < 0) continue;
    ++compared;
    const double ours = 0.5 * cmd.u.dot(qp.hessian() * cmd.u) + qp.gradient().dot(cmd.u);
    // SLSQP meets the equalities to ~1e-10 and stops within ~1e-9 of the optimum here.
    EXPECT_LT(ours, f + 1e-8 * std::max(1.0, std::abs(f))) << "trial " << trial;
    EXPECT_LT((cmd.u - x).norm(), 1e-4) << "trial " << trial;
    worst = std::max(worst, (cmd.u - x).norm());
  }
  EXPECT_GE(compared, test::scaled_count(12) / 2);
  std::cout << "[ max err  ] QP vs NLopt SLSQP (" << compared << " problems): |u - u_slsqp| " << worst << "\n";
}

TEST(QpControl, ManipulabilityObjectiveRaisesWOverOnePeriodComparedWithMinimumNorm) {
  // Interior solutions (regularization 1: bounds inactive): the returned u decreases -W(theta + u T) below the
  // value reached by the minimum-norm command that meets the same equalities.
  const auto p = test::thesis_4_5_problem(0.05, true);
  auto s = qp_settings(1.0, 1.0, control::QpDerivatives::Exact);
  s.regularization = 1.0;
  control::QpControl with(p, s), without(p, qp_settings(0.0, 0.0));
  VectorXd q = test::table_4_2_start();
  control::Command cw(7), c0(7);
  int better = 0, interior = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k * p.period_s;
    with.step(q, t, cw.u, cw);
    without.step(q, t, c0.u, c0);
    const bool inside =
        ((cw.u - with.lower_bounds()).array() > 1e-9).all() && ((with.upper_bounds() - cw.u).array() > 1e-9).all();
    if (inside && cw.info.status == control::StepStatus::Solved) {
      ++interior;
      const double w_with = objective_w(p, 1.0, 1.0, q + p.period_s * cw.u),
                   w_without = objective_w(p, 1.0, 1.0, q + p.period_s * c0.u);
      if (w_with > w_without) ++better;
    }
    q += p.period_s * cw.u;
  }
  EXPECT_GT(interior, 40);
  EXPECT_EQ(better, interior);
  // alpha = 0: H = regularization I, g = 0, the minimum-norm solution of the equalities.
  EXPECT_EQ(without.hessian(), 1e-6 * MatrixXd::Identity(7, 7));
  const VectorXd u_min = without.equality_matrix().completeOrthogonalDecomposition().solve(without.equality_rhs());
  const bool free =
      ((u_min - without.lower_bounds()).array() > 0).all() && ((without.upper_bounds() - u_min).array() > 0).all();
  if (free) {
    EXPECT_LT((c0.u - u_min).norm(), 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------
// Infeasibility, limits, degenerate inputs
// ---------------------------------------------------------------------------------------------

TEST(QpControl, UnreachableTargetIsReportedInfeasibleWithTheBoundedLeastSquaresCommand) {
  auto p = test::thesis_4_5_problem(0.05, true);
  model::JointLimits limits = p.robot->limits();
  limits.velocity_max.setConstant(0.05);
  p.robot = std::make_shared<const model::Robot>(p.robot->with_limits(limits));
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(kinematics::point_position_m(ws, p.tip),
                                                            Eigen::Vector3d(0.5, -0.3, 0.2),
                                                            std::array<std::vector<task::SinusoidTerm>, 3>{});
  control::QpControl qp(p, qp_settings(1.0, 1.0));
  control::Command cmd(7);
  VectorXd q = test::table_4_2_start();
  for (int k = 0; k < 5; ++k) {
    qp.step(q, k * p.period_s, cmd.u, cmd);
    ASSERT_EQ(cmd.info.status, control::StepStatus::Infeasible);
    EXPECT_TRUE(qp.elastic());
    EXPECT_LE(cmd.u.cwiseAbs().maxCoeff(), 0.05);
    // The elastic problem's KKT conditions, with its matrices formed here.
    const MatrixXd& E = qp.equality_matrix();
    const MatrixXd He = qp.hessian() + control::QpControl::elastic_weight * E.transpose() * E;
    const VectorXd ge = qp.gradient() - control::QpControl::elastic_weight * E.transpose() * qp.equality_rhs();
    const Kkt r = kkt(He, ge, MatrixXd::Zero(0, 7), VectorXd::Zero(0), qp.lower_bounds(), qp.upper_bounds(), cmd.u);
    EXPECT_LT(r.stationarity, 1e-8 * He.norm());
    EXPECT_LT(r.sign, 1e-8 * He.norm());
    // It tracks at least as well as the minimum-norm tracking velocity clipped into the box.
    VectorXd clipped = E.completeOrthogonalDecomposition().solve(qp.equality_rhs());
    clipped = clipped.cwiseMax(qp.lower_bounds()).cwiseMin(qp.upper_bounds());
    EXPECT_LE((E * cmd.u - qp.equality_rhs()).norm(), (E * clipped - qp.equality_rhs()).norm() + 1e-9);
    EXPECT_NEAR(cmd.info.tracking_residual_m, (E.topRows(3) * cmd.u - qp.equality_rhs().head(3)).norm(), 1e-12);
    q += p.period_s * cmd.u;
  }
}

TEST(QpControl, JointsAtALimitAreNotPushedFurther) {
  std::mt19937 rng(26);
  for (int trial = 0; trial < test::scaled_count(30); ++trial) {
    auto p = random_problem(rng, 8, trial % 2, 0.05);
    VectorXd q = test::random_configuration(rng, *p.robot);
    set_trajectory_through_tip(p, q + 0.05 * VectorXd::Random(8));
    const int j = trial % 8;
    const bool upper = trial % 4 < 2;
    q[j] = upper ? p.robot->limits().position_upper[j] : p.robot->limits().position_lower[j];
    control::QpControl qp(p, qp_settings(1.0, 1.0));
    control::Command cmd(8);
    qp.step(q, 0.5, cmd.u, cmd);
    if (upper) {
      EXPECT_LE(cmd.u[j], 0.0);
    } else {
      EXPECT_GE(cmd.u[j], 0.0);
    }
    const VectorXd next = q + p.period_s * cmd.u;
    EXPECT_TRUE((next.array() <= p.robot->limits().position_upper.array() + 1e-12).all());
    EXPECT_TRUE((next.array() >= p.robot->limits().position_lower.array() - 1e-12).all());
    EXPECT_LE((cmd.u.cwiseAbs() - p.robot->limits().velocity_max).maxCoeff(), 0.0);
  }
}

TEST(QpControl, NanAnglesSingularArmTinyPeriodAndResetBehave) {
  for (const bool constrained : {false, true}) {
    auto p = test::thesis_4_5_problem(0.05, constrained);
    for (const auto d : {control::QpDerivatives::FiniteDifference, control::QpDerivatives::Exact}) {
      control::QpControl qp(p, qp_settings(1.0, 1.0, d));
      control::Command cmd(7);
      VectorXd q = test::table_4_2_start();
      q[4] = std::numeric_limits<double>::quiet_NaN();
      qp.step(q, 0.0, cmd.u, cmd);
      EXPECT_EQ(cmd.info.status, control::StepStatus::Fallback);
      EXPECT_TRUE(cmd.u.isZero(0.0));
      // Baxter straight: singular (w = 0); the command is finite and in the box.
      const VectorXd straight = VectorXd::Zero(7);
      VectorXd lo(7), hi(7);
      control::command_box(p.robot->limits(), straight, p.period_s, lo, hi);
      for (int k = 0; k < 3; ++k) {
        qp.step(straight, 0.1 * k, cmd.u, cmd);
        EXPECT_TRUE(cmd.u.allFinite());
        EXPECT_TRUE((cmd.u.array() >= lo.array()).all() && (cmd.u.array() <= hi.array()).all());
        EXPECT_NE(cmd.info.status, control::StepStatus::Fallback);
      }
      // reset(): the next step equals a fresh controller's first step.
      control::QpControl fresh(p, qp_settings(1.0, 1.0, d));
      control::Command cf(7);
      qp.reset();
      qp.step(test::table_4_2_start(), 1.0, cmd.u, cmd);
      fresh.step(test::table_4_2_start(), 1.0, cf.u, cf);
      EXPECT_LT((cmd.u - cf.u).norm(), 1e-12);
    }
    p.period_s = 1e-12;  // T -> 0 (T = 0 is rejected): the box is the velocity limits, the Hessian term vanishes
    control::QpControl tiny(p, qp_settings(1.0, 1.0));
    control::Command cmd(7);
    tiny.step(test::table_4_2_start(), 0.0, cmd.u, cmd);
    EXPECT_TRUE(cmd.u.allFinite());
    EXPECT_LE((cmd.u.cwiseAbs() - p.robot->limits().velocity_max).maxCoeff(), 0.0);
    p.period_s = 0.0;
    EXPECT_THROW((control::QpControl{p, qp_settings(1.0, 1.0)}), Error);
  }
  auto p = test::thesis_4_5_problem(0.05, true);
  auto bad = qp_settings(-1.0, 1.0);
  EXPECT_THROW((control::QpControl{p, bad}), Error);
  control::MethodSpec spec;
  spec.kind = control::MethodKind::Qp;
  EXPECT_EQ(control::make_controller(p, spec)->name(), "qp");
}

}  // namespace
}  // namespace holotrack
