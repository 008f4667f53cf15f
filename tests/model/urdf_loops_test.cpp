// Regression tests from fuzzing the URDF loader (fuzz/fuzz_urdf.cpp, docs/reliability.md): joints that do not
// form a tree (a joint whose parent is its child, two joints closing a loop, a link with two parents) are refused
// naming the joint and its line, before urdfdom links them with shared pointers (which leaked the reference
// cycle: LeakSanitizer found it on the first input below, a mutation of fuzz/corpus/urdf/three_joints.urdf).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/model/urdf.hpp"

namespace holotrack {
namespace {

std::string joint(const std::string& name, const std::string& parent, const std::string& child) {
  return "  <joint name=\"" + name + "\" type=\"revolute\">\n    <parent link=\"" + parent + "\"/><child link=\"" +
         child +
         "\"/>\n    <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n  </joint>\n";
}

std::string robot(const std::string& joints) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n  <link name=\"a\"/>\n"
         "  <link name=\"b\"/>\n" +
         joints + "</robot>\n";
}

Error error_of(const std::string& xml) {
  try {
    model::parse_urdf(xml, {}, "loop.urdf");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected an error";
  return Error({"", 0, ""}, "none");
}

int line_of(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

TEST(UrdfLoops, AJointWhoseParentIsItsChildIsRefused) {
  // The fuzzer's input, reduced to its fault: joint j2 has l2 as parent and child.
  const std::string xml = robot(joint("j1", "base", "a") + joint("j2", "b", "b"));
  const Error e = error_of(xml);
  EXPECT_NE(std::string(e.what()).find("a loop"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().key, "joint j2");
  EXPECT_EQ(e.where().line, line_of(xml, "name=\"j2\""));
}

TEST(UrdfLoops, JointsClosingALoopAreRefused) {
  const std::string xml = robot(joint("j1", "base", "a") + joint("j2", "a", "b") + joint("j3", "b", "a"));
  const Error e = error_of(xml);
  EXPECT_NE(std::string(e.what()).find("already the child of joint 'j1'"), std::string::npos) << e.what();
  const std::string cycle = robot(joint("j1", "a", "b") + joint("j2", "b", "a"));
  const Error c = error_of(cycle);
  EXPECT_NE(std::string(c.what()).find("loop"), std::string::npos) << c.what();
}

TEST(UrdfLoops, ATreeStillLoads) {
  EXPECT_EQ(model::parse_urdf(robot(joint("j1", "base", "a") + joint("j2", "a", "b")), {}, "tree.urdf").dof(), 2);
}

}  // namespace
}  // namespace holotrack
