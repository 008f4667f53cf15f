// Roll-pitch-yaw angles (eqs 2.8-2.9, 2.15-2.17) and the rate matrix E(phi), omega = E(phi) phi' (eqs 2.27-2.28).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

// Eq 2.9 exactly as printed in the thesis, phi = [phi_x, phi_y, phi_z].
Eigen::Matrix3d eq_2_9(const Eigen::Vector3d& phi) {
  const double cx = std::cos(phi.x()), sx = std::sin(phi.x()), cy = std::cos(phi.y()), sy = std::sin(phi.y()),
               cz = std::cos(phi.z()), sz = std::sin(phi.z());
  Eigen::Matrix3d r;
  r << cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz, cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz,
      -sy, sx * cy, cx * cy;
  return r;
}

// Eq 2.28 exactly as printed in the thesis.
Eigen::Matrix3d eq_2_28_as_printed(const Eigen::Vector3d& phi) {
  const double cx = std::cos(phi.x()), sx = std::sin(phi.x()), cy = std::cos(phi.y()), sy = std::sin(phi.y());
  Eigen::Matrix3d m;
  m << 1.0, 0.0, sy, 0.0, cx, -cy * sx, 0.0, sx, cy * cx;
  return m;
}

Eigen::Matrix3d rotation_xyz(const Eigen::Vector3d& phi) {  // R = Rx Ry Rz, the X-Y-Z convention
  return (Eigen::AngleAxisd(phi.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(phi.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// The matrix E with omega = E phi' for a rotation parameterisation, by central differences: column k is
// log(R(phi + h e_k) R(phi - h e_k)^T) / 2h, accurate to O(h^2) (~1e-10 with h = 1e-5).
template <class RotationOf>
Eigen::Matrix3d rate_matrix_by_differences(const RotationOf& rotation_of, const Eigen::Vector3d& phi) {
  constexpr double h = 1e-5;
  Eigen::Matrix3d e;
  for (int k = 0; k < 3; ++k) {
    const Eigen::AngleAxisd aa(rotation_of(phi + h * Eigen::Vector3d::Unit(k)) *
                               rotation_of(phi - h * Eigen::Vector3d::Unit(k)).transpose());
    e.col(k) = aa.angle() * aa.axis() / (2.0 * h);
  }
  return e;
}

Eigen::Vector3d random_rpy(std::mt19937& rng) {
  std::uniform_real_distribution<double> around(-pi, pi), half(-pi / 2, pi / 2);
  return {around(rng), half(rng), around(rng)};
}

TEST(Rpy, RotationMatchesEq29AsPrinted) {
  std::mt19937 rng(1);
  double worst = 0.0;
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::Vector3d phi = random_rpy(rng);
    worst = std::max(worst, (kinematics::rotation_from_rpy(phi) - eq_2_9(phi)).cwiseAbs().maxCoeff());
  }
  std::cout << "[ max err  ] rotation_from_rpy vs eq 2.9: " << worst << "\n";
  EXPECT_LT(worst, 1e-15);
}

// Round trip; roll and yaw are ill-conditioned near pitch = +-pi/2 (they come from entries of size cos(pitch)),
// so the error allowed grows like eps / |cos(pitch)|.
TEST(Rpy, AnglesFromRotationInvertRotationFromAngles) {
  std::mt19937 rng(2);
  double worst_scaled = 0.0;
  for (int k = 0; k < test::scaled_count(10000); ++k) {
    const Eigen::Vector3d phi = random_rpy(rng);
    const Eigen::Vector3d back = kinematics::rpy_from_rotation(kinematics::rotation_from_rpy(phi));
    const double scaled = (back - phi).cwiseAbs().maxCoeff() * std::abs(std::cos(phi.y()));
    worst_scaled = std::max(worst_scaled, scaled);
    ASSERT_LE(scaled, 1e-14) << "phi = " << phi.transpose() << ", back = " << back.transpose();
  }
  std::cout << "[ max err  ] rpy round trip, max |error| * |cos(pitch)| = " << worst_scaled << "\n";
}

TEST(Rpy, GimbalLockStillReproducesTheRotation) {
  for (const double pitch : {pi / 2, -pi / 2}) {
    const Eigen::Matrix3d r = kinematics::rotation_from_rpy({0.3, pitch, -1.1});
    const Eigen::Vector3d phi = kinematics::rpy_from_rotation(r);
    EXPECT_NEAR(phi.y(), pitch, 1e-7);
    EXPECT_TRUE(kinematics::rotation_from_rpy(phi).isApprox(r, 1e-7)) << phi.transpose();
  }
}

// Our E(phi) is the rate matrix of eq 2.8 (R = Rz Ry Rx): omega = phi_z' z + phi_y' Rz y + phi_x' Rz Ry x.
TEST(Rpy, RateMatrixMatchesDifferencesOfEq28) {
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::Vector3d phi = random_rpy(rng);
    const Eigen::Matrix3d fd = rate_matrix_by_differences(kinematics::rotation_from_rpy, phi);
    worst = std::max(worst, (kinematics::rpy_rate_matrix(phi) - fd).cwiseAbs().maxCoeff());
  }
  std::cout << "[ max err  ] rpy_rate_matrix vs differences of eq 2.8: " << worst << "\n";
  EXPECT_LT(worst, 1e-8);
}

// The thesis prints eq 2.28 = [1 0 sy; 0 cx -cy sx; 0 sx cy cx] as the rate matrix of its RPY angles. It is
// not: it is the rate matrix of the X-Y-Z convention R = Rx Ry Rz, not of eq 2.8's R = Rz Ry Rx. This test
// documents the erratum: it asserts the mismatch for generic angles, and that the printed matrix does fit X-Y-Z.
TEST(Rpy, ThesisEq228AsPrintedIsNotTheRateMatrixOfEq28) {
  const Eigen::Vector3d phi(0.3, -0.4, 0.5);
  const Eigen::Matrix3d truth = rate_matrix_by_differences(kinematics::rotation_from_rpy, phi);
  const Eigen::Matrix3d printed = eq_2_28_as_printed(phi);
  const Eigen::Matrix3d ours = kinematics::rpy_rate_matrix(phi);
  const Eigen::IOFormat fmt(6, 0, ", ", "; ", "", "", "[", "]");
  std::cout << "[ eq 2.28  ] phi = (0.3, -0.4, 0.5) rad\n"
            << "             finite differences of eq 2.8: " << truth.format(fmt) << "\n"
            << "             rpy_rate_matrix (ours):       " << ours.format(fmt) << "\n"
            << "             eq 2.28 as printed:           " << printed.format(fmt) << "\n"
            << "             max |printed - truth| = " << (printed - truth).cwiseAbs().maxCoeff()
            << ", max |ours - truth| = " << (ours - truth).cwiseAbs().maxCoeff() << "\n";
  EXPECT_LT((ours - truth).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT((printed - truth).cwiseAbs().maxCoeff(), 0.3);
  // What the printed matrix is: the rate matrix of R = Rx Ry Rz.
  EXPECT_LT((printed - rate_matrix_by_differences(rotation_xyz, phi)).cwiseAbs().maxCoeff(), 1e-8);

  // Generic angles: the printed matrix is wrong everywhere except near phi = 0 (where both are ~identity).
  std::mt19937 rng(4);
  double smallest_mismatch = INFINITY;
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::Vector3d p = random_rpy(rng);
    if (p.norm() < 0.1) continue;
    const Eigen::Matrix3d fd = rate_matrix_by_differences(kinematics::rotation_from_rpy, p);
    smallest_mismatch = std::min(smallest_mismatch, (eq_2_28_as_printed(p) - fd).cwiseAbs().maxCoeff());
    ASSERT_LT((kinematics::rpy_rate_matrix(p) - fd).cwiseAbs().maxCoeff(), 1e-8) << p.transpose();
    ASSERT_LT((eq_2_28_as_printed(p) - rate_matrix_by_differences(rotation_xyz, p)).cwiseAbs().maxCoeff(), 1e-8);
  }
  std::cout << "             over random phi (|phi| >= 0.1): smallest max|printed - truth| = " << smallest_mismatch
            << "\n";
  EXPECT_GT(smallest_mismatch, 1e-3);
}

// analytic_jacobian applies E^-1 (closed form) to the angular rows: E E^-1 = I away from cos(pitch) = 0.
TEST(Rpy, AnalyticJacobianAppliesTheInverseRateMatrix) {
  std::mt19937 rng(5);
  for (int k = 0; k < test::scaled_count(1000); ++k) {
    const Eigen::Vector3d phi = random_rpy(rng);
    if (std::abs(std::cos(phi.y())) < 0.1) continue;
    kinematics::Matrix6X J = kinematics::Matrix6X::Zero(6, 6), JA(6, 6);
    J.setIdentity();
    kinematics::analytic_jacobian(J, phi, JA);
    EXPECT_TRUE(JA.topRows<3>().isApprox(J.topRows<3>()));
    const Eigen::Matrix3d product = kinematics::rpy_rate_matrix(phi) * JA.bottomRightCorner<3, 3>();
    EXPECT_LT((product - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12) << phi.transpose();
    EXPECT_TRUE((JA.bottomLeftCorner<3, 3>().isZero(0.0)));
  }
}

}  // namespace
}  // namespace holotrack
