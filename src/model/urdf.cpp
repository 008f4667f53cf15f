#include "holotrack/model/urdf.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "holotrack/error.hpp"

namespace holotrack::model {
namespace {

// 1-based line of the element that declares name="..." (0 when not found).
int line_of_name(const std::string& xml, const std::string& name) {
  const auto pos = xml.find("name=\"" + name + "\"");
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
  return t;
}

bool is_finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

struct ChainWalker {
  const std::string& xml;
  const std::string& source;
  const urdf::ModelInterface& model;

  ErrorLocation at(const std::string& name) const { return {source, line_of_name(xml, name), name}; }

  std::string find_tip(const std::string& base) const {
    auto link = model.getLink(base);
    while (!link->child_links.empty()) {
      if (link->child_links.size() > 1) {
        std::string names;
        for (const auto& c : link->child_links) names += (names.empty() ? "" : ", ") + c->name;
        throw Error(at(link->name), "the tree branches here (children: " + names +
                                        "); name the chain's tip link explicitly");
      }
      link = link->child_links.front();
    }
    return link->name;
  }

  // Joints from base to tip, in chain order.
  std::vector<urdf::JointConstSharedPtr> joints_between(const std::string& base, const std::string& tip) const {
    std::vector<urdf::JointConstSharedPtr> path;
    auto link = model.getLink(tip);
    while (link && link->name != base) {
      if (!link->parent_joint)
        throw Error(at(tip), "tip link '" + tip + "' is not below base link '" + base + "'");
      path.push_back(link->parent_joint);
      link = model.getLink(link->parent_joint->parent_link_name);
    }
    std::reverse(path.begin(), path.end());
    return path;
  }
};

}  // namespace

Robot parse_urdf(const std::string& xml, const ChainSelection& chain, const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw Error({source_name, 0, ""}, "not a valid URDF document (urdfdom could not parse it)");
  ChainWalker walker{xml, source_name, *model};

  const std::string base = chain.base_link.empty() ? model->getRoot()->name : chain.base_link;
  if (!model->getLink(base)) throw Error({source_name, 0, "base_link"}, "no link named '" + base + "' in the URDF");
  const std::string tip = chain.tip_link.empty() ? walker.find_tip(base) : chain.tip_link;
  if (!model->getLink(tip)) throw Error({source_name, 0, "tip_link"}, "no link named '" + tip + "' in the URDF");

  std::vector<Joint> joints;
  std::vector<LinkPlacement> links{{base, 0, Eigen::Isometry3d::Identity()}};
  std::vector<double> lower, upper, velocity;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms since the last moving frame

  for (const auto& uj : walker.joints_between(base, tip)) {
    const Eigen::Isometry3d origin = to_isometry(uj->parent_to_joint_origin_transform);
    if (!is_finite(origin)) throw Error(walker.at(uj->name), "origin has a NaN or infinite value");
    pending = pending * origin;
    if (uj->type == urdf::Joint::FIXED) {
      links.push_back({uj->child_link_name, static_cast<int>(joints.size()), pending});
      continue;
    }
    Joint j;
    j.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: j.type = JointType::Revolute; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
      default:
        throw Error(walker.at(uj->name), "joint type not supported (expected revolute, continuous, prismatic or fixed)");
    }
    j.parent_T_joint = pending;
    j.axis_in_joint = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!j.axis_in_joint.allFinite() || j.axis_in_joint.norm() < 1e-12)
      throw Error(walker.at(uj->name), "axis must be finite and non-zero");
    const double inf = std::numeric_limits<double>::infinity();
    const bool bounded = uj->type != urdf::Joint::CONTINUOUS && uj->limits;
    lower.push_back(bounded ? uj->limits->lower : -inf);
    upper.push_back(bounded ? uj->limits->upper : inf);
    velocity.push_back(uj->limits && uj->limits->velocity > 0 ? uj->limits->velocity : inf);
    if (bounded && !(uj->limits->lower <= uj->limits->upper))
      throw Error(walker.at(uj->name), "limit lower > upper");
    joints.push_back(std::move(j));
    pending = Eigen::Isometry3d::Identity();
    links.push_back({uj->child_link_name, static_cast<int>(joints.size()), pending});
  }
  if (joints.empty())
    throw Error({source_name, 0, "chain"}, "no moving joint between '" + base + "' and '" + tip + "'");

  JointLimits limits;
  limits.position_lower = Eigen::Map<Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
  limits.position_upper = Eigen::Map<Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  limits.velocity_max = Eigen::Map<Eigen::VectorXd>(velocity.data(), static_cast<Eigen::Index>(velocity.size()));
  return Robot(model->getName(), std::move(joints), std::move(links), std::move(limits), source_name);
}

Robot load_urdf(const std::string& path, const ChainSelection& chain) {
  std::ifstream in(path);
  if (!in) throw Error({path, 0, ""}, "cannot open the URDF file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), chain, path);
}

}  // namespace holotrack::model
