#include "holotrack_ros/named_joints.hpp"

#include <cmath>

namespace holotrack::ros_nodes {

const char* to_string(CopyResult result) {
  switch (result) {
    case CopyResult::Copied: return "copied";
    case CopyResult::MissingJoint: return "missing joint";
    case CopyResult::SizeMismatch: return "names and values differ in length";
    case CopyResult::NotFinite: return "value not finite";
  }
  return "?";
}

NamedJoints::NamedJoints(std::vector<std::string> joint_names)
    : names_(std::move(joint_names)),
      values_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names_.size()))),
      staged_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names_.size()))) {}

CopyResult NamedJoints::copy(const std::vector<std::string>& names, const std::vector<double>& values) noexcept {
  if (names.size() != values.size()) return CopyResult::SizeMismatch;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    std::size_t j = 0;
    while (j < names.size() && names[j] != names_[i]) ++j;
    if (j == names.size()) {
      missing_ = static_cast<int>(i);
      return CopyResult::MissingJoint;
    }
    if (!std::isfinite(values[j])) return CopyResult::NotFinite;
    staged_[static_cast<Eigen::Index>(i)] = values[j];
  }
  values_.swap(staged_);
  return CopyResult::Copied;
}

const std::string& NamedJoints::missing_joint() const {
  static const std::string none;
  return missing_ < 0 ? none : names_[static_cast<std::size_t>(missing_)];
}

}  // namespace holotrack::ros_nodes
