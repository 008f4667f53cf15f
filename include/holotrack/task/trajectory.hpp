#pragma once
// Desired tip trajectories p_d(t), with their exact time derivative p_d'(t) for KC and QP.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace holotrack::task {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  // Desired tip position (m, base frame) and velocity (m/s) at time t. No allocation.
  virtual void evaluate(double t_s, Eigen::Ref<Eigen::Vector3d> position_m,
                        Eigen::Ref<Eigen::Vector3d> velocity_mps) const = 0;
  Eigen::Vector3d position_m(double t_s) const;
};

// One term a sin(omega t + phase) of an axis.
struct SinusoidTerm {
  double amplitude_m = 0.0;
  double omega_radps = 0.0;
  double phase_rad = 0.0;
};

// p_i(t) = start_i + offset_i + sum_k a_k sin(omega_k t + phase_k): eqs 4.9 and 4.15 are of this form.
class SinusoidTrajectory final : public Trajectory {
 public:
  SinusoidTrajectory(Eigen::Vector3d start_m, Eigen::Vector3d offset_m, std::array<std::vector<SinusoidTerm>, 3> terms);
  void evaluate(double t_s, Eigen::Ref<Eigen::Vector3d> position_m,
                Eigen::Ref<Eigen::Vector3d> velocity_mps) const override;

  // Eq 4.9: [15 sin(pi t/20), 45 sin(2 pi t/20), 30 sin(2 pi t/20)] mm about p(0).
  static SinusoidTrajectory thesis_4_9(const Eigen::Vector3d& start_m);
  // Eq 4.15: [15 sin(pi t/20), 66 cos(2 pi t/20) - 66, 30 sin(2 pi t/20)] mm about p(0).
  static SinusoidTrajectory thesis_4_15(const Eigen::Vector3d& start_m);

 private:
  Eigen::Vector3d start_m_, offset_m_;
  std::array<std::vector<SinusoidTerm>, 3> terms_;
};

}  // namespace holotrack::task
