#pragma once
// What holotrack_ros did, one row per control period, sized once (columns: docs/ros.md). Rows past the
// capacity are counted, not stored. write_csv goes through a temporary file, so a log is whole or absent.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "holotrack/control/step_status.hpp"

namespace holotrack::ros_nodes {

class ControlLog {
 public:
  ControlLog(int capacity_rows, std::vector<std::string> joint_names);  // allocates
  // No allocation, no throw.
  void record(double t_s, double wall_s, double state_age_s, bool stopped, control::StepStatus status,
              const Eigen::Ref<const Eigen::VectorXd>& theta_rad, const Eigen::Ref<const Eigen::VectorXd>& u_radps,
              const Eigen::Vector3d& tip_error_m) noexcept;
  int rows() const { return rows_; }
  int dropped() const { return dropped_; }
  // Throws holotrack::Error naming the file when it cannot be written.
  void write_csv(const std::string& path) const;

 private:
  std::vector<std::string> joint_names_;
  Eigen::VectorXd t_s_, wall_s_, age_s_;
  std::vector<unsigned char> stopped_;
  std::vector<control::StepStatus> status_;
  Eigen::MatrixXd theta_, u_, e_;
  int rows_ = 0, dropped_ = 0;
};

}  // namespace holotrack::ros_nodes
