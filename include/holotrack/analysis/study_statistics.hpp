#pragma once
// Statistics of a robustness study per grid point (docs/study.md): mean, sample standard deviation and the 95 %
// Student-t interval of the mean; the Pareto set (eqs 3.72-3.74) of the points' mean (W_b, W_r) and its stability,
// the share of bootstrap resamples (each point's seeds drawn with replacement, keyed_uniform with a fixed seed) in
// which the point is non-dominated.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace holotrack::analysis {

struct SampleStats {
  int n = 0;
  double mean = 0, std = 0;  // std with n - 1 (NaN for n < 2)
  double lo = 0, hi = 0;     // mean -+ t_{0.975, n-1} std / sqrt(n)
};
SampleStats sample_stats(std::span<const double> values);

// The p-quantile of Student's t with df degrees of freedom (0 < p < 1, df >= 1), by bisection on the CDF
// (regularised incomplete beta function, continued fraction); |error| < 1e-10.
double student_t_quantile(double p, double df);

// samples[p] = the (W_b, W_r) of each seed of point p (all points the same count). The share, per point, of the
// `resamples` bootstrap resamples in which the point's resampled mean is non-dominated. Resample b draws point
// p's i-th value as samples[p][floor(n u)], u = keyed_uniform(seed, b, p, i).
std::vector<double> pareto_stability(const std::vector<std::vector<std::array<double, 2>>>& samples, int resamples,
                                     std::uint64_t seed);

}  // namespace holotrack::analysis
