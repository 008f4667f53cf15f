// Velocity and force manipulability ellipsoids (thesis 2.6, from [69]).
#include <Eigen/SVD>
#include <limits>

#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {

// Semi-axes sqrt(eig(J J^T)) = sigma_i(J), directions the eigenvectors of J J^T = left singular vectors.
Ellipsoid velocity_ellipsoid(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU);
  const Eigen::Index k = J.rows(), m = svd.singularValues().size();
  Ellipsoid e;
  e.semi_axes = Eigen::VectorXd::Zero(k);      // k > n: the missing sigma are 0
  e.semi_axes.head(m) = svd.singularValues();  // JacobiSVD sorts descending
  e.directions = svd.matrixU();
  return e;
}

// Semi-axes sqrt(eig((J J^T)^-1)) = 1 / sigma_i, the same directions; +inf along singular ones.
Ellipsoid force_ellipsoid(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  const Ellipsoid v = velocity_ellipsoid(J);
  const Eigen::Index k = J.rows();
  Ellipsoid e;
  e.semi_axes.resize(k);
  e.directions.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {  // reverse: the smallest sigma gives the largest force axis
    const double s = v.semi_axes[k - 1 - i];
    e.semi_axes[i] = s > 0.0 ? 1.0 / s : std::numeric_limits<double>::infinity();
    e.directions.col(i) = v.directions.col(k - 1 - i);
  }
  return e;
}

}  // namespace holotrack::manipulability
