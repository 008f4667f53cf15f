#include <cmath>
#include <numbers>

#include "holotrack/task/trajectory.hpp"

namespace holotrack::task {

Eigen::Vector3d Trajectory::position_m(double t_s) const {
  Eigen::Vector3d p, v;
  evaluate(t_s, p, v);
  return p;
}

SinusoidTrajectory::SinusoidTrajectory(Eigen::Vector3d start_m, Eigen::Vector3d offset_m,
                                       std::array<std::vector<SinusoidTerm>, 3> terms)
    : start_m_(std::move(start_m)), offset_m_(std::move(offset_m)), terms_(std::move(terms)) {}

void SinusoidTrajectory::evaluate(double t_s, Eigen::Ref<Eigen::Vector3d> position_m,
                                  Eigen::Ref<Eigen::Vector3d> velocity_mps) const {
  for (int axis = 0; axis < 3; ++axis) {
    double p = start_m_[axis] + offset_m_[axis], v = 0.0;
    for (const auto& term : terms_[static_cast<std::size_t>(axis)]) {
      const double arg = term.omega_radps * t_s + term.phase_rad;
      p += term.amplitude_m * std::sin(arg);
      v += term.amplitude_m * term.omega_radps * std::cos(arg);
    }
    position_m[axis] = p;
    velocity_mps[axis] = v;
  }
}

SinusoidTrajectory SinusoidTrajectory::thesis_4_9(const Eigen::Vector3d& start_m) {
  using std::numbers::pi;
  return SinusoidTrajectory(
      start_m, Eigen::Vector3d::Zero(),
      {std::vector<SinusoidTerm>{{0.015, pi / 20, 0.0}}, std::vector<SinusoidTerm>{{0.045, 2 * pi / 20, 0.0}},
       std::vector<SinusoidTerm>{{0.030, 2 * pi / 20, 0.0}}});
}

SinusoidTrajectory SinusoidTrajectory::thesis_4_15(const Eigen::Vector3d& start_m) {
  using std::numbers::pi;
  // 66 cos(x) - 66 = 66 sin(x + pi/2) - 66
  return SinusoidTrajectory(
      start_m, Eigen::Vector3d(0.0, -0.066, 0.0),
      {std::vector<SinusoidTerm>{{0.015, pi / 20, 0.0}}, std::vector<SinusoidTerm>{{0.066, 2 * pi / 20, pi / 2}},
       std::vector<SinusoidTerm>{{0.030, 2 * pi / 20, 0.0}}});
}

}  // namespace holotrack::task
