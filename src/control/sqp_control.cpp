#include "holotrack/control/sqp_control.hpp"

#include <algorithm>
#include <chrono>

#include "holotrack/control/command_guard.hpp"
#include <utility>

namespace holotrack::control {
namespace {

// rho of the elastic step with distance inequalities, (m or rad)^-2: 1 mm of tracking residual costs 0.5, far above
// the objective's scale (|w| < 1), as QpControl::elastic_weight.
constexpr double kElasticWeight = 1e6;

solvers::SqpSolverSettings own_settings(const SqpSettings& s) {
  solvers::SqpSolverSettings out;
  out.tolerance = s.tolerance;
  out.max_iterations = s.max_iterations;
  out.time_budget_us = s.time_budget_us;
  return out;
}

StepStatus step_status(const solvers::SqpResult& r, double tolerance) {
  switch (r.status) {
    case solvers::SqpStatus::Converged: return StepStatus::Solved;
    case solvers::SqpStatus::Infeasible: return r.constraint_violation <= 1e3 * tolerance ? StepStatus::Inaccurate : StepStatus::Infeasible;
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
      nlp_(problem_, settings_),
      // Both backends take the distance inequalities d_k(theta + uT) >= d_s of SqpStepProblem. The own solver keeps
      // them hard in its elastic mode, so it needs no ElasticStepProblem: when tracking and distances conflict it
      // returns Infeasible at the point tracking as closely as the distances allow.
      own_(problem_.dof(), nlp_.equalities(), own_settings(settings_), nlp_.inequalities()),
      lower_(Eigen::VectorXd::Zero(problem_.dof())),
      upper_(Eigen::VectorXd::Zero(problem_.dof())),
      u_(Eigen::VectorXd::Zero(problem_.dof())) {
  if (settings_.backend == SqpBackend::NloptSlsqp)
    nlopt_ = std::make_unique<solvers::NloptSlsqp>(problem_.dof(), nlp_.equalities(), settings_.tolerance,
                                                   20 * settings_.max_iterations, nlp_.inequalities());
  if (nlopt_ && nlp_.inequalities() > 0) {
    elastic_ = std::make_unique<ElasticStepProblem>(nlp_, kElasticWeight);
    nlopt_elastic_ = std::make_unique<solvers::NloptSlsqp>(problem_.dof(), 0, settings_.tolerance, 20 * settings_.max_iterations,
                                                           nlp_.inequalities());
  }
  if (nlopt_) nlopt_->set_time_budget_us(settings_.time_budget_us);  // the watchdog of both backends
  if (nlopt_elastic_) nlopt_elastic_->set_time_budget_us(settings_.time_budget_us);
}

std::string SqpController::name() const { return settings_.backend == SqpBackend::Own ? "sqp" : "sqp-nlopt"; }

void SqpController::reset() noexcept {
  own_.reset_hessian();
  nlp_.reset();
}

void SqpController::step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                         const Eigen::Ref<const Eigen::VectorXd>& u_prev, Command& command) noexcept {
  const auto start = std::chrono::steady_clock::now();
  StepInfo& info = command.info;
  info = StepInfo{};
  if (!theta.allFinite() || !std::isfinite(t_s)) {
    command.u.setZero();
    info.status = StepStatus::Fallback;
  } else {
    // Warm start from the previous command (a NaN one counts as zero).
    for (int i = 0; i < u_.size(); ++i) u_[i] = std::isfinite(u_prev[i]) ? u_prev[i] : 0.0;
    nlp_.set_step(theta, t_s, u_, lower_, upper_);
    result_ = nlopt_ ? nlopt_->solve(nlp_, lower_, upper_, u_) : own_.solve(nlp_, lower_, upper_, u_);
    if (nlopt_elastic_ && result_.status != solvers::SqpStatus::Converged) {
      // Distance inequalities: the equalities and h >= 0 cannot all hold. Track as closely as h >= 0 allows
      // (ElasticStepProblem), from the last command; the status says the equalities were missed.
      for (int i = 0; i < u_.size(); ++i) u_[i] = std::isfinite(u_prev[i]) ? u_prev[i] : 0.0;
      const solvers::SqpResult relaxed = nlopt_elastic_->solve(*elastic_, lower_, upper_, u_);
      result_.iterations += relaxed.iterations;
      result_.constraint_violation = std::max(relaxed.constraint_violation, elastic_->last_equality_violation());
      result_.status = relaxed.status == solvers::SqpStatus::Failed ? relaxed.status : solvers::SqpStatus::Infeasible;
    } else if (nlopt_ && result_.status == solvers::SqpStatus::Infeasible) {
      // NLopt stopped at an infeasible point: minimise the violation from there (elastic mode).
      const solvers::SqpResult repaired = own_.solve(nlp_, lower_, upper_, u_);
      result_.status = repaired.status == solvers::SqpStatus::Converged ? repaired.status : solvers::SqpStatus::Infeasible;
      result_.constraint_violation = repaired.constraint_violation;
      result_.iterations += repaired.iterations;
    }
    info.status = step_status(result_, settings_.tolerance);
    info.iterations = result_.iterations;
    command.u = u_;
  }
  info.guard_clipped = guard_command(problem_.robot->limits(), theta, problem_.period_s, command.u);
  if (theta.allFinite()) {
    const int rows = nlp_.tracking_rows();
    if (!nlopt_ && info.status != StepStatus::Fallback && own_.constraint_values_valid() &&
        (command.u.array() == u_.array()).all()) {
      // The guard left the solver's result as it was: its equality values at u are the residuals (the same
      // FK and A the problem evaluated there), no second evaluation needed.
      const Eigen::VectorXd& c = own_.constraint_values();
      info.tracking_residual_m = c.head(rows).lpNorm<Eigen::Infinity>();
      info.constraint_residual = c.size() > rows ? c.tail(c.size() - rows).lpNorm<Eigen::Infinity>() : 0.0;
    } else {
      nlp_.residuals(command.u, info.tracking_residual_m, info.constraint_residual);
    }
  }
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<Controller> make_sqp_controller(const task::TrackingProblem& problem, const SqpSettings& settings) {
  return std::make_unique<SqpController>(problem, settings);
}

}  // namespace holotrack::control
