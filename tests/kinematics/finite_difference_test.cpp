// Every analytic derivative in kinematics/ against central finite differences of the function it differentiates,
// on 1,000 random Baxter configurations (two points) and 1,000 configurations of random chains of 3-50 joints.
//
// Tolerance. Central differences with step h have truncation error h^2/6 |f'''| and round-off error about
// eps |f| / h. With h = 1e-5 and eps = 2.2e-16: truncation <= 1.7e-11 |f'''|, round-off <= 2.2e-11 |f|.
// Positions, Jacobian entries and their derivatives are at most ~30 (metres, for the 50-joint chains whose
// reach is at most 50 x 0.52 m; ~1 for Baxter), so the absolute error is below ~1.2e-9 in the worst case and
// ~4e-11 for Baxter. We accept |a - b| <= 1e-6 max(|a|, |b|, floor) with floor = 1e-2 (same unit as the
// entry), i.e. an absolute floor of 1e-8: a 10x margin over the worst-case bound, yet a wrong sign, a missing
// term or a wrong frame (errors of order 1) fails by six orders of magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using kinematics::Matrix6X;
using kinematics::Workspace;

constexpr double kStep = 1e-5;
constexpr double kRelTol = 1e-6;
constexpr double kFloor = 1e-2;

struct Case {
  const model::Robot* robot;
  model::PointOnLink point;
  Eigen::VectorXd q;
  std::string label;
};

// The worst relative error seen, and where; failures are reported (the first few in full).
class Checker {
 public:
  explicit Checker(std::string what, double tol = kRelTol, double floor = kFloor)
      : what_(std::move(what)), tol_(tol), floor_(floor) {}
  ~Checker() {
    std::cout << "[ max err  ] " << what_ << ": " << checked_ << " entries, max |a-b|/max(|a|,|b|," << floor_
              << ") = " << worst_ << " (abs " << worst_abs_ << ")" << (worst_where_.empty() ? "" : " at ")
              << worst_where_ << "\n";
  }
  template <class A, class B>
  void compare(const A& analytic, const B& numeric, const std::string& where) {
    EXPECT_EQ(analytic.rows(), numeric.rows());
    EXPECT_EQ(analytic.cols(), numeric.cols());
    for (Eigen::Index c = 0; c < analytic.cols(); ++c)
      for (Eigen::Index r = 0; r < analytic.rows(); ++r) {
        const double a = analytic(r, c), b = numeric(r, c);
        const double err = std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor_});
        ++checked_;
        worst_abs_ = std::max(worst_abs_, std::abs(a - b));
        if (!(err <= worst_)) {
          worst_ = std::isnan(err) ? INFINITY : err;
          worst_where_ = where + " (" + std::to_string(r) + "," + std::to_string(c) + ")";
        }
        if (!(err <= tol_) && failures_++ < 5)
          ADD_FAILURE() << what_ << " at " << where << " entry (" << r << "," << c << "): analytic " << a
                        << " vs finite difference " << b << ", relative error " << err;
      }
  }
  double worst() const { return worst_; }

 private:
  std::string what_;
  double tol_, floor_;
  double worst_ = 0.0, worst_abs_ = 0.0;
  long checked_ = 0;
  int failures_ = 0;
  std::string worst_where_;
};

// 1,000 Baxter configurations x {tip, point on F_4 at (0.05, 0, 0)}, then 1,000 configurations of random chains
// (200 chains of 3..50 joints, 5 configurations each, a random point with a random orientation on a random frame).
void for_each_case(const std::function<void(const Case&)>& fn) {
  static const model::Robot baxter = test::baxter_thesis();
  std::mt19937 rng(20240611);
  const int baxter_configs = test::scaled_count(1000);
  const model::PointOnLink tip = test::tip_point(baxter);
  model::PointOnLink f4 = baxter.point_on_frame("f4", 4, Eigen::Vector3d(0.05, 0.0, 0.0));
  for (int k = 0; k < baxter_configs; ++k) {
    const Eigen::VectorXd q = test::random_configuration(rng, baxter);
    fn({&baxter, tip, q, "baxter#" + std::to_string(k) + " tip"});
    fn({&baxter, f4, q, "baxter#" + std::to_string(k) + " f4"});
  }
  std::uniform_int_distribution<int> size(3, 50);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int chains = test::scaled_count(200);
  for (int c = 0; c < chains; ++c) {
    const model::Robot robot = test::random_chain(rng, size(rng));
    for (int k = 0; k < 5; ++k) {
      model::PointOnLink p = robot.point_on_frame("p", std::uniform_int_distribution<int>(0, robot.dof())(rng),
                                                  0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      p.frame_R_point = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      if (k == 0) p = test::tip_point(robot);
      fn({&robot, p, test::random_configuration(rng, robot),
          robot.name() + "#" + std::to_string(c) + "/" + std::to_string(k) + " frame " + std::to_string(p.frame)});
    }
  }
}

Eigen::VectorXd shifted(const Eigen::VectorXd& q, int j, double h) {
  Eigen::VectorXd out = q;
  out[j] += h;
  return out;
}

// Angular velocity omega with R(q + h e_j) R(q - h e_j)^T = exp(2h [omega]x) + O(h^3): the log, over 2h.
Eigen::Vector3d omega_from_rotations(const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus, double h) {
  const Eigen::AngleAxisd aa(plus * minus.transpose());
  return aa.angle() * aa.axis() / (2.0 * h);
}

Matrix6X jacobian_at(const Case& c) {
  Workspace ws(*c.robot);
  Matrix6X J(6, c.robot->dof());
  kinematics::compute_forward(*c.robot, c.q, ws);
  kinematics::point_jacobian(*c.robot, ws, c.point, J);
  return J;
}

// Column j = combine(read(q + h e_j), read(q - h e_j)), read taking a quantity off the forward kinematics.
template <class Read, class Combine>
Eigen::Matrix3Xd central_columns(const Case& c, Read read, Combine combine) {
  Workspace ws(*c.robot);
  Eigen::Matrix3Xd fd(3, c.robot->dof());
  for (int j = 0; j < fd.cols(); ++j) {
    kinematics::compute_forward(*c.robot, shifted(c.q, j, kStep), ws);
    const auto plus = read(ws);
    kinematics::compute_forward(*c.robot, shifted(c.q, j, -kStep), ws);
    fd.col(j) = combine(plus, read(ws));
  }
  return fd;
}

TEST(FiniteDifference, JacobianLinearRowsArePositionDerivatives) {
  Checker check("linear rows of point_jacobian vs d point_position_m / dq");
  for_each_case([&](const Case& c) {
    const Eigen::Matrix3Xd fd = central_columns(
        c, [&](const Workspace& ws) -> Eigen::Vector3d { return kinematics::point_position_m(ws, c.point); },
        [](const Eigen::Vector3d& plus, const Eigen::Vector3d& minus) -> Eigen::Vector3d {
          return (plus - minus) / (2.0 * kStep);
        });
    check.compare(jacobian_at(c).topRows<3>(), fd, c.label);
  });
}

TEST(FiniteDifference, JacobianAngularRowsAreRotationDerivatives) {
  Checker check("angular rows of point_jacobian vs log(R(q+h) R(q-h)^T) / 2h");
  for_each_case([&](const Case& c) {
    const Eigen::Matrix3Xd fd = central_columns(
        c, [&](const Workspace& ws) -> Eigen::Matrix3d { return kinematics::point_rotation(ws, c.point); },
        [](const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus) {
          return omega_from_rotations(plus, minus, kStep);
        });
    check.compare(jacobian_at(c).bottomRows<3>(), fd, c.label);
  });
}

TEST(FiniteDifference, KinematicHessianBlocksAreJacobianDerivatives) {
  Checker check("point_jacobian_derivatives block j vs dJ/dq_j");
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    Workspace ws(*c.robot);
    Matrix6X dJ(6, n * n), Jp(6, n), Jm(6, n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    kinematics::point_jacobian_derivatives(*c.robot, ws, c.point, dJ);
    for (int j = 0; j < n; ++j) {
      kinematics::compute_forward(*c.robot, shifted(c.q, j, kStep), ws);
      kinematics::point_jacobian(*c.robot, ws, c.point, Jp);
      kinematics::compute_forward(*c.robot, shifted(c.q, j, -kStep), ws);
      kinematics::point_jacobian(*c.robot, ws, c.point, Jm);
      const Matrix6X fd = (Jp - Jm) / (2.0 * kStep);
      check.compare(kinematics::jacobian_derivative_block(dJ, n, j), fd, c.label + " block " + std::to_string(j));
    }
  });
}

// The linear rows of the Hessian are second derivatives of the position: d2p/dq_i dq_j is symmetric in i, j.
TEST(KinematicHessian, LinearPartIsSymmetric) {
  Checker check("d(J_i)/dq_j vs d(J_j)/dq_i, linear rows", 1e-12, 1.0);
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    Workspace ws(*c.robot);
    Matrix6X dJ(6, n * n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    kinematics::point_jacobian_derivatives(*c.robot, ws, c.point, dJ);
    Eigen::MatrixXd a(3, n * n), b(3, n * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        a.col(j * n + i) = dJ.col(j * n + i).head<3>();
        b.col(j * n + i) = dJ.col(i * n + j).head<3>();
      }
    check.compare(a, b, c.label);
  });
}

// Eq 2.29 with our E(phi): J_A = blkdiag(I, E^-1) J is the derivative of [p; rpy(R)]. RPY is singular at
// pitch = +-pi/2 (E^-1 has 1/cos(pitch)), so configurations with |cos(pitch)| < 0.1 are skipped and counted.
TEST(FiniteDifference, AnalyticJacobianIsPoseDerivative) {
  Checker check("analytic_jacobian vs d [p; rpy_from_rotation(R)] / dq");
  int skipped = 0, used = 0;
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    if (c.point.frame == 0) return;  // a point on the base does not move
    Workspace ws(*c.robot);
    Matrix6X J(6, n), JA(6, n), fd(6, n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, c.point));
    if (std::abs(std::cos(rpy.y())) < 0.1) {
      ++skipped;
      return;
    }
    ++used;
    kinematics::point_jacobian(*c.robot, ws, c.point, J);
    kinematics::analytic_jacobian(J, rpy, JA);
    for (int j = 0; j < n; ++j) {
      kinematics::compute_forward(*c.robot, shifted(c.q, j, kStep), ws);
      const Eigen::Vector3d p_plus = kinematics::point_position_m(ws, c.point);
      const Eigen::Vector3d a_plus = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, c.point));
      kinematics::compute_forward(*c.robot, shifted(c.q, j, -kStep), ws);
      const Eigen::Vector3d p_minus = kinematics::point_position_m(ws, c.point);
      const Eigen::Vector3d a_minus = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, c.point));
      fd.col(j).head<3>() = (p_plus - p_minus) / (2.0 * kStep);
      for (int k = 0; k < 3; ++k)  // roll and yaw may wrap at +-pi between the two samples
        fd(3 + k, j) = std::remainder(a_plus[k] - a_minus[k], 2.0 * std::numbers::pi) / (2.0 * kStep);
    }
    check.compare(JA, fd, c.label);
  });
  std::cout << "[ skipped  ] " << skipped << " of " << skipped + used
            << " cases with |cos(pitch)| < 0.1 (RPY singularity at pitch = +-pi/2)\n";
  EXPECT_GT(used, 10 * skipped);
}

// Eq 2.40: Phi maps the body twist of a link-fixed frame A to that of another frame B on the same link.
// Both twists come from the base-frame Jacobians of the two points, rotated into their own frames by hand.
TEST(Adjoint, MapsTwistBetweenPointsOnOneLink) {
  Checker check("adjoint_to_child(A_T_B) V_A vs V_B from point_jacobian of B", 1e-9, 1e-3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    model::PointOnLink b = c.robot->point_on_frame("b", c.point.frame, 0.4 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    b.frame_R_point = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    Workspace ws(*c.robot);
    Matrix6X JA(6, n), JB(6, n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    kinematics::point_jacobian(*c.robot, ws, c.point, JA);
    kinematics::point_jacobian(*c.robot, ws, b, JB);
    const Eigen::Isometry3d base_T_a = kinematics::point_pose(ws, c.point), base_T_b = kinematics::point_pose(ws, b);
    Eigen::VectorXd qdot(n);
    for (int i = 0; i < n; ++i) qdot[i] = u(rng);
    kinematics::Matrix6 to_a = kinematics::Matrix6::Zero(), to_b = kinematics::Matrix6::Zero();
    to_a.topLeftCorner<3, 3>() = to_a.bottomRightCorner<3, 3>() = base_T_a.linear().transpose();
    to_b.topLeftCorner<3, 3>() = to_b.bottomRightCorner<3, 3>() = base_T_b.linear().transpose();
    const Eigen::Matrix<double, 6, 1> va = to_a * (JA * qdot), vb = to_b * (JB * qdot);
    const Eigen::Matrix<double, 6, 1> mapped = kinematics::adjoint_to_child(base_T_a.inverse() * base_T_b) * va;
    check.compare(mapped, vb, c.label);
  });
}

TEST(Jacobian, BodyJacobianIsRotatedBaseJacobian) {
  Checker check("point_body_jacobian vs blkdiag(R^T, R^T) point_jacobian", 1e-12, 1.0);
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    Workspace ws(*c.robot);
    Matrix6X J(6, n), body(6, n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    kinematics::point_jacobian(*c.robot, ws, c.point, J);
    kinematics::point_body_jacobian(*c.robot, ws, c.point, body);
    kinematics::Matrix6 rot = kinematics::Matrix6::Zero();
    rot.topLeftCorner<3, 3>() = rot.bottomRightCorner<3, 3>() = kinematics::point_rotation(ws, c.point).transpose();
    check.compare(body, rot * J, c.label);
  });
}

// Columns of joints after the point's frame are zero, exactly (the point does not depend on them).
TEST(Jacobian, ColumnsAfterThePointFrameAreZero) {
  for_each_case([&](const Case& c) {
    const int n = c.robot->dof();
    Workspace ws(*c.robot);
    Matrix6X J(6, n), dJ(6, n * n);
    kinematics::compute_forward(*c.robot, c.q, ws);
    kinematics::point_jacobian(*c.robot, ws, c.point, J);
    kinematics::point_jacobian_derivatives(*c.robot, ws, c.point, dJ);
    const int f = c.point.frame;
    ASSERT_TRUE(J.rightCols(n - f).isZero(0.0)) << c.label;
    for (int j = 0; j < n; ++j) {
      const auto block = kinematics::jacobian_derivative_block(dJ, n, j);
      ASSERT_TRUE(block.rightCols(n - f).isZero(0.0)) << c.label;
      if (j >= f) {
        ASSERT_TRUE(block.isZero(0.0)) << c.label << " block " << j;
      }
    }
  });
}

}  // namespace
}  // namespace holotrack
