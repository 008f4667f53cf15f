// Every example scenario loads, and the thesis studies carry the thesis' numbers (chapter 4).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

std::string example(const std::string& name) { return std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/" + name; }

Eigen::VectorXd table_4_2() {
  Eigen::VectorXd q(7);
  q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0;
  return q;
}

const control::MethodSpec& method(const io::Scenario& s, const std::string& label) {
  for (const auto& m : s.methods)
    if (m.label == label) return m;
  ADD_FAILURE() << "no method " << label;
  return s.methods.front();
}

TEST(ScenarioExamples, EveryExampleLoads) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(HOLOTRACK_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().parent_path().filename() == "study") continue;  // study files: tests/study/study_file_test.cpp
    SCOPED_TRACE(entry.path().string());
    ++count;
    const auto s = io::load_scenario(entry.path().string());
    EXPECT_FALSE(s.methods.empty());
    EXPECT_GT(s.duration_s, 0.0);
    // The only soft issue in the examples is the rheonomic study's singular start (see below).
    for (const auto& w : s.warnings) EXPECT_NE(w.find("w_b = "), std::string::npos) << w;
  }
  EXPECT_GE(count, 4);
}

TEST(ScenarioExamples, Preliminary) {
  const auto s = io::load_scenario(example("preliminary.yaml"));
  EXPECT_LT((s.start_q - table_4_2()).norm(), 1e-15);
  EXPECT_EQ(s.duration_s, 40.0);
  EXPECT_TRUE(s.problem.constraints.empty());
  EXPECT_EQ(s.problem.period_s, 0.05);
  EXPECT_EQ(method(s, "kc").kc.kp_per_s, Eigen::Vector3d(2.5, 3.0, 3.75));  // thesis 4.2
  EXPECT_EQ(method(s, "qp").qp.k1_per_s, 6.0);
  EXPECT_EQ(method(s, "qp").period_s, 0.012);  // the QP's own T
  EXPECT_EQ(s.problem_for(method(s, "qp")).period_s, 0.012);
  EXPECT_EQ(s.problem_for(method(s, "sqp")).period_s, 0.05);
  EXPECT_EQ(method(s, "sqp").sqp.alpha, 0.5);
  EXPECT_TRUE(s.warnings.empty());
  // Eq 4.9 at t = 5 s: [15 sin(pi/4), 45, 30] mm from p(0).
  const Eigen::Vector3d d = s.problem.trajectory->position_m(5.0) - s.problem.trajectory->position_m(0.0);
  EXPECT_LT((d - 1e-3 * Eigen::Vector3d(15 * std::sin(pi / 4), 45, 30)).norm(), 1e-15);
}

TEST(ScenarioExamples, ScleronomicConstraintOfThesis43) {
  for (const char* file : {"scleronomic_simulation.yaml", "scleronomic_experiment.yaml"}) {
    SCOPED_TRACE(file);
    const auto s = io::load_scenario(example(file));
    EXPECT_LT((s.start_q - table_4_2()).norm(), 1e-15);
    ASSERT_EQ(s.problem.constraints.size(), 1u);
    const auto& c = s.problem.constraints[0];
    EXPECT_EQ(c.frame(), 4);                                                         // b = 4
    EXPECT_EQ(c.point.offset_in_frame_m, Eigen::Vector3d(0.05, 0, 0));               // L_c = 50 mm along x of F4
    EXPECT_EQ(c.D, (Eigen::Matrix<double, 1, 6>() << 1, 0, 0, 0, 0, 0).finished());  // eq 4.10
    EXPECT_TRUE(c.vd.is_scleronomic());
    // p(0) = FK(theta(0)) = Table 4.3 within 5 mm (the table prints whole mm of a fitted tool length).
    const Eigen::Vector3d p0 = 1e3 * s.problem.trajectory->position_m(0.0);
    EXPECT_LT((p0 - Eigen::Vector3d(1071, -109, 326)).lpNorm<Eigen::Infinity>(), 5.0);
    EXPECT_TRUE(s.warnings.empty());
  }
  const auto sim = io::load_scenario(example("scleronomic_simulation.yaml"));
  EXPECT_EQ(sim.plant.kind, io::PlantKind::Ideal);
  EXPECT_EQ(sim.methods.size(), 7u);  // the six columns of Table 4.7 and sqp_recommended
  EXPECT_EQ(method(sim, "sqp_recommended").sqp.horizon, 5);
  EXPECT_EQ(method(sim, "kc_kb1000_kr0").kc.k_b, 1000.0);
  EXPECT_EQ(method(sim, "kc_kb1000_kr0").kc.k_r, 0.0);
  EXPECT_EQ(method(sim, "kc_kb5_kr10").kc.k_r, 10.0);
  EXPECT_EQ(method(sim, "qp_ab10_ar0").qp.alpha_b, 10.0);
  EXPECT_EQ(method(sim, "qp_ab2_ar02").qp.alpha_r, 0.2);
  EXPECT_EQ(method(sim, "qp_ab2_ar02").period_s.value_or(0.0), 0.012);
  EXPECT_EQ(method(sim, "sqp_a000").sqp.alpha, 0.0);
  EXPECT_EQ(method(sim, "sqp_a077").sqp.alpha, 0.77);
  const auto exp = io::load_scenario(example("scleronomic_experiment.yaml"));
  EXPECT_EQ(exp.plant.kind, io::PlantKind::Kinematic);
  EXPECT_EQ(method(exp, "kc_kb5_kr10").kc.k_b, 5.0);  // Table 4.8
  EXPECT_EQ(method(exp, "kc_kb500_kr5").kc.k_b, 500.0);
  EXPECT_EQ(method(exp, "sqp_a089").sqp.alpha, 0.89);
  EXPECT_EQ(method(exp, "sqp_a090").sqp.alpha, 0.90);
}

TEST(ScenarioExamples, Rheonomic) {
  const auto s = io::load_scenario(example("rheonomic.yaml"));
  Eigen::VectorXd q(7);
  q << 0, -pi / 6, pi / 2, pi / 4, -pi / 3, pi / 4, 0;  // Table 4.9
  EXPECT_LT((s.start_q - q).norm(), 1e-15);
  EXPECT_EQ(s.duration_s, 12.0);
  ASSERT_EQ(s.problem.constraints.size(), 1u);
  Eigen::VectorXd vd(1);
  for (double t : {0.0, 1.0, 2.5}) {
    s.problem.constraints[0].vd.evaluate(t, vd);
    EXPECT_NEAR(vd[0], 0.01 * std::sin(t), 1e-17);  // v_d(t) = 0.01 sin(t) m/s
  }
  // Eq 4.15 at t = 10 s: y = 66 cos(pi) - 66 = -132 mm from p(0).
  const Eigen::Vector3d d = s.problem.trajectory->position_m(10.0) - s.problem.trajectory->position_m(0.0);
  EXPECT_NEAR(1e3 * d.y(), -132.0, 1e-9);
  EXPECT_EQ(method(s, "sqp_a033").sqp.alpha, 0.33);
  EXPECT_EQ(method(s, "sqp_a036").sqp.alpha, 0.36);
  // theta_3 = pi/2 is a w_b singularity (thesis 4.3: theta_3 = 0 or +-pi/2): the loader says so.
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("task.constraints.elbow_plane: w_b = "), std::string::npos) << s.warnings[0];
}

}  // namespace
}  // namespace holotrack
