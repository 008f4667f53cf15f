#include "holotrack/sim/kinematic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "holotrack/error.hpp"

namespace holotrack::sim {
namespace {

using std::numbers::pi;

// SplitMix64: independent streams (noise, disturbance) from one seed.
std::uint64_t mix(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Uniform in (0, 1) from the 53 high bits (std::mt19937_64 is fully specified, so this is portable).
double uniform_open(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }

void require(bool ok, const std::string& source, const std::string& key, const std::string& expected, double got) {
  if (!ok) throw Error({source, 0, key}, "expected " + expected + ", got " + std::to_string(got));
}

}  // namespace

void KinematicPlantSettings::validate(const std::string& source, const std::string& key) const {
  require(std::isfinite(bandwidth_hz) && bandwidth_hz > 0.0, source, key + ".bandwidth_hz", "a bandwidth > 0 Hz",
          bandwidth_hz);
  require(substeps >= 1 && substeps <= 100000, source, key + ".substeps", "1 to 100000 sub-steps", substeps);
  require(std::isfinite(latency_s) && latency_s >= 0.0, source, key + ".latency_s", "a latency >= 0 s", latency_s);
  require(std::isfinite(encoder_resolution_rad) && encoder_resolution_rad >= 0.0, source,
          key + ".encoder_resolution_rad", "a resolution >= 0 rad", encoder_resolution_rad);
  require(std::isfinite(angle_noise_rad) && angle_noise_rad >= 0.0, source, key + ".angle_noise_rad",
          "a standard deviation >= 0 rad", angle_noise_rad);
  require(std::isfinite(position_disturbance_m) && position_disturbance_m >= 0.0, source,
          key + ".position_disturbance_m", "an amplitude >= 0 m", position_disturbance_m);
}

KinematicPlant::KinematicPlant(const model::JointLimits& limits, const KinematicPlantSettings& settings,
                               double period_s)
    : limits_(limits), settings_(settings) {
  settings_.validate("", "plant");
  require(std::isfinite(period_s) && period_s > 0.0, "", "period_s", "a period > 0 s", period_s);
  const auto n = limits.position_lower.size();
  if (limits.position_upper.size() != n || limits.velocity_max.size() != n)
    throw Error({"", 0, "limits"}, "expected position and velocity limits of the same size");
  theta_ = Eigen::VectorXd::Zero(n);
  theta_dot_ = Eigen::VectorXd::Zero(n);
  measured_ = Eigen::VectorXd::Zero(n);
  commands_ = CommandDelay(static_cast<int>(n), settings_.latency_s, period_s);

  std::mt19937_64 rng(mix(settings_.seed, 2));
  for (auto& axis : disturbance_) {
    double total = 0.0;
    for (auto& term : axis) {
      term.weight = 0.5 + 0.5 * uniform_open(rng);
      term.frequency_hz = 0.05 + 0.45 * uniform_open(rng);
      term.phase_rad = 2.0 * pi * uniform_open(rng);
      total += term.weight;
    }
    for (auto& term : axis) term.weight /= total;  // sum c_k = 1: |d_axis| <= a
  }
}

void KinematicPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) {
  if (theta0_rad.size() != theta_.size())
    throw Error({"", 0, "start"}, "expected " + std::to_string(theta_.size()) + " joint angles, got " +
                                      std::to_string(theta0_rad.size()));
  if (!theta0_rad.allFinite()) throw Error({"", 0, "start"}, "expected finite joint angles, got NaN or infinity");
  theta_ = theta0_rad;
  theta_dot_.setZero();
  commands_.reset();
  clock_.reset();
  noise_rng_.seed(mix(settings_.seed, 1));
  has_spare_ = false;
  measure();
}

void KinematicPlant::apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return;
  commands_.push(u_radps);
  const CommandDelay::Split delay = commands_.split(period_s);
  const int older = delay.older, newer = delay.newer;
  const double switch_s = delay.older_fraction * period_s;

  const int substeps = settings_.substeps;
  for (int s = 0; s < substeps; ++s) {
    const double a = period_s * s / substeps;
    const double b = s + 1 == substeps ? period_s : period_s * (s + 1) / substeps;
    if (a < switch_s && switch_s < b) {
      integrate(older, switch_s - a);
      integrate(newer, b - switch_s);
    } else {
      integrate(b <= switch_s ? older : newer, b - a);
    }
  }
  clock_.advance(period_s);
  measure();
}

void KinematicPlant::integrate(int history_column, double duration_s) noexcept {
  // theta'' = a (c - theta'), a = 2 pi f, c constant: theta' = c + (theta'_0 - c) e^{-a h},
  // theta = theta_0 + c h + (theta'_0 - c)(1 - e^{-a h}) / a (exact).
  const double rate = 2.0 * pi * settings_.bandwidth_hz;
  const double decay = std::exp(-rate * duration_s);
  const double gain = -std::expm1(-rate * duration_s) / rate;
  for (Eigen::Index i = 0; i < theta_.size(); ++i) {
    const double c = commands_.command(i, history_column);
    const double dv = theta_dot_[i] - c;
    theta_[i] += c * duration_s + dv * gain;
    theta_dot_[i] = c + dv * decay;
    // A real arm stops at its hard limits.
    if (theta_[i] > limits_.position_upper[i]) {
      theta_[i] = limits_.position_upper[i];
      theta_dot_[i] = std::min(theta_dot_[i], 0.0);
    } else if (theta_[i] < limits_.position_lower[i]) {
      theta_[i] = limits_.position_lower[i];
      theta_dot_[i] = std::max(theta_dot_[i], 0.0);
    }
  }
}

double KinematicPlant::gaussian() noexcept {
  // Box-Muller: two independent standard normals per pair of uniforms.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniform_open(noise_rng_)));
  const double angle = 2.0 * pi * uniform_open(noise_rng_);
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

void KinematicPlant::measure() noexcept {
  const double sigma = settings_.angle_noise_rad, step = settings_.encoder_resolution_rad;
  for (Eigen::Index i = 0; i < theta_.size(); ++i) {
    double x = theta_[i];
    if (sigma > 0.0) x += sigma * gaussian();
    if (step > 0.0) x = step * std::round(x / step);
    measured_[i] = x;
  }
}

Eigen::Vector3d KinematicPlant::tip_offset_at(double t_s) const noexcept {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  const double a = settings_.position_disturbance_m;
  if (a == 0.0) return d;
  for (int axis = 0; axis < 3; ++axis)
    for (const auto& term : disturbance_[static_cast<std::size_t>(axis)])
      d[axis] += a * term.weight * std::sin(2.0 * pi * term.frequency_hz * t_s + term.phase_rad);
  return d;
}

}  // namespace holotrack::sim
