#include "support/kdl_oracle.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "holotrack/kinematics/forward.hpp"

#ifdef HOLOTRACK_HAVE_KDL
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif

namespace holotrack::test {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string origin(const Eigen::Isometry3d& t) {
  return "<origin xyz=\"" + vec(t.translation()) + "\" rpy=\"" + vec(kinematics::rpy_from_rotation(t.linear())) +
         "\"/>";
}

void link(std::ostringstream& out, const std::string& name) { out << "  <link name=\"" << name << "\"/>\n"; }

void joint(std::ostringstream& out, const std::string& name, const std::string& type, const std::string& parent,
           const std::string& child, const Eigen::Isometry3d& t, const Eigen::Vector3d* axis,
           const std::string& limit) {
  out << "  <joint name=\"" << name << "\" type=\"" << type << "\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n    " << origin(t) << "\n";
  if (axis) out << "    <axis xyz=\"" << vec(*axis) << "\"/>\n";
  if (!limit.empty()) out << "    " << limit << "\n";
  out << "  </joint>\n";
}

std::string limit_element(double lo, double hi, double v) {
  return "<limit lower=\"" + num(lo) + "\" upper=\"" + num(hi) + "\" velocity=\"" + num(v) + "\" effort=\"10\"/>";
}

}  // namespace

std::string urdf_from_robot(const model::Robot& robot) {
  const int n = robot.dof();
  // The link that coincides with each moving frame (identity placement), or a generated one.
  std::vector<std::string> frame_link(static_cast<std::size_t>(n + 1));
  for (const auto& p : robot.links())
    if (frame_link[static_cast<std::size_t>(p.frame)].empty() && p.frame_T_link.matrix().isIdentity(0.0))
      frame_link[static_cast<std::size_t>(p.frame)] = p.link;
  for (int f = 0; f <= n; ++f)
    if (frame_link[static_cast<std::size_t>(f)].empty())
      frame_link[static_cast<std::size_t>(f)] = "frame_" + std::to_string(f);

  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << robot.name() << "\">\n";
  for (const auto& l : frame_link) link(out, l);
  for (const auto& p : robot.links())
    if (frame_link[static_cast<std::size_t>(p.frame)] != p.link) link(out, p.link);
  const auto& lim = robot.limits();
  for (int i = 0; i < n; ++i) {
    const auto& j = robot.joint(i);
    const bool rev = j.type == model::JointType::Revolute;
    const bool continuous = rev && std::isinf(lim.position_lower[i]) && std::isinf(lim.position_upper[i]);
    const std::string limit =
        continuous ? "" : limit_element(lim.position_lower[i], lim.position_upper[i], lim.velocity_max[i]);
    joint(out, j.name, continuous ? "continuous" : (rev ? "revolute" : "prismatic"),
          frame_link[static_cast<std::size_t>(i)], frame_link[static_cast<std::size_t>(i + 1)], j.parent_T_joint,
          &j.axis_in_joint, limit);
  }
  for (const auto& p : robot.links())
    if (frame_link[static_cast<std::size_t>(p.frame)] != p.link)
      joint(out, p.link + "_fixed", "fixed", frame_link[static_cast<std::size_t>(p.frame)], p.link, p.frame_T_link,
            nullptr, "");
  out << "</robot>\n";
  return out.str();
}

std::string random_chain_urdf(std::mt19937& rng, int n_moving) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> axis_kind(0, 6);  // +-x, +-y, +-z, arbitrary
  std::uniform_int_distribution<int> type_kind(0, 9);
  std::bernoulli_distribution add_fixed(0.3);
  auto random_pose = [&] {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    return t;
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"random_urdf_" << n_moving << "\">\n";
  std::string parent = "base";
  link(out, parent);
  int counter = 0;
  auto add_fixed_joint = [&] {
    const std::string child = "fixed_link_" + std::to_string(++counter);
    link(out, child);
    joint(out, "fixed_" + std::to_string(counter), "fixed", parent, child, random_pose(), nullptr, "");
    parent = child;
  };
  for (int i = 0; i < n_moving; ++i) {
    if (add_fixed(rng)) add_fixed_joint();
    const int kind = axis_kind(rng);
    Eigen::Vector3d axis = kind < 6 ? Eigen::Vector3d((kind % 2 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(kind / 2))
                                    : Eigen::Vector3d(u(rng), u(rng), u(rng));
    const int t = type_kind(rng);
    const std::string type = t < 6 ? "revolute" : (t < 8 ? "continuous" : "prismatic");
    const std::string limit = type == "revolute"    ? limit_element(-2.5, 2.5, 2.0)
                              : type == "prismatic" ? limit_element(-0.3, 0.3, 0.5)
                                                    : "";
    const std::string child = "link_" + std::to_string(i + 1);
    link(out, child);
    joint(out, "joint_" + std::to_string(i + 1), type, parent, child, random_pose(), &axis, limit);
    parent = child;
  }
  if (add_fixed(rng)) add_fixed_joint();
  link(out, "tip");
  joint(out, "tip_fixed", "fixed", parent, "tip", random_pose(), nullptr, "");
  out << "</robot>\n";
  return out.str();
}

Eigen::VectorXd random_configuration_finite(std::mt19937& rng, const model::Robot& robot) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    double lo = robot.limits().position_lower[i], hi = robot.limits().position_upper[i];
    if (!std::isfinite(lo)) lo = -std::numbers::pi;
    if (!std::isfinite(hi)) hi = std::numbers::pi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

#ifdef HOLOTRACK_HAVE_KDL
namespace {
KDL::Chain chain_of(const KDL::Tree& tree, const std::string& base, const std::string& tip) {
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain)) throw std::runtime_error("KDL: no chain " + base + " -> " + tip);
  return chain;
}
}  // namespace

KDL::Chain kdl_chain_from_string(const std::string& xml, const std::string& base, const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(xml, tree)) throw std::runtime_error("kdl_parser could not parse the URDF text");
  return chain_of(tree, base, tip);
}

KDL::Chain kdl_chain_from_file(const std::string& path, const std::string& base, const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(path, tree)) throw std::runtime_error("kdl_parser could not parse " + path);
  return chain_of(tree, base, tip);
}

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    t.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
  }
  return t;
}

kinematics::Matrix6X to_eigen(const KDL::Jacobian& j) { return j.data; }
#endif

}  // namespace holotrack::test
