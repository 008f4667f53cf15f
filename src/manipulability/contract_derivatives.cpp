// The contraction grad_j = <X, dJ/dq_j>_F shared by every index gradient (index_gradients.hpp).
#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {

void contract_derivatives(const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                          Eigen::Ref<Eigen::VectorXd> grad) {
  const Eigen::Index k = X.rows(), n = X.cols();
  for (Eigen::Index j = 0; j < n; ++j) grad[j] = X.cwiseProduct(dJ.block(0, j * n, k, n)).sum();
}

}  // namespace holotrack::manipulability
