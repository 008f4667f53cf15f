#pragma once
// An immutable serial chain F_0 (base) -> F_1 ... F_n, one frame per moving joint (thesis 2.1.7).
// F_i is the frame of the child link of joint i; fixed joints are folded into the next transform.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace holotrack::model {

enum class JointType { Revolute, Prismatic };
const char* to_string(JointType type);

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  Eigen::Isometry3d parent_T_joint = Eigen::Isometry3d::Identity();  // F_{i-1} -> F_i at q_i = 0
  Eigen::Vector3d axis_in_joint = Eigen::Vector3d::UnitZ();          // unit axis, in F_i
};

// Position limits in rad (revolute) or m (prismatic); velocity limits symmetric, rad/s or m/s.
struct JointLimits {
  Eigen::VectorXd position_lower;
  Eigen::VectorXd position_upper;
  Eigen::VectorXd velocity_max;
};

// A point rigidly attached to frame F_frame (0 = base), with its own orientation.
// Velocities of the point are expressed in the point frame when a name says "body".
struct PointOnLink {
  std::string name;
  int frame = 0;
  Eigen::Vector3d offset_in_frame_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame_R_point = Eigen::Matrix3d::Identity();
};

// Where a link of the chain sits: the moving frame it is fixed to, and the fixed transform.
struct LinkPlacement {
  std::string link;
  int frame = 0;
  Eigen::Isometry3d frame_T_link = Eigen::Isometry3d::Identity();
};

class Robot {
 public:
  Robot(std::string name, std::vector<Joint> joints, std::vector<LinkPlacement> links, JointLimits limits,
        std::string source = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  std::vector<std::string> joint_names() const;  // in chain order (allocates)
  const JointLimits& limits() const { return limits_; }
  const std::vector<LinkPlacement>& links() const { return links_; }
  const std::string& base_link() const { return links_.front().link; }
  const std::string& tip_link() const { return links_.back().link; }

  // The same chain with other limits (sizes and lower <= upper are checked; throws holotrack::Error).
  Robot with_limits(JointLimits limits) const;

  // "link '<link>' is not on the chain (links: ...)" when it is not; nullopt when it is.
  std::optional<std::string> link_problem(const std::string& link) const;
  // A point on a named link of the chain, offset and orientation given in that link's frame.
  // Throws holotrack::Error (key point_name) with link_problem()'s text when the link is not on the chain.
  PointOnLink point_on_link(const std::string& point_name, const std::string& link,
                            const Eigen::Vector3d& offset_in_link_m,
                            const Eigen::Matrix3d& link_R_point = Eigen::Matrix3d::Identity()) const;
  // The point on frame F_frame directly (frame 0..dof()).
  PointOnLink point_on_frame(const std::string& point_name, int frame, const Eigen::Vector3d& offset_in_frame_m) const;
  // Index of joint by name, -1 if absent.
  int joint_index(const std::string& joint_name) const;

 private:
  std::string name_;
  std::vector<Joint> joints_;
  std::vector<LinkPlacement> links_;
  JointLimits limits_;
  std::string source_;
};

// The first limit rule broken, rule by rule over the joints: one value per joint in each vector (Sizes), velocity > 0
// (Velocity), lower <= upper (Order); with the 0-based joint it is about (-1: the sizes); nullopt when they hold.
// The scenario reader places a Velocity problem at the velocity item and an Order problem at the position item.
struct LimitsProblem {
  enum class Rule { Sizes, Velocity, Order };
  Rule rule = Rule::Sizes;
  int joint = -1;
  std::string message;
};
std::optional<LimitsProblem> limits_problem(const JointLimits& limits, int dof);
// Throws holotrack::Error (source, key "limits" or "limits[<joint, 1-based>]") for limits_problem().
void validate_limits(const JointLimits& limits, int dof, const std::string& source);

}  // namespace holotrack::model
