// Joint values by name: order, extra joints, missing joints, bad input; no allocation in copy().
#include <gtest/gtest.h>

#include "holotrack_ros/named_joints.hpp"
#include "support/allocation_counter.hpp"

namespace holotrack::ros_nodes {
namespace {

const std::vector<std::string> kArm = {"right_s0", "right_s1", "right_e0", "right_e1",
                                       "right_w0", "right_w1", "right_w2"};

TEST(NamedJoints, PicksTheArmOutOfBaxtersFullJointStateInAnyOrder) {
  NamedJoints joints(kArm);
  // Baxter's /robot/joint_states: head, both arms, torso, alphabetical (not the chain's order).
  const std::vector<std::string> names = {"head_nod", "head_pan", "left_e0",  "left_e1",  "left_s0",  "left_s1",
                                          "left_w0",  "left_w1",  "left_w2",  "right_e0", "right_e1", "right_s0",
                                          "right_s1", "right_w0", "right_w1", "right_w2", "torso_t0"};
  std::vector<double> values(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) values[j] = 10.0 * static_cast<double>(j);
  ASSERT_EQ(joints.copy(names, values), CopyResult::Copied);
  // Expected by looking each arm joint up in the list above by hand.
  const std::vector<double> expected = {110, 120, 90, 100, 130, 140, 150};
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(joints.values()[i], expected[static_cast<std::size_t>(i)]) << kArm[static_cast<std::size_t>(i)];
}

TEST(NamedJoints, RefusesIncompleteOrBadMessagesAndKeepsTheLastGoodValues) {
  NamedJoints joints(kArm);
  std::vector<double> good = {1, 2, 3, 4, 5, 6, 7};
  ASSERT_EQ(joints.copy(kArm, good), CopyResult::Copied);

  std::vector<std::string> six(kArm.begin(), kArm.end() - 1);
  EXPECT_EQ(joints.copy(six, std::vector<double>(6, 0.0)), CopyResult::MissingJoint);
  EXPECT_EQ(joints.missing_joint(), "right_w2");
  EXPECT_EQ(joints.copy(kArm, std::vector<double>(6, 0.0)), CopyResult::SizeMismatch);
  std::vector<double> nan = good;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(joints.copy(kArm, nan), CopyResult::NotFinite);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(joints.values()[i], good[static_cast<std::size_t>(i)]);
}

TEST(NamedJoints, CopyAllocatesNothing) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#else
  NamedJoints joints(kArm);
  std::vector<std::string> names(kArm.rbegin(), kArm.rend());
  std::vector<double> values = {7, 6, 5, 4, 3, 2, 1};
  const long before = test::allocation_count();
  for (int k = 0; k < 100; ++k) {
    values[0] = k;
    joints.copy(names, values);
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
  EXPECT_EQ(joints.values()[6], 99.0);
#endif
}

}  // namespace
}  // namespace holotrack::ros_nodes
