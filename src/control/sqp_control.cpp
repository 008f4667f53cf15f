#include "holotrack/control/sqp_control.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "holotrack/control/command_guard.hpp"

namespace holotrack::control {
namespace {

const task::TrackingProblem& checked(const task::TrackingProblem& problem, const SqpSettings& settings) {
  settings.validate("", "sqp");
  return problem;
}

solvers::SqpSolverSettings own_settings(const SqpSettings& s) {
  solvers::SqpSolverSettings out;
  out.tolerance = s.tolerance;
  out.max_iterations = s.max_iterations;
  out.time_budget_us = s.time_budget_us;
  out.initial_hessian = s.horizon_metric;
  out.stagewise_hessian = s.stagewise_hessian;
  return out;
}

// An Infeasible solve whose point misses the constraints by at most this many tolerances is reported Inaccurate
// (usable, nearly met) rather than Infeasible. Larger hides more of the misses in the step statistics; it changes no
// command.
constexpr double kInaccurateViolationRatio = 1e3;

StepStatus step_status(const solvers::SqpResult& r, double tolerance) {
  switch (r.status) {
    case solvers::SqpStatus::Converged: return StepStatus::Solved;
    case solvers::SqpStatus::Infeasible:
      return r.constraint_violation <= kInaccurateViolationRatio * tolerance ? StepStatus::Inaccurate
                                                                             : StepStatus::Infeasible;
    case solvers::SqpStatus::MaxIterations: return StepStatus::MaxIterations;
    case solvers::SqpStatus::TimeLimit: return StepStatus::TimeLimit;
    case solvers::SqpStatus::Failed: return StepStatus::Fallback;
  }
  return StepStatus::Fallback;
}

}  // namespace

SqpController::SqpController(task::TrackingProblem problem, SqpSettings settings)
    : problem_(std::move(problem)),
      settings_(settings),
      nlp_(checked(problem_, settings_), settings_),
      own_(nlp_.variables(), nlp_.equalities(), own_settings(settings_), nlp_.inequalities(), nlp_.rows(),
           nlp_.stage_structure()),
      x_(Eigen::VectorXd::Zero(nlp_.variables())),
      start_(Eigen::VectorXd::Zero(nlp_.variables())),
      lower_(Eigen::VectorXd::Zero(nlp_.variables())),
      upper_(Eigen::VectorXd::Zero(nlp_.variables())),
      u_safe_(Eigen::VectorXd::Zero(problem_.dof())),
      theta_plan_(Eigen::VectorXd::Zero(problem_.dof())),
      last_command_(Eigen::VectorXd::Zero(problem_.dof())) {
  own_.set_initial_hessian(nlp_.quadratic_hessian());  // B_0 = mu I + the exact Hessian of the quadratic terms
  if (settings_.backend == SqpBackend::NloptSlsqp) {
    nlopt_ = std::make_unique<solvers::NloptSlsqp>(nlp_.variables(), nlp_.equalities(), settings_.tolerance,
                                                   kNloptEvaluationsPerIteration * settings_.max_iterations,
                                                   nlp_.inequalities(), nlp_.rows());
  } else if (settings_.backend == SqpBackend::PyoptSlsqp) {
    // pyOpt's SLSQP defaults: ACC = 1e-6 (|f - f_prev| and the constraints; NLopt's xtol_rel = ACC stands in for
    // Kraft's step-length test), MAXIT = 50 iterations, counted by NLopt as evaluations (one or two an iteration).
    nlopt_ = std::make_unique<solvers::NloptSlsqp>(nlp_.variables(), nlp_.equalities(), kPyoptAccuracy,
                                                   2 * kPyoptIterations, nlp_.inequalities(), nlp_.rows());
    nlopt_->stop_on_objective_change(kPyoptAccuracy);
  }
  if (nlopt_) nlopt_->set_time_budget_us(settings_.time_budget_us);
}

double SqpController::solve_tolerance() const {
  return settings_.backend == SqpBackend::PyoptSlsqp ? kPyoptAccuracy : settings_.tolerance;
}

std::string SqpController::name() const {
  const std::string base = settings_.backend == SqpBackend::Own          ? "sqp"
                           : settings_.backend == SqpBackend::NloptSlsqp ? "sqp-nlopt"
                                                                         : "sqp-pyopt";
  return settings_.horizon > 1 ? base + "-horizon-" + std::to_string(settings_.horizon) : base;
}

void SqpController::reset() noexcept {
  have_plan_ = false;
  nlp_.reset();
  own_.reset();
}

void SqpController::solve() noexcept {
  own_result_ = !nlopt_;
  if (!nlopt_) {
    result_ = own_.solve(nlp_, lower_, upper_, x_);
    return;
  }
  start_ = x_;
  result_ = nlopt_->solve(nlp_, lower_, upper_, x_);
  const bool stopped_infeasible =
      result_.status == solvers::SqpStatus::Infeasible || result_.status == solvers::SqpStatus::Failed ||
      (result_.status == solvers::SqpStatus::MaxIterations && result_.constraint_violation > solve_tolerance());
  if (!stopped_infeasible || settings_.backend == SqpBackend::PyoptSlsqp) return;  // the thesis' solver: as it stopped
  // NLopt stopped at a point that violates the constraints (or failed): the own solver, whose elastic mode keeps the
  // distances hard, solves the step from the same warm start (NLopt's point may already be inside a keep-out zone,
  // which the elastic mode would only keep from getting worse). Its status is the step's.
  x_ = start_;
  const solvers::SqpResult repaired = own_.solve(nlp_, lower_, upper_, x_);
  own_result_ = true;
  const int nlopt_iterations = result_.iterations;
  result_ = repaired;
  result_.iterations += nlopt_iterations;
}

void SqpController::step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                         const Eigen::Ref<const Eigen::VectorXd>& u_prev, Command& command) noexcept {
  const auto start = std::chrono::steady_clock::now();
  StepInfo& info = command.info;
  info = StepInfo{};
  const int n = problem_.dof(), N = nlp_.stages();
  result_ = solvers::SqpResult{};
  own_result_ = false;
  if (!theta.allFinite() || !std::isfinite(t_s)) {
    command.u.setZero();
    info.status = StepStatus::Fallback;
    have_plan_ = false;
  } else {
    for (int i = 0; i < n; ++i) u_safe_[i] = std::isfinite(u_prev[i]) ? u_prev[i] : 0.0;  // a NaN command counts as 0
    // Latency compensation: u_prev still acts for latency_s, then the command from theta_plan at t + latency_s.
    if (settings_.latency_s > 0.0) {
      theta_plan_ = theta;
      theta_plan_.noalias() += settings_.latency_s * u_safe_;
      nlp_.set_step(theta_plan_, theta, t_s + settings_.latency_s, u_safe_, lower_, upper_);
    } else {
      nlp_.set_step(theta, t_s, u_safe_, lower_, upper_);
    }
    shifted_ = have_plan_ && (u_safe_ - last_command_).lpNorm<Eigen::Infinity>() <=
                                 1e-9 * (1.0 + last_command_.lpNorm<Eigen::Infinity>());
    if (shifted_) {
      for (int k = 0; k + 1 < N; ++k) x_.segment(k * n, n) = x_.segment((k + 1) * n, n);
      own_.shift_hessian(n);
    } else {
      for (int k = 0; k < N; ++k) x_.segment(k * n, n) = u_safe_;
    }
    x_ = x_.cwiseMax(lower_).cwiseMin(upper_);
    solve();
    if (!x_.allFinite()) {  // cannot happen with finite data; never hand it on
      x_.setZero();
      result_.status = solvers::SqpStatus::Failed;
    }
    info.status = step_status(result_, solve_tolerance());
    info.iterations = result_.iterations;
    command.u = x_.head(n);
    have_plan_ = result_.status != solvers::SqpStatus::Failed;
  }
  info.guard_clipped = guard_command(problem_.robot->limits(), theta, problem_.period_s, command.u);
  last_command_ = command.u;
  if (theta.allFinite()) {
    const int track = nlp_.tracking_rows(), stage = nlp_.stage_equalities();
    if (own_result_ && info.status != StepStatus::Fallback && own_.constraint_values_valid() &&
        (command.u.array() == x_.head(n).array()).all()) {
      // The guard left the solver's result as it was: stage 0's equality values there are the residuals (the same
      // FK and A the program evaluated), no second evaluation needed.
      const auto c = own_.constraint_values().head(stage);
      info.tracking_residual_m = c.head(track).lpNorm<Eigen::Infinity>();
      info.constraint_residual = stage > track ? c.tail(stage - track).lpNorm<Eigen::Infinity>() : 0.0;
    } else {
      nlp_.first_stage_residuals(command.u, info.tracking_residual_m, info.constraint_residual);
    }
  }
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<Controller> make_sqp_controller(const task::TrackingProblem& problem, const SqpSettings& settings) {
  return std::make_unique<SqpController>(problem, settings);
}

}  // namespace holotrack::control
