// Forward kinematics and Jacobians against KDL (orocos-kdl + kdl_parser), an independent implementation,
// loading the SAME URDF text: both models/baxter files, random synthetic chains written as URDF, and the
// official Baxter description (checks that models/baxter/baxter_right_arm.urdf was transcribed correctly).
//
// Tolerance 1e-12 absolute: FK and the geometric Jacobian are exact closed forms (products of rotations and
// translations, cross products), evaluated in double by both libraries from the same parsed numbers. The only
// differences are the order of round-off: ~n * eps * reach, i.e. ~1e-14 for Baxter and ~1e-13 for 50 joints.
#ifdef HOLOTRACK_HAVE_KDL

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarray.hpp>
#include <random>
#include <sstream>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/model/urdf.hpp"
#include "support/kdl_oracle.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

constexpr double kTol = 1e-12;

struct Worst {
  double position = 0.0, rotation = 0.0, jacobian = 0.0;
  long cases = 0;
  void print(const std::string& what) const {
    std::cout << "[ max err  ] " << what << ": " << cases << " cases, |dp| " << position << " m, |dR| " << rotation
              << ", |dJ| " << jacobian << "\n";
  }
};

// Compares every link of the chain (segment by segment) and the tip Jacobian of the chain at q.
void compare_with_kdl(const model::Robot& robot, const KDL::Chain& chain, const Eigen::VectorXd& q, Worst& worst,
                      const std::string& label) {
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), robot.dof()) << label;
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, q, ws);
  KDL::JntArray kq(static_cast<unsigned>(robot.dof()));
  kq.data = q;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);

  // Every link placement of our chain against KDL's segment of the same (child link) name.
  int compared = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const std::string& link = chain.getSegment(s).getName();
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(kq, f, static_cast<int>(s + 1)), 0) << label;
    const Eigen::Isometry3d theirs = test::to_eigen(f);
    const Eigen::Isometry3d ours = kinematics::point_pose(ws, robot.point_on_link(link, link, Eigen::Vector3d::Zero()));
    const double dp = (ours.translation() - theirs.translation()).cwiseAbs().maxCoeff();
    const double dr = (ours.linear() - theirs.linear()).cwiseAbs().maxCoeff();
    worst.position = std::max(worst.position, dp);
    worst.rotation = std::max(worst.rotation, dr);
    ASSERT_LE(dp, kTol) << label << " link " << link;
    ASSERT_LE(dr, kTol) << label << " link " << link;
    ++compared;
  }
  ASSERT_EQ(compared + 1, static_cast<int>(robot.links().size())) << label;  // + the base link

  // Tip Jacobian: KDL's reference point is the tip (end of the last segment), in the base frame, [v; omega].
  KDL::Jacobian kj(chain.getNrOfJoints());
  ASSERT_GE(jac_solver.JntToJac(kq, kj), 0) << label;
  kinematics::Matrix6X ours(6, robot.dof());
  kinematics::point_jacobian(robot, ws, test::tip_point(robot), ours);
  const double dj = (ours - test::to_eigen(kj)).cwiseAbs().maxCoeff();
  worst.jacobian = std::max(worst.jacobian, dj);
  ASSERT_LE(dj, kTol) << label << "\nours:\n" << ours << "\nKDL:\n" << test::to_eigen(kj);
  ++worst.cases;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void check_baxter_file(const std::string& file, const std::string& tip, unsigned seed) {
  const std::string path = test::model_path("baxter/" + file);
  const model::Robot robot = model::load_urdf(path, {"base", tip});
  const KDL::Chain from_file = test::kdl_chain_from_file(path, "base", tip);
  const KDL::Chain from_string = test::kdl_chain_from_string(read(path), "base", tip);
  std::mt19937 rng(seed);
  Worst worst;
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::VectorXd q = test::random_configuration(rng, robot);
    compare_with_kdl(robot, k % 2 ? from_file : from_string, q, worst, file + " #" + std::to_string(k));
    if (::testing::Test::HasFatalFailure()) return;
  }
  worst.print(file + " base -> " + tip);
}

TEST(KdlOracle, BaxterThesisModel) { check_baxter_file("baxter_right_arm_thesis.urdf", "thesis_end_effector", 11); }
TEST(KdlOracle, BaxterThesisModelToRightHand) { check_baxter_file("baxter_right_arm_thesis.urdf", "right_hand", 12); }
TEST(KdlOracle, BaxterOfficialLimitsModel) { check_baxter_file("baxter_right_arm.urdf", "right_hand", 13); }

// test::random_chain chains (canonical and arbitrary unit axes, prismatic joints, a tool offset) as URDF text.
TEST(KdlOracle, RandomChainsWrittenAsUrdf) {
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> size(3, 50);
  Worst worst;
  for (int c = 0; c < test::scaled_count(100); ++c) {
    const model::Robot source = test::random_chain(rng, size(rng));
    const std::string xml = test::urdf_from_robot(source);
    const model::Robot robot = model::parse_urdf(xml, {source.base_link(), source.tip_link()}, "random.urdf");
    const KDL::Chain chain = test::kdl_chain_from_string(xml, source.base_link(), source.tip_link());
    for (int k = 0; k < 10; ++k) {
      compare_with_kdl(robot, chain, test::random_configuration(rng, robot), worst,
                       source.name() + " #" + std::to_string(c));
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  worst.print("test::random_chain as URDF (3-50 joints)");
}

// Random URDF text: fixed joints interleaved, continuous joints, +-x/y/z and arbitrary non-unit axes.
TEST(KdlOracle, RandomUrdfTextWithFixedAndContinuousJoints) {
  std::mt19937 rng(22);
  std::uniform_int_distribution<int> size(1, 50);
  Worst worst;
  for (int c = 0; c < test::scaled_count(100); ++c) {
    const std::string xml = test::random_chain_urdf(rng, size(rng));
    const model::Robot robot = model::parse_urdf(xml, {"base", "tip"}, "random_text.urdf");
    const KDL::Chain chain = test::kdl_chain_from_string(xml, "base", "tip");
    for (int k = 0; k < 10; ++k) {
      compare_with_kdl(robot, chain, test::random_configuration_finite(rng, robot), worst,
                       robot.name() + " #" + std::to_string(c));
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  worst.print("random URDF text (1-50 moving joints, fixed, continuous)");
}

// The official description (baxter_common) with KDL, torso -> right_hand, against the project's file
// base -> right_hand (base -> torso is the identity in both).
TEST(KdlOracle, ProjectBaxterModelMatchesOfficialDescription) {
  const std::string official = std::string(HOLOTRACK_REFERENCE_DIR) + "/baxter.urdf";
  if (!std::filesystem::exists(official)) GTEST_SKIP() << "no reference description at " << official;
  const KDL::Chain chain = test::kdl_chain_from_file(official, "torso", "right_hand");
  const model::Robot robot = test::baxter_official();
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), robot.dof());
  for (unsigned s = 0, i = 0; s < chain.getNrOfSegments(); ++s) {
    if (chain.getSegment(s).getJoint().getType() != KDL::Joint::None) {
      EXPECT_EQ(chain.getSegment(s).getJoint().getName(), robot.joint(static_cast<int>(i++)).name);
    }
  }

  // Our loader on the official (branching, 1,500-line) file gives the same chain, limits included.
  const model::Robot reference = model::load_urdf(official, {"torso", "right_hand"});
  ASSERT_EQ(reference.dof(), robot.dof());
  EXPECT_TRUE(reference.limits().position_lower.isApprox(robot.limits().position_lower, 1e-15));
  EXPECT_TRUE(reference.limits().position_upper.isApprox(robot.limits().position_upper, 1e-15));
  EXPECT_TRUE(reference.limits().velocity_max.isApprox(robot.limits().velocity_max, 1e-15));

  std::mt19937 rng(31);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X ours(6, robot.dof());
  KDL::JntArray kq(static_cast<unsigned>(robot.dof()));
  KDL::Jacobian kj(static_cast<unsigned>(robot.dof()));
  double dp_max = 0.0, dj_max = 0.0;
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::VectorXd q = test::random_configuration(rng, robot);
    kinematics::compute_forward(robot, q, ws);
    const auto tip = test::tip_point(robot);
    kinematics::point_jacobian(robot, ws, tip, ours);
    kq.data = q;
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(kq, f), 0);
    ASSERT_GE(jac_solver.JntToJac(kq, kj), 0);
    const Eigen::Isometry3d theirs = test::to_eigen(f), mine = kinematics::point_pose(ws, tip);
    const double dp = std::max((mine.translation() - theirs.translation()).cwiseAbs().maxCoeff(),
                               (mine.linear() - theirs.linear()).cwiseAbs().maxCoeff());
    const double dj = (ours - test::to_eigen(kj)).cwiseAbs().maxCoeff();
    dp_max = std::max(dp_max, dp);
    dj_max = std::max(dj_max, dj);
    ASSERT_LE(dp, kTol) << "q = " << q.transpose();
    ASSERT_LE(dj, kTol) << "q = " << q.transpose();
  }
  std::cout << "[ max err  ] official baxter.urdf torso -> right_hand vs models/baxter/baxter_right_arm.urdf: pose "
            << dp_max << ", Jacobian " << dj_max << "\n";
}

}  // namespace
}  // namespace holotrack

#endif  // HOLOTRACK_HAVE_KDL
