// The gradient path allocates nothing once its workspaces are sized ("setup allocates, the step
// never does"). Counted at the malloc level (tests/support/allocation_counter), because Eigen allocates
// with std::malloc, not new.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/allocation_counter.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::JacobianRows;

using test::allocations_during;

TEST(ManipulabilityAllocation, CounterSeesHeapAllocations) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  void* (*volatile allocate)(std::size_t) = &std::malloc;  // volatile: not elided
  void* p = nullptr;
  EXPECT_EQ(allocations_during([&] { p = allocate(64); }), 1)
      << "malloc is not the counting one: another replacement in this executable?";
  std::free(p);
  EXPECT_GE(allocations_during([] {
              Eigen::VectorXd v(100);
              v.setZero();
            }),
            1);
}

TEST(ManipulabilityAllocation, GradientPathDoesNotAllocateOnceSized) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  std::mt19937 rng(31);
  const auto baxter = test::baxter_thesis();
  const auto big = test::random_chain(rng, 50);
  for (const model::Robot* robot : {&baxter, &big}) {
    const int n = robot->dof();
    const auto tip = test::tip_point(*robot);
    kinematics::Workspace kin(*robot);
    for (const JacobianRows rows : {JacobianRows::Position, JacobianRows::Pose}) {
      const int k = manipulability::row_count(rows);
      manipulability::ManipulabilityWorkspace ws(k, n);
      Eigen::VectorXd grad(n), none;
      std::vector<Eigen::VectorXd> qs;
      for (int c = 0; c < 20; ++c) qs.push_back(test::random_configuration(rng, *robot));
      qs.push_back(Eigen::VectorXd::Zero(n));  // stretched: singular or nearly
      double sum = 0.0;
      const long count = allocations_during([&] {
        for (const auto& q : qs) {
          sum += manipulability::point_manipulability(*robot, q, kin, tip, rows, grad, ws);
          sum += manipulability::point_manipulability(*robot, q, kin, tip, rows, none, ws);
          sum += manipulability::yoshikawa_squared_with_gradient(ws.jacobian.topRows(k),
                                                                 ws.jacobian_derivatives.topRows(k), grad, ws);
          sum += manipulability::yoshikawa(ws.jacobian.topRows(k), ws);
        }
      });
      EXPECT_EQ(count, 0) << robot->name() << " " << manipulability::to_string(rows);
      EXPECT_TRUE(std::isfinite(sum));
    }
  }
}

TEST(ManipulabilityAllocation, ExplicitKinematicsThenGradientDoesNotAllocate) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  // The controller's way: its own J and dJ buffers, row blocks passed as Eigen::Ref.
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  const int n = robot.dof();
  kinematics::Workspace kin(robot);
  kinematics::Matrix6X J(6, n), dJ(6, n * n);
  manipulability::ManipulabilityWorkspace ws(3, n);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.3), grad(n);
  double w = 0.0;
  EXPECT_EQ(allocations_during([&] {
              kinematics::compute_forward(robot, q, kin);
              kinematics::point_jacobian(robot, kin, tip, J);
              kinematics::point_jacobian_derivatives(robot, kin, tip, dJ);
              w = manipulability::yoshikawa_with_gradient(J.topRows<3>(), dJ.topRows<3>(), grad, ws);
            }),
            0);
  EXPECT_GT(w, 0.0);
  // A wider matrix than the workspace was sized for resizes it: allocations, once.
  Eigen::MatrixXd K = Eigen::MatrixXd::Random(4, 9), dK = Eigen::MatrixXd::Random(4, 81);
  Eigen::VectorXd g9(9);
  EXPECT_GT(allocations_during([&] { manipulability::yoshikawa_with_gradient(K, dK, g9, ws); }), 0);
  EXPECT_EQ(allocations_during([&] { manipulability::yoshikawa_with_gradient(K, dK, g9, ws); }), 0);
}

}  // namespace
}  // namespace holotrack
