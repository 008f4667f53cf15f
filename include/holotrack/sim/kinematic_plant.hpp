#pragma once
// A kinematic model of a velocity-controlled arm (thesis 2.3, Fig. 2.10) with the imperfections of a real one:
//  * internal joint-velocity loop as a first-order lag, theta'' = 2 pi f (u_applied - theta'), integrated
//    exactly (exponential solution, u_applied piecewise constant) over `substeps` sub-steps per period;
//  * command latency L = k T + r T (k whole periods, 0 <= r < 1): over a period, u_applied is the command
//    issued k + 1 periods earlier for the first r T, then the one issued k periods earlier; commands before
//    t = 0 are zero (the arm starts at rest);
//  * hard joint limits: a joint reaching a limit stops there (its velocity towards the limit is zeroed,
//    checked after every sub-step);
//  * measured angles: theta + seeded white Gaussian noise, then quantised to the encoder resolution;
//  * position accuracy (thesis 4.2, Baxter +-5 mm): a bounded, slowly varying offset of the real tip from the
//    model's tip, per axis d(t) = a sum_k c_k sin(2 pi f_k t + phi_k) with 3 terms, f_k in [0.05, 0.5] Hz,
//    phi_k in [0, 2 pi), c_k > 0 and sum c_k = 1, so |d_axis| <= a. It does not move the joints: the
//    controller (which sees only theta) cannot correct it; the logged tracking error contains it.
// Deterministic for a seed: reset() restarts the noise sequence, the disturbance depends only on the seed.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "holotrack/model/robot.hpp"
#include "holotrack/sim/command_delay.hpp"
#include "holotrack/sim/plant.hpp"

namespace holotrack::sim {

struct KinematicPlantSettings {
  double bandwidth_hz = 10.0;           // f of the velocity loop (> 0)
  int substeps = 10;                    // sub-steps per period (>= 1), where the joint limits are checked
  double latency_s = 0.0;               // command delay (>= 0)
  double encoder_resolution_rad = 0.0;  // quantisation step of the measured angles (0 = none)
  double angle_noise_rad = 0.0;         // std of the white noise on the measured angles
  double position_disturbance_m = 0.0;  // amplitude a of the tip accuracy offset, per axis
  std::uint64_t seed = 1;
  // Throws holotrack::Error naming source and key.<field>.
  void validate(const std::string& source, const std::string& key) const;
};

class KinematicPlant final : public Plant {
 public:
  // period_s is the control period the command FIFO is sized for; apply() with a shorter period caps the
  // delay at the FIFO length. Throws holotrack::Error on invalid settings.
  KinematicPlant(const model::JointLimits& limits, const KinematicPlantSettings& settings, double period_s);

  std::string name() const override { return "kinematic"; }
  int dof() const override { return static_cast<int>(theta_.size()); }
  void reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) override;
  void apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept override;
  double time_s() const noexcept override { return clock_.time_s(); }
  const Eigen::VectorXd& measured_theta() const noexcept override { return measured_; }
  const Eigen::VectorXd& true_theta() const noexcept override { return theta_; }
  Eigen::Vector3d tip_offset_m() const noexcept override { return tip_offset_at(clock_.time_s()); }

  const Eigen::VectorXd& true_velocity() const noexcept { return theta_dot_; }  // theta' (rad/s)
  Eigen::Vector3d tip_offset_at(double t_s) const noexcept;
  const KinematicPlantSettings& settings() const { return settings_; }

 private:
  struct Sinusoid {
    double weight, frequency_hz, phase_rad;
  };
  void integrate(int history_column, double duration_s) noexcept;
  void measure() noexcept;
  double gaussian() noexcept;

  model::JointLimits limits_;
  KinematicPlantSettings settings_;
  Eigen::VectorXd theta_, theta_dot_, measured_;
  CommandDelay commands_;  // the commands issued and the latency
  PeriodClock clock_;
  std::mt19937_64 noise_rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
  std::array<std::array<Sinusoid, 3>, 3> disturbance_{};  // [axis][term]
};

}  // namespace holotrack::sim
