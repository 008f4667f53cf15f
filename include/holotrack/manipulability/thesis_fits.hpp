#pragma once
// The thesis' curve fits of Baxter's constrained manipulability indexes (4.3), which its KC differentiates in place of
// the exact gradients ("these expressions have hundreds of terms"). They are fits for the thesis' arm and constraint
// only (Baxter's right arm, b = 4, L_c = 50 mm, D = [1 0 0 0 0 0]); holotrack's exact gradients
// (manipulability/constrained.hpp) are the default, these the `gradients: thesis_fit` option of KC.
//
// eq 4.11, w_b(theta_1,4) as a second-order Fourier series in theta_3 with w = 3.994 rad^-1:
//   w_b ~ a0 + a1 cos(w th3) + b1 sin(w th3) + a2 cos(2 w th3) + b2 sin(2 w th3),
//   a0 = 1.048e-4, a1 = -6.922e-5, b1 = -2.868e-9, a2 = -1.333e-5, b2 = -5.355e-9.
// The printed equation gives the second harmonic the frequency w and a2 = -1.333e-4; read so, the fit would be
// negative at theta_3 = 0 (-9.8e-5) and twice the index at its peak (3.1e-4 against 1.64e-4 at pi/4). Read as a
// second harmonic (2 w) with a2 = -1.333e-5 it is the Fourier series of the index's |sin 2 theta_3| shape (a0 and a1
// are 2/pi and -4/(3 pi) of the peak), within 1e-5 of the exact index (tests/manipulability/thesis_fits_test.cpp).
//
// eq 4.12 with Table 4.5, w_r(theta_5,7) as a fifth-order polynomial in (theta_5, theta_6) per region of the plane:
//   region 3 if theta_5 >= 0 and theta_6 < 0.3911 theta_5 - 0.565, region 2 if theta_5 < 0 and
//   theta_6 < -0.3911 theta_5 - 0.565, region 1 otherwise; w_r ~ sum_(i + j <= 5) c_ij theta_5^i theta_6^j.
#include <Eigen/Core>

namespace holotrack::manipulability {

double thesis_fit_w_b(double theta3_rad);             // eq 4.11 (as read above)
double thesis_fit_w_b_derivative(double theta3_rad);  // d/dtheta_3 of eq 4.11

int thesis_fit_w_r_region(double theta5_rad, double theta6_rad);  // 1, 2 or 3 (Figure 4.13)
double thesis_fit_w_r(double theta5_rad, double theta6_rad);      // eq 4.12 with Table 4.5
// (d/dtheta_5, d/dtheta_6) of eq 4.12 in the region of (theta_5, theta_6).
Eigen::Vector2d thesis_fit_w_r_gradient(double theta5_rad, double theta6_rad);

// The gradients KC uses with `gradients: thesis_fit`, as 7-vectors: grad w_b has only its theta_3 entry, grad w_r
// its theta_5 and theta_6 entries. theta has 7 entries (Baxter's arm).
void thesis_fit_gradients(const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> grad_w_b,
                          Eigen::Ref<Eigen::VectorXd> grad_w_r);

}  // namespace holotrack::manipulability
