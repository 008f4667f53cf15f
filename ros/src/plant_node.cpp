#include "holotrack_ros/plant_node.hpp"

#include <cmath>
#include <iostream>
#include <thread>

#include "holotrack/error.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::ros_nodes {

PlantNode::PlantNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : setup_(load_scenario_method(private_nh.param<std::string>("scenario", ""),
                                  private_nh.param<std::string>("method", ""),
                                  private_nh.param<std::string>("set", ""))),
      command_(setup_.problem.robot->joint_names()) {
  rate_hz_ = private_nh.param("rate_hz", rate_hz_);
  if (!(rate_hz_ > 0.0) || !std::isfinite(rate_hz_))
    throw Error({"", 0, "~rate_hz"}, "expected a rate > 0 Hz, got " + std::to_string(rate_hz_));
  command_timeout_s_ = private_nh.param("command_timeout_s", command_timeout_s_);
  const model::Robot& robot = *setup_.problem.robot;
  plant_ = sim::make_plant(setup_.scenario.plant, robot, 1.0 / rate_hz_);
  plant_->reset(setup_.scenario.start_q);
  u_ = Eigen::VectorXd::Zero(robot.dof());
  state_msg_.name = command_.joint_names();
  state_msg_.position.assign(static_cast<std::size_t>(robot.dof()), 0.0);

  state_pub_ =
      nh.advertise<sensor_msgs::JointState>(private_nh.param<std::string>("state_topic", "/robot/joint_states"), 1);
  command_sub_ = nh.subscribe(private_nh.param<std::string>("command_topic", "/robot/limb/right/joint_command"), 1,
                              &PlantNode::on_command, this, ros::TransportHints().tcpNoDelay());
}

void PlantNode::on_command(const baxter_core_msgs::JointCommand::ConstPtr& msg) {
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (msg->mode != baxter_core_msgs::JointCommand::VELOCITY_MODE) {
    ++commands_rejected_;
    ROS_WARN_THROTTLE(5.0, "holotrack_ros_plant: JointCommand mode %d refused, only VELOCITY_MODE (%d) is played",
                      msg->mode, baxter_core_msgs::JointCommand::VELOCITY_MODE);
    return;
  }
  const CopyResult result = command_.copy(msg->names, msg->command);
  if (result != CopyResult::Copied) {
    ++commands_rejected_;
    ROS_WARN_THROTTLE(5.0, "holotrack_ros_plant: JointCommand ignored: %s %s", to_string(result),
                      command_.missing_joint().c_str());
    return;
  }
  command_time_ = now;
  ++commands_received_;
}

void PlantNode::publish_state() {
  const Eigen::VectorXd& theta = plant_->measured_theta();
  for (Eigen::Index i = 0; i < theta.size(); ++i) state_msg_.position[static_cast<std::size_t>(i)] = theta[i];
  state_msg_.header.stamp = ros::Time::now();
  ++state_msg_.header.seq;
  state_pub_.publish(state_msg_);
}

int PlantNode::run() {
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const double dt = 1.0 / rate_hz_;
  std::cout << "holotrack_ros_plant: " << setup_.scenario.name << ", " << plant_->name() << " plant at " << rate_hz_
            << " Hz, from start.q_rad" << std::endl;
  const Clock::time_point t0 = Clock::now();
  publish_state();
  long steps = 0;
  while (ros::ok()) {
    ++steps;
    std::this_thread::sleep_until(
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(steps * dt)));
    const Clock::time_point now = Clock::now();
    {
      std::lock_guard<std::mutex> lock(command_mutex_);
      const bool fresh =
          commands_received_ > 0 && std::chrono::duration<double>(now - command_time_).count() <= command_timeout_s_;
      if (fresh)
        u_ = command_.values();
      else
        u_.setZero();
    }
    plant_->apply(u_, dt);
    publish_state();
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(command_mutex_);
  std::cout << "holotrack_ros_plant: " << steps << " steps, " << commands_received_ << " commands played, "
            << commands_rejected_ << " refused" << std::endl;
  return 0;
}

}  // namespace holotrack::ros_nodes
