// The whole loop over real ROS topics: a master on 127.0.0.1 (a free port), holotrack_ros_plant playing the
// scenario's arm, holotrack_ros driving it, this test as a third node listening to the commands (or playing
// a robot that goes silent, for the watchdog). Checked against things the nodes do not compute:
//  * tracking: max |p_d(t_k) - FK(theta_k)| over the run, recomputed here from the logged angles, against the
//    same scenario's offline closed loop (sim::run) of the same length, as the bound;
//  * rate: the node's own stamps (the log's wall_s, taken as each period starts) against the deadlines k T, so that
//    a listener starved by the machine's load cannot fail it;
//  * messages: JointCommand mode, names, limits, each one a log row in order; the Float64MultiArray twin; the final
//    zero command;
//  * the plant node: closed-form motion of the ideal plant under velocity commands, other modes refused;
//  * shutdown: every process ends with exit code 0 on its own or on SIGINT.
#include <baxter_core_msgs/JointCommand.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/sim/run.hpp"
#include "holotrack_ros/node_setup.hpp"
#include "ros_processes.hpp"

namespace holotrack::test {
namespace {

const std::string kScenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";
std::string g_dir;  // this run's folder: logs of every process

using Clock = std::chrono::steady_clock;
const Clock::time_point g_epoch = Clock::now();
double now_s() { return std::chrono::duration<double>(Clock::now() - g_epoch).count(); }

// What this node hears on the two command topics.
class CommandListener {
 public:
  explicit CommandListener(ros::NodeHandle& nh) {
    baxter_sub_ = nh.subscribe("/robot/limb/right/joint_command", 1000, &CommandListener::on_baxter, this,
                               ros::TransportHints().tcpNoDelay());
    array_sub_ = nh.subscribe("/holotrack/joint_velocity_command", 1000, &CommandListener::on_array, this,
                              ros::TransportHints().tcpNoDelay());
  }
  struct Heard {
    std::vector<double> time_s;
    std::vector<baxter_core_msgs::JointCommand> baxter;
    std::vector<std::vector<double>> array;
  };
  Heard heard() {
    std::lock_guard<std::mutex> lock(mutex_);
    return heard_;
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return heard_.baxter.size();
  }

 private:
  void on_baxter(const baxter_core_msgs::JointCommand::ConstPtr& msg) {
    const double t = now_s();
    std::lock_guard<std::mutex> lock(mutex_);
    heard_.time_s.push_back(t);
    heard_.baxter.push_back(*msg);
  }
  void on_array(const std_msgs::Float64MultiArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    heard_.array.push_back(msg->data);
  }
  std::mutex mutex_;
  Heard heard_;
  ros::Subscriber baxter_sub_, array_sub_;
};

struct LogRow {
  double t_s = 0, wall_s = 0, state_age_s = 0;
  bool stopped = false;
  std::string status;
  Eigen::VectorXd theta, u;
  Eigen::Vector3d e;
};

std::vector<LogRow> read_log(const std::string& path, int n) {
  std::ifstream in(path);
  std::vector<LogRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (static_cast<int>(c.size()) != 5 + 2 * n + 3) throw std::runtime_error(path + ": bad row: " + line);
    LogRow r;
    r.t_s = std::stod(c[0]);
    r.wall_s = std::stod(c[1]);
    r.state_age_s = std::stod(c[2]);
    r.stopped = c[3] == "1";
    r.status = c[4];
    r.theta.resize(n);
    r.u.resize(n);
    for (int i = 0; i < n; ++i) r.theta[i] = std::stod(c[static_cast<std::size_t>(5 + i)]);
    for (int i = 0; i < n; ++i) r.u[i] = std::stod(c[static_cast<std::size_t>(5 + n + i)]);
    for (int i = 0; i < 3; ++i) r.e[i] = std::stod(c[static_cast<std::size_t>(5 + 2 * n + i)]);
    rows.push_back(r);
  }
  return rows;
}

// max_k |p_d(t_k) - FK(theta_meas_k)| of the offline closed loop: the error as the controller sees it, like the
// node's (the plant's +-5 mm accuracy offset is invisible to both).
double offline_seen_error_m(const std::string& scenario, const std::string& method, double duration_s,
                            double latency_s) {
  std::ostringstream set;
  set << "task.duration_s=" << duration_s << ";plant.latency_s=" << latency_s;
  const ros_nodes::ScenarioMethod s = ros_nodes::load_scenario_method(scenario, method, set.str());
  const sim::Log log = sim::run(s.scenario, s.method, sim::default_controller_factory());
  return (log.pd_m - log.pm_m).colwise().norm().maxCoeff();
}

struct LoopCase {
  std::string scenario;  // examples/thesis/<scenario>.yaml
  std::string method;
  int watchdog_periods;  // k T must cover the jitter of a 100 Hz JointState stream on a loaded machine
};

// The log row of each command in `commands` but the last (the final zero): rows matched in order, exactly.
std::vector<int> match_rows(const std::vector<std::vector<double>>& commands, const std::vector<LogRow>& rows, int n) {
  std::vector<int> row_of;
  int row = 0;
  const int count = static_cast<int>(rows.size());
  for (std::size_t k = 0; k + 1 < commands.size(); ++k) {
    if (static_cast<int>(commands[k].size()) != n) {
      ADD_FAILURE() << "command " << k << " has " << commands[k].size() << " values";
      return {};
    }
    const Eigen::Map<const Eigen::VectorXd> u(commands[k].data(), n);
    while (row < count && !(u == rows[static_cast<std::size_t>(row)].u)) ++row;
    if (row == count) {
      ADD_FAILURE() << "command " << k << " is none of the log's rows (in order)";
      return {};
    }
    row_of.push_back(row++);
  }
  return row_of;
}

class RosLoop : public ::testing::TestWithParam<LoopCase> {};

TEST_P(RosLoop, ThesisScenarioOverTheTopicsTracksAsOfflineAtTheScenarioRate) {
  const std::string scenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/" + GetParam().scenario + ".yaml";
  const std::string method = GetParam().method;
  const double duration_s = 5.0;
  const ros_nodes::ScenarioMethod setup = ros_nodes::load_scenario_method(scenario, method, "");
  const task::TrackingProblem& problem = setup.problem;
  const model::Robot& robot = *problem.robot;
  const int n = robot.dof();
  const double T = problem.period_s;
  const double plant_rate_hz = 100.0;  // holotrack_ros_plant's default

  ros::NodeHandle nh;
  CommandListener listener(nh);
  const std::string log_path = g_dir + "/" + method + ".csv";
  ChildProcess plant({HOLOTRACK_ROS_PLANT_PATH, "__name:=plant_" + method, "_scenario:=" + scenario},
                     g_dir + "/plant_" + method + ".out");
  ChildProcess node(
      {HOLOTRACK_ROS_NODE_PATH, "__name:=holotrack_ros_" + method, "_scenario:=" + scenario, "_method:=" + method,
       "_duration_s:=5.0", "_log:=" + log_path, "_watchdog_periods:=" + std::to_string(GetParam().watchdog_periods),
       "_min_subscribers:=2"},  // the plant and this listener, so that the plant hears the first command
      g_dir + "/node_" + method + ".out");
  ASSERT_TRUE(node.wait(duration_s + 60.0)) << node.output();
  EXPECT_EQ(node.exit_code(), 0) << node.output();
  ros::WallDuration(0.2).sleep();  // the last messages in flight
  ASSERT_TRUE(plant.interrupt(10.0)) << plant.output();
  EXPECT_EQ(plant.exit_code(), 0) << plant.output();
  std::cout << node.output() << plant.output();
  {
    // The plant played (nearly) every command: "holotrack_ros_plant: S steps, C commands played, R refused".
    const std::string out = plant.output();
    const std::size_t at = out.find(" commands played");
    ASSERT_NE(at, std::string::npos) << out;
    const std::size_t from = out.rfind(", ", at);
    const int played = std::stoi(out.substr(from + 2, at - from - 2));
    EXPECT_GE(played, 0.95 * (sim::row_count(duration_s, T) + 1)) << out;
  }

  const std::vector<LogRow> rows = read_log(log_path, n);
  const int expected_rows = sim::row_count(duration_s, T);
  ASSERT_EQ(static_cast<int>(rows.size()), expected_rows);

  // Tracking, recomputed from the logged angles.
  kinematics::Workspace ws(robot);
  Eigen::Vector3d pd, pd_dot;
  double max_error_m = 0.0, max_state_age_s = 0.0;
  for (int k = 0; k < expected_rows; ++k) {
    const LogRow& r = rows[static_cast<std::size_t>(k)];
    max_state_age_s = std::max(max_state_age_s, r.state_age_s);
    EXPECT_FALSE(r.stopped) << "watchdog stop at row " << k << " (state " << r.state_age_s << " s old)";
    EXPECT_NEAR(r.t_s, k * T, 1e-12);
    kinematics::compute_forward(robot, r.theta, ws);
    problem.trajectory->evaluate(r.t_s, pd, pd_dot);
    const Eigen::Vector3d e = pd - kinematics::point_position_m(ws, problem.tip);
    EXPECT_LT((e - r.e).norm(), 1e-12) << "row " << k;
    max_error_m = std::max(max_error_m, e.norm());
  }
  // The bound: the offline loop of the same scenario and length. Over ROS the state reaches the controller up
  // to one plant step (1 / 100 Hz) late and the command reaches the plant up to one plant step late, so the
  // offline loop runs with the plant's latency plus 0, 1 and 2 plant steps and the largest error is the bound.
  // On top, 20 % and 0.5 mm for what the offline loop does not have: scheduling jitter on a shared machine
  // (a few ms on a 50 ms period) and the encoder quantisation met at other instants.
  const double plant_step_s = 1.0 / plant_rate_hz;
  double bound_m = 0.0;
  for (int extra = 0; extra <= 2; ++extra) {
    const double latency_s = setup.scenario.plant.latency_s + extra * plant_step_s;
    const double offline_m = offline_seen_error_m(scenario, method, duration_s, latency_s);
    std::cout << method << ": offline, latency " << latency_s * 1e3 << " ms: max |p_d - FK(theta)| " << offline_m * 1e3
              << " mm" << std::endl;
    bound_m = std::max(bound_m, offline_m);
  }
  std::cout << method << ": max |p_d - FK(theta)| over ROS " << max_error_m * 1e3 << " mm, offline bound "
            << bound_m * 1e3 << " mm; oldest state used " << max_state_age_s * 1e3 << " ms" << std::endl;
  EXPECT_LE(max_error_m, 1.2 * bound_m + 0.5e-3);

  // Rate and messages, as heard here.
  const CommandListener::Heard heard = listener.heard();
  ASSERT_GE(heard.baxter.size(), 2u);
  ASSERT_GE(heard.array.size(), 2u);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(robot.joint(i).name);
  EXPECT_EQ(names, (std::vector<std::string>{"right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1",
                                             "right_w2"}));
  for (std::size_t k = 0; k < heard.baxter.size(); ++k) {
    const auto& msg = heard.baxter[k];
    ASSERT_EQ(msg.mode, baxter_core_msgs::JointCommand::VELOCITY_MODE);
    ASSERT_EQ(msg.names, names);
    ASSERT_EQ(msg.command.size(), static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      EXPECT_LE(std::abs(msg.command[static_cast<std::size_t>(i)]), robot.limits().velocity_max[i]);
  }
  // Rate, from the node's own stamps: period k starts at wall_s[k] on the steady clock, its deadline k T after t0.
  // The node sleeps until each absolute deadline, so no period starts early, and a late one (a scheduling delay)
  // does not push the later ones: on a loaded machine the lateness stays a scheduling delay and does not grow.
  // Bounds: 1 us early for the rounding of the stamps; 4 T late (100 ms for the QP's short T) at worst; the mean
  // rate over the run within 2 % of 1/T (the first and last periods' lateness over a 5 s span).
  double max_late_s = -1.0, min_late_s = 1.0;
  for (int k = 0; k < expected_rows; ++k) {
    const double late_s = rows[static_cast<std::size_t>(k)].wall_s - k * T;
    max_late_s = std::max(max_late_s, late_s);
    min_late_s = std::min(min_late_s, late_s);
  }
  const double span_s = rows.back().wall_s - rows.front().wall_s;
  const double rate_hz = (expected_rows - 1) / span_s;  // periods per second, stamped by the node
  EXPECT_GE(min_late_s, -1e-6);
  EXPECT_LT(max_late_s, std::max(4.0 * T, 0.1));
  EXPECT_NEAR(rate_hz * T, 1.0, 0.02);

  // Which period each command heard here belongs to: the log's rows in order (the last message is the final
  // zero); what this node hears is transport, not the node's rate. The publishers keep one message (the newest
  // command wins), so a listener held up for more than T by the machine's load drops the older command (once 363 of
  // 418 QP periods heard while other builds ran): at least half of the periods must arrive, every one as logged.
  std::vector<std::vector<double>> baxter_commands;
  for (const auto& msg : heard.baxter) baxter_commands.push_back(msg.command);
  const std::vector<int> row_of = match_rows(baxter_commands, rows, n);
  const std::vector<int> array_row_of = match_rows(heard.array, rows, n);
  ASSERT_FALSE(row_of.empty());
  ASSERT_FALSE(array_row_of.empty());
  const int periods_heard = static_cast<int>(row_of.size());
  EXPECT_GE(periods_heard, 0.5 * expected_rows) << "heard " << periods_heard << " of " << expected_rows;
  EXPECT_GE(static_cast<double>(array_row_of.size()), 0.5 * expected_rows);
  std::cout << method << ": " << rate_hz << " periods/s stamped by the node (1/T = " << 1.0 / T
            << " Hz), periods late by " << min_late_s * 1e3 << " to " << max_late_s * 1e3 << " ms; " << periods_heard
            << " of " << expected_rows << " commands heard" << std::endl;
  for (double v : heard.baxter.back().command) EXPECT_EQ(v, 0.0);  // the arm is left at rest
  for (double v : heard.array.back()) EXPECT_EQ(v, 0.0);
}

// Thesis 4.5 with KC and SQP at T = 50 ms (watchdog 150 ms); thesis 4.2's QP at its own T = 12 ms, 83 Hz
// (watchdog 8 T = 96 ms: 3 T = 36 ms is less than a scheduling hiccup of a shared machine).
INSTANTIATE_TEST_SUITE_P(Thesis, RosLoop,
                         ::testing::Values(LoopCase{"scleronomic_experiment", "kc_kb5_kr10", 3},
                                           LoopCase{"scleronomic_experiment", "sqp_a090", 3},
                                           LoopCase{"preliminary", "qp", 8}),
                         [](const auto& param_info) {
                           return param_info.param.scenario + "_" + param_info.param.method;
                         });

TEST(RosWatchdog, SilentRobotGetsZeroVelocityWithinTheWatchdog) {
  const ros_nodes::ScenarioMethod setup = ros_nodes::load_scenario_method(kScenario, "", "");
  const double T = setup.problem.period_s;
  const int watchdog_periods = 3;
  ros::NodeHandle nh;
  CommandListener listener(nh);
  ros::Publisher state_pub = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 1);

  // This node plays a Baxter whose /robot/joint_states carries every joint (alphabetical), the arm held at the
  // scenario's start, until it falls silent.
  sensor_msgs::JointState state;
  state.name = {"head_nod", "head_pan", "left_e0",  "left_e1",  "left_s0",  "left_s1",
                "left_w0",  "left_w1",  "left_w2",  "right_e0", "right_e1", "right_s0",
                "right_s1", "right_w0", "right_w1", "right_w2", "torso_t0"};
  state.position.assign(state.name.size(), 0.0);
  const Eigen::VectorXd& q = setup.scenario.start_q;
  const std::vector<std::pair<int, int>> arm = {{11, 0}, {12, 1}, {9, 2}, {10, 3}, {13, 4}, {14, 5}, {15, 6}};
  for (auto [msg_index, joint] : arm) state.position[static_cast<std::size_t>(msg_index)] = q[joint];

  const std::string log_path = g_dir + "/watchdog.csv";
  ChildProcess node({HOLOTRACK_ROS_NODE_PATH, "__name:=holotrack_ros_watchdog", "_scenario:=" + kScenario,
                     "_duration_s:=3.0", "_watchdog_periods:=" + std::to_string(watchdog_periods), "_log:=" + log_path},
                    g_dir + "/node_watchdog.out");
  // Publish at 100 Hz until the node has been commanding for 0.5 s, then stop.
  const double give_up = now_s() + 30.0;
  double running_since = -1.0, last_state_s = -1.0;
  while (now_s() < give_up) {
    state.header.stamp = ros::Time::now();
    state_pub.publish(state);
    last_state_s = now_s();
    if (running_since < 0 && listener.count() > 0) running_since = now_s();
    if (running_since >= 0 && now_s() - running_since > 0.5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(running_since, 0.0) << "the node never commanded: " << node.output();
  ASSERT_TRUE(node.wait(30.0)) << node.output();
  EXPECT_EQ(node.exit_code(), 0) << node.output();
  std::cout << node.output();

  const CommandListener::Heard heard = listener.heard();
  // The first period whose state is older than k T starts at most one period after last_state_s + k T; 100 ms
  // more for message transport and scheduling on a loaded, shared machine.
  const double stop_by_s = last_state_s + (watchdog_periods + 1) * T + 0.1;
  int moving_before = 0, zero_after = 0;
  double first_zero_s = -1.0;
  for (std::size_t k = 0; k < heard.baxter.size(); ++k) {
    bool zero = true;
    for (double v : heard.baxter[k].command) zero = zero && v == 0.0;
    const double t = heard.time_s[k];
    if (t < last_state_s && !zero) ++moving_before;
    if (t > last_state_s && zero && first_zero_s < 0) first_zero_s = t;
    if (t > stop_by_s) {
      EXPECT_TRUE(zero) << "command " << k << " at " << t - last_state_s << " s after the last state";
      zero_after += zero;
    }
  }
  EXPECT_GT(moving_before, 5);
  EXPECT_GT(zero_after, 10);
  ASSERT_GT(first_zero_s, 0.0);
  EXPECT_LE(first_zero_s, stop_by_s);
  EXPECT_GE(first_zero_s - last_state_s, watchdog_periods * T - 0.01)  // not before the state is k T old
      << "zero after " << first_zero_s - last_state_s << " s";
  EXPECT_NE(node.output().find("watchdog: no fresh JointState"), std::string::npos) << node.output();
  std::cout << "watchdog: first zero command " << (first_zero_s - last_state_s) * 1e3
            << " ms after the last state (k T = " << watchdog_periods * T * 1e3 << " ms)" << std::endl;
}

// The plant node on its own, with the ideal plant (theta' = u exactly) so that the expected angles are a closed
// form: a command in another mode is refused, a velocity command (joints named in reverse order) is integrated
// while it is fresh and for the 0.2 s command timeout after the last one, then the arm stands still.
class StateListener {
 public:
  explicit StateListener(ros::NodeHandle& nh)
      : sub_(nh.subscribe("/robot/joint_states", 100, &StateListener::on_state, this)) {}
  bool last(sensor_msgs::JointState& out, long& count) {
    std::lock_guard<std::mutex> lock(mutex_);
    count = count_;
    if (count_ == 0) return false;
    out = last_;
    return true;
  }

 private:
  void on_state(const sensor_msgs::JointState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = *msg;
    ++count_;
  }
  std::mutex mutex_;
  sensor_msgs::JointState last_;
  long count_ = 0;
  ros::Subscriber sub_;
};

TEST(RosPlant, PlaysVelocityCommandsByNameAndStopsWithoutThem) {
  const ros_nodes::ScenarioMethod setup = ros_nodes::load_scenario_method(kScenario, "", "plant.type=ideal");
  const model::Robot& robot = *setup.problem.robot;
  const int n = robot.dof();
  const Eigen::VectorXd& q0 = setup.scenario.start_q;
  ros::NodeHandle nh;
  StateListener states(nh);
  ros::Publisher command_pub = nh.advertise<baxter_core_msgs::JointCommand>("/robot/limb/right/joint_command", 10);
  ChildProcess plant(
      {HOLOTRACK_ROS_PLANT_PATH, "__name:=plant_ideal", "_scenario:=" + kScenario, "_set:=plant.type=ideal"},
      g_dir + "/plant_ideal.out");
  auto angles = [&](Eigen::VectorXd& q) {
    sensor_msgs::JointState msg;
    long count = 0;
    if (!states.last(msg, count)) return false;
    q.resize(n);
    for (int i = 0; i < n; ++i) q[i] = msg.position[static_cast<std::size_t>(i)];
    EXPECT_EQ(msg.name[0], "right_s0");
    return true;
  };
  Eigen::VectorXd q;
  const double give_up = now_s() + 20.0;
  while ((!angles(q) || command_pub.getNumSubscribers() == 0) && now_s() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(angles(q)) << plant.output();
  ASSERT_GT(command_pub.getNumSubscribers(), 0u);
  EXPECT_EQ(q, q0);

  // Position mode: refused, the arm does not move.
  baxter_core_msgs::JointCommand cmd;
  cmd.mode = baxter_core_msgs::JointCommand::POSITION_MODE;
  for (int i = n - 1; i >= 0; --i) {
    cmd.names.push_back(robot.joint(i).name);
    cmd.command.push_back(0.5);
  }
  for (int k = 0; k < 15; ++k) {
    command_pub.publish(cmd);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(angles(q));
  EXPECT_EQ(q, q0);

  // Velocity mode: right_s0 (last in this message's order) at 0.2 rad/s for 1 s, every 20 ms.
  const double v = 0.2;
  cmd.mode = baxter_core_msgs::JointCommand::VELOCITY_MODE;
  std::fill(cmd.command.begin(), cmd.command.end(), 0.0);
  cmd.command.back() = v;
  const double first_s = now_s();
  double last_s = first_s;
  while (now_s() - first_s < 1.0) {
    command_pub.publish(cmd);
    last_s = now_s();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Eigen::VectorXd q_end, q_later;
  ASSERT_TRUE(angles(q_end));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(angles(q_later));
  ASSERT_TRUE(plant.interrupt(10.0));
  EXPECT_EQ(plant.exit_code(), 0) << plant.output();
  std::cout << plant.output();

  // Held from the first command to 0.2 s (the timeout) after the last: v (last - first + 0.2). The plant steps
  // every 10 ms and the messages take a scheduling delay, so 30 ms early to 50 ms late.
  const double moved = q_end[0] - q0[0];
  const double expected = v * (last_s - first_s + 0.2);
  std::cout << "plant: right_s0 moved " << moved << " rad, expected " << expected << " rad" << std::endl;
  EXPECT_GE(moved, expected - v * 0.03);
  EXPECT_LE(moved, expected + v * 0.05);
  for (int i = 1; i < n; ++i) EXPECT_EQ(q_end[i], q0[i]) << robot.joint(i).name;
  EXPECT_EQ(q_later, q_end);  // no command: the arm stands still
  EXPECT_NE(plant.output().find("JointCommand mode 1 refused"), std::string::npos) << plant.output();
}

}  // namespace
}  // namespace holotrack::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  using holotrack::test::ChildProcess;
  char dir_template[] = "/tmp/holotrack_ros_test_XXXXXX";
  if (!mkdtemp(dir_template)) {
    std::cerr << "cannot make a temporary folder\n";
    return 1;
  }
  holotrack::test::g_dir = dir_template;
  const std::string dir = dir_template;
  const int port = holotrack::test::free_loopback_port();
  const std::string uri = "http://127.0.0.1:" + std::to_string(port) + "/";
  // Everything on loopback, logs in this run's folder.
  setenv("ROS_MASTER_URI", uri.c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  unsetenv("ROS_HOSTNAME");
  setenv("ROS_HOME", dir.c_str(), 1);
  setenv("ROS_LOG_DIR", dir.c_str(), 1);
  std::cout << "ROS_MASTER_URI=" << uri << ", logs in " << dir << std::endl;

  int result = 1;
  {
    ChildProcess master({"rosmaster", "--core", "-p", std::to_string(port)}, dir + "/master.out");
    ros::init(argc, argv, "holotrack_ros_loop_test", ros::init_options::NoSigintHandler);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!ros::master::check() && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!ros::master::check()) {
      std::cerr << "the master did not come up on " << uri << ":\n" << master.output();
      return 1;
    }
    ros::start();
    ros::AsyncSpinner spinner(2);
    spinner.start();
    result = RUN_ALL_TESTS();
    spinner.stop();
    ros::shutdown();
    const bool stopped = master.interrupt(10.0);
    std::cout << "master stopped: " << (stopped ? "yes" : "no (killed)") << ", exit code " << master.exit_code()
              << std::endl;
    if (!stopped) result = 1;
  }
  if (result == 0) std::filesystem::remove_all(dir);
  return result;
}
