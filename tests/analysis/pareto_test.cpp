// The sort-based non-dominated filter against an O(N^2) check of eq 3.72 on random point sets with ties,
// duplicates, infinities and NaN.
#include "holotrack/analysis/pareto.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "support/models.hpp"

namespace holotrack {
namespace {

using analysis::Objectives;

// Eq 3.74 literally, for maximisation: i is in the set when no j has p_j >= p_i in both and > in one.
std::vector<std::size_t> brute_force(const std::vector<Objectives>& p) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i][0]) || std::isnan(p[i][1])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < p.size() && !dominated; ++j)
      dominated = p[j][0] >= p[i][0] && p[j][1] >= p[i][1] && (p[j][0] > p[i][0] || p[j][1] > p[i][1]);
    if (!dominated) out.push_back(i);
  }
  return out;
}

TEST(Pareto, DominanceIsStrictInOneObjective) {
  EXPECT_TRUE(analysis::dominates({2, 1}, {1, 1}));
  EXPECT_TRUE(analysis::dominates({1, 2}, {1, 1}));
  EXPECT_FALSE(analysis::dominates({1, 1}, {1, 1}));  // equal points do not dominate each other
  EXPECT_FALSE(analysis::dominates({2, 0}, {1, 1}));
  EXPECT_FALSE(analysis::dominates({std::nan(""), 5}, {1, 1}));
}

TEST(Pareto, SmallCasesByHand) {
  EXPECT_TRUE(analysis::pareto_front(std::vector<Objectives>{}).empty());
  EXPECT_EQ(analysis::pareto_front(std::vector<Objectives>{{1, 1}}), (std::vector<std::size_t>{0}));
  // A staircase with a dominated point inside and a duplicate of a front point.
  const std::vector<Objectives> p{{1, 5}, {2, 4}, {1.5, 3}, {4, 1}, {2, 4}, {3, 4}};
  EXPECT_EQ(analysis::pareto_front(p), (std::vector<std::size_t>{0, 3, 5}));
  // Equal first objectives: only the best second survives, duplicates of it all.
  const std::vector<Objectives> q{{1, 1}, {1, 3}, {1, 3}, {1, 2}};
  EXPECT_EQ(analysis::pareto_front(q), (std::vector<std::size_t>{1, 2}));
}

TEST(Pareto, MatchesBruteForceOnRandomSets) {
  std::mt19937 rng(2024);
  const int cases = test::scaled_count(400);
  const double inf = std::numeric_limits<double>::infinity();
  for (int c = 0; c < cases; ++c) {
    std::uniform_int_distribution<int> size(0, 200), kind(0, 3);
    const int n = size(rng);
    const int mode = kind(rng);
    std::uniform_int_distribution<int> small(0, mode == 0 ? 3 : 12);  // few distinct values: many ties
    std::normal_distribution<double> g;
    std::vector<Objectives> p;
    for (int i = 0; i < n; ++i) {
      Objectives o;
      if (mode <= 1) {
        o = {double(small(rng)), double(small(rng))};
      } else if (mode == 2) {
        const double x = g(rng);
        o = {x, -x + 0.1 * g(rng)};  // an anti-correlated cloud: large fronts
      } else {
        o = {g(rng), g(rng)};
        if (i % 17 == 3) o[0] = std::nan("");
        if (i % 23 == 5) o[1] = -inf;
        if (i % 29 == 7) o[0] = inf;
      }
      p.push_back(o);
      if (i % 9 == 0 && !p.empty()) p.push_back(p[static_cast<std::size_t>(i) / 2]);  // duplicates
    }
    ASSERT_EQ(analysis::pareto_front(p), brute_force(p)) << "case " << c << " mode " << mode << " size " << p.size();
  }
}

}  // namespace
}  // namespace holotrack
