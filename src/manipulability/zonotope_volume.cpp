// The manipulability polytope's volume in closed form, as a zonotope (eqs 2.52-2.54; index_gradients.hpp).
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double sign(double x) { return x > 0.0 ? 1.0 : x < 0.0 ? -1.0 : 0.0; }

}  // namespace

ZonotopeVolumeGradient::ZonotopeVolumeGradient(int rows, int cols)
    : rows_(rows), cols_(cols), G_(Eigen::MatrixXd::Zero(rows, cols)), X_(Eigen::MatrixXd::Zero(rows, cols)) {}

double ZonotopeVolumeGradient::compute(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd_max,
                                       const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad) {
  const bool with_gradient = grad.size() > 0;
  if ((rows_ != 2 && rows_ != 3) || J.rows() != rows_ || J.cols() != cols_ || qd_max.size() != cols_ ||
      (with_gradient && (dJ.rows() != rows_ || dJ.cols() != cols_ * cols_ || grad.size() != cols_))) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  const int n = cols_;
  for (int i = 0; i < n; ++i) G_.col(i) = (2.0 * qd_max[i]) * J.col(i);  // g_i = 2 qd_max_i J_:i
  X_.setZero();
  double volume = 0.0;
  if (rows_ == 2) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const double det = G_(0, a) * G_(1, b) - G_(1, a) * G_(0, b);
        volume += std::abs(det);
        const double s = sign(det);  // d|det| = s (cofactors . dG)
        X_(0, a) += s * G_(1, b), X_(1, a) -= s * G_(0, b);
        X_(0, b) -= s * G_(1, a), X_(1, b) += s * G_(0, a);
      }
  } else {
    for (int a = 0; a < n; ++a) {
      const Eigen::Vector3d ga = G_.col(a);
      for (int b = a + 1; b < n; ++b) {
        const Eigen::Vector3d gb = G_.col(b), ab = ga.cross(gb);
        for (int c = b + 1; c < n; ++c) {
          const Eigen::Vector3d gc = G_.col(c);
          const double det = ab.dot(gc);  // det [g_a g_b g_c]
          volume += std::abs(det);
          const double s = sign(det);
          if (s == 0.0 || !with_gradient) continue;
          X_.col(a) += s * gb.cross(gc);  // cofactor columns: d det / d g_a = g_b x g_c, ...
          X_.col(b) += s * gc.cross(ga);
          X_.col(c) += s * ab;
        }
      }
    }
  }
  if (with_gradient) {
    for (int i = 0; i < n; ++i) X_.col(i) *= 2.0 * qd_max[i];  // dg_i = 2 qd_max_i dJ_:i
    contract_derivatives(X_, dJ, grad);
  }
  return volume;
}

}  // namespace holotrack::manipulability
