// The distance part of the metrics: how close each body came to each obstacle.
#include <algorithm>

#include "holotrack/analysis/metrics.hpp"

namespace holotrack::analysis {

// A row counts as below d_s when a pair is closer than d_s by more than this (m): the velocity damper approaches d_s
// asymptotically and the SQP meets d >= d_s to its tolerance, so rounding must not count.
constexpr double kBelowTolerance_m = 1e-4;

ObstacleMetrics compute_obstacle_metrics(const sim::Log& log) {
  ObstacleMetrics m;
  m.names = log.distance_names;
  m.required_m = log.min_distance_m;
  const auto pairs = log.distance_m.rows();
  if (pairs == 0 || log.rows() == 0) return m;
  for (Eigen::Index k = 0; k < pairs; ++k) m.min_distance_m.push_back(log.distance_m.row(k).minCoeff());
  m.min_over_pairs_m = *std::min_element(m.min_distance_m.begin(), m.min_distance_m.end());
  for (int r = 0; r < log.rows(); ++r)
    if (log.distance_m.col(r).minCoeff() < m.required_m - kBelowTolerance_m) ++m.rows_below_required;
  return m;
}

}  // namespace holotrack::analysis
