#include "holotrack/analysis/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace holotrack::analysis {

bool dominates(const Objectives& a, const Objectives& b) {
  // eq 3.72 for maximisation: no worse in both, strictly better in one. NaN compares false throughout.
  return a[0] >= b[0] && a[1] >= b[1] && (a[0] > b[0] || a[1] > b[1]);
}

std::vector<std::size_t> pareto_front(std::span<const Objectives> points) {
  std::vector<std::size_t> order;
  order.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isnan(points[i][0]) && !std::isnan(points[i][1])) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (points[a][0] != points[b][0]) return points[a][0] > points[b][0];
    return points[a][1] > points[b][1];
  });
  // Walk groups of equal first objective, best first. A point of a group is dominated by a point of an earlier
  // group whose second objective is >= its own, or by a point of its own group with a larger second objective
  // (the group's first, as groups are sorted by the second objective descending).
  std::vector<std::size_t> front;
  double best_second_before = -std::numeric_limits<double>::infinity();
  bool any_before = false;
  std::size_t g = 0;
  while (g < order.size()) {
    std::size_t end = g;
    while (end < order.size() && points[order[end]][0] == points[order[g]][0]) ++end;
    const double group_best = points[order[g]][1];
    for (std::size_t k = g; k < end; ++k) {
      const double second = points[order[k]][1];
      if (second != group_best) break;
      if (!any_before || second > best_second_before) front.push_back(order[k]);
    }
    if (!any_before || group_best > best_second_before) best_second_before = group_best;
    any_before = true;
    g = end;
  }
  std::sort(front.begin(), front.end());
  return front;
}

}  // namespace holotrack::analysis
