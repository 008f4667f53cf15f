#pragma once
// Non-dominated sets (thesis 3.3.4, eqs 3.72-3.74) of points with two objectives to MAXIMISE,
// e.g. (W_b, W_r) of a weight sweep (thesis 4.3: "one solution is a pair W_b and W_r").
// a dominates b (a < b of eq 3.72, written for maximisation): a_i >= b_i for both objectives and
// a_i > b_i for at least one. The Pareto set (eq 3.74) holds the points no other point dominates; equal
// points do not dominate each other, so duplicates of a non-dominated point are all kept.
// (Eq 3.74 as printed, {u* | no u | f(u2) not< f(u1)}, names neither u nor u*; the set meant is
// {u* in U | there is no u in U with u < u*}.) Points with a NaN objective take no part (never in the set,
// never dominating).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace holotrack::analysis {

using Objectives = std::array<double, 2>;

bool dominates(const Objectives& a, const Objectives& b);

// Indices of the non-dominated points, ascending. O(N log N): sort by the first objective descending, then
// sweep keeping the best second objective of strictly better first objectives.
std::vector<std::size_t> pareto_front(std::span<const Objectives> points);

}  // namespace holotrack::analysis
