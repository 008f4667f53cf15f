#include "holotrack/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>

namespace holotrack::kinematics {
namespace {

// Rotation about a unit axis by angle (Rodrigues, eq 2.5), for axes that are not canonical.
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double c, double s) {
  const double v = 1.0 - c;
  Eigen::Matrix3d r;
  r << c + a.x() * a.x() * v, a.x() * a.y() * v - a.z() * s, a.x() * a.z() * v + a.y() * s,
      a.y() * a.x() * v + a.z() * s, c + a.y() * a.y() * v, a.y() * a.z() * v - a.x() * s,
      a.z() * a.x() * v - a.y() * s, a.z() * a.y() * v + a.x() * s, c + a.z() * a.z() * v;
  return r;
}

// sin and cos of a joint angle. glibc's sincos is about half the cost of Baxter's forward kinematics, so
// joint angles |x| <= 1e5 rad take this path: x = j pi/2 + r with |r| <= pi/4 (Cody-Waite reduction with pi/2
// in three parts of 33 + 33 + 53 bits, exact for |j| < 2^20), then the Cephes minimax polynomials for sin and
// cos on [-pi/4, pi/4]. Measured against glibc: at most 2 ulp, at most 2.2e-16 absolute, over |x| <= 1e5
// (tests/kinematics/forward_test.cpp). Larger or non-finite angles fall back to std::sin / std::cos.
inline void sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double pio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double pio2_2t = 2.02226624879595063154e-21;  // pi/2 - pio2_1 - pio2_2
  constexpr double round_shift = 6755399441055744.0;      // 1.5 * 2^52: adding it rounds to an integer
  const double jd = (x * two_over_pi + round_shift) - round_shift;
  const double r = ((x - jd * pio2_1) - jd * pio2_2) - jd * pio2_2t;
  const double z = r * r;
  const double sin_r =
      r + r * z *
              (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z + 2.75573136213857245213e-6) * z -
                 1.98412698295895385996e-4) *
                    z +
                8.33333333332211858878e-3) *
                   z -
               1.66666666666666307295e-1);
  const double cos_r =
      1.0 - 0.5 * z +
      z * z *
          (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z - 2.75573141792967388112e-7) * z +
             2.48015872888517045348e-5) *
                z -
            1.38888888888730564116e-3) *
               z +
           4.16666666666665929218e-2);
  // Quadrant j mod 4: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
  const long j = static_cast<long>(jd);
  const bool odd = j & 1;
  const double a = odd ? cos_r : sin_r, b = odd ? sin_r : cos_r;
  s = (j & 2) ? -a : a;
  c = ((j + 1) & 2) ? -b : b;
}

// Which canonical axis (+-x, +-y, +-z) a unit axis is exactly, as index 0..2 and sign; index -1 otherwise.
// URDF axes are mostly canonical (the thesis: "r_pi is always one of the canonical unit vectors"); a rotation
// about one of them only mixes two columns, e^{[z]x q} = [c -s 0; s c 0; 0 0 1], instead of a full product.
struct CanonicalAxis {
  int index = -1;
  double sign = 1.0;
};
inline CanonicalAxis canonical(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    if (a[k1] == 0.0 && a[k2] == 0.0 && (a[k] == 1.0 || a[k] == -1.0)) return {k, a[k]};
  }
  return {};
}

// R = J * e^{[sign e_K]x q}: column K stays, the other two turn in their plane (eq 2.10 with r_pi canonical).
// K is a template parameter so that every index is a constant and the arrays stay in registers.
template <int K>
inline void rotate_about_canonical(double* R, const double* J, double c, double ss) {
  constexpr int K1 = (K + 1) % 3, K2 = (K + 2) % 3;
  for (int r = 0; r < 3; ++r) {
    R[3 * K + r] = J[3 * K + r];
    R[3 * K1 + r] = c * J[3 * K1 + r] + ss * J[3 * K2 + r];
    R[3 * K2 + r] = c * J[3 * K2 + r] - ss * J[3 * K1 + r];
  }
}

}  // namespace

void compute_forward(const model::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) {
  ws.q = q;
  const int n = robot.dof();
  // The running pose of F_{i-1} lives in scalar locals: R[3 * c + r] (column-major) and p. Scalars (rather than
  // an Eigen::Matrix3d updated column by column) avoid store-to-load forwarding stalls between iterations.
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  ws.base_R_frame[0].setIdentity();
  ws.base_p_frame_m.col(0).setZero();
  constexpr int kChunk = 64;
  double sines[kChunk], cosines[kChunk];
  for (int i = 0; i < n; ++i) {
    if (i % kChunk == 0) {  // sin/cos of the next joints first: independent, so they pipeline
      const int m = std::min(kChunk, n - i);
      for (int k = 0; k < m; ++k) sin_cos(q[i + k], sines[k], cosines[k]);
    }
    const model::Joint& joint = robot.joint(i);
    // T_{0,i} = T_{0,i-1} * parent_T_joint * motion(q_i)   (eq 2.12); A = parent_T_joint, column-major 4x4.
    const double* A = joint.parent_T_joint.matrix().data();
    for (int r = 0; r < 3; ++r) p[r] += R[r] * A[12] + R[3 + r] * A[13] + R[6 + r] * A[14];
    double J[9];  // orientation of the joint frame at q_i = 0: R * A
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) J[3 * c + r] = R[r] * A[4 * c] + R[3 + r] * A[4 * c + 1] + R[6 + r] * A[4 * c + 2];
    const CanonicalAxis axis_kind = canonical(joint.axis_in_joint);
    const double sign = axis_kind.sign;
    double z[3];
    switch (axis_kind.index) {
      case 0: z[0] = sign * J[0], z[1] = sign * J[1], z[2] = sign * J[2]; break;
      case 1: z[0] = sign * J[3], z[1] = sign * J[4], z[2] = sign * J[5]; break;
      case 2: z[0] = sign * J[6], z[1] = sign * J[7], z[2] = sign * J[8]; break;
      default: {
        const Eigen::Vector3d& a = joint.axis_in_joint;
        for (int r = 0; r < 3; ++r) z[r] = J[r] * a.x() + J[3 + r] * a.y() + J[6 + r] * a.z();
      }
    }
    if (joint.type == model::JointType::Revolute) {
      const double c = cosines[i % kChunk], s = sines[i % kChunk];
      switch (axis_kind.index) {
        case 0: rotate_about_canonical<0>(R, J, c, sign * s); break;
        case 1: rotate_about_canonical<1>(R, J, c, sign * s); break;
        case 2: rotate_about_canonical<2>(R, J, c, sign * s); break;
        default: {
          const Eigen::Matrix3d rot = axis_rotation(joint.axis_in_joint, c, s);
          for (int cc = 0; cc < 3; ++cc)
            for (int r = 0; r < 3; ++r)
              R[3 * cc + r] = J[r] * rot(0, cc) + J[3 + r] * rot(1, cc) + J[6 + r] * rot(2, cc);
        }
      }
    } else {
      for (int r = 0; r < 9; ++r) R[r] = J[r];
      for (int r = 0; r < 3; ++r) p[r] += z[r] * q[i];
    }
    double* R_out = ws.base_R_frame[static_cast<std::size_t>(i + 1)].data();
    double* p_out = ws.base_p_frame_m.col(i + 1).data();
    double* z_out = ws.base_axis.col(i).data();
    for (int r = 0; r < 9; ++r) R_out[r] = R[r];
    for (int r = 0; r < 3; ++r) p_out[r] = p[r], z_out[r] = z[r];
  }
  ws.forward_valid = true;
}

Eigen::Vector3d point_position_m(const Workspace& ws, const model::PointOnLink& point) {
  const auto f = static_cast<std::size_t>(point.frame);
  return ws.base_p_frame_m.col(point.frame) + ws.base_R_frame[f] * point.offset_in_frame_m;
}

Eigen::Matrix3d point_rotation(const Workspace& ws, const model::PointOnLink& point) {
  return ws.base_R_frame[static_cast<std::size_t>(point.frame)] * point.frame_R_point;
}

Eigen::Isometry3d point_pose(const Workspace& ws, const model::PointOnLink& point) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = point_rotation(ws, point);
  t.translation() = point_position_m(ws, point);
  return t;
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r) {
  const double yaw = std::atan2(r(1, 0), r(0, 0));                                              // eq 2.17
  const double pitch = std::atan2(-r(2, 0), std::sqrt(r(2, 1) * r(2, 1) + r(2, 2) * r(2, 2)));  // eq 2.16
  // Roll from Rz(yaw)^T R = Ry(pitch) Rx(roll): equal to eq 2.15, atan2(r32, r33), away from pitch = +-pi/2,
  // and still consistent with the computed yaw at (or near) the singularity, where r32 and r33 are round-off
  // and eq 2.15 would return a roll that does not reproduce R together with the yaw.
  const double cz = std::cos(yaw), sz = std::sin(yaw);
  const double roll = std::atan2(sz * r(0, 2) - cz * r(1, 2), cz * r(1, 1) - sz * r(0, 1));
  return {roll, pitch, yaw};
}

}  // namespace holotrack::kinematics
