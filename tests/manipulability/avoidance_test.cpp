// Avoidance manipulability (eqs 2.56-2.61) against an explicitly formed M = J_Ai (I - pinv(J_Ae) J_Ae).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

struct Pair {
  Eigen::MatrixXd link, end;
};

// Baxter: the elbow (origin of F_4, moved by joints 1-4: zero columns 5-7) and the tip.
std::vector<Pair> baxter_pairs(int count, int link_frame, int end_rows) {
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  const auto link = robot.point_on_frame("link", link_frame, Eigen::Vector3d(0.05, 0.0, 0.0));
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X Jl(6, robot.dof()), Je(6, robot.dof());
  std::mt19937 rng(71);
  std::vector<Pair> out;
  for (int c = 0; c < count; ++c) {
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::point_jacobian(robot, ws, link, Jl);
    kinematics::point_jacobian(robot, ws, tip, Je);
    out.push_back({Jl.topRows<3>(), Je.topRows(end_rows)});
  }
  return out;
}

Eigen::MatrixXd explicit_avoidance_matrix(const Pair& p) {
  const Eigen::MatrixXd pinv = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(p.end).pseudoInverse();
  const Eigen::Index n = p.end.cols();
  return p.link * (Eigen::MatrixXd::Identity(n, n) - pinv * p.end);  // eq 2.60
}

TEST(ManipulabilityAvoidance, AnnihilatesTheRangeOfJeTransposed) {
  std::mt19937 rng(72);
  std::normal_distribution<double> g;
  for (const int rows : {3, 6}) {
    for (const auto& p : baxter_pairs(test::scaled_count(100), 4, rows)) {
      const Eigen::MatrixXd M = manipulability::avoidance_matrix(p.link, p.end);
      // Joint velocities that move the end effector (range of J_Ae^T) move nothing through M.
      const Eigen::VectorXd y = Eigen::VectorXd::NullaryExpr(rows, [&] { return g(rng); });
      const Eigen::VectorXd qd = p.end.transpose() * y;
      EXPECT_LE((M * qd).norm(), 1e-13 * p.link.norm() * qd.norm());
      // And self-motions (null space of J_Ae) pass unchanged: M z = J_Ai z.
      const Eigen::MatrixXd N = Eigen::FullPivLU<Eigen::MatrixXd>(p.end).kernel();
      EXPECT_LE((M * N - p.link * N).norm(), 1e-13 * p.link.norm() * N.norm());
    }
  }
}

TEST(ManipulabilityAvoidance, SingularValuesAndRankMatchTheExplicitMatrix) {
  for (const int rows : {3, 6}) {
    for (const auto& p : baxter_pairs(test::scaled_count(100), 4, rows)) {
      const auto a = manipulability::avoidance_manipulability(p.link, p.end);
      const Eigen::VectorXd ref = Eigen::JacobiSVD<Eigen::MatrixXd>(explicit_avoidance_matrix(p)).singularValues();
      ASSERT_EQ(a.singular_values.size(), ref.size());
      const double scale = Eigen::JacobiSVD<Eigen::MatrixXd>(p.link).singularValues()[0];
      EXPECT_LE((a.singular_values - ref).cwiseAbs().maxCoeff(), 1e-13 * scale);
      // Pose task on 7 joints: 1-D self-motion, so the elbow has at most one avoidance direction;
      // position task: 4-D self-motion, and the elbow point (4 joints, 3 rows) keeps up to 3.
      EXPECT_EQ(a.rank, rows == 6 ? 1 : 3);
      EXPECT_GT(a.rank_tolerance, 0.0);
      EXPECT_LT(a.rank_tolerance, 1e-13 * scale);
    }
  }
}

TEST(ManipulabilityAvoidance, ExtremeCases) {
  const auto pairs = baxter_pairs(5, 4, 6);
  for (const auto& p : pairs) {
    // The end effector itself has no avoidance ability: M = J_Ae (I - J^+ J) = 0.
    const auto self = manipulability::avoidance_manipulability(p.end.topRows(3), p.end);
    EXPECT_EQ(self.rank, 0);
    EXPECT_LE(self.singular_values[0], 1e-13);
    // Without an end-effector task every link velocity is available: M = J_Ai.
    const auto free = manipulability::avoidance_manipulability(p.link, Eigen::MatrixXd::Zero(6, 7));
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(p.link).singularValues();
    EXPECT_LE((free.singular_values - s).norm(), 1e-14 * s[0]);
    EXPECT_EQ(free.rank, 3);
  }
  // Shoulder point (frame 1, only joint 1 moves it) with a pose task: M = J_A1 n n^T, rank <= 1.
  for (const auto& p : baxter_pairs(5, 1, 6))
    EXPECT_LE(manipulability::avoidance_manipulability(p.link, p.end).rank, 1);
  EXPECT_THROW(manipulability::avoidance_matrix(Eigen::MatrixXd::Zero(3, 6), Eigen::MatrixXd::Zero(6, 7)), Error);
}

}  // namespace
}  // namespace holotrack
