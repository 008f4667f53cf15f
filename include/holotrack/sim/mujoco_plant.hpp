#pragma once
// A physics plant: the arm's rigid-body dynamics in MuJoCo (an MJCF with the model's inertias, e.g.
// models/baxter/baxter_right_arm_thesis.xml), driven by one joint-velocity servo per joint (thesis 2.3, Fig. 2.10):
//   tau_i = D_i u_i + K_v,i (u_i - theta'_i) + [g(theta) + c(theta, theta')]_i,   |tau_i| <= effort_i,
// with D the joint damping of the model (which MuJoCo applies as -D theta'), so that
//   M(theta) theta'' = (K_v + D)(u - theta')   while no limit acts:
// a velocity loop whose rate per joint is (K_v,i + D_i) / M_ii. Without `kv`, K_v,i = max(0, 2 pi f M_ii - D_i)
// at the start configuration, so each joint alone has the bandwidth f of the kinematic plant; the coupling
// through M, its change with the configuration, gravity, damping and the torque limits are what differ.
//  * MuJoCo steps at its own rate, h = T / ceil(T / timestep) (semi-implicit Euler: damping implicit), inside each
//  period;
//  * u is held over the period (sample and hold); with latency L = k T + r T the command issued k + 1 periods
//    earlier runs for the first round(r T / h) sub-steps, then the one issued k periods earlier (as the kinematic
//    plant, to the sub-step);
//  * ctrlrange = +-velocity limit of the scenario's robot, joint ranges = its position limits (MuJoCo's limit
//    constraints stop a joint there), forcerange keeps the whole drive torque within +-effort (the MJCF's);
//  * measured angles and the tip accuracy offset as the kinematic plant (the same offset for the same seed).
// Joints are matched to the MJCF's by name; the MJCF has exactly the robot's joints (hinge or slide).
#include <Eigen/Core>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "holotrack/model/robot.hpp"
#include "holotrack/sim/kinematic_plant.hpp"
#include "holotrack/sim/plant.hpp"

struct mjModel_;
struct mjData_;

namespace holotrack::sim {

struct MujocoPlantSettings {
  std::string mjcf_path;                // the MuJoCo model (MJCF) with a joint and a velocity actuator per joint
  double timestep_s = 0.001;            // largest MuJoCo step (> 0); the step divides the period exactly
  double bandwidth_hz = 10.0;           // f that sets K_v when kv is empty (> 0)
  Eigen::VectorXd kv;                   // K_v per joint (N m s/rad, >= 0); empty: from bandwidth_hz
  bool gravity_compensation = true;     // the drive adds MuJoCo's bias forces g + c (Baxter compensates gravity)
  double latency_s = 0.0;               // command delay (>= 0)
  double encoder_resolution_rad = 0.0;  // quantisation step of the measured angles (0 = none)
  double angle_noise_rad = 0.0;         // std of the white noise on the measured angles
  double position_disturbance_m = 0.0;  // amplitude of the tip accuracy offset, per axis (as KinematicPlant)
  std::uint64_t seed = 1;
  // Throws holotrack::Error naming source and key.<field>.
  void validate(const std::string& source, const std::string& key) const;
};

class MujocoPlant final : public Plant {
 public:
  // Loads and checks the MJCF (throws holotrack::Error naming the file: unreadable, no joint or actuator for a
  // joint of `robot`, a wrong kv size). period_s sizes the command FIFO and the sub-steps.
  MujocoPlant(const model::Robot& robot, const MujocoPlantSettings& settings, double period_s);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  std::string name() const override { return "mujoco"; }
  int dof() const override { return static_cast<int>(theta_.size()); }
  // At rest at theta0; sets K_v from the bandwidth at theta0 when kv is empty.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) override;
  void apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept override;
  double time_s() const noexcept override { return clock_.time_s(); }
  const Eigen::VectorXd& measured_theta() const noexcept override { return measured_; }
  const Eigen::VectorXd& true_theta() const noexcept override { return theta_; }
  Eigen::Vector3d tip_offset_m() const noexcept override { return offsets_.tip_offset_at(clock_.time_s()); }

  const Eigen::VectorXd& true_velocity() const noexcept { return theta_dot_; }  // theta' (rad/s)
  const Eigen::VectorXd& servo_gains() const noexcept { return kv_; }           // K_v in use (N m s/rad)
  const Eigen::VectorXd& damping() const noexcept { return damping_; }          // D of the model (N m s/rad)
  const Eigen::VectorXd& effort() const noexcept { return effort_; }            // torque limits (N m)
  const Eigen::VectorXd& drive_torque() const noexcept { return torque_; }      // tau of the last sub-step (N m)
  int substeps(double period_s) const noexcept;                                 // MuJoCo steps per control period
  const mjModel_* mujoco_model() const noexcept { return model_; }
  mjData_* mujoco_data() const noexcept { return data_; }
  // MuJoCo's joint index (qpos address) of the robot's joint i.
  int qpos_address(int i) const { return qpos_[static_cast<std::size_t>(i)]; }
  const MujocoPlantSettings& settings() const { return settings_; }

 private:
  void substep(int history_column) noexcept;
  void read_state() noexcept;
  void measure() noexcept;

  MujocoPlantSettings settings_;
  model::JointLimits limits_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<int> qpos_, dof_, actuator_;  // per robot joint
  Eigen::VectorXd kv_, damping_, effort_, theta_, theta_dot_, measured_, torque_;
  CommandDelay commands_;  // the commands issued and the latency
  PeriodClock clock_;
  KinematicPlant offsets_;  // the tip accuracy offset d(t) of the same seed (its own state is unused)
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace holotrack::sim
