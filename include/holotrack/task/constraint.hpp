#pragma once
// Holonomic constraints on a point of the chain (thesis 2.4-2.5): D V_c = v_d(t).
// V_c = [v; omega] of the constraint point F_c, expressed in F_c; D has m unit, independent rows,
// each a displacement row (first 3 columns) or a rotation row (last 3 columns), eq 2.41-2.42.
#include <Eigen/Core>
#include <string>

#include "holotrack/model/robot.hpp"

namespace holotrack::task {

// v_d(t) = offset + amplitude * sin(omega t + phase), per row (m/s or rad/s). Zero: scleronomic.
struct ConstraintVelocity {
  Eigen::VectorXd offset;
  Eigen::VectorXd amplitude;
  double omega_radps = 0.0;
  double phase_rad = 0.0;

  static ConstraintVelocity zero(int rows);
  bool is_scleronomic() const;  // constant in time (eq 2.36)
  void evaluate(double t_s, Eigen::Ref<Eigen::VectorXd> vd) const;
  // int_{t0}^{t1} v_d dt in closed form (m or rad per row): what the constrained directions should have moved.
  void integrate(double t0_s, double t1_s, Eigen::Ref<Eigen::VectorXd> displacement) const;
};

struct HolonomicConstraint {
  std::string name;
  model::PointOnLink point;  // F_c on link b = point.frame
  Eigen::MatrixXd D;         // m x 6, rows in F_c coordinates
  ConstraintVelocity vd;

  int rows() const { return static_cast<int>(D.rows()); }
  int frame() const { return point.frame; }  // b
};

// Its feasibility rules (thesis 2.5): task::constraint_problem, holotrack/task/problem_rules.hpp.

}  // namespace holotrack::task
