// The plants against closed forms: exact integration of theta' = u (ideal), the first-order velocity loop's step
// response, latency as an exact shift, encoder quantisation, noise statistics, the accuracy disturbance's bounds,
// hard limits, and determinism for a seed.
#include "holotrack/sim/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/sim/kinematic_plant.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

model::JointLimits wide_limits(int n) {
  return {Eigen::VectorXd::Constant(n, -100.0), Eigen::VectorXd::Constant(n, 100.0), Eigen::VectorXd::Constant(n, 4.0)};
}

TEST(IdealPlant, IntegratesThetaDotEqualsUExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(-2.0, 2.0);
  const int n = 7;
  sim::IdealPlant plant(n);
  Eigen::VectorXd theta0 = Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); });
  plant.reset(theta0);
  Eigen::VectorXd expected = theta0;
  const double T = 0.05;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); });
    plant.apply(u, T);
    expected += T * u;
  }
  // Same sums in the same order: equal to the last bit; allow 1e-13 for a different evaluation order.
  EXPECT_LT((plant.true_theta() - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(plant.measured_theta(), plant.true_theta());
  EXPECT_NEAR(plant.time_s(), 200 * T, 1e-12);
  EXPECT_THROW(plant.reset(Eigen::VectorXd::Zero(3)), Error);
}

sim::KinematicPlantSettings lag_only(double bandwidth_hz, int substeps) {
  sim::KinematicPlantSettings s;
  s.bandwidth_hz = bandwidth_hz;
  s.substeps = substeps;
  return s;
}

TEST(KinematicPlant, StepResponseMatchesFirstOrderClosedForm) {
  // theta'' = a (U - theta'), theta'(0) = 0: theta' = U (1 - e^{-a t}), theta = U (t - (1 - e^{-a t}) / a).
  const int n = 3;
  const double T = 0.05, U = 1.3;
  for (const double f : {1.0, 2.5, 10.0}) {
    for (const int substeps : {1, 10, 37}) {
      sim::KinematicPlant plant(wide_limits(n), lag_only(f, substeps), T);
      plant.reset(Eigen::VectorXd::Zero(n));
      const Eigen::Vector3d u(U, -0.5 * U, 0.0);
      const double a = 2 * pi * f;
      double worst_theta = 0.0, worst_velocity = 0.0;
      for (int k = 1; k <= 60; ++k) {
        plant.apply(u, T);
        const double t = k * T;
        for (int i = 0; i < n; ++i) {
          const double theta = u[i] * (t - (1 - std::exp(-a * t)) / a);
          const double velocity = u[i] * (1 - std::exp(-a * t));
          worst_theta = std::max(worst_theta, std::abs(plant.true_theta()[i] - theta));
          worst_velocity = std::max(worst_velocity, std::abs(plant.true_velocity()[i] - velocity));
        }
      }
      // The integration is the exact exponential solution: only rounding of <= 60 * 37 sub-steps remains.
      EXPECT_LT(worst_theta, 1e-12) << "f " << f << " substeps " << substeps;
      EXPECT_LT(worst_velocity, 1e-12) << "f " << f << " substeps " << substeps;
    }
  }
}

TEST(KinematicPlant, WholePeriodLatencyShiftsTheResponseByExactlyKPeriods) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  const int n = 4, steps = 80;
  const double T = 0.02;
  std::vector<Eigen::VectorXd> commands;
  for (int k = 0; k < steps; ++k) commands.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); }));
  const Eigen::VectorXd theta0 = Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); });
  sim::KinematicPlant prompt(wide_limits(n), lag_only(4.0, 8), T);
  prompt.reset(theta0);
  std::vector<Eigen::VectorXd> reference{theta0};
  for (const auto& u : commands) {
    prompt.apply(u, T);
    reference.push_back(prompt.true_theta());
  }
  for (const int k : {1, 2, 5}) {
    auto settings = lag_only(4.0, 8);
    settings.latency_s = k * T;
    sim::KinematicPlant late(wide_limits(n), settings, T);
    late.reset(theta0);
    for (int j = 0; j < steps; ++j) {
      late.apply(commands[static_cast<std::size_t>(j)], T);
      // After j + 1 periods the delayed arm is where the prompt one was after j + 1 - k.
      const int shifted = std::max(0, j + 1 - k);
      // Same operations on the same numbers once the delayed command arrives (the rest before is exact): 1e-14.
      EXPECT_LT((late.true_theta() - reference[static_cast<std::size_t>(shifted)]).cwiseAbs().maxCoeff(), 1e-14)
          << "k " << k << " period " << j;
    }
  }
}

TEST(KinematicPlant, FractionalLatencyDelaysAStepByExactlyL) {
  // A constant command U from t = 0, delayed by L = 2.4 T: theta' = U (1 - e^{-a (t - L)}) for t >= L, 0 before.
  const int n = 2;
  const double T = 0.05, f = 3.0, L = 2.4 * T, a = 2 * pi * f;
  auto settings = lag_only(f, 5);
  settings.latency_s = L;
  sim::KinematicPlant plant(wide_limits(n), settings, T);
  plant.reset(Eigen::VectorXd::Zero(n));
  const Eigen::Vector2d u(0.8, -1.1);
  for (int k = 1; k <= 40; ++k) {
    plant.apply(u, T);
    const double tau = std::max(0.0, k * T - L);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(plant.true_velocity()[i], u[i] * (1 - std::exp(-a * tau)), 1e-12) << "period " << k;
      EXPECT_NEAR(plant.true_theta()[i], u[i] * (tau - (1 - std::exp(-a * tau)) / a), 1e-12) << "period " << k;
    }
  }
}

TEST(KinematicPlant, QuantisedMeasurementIsWithinHalfAResolution) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  const int n = 7;
  auto settings = lag_only(5.0, 4);
  settings.encoder_resolution_rad = 2 * pi / 4096;  // a 12-bit encoder
  sim::KinematicPlant plant(wide_limits(n), settings, 0.01);
  plant.reset(Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); }));
  const double q = settings.encoder_resolution_rad;
  double worst = 0.0, worst_grid = 0.0;
  for (int k = 0; k < 500; ++k) {
    plant.apply(Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); }), 0.01);
    for (int i = 0; i < n; ++i) {
      worst = std::max(worst, std::abs(plant.measured_theta()[i] - plant.true_theta()[i]));
      const double counts = plant.measured_theta()[i] / q;
      worst_grid = std::max(worst_grid, std::abs(counts - std::round(counts)));
    }
  }
  // Rounding to the nearest count: |error| <= q/2, plus the rounding of q * round(x / q) (~1e-16 rad).
  EXPECT_LE(worst, q / 2 + 1e-15);
  EXPECT_GT(worst, 0.4 * q);    // the quantisation is really there
  EXPECT_LT(worst_grid, 1e-9);  // measured values are whole counts
}

TEST(KinematicPlant, AngleNoiseHasTheRequestedMeanAndDeviation) {
  const int n = 7, steps = 2000;
  auto settings = lag_only(5.0, 2);
  settings.angle_noise_rad = 0.003;
  settings.seed = 42;
  sim::KinematicPlant plant(wide_limits(n), settings, 0.05);
  plant.reset(Eigen::VectorXd::Constant(n, 0.3));
  std::vector<double> samples;
  for (int k = 0; k < steps; ++k) {
    plant.apply(Eigen::VectorXd::Zero(n), 0.05);  // at rest: measured - true is the noise alone
    for (int i = 0; i < n; ++i) samples.push_back(plant.measured_theta()[i] - plant.true_theta()[i]);
  }
  const double N = static_cast<double>(samples.size());
  double mean = 0.0;
  for (double s : samples) mean += s;
  mean /= N;
  double var = 0.0, lag1 = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    var += (samples[k] - mean) * (samples[k] - mean);
    if (k + 1 < samples.size()) lag1 += (samples[k] - mean) * (samples[k + 1] - mean);
  }
  const double sd = std::sqrt(var / (N - 1));
  const double sigma = settings.angle_noise_rad;
  // 4-sigma bounds of the estimators for N Gaussian samples: mean sigma/sqrt(N), sd sigma/sqrt(2N), lag-1
  // autocorrelation 1/sqrt(N) (white noise).
  EXPECT_LT(std::abs(mean), 4 * sigma / std::sqrt(N));
  EXPECT_LT(std::abs(sd - sigma), 4 * sigma / std::sqrt(2 * N));
  EXPECT_LT(std::abs(lag1 / var), 4 / std::sqrt(N));
}

TEST(KinematicPlant, SameSeedIsBitIdenticalAndResetRestartsTheSequence) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  const int n = 5;
  auto settings = lag_only(6.0, 3);
  settings.angle_noise_rad = 0.01;
  settings.encoder_resolution_rad = 1e-4;
  settings.latency_s = 0.013;
  settings.position_disturbance_m = 0.005;
  settings.seed = 99;
  std::vector<Eigen::VectorXd> commands;
  for (int k = 0; k < 100; ++k) commands.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return u01(rng); }));
  auto trace = [&](sim::KinematicPlant& plant) {
    plant.reset(Eigen::VectorXd::Constant(n, 0.1));
    Eigen::MatrixXd out(3 * n + 3, 100);
    for (int k = 0; k < 100; ++k) {
      plant.apply(commands[static_cast<std::size_t>(k)], 0.01);
      out.col(k) << plant.true_theta(), plant.measured_theta(), plant.true_velocity(), plant.tip_offset_m();
    }
    return out;
  };
  sim::KinematicPlant a(wide_limits(n), settings, 0.01), b(wide_limits(n), settings, 0.01);
  const Eigen::MatrixXd first = trace(a);
  EXPECT_TRUE(first == trace(b));  // bitwise
  EXPECT_TRUE(first == trace(a));  // reset restarts the noise
  settings.seed = 100;
  sim::KinematicPlant c(wide_limits(n), settings, 0.01);
  EXPECT_FALSE(first == trace(c));
}

TEST(KinematicPlant, TipDisturbanceIsBoundedAndSlow) {
  auto settings = lag_only(5.0, 1);
  settings.position_disturbance_m = 0.005;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(test::scaled_count(20)); ++seed) {
    settings.seed = seed;
    sim::KinematicPlant plant(wide_limits(2), settings, 0.05);
    double peak = 0.0, peak_rate = 0.0;
    const double h = 0.01;
    for (int k = 0; k <= 20000; ++k) {  // 200 s
      const Eigen::Vector3d d = plant.tip_offset_at(k * h);
      peak = std::max(peak, d.cwiseAbs().maxCoeff());
      if (k > 0) peak_rate = std::max(peak_rate, ((d - plant.tip_offset_at((k - 1) * h)) / h).cwiseAbs().maxCoeff());
    }
    // sum c_k = 1 bounds each axis by the amplitude; frequencies <= 0.5 Hz bound the rate by 2 pi 0.5 a.
    EXPECT_LE(peak, settings.position_disturbance_m * (1 + 1e-12));
    EXPECT_GT(peak, 0.3 * settings.position_disturbance_m);  // it does reach a sizeable part of a
    EXPECT_LE(peak_rate, 2 * pi * 0.5 * settings.position_disturbance_m * (1 + 1e-9));
  }
}

TEST(KinematicPlant, JointsStopAtTheirHardLimits) {
  model::JointLimits limits{Eigen::Vector2d(-0.5, -0.2), Eigen::Vector2d(0.5, 0.2), Eigen::Vector2d(4.0, 4.0)};
  sim::KinematicPlant plant(limits, lag_only(10.0, 10), 0.05);
  plant.reset(Eigen::Vector2d(0.4, -0.1));
  for (int k = 0; k < 40; ++k) plant.apply(Eigen::Vector2d(2.0, -2.0), 0.05);
  EXPECT_EQ(plant.true_theta()[0], 0.5);
  EXPECT_EQ(plant.true_theta()[1], -0.2);
  EXPECT_LE(plant.true_velocity()[0], 0.0);
  EXPECT_GE(plant.true_velocity()[1], 0.0);
  // And it leaves the limit again when commanded away: one period of -1 rad/s from rest moves it inwards.
  plant.apply(Eigen::Vector2d(-1.0, 1.0), 0.05);
  EXPECT_LT(plant.true_theta()[0], 0.5);
  EXPECT_GT(plant.true_theta()[1], -0.2);
}

TEST(KinematicPlant, InvalidSettingsThrowNamingTheKey) {
  auto bad = lag_only(0.0, 10);
  try {
    sim::KinematicPlant plant(wide_limits(2), bad, 0.05);
    FAIL() << "expected holotrack::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "plant.bandwidth_hz");
  }
  auto negative = lag_only(1.0, 10);
  negative.angle_noise_rad = -1.0;
  EXPECT_THROW(sim::KinematicPlant(wide_limits(2), negative, 0.05), Error);
  EXPECT_THROW(sim::KinematicPlant(wide_limits(2), lag_only(1.0, 0), 0.05), Error);
  EXPECT_THROW(sim::KinematicPlant(wide_limits(2), lag_only(1.0, 1), 0.0), Error);
}

}  // namespace
}  // namespace holotrack
