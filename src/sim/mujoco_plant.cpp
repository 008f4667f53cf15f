#include "holotrack/sim/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>

#include "holotrack/error.hpp"

namespace holotrack::sim {
namespace {

using std::numbers::pi;

void require(bool ok, const std::string& source, const std::string& key, const std::string& expected, double got) {
  if (!ok) throw Error({source, 0, key}, "expected " + expected + ", got " + std::to_string(got));
}

KinematicPlantSettings offset_settings(const MujocoPlantSettings& s) {
  KinematicPlantSettings out;
  out.position_disturbance_m = s.position_disturbance_m;
  out.seed = s.seed;
  return out;
}

// The MJCF parser keeps global state (the last loaded XML): one load at a time, e.g. in a parallel sweep.
std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void MujocoPlantSettings::validate(const std::string& source, const std::string& key) const {
  if (mjcf_path.empty()) throw Error({source, 0, key + ".mjcf"}, "expected the path of a MuJoCo model (MJCF)");
  require(std::isfinite(timestep_s) && timestep_s > 0.0, source, key + ".timestep_s", "a time step > 0 s", timestep_s);
  require(std::isfinite(bandwidth_hz) && bandwidth_hz > 0.0, source, key + ".bandwidth_hz", "a bandwidth > 0 Hz",
          bandwidth_hz);
  for (Eigen::Index i = 0; i < kv.size(); ++i)
    require(std::isfinite(kv[i]) && kv[i] >= 0.0, source, key + ".kv", "gains >= 0 N m s/rad", kv[i]);
  require(std::isfinite(latency_s) && latency_s >= 0.0, source, key + ".latency_s", "a latency >= 0 s", latency_s);
  require(std::isfinite(encoder_resolution_rad) && encoder_resolution_rad >= 0.0, source,
          key + ".encoder_resolution_rad", "a resolution >= 0 rad", encoder_resolution_rad);
  require(std::isfinite(angle_noise_rad) && angle_noise_rad >= 0.0, source, key + ".angle_noise_rad",
          "a standard deviation >= 0 rad", angle_noise_rad);
  require(std::isfinite(position_disturbance_m) && position_disturbance_m >= 0.0, source,
          key + ".position_disturbance_m", "an amplitude >= 0 m", position_disturbance_m);
}

MujocoPlant::MujocoPlant(const model::Robot& robot, const MujocoPlantSettings& settings, double period_s)
    : settings_(settings), limits_(robot.limits()), offsets_(robot.limits(), offset_settings(settings), period_s) {
  settings_.validate("", "plant");
  require(std::isfinite(period_s) && period_s > 0.0, "", "period_s", "a period > 0 s", period_s);
  const std::string& path = settings_.mjcf_path;
  const ErrorLocation where{path, 0, "plant.mjcf"};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(where, "no MuJoCo model (MJCF) file at '" + path +
                           "' (plant.mjcf; by default the model's URDF with extension .xml)");
  {
    char message[1000] = "";
    std::lock_guard<std::mutex> lock(load_mutex());
    model_ = mj_loadXML(path.c_str(), nullptr, message, sizeof message);
    if (!model_) throw Error(where, std::string("MuJoCo cannot load the model: ") + message);
  }
  data_ = mj_makeData(model_);
  if (!data_) {
    mj_deleteModel(model_);
    throw Error(where, "MuJoCo cannot allocate its data");
  }
  try {
    const int n = robot.dof();
    if (model_->nv != n || model_->nq != n)
      throw Error(where, "expected a model of exactly the robot's " + std::to_string(n) + " joints, got " +
                             std::to_string(model_->nv) + " degrees of freedom");
    effort_ = Eigen::VectorXd::Zero(n);
    damping_ = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      const std::string& joint = robot.joint(i).name;
      const int id = mj_name2id(model_, mjOBJ_JOINT, joint.c_str());
      if (id < 0) throw Error(where, "no joint named '" + joint + "' in the model");
      const int type = model_->jnt_type[id];
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
        throw Error(where, "joint '" + joint + "' is not a hinge or slide");
      int actuator = -1;
      for (int a = 0; a < model_->nu; ++a)
        if (model_->actuator_trntype[a] == mjTRN_JOINT && model_->actuator_trnid[2 * a] == id) actuator = a;
      if (actuator < 0) throw Error(where, "no actuator on joint '" + joint + "' (a <velocity> per joint is expected)");
      if (model_->actuator_dyntype[actuator] != mjDYN_NONE || model_->actuator_gaintype[actuator] != mjGAIN_FIXED ||
          model_->actuator_biastype[actuator] != mjBIAS_AFFINE)
        throw Error(where, "the actuator of joint '" + joint + "' is not a <velocity> servo");
      qpos_.push_back(model_->jnt_qposadr[id]);
      dof_.push_back(model_->jnt_dofadr[id]);
      actuator_.push_back(actuator);
      damping_[i] = model_->dof_damping[model_->jnt_dofadr[id]];
      effort_[i] = model_->actuator_forcelimited[actuator] ? std::min(-model_->actuator_forcerange[2 * actuator],
                                                                      model_->actuator_forcerange[2 * actuator + 1])
                                                           : INFINITY;
      if (!(effort_[i] > 0.0)) throw Error(where, "the actuator of joint '" + joint + "' has no positive force range");
      // The scenario's robot sets the ranges: position limits (limit constraints) and velocity limits (ctrl).
      model_->jnt_limited[id] = 1;
      model_->jnt_range[2 * id] = limits_.position_lower[i];
      model_->jnt_range[2 * id + 1] = limits_.position_upper[i];
      model_->actuator_ctrllimited[actuator] = 1;
      model_->actuator_ctrlrange[2 * actuator] = -limits_.velocity_max[i];
      model_->actuator_ctrlrange[2 * actuator + 1] = limits_.velocity_max[i];
      model_->actuator_forcelimited[actuator] = 1;
    }
    if (settings_.kv.size() != 0 && settings_.kv.size() != n)
      throw Error({"", 0, "plant.kv"}, "expected " + std::to_string(n) + " gains (one per joint), got " +
                                           std::to_string(settings_.kv.size()));
  } catch (...) {
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
  const int n = robot.dof();
  kv_ = Eigen::VectorXd::Zero(n);
  theta_ = Eigen::VectorXd::Zero(n);
  theta_dot_ = Eigen::VectorXd::Zero(n);
  measured_ = Eigen::VectorXd::Zero(n);
  torque_ = Eigen::VectorXd::Zero(n);
  commands_ = CommandDelay(static_cast<int>(n), settings_.latency_s, period_s);
}

MujocoPlant::~MujocoPlant() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int MujocoPlant::substeps(double period_s) const noexcept {
  return std::max(1, static_cast<int>(std::ceil(period_s / settings_.timestep_s - 1e-9)));
}

void MujocoPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) {
  if (theta0_rad.size() != theta_.size())
    throw Error({"", 0, "start"}, "expected " + std::to_string(theta_.size()) + " joint angles, got " +
                                      std::to_string(theta0_rad.size()));
  if (!theta0_rad.allFinite()) throw Error({"", 0, "start"}, "expected finite joint angles, got NaN or infinity");
  mj_resetData(model_, data_);
  for (int i = 0; i < dof(); ++i) data_->qpos[qpos_[static_cast<std::size_t>(i)]] = theta0_rad[i];
  mj_forward(model_, data_);
  if (settings_.kv.size() == dof()) {
    kv_ = settings_.kv;
  } else {
    // K_v,i = 2 pi f M_ii - D_i: joint i alone then has the rate (K_v,i + D_i) / M_ii = 2 pi f.
    std::vector<mjtNum> dense(static_cast<std::size_t>(model_->nv * model_->nv));
    mj_fullM(model_, dense.data(), data_->qM);
    for (int i = 0; i < dof(); ++i) {
      const int v = dof_[static_cast<std::size_t>(i)];
      const double inertia = dense[static_cast<std::size_t>(v * model_->nv + v)];
      kv_[i] = std::max(0.0, 2.0 * pi * settings_.bandwidth_hz * inertia - damping_[i]);
    }
  }
  for (int i = 0; i < dof(); ++i) {
    const int a = actuator_[static_cast<std::size_t>(i)];
    model_->actuator_gainprm[a * mjNGAIN] = kv_[i];  // force = kv ctrl - kv qvel
    model_->actuator_biasprm[a * mjNBIAS] = 0.0;
    model_->actuator_biasprm[a * mjNBIAS + 1] = 0.0;
    model_->actuator_biasprm[a * mjNBIAS + 2] = -kv_[i];
  }
  commands_.reset();
  torque_.setZero();
  clock_.reset();
  noise_rng_.seed(settings_.seed * 0x9E3779B97F4A7C15ULL + 1);
  normal_.reset();
  read_state();
  measure();
}

void MujocoPlant::apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return;
  commands_.push(u_radps);
  const CommandDelay::Split delay = commands_.split(period_s);
  const int older = delay.older, newer = delay.newer;
  const int steps = substeps(period_s);
  const int switch_step = static_cast<int>(std::lround(delay.older_fraction * steps));
  model_->opt.timestep = period_s / steps;
  for (int s = 0; s < steps; ++s) substep(s < switch_step ? older : newer);
  clock_.advance(period_s);
  read_state();
  measure();
}

void MujocoPlant::substep(int history_column) noexcept {
  mj_step1(model_, data_);  // positions and velocities: qfrc_bias = g + c at this state
  for (int i = 0; i < dof(); ++i) {
    const auto j = static_cast<std::size_t>(i);
    const int a = actuator_[j], v = dof_[j];
    const double u =
        std::clamp(commands_.command(i, history_column), -limits_.velocity_max[i], limits_.velocity_max[i]);
    // Feed-forward of the drive: D u (the model's damping at the commanded speed) and, with compensation, g + c.
    double feedforward = damping_[i] * u;
    if (settings_.gravity_compensation) feedforward += data_->qfrc_bias[v];
    feedforward = std::clamp(feedforward, -effort_[i], effort_[i]);
    data_->qfrc_applied[v] = feedforward;
    data_->ctrl[a] = u;
    // The servo's share K_v (u - theta') is clipped so that the whole torque stays within +-effort.
    model_->actuator_forcerange[2 * a] = -effort_[i] - feedforward;
    model_->actuator_forcerange[2 * a + 1] = effort_[i] - feedforward;
    const double servo = std::clamp(kv_[i] * (u - data_->qvel[v]), -effort_[i] - feedforward, effort_[i] - feedforward);
    torque_[i] = feedforward + servo;
  }
  mj_step2(model_, data_);
}

void MujocoPlant::read_state() noexcept {
  for (int i = 0; i < dof(); ++i) {
    const auto j = static_cast<std::size_t>(i);
    theta_[i] = data_->qpos[qpos_[j]];
    theta_dot_[i] = data_->qvel[dof_[j]];
  }
}

void MujocoPlant::measure() noexcept {
  const double sigma = settings_.angle_noise_rad, step = settings_.encoder_resolution_rad;
  for (Eigen::Index i = 0; i < theta_.size(); ++i) {
    double x = theta_[i];
    if (sigma > 0.0) x += sigma * normal_(noise_rng_);
    if (step > 0.0) x = step * std::round(x / step);
    measured_[i] = x;
  }
}

}  // namespace holotrack::sim
