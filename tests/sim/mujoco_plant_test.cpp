// The MuJoCo plant against independent computations: MuJoCo's own kinematics (mj_kinematics) against holotrack's
// FK on the same model, its inertials against the URDF's, the velocity servo against the discrete closed form of
// M v' = (K_v + D)(u - v) and against the kinematic plant's first-order lag, gravity held (and, without
// compensation, the sag rate against gravity torques computed from the URDF with holotrack's Jacobians), latency as
// a shift, a thesis closed loop, errors, and no allocation in apply().
#include "holotrack/sim/mujoco_plant.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/sim/kinematic_plant.hpp"
#include "holotrack/sim/run.hpp"
#include "holotrack/analysis/metrics.hpp"
#include "support/allocation_counter.hpp"
#include "support/models.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

std::string thesis_mjcf() { return test::model_path("baxter/baxter_right_arm_thesis.xml"); }

sim::MujocoPlantSettings servo_only(const std::string& mjcf) {
  sim::MujocoPlantSettings s;
  s.mjcf_path = mjcf;
  return s;
}

Eigen::MatrixXd mass_matrix(const sim::MujocoPlant& plant) {
  const mjModel* m = plant.mujoco_model();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m->nv, m->nv);
  mj_fullM(m, M.data(), plant.mujoco_data()->qM);
  return M;
}

TEST(MujocoPlant, MujocoKinematicsEqualHolotrackForwardKinematicsOnEveryLink) {
  // Two implementations of the same chain: MuJoCo composes the MJCF's pos/euler (XYZ fixed axes) per body,
  // holotrack the URDF's origins folded into joint frames. Every URDF link is a body of the same name.
  for (const bool thesis : {true, false}) {
    const model::Robot robot = thesis ? test::baxter_thesis() : test::baxter_official();
    sim::MujocoPlant plant(
        robot,
        servo_only(test::model_path(thesis ? "baxter/baxter_right_arm_thesis.xml" : "baxter/baxter_right_arm.xml")),
        0.05);
    const mjModel* m = plant.mujoco_model();
    mjData* d = plant.mujoco_data();
    kinematics::Workspace ws(robot);
    std::mt19937 rng(11);
    int compared = 0;
    for (int trial = 0; trial < test::scaled_count(50); ++trial) {
      const Eigen::VectorXd q = test::random_configuration(rng, robot);
      for (int i = 0; i < robot.dof(); ++i) d->qpos[plant.qpos_address(i)] = q[i];
      mj_kinematics(m, d);
      kinematics::compute_forward(robot, q, ws);
      for (const auto& link : robot.links()) {
        const int body = mj_name2id(m, mjOBJ_BODY, link.link.c_str());
        if (link.link == robot.base_link()) continue;  // the world body
        ASSERT_GE(body, 0) << link.link;
        const Eigen::Isometry3d pose =
            kinematics::point_pose(ws, robot.point_on_link("p", link.link, Eigen::Vector3d::Zero()));
        const Eigen::Map<const Eigen::Vector3d> xpos(d->xpos + 3 * body);
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d->xmat + 9 * body);
        // Rounding only: both compose ~10 rigid transforms of unit rotations and sub-metre offsets in doubles.
        EXPECT_LT((xpos - pose.translation()).norm(), 1e-9) << link.link;
        EXPECT_LT((xmat - pose.linear()).cwiseAbs().maxCoeff(), 1e-9) << link.link;
        ++compared;
      }
      const int site = mj_name2id(m, mjOBJ_SITE, robot.tip_link().c_str());
      ASSERT_GE(site, 0);
      const Eigen::Map<const Eigen::Vector3d> tip(d->site_xpos + 3 * site);
      EXPECT_LT((tip - kinematics::point_position_m(ws, test::tip_point(robot))).norm(), 1e-9);
    }
    EXPECT_GE(compared, 50 * 9);
  }
}

TEST(MujocoPlant, InertialsAreTheUrdfs) {
  // The compiled MuJoCo model against urdfdom's reading of the URDF: mass, centre of mass, and the inertia
  // tensor (MuJoCo stores it diagonalised: body_inertia in the frame body_iquat).
  const auto urdf = urdf::parseURDFFile(test::model_path("baxter/baxter_right_arm_thesis.urdf"));
  ASSERT_TRUE(urdf);
  sim::MujocoPlant plant(test::baxter_thesis(), servo_only(thesis_mjcf()), 0.05);
  const mjModel* m = plant.mujoco_model();
  int compared = 0;
  for (const auto& [name, link] : urdf->links_) {
    if (!link->inertial) continue;
    const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
    ASSERT_GE(body, 0) << name;
    const auto& in = *link->inertial;
    EXPECT_NEAR(m->body_mass[body], in.mass, 1e-12) << name;
    const Eigen::Vector3d com(in.origin.position.x, in.origin.position.y, in.origin.position.z);
    EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * body) - com).norm(), 1e-12) << name;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    mjtNum rotation[9];
    mju_quat2Mat(rotation, m->body_iquat + 4 * body);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(rotation);
    const Eigen::Matrix3d mj =
        R * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * body).asDiagonal() * R.transpose();
    // MuJoCo diagonalises with an iterative eigen-solver (mju_eig3) that stops at its own tolerance: measured
    // agreement 2e-7 of the largest moment at worst (right_upper_shoulder), so 1e-6 of it.
    EXPECT_LT((mj - I).cwiseAbs().maxCoeff(), 1e-6 * I.cwiseAbs().maxCoeff()) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 10);
}

TEST(MujocoPlant, VelocityServoFollowsTheDiscreteClosedForm) {
  // With gravity compensation and D u fed forward, the drive leaves M v' = K_v (u - v) + D u - D v. MuJoCo's
  // semi-implicit Euler treats the damping implicitly: (M + h D) (v_{k+1} - v_k) = h (K_v + D)(u - v_k), so
  // v_k - u = A^k (v_0 - u), A = I - h (M + h D)^{-1} (K_v + D), with M held at the start (the arm moves
  // 4e-3 rad here, which changes M by ~1e-3 of itself: the tolerance below).
  const model::Robot robot = test::baxter_thesis();
  const double T = 0.05;
  sim::MujocoPlant plant(robot, servo_only(thesis_mjcf()), T);
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  plant.reset(theta0);
  const int n = robot.dof();
  const Eigen::MatrixXd M = mass_matrix(plant);
  const double h = T / plant.substeps(T);
  EXPECT_EQ(plant.substeps(T), 50);
  const Eigen::MatrixXd D = plant.damping().asDiagonal();
  const Eigen::MatrixXd K = plant.servo_gains().asDiagonal();
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) - h * (M + h * D).lu().solve(K + D);
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(n, 0.01, -0.02);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd theta = theta0;
  double worst = 0.0, worst_theta = 0.0;
  for (int period = 0; period < 4; ++period) {
    plant.apply(u, T);
    for (int s = 0; s < plant.substeps(T); ++s) {
      v = u + A * (v - u);
      theta += h * v;  // MuJoCo's Euler integrates positions with the new velocity
    }
    worst = std::max(worst, (plant.true_velocity() - v).cwiseAbs().maxCoeff());
    worst_theta = std::max(worst_theta, (plant.true_theta() - theta).cwiseAbs().maxCoeff());
  }
  // Measured: 1e-4 of u for the velocity, 4e-5 of the displacement.
  EXPECT_LT(worst, 1e-3 * u.cwiseAbs().maxCoeff());
  EXPECT_LT(worst_theta, 1e-3 * u.cwiseAbs().maxCoeff() * 4 * T);
  // And it settles on u: the loop has no steady-state error (the feed-forward cancels damping and gravity). The
  // coupled loop's slowest mode is slower than f: after 0.2 s 0.6 % of u is left, after 2 s nothing.
  for (int period = 0; period < 36; ++period) plant.apply(u, T);
  EXPECT_LT((plant.true_velocity() - u).cwiseAbs().maxCoeff(), 1e-6 * u.cwiseAbs().maxCoeff());
}

TEST(MujocoPlant, EachJointAloneHasTheKinematicPlantsBandwidthToTheCouplingOfM) {
  // K_v,i = 2 pi f M_ii - D_i: a joint that moved alone in a diagonal M would be exactly the kinematic plant's
  // first-order lag. The other joints' servos hold them only as stiffly as their own loops, so the coupling of M
  // (the largest |M_ij| / sqrt(M_ii M_jj) of a row is 0.21 to 0.65 for Baxter at the start) lets them move and
  // changes the commanded joint's response: over 0.3 s it follows the lag within 10 % of u (measured: 5.7 % at
  // worst, joint e0), and within the coupling's own size in any case.
  const model::Robot robot = test::baxter_thesis();
  const double T = 0.05, f = 10.0;
  sim::MujocoPlant plant(robot, servo_only(thesis_mjcf()), T);
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  sim::KinematicPlantSettings lag;
  lag.bandwidth_hz = f;
  sim::KinematicPlant kinematic(robot.limits(), lag, T);
  for (int joint = 0; joint < robot.dof(); ++joint) {
    plant.reset(theta0);
    kinematic.reset(theta0);
    const Eigen::MatrixXd M = mass_matrix(plant);
    double coupling = 0.0;
    for (int j = 0; j < robot.dof(); ++j)
      if (j != joint) coupling = std::max(coupling, std::abs(M(joint, j)) / std::sqrt(M(joint, joint) * M(j, j)));
    const bool lag_sets_it = plant.servo_gains()[joint] > 0.0;  // else damping alone is faster than f
    Eigen::VectorXd u = Eigen::VectorXd::Zero(robot.dof());
    u[joint] = 0.05;
    double worst = 0.0;
    for (int period = 0; period < 6; ++period) {
      plant.apply(u, T);
      kinematic.apply(u, T);
      worst = std::max(worst, std::abs(plant.true_velocity()[joint] - kinematic.true_velocity()[joint]));
    }
    if (lag_sets_it) {
      EXPECT_LT(worst, 0.1 * u[joint]) << "joint " << joint;
      EXPECT_LT(worst, coupling * u[joint]) << "joint " << joint;
    }
    // Settled on u after 0.3 s to the coupled loop's slowest mode (measured: 1.3e-4 of u at worst).
    EXPECT_NEAR(plant.true_velocity()[joint], u[joint], 1e-3 * u[joint]) << "joint " << joint << " settles on u";
  }
}

// Gravity torques g = -sum_l m_l J_v(c_l)^T g_vec from the URDF's masses and centres of mass with holotrack's
// point Jacobians: independent of MuJoCo's dynamics.
Eigen::VectorXd urdf_gravity_torque(const model::Robot& robot, const Eigen::VectorXd& q) {
  const auto urdf = urdf::parseURDFFile(test::model_path("baxter/baxter_right_arm_thesis.urdf"));
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, q, ws);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(robot.dof());
  kinematics::Matrix6X J(6, robot.dof());
  for (const auto& link : robot.links()) {
    const auto& in = urdf->links_.at(link.link)->inertial;
    if (!in) continue;
    const Eigen::Vector3d com(in->origin.position.x, in->origin.position.y, in->origin.position.z);
    kinematics::point_jacobian(robot, ws, robot.point_on_link("com", link.link, com), J);
    g -= in->mass * J.topRows<3>().transpose() * Eigen::Vector3d(0, 0, -9.81);
  }
  return g;  // the torque the joints must supply to hold the arm: tau = -(this) is what gravity applies
}

TEST(MujocoPlant, GravityIsTheUrdfsAndIsHeldWithCompensation) {
  const model::Robot robot = test::baxter_thesis();
  const double T = 0.05;
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.dof());
  std::mt19937 rng(5);
  {
    // MuJoCo's bias forces at rest are gravity: equal to the URDF's masses and centres through holotrack's
    // Jacobians, at random configurations (rounding of sums of ~10 terms of up to 100 N m).
    sim::MujocoPlant plant(robot, servo_only(thesis_mjcf()), T);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::random_configuration(rng, robot);
      plant.reset(q);
      const Eigen::Map<const Eigen::VectorXd> bias(plant.mujoco_data()->qfrc_bias, robot.dof());
      const Eigen::VectorXd g = urdf_gravity_torque(robot, q);
      EXPECT_GT(g.cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LT((bias - g).cwiseAbs().maxCoeff(), 1e-9);
    }
    plant.reset(theta0);
    for (int k = 0; k < 100; ++k) plant.apply(zero, T);  // 5 s at u = 0
    // Compensated, the arm at rest stays: qacc = 0 to rounding.
    EXPECT_LT((plant.true_theta() - theta0).cwiseAbs().maxCoeff(), 1e-9);
  }
  {
    // Without compensation the arm falls: after one MuJoCo step h from rest, (M + h D) v = h tau_gravity.
    sim::MujocoPlantSettings settings = servo_only(thesis_mjcf());
    settings.gravity_compensation = false;
    sim::MujocoPlant plant(robot, settings, T);
    plant.reset(theta0);
    const Eigen::MatrixXd M = mass_matrix(plant);
    const double h = 0.001;
    plant.apply(zero, h);
    const Eigen::VectorXd expected =
        (M + h * Eigen::MatrixXd(plant.damping().asDiagonal())).lu().solve(-h * urdf_gravity_torque(robot, theta0));
    EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT((plant.true_velocity() - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff() + 1e-12);
    for (int k = 0; k < 20; ++k) plant.apply(zero, T);
    EXPECT_GT((plant.true_theta() - theta0).cwiseAbs().maxCoeff(), 0.05);  // it sags
  }
}

TEST(MujocoPlant, LatencyShiftsTheCommandByWholeAndPartialPeriods) {
  // L = 1.5 T: the first command reaches the servo 1.5 periods after it was issued; until then the arm is held.
  const model::Robot robot = test::baxter_thesis();
  const double T = 0.05;
  sim::MujocoPlantSettings settings = servo_only(thesis_mjcf());
  settings.latency_s = 0.075;
  sim::MujocoPlant delayed(robot, settings, T);
  sim::MujocoPlant direct(robot, servo_only(thesis_mjcf()), T);
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  delayed.reset(theta0);
  direct.reset(theta0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(robot.dof(), 0.02);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.dof());
  delayed.apply(u, T);
  EXPECT_LT((delayed.true_theta() - theta0).cwiseAbs().maxCoeff(), 1e-9);
  delayed.apply(u, T);  // the second half of this period runs u
  direct.apply(zero, T / 2);
  direct.apply(u, T / 2);
  EXPECT_LT((delayed.true_theta() - direct.true_theta()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((delayed.true_velocity() - direct.true_velocity()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(MujocoPlant, CommandsAreClippedToTheVelocityLimitsAndTorquesToTheEffort) {
  // A command 100 times the velocity limits runs at the limits, and the drive torque never exceeds the MJCF's
  // forcerange (the URDF's effort: 50, 100, 50, 50, 15, 15, 15 N m); a NaN command is ignored.
  const model::Robot robot = test::baxter_thesis();
  sim::MujocoPlant plant(robot, servo_only(thesis_mjcf()), 0.05);
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  plant.reset(theta0);
  Eigen::VectorXd effort(7);
  effort << 50, 100, 50, 50, 15, 15, 15;
  EXPECT_EQ(plant.effort(), effort);
  plant.apply(Eigen::VectorXd::Constant(robot.dof(), std::nan("")), 0.05);
  EXPECT_LT((plant.true_theta() - theta0).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::VectorXd u = 100.0 * robot.limits().velocity_max;
  u.tail(4) *= -1.0;
  double worst_torque = 0.0;
  for (int k = 0; k < 3; ++k) {
    plant.apply(u, 0.02);
    worst_torque = std::max(worst_torque, (plant.drive_torque().cwiseAbs() - effort).maxCoeff());
  }
  EXPECT_LE(worst_torque, 1e-9);
  // The servos are commanded at the limits (the arm itself may be pushed past them by its neighbours' torques).
  for (int i = 0; i < robot.dof(); ++i)
    EXPECT_EQ(std::abs(plant.mujoco_data()->ctrl[i]), robot.limits().velocity_max[i]);
}

TEST(MujocoPlant, ClearErrorsForBadModels) {
  const model::Robot robot = test::baxter_thesis();
  const auto expect_error = [&](const sim::MujocoPlantSettings& s, const std::string& text) {
    try {
      sim::MujocoPlant plant(robot, s, 0.05);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_error(servo_only("/nonexistent/arm.xml"), "no MuJoCo model");
  const std::string folder = ::testing::TempDir();
  const std::string broken = folder + "/holotrack_broken.xml";
  std::ofstream(broken) << "<mujoco><worldbody><body><joint name='right_s0'/></body></worldbody>";
  expect_error(servo_only(broken), "MuJoCo cannot load");
  const std::string short_arm = folder + "/holotrack_one_joint.xml";
  std::ofstream(short_arm)
      << "<mujoco><worldbody><body><joint name='right_s0'/><geom size='0.1'/></body></worldbody></mujoco>";
  expect_error(servo_only(short_arm), "exactly the robot's 7 joints");
  sim::MujocoPlantSettings gains = servo_only(thesis_mjcf());
  gains.kv = Eigen::VectorXd::Ones(3);
  expect_error(gains, "expected 7 gains");
}

TEST(MujocoPlant, ScenarioRunsTheThesisStudyWithinTheKinematicPlantsBound) {
  // Thesis 4.5 (KC, Table 4.8 settings) on both plants, without the accuracy offset so that the error is the
  // loop's own. Bound: the kinematic plant's error plus 50 %; the two share the bandwidth per joint, latency and
  // encoders, and differ by the coupled dynamics, so the error is of the same size, not equal. Also against the
  // 5 mm of the thesis' Table 4.3 (the error it calls tracking).
  std::vector<std::pair<std::string, std::string>> overrides{{"plant.position_disturbance_m", "0"}};
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";
  const io::Scenario kinematic = io::load_scenario(path, overrides);
  overrides.emplace_back("plant.type", "mujoco");
  const io::Scenario mujoco = io::load_scenario(path, overrides);
  ASSERT_EQ(mujoco.plant.kind, io::PlantKind::Mujoco);
  EXPECT_NE(mujoco.plant.mjcf_path.find("baxter_right_arm_thesis.xml"), std::string::npos);
  const auto& method = kinematic.methods.front();
  const sim::Log a = sim::run(kinematic, method, sim::default_controller_factory());
  const sim::Log b = sim::run(mujoco, method, sim::default_controller_factory());
  EXPECT_EQ(b.plant, "mujoco");
  const analysis::Metrics ma = analysis::compute_metrics(a), mb = analysis::compute_metrics(b);
  EXPECT_LT(mb.max_abs_error_m, 1.5 * ma.max_abs_error_m);
  EXPECT_LT(mb.max_abs_error_m, 0.005);
  EXPECT_LT(mb.vc_plant.max_abs, 0.01);  // the elbow stays on its plane to 1 cm/s
  EXPECT_EQ(mb.count(control::StepStatus::Solved), mb.rows);
}

TEST(MujocoPlant, ScenarioKeysReachThePlant) {
  // kv as one number for all joints, gravity compensation off, a coarser step: what make_plant builds.
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";
  const io::Scenario s = io::load_scenario(path, {{"plant.type", "mujoco"},
                                                  {"plant.kv", "3.5"},
                                                  {"plant.gravity_compensation", "false"},
                                                  {"plant.timestep_s", "0.004"}});
  const auto plant = sim::make_plant(s.plant, *s.problem.robot, 0.05);
  auto* mujoco = dynamic_cast<sim::MujocoPlant*>(plant.get());
  ASSERT_NE(mujoco, nullptr);
  plant->reset(s.start_q);
  EXPECT_EQ(mujoco->servo_gains(), Eigen::VectorXd::Constant(7, 3.5));
  EXPECT_FALSE(mujoco->settings().gravity_compensation);
  EXPECT_EQ(mujoco->substeps(0.05), 13);  // ceil(0.05 / 0.004): the step divides the period
  EXPECT_EQ(mujoco->settings().latency_s, 0.01);
}

TEST(MujocoPlant, TheMjcfsGainsAreTheOnesDerivedAtTheThesisStart) {
  // The kv written in the MJCF (so that it is a usable arm on its own) are 2 pi 10 M_ii - D_i at the Table 4.2
  // start, rounded to 0.1 % or 0.05 N m s/rad.
  sim::MujocoPlant plant(test::baxter_thesis(), servo_only(thesis_mjcf()), 0.05);
  Eigen::VectorXd written(7);
  for (int a = 0; a < 7; ++a) written[a] = plant.mujoco_model()->actuator_gainprm[a * mjNGAIN];
  plant.reset(test::table_4_2_start());
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(written[i], plant.servo_gains()[i], std::max(0.05, 1e-3 * plant.servo_gains()[i])) << i;
}

TEST(MujocoPlant, ApplyAllocatesNothing) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#else
  const model::Robot robot = test::baxter_thesis();
  sim::MujocoPlantSettings settings = servo_only(thesis_mjcf());
  settings.latency_s = 0.01;
  settings.angle_noise_rad = 1e-4;
  sim::MujocoPlant plant(robot, settings, 0.05);
  plant.reset(test::table_4_2_start());
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(robot.dof(), 0.1);
  plant.apply(u, 0.05);
  const long before = test::allocation_count();
  for (int k = 0; k < 20; ++k) plant.apply(u, 0.05);
  EXPECT_EQ(test::allocation_count(), before);
#endif
}

}  // namespace
}  // namespace holotrack
