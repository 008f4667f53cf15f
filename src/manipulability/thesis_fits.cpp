#include "holotrack/manipulability/thesis_fits.hpp"

#include <array>
#include <cmath>

namespace holotrack::manipulability {
namespace {

// eq 4.11 (thesis_fits.hpp says how it is read).
constexpr double kW = 3.994;
constexpr double kA0 = 1.048e-4, kA1 = -6.922e-5, kB1 = -2.868e-9, kA2 = -1.333e-5, kB2 = -5.355e-9;

// Table 4.5: c_ij for the 21 monomials theta_5^i theta_6^j in the order of eq 4.12.
constexpr std::array<std::array<int, 2>, 21> kPowers{{{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}, {3, 0},
                                                      {2, 1}, {1, 2}, {0, 3}, {4, 0}, {3, 1}, {2, 2}, {1, 3},
                                                      {0, 4}, {5, 0}, {4, 1}, {3, 2}, {2, 3}, {1, 4}, {0, 5}}};
constexpr std::array<std::array<double, 21>, 3> kTable45{{
    {0.08138,  0.02317, 0.1476,  -0.02001, 0.03201,   0.02353,   -0.006801, -0.06291, -0.07773,  -0.08908, 0.00371,
     0.007955, 0.06032, 0.03831, 0.01848,  -4.334e-5, -0.001319, -0.001929, -0.01301, -0.005596, 0.001457},  // region 1
    {0.1974,  -0.06029, 0.7356,  -0.07852, -0.3688,   0.9859,    0.04854, -0.05394, -0.4916, 0.453,    -0.006445,
     0.03075, 0.03668,  -0.2022, 0.05396,  -8.346e-5, -0.001207, 0.00685, 0.02262,  -0.0206, -0.005558},  // region 2
    {0.05468,  -0.006149, 0.1997, -0.07713, 0.1848,    0.33,      -0.08534,  -0.02896, 0.2412,   0.1595,  -0.0294,
     -0.02699, 0.02751,   0.0762, 0.02897,  -0.003221, -0.003226, -0.005685, 0.01642,  0.002887, 0.001148},  // region 3
}};

double power(double x, int k) { return k == 0 ? 1.0 : std::pow(x, k); }

}  // namespace

double thesis_fit_w_b(double th3) {
  return kA0 + kA1 * std::cos(kW * th3) + kB1 * std::sin(kW * th3) + kA2 * std::cos(2 * kW * th3) +
         kB2 * std::sin(2 * kW * th3);
}

double thesis_fit_w_b_derivative(double th3) {
  return kW * (-kA1 * std::sin(kW * th3) + kB1 * std::cos(kW * th3)) +
         2 * kW * (-kA2 * std::sin(2 * kW * th3) + kB2 * std::cos(2 * kW * th3));
}

int thesis_fit_w_r_region(double th5, double th6) {  // Figure 4.13
  if (th5 >= 0.0 && th6 < 0.3911 * th5 - 0.565) return 3;
  if (th5 < 0.0 && th6 < -0.3911 * th5 - 0.565) return 2;
  return 1;
}

double thesis_fit_w_r(double th5, double th6) {  // eq 4.12
  const auto& c = kTable45[static_cast<std::size_t>(thesis_fit_w_r_region(th5, th6) - 1)];
  double w = 0.0;
  for (std::size_t k = 0; k < kPowers.size(); ++k) w += c[k] * power(th5, kPowers[k][0]) * power(th6, kPowers[k][1]);
  return w;
}

Eigen::Vector2d thesis_fit_w_r_gradient(double th5, double th6) {
  const auto& c = kTable45[static_cast<std::size_t>(thesis_fit_w_r_region(th5, th6) - 1)];
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < kPowers.size(); ++k) {
    const int i = kPowers[k][0], j = kPowers[k][1];
    if (i > 0) g[0] += c[k] * i * power(th5, i - 1) * power(th6, j);
    if (j > 0) g[1] += c[k] * j * power(th5, i) * power(th6, j - 1);
  }
  return g;
}

void thesis_fit_gradients(const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> grad_w_b,
                          Eigen::Ref<Eigen::VectorXd> grad_w_r) {
  grad_w_b.setZero();
  grad_w_r.setZero();
  grad_w_b[2] = thesis_fit_w_b_derivative(theta[2]);
  grad_w_r.segment<2>(4) = thesis_fit_w_r_gradient(theta[4], theta[5]);
}

}  // namespace holotrack::manipulability
