// The study's statistics against independent computations: the mean and the pairwise form of the sample
// variance, Student-t quantiles against published tables and against the density integrated numerically, and the
// bootstrap stability of the Pareto set against a direct count with an O(P^2) dominance check.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "holotrack/analysis/study.hpp"
#include "holotrack/analysis/study_statistics.hpp"

namespace holotrack::analysis {
namespace {

TEST(StudyStatistics, MeanStdAndIntervalMatchABruteForceComputation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(3.0, 2.0);
  for (const int n : {2, 3, 5, 11, 50}) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = normal(rng);
    long double sum = 0.0L, pairs = 0.0L;
    for (int i = 0; i < n; ++i) {
      sum += x[i];
      for (int j = i + 1; j < n; ++j) pairs += (x[i] - x[j]) * (x[i] - x[j]);
    }
    const double mean = static_cast<double>(sum / n);
    const double std = std::sqrt(static_cast<double>(pairs / (static_cast<long double>(n) * (n - 1))));
    // t_{0.975, n-1} from standard tables of Student's t (7 significant digits).
    const double table = n == 2 ? 12.706205 : n == 3 ? 4.302653 : n == 5 ? 2.776445 : n == 11 ? 2.228139 : 2.009575;
    const SampleStats s = sample_stats(x);
    // Sums of <= 50 values of order 10: rounding ~1e-14; the table has 6-7 digits (1e-6 relative).
    EXPECT_EQ(s.n, n);
    EXPECT_NEAR(s.mean, mean, 1e-12);
    EXPECT_NEAR(s.std, std, 1e-12);
    const double half = table * std / std::sqrt(static_cast<double>(n));
    EXPECT_NEAR(s.lo, mean - half, 1e-6 * half);
    EXPECT_NEAR(s.hi, mean + half, 1e-6 * half);
  }
}

TEST(StudyStatistics, OneValueHasNoSpreadAndNoValueNoMean) {
  const std::vector<double> one{4.0};
  EXPECT_EQ(sample_stats(one).mean, 4.0);
  EXPECT_TRUE(std::isnan(sample_stats(one).std));
  EXPECT_TRUE(std::isnan(sample_stats(std::vector<double>{}).mean));
}

TEST(StudyStatistics, TQuantileInvertsTheNumericallyIntegratedDensity) {
  for (const double df : {1.0, 2.0, 4.0, 9.0, 30.0}) {
    for (const double p : {0.6, 0.9, 0.975, 0.995}) {
      const double t = student_t_quantile(p, df);
      // Simpson's rule of the t density on [0, t], 20000 panels: error ~1e-12 for these smooth densities.
      const double c = std::exp(std::lgamma(0.5 * (df + 1)) - std::lgamma(0.5 * df)) / std::sqrt(df * M_PI);
      auto f = [&](double x) { return c * std::pow(1.0 + x * x / df, -0.5 * (df + 1)); };
      const int panels = 20000;
      const double h = t / panels;
      double integral = f(0.0) + f(t);
      for (int i = 1; i < panels; ++i) integral += (i % 2 ? 4.0 : 2.0) * f(i * h);
      integral *= h / 3.0;
      EXPECT_NEAR(0.5 + integral, p, 1e-9) << "df " << df << " p " << p;
    }
  }
}

// Point p's bootstrap mean in resample b, drawn as pareto_stability documents.
std::array<double, 2> resampled_mean(const std::vector<std::array<double, 2>>& v, int b, std::size_t p,
                                     std::uint64_t seed) {
  std::array<double, 2> sum{0, 0};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double u = keyed_uniform(seed, static_cast<std::uint64_t>(b), p, i);
    const auto& x = v[std::min(v.size() - 1, static_cast<std::size_t>(u * v.size()))];
    sum[0] += x[0];
    sum[1] += x[1];
  }
  return {sum[0] / v.size(), sum[1] / v.size()};
}

TEST(StudyStatistics, ParetoStabilityEqualsADirectCount) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<std::vector<std::array<double, 2>>> samples(9);
  for (std::size_t p = 0; p < samples.size(); ++p) {
    const double a = static_cast<double>(p) / 8.0;  // a front (a, 1 - a) blurred by noise, and a dominated point
    for (int i = 0; i < 6; ++i)
      samples[p].push_back(p == 8 ? std::array<double, 2>{-5 + noise(rng), -5 + noise(rng)}
                                  : std::array<double, 2>{a + noise(rng), 1 - a + noise(rng)});
  }
  const int resamples = 300;
  const std::uint64_t seed = 5;
  const auto stability = pareto_stability(samples, resamples, seed);
  std::vector<int> count(samples.size(), 0);
  for (int b = 0; b < resamples; ++b) {
    std::vector<std::array<double, 2>> means;
    for (std::size_t p = 0; p < samples.size(); ++p) means.push_back(resampled_mean(samples[p], b, p, seed));
    for (std::size_t p = 0; p < means.size(); ++p) {
      bool dominated = false;
      for (std::size_t q = 0; q < means.size(); ++q)
        dominated = dominated || (means[q][0] >= means[p][0] && means[q][1] >= means[p][1] &&
                                  (means[q][0] > means[p][0] || means[q][1] > means[p][1]));
      count[p] += dominated ? 0 : 1;
    }
  }
  for (std::size_t p = 0; p < samples.size(); ++p)
    EXPECT_EQ(stability[p], static_cast<double>(count[p]) / resamples) << "point " << p;
  EXPECT_EQ(stability[8], 0.0);  // 17 std below every other point: never non-dominated
  double total = 0;
  for (const double s : stability) total += s;
  EXPECT_GT(total, 1.0);  // a front of several points
}

TEST(StudyStatistics, KeyedUniformIsUniformAndKeyed) {
  // 100000 draws: the mean within 4 sigma (sigma = 1/sqrt(12 * 1e5) ~ 9e-4) of 1/2; a change of any word changes it.
  double sum = 0;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const double u = keyed_uniform(1, 2, 3, i);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 4 * 9.2e-4);
  EXPECT_NE(keyed_uniform(1, 2, 3, 4), keyed_uniform(1, 2, 4, 3));
  EXPECT_NE(keyed_uniform(1, 2, 3, 4), keyed_uniform(2, 2, 3, 4));
  EXPECT_EQ(keyed_uniform(1, 2, 3, 4), keyed_uniform(1, 2, 3, 4));
}

}  // namespace
}  // namespace holotrack::analysis
