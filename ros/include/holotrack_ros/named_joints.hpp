#pragma once
// Values by joint name into a buffer sized once: a JointState's positions or a JointCommand's velocities
// arrive with their own list of names, in any order and with other joints among them (Baxter's
// /robot/joint_states carries the head, both arms and the torso). copy() picks the buffer's joints out.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace holotrack::ros_nodes {

enum class CopyResult { Copied, MissingJoint, SizeMismatch, NotFinite };
const char* to_string(CopyResult result);

class NamedJoints {
 public:
  explicit NamedJoints(std::vector<std::string> joint_names);  // allocates
  // Copies values[j] for every joint of the buffer from the entry j of names that has its name. On anything
  // but Copied the buffer is unchanged; missing_joint() names the first joint not found. No allocation.
  CopyResult copy(const std::vector<std::string>& names, const std::vector<double>& values) noexcept;

  const std::vector<std::string>& joint_names() const { return names_; }
  int size() const { return static_cast<int>(names_.size()); }
  const Eigen::VectorXd& values() const { return values_; }
  const std::string& missing_joint() const;

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd values_, staged_;
  int missing_ = -1;
};

}  // namespace holotrack::ros_nodes
