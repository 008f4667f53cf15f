#pragma once
// holotrack_ros: one method of a scenario driving an arm over ROS 1 (docs/ros.md).
//   in:  sensor_msgs/JointState on ~state_topic (/robot/joint_states), copied by joint name into a buffer;
//   out: std_msgs/Float64MultiArray of joint velocities (rad/s, model joint order) on ~array_topic and, with
//        ~baxter, baxter_core_msgs/JointCommand (VELOCITY_MODE, the model's joint names) on ~baxter_topic
//        (/robot/limb/right/joint_command), every period T of the method.
// Periods run on the steady clock at absolute deadlines t0 + k T, t0 the first state's arrival, for
// ~duration_s; then (or on shutdown) one zero command, the log, a summary on stdout.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <baxter_core_msgs/JointCommand.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "holotrack_ros/control_log.hpp"
#include "holotrack_ros/control_period.hpp"
#include "holotrack_ros/named_joints.hpp"
#include "holotrack_ros/node_setup.hpp"

namespace holotrack::ros_nodes {

class ControllerNode {
 public:
  // Reads the private parameters of `private_nh` (docs/ros.md); throws holotrack::Error on bad ones.
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  // Runs until the duration is over or ROS shuts down; returns the exit code.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  void on_state(const sensor_msgs::JointState::ConstPtr& msg);
  bool wait_for_first_state();
  void publish(const Eigen::VectorXd& u);
  ros::Publisher& command_publisher() { return baxter_ ? baxter_pub_ : array_pub_; }

  ScenarioMethod setup_;
  std::unique_ptr<control::Controller> controller_;
  std::unique_ptr<ControlPeriod> period_;
  std::unique_ptr<ControlLog> log_;
  std::string log_path_;
  double duration_s_ = 0.0, wait_for_state_s_ = 30.0, start_tolerance_rad_ = 0.05;
  bool baxter_ = true;
  unsigned min_subscribers_ = 1;  // on the command topic before the first period

  ros::Subscriber state_sub_;
  ros::Publisher array_pub_, baxter_pub_;
  std_msgs::Float64MultiArray array_msg_;
  baxter_core_msgs::JointCommand baxter_msg_;

  std::mutex state_mutex_;
  NamedJoints state_;  // written by the callback under state_mutex_
  Clock::time_point state_time_{};
  long states_received_ = 0, states_rejected_ = 0;
  Eigen::VectorXd theta_;  // the control thread's copy
};

}  // namespace holotrack::ros_nodes
