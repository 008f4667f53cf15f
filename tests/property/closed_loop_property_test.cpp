// Randomized property test of the safety contract of every method (docs/reliability.md): 1,000 random
// scenarios (tests/property/random_scenario.hpp) run closed loop on the ideal plant with KC, QP and the SQP
// with its own backend, and every tenth with the SQP on NLopt's SLSQP. For every step of every run:
//   * the command is finite, inside the velocity limits and inside the one-period joint-limit box;
//   * the plant's joints never leave their limits (at every row and after the last period);
//   * a step reported Solved without the guard acting meets the equalities the method enforces, checked
//     here from the kinematics, not from the controller's own residuals: an infeasible step must be reported;
//   * the run finishes (every row logged).
// HOLOTRACK_PROPERTY_SEED sets the first seed (default 1); HOLOTRACK_TEST_SCALE scales the count (the sanitizer
// build runs fewer). A failure prints its seed and the scenario, reproducible with
// HOLOTRACK_PROPERTY_SEED=<seed> HOLOTRACK_TEST_SCALE=0.001.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "holotrack/control/method.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/sim/plant.hpp"
#include "holotrack/sim/run.hpp"
#include "random_scenario.hpp"

namespace holotrack {
namespace {

// Rounding of theta + u T against a bound: theta and the bounds are O(1), T u is formed in one multiply.
constexpr double kBoxTolerance = 1e-12;
// A step reported Solved meets its equalities: a linear solve (KC, QP) to 1e-6 relative, the SQP's tip
// equality (eq 3.84a, solver tolerance 1e-10 on a residual in metres) to 1e-6 m. Much looser than the
// methods' own tolerances, much tighter than any step that misses (targets metres away, velocities clipped).
constexpr double kEqualityTolerance = 1e-6;

std::uint64_t first_seed() {
  const char* text = std::getenv("HOLOTRACK_PROPERTY_SEED");
  return text ? std::strtoull(text, nullptr, 10) : 1;
}

std::vector<control::MethodSpec> methods_for(std::uint64_t seed, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<control::MethodSpec> methods(3);
  methods[0].label = "kc";
  methods[0].kind = control::MethodKind::Kc;
  methods[0].kc.k_b = unit(rng) < 0.5 ? 0.0 : 500.0 * unit(rng);
  methods[0].kc.k_r = unit(rng) < 0.5 ? 0.0 : 20.0 * unit(rng);
  methods[0].kc.k_joint_limits = unit(rng) < 0.5 ? 0.0 : 5.0 * unit(rng);
  methods[0].kc.velocity_limits =
      unit(rng) < 0.5 ? control::VelocityLimitMode::Clamp : control::VelocityLimitMode::Scale;
  methods[0].kc.wb_push = unit(rng) < 0.5 ? control::WbPushMode::JointSpace : control::WbPushMode::TaskNullSpace;
  methods[1].label = "qp";
  methods[1].kind = control::MethodKind::Qp;
  methods[1].qp.alpha_b = unit(rng) < 0.5 ? 0.0 : unit(rng);
  methods[1].qp.alpha_r = unit(rng) < 0.5 ? 0.0 : unit(rng);
  methods[1].qp.derivatives =
      unit(rng) < 0.5 ? control::QpDerivatives::FiniteDifference : control::QpDerivatives::Exact;
  methods[2].label = "sqp";
  methods[2].kind = control::MethodKind::Sqp;
  methods[2].sqp.alpha = unit(rng);
  methods[2].sqp.epsilon_radps = 0.1 + unit(rng);
  if (seed % 10 == 0) {
    control::MethodSpec nlopt = methods[2];
    nlopt.label = "sqp-nlopt";
    nlopt.sqp.backend = control::SqpBackend::NloptSlsqp;
    methods.push_back(nlopt);
  }
  return methods;
}

struct Tally {
  long runs = 0, steps = 0, unsolved = 0, clipped = 0, violations = 0;
};

// The equalities of a step the method enforces, evaluated from the kinematics at the measured theta.
double tip_equality_residual(const control::MethodSpec& method, const task::TrackingProblem& p,
                             kinematics::Workspace& ws, const Eigen::VectorXd& theta, const Eigen::VectorXd& u,
                             double t, double& scale) {
  const double T = p.period_s;
  Eigen::Vector3d pd, pd_dot;
  if (method.kind == control::MethodKind::Sqp) {
    kinematics::compute_forward(*p.robot, theta + T * u, ws);
    p.trajectory->evaluate(t + T, pd, pd_dot);
    scale = 1.0;
    return (pd - kinematics::point_position_m(ws, p.tip)).norm();  // eq 3.84a
  }
  kinematics::compute_forward(*p.robot, theta, ws);
  p.trajectory->evaluate(t, pd, pd_dot);
  kinematics::Matrix6X J(6, p.dof());
  kinematics::point_jacobian(*p.robot, ws, p.tip, J);
  const Eigen::Vector3d e = pd - kinematics::point_position_m(ws, p.tip);
  Eigen::Vector3d up;
  if (method.kind == control::MethodKind::Kc)
    up = method.kc.kp_per_s.head<3>().cwiseProduct(e) + pd_dot;  // eq 2.33
  else
    up = method.qp.k1_per_s * e + pd_dot;  // eq 3.28a
  scale = 1.0 + up.norm();
  return (J.topRows<3>() * u - up).norm();
}

void check_run(std::uint64_t seed, const test::RandomScenario& rs, const control::MethodSpec& method, Tally& tally) {
  const task::TrackingProblem& p = rs.problem;
  const std::string where = "seed " + std::to_string(seed) + " (" + rs.description + ") method " + method.label;
  std::unique_ptr<control::Controller> controller;
  try {
    controller = control::make_controller(p, method);
  } catch (const Error& e) {
    // KC refuses a problem it cannot handle only for constraints on several links; none is generated.
    FAIL() << where << ": " << e.what();
  }
  sim::IdealPlant plant(p.dof());
  const double duration = rs.steps * p.period_s;
  const sim::Log log = sim::run(p, *controller, plant, rs.theta0_rad, duration);
  ++tally.runs;
  ASSERT_EQ(log.rows(), sim::row_count(duration, p.period_s)) << where;

  const model::JointLimits& limits = p.robot->limits();
  const double T = p.period_s;
  kinematics::Workspace ws(*p.robot);
  for (int k = 0; k < log.rows(); ++k) {
    ++tally.steps;
    const Eigen::VectorXd u = log.u_radps.col(k), theta = log.theta_meas_rad.col(k);
    const std::string row = where + " row " + std::to_string(k);
    ASSERT_TRUE(u.allFinite()) << row;
    ASSERT_TRUE(log.theta_rad.col(k).allFinite() && log.pe_m.col(k).allFinite()) << row;
    for (int i = 0; i < p.dof(); ++i) {
      const bool inside = std::abs(u[i]) <= limits.velocity_max[i] &&
                          theta[i] + u[i] * T <= limits.position_upper[i] + kBoxTolerance &&
                          theta[i] + u[i] * T >= limits.position_lower[i] - kBoxTolerance;
      if (!inside) ++tally.violations;
      ASSERT_TRUE(inside) << row << " joint " << i << ": u " << u[i] << " v_max " << limits.velocity_max[i] << " theta "
                          << theta[i] << " in [" << limits.position_lower[i] << ", " << limits.position_upper[i] << "]";
    }
    ASSERT_GE(log.min_joint_margin_rad[k], -kBoxTolerance) << row << ": the plant left its joint limits";

    const control::StepStatus status = log.status[static_cast<std::size_t>(k)];
    const bool clipped = log.guard_clipped[static_cast<std::size_t>(k)] != 0;
    tally.clipped += clipped ? 1 : 0;
    if (status != control::StepStatus::Solved) ++tally.unsolved;
    if (status != control::StepStatus::Solved || clipped) continue;
    // Reported Solved and not clipped: the enforced equalities hold, or the step was infeasible and unreported.
    double scale = 1.0;
    const double tip = tip_equality_residual(method, p, ws, theta, u, log.t_s[k], scale);
    EXPECT_LE(tip, kEqualityTolerance * scale) << row << ": tip equality missed by " << tip << " but reported solved";
    if (log.constraint_rows() > 0 && p.constraint_gain_per_s() == 0.0) {
      // KC and QP: A(theta) u = v_d(t) (eqs 3.8, 3.28b); SQP: A(theta + u T) u = v_d(t + T) (eq 3.84b). With the
      // feedback on, the target moves with the drift, which this oracle does not model: safety is checked only.
      const bool sqp = method.kind == control::MethodKind::Sqp;
      Eigen::VectorXd vd(log.constraint_rows());
      p.constraints.front().vd.evaluate(log.t_s[k] + (sqp ? T : 0.0), vd);
      const double miss = ((sqp ? log.vc_end.col(k) : log.vc.col(k)) - vd).norm();
      EXPECT_LE(miss, kEqualityTolerance * (1.0 + vd.norm()))
          << row << ": constraint missed by " << miss << " but reported solved";
    }
  }
  for (int i = 0; i < p.dof(); ++i) {  // after the last period
    ASSERT_LE(plant.true_theta()[i], limits.position_upper[i] + kBoxTolerance) << where << " joint " << i;
    ASSERT_GE(plant.true_theta()[i], limits.position_lower[i] - kBoxTolerance) << where << " joint " << i;
  }
}

TEST(ClosedLoopProperty, RandomScenariosKeepEveryCommandSafeAndReportEveryInfeasibleStep) {
  const std::uint64_t first = first_seed();
  const int count = test::scaled_count(1000);
  Tally tally;
  int reachable = 0;
  for (std::uint64_t seed = first; seed < first + static_cast<std::uint64_t>(count); ++seed) {
    const test::RandomScenario rs = test::random_scenario(seed);
    ASSERT_NO_THROW(rs.problem.validate("property")) << "seed " << seed << " (" << rs.description << ")";
    reachable += rs.reachable ? 1 : 0;
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed ^ 0x9e3779b9u));
    for (const auto& method : methods_for(seed, rng)) {
      check_run(seed, rs, method, tally);
      if (HasFatalFailure() || HasNonfatalFailure()) {
        std::cerr << "first failing seed: " << seed << " (" << rs.description << ") method " << method.label << "\n";
        return;
      }
    }
  }
  std::cout << count << " scenarios (" << reachable << " reachable), " << tally.runs << " runs, " << tally.steps
            << " steps: " << tally.unsolved << " reported not solved, " << tally.clipped << " guarded, "
            << tally.violations << " violations\n";
  EXPECT_EQ(tally.violations, 0);
}

}  // namespace
}  // namespace holotrack
