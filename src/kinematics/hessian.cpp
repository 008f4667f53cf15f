#include "holotrack/kinematics/hessian.hpp"

#include <algorithm>

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::kinematics {

// Column i of J is J_i = [a_i; w_i] with a_i = z_i x (p - o_i), w_i = z_i (revolute) or a_i = z_i, w_i = 0
// (prismatic), for joints i before the point's frame. A revolute joint j turns everything after it about z_j, so
// for j <= i it turns both a_i and w_i: dJ_i/dq_j = [z_j x a_i; z_j x w_i] (Jacobi identity applied to
// d(z_i x (p - o_i)) = (z_j x z_i) x (p - o_i) + z_i x (z_j x (p - o_i))). For j > i joint j moves only p, by
// dp/dq_j = a_j, so dJ_i/dq_j = [z_i x a_j; 0] for revolute i and 0 for prismatic i. A prismatic joint j
// translates what follows it without turning it: dJ_i/dq_j = 0 for j <= i. The linear rows are therefore
// symmetric, d2p/dq_i dq_j = z_min(i,j) x a_max(i,j), and each such product is computed once.
void point_jacobian_derivatives(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                                Eigen::Ref<Matrix6X> dJ) {
  const int n = robot.dof();
  const Eigen::Vector3d p = point_position_m(ws, point);
  dJ.setZero();
  const Eigen::Index stride = dJ.outerStride();
  double* base = dJ.data();
  auto column = [&](int block, int col) { return base + stride * (static_cast<Eigen::Index>(block) * n + col); };
  const double* z_all = ws.base_axis.data();
  const double* o_all = ws.base_p_frame_m.data();
  const int f = std::min(point.frame, n);
  for (int j = 0; j < f; ++j) {
    const double* zj = z_all + 3 * j;
    const bool j_revolute = robot.joint(j).type == model::JointType::Revolute;
    double a[3];  // linear part of J_j
    if (j_revolute) {
      const double* o = o_all + 3 * (j + 1);
      const double r0 = p.x() - o[0], r1 = p.y() - o[1], r2 = p.z() - o[2];
      a[0] = zj[1] * r2 - zj[2] * r1;
      a[1] = zj[2] * r0 - zj[0] * r2;
      a[2] = zj[0] * r1 - zj[1] * r0;
    } else {
      a[0] = zj[0], a[1] = zj[1], a[2] = zj[2];
    }
    for (int i = 0; i <= j; ++i) {
      if (robot.joint(i).type != model::JointType::Revolute) continue;  // prismatic i: both entries are zero
      const double* zi = z_all + 3 * i;
      const double v0 = zi[1] * a[2] - zi[2] * a[1], v1 = zi[2] * a[0] - zi[0] * a[2], v2 = zi[0] * a[1] - zi[1] * a[0];
      double* d = column(i, j);  // dJ_j/dq_i, i <= j: [z_i x a_j; z_i x w_j]
      d[0] = v0, d[1] = v1, d[2] = v2;
      if (j_revolute) {
        d[3] = zi[1] * zj[2] - zi[2] * zj[1];
        d[4] = zi[2] * zj[0] - zi[0] * zj[2];
        d[5] = zi[0] * zj[1] - zi[1] * zj[0];
      }
      if (i < j) {  // dJ_i/dq_j, j > i: [z_i x a_j; 0]
        double* e = column(j, i);
        e[0] = v0, e[1] = v1, e[2] = v2;
      }
    }
  }
}

}  // namespace holotrack::kinematics

namespace holotrack::kinematics {

// The structure above in terms of the Jacobian's own columns J_c = [a_c; w_c] (zero for joints after the point's
// frame): z_c = w_c for revolute c and z_c = a_c for prismatic c, so that dJ_c/dq_d = [d rev] [z_d x a_c; z_d x w_c]
// for d <= c and [c rev] [z_c x a_d; 0] for d > c. With x.(z x a) = z.(a x x) = a.(x x z):
//   g_d = [d rev] z_d . sum_{c >= d} (a_c x x_c + w_c x y_c) + a_d . sum_{c < d, c rev} (x_c x z_c)
// (x_c, y_c the linear and angular parts of X's column c): one suffix and one prefix sum.
void contract_jacobian_derivatives(const model::Robot& robot, const Eigen::Ref<const Matrix6X>& base_J,
                                   const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::VectorXd> g) {
  const int n = robot.dof();
  const int cols = static_cast<int>(X.cols());
  const bool angular = X.rows() == 6;
  const double* J = base_J.data();
  const Eigen::Index js = base_J.outerStride();
  const double* Xd = X.data();
  const Eigen::Index xs = X.outerStride();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;  // suffix sum
  for (int d = n - 1; d >= 0; --d) {
    const double* jd = J + js * d;
    const bool revolute = robot.joint(d).type == model::JointType::Revolute;
    if (d < cols) {
      const double* x = Xd + xs * d;
      s0 += jd[1] * x[2] - jd[2] * x[1];
      s1 += jd[2] * x[0] - jd[0] * x[2];
      s2 += jd[0] * x[1] - jd[1] * x[0];
      if (angular && revolute) {
        s0 += jd[4] * x[5] - jd[5] * x[4];
        s1 += jd[5] * x[3] - jd[3] * x[5];
        s2 += jd[3] * x[4] - jd[4] * x[3];
      }
    }
    g[d] = revolute ? jd[3] * s0 + jd[4] * s1 + jd[5] * s2 : 0.0;
  }
  double p0 = 0.0, p1 = 0.0, p2 = 0.0;  // prefix sum
  for (int d = 0; d < n; ++d) {
    const double* jd = J + js * d;
    g[d] += jd[0] * p0 + jd[1] * p1 + jd[2] * p2;
    if (d < cols && robot.joint(d).type == model::JointType::Revolute) {
      const double* x = Xd + xs * d;
      p0 += x[1] * jd[5] - x[2] * jd[4];
      p1 += x[2] * jd[3] - x[0] * jd[5];
      p2 += x[0] * jd[4] - x[1] * jd[3];
    }
  }
}

// (dJ/dq_d) v = [d rev] [z_d x sum_{c >= d} v_c a_c; z_d x sum_{c >= d} v_c w_c] + [(sum_{c < d, c rev} v_c z_c) x a_d;
// 0].
void jacobian_derivatives_times(const model::Robot& robot, const Eigen::Ref<const Matrix6X>& base_J,
                                const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Matrix6X> out) {
  const int n = robot.dof();
  const int cols = static_cast<int>(v.size());
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum_w = Eigen::Vector3d::Zero();
  for (int d = n - 1; d >= 0; --d) {
    const auto jd = base_J.col(d);
    const bool revolute = robot.joint(d).type == model::JointType::Revolute;
    if (d < cols) {
      sum_a += v[d] * jd.head<3>();
      if (revolute) sum_w += v[d] * jd.tail<3>();
    }
    if (revolute) {
      const Eigen::Vector3d z = jd.tail<3>();
      out.col(d).head<3>() = z.cross(sum_a);
      out.col(d).tail<3>() = z.cross(sum_w);
    } else {
      out.col(d).setZero();
    }
  }
  Eigen::Vector3d prefix = Eigen::Vector3d::Zero();
  for (int d = 0; d < n; ++d) {
    const auto jd = base_J.col(d);
    out.col(d).head<3>() += prefix.cross(jd.head<3>());
    if (d < cols && robot.joint(d).type == model::JointType::Revolute) prefix += v[d] * jd.tail<3>();
  }
}

}  // namespace holotrack::kinematics
