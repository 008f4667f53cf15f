#pragma once
// The SQP method (thesis 3.3.5, Algorithm 13), one controller for every horizon: each period it solves the N-stage
// program of HorizonProblem (N = 1: the thesis' eqs 3.83-3.85) and applies the first command u_0. Two
// interchangeable backends run the same program: holotrack's own SQP (solvers::SqpSolver: allocation-free, its
// quasi-Newton model kept and shifted from step to step) and NLopt's SLSQP (the thesis' algorithm, as a reference;
// it allocates). Both are warm-started from the previous plan shifted by one stage (its last stage repeated) when
// the command applied is the one this controller returned, otherwise from u_prev at every stage.
// When the equalities cannot be met in one period the step reports Infeasible and returns the command that
// minimises their violation within the bounds (the own solver's elastic mode; the NLopt backend hands a step it
// could not solve to the own solver, from the same warm start; the thesis-like `pyopt_slsqp` backend does not), so the
// loop keeps its feedback. With obstacles the distances d_k >= d_s stay hard, the elastic mode included: the command
// then tracks as closely as they allow.
#include <Eigen/Core>
#include <memory>

#include "holotrack/control/controller.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/solvers/nlopt_slsqp.hpp"
#include "holotrack/solvers/sqp.hpp"

namespace holotrack::control {

class SqpController final : public Controller {
 public:
  // Throws holotrack::Error when the settings are invalid.
  SqpController(task::TrackingProblem problem, SqpSettings settings);

  std::string name() const override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
            Command& command) noexcept override;
  void reset() noexcept override;

  // Of the last step, for tests and logs.
  const solvers::SqpResult& last_result() const { return result_; }
  const Eigen::VectorXd& plan() const { return x_; }  // U = [u_0; ...; u_N-1]
  const Eigen::VectorXd& last_lower() const { return lower_; }
  const Eigen::VectorXd& last_upper() const { return upper_; }
  bool shifted_start() const { return shifted_; }  // the last step started from the shifted plan
  const Eigen::VectorXd& multipliers() const { return own_.multipliers(); }  // own backend
  const Eigen::VectorXd& bound_multipliers() const { return own_.bound_multipliers(); }
  HorizonProblem& program() { return nlp_; }

 private:
  void solve() noexcept;                          // x_ from the warm start, by the configured backend
  double solve_tolerance() const;                 // the tolerance the backend solves to (pyopt_slsqp: its ACC)
  static constexpr double kPyoptAccuracy = 1e-6;  // pyOpt SLSQP's default ACC
  static constexpr int kPyoptIterations = 50;     // and MAXIT
  // backend nlopt_slsqp: NLopt counts evaluations, not iterations, so max_iterations allows this many evaluations
  // per iteration (SLSQP's line search takes one to a few). Larger only lets a stalling solve run longer.
  static constexpr int kNloptEvaluationsPerIteration = 20;

  task::TrackingProblem problem_;
  SqpSettings settings_;
  HorizonProblem nlp_;
  solvers::SqpSolver own_;
  std::unique_ptr<solvers::NloptSlsqp> nlopt_;
  Eigen::VectorXd x_, start_, lower_, upper_, u_safe_, theta_plan_, last_command_;
  bool have_plan_ = false, shifted_ = false, own_result_ = false;
  solvers::SqpResult result_;
};

std::unique_ptr<Controller> make_sqp_controller(const task::TrackingProblem& problem, const SqpSettings& settings);

}  // namespace holotrack::control
