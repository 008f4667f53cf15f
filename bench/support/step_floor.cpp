#include "support/step_floor.hpp"

#include <algorithm>
#include <chrono>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "support/stage_kkt.hpp"
#include "support/step_timing.hpp"

namespace holotrack::bench {
namespace {

// Of the first `count` entries (the states a short run reached).
double median(std::vector<double> v, std::size_t count) {
  v.resize(std::max<std::size_t>(count, 1));
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The first QP subproblem of a step: the program evaluated at the warm start, and the own dense QP (through the
// inverse factor of B = mu I + the program's constant Hessian) with the step's rows and bounds, as the controller
// poses it.
struct FirstQp {
  FirstQp(const task::TrackingProblem& problem, const control::SqpSettings& settings)
      : nlp(problem, settings),
        nu(nlp.variables()),
        m(nlp.equalities()),
        r(nlp.rows()),
        p(nlp.inequalities()),
        qp(nu, m, r + p),
        B(settings.horizon_metric * Eigen::MatrixXd::Identity(nu, nu)),
        jac(m, nu),
        hjac(p, nu),
        factor(nu),
        lower(nu),
        upper(nu),
        u(nu),
        grad(nu),
        c(m),
        h(p),
        neg_c(m),
        d(nu),
        d_lower(nu),
        d_upper(nu),
        row_x(r),
        row_lower(r),
        row_upper(r) {
    qp.settings().check_finite = false;
    qp.settings().compute_residuals = false;
    nlp.add_constant_hessian(B);
    factor.factorise(B);
  }
  // The program at `start` (clipped into the state's bounds) and the QP's data there; returns f.
  double evaluate_start(const LoopState& s, const Eigen::VectorXd& start) {
    nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
    u = start.cwiseMax(lower).cwiseMin(upper);
    const double f = nlp.evaluate_all(u, grad, c, jac, h, hjac);
    neg_c = -c;
    d_lower = lower - u;
    d_upper = upper - u;
    row_x.noalias() = nlp.row_matrix() * u;
    row_lower = nlp.row_lower() - row_x;
    row_upper = nlp.row_upper() - row_x;
    return f;
  }
  solvers::QpInfo solve() {
    return qp.solve_with_inverse_factor(factor.matrix(), B, grad, jac, neg_c, nlp.row_matrix(), row_lower, row_upper,
                                        d_lower, d_upper, d);
  }

  control::HorizonProblem nlp;
  int nu, m, r, p;
  solvers::DenseQp qp;
  Eigen::MatrixXd B, jac, hjac;
  solvers::LowerInverseFactor factor;
  Eigen::VectorXd lower, upper, u, grad, c, h, neg_c, d, d_lower, d_upper, row_x, row_lower, row_upper;
};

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
  FirstQp q(problem, settings);
  std::vector<double> start_violation(states.size(), 0.0), first_step(states.size(), 0.0);
  StepTimer timer;
  std::size_t k = 0;
  long start_feasible = 0, steps = 0;
  double qp_us = 0.0, qp_active = 0.0, qp_changes = 0.0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    timer.time([&] {
      double f = q.evaluate_start(s, starts[k]);
      start_violation[k] = q.c.lpNorm<Eigen::Infinity>();
      start_feasible += start_violation[k] <= settings.tolerance;
      const auto qp_start = std::chrono::steady_clock::now();
      const solvers::QpInfo info = q.solve();
      qp_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - qp_start).count();
      qp_active += info.active_count;
      qp_changes += info.iterations;
      first_step[k] = q.d.lpNorm<Eigen::Infinity>();
      q.u += q.d;
      f += q.nlp.evaluate_all(q.u, q.grad, q.c, q.jac, q.h, q.hjac);
      benchmark::DoNotOptimize(f);
    });
    benchmark::DoNotOptimize(q.u.data());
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

void time_stage_working_set(benchmark::State& state, const task::TrackingProblem& problem,
                            const control::SqpSettings& settings, const std::vector<LoopState>& states,
                            const std::vector<Eigen::VectorXd>& starts) {
  FirstQp q(problem, settings);
  StageKkt kkt(settings.horizon);
  const int rows_max = q.m + q.r + q.p + q.nu;
  StageKkt::RowMatrix W(rows_max, q.nu), W_active;
  Eigen::VectorXd w(rows_max), w_active, d(q.nu), lambda(rows_max);
  Eigen::MatrixXd R(q.r + q.p, q.nu);  // the QP's rows: the linear ones, then H(x)
  StepTimer timer;
  std::size_t k = 0;
  long steps = 0, solved = 0;
  double worst = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    q.evaluate_start(states[k], starts[k]);
    q.solve();
    // The working set: the equalities, then the rows and bounds at their active sides.
    W.topRows(q.m) = q.jac;
    w.head(q.m) = q.neg_c;
    int count = q.m;
    R.topRows(q.r) = q.nlp.row_matrix();
    R.bottomRows(q.p) = q.hjac;
    const auto row_sides = q.qp.row_active_set();
    for (int i = 0; i < q.r + q.p; ++i) {
      if (row_sides[std::size_t(i)] == solvers::ActiveSide::Inactive) continue;
      W.row(count) = R.row(i);
      const bool upper = row_sides[std::size_t(i)] == solvers::ActiveSide::Upper;
      w[count++] = i < q.r ? (upper ? q.row_upper[i] : q.row_lower[i]) : -q.h[i - q.r];
    }
    const auto bound_sides = q.qp.bound_active_set();
    for (int j = 0; j < q.nu; ++j) {
      if (bound_sides[std::size_t(j)] == solvers::ActiveSide::Inactive) continue;
      W.row(count).setZero();
      W(count, j) = 1.0;
      w[count++] = bound_sides[std::size_t(j)] == solvers::ActiveSide::Upper ? q.d_upper[j] : q.d_lower[j];
    }
    W_active = W.topRows(count);
    w_active = w.head(count);
    state.ResumeTiming();
    bool ok = false;
    timer.time([&] { ok = kkt.solve(q.B, q.grad, W_active, w_active, d, lambda); });
    if (ok) {
      const double difference = (d - q.d).lpNorm<Eigen::Infinity>() / std::max(1.0, q.d.lpNorm<Eigen::Infinity>());
      worst = std::max(worst, difference);
      solved += difference <= 1e-8;
    }
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["solved_fraction"] = double(solved) / double(steps);
  state.counters["max_difference"] = worst;
}

}  // namespace holotrack::bench
