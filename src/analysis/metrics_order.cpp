// Exact order statistics of the solve times without holding them: radix selection over a SampleStore.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "holotrack/analysis/running_metrics.hpp"

namespace holotrack::analysis {
namespace {

// A key whose unsigned order is the order of the doubles (no NaN): the sign bit flipped for x >= 0, every bit
// for x < 0.
std::uint64_t order_key(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits >> 63) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
}

double from_key(std::uint64_t key) {
  const std::uint64_t bits = (key >> 63) != 0 ? key & ~(std::uint64_t{1} << 63) : ~key;
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// The samples of 0-based ranks `ranks` in ascending order: per rank, 16 bits of the key fixed per pass by
// counting the samples that share the bits fixed so far.
std::vector<double> select(const SampleStore& samples, const std::vector<std::int64_t>& ranks) {
  constexpr int kDigit = 16, kBuckets = 1 << kDigit;
  const std::size_t count = ranks.size();
  std::vector<std::uint64_t> prefix(count, 0);
  std::vector<std::int64_t> rank = ranks;
  std::vector<std::int64_t> histogram(count * kBuckets);
  for (int pass = 0; pass < 64 / kDigit; ++pass) {
    const int shift = 64 - kDigit * (pass + 1);
    const std::uint64_t high_mask = pass == 0 ? 0 : ~std::uint64_t{0} << (shift + kDigit);
    std::fill(histogram.begin(), histogram.end(), 0);
    samples.for_each([&](double x) {
      const std::uint64_t key = order_key(x);
      for (std::size_t r = 0; r < count; ++r)
        if ((key & high_mask) == prefix[r]) ++histogram[r * kBuckets + ((key >> shift) & (kBuckets - 1))];
    });
    for (std::size_t r = 0; r < count; ++r) {
      std::uint64_t digit = 0;
      while (rank[r] >= histogram[r * kBuckets + digit]) rank[r] -= histogram[r * kBuckets + digit++];
      prefix[r] |= digit << shift;
    }
  }
  std::vector<double> out;
  for (const std::uint64_t key : prefix) out.push_back(from_key(key));
  return out;
}

}  // namespace

void MemorySamples::for_each(const std::function<void(double)>& visit) const {
  for (const double v : values_) visit(v);
}

SolveTimeStats solve_time_stats(const SampleStore& samples) {
  SolveTimeStats out;
  const std::int64_t n = samples.size();
  if (n == 0) return out;
  // As solve_time_stats(VectorXd): median (mean of the middle two for an even count), nearest-rank p99, max.
  const auto rank = static_cast<std::int64_t>(std::ceil(0.99 * static_cast<double>(n)));
  const std::int64_t lower_middle = n % 2 == 0 ? n / 2 - 1 : n / 2;
  const std::vector<double> v = select(samples, {lower_middle, n / 2, std::clamp<std::int64_t>(rank, 1, n) - 1, n - 1});
  out.median_us = n % 2 == 1 ? v[1] : 0.5 * (v[0] + v[1]);
  out.p99_us = v[2];
  out.max_us = v[3];
  return out;
}

}  // namespace holotrack::analysis
