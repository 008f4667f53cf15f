#pragma once
// Powell's damped BFGS update (Nocedal & Wright, Numerical Optimization, Procedure 18.2), shared by the SQP's dense
// model (sqp_hessian.cpp) and its stagewise one (StagewiseHessian): where s'y < 0.2 s'Bs the pair is moved towards
// B s until s'y = 0.2 s'Bs, so that B stays positive definite. No allocation.
#include <Eigen/Core>

namespace holotrack::solvers {

// B <- B - Bs Bs' / s'Bs + y y' / s'y with the damped y, given Bs = B s. y is left as the pair the update used.
// Returns false, B unchanged, when the step is too short to carry curvature (s'Bs at B's roundoff, a line-search
// failure) or the pair is not finite, and, with skip_downward_curvature, when s'y <= 0.
inline bool damped_bfgs_update(Eigen::Ref<Eigen::MatrixXd> B, const Eigen::Ref<const Eigen::VectorXd>& s,
                               Eigen::Ref<Eigen::VectorXd> y, const Eigen::Ref<const Eigen::VectorXd>& Bs,
                               bool skip_downward_curvature) noexcept {
  const double sBs = s.dot(Bs);
  if (!(sBs > 1e-14 * B.diagonal().maxCoeff() * s.squaredNorm()) || s.lpNorm<Eigen::Infinity>() < 1e-13) return false;
  double sy = s.dot(y);
  if (skip_downward_curvature && !(sy > 0.0)) return false;
  if (sy < 0.2 * sBs) {
    const double theta = 0.8 * sBs / (sBs - sy);
    y = theta * y + (1.0 - theta) * Bs;
    sy = s.dot(y);
  }
  if (!(sy > 1e-300) || !y.allFinite()) return false;
  const double inv_sy = 1.0 / sy, inv_sBs = 1.0 / sBs;
  for (Eigen::Index j = 0; j < B.cols(); ++j) B.col(j) += (y[j] * inv_sy) * y - (Bs[j] * inv_sBs) * Bs;  // no temporary
  return true;
}

}  // namespace holotrack::solvers
