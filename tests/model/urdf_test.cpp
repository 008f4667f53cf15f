// The URDF loader: every error names the file, the element and the problem (with the element's line where it
// exists); fixed joints are folded, continuous joints are unbounded, prismatic joints work, links off a moving
// frame compose their fixed transform.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>
#include <random>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/model/urdf.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

constexpr const char* kSource = "unit_test_robot.urdf";

// A URDF document: one <link> per link the joints name (in order of appearance), then the joints.
std::string document(const std::string& joints) {
  std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n";
  std::vector<std::string> links;
  for (auto pos = joints.find("link=\""); pos != std::string::npos; pos = joints.find("link=\"", pos + 1)) {
    const auto start = pos + 6;
    const std::string name = joints.substr(start, joints.find('"', start) - start);
    if (std::find(links.begin(), links.end(), name) == links.end()) links.push_back(name);
  }
  for (const auto& l : links) xml += "  <link name=\"" + l + "\"/>\n";
  return xml + joints + "</robot>\n";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& body = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n" + body + "  </joint>\n";
}

const std::string kLimit = "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"2\"/>\n";

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "") {
  return joint(name, "revolute", parent, child, extra + kLimit);
}

// 1-based line of the first occurrence of text in xml.
int line_of(const std::string& xml, const std::string& text) {
  const auto pos = xml.find(text);
  EXPECT_NE(pos, std::string::npos) << text;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

Error load_error(const std::string& xml, const model::ChainSelection& chain) {
  try {
    model::parse_urdf(xml, chain, kSource);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected holotrack::Error for\n" << xml;
  return Error({}, "");
}

void expect_mentions(const Error& e, std::initializer_list<std::string> parts) {
  const std::string what = e.what();
  for (const auto& part : parts) EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
  EXPECT_EQ(what.rfind(kSource, 0), 0u) << "the message starts with the file name: " << what;
}

TEST(UrdfErrors, MissingBaseLink) {
  const Error e = load_error(document(revolute("j1", "a", "b")), {"nowhere", "b"});
  expect_mentions(e, {"base_link", "no link named 'nowhere'"});
  EXPECT_EQ(e.where().file, kSource);
}

TEST(UrdfErrors, MissingTipLink) {
  const Error e = load_error(document(revolute("j1", "a", "b")), {"a", "nowhere"});
  expect_mentions(e, {"tip_link", "no link named 'nowhere'"});
}

TEST(UrdfErrors, TipNotBelowBase) {
  const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "a", "c"));
  const Error e = load_error(xml, {"b", "c"});
  expect_mentions(e, {"link 'c'", "tip link 'c' is not below base link 'b'"});
  EXPECT_EQ(e.where().line, line_of(xml, "<link name=\"c\""));
}

// A selection the URDF cannot give comes back as data (which rule, where in the URDF), the same the thrown error says.
TEST(UrdfChain, SelectionProblemsAreData) {
  const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "a", "c"));
  using Rule = model::ChainProblem::Rule;
  struct Case {
    model::ChainSelection chain;
    Rule rule;
    int line;
    std::string key, message;
  };
  const std::vector<Case> cases{
      {{"nowhere", "b"}, Rule::NoBaseLink, 0, "base_link", "no link named 'nowhere' in the URDF"},
      {{"a", "nowhere"}, Rule::NoTipLink, 0, "tip_link", "no link named 'nowhere' in the URDF"},
      {{"b", "c"},
       Rule::TipNotBelowBase,
       line_of(xml, "<link name=\"c\""),
       "link 'c'",
       "tip link 'c' is not below base link 'b'"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key);
    const model::UrdfChain loaded = model::parse_urdf_chain(xml, c.chain, kSource);
    ASSERT_TRUE(loaded.problem.has_value());
    EXPECT_FALSE(loaded.robot.has_value());
    EXPECT_EQ(loaded.problem->rule, c.rule);
    EXPECT_EQ(loaded.problem->message, c.message);
    EXPECT_EQ(loaded.problem->where.file, kSource);
    EXPECT_EQ(loaded.problem->where.line, c.line);
    EXPECT_EQ(loaded.problem->where.key, c.key);
    const Error e = load_error(xml, c.chain);
    EXPECT_EQ(e.where().key, c.key);
    EXPECT_EQ(e.message(), c.message);
  }
  const model::UrdfChain good = model::parse_urdf_chain(xml, {"a", "c"}, kSource);
  EXPECT_FALSE(good.problem.has_value());
  ASSERT_TRUE(good.robot.has_value());
  EXPECT_EQ(good.robot->dof(), 1);  // a -> c is j2 alone
  EXPECT_EQ(good.robot->joint(0).name, "j2");
}

TEST(UrdfErrors, BranchingTreeWithoutTip) {
  const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "b", "c") + revolute("j3", "b", "d"));
  const Error e = load_error(xml, {});
  expect_mentions(e, {"link 'b'", "branches", "c, d", "tip link explicitly"});
  EXPECT_EQ(e.where().line, line_of(xml, "<link name=\"b\""));
  // Naming the tip resolves it.
  EXPECT_EQ(model::parse_urdf(xml, {"", "d"}, kSource).dof(), 2);
}

TEST(UrdfErrors, UnsupportedJointTypes) {
  for (const std::string type : {"floating", "planar"}) {
    const std::string xml = document(revolute("j1", "a", "b") + joint("bad", type, "b", "c", kLimit));
    const Error e = load_error(xml, {"a", "c"});
    expect_mentions(e, {"joint 'bad'", "'" + type + "' not supported"});
    EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"bad\""));
  }
}

TEST(UrdfErrors, UnknownJointTypeRejectedByUrdfdom) {
  const std::string xml = document(revolute("j1", "a", "b") + joint("odd", "spherical", "b", "c"));
  const Error e = load_error(xml, {"a", "c"});
  expect_mentions(e, {"joint 'odd'", "not a valid URDF", "spherical"});
  EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"odd\""));
}

// urdfdom itself rejects "nan" (and "inf") in an origin and returns no model, explaining why only on its log.
// The loader captures that log, so the message still names the file, the joint, its line and the bad text.
TEST(UrdfErrors, NanInOrigin) {
  for (const std::string origin :
       {"<origin xyz=\"0 nan 0\"/>", "<origin xyz=\"0 0 0\" rpy=\"nan 0 0\"/>", "<origin xyz=\"inf 0 0\"/>"}) {
    const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "b", "c", "    " + origin + "\n"));
    const Error e = load_error(xml, {"a", "c"});
    expect_mentions(e, {"joint 'j2'", "origin", origin.find("nan") != std::string::npos ? "[nan]" : "[inf]"});
    EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"j2\""));
  }
}

TEST(UrdfErrors, NanLimitRejectedByUrdfdom) {
  const std::string xml = document(
      joint("j1", "revolute", "a", "b", "    <limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"));
  const Error e = load_error(xml, {"a", "b"});
  expect_mentions(e, {"joint 'j1'", "limit", "nan"});
  EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"j1\""));
}

TEST(UrdfErrors, RevoluteWithoutLimitsRejectedByUrdfdom) {
  const std::string xml = document(joint("j1", "revolute", "a", "b"));
  const Error e = load_error(xml, {"a", "b"});
  expect_mentions(e, {"joint 'j1'", "does not specify limits"});
}

TEST(UrdfErrors, ZeroAxis) {
  const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "b", "c", "    <axis xyz=\"0 0 0\"/>\n"));
  const Error e = load_error(xml, {"a", "c"});
  expect_mentions(e, {"joint 'j2'", "non-zero axis", "(0 0 0)"});
  EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"j2\""));
}

TEST(UrdfErrors, LowerAboveUpper) {
  const std::string xml = document(
      joint("j1", "prismatic", "a", "b", "    <limit lower=\"0.5\" upper=\"0.1\" effort=\"1\" velocity=\"1\"/>\n"));
  const Error e = load_error(xml, {"a", "b"});
  expect_mentions(e, {"joint 'j1'", "lower <= upper", "0.5", "0.1"});
  EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"j1\""));
}

TEST(UrdfErrors, OnlyFixedJoints) {
  const std::string xml = document(joint("f1", "fixed", "a", "b") + joint("f2", "fixed", "b", "c"));
  const Error e = load_error(xml, {"a", "c"});
  expect_mentions(e, {"chain", "no moving joint between 'a' and 'c'"});
  EXPECT_EQ(e.where().line, line_of(xml, "<link name=\"a\""));
}

TEST(UrdfErrors, MalformedXml) {
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n  <link name=\"a\">\n  <link name=\"b\"/>\n"
      "  <joint name=\"j\" type=\"revolute\">\n</robot>\n";
  const Error e = load_error(xml, {});
  expect_mentions(e, {"malformed XML"});
  EXPECT_GT(e.where().line, 0);
  EXPECT_LE(e.where().line, 6);
}

TEST(UrdfErrors, NotAUrdf) {
  const Error e = load_error("<?xml version=\"1.0\"?>\n<world/>\n", {});
  expect_mentions(e, {"not a valid URDF", "robot"});
}

TEST(UrdfErrors, UnreadableFile) {
  try {
    model::load_urdf("/nonexistent/dir/robot.urdf", {});
    FAIL() << "expected holotrack::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/robot.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

// A joint and a link may share a name (Baxter: joint "right_hand" -> link "right_hand"); the line is the joint's.
TEST(UrdfErrors, LineOfJointSharingALinkName) {
  const std::string xml = document(revolute("a", "a", "b") + joint("b", "floating", "b", "c"));
  const Error e = load_error(xml, {"a", "c"});
  expect_mentions(e, {"joint 'b'", "'floating' not supported"});
  EXPECT_EQ(e.where().line, line_of(xml, "<joint name=\"b\""));
  EXPECT_NE(e.where().line, line_of(xml, "<link name=\"b\""));
}

TEST(UrdfErrors, ErrorsInBaxterFileNameTheFile) {
  try {
    model::load_urdf(test::model_path("baxter/baxter_right_arm.urdf"), {"base", "thesis_end_effector"});
    FAIL() << "expected holotrack::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("baxter_right_arm.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thesis_end_effector"), std::string::npos) << e.what();
  }
}

// ---- valid chains ----

Eigen::Isometry3d pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = xyz;
  t.linear() = kinematics::rotation_from_rpy(rpy);
  return t;
}

std::string origin(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  std::ostringstream s;
  s.precision(17);
  s << "    <origin xyz=\"" << xyz.x() << " " << xyz.y() << " " << xyz.z() << "\" rpy=\"" << rpy.x() << " " << rpy.y()
    << " " << rpy.z() << "\"/>\n";
  return s.str();
}

// a -j1(rev)- b -f1(fixed)- c -f2(fixed)- d -j2(rev, -y)- e -j3(prismatic)- f -f3(fixed)- g(tip)
TEST(UrdfChains, FixedJointsAreFoldedIntoTheNextMovingJoint) {
  const Eigen::Vector3d p1(0.1, 0.2, 0.3), r1(0.1, -0.2, 0.3), pf1(0.0, 0.05, 0.4), rf1(0.5, 0.0, -0.3),
      pf2(0.2, 0.0, 0.0), rf2(0.0, 1.2, 0.0), p2(0.0, 0.0, 0.1), r2(-0.4, 0.2, 0.1), p3(0.3, 0.0, 0.0),
      r3(0.0, 0.0, 0.7), pf3(0.01, 0.02, 0.15), rf3(0.3, 0.3, 0.3);
  const std::string xml =
      document(joint("j1", "revolute", "a", "b", origin(p1, r1) + "    <axis xyz=\"0 0 1\"/>\n" + kLimit) +
               joint("f1", "fixed", "b", "c", origin(pf1, rf1)) + joint("f2", "fixed", "c", "d", origin(pf2, rf2)) +
               joint("j2", "revolute", "d", "e", origin(p2, r2) + "    <axis xyz=\"0 -1 0\"/>\n" + kLimit) +
               joint("j3", "prismatic", "e", "f", origin(p3, r3) + "    <axis xyz=\"1 1 0\"/>\n" + kLimit) +
               joint("f3", "fixed", "f", "g", origin(pf3, rf3)));
  const model::Robot loaded = model::parse_urdf(xml, {"a", "g"}, kSource);
  ASSERT_EQ(loaded.dof(), 3);
  EXPECT_EQ(loaded.joint(1).name, "j2");
  EXPECT_EQ(loaded.joint(2).type, model::JointType::Prismatic);

  std::vector<model::Joint> joints(3);
  joints[0] = {"j1", model::JointType::Revolute, pose(p1, r1), Eigen::Vector3d::UnitZ()};
  joints[1] = {"j2", model::JointType::Revolute, pose(pf1, rf1) * pose(pf2, rf2) * pose(p2, r2),
               -Eigen::Vector3d::UnitY()};
  joints[2] = {"j3", model::JointType::Prismatic, pose(p3, r3), Eigen::Vector3d(1, 1, 0).normalized()};
  std::vector<model::LinkPlacement> links{{"a", 0, Eigen::Isometry3d::Identity()}, {"g", 3, pose(pf3, rf3)}};
  const model::Robot built("built", joints, links, loaded.limits());

  kinematics::Workspace ws_loaded(loaded), ws_built(built);
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = test::random_configuration(rng, loaded);
    kinematics::compute_forward(loaded, q, ws_loaded);
    kinematics::compute_forward(built, q, ws_built);
    for (int f = 0; f <= 3; ++f) {
      EXPECT_TRUE(ws_loaded.base_p_frame_m.col(f).isApprox(ws_built.base_p_frame_m.col(f), 1e-14) || f == 0);
      EXPECT_LT(
          (ws_loaded.base_R_frame[static_cast<std::size_t>(f)] - ws_built.base_R_frame[static_cast<std::size_t>(f)])
              .cwiseAbs()
              .maxCoeff(),
          1e-14);
    }
    const Eigen::Isometry3d tip_loaded = kinematics::point_pose(ws_loaded, test::tip_point(loaded));
    const Eigen::Isometry3d tip_built =
        kinematics::point_pose(ws_built, built.point_on_link("g", "g", Eigen::Vector3d::Zero()));
    EXPECT_LT((tip_loaded.matrix() - tip_built.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
  // The folded links are on the chain, at the frame of the preceding moving joint.
  const model::PointOnLink c = loaded.point_on_link("c", "c", Eigen::Vector3d::Zero());
  EXPECT_EQ(c.frame, 1);
  EXPECT_TRUE(c.offset_in_frame_m.isApprox(pf1, 1e-15));
  const model::PointOnLink d = loaded.point_on_link("d", "d", Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(d.frame, 1);
  EXPECT_TRUE(d.offset_in_frame_m.isApprox(pose(pf1, rf1) * pose(pf2, rf2) * Eigen::Vector3d(0, 0, 1), 1e-14));
  EXPECT_TRUE(d.frame_R_point.isApprox((pose(pf1, rf1) * pose(pf2, rf2)).linear(), 1e-14));
}

TEST(UrdfChains, ContinuousJointsAreUnbounded) {
  const std::string xml = document(joint("j1", "continuous", "a", "b") +
                                   joint("j2", "continuous", "b", "c", "    <limit effort=\"1\" velocity=\"3\"/>\n") +
                                   revolute("j3", "c", "d"));
  const model::Robot r = model::parse_urdf(xml, {"a", "d"}, kSource);
  ASSERT_EQ(r.dof(), 3);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(std::isinf(r.limits().position_lower[i]) && r.limits().position_lower[i] < 0);
    EXPECT_TRUE(std::isinf(r.limits().position_upper[i]) && r.limits().position_upper[i] > 0);
  }
  EXPECT_TRUE(std::isinf(r.limits().velocity_max[0]));  // no <limit>: no velocity bound
  EXPECT_EQ(r.limits().velocity_max[1], 3.0);
  EXPECT_EQ(r.limits().position_lower[2], -1.0);
  EXPECT_EQ(r.limits().position_upper[2], 1.0);
  EXPECT_EQ(r.limits().velocity_max[2], 2.0);
  EXPECT_EQ(r.joint(0).type, model::JointType::Revolute);
}

TEST(UrdfChains, PrismaticJointsTranslateAlongTheirAxis) {
  const std::string xml = document(
      joint("slide", "prismatic", "a", "b",
            "    <origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/>\n    <axis xyz=\"0 0 2\"/>\n" + kLimit) +
      joint("tool", "fixed", "b", "c", "    <origin xyz=\"0 0.5 0\"/>\n"));
  const model::Robot r = model::parse_urdf(xml, {}, kSource);  // single leaf: the tip is found
  EXPECT_EQ(r.tip_link(), "c");
  EXPECT_TRUE(r.joint(0).axis_in_joint.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_EQ(r.limits().position_upper[0], 1.0);
  kinematics::Workspace ws(r);
  Eigen::VectorXd q(1);
  q << 0.25;
  kinematics::compute_forward(r, q, ws);
  const auto tip = test::tip_point(r);
  // The tool's +y offset is -x in the base after the 90 degree yaw.
  EXPECT_TRUE(kinematics::point_position_m(ws, tip).isApprox(Eigen::Vector3d(0.5, 0.0, 0.25), 1e-15));
  kinematics::Matrix6X J(6, 1);
  kinematics::point_jacobian(r, ws, tip, J);
  EXPECT_TRUE(J.col(0).isApprox((Eigen::Matrix<double, 6, 1>() << 0, 0, 1, 0, 0, 0).finished()));
}

TEST(UrdfChains, BaseNeedNotBeTheRoot) {
  const std::string xml = document(revolute("j1", "a", "b") + revolute("j2", "b", "c") + revolute("j3", "c", "d"));
  const model::Robot r = model::parse_urdf(xml, {"b", "d"}, kSource);
  EXPECT_EQ(r.dof(), 2);
  EXPECT_EQ(r.base_link(), "b");
  EXPECT_EQ(r.joint(0).name, "j2");
  EXPECT_EQ(r.source(), kSource);
}

// right_hand is fixed to the wrist frame F_7 by 0.11355 m along z; thesis_end_effector 0.12245 m further.
TEST(UrdfChains, PointOnFixedChildLinkComposesItsTransform) {
  const model::Robot baxter = test::baxter_thesis();
  ASSERT_EQ(baxter.dof(), 7);
  const model::PointOnLink hand = baxter.point_on_link("hand", "right_hand", Eigen::Vector3d::Zero());
  EXPECT_EQ(hand.frame, 7);
  EXPECT_TRUE(hand.offset_in_frame_m.isApprox(Eigen::Vector3d(0, 0, 0.11355), 1e-15));
  const model::PointOnLink ahead = baxter.point_on_link("ahead", "right_hand", Eigen::Vector3d(0, 0, 0.12245));
  const model::PointOnLink tip = test::tip_point(baxter);
  EXPECT_EQ(tip.frame, 7);
  EXPECT_TRUE(tip.offset_in_frame_m.isApprox(Eigen::Vector3d(0, 0, 0.236), 1e-14));
  kinematics::Workspace ws(baxter);
  std::mt19937 rng(4);
  const Eigen::VectorXd q = test::random_configuration(rng, baxter);
  kinematics::compute_forward(baxter, q, ws);
  EXPECT_TRUE(kinematics::point_position_m(ws, ahead).isApprox(kinematics::point_position_m(ws, tip), 1e-14));
  // The mount link is fixed before the first moving joint: frame 0, rotated -0.7854 rad about z.
  const model::PointOnLink mount = baxter.point_on_link("mount", "right_arm_mount", Eigen::Vector3d::Zero());
  EXPECT_EQ(mount.frame, 0);
  EXPECT_TRUE(mount.offset_in_frame_m.isApprox(Eigen::Vector3d(0.024645, -0.219645, 0.118588), 1e-15));
  EXPECT_NEAR(std::atan2(mount.frame_R_point(1, 0), mount.frame_R_point(0, 0)), -0.7854, 1e-12);
  try {
    baxter.point_on_link("p", "left_hand", Eigen::Vector3d::Zero());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_hand"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("right_hand"), std::string::npos) << e.what();  // lists the chain's links
  }
}

}  // namespace
}  // namespace holotrack
