// Trajectory::evaluate runs in every control step: it must not allocate. Eigen allocates with malloc and the
// library is compiled without EIGEN_RUNTIME_NO_MALLOC, so this file counts malloc, calloc and realloc by
// defining them for the test executable and forwarding to glibc (operator new goes through malloc too).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "holotrack/task/trajectory.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define HOLOTRACK_COUNT_MALLOC 1
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
}
#endif

namespace holotrack {
namespace {

long allocations_while_evaluating(const task::Trajectory& w) {
  Eigen::Vector3d p, v, sum = Eigen::Vector3d::Zero();
#ifdef HOLOTRACK_COUNT_MALLOC
  const long before = g_allocations.load();
#endif
  for (double t = -1.0; t < 50.0; t += 0.05) {
    w.evaluate(t, p, v);
    sum += p + v;
  }
  EXPECT_TRUE(sum.allFinite());
#ifdef HOLOTRACK_COUNT_MALLOC
  return g_allocations.load() - before;
#else
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
  return 0;
#endif
}

TEST(TrajectoryAllocation, SinusoidEvaluateDoesNotAllocate) {
  const auto w = task::SinusoidTrajectory::thesis_4_15(Eigen::Vector3d(1.0, -0.4, 0.6));
  EXPECT_EQ(allocations_while_evaluating(w), 0);
}

TEST(TrajectoryAllocation, WaypointEvaluateDoesNotAllocate) {
  std::vector<task::Waypoint> points;
  for (int k = 0; k < 12; ++k) points.push_back({3.0 * k, Eigen::Vector3d(0.01 * k, -0.02 * (k % 3), 0.005 * k * k)});
  const task::WaypointTrajectory w(points, Eigen::Vector3d(1.0, -0.1, 0.3));
  EXPECT_EQ(allocations_while_evaluating(w), 0);
}

}  // namespace
}  // namespace holotrack
