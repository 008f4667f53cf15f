#pragma once
// One interface for the three methods: configured once from a TrackingProblem, then
// step(theta, t, u_prev) -> Command. A step allocates nothing, throws nothing, and never returns a
// command outside the velocity limits, outside the one-period joint-limit box, or NaN.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "holotrack/control/step_status.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

struct StepInfo {
  StepStatus status = StepStatus::Solved;
  int iterations = 0;
  double tracking_residual_m = 0.0;  // |tracking equality| at the returned u (meaning per method)
  double constraint_residual = 0.0;  // |D V_c - v_d| at the returned u (m/s or rad/s)
  double solve_us = 0.0;             // wall-clock time of the step
  bool guard_clipped = false;        // the final safety guard changed u
};

struct Command {
  explicit Command(int dof) : u(Eigen::VectorXd::Zero(dof)) {}
  Eigen::VectorXd u;  // joint velocities, rad/s (m/s for prismatic)
  StepInfo info;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // theta measured at time t (s); u_prev the command applied over the last period.
  virtual void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                    const Eigen::Ref<const Eigen::VectorXd>& u_prev, Command& command) noexcept = 0;
  // Forget warm-start state (a new run).
  virtual void reset() noexcept {}
};

}  // namespace holotrack::control
