#include "holotrack/analysis/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <thread>

namespace holotrack::analysis {

std::vector<control::MethodSpec> alpha_grid(const control::MethodSpec& sqp_block, std::span<const double> alpha) {
  std::vector<control::MethodSpec> jobs;
  for (const double a : alpha) {
    jobs.push_back(sqp_block);
    jobs.back().sqp.alpha = a;  // eq 3.83
  }
  return jobs;
}

std::vector<control::MethodSpec> gain_grid(const control::MethodSpec& kc_block, std::span<const double> k_b,
                                           std::span<const double> k_r) {
  std::vector<control::MethodSpec> jobs;
  for (const double kb : k_b)
    for (const double kr : k_r) {
      jobs.push_back(kc_block);
      jobs.back().kc.k_b = kb;  // eq 3.15
      jobs.back().kc.k_r = kr;  // eq 3.16
    }
  return jobs;
}

std::vector<control::MethodSpec> qp_weight_grid(const control::MethodSpec& qp_block, std::span<const double> alpha_b,
                                                std::span<const double> alpha_r) {
  std::vector<control::MethodSpec> jobs;
  for (const double ab : alpha_b)
    for (const double ar : alpha_r) {
      jobs.push_back(qp_block);
      jobs.back().qp.alpha_b = ab;  // eq 3.27
      jobs.back().qp.alpha_r = ar;
    }
  return jobs;
}

std::vector<SweepResult> run_sweep(const io::Scenario& scenario, std::span<const control::MethodSpec> jobs, int threads,
                                   const FeasibilityRule& rule, const sim::ControllerFactory& factory,
                                   const SweepProgress& progress, const std::atomic<bool>* stop,
                                   const SweepDone& on_done, const SweepLogDone& log_done) {
  const int total = static_cast<int>(jobs.size());
  std::vector<SweepResult> results(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> failed{false};
  auto worker = [&] {
    while (!failed.load() && !(stop && stop->load(std::memory_order_relaxed))) {
      const int j = next.fetch_add(1);
      if (j >= total) return;
      const auto index = static_cast<std::size_t>(j);
      try {
        const sim::Log log = sim::run(scenario, jobs[index], factory);
        SweepResult& result = results[index];
        result.method = jobs[index];
        result.metrics = compute_metrics(log);
        result.rejection =
            judge(result.metrics, window_maxima(log, rule.window_start_s, rule.window_end_s), jobs[index].kind, rule);
        if (log_done) log_done(index, result, log);
        if (on_done) on_done(index, result);
      } catch (...) {
        errors[index] = std::current_exception();
        failed.store(true);
      }
      const int finished = done.fetch_add(1) + 1;
      if (progress) progress(finished, total);
    }
  };
  const int workers = std::clamp(threads, 1, std::max(1, total));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
  return results;
}

namespace {

std::vector<std::size_t> feasible_front(std::span<const SweepResult> results, const std::vector<std::size_t>& subset) {
  std::vector<std::size_t> candidates;
  std::vector<Objectives> points;
  for (const std::size_t i : subset)
    if (results[i].feasible()) {
      candidates.push_back(i);
      points.push_back({results[i].metrics.W_b, results[i].metrics.W_r});
    }
  std::vector<std::size_t> front;
  for (const std::size_t k : pareto_front(points)) front.push_back(candidates[k]);
  return front;
}

}  // namespace

std::vector<std::size_t> pareto_by_label(std::span<const SweepResult> results) {
  std::map<std::string, std::vector<std::size_t>> by_label;
  for (std::size_t i = 0; i < results.size(); ++i) by_label[results[i].method.label].push_back(i);
  std::vector<std::size_t> front;
  for (const auto& [label, subset] : by_label) {
    const auto part = feasible_front(results, subset);
    front.insert(front.end(), part.begin(), part.end());
  }
  std::sort(front.begin(), front.end());
  return front;
}

std::vector<std::size_t> pareto_overall(std::span<const SweepResult> results) {
  std::vector<std::size_t> all(results.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return feasible_front(results, all);
}

}  // namespace holotrack::analysis
