#pragma once
// Random closed-loop scenarios for the property tests: a random serial chain of 3-20 joints
// (tests/support random_chain) with random limits (some of zero width, starts on a bound), a random
// constraint point with random unit, independent displacement rows D (or none), scleronomic or rheonomic
// v_d, a random period, and a reachable (small sinusoid about p(0)) or unreachable (far or fast) trajectory.
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/task/problem.hpp"
#include "support/models.hpp"

namespace holotrack::test {

struct RandomScenario {
  task::TrackingProblem problem;
  Eigen::VectorXd theta0_rad;
  int steps = 0;
  bool reachable = true;
  std::string description;  // printed with the seed on a failure
};

inline RandomScenario random_scenario(std::uint64_t seed) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  RandomScenario out;
  const int n = std::uniform_int_distribution<int>(3, 20)(rng);
  const model::Robot chain = random_chain(rng, n);

  // Limits: a start inside, a range of random width around it; 5 % of the joints of zero width, 5 % start
  // on a bound; velocity limits from 0.05 to 3 rad/s (a quarter for prismatic joints).
  model::JointLimits limits{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  out.theta0_rad.resize(n);
  for (int i = 0; i < n; ++i) {
    const bool revolute = chain.joint(i).type == model::JointType::Revolute;
    const double scale = revolute ? 1.0 : 0.1;
    const double q0 = scale * 2.0 * sym(rng);
    double below = scale * (0.02 + 2.0 * unit(rng)), above = scale * (0.02 + 2.0 * unit(rng));
    const double kind = unit(rng);
    if (kind < 0.05)
      below = above = 0.0;  // zero width
    else if (kind < 0.075)
      below = 0.0;  // on the lower bound
    else if (kind < 0.10)
      above = 0.0;  // on the upper bound
    limits.position_lower[i] = q0 - below;
    limits.position_upper[i] = q0 + above;
    limits.velocity_max[i] = (revolute ? 1.0 : 0.25) * (0.05 + 2.95 * unit(rng));
    out.theta0_rad[i] = q0;
  }
  out.problem.robot = std::make_shared<const model::Robot>(chain.with_limits(limits));
  const model::Robot& robot = *out.problem.robot;
  out.problem.tip = tip_point(robot);
  out.problem.position_only = true;
  out.problem.period_s = 0.005 + 0.095 * unit(rng);

  // One constraint with probability 0.7: m displacement rows (1..3, m < b), orthonormal or merely independent.
  std::ostringstream d;
  d << "n=" << n << " T=" << out.problem.period_s;
  if (unit(rng) < 0.7) {
    const int b = std::uniform_int_distribution<int>(2, n)(rng);
    const int m = std::uniform_int_distribution<int>(1, std::min(3, b - 1))(rng);
    task::HolonomicConstraint c;
    c.name = "random";
    c.point = robot.point_on_frame("c", b, 0.2 * Eigen::Vector3d(sym(rng), sym(rng), sym(rng)));
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(sym(rng), sym(rng), sym(rng), sym(rng)).normalized().toRotationMatrix();
    c.D = Eigen::MatrixXd::Zero(m, 6);
    for (int r = 0; r < m; ++r) {
      Eigen::Vector3d row = R.row(r).transpose();
      if (r > 0 && unit(rng) < 0.5)
        row = (row + 0.5 * c.D.row(0).head<3>().transpose()).normalized();  // not orthogonal
      c.D.row(r).head<3>() = row.transpose();
    }
    c.vd = task::ConstraintVelocity::zero(m);
    if (unit(rng) < 0.4) {  // rheonomic
      for (int r = 0; r < m; ++r) {
        c.vd.offset[r] = 0.01 * sym(rng);
        c.vd.amplitude[r] = 0.03 * unit(rng);
      }
      c.vd.omega_radps = 3.0 * unit(rng);
      c.vd.phase_rad = 3.0 * sym(rng);
    }
    d << " constraint b=" << b << " m=" << m << (c.vd.is_scleronomic() ? " scleronomic" : " rheonomic");
    out.problem.constraints.push_back(c);
    // Half the scenarios with the constraint feedback at its default gain (docs/methods.md), half with the
    // thesis' law (k_c = 0), against which the equalities are checked.
    if (unit(rng) < 0.5) out.problem.constraint_feedback_per_s = 0.0;
    d << (out.problem.constraint_gain_per_s() == 0.0 ? " k_c=0" : " feedback");
  } else {
    d << " no constraint";
  }

  // Trajectory about the start tip: small and slow (reachable unless the limits say otherwise), or 2-5 m away,
  // or faster than any joint can follow.
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, out.theta0_rad, ws);
  const Eigen::Vector3d p0 = kinematics::point_position_m(ws, out.problem.tip);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::array<std::vector<task::SinusoidTerm>, 3> terms;
  const double kind = unit(rng);
  const double amplitude = kind < 0.8 ? 0.02 * unit(rng) : 1.0 + unit(rng);  // fast: metres at up to 10 rad/s
  const double omega = kind < 0.8 ? 0.2 + 2.0 * unit(rng) : 10.0 * unit(rng);
  for (int axis = 0; axis < 3; ++axis)
    terms[static_cast<std::size_t>(axis)].push_back({amplitude * sym(rng), omega, 0.0});
  if (kind >= 0.6 && kind < 0.8)
    offset = (2.0 + 3.0 * unit(rng)) * Eigen::Vector3d(sym(rng), sym(rng), sym(rng)).normalized();
  out.reachable = kind < 0.6;
  d << (kind < 0.6 ? " reachable" : kind < 0.8 ? " far target" : " fast target");
  out.problem.trajectory = std::make_shared<task::SinusoidTrajectory>(p0, offset, terms);
  out.steps = std::uniform_int_distribution<int>(5, 20)(rng);
  d << " steps=" << out.steps;
  out.description = d.str();
  return out;
}

}  // namespace holotrack::test
