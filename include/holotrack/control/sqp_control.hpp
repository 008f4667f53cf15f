#pragma once
// The SQP method (thesis 3.3.5, Algorithm 13) with two interchangeable backends: holotrack's own SQP
// (allocation-free, warm-started) and NLopt's SLSQP (the thesis' algorithm, as a reference).
// When the equalities cannot be met in one period the step reports Infeasible and returns the command
// that minimises their violation within the bounds (elastic mode), so the loop keeps its feedback.
// With obstacles both backends keep d_k(theta + uT) >= d_s hard, the elastic mode included: the command then tracks
// as closely as the distances allow.
#include <memory>

#include "holotrack/control/controller.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/control/elastic_step_problem.hpp"
#include "holotrack/control/sqp_step_problem.hpp"
#include "holotrack/solvers/nlopt_slsqp.hpp"
#include "holotrack/solvers/sqp.hpp"

namespace holotrack::control {

class SqpController final : public Controller {
 public:
  // Position-only or full pose (3 or 6 tracking equalities at the end of the period, sqp_step_problem.hpp).
  SqpController(task::TrackingProblem problem, SqpSettings settings);

  std::string name() const override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
            Command& command) noexcept override;
  void reset() noexcept override;

  // Of the last step, for tests and logs.
  const solvers::SqpResult& last_result() const { return result_; }
  const Eigen::VectorXd& last_lower() const { return lower_; }
  const Eigen::VectorXd& last_upper() const { return upper_; }
  const Eigen::VectorXd& multipliers() const { return own_.multipliers(); }  // own backend
  const Eigen::VectorXd& bound_multipliers() const { return own_.bound_multipliers(); }
  SqpStepProblem& step_problem() { return nlp_; }

 private:
  task::TrackingProblem problem_;
  SqpSettings settings_;
  SqpStepProblem nlp_;
  solvers::SqpSolver own_;
  std::unique_ptr<solvers::NloptSlsqp> nlopt_;
  std::unique_ptr<ElasticStepProblem> elastic_;           // with distance inequalities (NLopt backend) only
  std::unique_ptr<solvers::NloptSlsqp> nlopt_elastic_;
  Eigen::VectorXd lower_, upper_, u_;
  solvers::SqpResult result_;
};

std::unique_ptr<Controller> make_sqp_controller(const task::TrackingProblem& problem, const SqpSettings& settings);

}  // namespace holotrack::control
