#pragma once
// holotrack_ros_plant: plays the arm of a scenario over ROS 1 from sim::make_plant (the scenario's plant:
// ideal, kinematic, or any other make_plant builds), so that holotrack_ros runs over real topics.
//   in:  baxter_core_msgs/JointCommand on ~command_topic (/robot/limb/right/joint_command), VELOCITY_MODE,
//        velocities by joint name; other modes are refused with a warning;
//   out: sensor_msgs/JointState (the plant's measured angles) on ~state_topic (/robot/joint_states).
// Steps on the steady clock every 1 / ~rate_hz (100 Hz, Baxter's joint_states rate), the latest command held;
// a command older than ~command_timeout_s (0.2 s, as Baxter's) counts as zero, as the robot would stop.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <baxter_core_msgs/JointCommand.h>

#include <chrono>
#include <memory>
#include <mutex>

#include "holotrack/sim/plant.hpp"
#include "holotrack_ros/named_joints.hpp"
#include "holotrack_ros/node_setup.hpp"

namespace holotrack::ros_nodes {

class PlantNode {
 public:
  PlantNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);  // throws holotrack::Error on bad parameters
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  void on_command(const baxter_core_msgs::JointCommand::ConstPtr& msg);
  void publish_state();

  ScenarioMethod setup_;
  std::unique_ptr<sim::Plant> plant_;
  double rate_hz_ = 100.0, command_timeout_s_ = 0.2;
  ros::Subscriber command_sub_;
  ros::Publisher state_pub_;
  sensor_msgs::JointState state_msg_;

  std::mutex command_mutex_;
  NamedJoints command_;  // written by the callback under command_mutex_
  Clock::time_point command_time_{};
  long commands_received_ = 0, commands_rejected_ = 0;
  Eigen::VectorXd u_;
};

}  // namespace holotrack::ros_nodes
