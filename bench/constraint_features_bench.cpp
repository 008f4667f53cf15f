// What the constraint features cost in one control step: the thesis 4.5 problem without (k_c = 0, the thesis) and
// with the constraint feedback (k_c = 0.2 / T), and the remote centre (a 250 mm tool along z of F7 through a trocar
// 150 mm along it at the Table 4.2 start, tip = tool tip on eq 4.9, no holonomic constraint). KC (k_r = 10 on the
// thesis problem, 0 with the RCM, which KC requires), QP (minimum-norm velocity: alpha_b = alpha_r = 0, so the step is
// the constraint handling and the solve) and SQP (alpha = 0.9, own backend). States of a 40 s ideal closed loop of
// the same controller; per-step median and p99 as in controllers_bench.
//   build/bench/constraint_features_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "support/loop_timing.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

enum class Variant { Thesis, Feedback, RemoteCentre };

task::TrackingProblem problem_of(Variant variant) {
  auto p = thesis_4_5_problem(0.05);  // k_c = 0
  if (variant == Variant::Feedback) p.constraint_feedback_per_s.reset();
  if (variant != Variant::RemoteCentre) return p;
  p.constraints.clear();
  p.constraint_feedback_per_s.reset();
  task::RemoteCentre rcm;
  rcm.shaft_start = p.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  rcm.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.0, 0.25));
  Eigen::VectorXd q(7);
  q << M_PI / 6, -M_PI / 6, M_PI / 3, M_PI / 4, -M_PI / 3, M_PI / 4, 0.0;
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  const Eigen::Vector3d a = kinematics::point_position_m(ws, rcm.shaft_start),
                        b = kinematics::point_position_m(ws, rcm.shaft_end);
  rcm.trocar_m = a + 0.15 * (b - a).normalized();
  p.remote_centre = rcm;
  p.tip = rcm.shaft_end;
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(b));
  return p;
}

control::MethodSpec method_of(control::MethodKind kind, Variant variant) {
  control::MethodSpec m;
  m.kind = kind;
  m.label = control::to_string(kind);
  m.kc.k_r = variant == Variant::RemoteCentre ? 0.0 : 10.0;
  m.sqp.alpha = 0.9;
  return m;
}

void step(benchmark::State& state, control::MethodKind kind, Variant variant) {
  const auto problem = problem_of(variant);
  const auto method = method_of(kind, variant);
  auto recorder = control::make_controller(problem, method);
  const auto states = record_states(*recorder, problem, 800);
  auto controller = control::make_controller(problem, method);
  time_loop_steps(state, *controller, states, 1 << 20);
}

#define HOLOTRACK_FEATURE_BENCH(name, kind, variant) \
  BENCHMARK_CAPTURE(step, name, kind, variant)       \
      ->Repetitions(10)                              \
      ->ComputeStatistics("p99", p99)                \
      ->Unit(benchmark::kMicrosecond)

HOLOTRACK_FEATURE_BENCH(kc_thesis, control::MethodKind::Kc, Variant::Thesis);
HOLOTRACK_FEATURE_BENCH(kc_feedback, control::MethodKind::Kc, Variant::Feedback);
HOLOTRACK_FEATURE_BENCH(kc_remote_centre, control::MethodKind::Kc, Variant::RemoteCentre);
HOLOTRACK_FEATURE_BENCH(qp_thesis, control::MethodKind::Qp, Variant::Thesis);
HOLOTRACK_FEATURE_BENCH(qp_feedback, control::MethodKind::Qp, Variant::Feedback);
HOLOTRACK_FEATURE_BENCH(qp_remote_centre, control::MethodKind::Qp, Variant::RemoteCentre);
HOLOTRACK_FEATURE_BENCH(sqp_thesis, control::MethodKind::Sqp, Variant::Thesis);
HOLOTRACK_FEATURE_BENCH(sqp_feedback, control::MethodKind::Sqp, Variant::Feedback);
HOLOTRACK_FEATURE_BENCH(sqp_remote_centre, control::MethodKind::Sqp, Variant::RemoteCentre);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
