#include "holotrack/control/constraint_residual.hpp"

#include <algorithm>

namespace holotrack::control {

double constraint_residual(const kinematics::Workspace& ws,
                           std::vector<manipulability::ConstrainedJacobian>& constrained,
                           std::optional<RemoteCentreRows>& rcm, const Eigen::Ref<const Eigen::VectorXd>& u,
                           const Eigen::Ref<const Eigen::VectorXd>& targets, Eigen::Ref<Eigen::VectorXd> work) {
  double residual = 0.0;
  int row = 0;
  for (auto& cj : constrained) {
    cj.compute(ws, manipulability::ConstrainedJacobian::Level::ConstraintRows);
    auto r = work.head(cj.m());
    r.noalias() = cj.constraint_rows() * u.head(cj.b());
    r -= targets.segment(row, cj.m());
    residual = std::max(residual, r.lpNorm<Eigen::Infinity>());
    row += cj.m();
  }
  if (rcm) {
    rcm->compute(ws, false);
    residual = std::max(residual, rcm->error().lpNorm<Eigen::Infinity>());
  }
  return residual;
}

}  // namespace holotrack::control
