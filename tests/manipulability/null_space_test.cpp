// Null-space manipulability after joint failures (eq 2.67 read as Roberts & Maciejewski).
#include <gtest/gtest.h>

#include <Eigen/LU>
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

using manipulability::null_space_manipulability;
using manipulability::remove_joint_columns;

std::vector<Eigen::MatrixXd> baxter_jacobians(int count) {
  const auto robot = test::baxter_thesis();
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, 7);
  std::mt19937 rng(91);
  std::vector<Eigen::MatrixXd> out;
  for (int c = 0; c < count; ++c) {
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::point_jacobian(robot, ws, test::tip_point(robot), J);
    out.emplace_back(J.topRows<3>());
    out.emplace_back(J);
  }
  return out;
}

// Cosines of the principal angles between span{e_i : i in F} and null(J), computed independently:
// null(J) from an LU kernel, orthonormalized by QR, then the SVD of its rows F.
double principal_cosine_product(const Eigen::MatrixXd& J, const std::vector<int>& failed) {
  const Eigen::MatrixXd K = Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel();
  const Eigen::MatrixXd Q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(K).householderQ() * Eigen::MatrixXd::Identity(K.rows(), K.cols());
  Eigen::MatrixXd rows(failed.size(), Q.cols());
  for (std::size_t r = 0; r < failed.size(); ++r) rows.row(static_cast<Eigen::Index>(r)) = Q.row(failed[r]);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(rows).singularValues().prod();
}

TEST(ManipulabilityNullSpace, EqualsTheRatioOfManipulabilitiesAndThePrincipalCosines) {
  for (const auto& J : baxter_jacobians(test::scaled_count(100))) {
    const int r = static_cast<int>(J.cols() - J.rows());
    const double w = manipulability::yoshikawa(J);
    for (int a = 0; a < 7; ++a) {
      for (int b = a; b < 7; ++b) {
        const std::vector<int> failed = a == b ? std::vector<int>{a} : std::vector<int>{a, b};
        if (static_cast<int>(failed.size()) > r) continue;
        const double w_rm = null_space_manipulability(J, failed);
        EXPECT_GE(w_rm, 0.0);
        EXPECT_LE(w_rm, 1.0);
        // det(J_wrm J_wrm^T) = det(J J^T) det(N_F N_F^T).
        EXPECT_NEAR(w_rm, manipulability::yoshikawa(remove_joint_columns(J, failed)) / w, 1e-10);
        EXPECT_NEAR(w_rm, principal_cosine_product(J, failed), 1e-10);
      }
    }
    if (r == 1) {  // one self-motion n: w_rm after losing joint i is |n_i| (Roberts & Maciejewski)
      const Eigen::VectorXd n = Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel().col(0).normalized();
      for (int i = 0; i < 7; ++i) EXPECT_NEAR(null_space_manipulability(J, std::vector<int>{i}), std::abs(n[i]), 1e-10);
    }
  }
}

TEST(ManipulabilityNullSpace, ExtremeCases) {
  std::mt19937 rng(92);
  std::normal_distribution<double> g;
  Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(3, 5, [&] { return g(rng); });
  // A joint whose column is zero only produces self-motion: losing it loses nothing.
  J.col(1).setZero();
  EXPECT_NEAR(null_space_manipulability(J, std::vector<int>{1}), 1.0, 1e-14);
  // Joint 5 alone moves the end effector along z: losing it leaves J_wrm rank-deficient.
  J.row(2).setZero();
  J(2, 4) = 0.7;
  EXPECT_LE(null_space_manipulability(J, std::vector<int>{4}), 1e-14);
  EXPECT_EQ(manipulability::yoshikawa(remove_joint_columns(J, std::vector<int>{4})), 0.0);
  // More failures than the degree of redundancy: J_wrm has fewer columns than rows.
  EXPECT_EQ(null_space_manipulability(J, std::vector<int>{0, 2, 3}), 0.0);
  // A singular healthy arm has no end-effector control to lose.
  Eigen::MatrixXd S = Eigen::MatrixXd::NullaryExpr(3, 5, [&] { return g(rng); });
  S.row(2) = S.row(0);
  EXPECT_EQ(null_space_manipulability(S, std::vector<int>{0}), 0.0);
  EXPECT_EQ(null_space_manipulability(S, std::vector<int>{}), 1.0);
}

TEST(ManipulabilityNullSpace, RemovesColumnsAndValidates) {
  Eigen::MatrixXd J(2, 4);
  J << 1, 2, 3, 4, 5, 6, 7, 8;
  Eigen::MatrixXd expected(2, 2);
  expected << 2, 4, 6, 8;
  EXPECT_EQ(remove_joint_columns(J, std::vector<int>{2, 0}), expected);
  EXPECT_THROW(remove_joint_columns(J, std::vector<int>{4}), Error);
  EXPECT_THROW(null_space_manipulability(J, std::vector<int>{1, 1}), Error);
  EXPECT_THROW(null_space_manipulability(J, std::vector<int>{-1}), Error);
}

}  // namespace
}  // namespace holotrack
