#include "holotrack/model/robot.hpp"

#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/number_text.hpp"

namespace holotrack::model {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
  }
  return "unknown";
}

std::optional<LimitsProblem> limits_problem(const JointLimits& limits, int dof) {
  using Rule = LimitsProblem::Rule;
  const auto n = static_cast<Eigen::Index>(dof);
  if (limits.position_lower.size() != n || limits.position_upper.size() != n || limits.velocity_max.size() != n)
    return LimitsProblem{Rule::Sizes, -1, "expected " + std::to_string(dof) + " values per limit vector"};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v = limits.velocity_max[i];
    if (std::isnan(v) || !(v > 0.0))
      return LimitsProblem{Rule::Velocity, static_cast<int>(i),
                           "expected a velocity limit > 0, got " + format_number(v)};
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = limits.position_lower[i], hi = limits.position_upper[i];
    if (std::isnan(lo) || std::isnan(hi) || !(lo <= hi))
      return LimitsProblem{Rule::Order, static_cast<int>(i),
                           "expected lower <= upper, got " + format_number(lo) + " > " + format_number(hi)};
  }
  return std::nullopt;
}

void validate_limits(const JointLimits& limits, int dof, const std::string& source) {
  if (const auto bad = limits_problem(limits, dof))
    throw Error({source, 0, bad->joint < 0 ? "limits" : "limits[" + std::to_string(bad->joint + 1) + "]"},
                bad->message);
}

Robot::Robot(std::string name, std::vector<Joint> joints, std::vector<LinkPlacement> links, JointLimits limits,
             std::string source)
    : name_(std::move(name)),
      joints_(std::move(joints)),
      links_(std::move(links)),
      limits_(std::move(limits)),
      source_(std::move(source)) {
  if (joints_.empty()) throw Error({source_, 0, "chain"}, "expected at least one moving joint, got none");
  if (links_.empty()) throw Error({source_, 0, "chain"}, "expected the chain's links");
  for (auto& j : joints_) {
    const double norm = j.axis_in_joint.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm))
      throw Error({source_, 0, j.name}, "expected a non-zero finite joint axis");
    j.axis_in_joint /= norm;
  }
  validate_limits(limits_, dof(), source_);
}

Robot Robot::with_limits(JointLimits limits) const {
  validate_limits(limits, dof(), source_);
  Robot copy = *this;
  copy.limits_ = std::move(limits);
  return copy;
}

PointOnLink Robot::point_on_link(const std::string& point_name, const std::string& link,
                                 const Eigen::Vector3d& offset_in_link_m, const Eigen::Matrix3d& link_R_point) const {
  for (const auto& placement : links_) {
    if (placement.link != link) continue;
    PointOnLink p;
    p.name = point_name;
    p.frame = placement.frame;
    p.offset_in_frame_m = placement.frame_T_link * offset_in_link_m;
    p.frame_R_point = placement.frame_T_link.linear() * link_R_point;
    return p;
  }
  throw Error({source_, 0, point_name}, *link_problem(link));
}

std::optional<std::string> Robot::link_problem(const std::string& link) const {
  std::string known;
  for (const auto& placement : links_) {
    if (placement.link == link) return std::nullopt;
    known += (known.empty() ? "" : ", ") + placement.link;
  }
  return "link '" + link + "' is not on the chain (links: " + known + ")";
}

PointOnLink Robot::point_on_frame(const std::string& point_name, int frame,
                                  const Eigen::Vector3d& offset_in_frame_m) const {
  if (frame < 0 || frame > dof())
    throw Error({source_, 0, point_name},
                "expected a frame 0.." + std::to_string(dof()) + ", got " + std::to_string(frame));
  PointOnLink p;
  p.name = point_name;
  p.frame = frame;
  p.offset_in_frame_m = offset_in_frame_m;
  return p;
}

int Robot::joint_index(const std::string& joint_name) const {
  for (int i = 0; i < dof(); ++i)
    if (joints_[static_cast<std::size_t>(i)].name == joint_name) return i;
  return -1;
}

std::vector<std::string> Robot::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

}  // namespace holotrack::model
