#pragma once
// The KKT conditions of an SQP controller's last step at the returned command, checked without the solver's
// multipliers (tests/control/sqp_test.cpp, horizon_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <vector>

#include "holotrack/control/sqp_control.hpp"

namespace holotrack::test {

// KKT at the returned u, checked without the solver's multipliers: grad f = J' lambda + sum over
// active bounds mu_i e_i solved by least squares. Returns the stationarity residual relative to |grad f|
// and writes the bound multipliers' worst sign violation (relative, >= 0 when the signs are right).
struct Kkt {
  double violation, stationarity, sign;
  double stationarity_abs;  // the same residual, not divided by |grad f|
};

inline Kkt kkt_at(control::SqpController& sqp, const Eigen::VectorXd& u) {
  auto& nlp = sqp.program();
  const int n = nlp.variables(), m = nlp.equalities();
  Eigen::VectorXd grad(n), c(m);
  Eigen::MatrixXd jac(m, n);
  nlp.evaluate(u, grad, c, jac);
  std::vector<int> active;
  std::vector<double> side;
  const double band = 1e-9;
  for (int i = 0; i < n; ++i) {
    if (u[i] <= sqp.last_lower()[i] + band)
      active.push_back(i), side.push_back(+1.0);
    else if (u[i] >= sqp.last_upper()[i] - band)
      active.push_back(i), side.push_back(-1.0);
  }
  const int a = static_cast<int>(active.size());
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, m + a);
  N.leftCols(m) = jac.transpose();
  for (int k = 0; k < a; ++k) N(active[k], m + k) = 1.0;
  const Eigen::VectorXd mult = N.colPivHouseholderQr().solve(grad);
  const double scale = std::max(grad.cwiseAbs().maxCoeff(), 1e-12);
  double sign = 0.0;  // lower bound: the gradient pushes down (mu >= 0); upper: mu <= 0
  for (int k = 0; k < a; ++k) sign = std::min(sign, side[k] * mult[m + k] / scale);
  const double residual = (N * mult - grad).lpNorm<Eigen::Infinity>();
  return {c.lpNorm<Eigen::Infinity>(), residual / scale, sign, residual};
}

inline void expect_kkt(control::SqpController& sqp, const Eigen::VectorXd& u) {
  const Kkt k = kkt_at(sqp, u);
  EXPECT_LT(k.violation, 1e-9);  // the tolerance is 1e-10; 1e-9 leaves room for the guard's rounding
  // Stationarity to 1e-6 of the gradient: the SQP stops on |step| <= 1e-10, leaving a small dual residual.
  EXPECT_LT(k.stationarity, 1e-6);
  EXPECT_GE(k.sign, -1e-6);
}

}  // namespace holotrack::test
