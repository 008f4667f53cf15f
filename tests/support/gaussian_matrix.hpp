#pragma once
// Random test matrices: independent standard normal entries, column by column.
#include <Eigen/Core>
#include <random>

namespace holotrack::test {

inline Eigen::MatrixXd gaussian_matrix(std::mt19937& rng, std::normal_distribution<double>& g, int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = g(rng);
  return M;
}

}  // namespace holotrack::test
