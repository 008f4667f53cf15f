// One SQP step (N = 1, epsilon = 0.5 rad/s, tolerance 1e-10) on the thesis 4.5 problem (Baxter, b = 4, T = 0.05 s)
// with each objective of examples/objectives.yaml's index blocks, beside eq 3.83 solved by the same program
// (control::SqpController at N = 1, built directly). Each benchmark cycles
// through the 400 states of a real 20 s closed loop of the same controller (ideal plant); per-step median_us /
// p99_us from StepTimer. The index evaluations alone (value + exact gradient, kinematic Hessian included) follow.
//   build/bench/objectives_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "holotrack/control/sqp_control.hpp"
#include "holotrack/control/index_objectives.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/loop_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

enum class Term { Thesis, MinSemiAxis, InverseCondition, PolytopeVolume, Extended, NullSpace, Avoidance };

control::SqpSettings settings(Term term) {
  control::SqpSettings s;
  s.alpha = 0.9;
  auto& w = s.objective;
  if (term != Term::Thesis) w.thesis = 0.0;
  w.failed_joints = {4};                   // right_w0
  w.avoidance_link = "right_lower_elbow";  // F4
  switch (term) {
    case Term::Thesis: break;
    case Term::MinSemiAxis: w.min_semi_axis = 1.0; break;
    case Term::InverseCondition: w.inverse_condition = 1.0; break;
    case Term::PolytopeVolume: w.polytope_volume = 1.0; break;
    case Term::Extended: w.extended_manipulability = 1.0; break;
    case Term::NullSpace: w.null_space_manipulability = 1.0; break;
    case Term::Avoidance: w.avoidance = 1.0; break;
  }
  return s;
}

void objective_step(benchmark::State& state, Term term) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto s = settings(term);
  control::SqpController recorder(problem, s);
  const auto states = record_states(recorder, problem, 400);
  control::SqpController controller(problem, s);
  time_loop_steps(state, controller, states, 1 << 18);
}

// The term alone: value and gradient at the Table 4.2 start (forward kinematics and tip Jacobian done outside).
void index_term(benchmark::State& state, Term term) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto s = settings(term);
  control::IndexObjectives terms(problem, s.objective);
  kinematics::Workspace kin(*problem.robot);
  Eigen::VectorXd theta(7);
  theta << 0.5235987755982988, -0.5235987755982988, 1.0471975511965976, 0.7853981633974483, -1.0471975511965976,
      0.7853981633974483, 0.0;  // Table 4.2
  kinematics::compute_forward(*problem.robot, theta, kin);
  kinematics::Matrix6X J(6, problem.dof());
  kinematics::point_jacobian(*problem.robot, kin, problem.tip, J);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(problem.dof());
  for (auto _ : state) {
    benchmark::DoNotOptimize(terms.add_terms(kin, theta, J, grad));
    benchmark::ClobberMemory();
  }
}

#define HOLOTRACK_OBJECTIVE(name, term)                                         \
  BENCHMARK_CAPTURE(objective_step, name, term)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(index_term, name, term)->Unit(benchmark::kNanosecond)

BENCHMARK_CAPTURE(objective_step, thesis_eq_3_83, Term::Thesis)->Unit(benchmark::kMicrosecond);
HOLOTRACK_OBJECTIVE(min_semi_axis, Term::MinSemiAxis);
HOLOTRACK_OBJECTIVE(inverse_condition, Term::InverseCondition);
HOLOTRACK_OBJECTIVE(polytope_volume, Term::PolytopeVolume);
HOLOTRACK_OBJECTIVE(extended_manipulability, Term::Extended);
HOLOTRACK_OBJECTIVE(null_space_manipulability, Term::NullSpace);
HOLOTRACK_OBJECTIVE(avoidance, Term::Avoidance);

}  // namespace
}  // namespace holotrack::bench
BENCHMARK_MAIN();
