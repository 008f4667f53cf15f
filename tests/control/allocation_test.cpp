// A control step allocates nothing once the controller is built and has run one warm-up step.
// Allocations are counted by tests/support/allocation_counter (malloc and its aligned variants; operator
// new goes through them), read around the steps under test.
// To cover another method, add its MethodSpec to method_cases() below.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <string>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/allocation_counter.hpp"
#include "support/models.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

using test::allocations_during;

TEST(AllocationCounter, SeesEigenAndNewAllocations) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  // The counter itself must work, or a zero below proves nothing.
  EXPECT_GE(allocations_during([] {
              double* volatile p = new double[8];  // volatile: the pair is not elided
              delete[] p;
            }),
            1);
  Eigen::VectorXd v;
  EXPECT_GE(allocations_during([&] { v.resize(1000); }), 1);
}

// The building block of every constrained step with manipulability gradients, checked on its own so that a
// failure below can be told apart from one in the controllers.
TEST(Allocation, ConstrainedJacobianAllocatesNothing) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  const auto problem = test::thesis_4_5_problem(0.05, true);
  manipulability::ConstrainedJacobian cj(*problem.robot, problem.tip, problem.constraints.front(), true);
  kinematics::Workspace ws(*problem.robot);
  kinematics::compute_forward(*problem.robot, test::table_4_2_start(), ws);
  cj.compute(ws, true);
  EXPECT_EQ(allocations_during([&] { cj.compute(ws, false); }), 0) << "without gradients";
  EXPECT_EQ(allocations_during([&] { cj.compute(ws, true); }), 0) << "with gradients";
  Eigen::VectorXd y = Eigen::VectorXd::Ones(1), x = Eigen::VectorXd::Zero(4);
  EXPECT_EQ(allocations_during([&] { cj.apply_pseudoinverse(y, x); }), 0) << "apply_pseudoinverse";
}

struct Case {
  std::string label;
  task::TrackingProblem problem;
  control::MethodSpec method;
  Eigen::VectorXd start;
  int steps = 20;  // closed-loop steps counted after the warm-up (scaled by test::scaled_count)
};

control::MethodSpec kc(const std::string& label, double k_b, double k_r, control::WbPushMode push,
                       control::VelocityLimitMode limits, double k_joint_limits, int rows = 3) {
  control::MethodSpec m;
  m.label = label;
  m.kind = control::MethodKind::Kc;
  m.kc.kp_per_s = rows == 3 ? Eigen::VectorXd(Eigen::Vector3d(2.5, 3.0, 3.75)) : Eigen::VectorXd::Constant(6, 3.0);
  m.kc.k_b = k_b;
  m.kc.k_r = k_r;
  m.kc.wb_push = push;
  m.kc.velocity_limits = limits;
  m.kc.k_joint_limits = k_joint_limits;
  return m;
}

control::MethodSpec qp(const std::string& label, double alpha_b, double alpha_r, control::QpDerivatives derivatives,
                       double velocity_weight = 0.0) {
  control::MethodSpec m;
  m.label = label;
  m.kind = control::MethodKind::Qp;
  m.qp.alpha_b = alpha_b;
  m.qp.alpha_r = alpha_r;
  m.qp.derivatives = derivatives;
  m.qp.velocity_weight = velocity_weight;
  return m;
}

control::MethodSpec sqp(const std::string& label, double alpha) {
  control::MethodSpec m;
  m.label = label;
  m.kind = control::MethodKind::Sqp;
  m.sqp.alpha = alpha;
  return m;
}

// The receding-horizon SQP (control/horizon_control.hpp), also the path of the objectives other than eq 3.83's.
control::MethodSpec sqp_horizon(const std::string& label, int horizon, control::SqpObjectiveWeights objective,
                                double smoothing_weight) {
  control::MethodSpec m = sqp(label, 0.9);
  m.sqp.horizon = horizon;
  m.sqp.objective = objective;
  m.sqp.smoothing_weight = smoothing_weight;
  return m;
}

// The manipulability-index terms of the SQP objective (control/index_objectives.hpp) on Baxter's links: one (index
// 0..5: min_semi_axis, inverse_condition, polytope_volume, extended, null-space, avoidance) or all (-1) of them.
control::SqpObjectiveWeights index_terms(int which = -1) {
  control::SqpObjectiveWeights w;
  double* weights[] = {&w.min_semi_axis,           &w.inverse_condition,         &w.polytope_volume,
                       &w.extended_manipulability, &w.null_space_manipulability, &w.avoidance};
  for (int i = 0; i < 6; ++i)
    if (which < 0 || which == i) *weights[i] = 1.0;
  if (which >= 0) w.thesis = 0.0;
  w.failed_joints = {4};
  w.avoidance_link = "right_lower_elbow";
  return w;
}

// Every method configuration that has its own code path in a step.
std::vector<control::MethodSpec> method_cases(int rows) {
  using control::VelocityLimitMode;
  using control::WbPushMode;
  return {
      kc("kc plain", 0.0, 0.0, WbPushMode::JointSpace, VelocityLimitMode::Clamp, 0.0, rows),
      kc("kc k_b joint space, k_r, K_0", 5.0, 10.0, WbPushMode::JointSpace, VelocityLimitMode::Clamp, 0.5, rows),
      kc("kc k_b task null space, scale", 5.0, 10.0, WbPushMode::TaskNullSpace, VelocityLimitMode::Scale, 0.5, rows),
      qp("qp minimum norm", 0.0, 0.0, control::QpDerivatives::FiniteDifference),
      qp("qp finite differences", 1.0, 1.0, control::QpDerivatives::FiniteDifference),
      qp("qp exact gradient", 1.0, 1.0, control::QpDerivatives::Exact),
      qp("qp velocity weight", 2.0, 0.2, control::QpDerivatives::FiniteDifference, 0.01),
      sqp("sqp", 0.9),
      sqp_horizon("sqp horizon 5, smoothing", 5, {.thesis = 1.0}, 0.1),
      // N = 20: matrix products whose blocks pass Eigen's default stack allowance of 128 KB (CMakeLists.txt).
      sqp_horizon("sqp horizon 20, smoothing", 20, {.thesis = 1.0}, 0.1),
      sqp_horizon("sqp one step, every objective term", 1,
                  {.thesis = 1.0,
                   .tip_manipulability = 1.0,
                   .joint_limit_distance = 1.0,
                   .velocity_norm = 0.1,
                   .relative_manipulability = 1.0},
                  0.0),
      sqp_horizon("sqp one step, min_semi_axis", 1, index_terms(0), 0.0),
      sqp_horizon("sqp one step, inverse_condition", 1, index_terms(1), 0.0),
      sqp_horizon("sqp one step, polytope_volume", 1, index_terms(2), 0.0),
      sqp_horizon("sqp one step, extended_manipulability", 1, index_terms(3), 0.0),
      sqp_horizon("sqp one step, null_space_manipulability", 1, index_terms(4), 0.0),
      sqp_horizon("sqp one step, avoidance", 1, index_terms(5), 0.0),
      sqp_horizon("sqp horizon 3, every index term", 3, index_terms(), 0.0),
  };
}

// A 6-row task on a random chain (8 joints unless told) with a rotation and a displacement row on frame 5.
task::TrackingProblem random_pose_problem(std::mt19937& rng, Eigen::VectorXd& start, int joints = 8) {
  task::TrackingProblem p;
  p.robot = std::make_shared<const model::Robot>(test::random_chain(rng, joints, 0.0));
  p.tip = test::tip_point(*p.robot);
  p.position_only = false;
  p.period_s = 0.02;
  task::HolonomicConstraint c;
  c.name = "pose";
  c.point = p.robot->point_on_frame("c", 5, Eigen::Vector3d(0.05, 0.02, 0.0));
  c.D = Eigen::MatrixXd::Zero(2, 6);
  c.D(0, 1) = 1.0;
  c.D(1, 5) = 1.0;
  c.vd = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, 0.01), 1.0, 0.0};  // rheonomic
  p.constraints.push_back(c);
  start = 0.3 * test::random_configuration(rng, *p.robot);
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, start, ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, p.tip)));
  return p;
}

// The largest programs' steps take 0.5-1.6 s each: 2 after the warm-up cover their paths (N = 50 on Baxter's full
// pose is elastic at every step; at N = 46 the first step ends at max_iterations and the next ones solve).
constexpr int kLargeProgramSteps = 2;

std::vector<Case> cases() {
  std::vector<Case> all;
  const Eigen::VectorXd start = test::table_4_2_start();
  for (const bool constrained : {false, true}) {
    const auto problem = test::thesis_4_5_problem(0.05, constrained);
    for (const auto& m : method_cases(3))
      all.push_back({m.label + (constrained ? ", Baxter 4.5 constraint" : ", Baxter"), problem, m, start});
  }
  // Unreachable target under tight velocity limits: the QP's elastic path, KC's clipping.
  {
    auto problem = test::thesis_4_5_problem(0.05, true);
    model::JointLimits tight = problem.robot->limits();
    tight.velocity_max.setConstant(0.05);
    problem.robot = std::make_shared<const model::Robot>(problem.robot->with_limits(tight));
    kinematics::Workspace ws(*problem.robot);
    kinematics::compute_forward(*problem.robot, start, ws);
    problem.trajectory = std::make_shared<task::SinusoidTrajectory>(kinematics::point_position_m(ws, problem.tip),
                                                                    Eigen::Vector3d(0.5, 0.0, 0.0),
                                                                    std::array<std::vector<task::SinusoidTerm>, 3>{});
    for (const auto& m : method_cases(3)) all.push_back({m.label + ", unreachable", problem, m, start});
  }
  // The constraint feedback on (k_c = 0.2 / T), a remote centre, and two constraints on different links.
  {
    auto problem = test::thesis_4_5_problem(0.05, true);
    problem.constraint_feedback_per_s.reset();
    for (const auto& m : method_cases(3)) all.push_back({m.label + ", constraint feedback", problem, m, start});
    auto two = problem;
    task::HolonomicConstraint wrist = two.constraints.front();
    wrist.name = "wrist";
    wrist.point = two.robot->point_on_frame("w", 6, Eigen::Vector3d::Zero());
    wrist.D.setZero();
    wrist.D(0, 2) = 1.0;
    two.constraints.push_back(wrist);
    for (const auto& m : method_cases(3))
      if (m.kind != control::MethodKind::Kc) all.push_back({m.label + ", two links", two, m, start});
    auto rcm = test::thesis_4_5_problem(0.05, false);
    rcm.constraint_feedback_per_s.reset();
    task::RemoteCentre centre;
    centre.shaft_start = rcm.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
    centre.shaft_end = rcm.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.0, 0.25));
    kinematics::Workspace ws(*rcm.robot);
    kinematics::compute_forward(*rcm.robot, start, ws);
    const Eigen::Vector3d a = kinematics::point_position_m(ws, centre.shaft_start);
    const Eigen::Vector3d b = kinematics::point_position_m(ws, centre.shaft_end);
    centre.trocar_m = a + 0.15 * (b - a).normalized();
    rcm.remote_centre = centre;
    rcm.tip = centre.shaft_end;
    rcm.trajectory = std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(b));
    for (const auto& m : method_cases(3))
      if (m.kind != control::MethodKind::Kc || (m.kc.k_b == 0.0 && m.kc.k_r == 0.0))
        all.push_back({m.label + ", remote centre", rcm, m, start});
    all.push_back({"kc K_0, remote centre", rcm,
                   kc("kc K_0", 0.0, 0.0, control::WbPushMode::JointSpace, control::VelocityLimitMode::Scale, 0.5),
                   start});
  }
  std::mt19937 rng(5);
  Eigen::VectorXd random_start;
  const auto pose = random_pose_problem(rng, random_start);
  {
    // The largest program kept allocation-free (control::kAllocationFreeVariables): 11 joints at N = 46, 506
    // variables, a full pose with a constraint (6 + 2 rows a stage).
    std::mt19937 chain_rng(11);
    Eigen::VectorXd chain_start;
    auto chain = random_pose_problem(chain_rng, chain_start, 11);
    all.push_back({"sqp horizon 46, random 11-joint full pose", chain,
                   sqp_horizon("sqp horizon 46", 46, {.thesis = 1.0}, 0.1), chain_start, kLargeProgramSteps});
  }
  for (const auto& m : method_cases(6))  // the index terms name Baxter's links: they run on Baxter only
    if (m.sqp.objective.avoidance_link.empty()) all.push_back({m.label + ", random 6-row", pose, m, random_start});
  // Full pose on Baxter with a desired orientation path (task::TrackingProblem::orientation_rpy), with and without
  // the 4.5 constraint.
  for (const bool constrained : {false, true}) {
    auto problem = test::thesis_4_5_problem(0.05, constrained);
    problem.position_only = false;
    std::array<std::vector<task::SinusoidTerm>, 3> terms;
    terms[2].push_back({0.15, 0.6, 0.0});
    problem.orientation_rpy =
        std::make_shared<task::SinusoidTrajectory>(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d::Zero(), terms);
    for (const auto& m : method_cases(6))
      all.push_back({m.label + ", Baxter full pose" + (constrained ? ", constraint" : ""), problem, m, start});
    // The longest horizon the settings allow, N = 50 (350 variables, 350 equalities with the constraint): Eigen's
    // product blocks (0.98 MB at most here) stay on the stack (EIGEN_STACK_ALLOCATION_LIMIT in CMakeLists.txt).
    if (constrained)
      all.push_back({"sqp horizon 50, Baxter full pose, constraint", problem,
                     sqp_horizon("sqp horizon 50", 50, {.thesis = 1.0}, 0.1), start, kLargeProgramSteps});
  }
  // Distance constraints (QP velocity dampers, SQP inequalities): a ball in the way of eq 4.9 and a table, tool sphere
  // and forearm capsule.
  {
    const auto problem = test::thesis_4_5_obstacle_problem(start);
    kinematics::Workspace ws(*problem.robot);
    kinematics::compute_forward(*problem.robot, start, ws);
    const Eigen::Vector3d tip = kinematics::point_position_m(ws, problem.tip);
    for (const auto& m : method_cases(3))  // every method but kc (no inequalities), the horizon SQP's stages included
      if (m.kind != control::MethodKind::Kc) all.push_back({m.label + ", obstacles", problem, m, start});
    // The own SQP's elastic modes with the inequalities: the tool starts 20 mm inside the ball, which it cannot leave
    // in one period (the inequalities relaxed too), then cannot track (the equalities relaxed).
    auto inside = problem;
    inside.obstacles.obstacles.front() = {"ball", geometry::Sphere{tip + Eigen::Vector3d(0.0, 0.0, 0.03), 0.03}};
    all.push_back({"sqp, start inside an obstacle", inside, sqp("sqp", 0.5), start});
    all.push_back({"sqp horizon 5, start inside an obstacle", inside,
                   sqp_horizon("sqp horizon 5", 5, {.thesis = 1.0}, 0.1), start});
  }
  return all;
}

TEST(Allocation, ControlStepsAllocateNothingAfterTheFirstStep) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label);
    const int steps = test::scaled_count(c.steps);
    auto controller = control::make_controller(c.problem, c.method);
    const int n = c.problem.dof();
    control::Command command(n);
    Eigen::VectorXd theta = c.start, u_prev = Eigen::VectorXd::Zero(n);
    controller->step(theta, 0.0, u_prev, command);  // warm-up
    long total = 0;
    for (int k = 1; k <= steps; ++k) {
      u_prev = command.u;
      theta += c.problem.period_s * command.u;  // ideal plant
      const double t = k * c.problem.period_s;
      total += allocations_during([&] { controller->step(theta, t, u_prev, command); });
    }
    EXPECT_EQ(total, 0) << "over " << steps << " steps, last status " << control::to_string(command.info.status);
    // The failure paths: NaN angles (Fallback) and a reset (cold start).
    Eigen::VectorXd bad = theta;
    bad[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(allocations_during([&] { controller->step(bad, 1.0, u_prev, command); }), 0);
    EXPECT_EQ(command.info.status, control::StepStatus::Fallback);
    EXPECT_EQ(allocations_during([&] {
                controller->reset();
                controller->step(theta, 1.0, u_prev, command);
              }),
              0);
  }
}

}  // namespace
}  // namespace holotrack
