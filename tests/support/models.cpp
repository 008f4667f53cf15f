#include "support/models.hpp"

#include <cmath>
#include <cstdlib>

#include "holotrack/model/urdf.hpp"

namespace holotrack::test {

std::string model_path(const std::string& relative) {
  return std::string(HOLOTRACK_SOURCE_DIR) + "/models/" + relative;
}

model::Robot baxter_thesis() {
  return model::load_urdf(model_path("baxter/baxter_right_arm_thesis.urdf"), {"base", "thesis_end_effector"});
}

model::Robot baxter_official() {
  return model::load_urdf(model_path("baxter/baxter_right_arm.urdf"), {"base", "right_hand"});
}

model::PointOnLink tip_point(const model::Robot& robot) {
  return robot.point_on_link("tip", robot.tip_link(), Eigen::Vector3d::Zero());
}

model::Robot random_chain(std::mt19937& rng, int n, double prismatic_probability) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 3);
  std::bernoulli_distribution prismatic(prismatic_probability);
  std::vector<model::Joint> joints;
  std::vector<model::LinkPlacement> links{{"link0", 0, Eigen::Isometry3d::Identity()}};
  model::JointLimits limits{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    model::Joint j;
    j.name = "j" + std::to_string(i + 1);
    j.type = prismatic(rng) ? model::JointType::Prismatic : model::JointType::Revolute;
    j.parent_T_joint.translation() = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    j.parent_T_joint.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const int kind = pick(rng);
    j.axis_in_joint = kind < 3 ? Eigen::Vector3d::Unit(kind) : Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    joints.push_back(j);
    links.push_back({"link" + std::to_string(i + 1), i + 1, Eigen::Isometry3d::Identity()});
    const bool rev = j.type == model::JointType::Revolute;
    limits.position_lower[i] = rev ? -2.5 : -0.3;
    limits.position_upper[i] = rev ? 2.5 : 0.3;
    limits.velocity_max[i] = rev ? 2.0 : 0.5;
  }
  // A tool offset on the last link, so the tip is not on the last axis.
  links.push_back({"tool", n, Eigen::Isometry3d(Eigen::Translation3d(0.1 * u(rng), 0.1 * u(rng), 0.15))});
  return model::Robot("random" + std::to_string(n), joints, links, limits, "random chain");
}

Eigen::VectorXd random_configuration(std::mt19937& rng, const model::Robot& robot) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    std::uniform_real_distribution<double> u(robot.limits().position_lower[i], robot.limits().position_upper[i]);
    q[i] = u(rng);
  }
  return q;
}

int scaled_count(int base) {
  const char* scale = std::getenv("HOLOTRACK_TEST_SCALE");
  const double s = scale ? std::atof(scale) : 1.0;
  return std::max(1, static_cast<int>(std::lround(base * (s > 0 ? s : 1.0))));
}

}  // namespace holotrack::test
