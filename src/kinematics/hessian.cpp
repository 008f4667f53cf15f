#include "holotrack/kinematics/hessian.hpp"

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
