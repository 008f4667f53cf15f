#include "holotrack_ros/controller_node.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <thread>

#include "holotrack/error.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::ros_nodes {

ControllerNode::ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : setup_(load_scenario_method(private_nh.param<std::string>("scenario", ""),
                                  private_nh.param<std::string>("method", ""),
                                  private_nh.param<std::string>("set", ""))),
      state_(setup_.problem.robot->joint_names()) {
  const task::TrackingProblem& problem = setup_.problem;
  const int n = problem.dof();
  controller_ = control::make_controller(problem, setup_.method);
  period_ = std::make_unique<ControlPeriod>(problem, *controller_, private_nh.param("watchdog_periods", 3.0));
  duration_s_ = private_nh.param("duration_s", setup_.scenario.duration_s);
  if (!(duration_s_ > 0.0) || !std::isfinite(duration_s_))
    throw Error({"", 0, "~duration_s"}, "expected a duration > 0 s, got " + std::to_string(duration_s_));
  wait_for_state_s_ = private_nh.param("wait_for_state_s", wait_for_state_s_);
  start_tolerance_rad_ = private_nh.param("start_tolerance_rad", start_tolerance_rad_);
  baxter_ = private_nh.param("baxter", baxter_);
  const int min_subscribers = private_nh.param("min_subscribers", 1);
  if (min_subscribers < 0)
    throw Error({"", 0, "~min_subscribers"}, "expected a count >= 0, got " + std::to_string(min_subscribers));
  min_subscribers_ = static_cast<unsigned>(min_subscribers);
  log_path_ = private_nh.param<std::string>("log", "");
  log_ = std::make_unique<ControlLog>(sim::row_count(duration_s_, problem.period_s) + 1, state_.joint_names());
  theta_ = Eigen::VectorXd::Zero(n);

  // Messages sized once; a period only overwrites their numbers.
  array_msg_.layout.dim.resize(1);
  array_msg_.layout.dim[0].label = "joint_velocity_radps";
  array_msg_.layout.dim[0].size = static_cast<unsigned>(n);
  array_msg_.layout.dim[0].stride = static_cast<unsigned>(n);
  array_msg_.data.assign(static_cast<std::size_t>(n), 0.0);
  baxter_msg_.mode = baxter_core_msgs::JointCommand::VELOCITY_MODE;
  baxter_msg_.names = state_.joint_names();
  baxter_msg_.command.assign(static_cast<std::size_t>(n), 0.0);

  const std::string state_topic = private_nh.param<std::string>("state_topic", "/robot/joint_states");
  array_pub_ = nh.advertise<std_msgs::Float64MultiArray>(
      private_nh.param<std::string>("array_topic", "/holotrack/joint_velocity_command"), 1);
  if (baxter_)
    baxter_pub_ = nh.advertise<baxter_core_msgs::JointCommand>(
        private_nh.param<std::string>("baxter_topic", "/robot/limb/right/joint_command"), 1);
  state_sub_ = nh.subscribe(state_topic, 1, &ControllerNode::on_state, this, ros::TransportHints().tcpNoDelay());
}

void ControllerNode::on_state(const sensor_msgs::JointState::ConstPtr& msg) {
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(state_mutex_);
  const CopyResult result = state_.copy(msg->name, msg->position);
  if (result == CopyResult::Copied) {
    state_time_ = now;
    ++states_received_;
  } else {
    ++states_rejected_;
    ROS_WARN_THROTTLE(5.0, "holotrack_ros: JointState ignored: %s%s%s", to_string(result),
                      result == CopyResult::MissingJoint ? " " : "", state_.missing_joint().c_str());
  }
}

bool ControllerNode::wait_for_first_state() {
  const Clock::time_point give_up =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_for_state_s_));
  while (ros::ok() && Clock::now() < give_up) {
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      // Start with a state and a listener for the commands (the first ones would be lost otherwise).
      if (states_received_ > 0) {
        theta_ = state_.values();
        if (command_publisher().getNumSubscribers() >= min_subscribers_) break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!ros::ok()) return false;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (states_received_ == 0) {
      std::cerr << "holotrack_ros: no JointState with the joints of " << setup_.scenario.source << " within "
                << wait_for_state_s_ << " s\n";
      return false;
    }
  }
  if (command_publisher().getNumSubscribers() < min_subscribers_)
    ROS_WARN("holotrack_ros: %u of %u subscribers to %s; starting anyway", command_publisher().getNumSubscribers(),
             min_subscribers_, command_publisher().getTopic().c_str());
  // The trajectory starts at FK(start_q): starting far from it would make the first command a jump.
  const double deviation = (theta_ - setup_.scenario.start_q).cwiseAbs().maxCoeff();
  if (!(deviation <= start_tolerance_rad_)) {
    std::cerr << "holotrack_ros: the arm is " << deviation << " rad from the scenario's start.q_rad (tolerance "
              << start_tolerance_rad_ << " rad, ~start_tolerance_rad); move it to the start configuration first\n";
    return false;
  }
  return true;
}

void ControllerNode::publish(const Eigen::VectorXd& u) {
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    array_msg_.data[static_cast<std::size_t>(i)] = u[i];
    baxter_msg_.command[static_cast<std::size_t>(i)] = u[i];
  }
  array_pub_.publish(array_msg_);
  if (baxter_) baxter_pub_.publish(baxter_msg_);
}

int ControllerNode::run() {
  ros::AsyncSpinner spinner(1);  // callbacks on their own thread; this one keeps the periods
  spinner.start();
  const double T = setup_.problem.period_s;
  std::cout << "holotrack_ros: " << setup_.scenario.name << " / " << setup_.method.label << " (" << controller_->name()
            << "), T = " << T << " s for " << duration_s_ << " s, watchdog " << period_->watchdog_s() << " s"
            << std::endl;
  if (!wait_for_first_state()) {
    publish(Eigen::VectorXd::Zero(setup_.problem.dof()));
    return ros::ok() ? 3 : 0;
  }

  const int rows = sim::row_count(duration_s_, T);
  const Clock::time_point t0 = Clock::now();
  period_->reset();
  long stops = 0;
  bool was_stopped = false;
  double max_error_m = 0.0;
  int row = 0;
  for (; row < rows && ros::ok(); ++row) {
    const Clock::time_point deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(row * T));
    std::this_thread::sleep_until(deadline);
    const Clock::time_point now = Clock::now();
    double age_s = std::numeric_limits<double>::infinity();
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      theta_ = state_.values();
      if (states_received_ > 0) age_s = std::chrono::duration<double>(now - state_time_).count();
    }
    const Eigen::VectorXd& u = period_->step(theta_, age_s, row * T);
    publish(u);
    const bool stopped = period_->stopped();
    if (stopped) {
      ++stops;
      if (!was_stopped)
        ROS_WARN("holotrack_ros: watchdog: no fresh JointState for %.3f s (> %.3f s), commanding zero velocity", age_s,
                 period_->watchdog_s());
    } else {
      if (was_stopped && row > 0) ROS_INFO("holotrack_ros: JointState back, control resumed");
      max_error_m = std::max(max_error_m, period_->tip_error_m().norm());
    }
    was_stopped = stopped;
    log_->record(row * T, std::chrono::duration<double>(now - t0).count(), age_s, stopped, period_->info().status,
                 theta_, u, period_->tip_error_m());
  }
  publish(Eigen::VectorXd::Zero(setup_.problem.dof()));  // the arm holds still after the run
  ros::WallDuration(0.05).sleep();                       // let the last command leave

  long received = 0, rejected = 0;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    received = states_received_;
    rejected = states_rejected_;
  }
  std::cout << "holotrack_ros: " << row << " periods, " << stops << " watchdog stops, max |p_d - FK(theta)| "
            << max_error_m * 1e3 << " mm, " << received << " JointStates used, " << rejected << " ignored" << std::endl;
  if (!log_path_.empty()) {
    log_->write_csv(log_path_);
    std::cout << "holotrack_ros: wrote " << log_path_ << std::endl;
  }
  spinner.stop();
  return 0;
}

}  // namespace holotrack::ros_nodes
