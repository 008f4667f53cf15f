#include "holotrack/control/sqp_control.hpp"

#include <chrono>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/error.hpp"

namespace holotrack::control {
namespace {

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

const task::TrackingProblem& require_position_only(const task::TrackingProblem& problem) {
  if (!problem.position_only)
    throw Error({"", 0, "task.position_only"}, "sqp tracks the tip position only (full pose: use kc or qp)");
  return problem;
}

}  // namespace

SqpController::SqpController(task::TrackingProblem problem, SqpSettings settings)
    : problem_(std::move(problem)),
      settings_(settings),
      nlp_(require_position_only(problem_), settings_),
      own_(problem_.dof(), nlp_.equalities(), own_settings(settings_)),
      lower_(Eigen::VectorXd::Zero(problem_.dof())),
      upper_(Eigen::VectorXd::Zero(problem_.dof())),
      u_(Eigen::VectorXd::Zero(problem_.dof())) {
  if (settings_.backend == SqpBackend::NloptSlsqp)
    nlopt_ = std::make_unique<solvers::NloptSlsqp>(problem_.dof(), nlp_.equalities(), settings_.tolerance,
                                                   20 * settings_.max_iterations);
  if (nlopt_) nlopt_->set_time_budget_us(settings_.time_budget_us);  // the watchdog of both backends
}

std::string SqpController::name() const { return settings_.backend == SqpBackend::Own ? "sqp" : "sqp-nlopt"; }

void SqpController::reset() noexcept { own_.reset_hessian(); }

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
    if (nlopt_ && result_.status == solvers::SqpStatus::Infeasible) {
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
  if (theta.allFinite()) nlp_.residuals(command.u, info.tracking_residual_m, info.constraint_residual);
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<Controller> make_sqp_controller(const task::TrackingProblem& problem, const SqpSettings& settings) {
  return std::make_unique<SqpController>(problem, settings);
}

}  // namespace holotrack::control
