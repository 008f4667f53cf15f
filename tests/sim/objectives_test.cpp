// The SQP objective terms end to end on examples/objectives.yaml (thesis 4.5, ideal arm, 10 s): each run tracks
// like eq 3.83's, and each objective improves its own measure over eq 3.83's run — the velocity norm, the joint-limit
// potential beta (Table 3.4), the tip's manipulability w (eq 2.49), the relative index, the ellipsoid's smallest
// semi-axis and 1/cond, the polytope volume (Qhull), w_em, w_rm and the avoidance index — measured from the logged
// angles with the foundation's functions (indexes.hpp: SVD, Qhull, null-space bases), independently of the
// objective code (control/index_objectives.hpp, manipulability/index_gradients.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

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
  int fallback = 0;  // steps with status Fallback (the method failed; a safe command)
  double max_error_m = 0.0;
  double rms_u_radps = 0.0;    // RMS of |u| over the run
  double mean_beta = 0.0;      // joint-limit potential, <= 0, 0 at mid-range
  double mean_tip_w = 0.0;     // Yoshikawa index of the tip's position Jacobian
  double mean_relative = 0.0;  // relative manipulability of the same
  double mean_min_axis = 0.0;  // sigma_min of the same (m/rad)
  double mean_inverse_condition = 0.0;
  double mean_polytope = 0.0;    // velocity polytope volume (m/s)^3, Qhull
  double mean_extended = 0.0;    // w_em at qd = 0 (the conservative penalties)
  double mean_null_space = 0.0;  // w_rm with the null_space block's failed joints
  double mean_avoidance = 0.0;   // ||M||_F^2 of the avoidance block's point
};

std::map<std::string, Measures> run_objectives() {
  const io::Scenario s =
      io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/objectives.yaml", {{"task.duration_s", "10"}});
  const model::Robot& robot = *s.problem.robot;
  kinematics::Workspace kin(robot);
  manipulability::ManipulabilityWorkspace mws(3, robot.dof());
  Eigen::VectorXd no_gradient;
  kinematics::Matrix6X J(6, robot.dof()), JA(6, robot.dof());
  // The avoidance point and the failed joints of the example's own blocks.
  control::SqpObjectiveWeights avoidance, null_space;
  for (const auto& method : s.methods) {
    if (method.label == "avoidance") avoidance = method.sqp.objective;
    if (method.label == "null_space") null_space = method.sqp.objective;
  }
  const model::PointOnLink forearm =
      robot.point_on_link("avoidance", avoidance.avoidance_link, avoidance.avoidance_offset_m);
  const std::vector<int> failed = null_space.failed_joints;
  const auto& limits = robot.limits();
  const double l_w = manipulability::chain_length_m(robot, s.problem.tip);
  std::map<std::string, Measures> out;
  for (const auto& method : s.methods) {
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const analysis::Metrics m = analysis::compute_metrics(log);
    Measures r;
    r.not_solved = log.rows() - m.count(control::StepStatus::Solved);
    r.fallback = m.count(control::StepStatus::Fallback);
    r.max_error_m = m.max_abs_error_m;
    for (int k = 0; k < log.rows(); ++k) {
      r.rms_u_radps += log.u_radps.col(k).squaredNorm();
      r.mean_beta += control::joint_limit_potential(robot.limits(), log.theta_rad.col(k));
      kinematics::compute_forward(robot, log.theta_rad.col(k), kin);
      kinematics::point_jacobian(robot, kin, s.problem.tip, J);
      r.mean_relative += manipulability::relative_manipulability(J.topRows<3>(), l_w);
      const Eigen::MatrixXd Jp = J.topRows<3>();
      const Eigen::VectorXd axes = manipulability::velocity_ellipsoid(Jp).semi_axes;
      r.mean_min_axis += axes[2];
      r.mean_inverse_condition += axes[2] / axes[0];
      r.mean_polytope += manipulability::velocity_polytope_volume(Jp, limits.velocity_max);
      r.mean_extended += manipulability::extended_manipulability(
          Jp, log.theta_rad.col(k), Eigen::VectorXd::Zero(robot.dof()), limits.position_lower, limits.position_upper);
      r.mean_null_space += manipulability::null_space_manipulability(Jp, failed);
      kinematics::point_jacobian(robot, kin, forearm, JA);
      r.mean_avoidance += manipulability::avoidance_matrix(JA.topRows<3>(), Jp).squaredNorm();
      r.mean_tip_w += manipulability::point_manipulability(robot, log.theta_rad.col(k), kin, s.problem.tip,
                                                           manipulability::JacobianRows::Position, no_gradient, mws);
    }
    r.rms_u_radps = std::sqrt(r.rms_u_radps / log.rows());
    r.mean_beta /= log.rows();
    r.mean_tip_w /= log.rows();
    r.mean_relative /= log.rows();
    for (double* mean : {&r.mean_min_axis, &r.mean_inverse_condition, &r.mean_polytope, &r.mean_extended,
                         &r.mean_null_space, &r.mean_avoidance})
      *mean /= log.rows();
    std::printf("%-20s sigma_min %.5f  1/cond %.4f  polytope %.3f  w_em %.6f  w_rm %.4f  avoidance %.5f\n",
                method.label.c_str(), r.mean_min_axis, r.mean_inverse_condition, r.mean_polytope, r.mean_extended,
                r.mean_null_space, r.mean_avoidance);
    std::printf("%-20s not solved %3d  max|e| %.2e m  rms|u| %.4f rad/s  mean beta %.5f  mean w %.5f  mean w_n %.5f\n",
                method.label.c_str(), r.not_solved, r.max_error_m, r.rms_u_radps, r.mean_beta, r.mean_tip_w,
                r.mean_relative);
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

// The index objectives (manipulability/index_gradients.hpp), one step ahead like eq 3.83: each raises its own index
// over eq 3.83's run and over the minimum-velocity run. Tracking: the one-step program shares eq 3.83's limitation
// (docs/methods.md): a term that drives joints fast can leave a step where the position equality cannot be met inside
// the trust box; those steps end Infeasible (the least-squares command) or at max_iterations, never Fallback, and the
// error stays bounded.
TEST(SqpObjectives, EachIndexObjectiveRaisesItsIndex) {
  auto r = run_objectives();
  for (const std::string label :
       {"min_semi_axis", "inverse_condition", "polytope_volume", "extended", "null_space", "avoidance"}) {
    SCOPED_TRACE(label);
    EXPECT_LT(r[label].max_error_m, 0.02);  // measured 0.3-17 mm over 10 s; 0 for the polytope volume
    EXPECT_EQ(r[label].fallback, 0);
    EXPECT_LE(r[label].not_solved, 12);  // measured 0-10 of 201 (Infeasible, one MaxIterations)
  }
  const auto raises = [&](const std::string& label, double Measures::*m) {
    SCOPED_TRACE(label);
    EXPECT_GT(r[label].*m, r["thesis"].*m);
    EXPECT_GT(r[label].*m, r["min_velocity"].*m);
  };
  raises("min_semi_axis", &Measures::mean_min_axis);
  raises("inverse_condition", &Measures::mean_inverse_condition);
  raises("polytope_volume", &Measures::mean_polytope);
  raises("extended", &Measures::mean_extended);
  raises("null_space", &Measures::mean_null_space);
  raises("avoidance", &Measures::mean_avoidance);
}

}  // namespace
}  // namespace holotrack
