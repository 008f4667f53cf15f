// The remote centre of motion (task/remote_centre.hpp, control/remote_centre_rows.hpp): its two rows against
// independent geometry, its exact Jacobian against finite differences, and one step of each method meeting the
// form of the constraint that method imposes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "holotrack/control/method.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "support/models.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

// A 250 mm tool along z of Baxter's last frame, the trocar 150 mm along it at the Table 4.2 start.
task::TrackingProblem rcm_problem() {
  auto p = test::thesis_4_5_problem(0.05, false);
  task::RemoteCentre rcm;
  rcm.shaft_start = p.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  rcm.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.0, 0.25));
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  const Eigen::Vector3d a = kinematics::point_position_m(ws, rcm.shaft_start),
                        b = kinematics::point_position_m(ws, rcm.shaft_end);
  rcm.trocar_m = a + 0.15 * (b - a).normalized() +
                 Eigen::Vector3d(2e-4, -1e-4, 0.0);  // ~0.2 mm off: an error one SQP period can remove
  p.remote_centre = rcm;
  p.tip = rcm.shaft_end;  // the tool tip tracks eq 4.9 about its own start
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(b));
  return p;
}

TEST(RemoteCentre, RowsAreTheTrocarOffsetOrthogonalToTheShaft) {
  const auto p = rcm_problem();
  control::RemoteCentreRows rows(*p.robot, *p.remote_centre);
  kinematics::Workspace ws(*p.robot);
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    kinematics::compute_forward(*p.robot, test::random_configuration(rng, *p.robot), ws);
    rows.compute(ws, false);
    const Eigen::Vector3d a = kinematics::point_position_m(ws, p.remote_centre->shaft_start);
    const Eigen::Vector3d b = kinematics::point_position_m(ws, p.remote_centre->shaft_end);
    const Eigen::Vector3d s = (b - a).normalized(), r = p.remote_centre->trocar_m - a;
    // Independent: the distance of a point from a line is |r x s|; from the segment, to the clamped projection.
    EXPECT_NEAR(rows.line_distance_m(), r.cross(s).norm(), 1e-12);
    const double along = std::clamp(r.dot(s), 0.0, 0.25);
    EXPECT_NEAR(rows.segment_distance_m(), (r - along * s).norm(), 1e-12);
  }
}

TEST(RemoteCentre, JacobianMatchesFiniteDifferences) {
  const auto p = rcm_problem();
  control::RemoteCentreRows rows(*p.robot, *p.remote_centre), probe(*p.robot, *p.remote_centre);
  kinematics::Workspace ws(*p.robot), ws_probe(*p.robot);
  std::mt19937 rng(11);
  const double h = 1e-4;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = test::random_configuration(rng, *p.robot);
    kinematics::compute_forward(*p.robot, q, ws);
    rows.compute(ws, true);
    for (int j = 0; j < p.dof(); ++j) {
      // Fourth-order central difference: truncation ~ h^4 |e^(5)| ~ 1e-16 m for lengths ~1 m, rounding ~ 1e-16 / h.
      Eigen::Vector2d fd = Eigen::Vector2d::Zero();
      const double weights[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12};
      const double steps[4] = {-2 * h, -h, h, 2 * h};
      for (int s = 0; s < 4; ++s) {
        Eigen::VectorXd x = q;
        x[j] += steps[s];
        kinematics::compute_forward(*p.robot, x, ws_probe);
        probe.compute(ws_probe, false);
        fd += weights[s] * probe.error() / h;
      }
      EXPECT_LT((rows.jacobian().col(j) - fd).norm(), 1e-9) << "joint " << j + 1 << " sample " << k;
    }
  }
}

control::MethodSpec method(control::MethodKind kind) {
  control::MethodSpec m;
  m.kind = kind;
  m.label = control::to_string(kind);
  return m;
}

TEST(RemoteCentre, EachMethodImposesItsFormOfTheConstraint) {
  const auto p = rcm_problem();
  const double k_c = p.constraint_gain_per_s(), T = p.period_s;
  const Eigen::VectorXd q = test::table_4_2_start();
  kinematics::Workspace ws(*p.robot);
  control::RemoteCentreRows rows(*p.robot, *p.remote_centre);
  kinematics::compute_forward(*p.robot, q, ws);
  rows.compute(ws, true);
  ASSERT_GT(rows.line_distance_m(), 1e-4);
  for (const auto kind : {control::MethodKind::Kc, control::MethodKind::Qp, control::MethodKind::Sqp}) {
    SCOPED_TRACE(control::to_string(kind));
    auto controller = control::make_controller(p, method(kind));
    control::Command command(p.dof());
    controller->step(q, 0.0, Eigen::VectorXd::Zero(p.dof()), command);
    ASSERT_EQ(command.info.status, control::StepStatus::Solved)
        << "tracking residual " << command.info.tracking_residual_m << " constraint residual "
        << command.info.constraint_residual;
    if (kind == control::MethodKind::Sqp) {
      // e(theta + uT) = 0: the shaft passes through the trocar at the end of the period.
      kinematics::Workspace next(*p.robot);
      kinematics::compute_forward(*p.robot, q + T * command.u, next);
      control::RemoteCentreRows end(*p.robot, *p.remote_centre);
      end.compute(next, false);
      EXPECT_LT(end.line_distance_m(), 1e-9);
    } else {
      // J_rcm u = -k_c e at the start of the period.
      EXPECT_LT((rows.jacobian() * command.u + k_c * rows.error()).norm(), 1e-10);
    }
  }
}

TEST(RemoteCentre, KcRefusesItWithHolonomicConstraintsOrIndexGains) {
  auto p = rcm_problem();
  auto kc = method(control::MethodKind::Kc);
  kc.kc.k_r = 1.0;
  try {
    control::make_controller(p, kc);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "remote_centre");
    EXPECT_NE(e.message().find("k_b and k_r"), std::string::npos) << e.message();
  }
  p.constraints = test::thesis_4_5_problem(0.05, true).constraints;
  try {
    control::make_controller(p, method(control::MethodKind::Kc));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "constraints.plane");
    EXPECT_NE(e.message().find("qp or sqp"), std::string::npos) << e.message();
  }
  EXPECT_NO_THROW(control::make_controller(p, method(control::MethodKind::Qp)));
  EXPECT_NO_THROW(control::make_controller(p, method(control::MethodKind::Sqp)));
}

}  // namespace
}  // namespace holotrack
