// The SQP objective terms end to end on examples/objectives.yaml (thesis 4.5, ideal arm, 10 s): each run tracks
// like eq 3.83's, and each objective improves its own measure over eq 3.83's run — the velocity norm, the joint-limit
// potential beta (Table 3.4), the tip's manipulability w (eq 2.49) — measured from the logged angles with the
// foundation's functions, independently of the objective code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

struct Measures {
  int not_solved = 0;
  double max_error_m = 0.0;
  double rms_u_radps = 0.0;  // RMS of |u| over the run
  double mean_beta = 0.0;    // joint-limit potential, <= 0, 0 at mid-range
  double mean_tip_w = 0.0;   // Yoshikawa index of the tip's position Jacobian
  double mean_relative = 0.0;  // relative manipulability of the same
};

std::map<std::string, Measures> run_objectives() {
  const io::Scenario s = io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/objectives.yaml",
                                           {{"task.duration_s", "10"}});
  const model::Robot& robot = *s.problem.robot;
  kinematics::Workspace kin(robot);
  manipulability::ManipulabilityWorkspace mws(3, robot.dof());
  Eigen::VectorXd no_gradient;
  kinematics::Matrix6X J(6, robot.dof());
  const double l_w = manipulability::chain_length_m(robot, s.problem.tip);
  std::map<std::string, Measures> out;
  for (const auto& method : s.methods) {
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const analysis::Metrics m = analysis::compute_metrics(log);
    Measures r;
    r.not_solved = log.rows() - m.count(control::StepStatus::Solved);
    r.max_error_m = m.max_abs_error_m;
    for (int k = 0; k < log.rows(); ++k) {
      r.rms_u_radps += log.u_radps.col(k).squaredNorm();
      r.mean_beta += control::joint_limit_potential(robot.limits(), log.theta_rad.col(k));
      kinematics::compute_forward(robot, log.theta_rad.col(k), kin);
      kinematics::point_jacobian(robot, kin, s.problem.tip, J);
      r.mean_relative += manipulability::relative_manipulability(J.topRows<3>(), l_w);
      r.mean_tip_w += manipulability::point_manipulability(robot, log.theta_rad.col(k), kin, s.problem.tip,
                                                           manipulability::JacobianRows::Position, no_gradient, mws);
    }
    r.rms_u_radps = std::sqrt(r.rms_u_radps / log.rows());
    r.mean_beta /= log.rows();
    r.mean_tip_w /= log.rows();
    r.mean_relative /= log.rows();
    std::printf("%-20s not solved %3d  max|e| %.2e m  rms|u| %.4f rad/s  mean beta %.5f  mean w %.5f  mean w_n %.5f\n",
                method.label.c_str(), r.not_solved, r.max_error_m, r.rms_u_radps, r.mean_beta, r.mean_tip_w, r.mean_relative);
    out[method.label] = r;
  }
  return out;
}

TEST(SqpObjectives, EachObjectiveDoesWhatItSays) {
  auto r = run_objectives();
  const Measures& thesis = r["thesis"];
  // Tracking as eq 3.83 does: every step solved, the tip on p_d to the equality tolerance (1e-10 m; the ideal arm
  // moves exactly as planned), far below 1 um.
  for (const std::string label : {"thesis", "min_velocity", "joint_limits", "weighted"}) {
    SCOPED_TRACE(label);
    EXPECT_EQ(r[label].not_solved, 0);
    EXPECT_LT(r[label].max_error_m, 1e-6);
  }
  // Each objective improves its own measure against eq 3.83's run.
  EXPECT_LT(r["min_velocity"].rms_u_radps, 0.8 * thesis.rms_u_radps);
  EXPECT_GT(r["joint_limits"].mean_beta, thesis.mean_beta);
  EXPECT_GT(r["joint_limits"].mean_beta, r["min_velocity"].mean_beta);
  EXPECT_GT(r["tip_manipulability"].mean_tip_w, thesis.mean_tip_w);
  EXPECT_GT(r["tip_manipulability"].mean_tip_w, r["min_velocity"].mean_tip_w);
  EXPECT_GT(r["relative"].mean_relative, thesis.mean_relative);
  EXPECT_GT(r["relative"].mean_relative, r["min_velocity"].mean_relative);
}

}  // namespace
}  // namespace holotrack
