#include "support/step_floor.hpp"

#include <algorithm>
#include <chrono>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "support/step_timing.hpp"

namespace holotrack::bench {
namespace {

// Of the first `count` entries (the states a short run reached).
double median(std::vector<double> v, std::size_t count) {
  v.resize(std::max<std::size_t>(count, 1));
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<Eigen::VectorXd> controller_warm_starts(const task::TrackingProblem& problem,
                                                    const control::SqpSettings& settings,
                                                    const std::vector<LoopState>& states) {
  control::SqpController sqp(problem, settings);
  const int n = problem.dof(), nu = settings.horizon * n;
  std::vector<Eigen::VectorXd> starts(states.size(), Eigen::VectorXd(nu));
  control::Command cmd(n);
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k == 0)
      starts[k] = states[k].u_prev.replicate(settings.horizon, 1);
    else
      starts[k] << sqp.plan().tail(nu - n), sqp.plan().tail(n);
    sqp.step(states[k].theta, states[k].t_s, states[k].u_prev, cmd);
  }
  return starts;
}

void time_step_floor(benchmark::State& state, const task::TrackingProblem& problem,
                     const control::SqpSettings& settings, const std::vector<LoopState>& states,
                     const std::vector<Eigen::VectorXd>& starts) {
  control::HorizonProblem nlp(problem, settings);
  const int nu = nlp.variables(), m = nlp.equalities(), r = nlp.rows(), p = nlp.inequalities();
  solvers::DenseQp qp(nu, m, r + p);
  qp.settings().check_finite = false;
  qp.settings().compute_residuals = false;
  Eigen::MatrixXd B = settings.horizon_metric * Eigen::MatrixXd::Identity(nu, nu), jac(m, nu), hjac(p, nu);
  nlp.add_constant_hessian(B);
  solvers::LowerInverseFactor factor(nu);
  factor.factorise(B);
  Eigen::VectorXd lower(nu), upper(nu), u(nu), grad(nu), c(m), h(p), neg_c(m), d(nu), d_lower(nu), d_upper(nu);
  Eigen::VectorXd row_x(r), row_lower(r), row_upper(r);
  std::vector<double> start_violation(states.size(), 0.0), first_step(states.size(), 0.0);
  StepTimer timer;
  std::size_t k = 0;
  long start_feasible = 0, steps = 0;
  double qp_us = 0.0, qp_active = 0.0, qp_changes = 0.0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    timer.time([&] {
      nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
      u = starts[k].cwiseMax(lower).cwiseMin(upper);
      double f = nlp.evaluate_all(u, grad, c, jac, h, hjac);
      start_violation[k] = c.lpNorm<Eigen::Infinity>();
      start_feasible += start_violation[k] <= settings.tolerance;
      neg_c = -c;
      d_lower = lower - u;
      d_upper = upper - u;
      row_x.noalias() = nlp.row_matrix() * u;
      row_lower = nlp.row_lower() - row_x;
      row_upper = nlp.row_upper() - row_x;
      const auto qp_start = std::chrono::steady_clock::now();
      const solvers::QpInfo info = qp.solve_with_inverse_factor(factor.matrix(), B, grad, jac, neg_c, nlp.row_matrix(),
                                                                row_lower, row_upper, d_lower, d_upper, d);
      qp_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - qp_start).count();
      qp_active += info.active_count;
      qp_changes += info.iterations;
      first_step[k] = d.lpNorm<Eigen::Infinity>();
      u += d;
      f += nlp.evaluate_all(u, grad, c, jac, h, hjac);
      benchmark::DoNotOptimize(f);
    });
    benchmark::DoNotOptimize(u.data());
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["qp_mean_us"] = qp_us / double(steps);
  state.counters["qp_active_mean"] = qp_active / double(steps);
  state.counters["qp_changes_mean"] = qp_changes / double(steps);
  state.counters["start_feasible_fraction"] = double(start_feasible) / double(steps);
  const std::size_t visited = std::min<std::size_t>(std::size_t(steps), states.size());
  state.counters["start_violation_median"] = median(start_violation, visited);
  state.counters["first_step_median"] = median(first_step, visited);
  state.counters["first_step_min"] =
      *std::min_element(first_step.begin(), first_step.begin() + std::ptrdiff_t(visited));
}

}  // namespace holotrack::bench
