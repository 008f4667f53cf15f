// The gradient path allocates nothing once its workspaces are sized ("setup allocates, the step
// never does"). Counted at the malloc level, because Eigen allocates with std::malloc, not new.
//
// malloc/calloc/realloc are replaced for this test executable (holotrack_manipulability_tests) by
// weak definitions that count while `counting` is on and forward to glibc's __libc_* entry points.
// Weak, so a second replacement elsewhere in the executable cannot break the link; the first test
// then fails, saying the counter is not the one in use. Not under AddressSanitizer, which owns malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HOLOTRACK_COUNT_MALLOC 0
#else
#define HOLOTRACK_COUNT_MALLOC 1
#endif

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

#if HOLOTRACK_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
__attribute__((weak)) void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
__attribute__((weak)) void* calloc(std::size_t count, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
__attribute__((weak)) void* realloc(void* ptr, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(ptr, size);
}
}
#endif

namespace holotrack {
namespace {

using manipulability::JacobianRows;

// Allocations made by f().
template <typename F>
long allocations_in(F&& f) {
  const long before = g_allocations.load();
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load() - before;
}

TEST(ManipulabilityAllocation, CounterSeesHeapAllocations) {
  if (!HOLOTRACK_COUNT_MALLOC) GTEST_SKIP() << "malloc belongs to the sanitizer";
  void* (*volatile allocate)(std::size_t) = &std::malloc;  // volatile: not elided
  void* p = nullptr;
  EXPECT_EQ(allocations_in([&] { p = allocate(64); }), 1)
      << "malloc is not the counting one: another replacement in this executable? share one in tests/support";
  std::free(p);
  EXPECT_GE(allocations_in([] { Eigen::VectorXd v(100); v.setZero(); }), 1);
}

TEST(ManipulabilityAllocation, GradientPathDoesNotAllocateOnceSized) {
  if (!HOLOTRACK_COUNT_MALLOC) GTEST_SKIP() << "malloc belongs to the sanitizer";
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
      const long count = allocations_in([&] {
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
  if (!HOLOTRACK_COUNT_MALLOC) GTEST_SKIP() << "malloc belongs to the sanitizer";
  // The controller's way: its own J and dJ buffers, row blocks passed as Eigen::Ref.
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  const int n = robot.dof();
  kinematics::Workspace kin(robot);
  kinematics::Matrix6X J(6, n), dJ(6, n * n);
  manipulability::ManipulabilityWorkspace ws(3, n);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.3), grad(n);
  double w = 0.0;
  EXPECT_EQ(allocations_in([&] {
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
  EXPECT_GT(allocations_in([&] { manipulability::yoshikawa_with_gradient(K, dK, g9, ws); }), 0);
  EXPECT_EQ(allocations_in([&] { manipulability::yoshikawa_with_gradient(K, dK, g9, ws); }), 0);
}

}  // namespace
}  // namespace holotrack
