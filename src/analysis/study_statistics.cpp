#include "holotrack/analysis/study_statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "holotrack/analysis/pareto.hpp"
#include "holotrack/analysis/study.hpp"

namespace holotrack::analysis {
namespace {

// Continued fraction of the incomplete beta function (modified Lentz).
double beta_fraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return h;
}

// I_x(a, b), the regularised incomplete beta function.
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double df) {
  const double tail = 0.5 * incomplete_beta(0.5 * df, 0.5, df / (df + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

}  // namespace

double student_t_quantile(double p, double df) {
  double lo = -1e6, hi = 1e6;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleStats sample_stats(std::span<const double> values) {
  SampleStats s;
  s.n = static_cast<int>(values.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (s.n == 0) return {0, nan, nan, nan, nan};
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.std = s.lo = s.hi = nan;
    return s;
  }
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(squares / (s.n - 1));
  const double half = student_t_quantile(0.975, s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
  s.lo = s.mean - half;
  s.hi = s.mean + half;
  return s;
}

std::vector<double> pareto_stability(const std::vector<std::vector<std::array<double, 2>>>& samples, int resamples,
                                     std::uint64_t seed) {
  const std::size_t points = samples.size();
  std::vector<double> share(points, 0.0);
  if (points == 0 || resamples <= 0) return share;
  std::vector<Objectives> means(points);
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t p = 0; p < points; ++p) {
      const auto& values = samples[p];
      const std::size_t n = values.size();
      Objectives sum{0.0, 0.0};
      for (std::size_t i = 0; i < n; ++i) {
        const double u = keyed_uniform(seed, static_cast<std::uint64_t>(b), p, i);
        const auto& v = values[std::min(n - 1, static_cast<std::size_t>(std::floor(u * static_cast<double>(n))))];
        sum[0] += v[0];
        sum[1] += v[1];
      }
      means[p] = {sum[0] / static_cast<double>(n), sum[1] / static_cast<double>(n)};
    }
    for (const std::size_t p : pareto_front(means)) share[p] += 1.0;
  }
  for (double& s : share) s /= resamples;
  return share;
}

}  // namespace holotrack::analysis
