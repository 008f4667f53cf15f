#include "support/riccati_pass.hpp"

#include <Eigen/LU>
#include <random>

namespace holotrack::bench {
namespace {

constexpr int kTheta = 7, kState = 14, kInput = 7, kStage = kInput + kState;  // a stage's (u_k, x_k+1)

Eigen::MatrixXd random_positive_definite(std::mt19937& rng, int size) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd G(size, size);
  for (int i = 0; i < G.size(); ++i) G.data()[i] = normal(rng);
  return G * G.transpose() / size + 0.5 * Eigen::MatrixXd::Identity(size, size);
}

template <class V>
V random_vector(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  V v;
  for (int i = 0; i < v.size(); ++i) v[i] = normal(rng);
  return v;
}

}  // namespace

StagewiseLq random_stagewise_lq(int stages, unsigned seed) {
  std::mt19937 rng(seed);
  StagewiseLq lq;
  lq.x0 = random_vector<StateVector>(rng);
  for (int k = 0; k < stages; ++k) {
    const Eigen::MatrixXd W = random_positive_definite(rng, kStage);  // [Q S'; S R]
    lq.Q.push_back(W.topLeftCorner(kState, kState));
    lq.S.push_back(W.bottomLeftCorner(kInput, kState));
    lq.R.push_back(W.bottomRightCorner(kInput, kInput));
    lq.q.push_back(random_vector<StateVector>(rng));
    lq.r.push_back(random_vector<InputVector>(rng));
  }
  lq.Q.push_back(random_positive_definite(rng, kState));
  lq.q.push_back(random_vector<StateVector>(rng));
  return lq;
}

RiccatiPass::RiccatiPass(int stages) : factor_(stages), gain_(stages), feedforward_(stages) {}

// V_k(x) = 0.5 x'P x + p'x backwards from V_N; with P = [P11 P12; P21 P22] (7 x 7 blocks) the products with A and B
// are A'PA = [P11 0; 0 0], B'PA = [T P11 + P21, 0], B'PB = T^2 P11 + T (P21 + P12) + P22, A'p = [p1; 0],
// B'p = T p1 + p2. Then u_k = K x + k with K = -Re^-1 Se, k = -Re^-1 re, and P <- Q + A'PA + Se'K.
void RiccatiPass::solve(const StagewiseLq& lq, Eigen::Ref<Eigen::VectorXd> inputs) {
  const int N = lq.stages();
  const double T = lq.period_s;
  StateMatrix P = lq.Q[N], P_before;
  StateVector p = lq.q[N], p_before;
  for (int k = N - 1; k >= 0; --k) {
    const auto P11 = P.topLeftCorner<kTheta, kTheta>();
    const auto P21 = P.bottomLeftCorner<kInput, kTheta>();
    const auto P22 = P.bottomRightCorner<kInput, kInput>();
    CrossMatrix Se = lq.S[k];
    Se.leftCols<kTheta>() += T * P11 + P21;
    const InputMatrix Re = lq.R[k] + (T * T) * P11 + T * (P21 + P21.transpose()) + P22;
    const InputVector re = lq.r[k] + T * p.head<kTheta>() + p.tail<kInput>();
    factor_[k].compute(Re);
    gain_[k] = -factor_[k].solve(Se);
    feedforward_[k] = -factor_[k].solve(re);
    P_before = lq.Q[k];
    P_before.topLeftCorner<kTheta, kTheta>() += P11;
    P_before.noalias() += Se.transpose() * gain_[k];
    p_before = lq.q[k];
    p_before.head<kTheta>() += p.head<kTheta>();
    p_before.noalias() += Se.transpose() * feedforward_[k];
    P = P_before;
    p = p_before;
  }
  StateVector x = lq.x0;
  for (int k = 0; k < N; ++k) {
    const InputVector u = gain_[k] * x + feedforward_[k];
    inputs.segment<kInput>(kInput * k) = u;
    x.head<kTheta>() += T * u;
    x.tail<kInput>() = u;
  }
}

// Variables z = [u_0, x_1, u_1, x_2, ..., u_N-1, x_N] (stage k's u at 21 k, its x_k+1 at 21 k + 7); x_0 is data.
Eigen::VectorXd dense_kkt_inputs(const StagewiseLq& lq) {
  const int N = lq.stages(), n = kStage * N, m = kState * N;
  const double T = lq.period_s;
  auto u_at = [](int k) { return kStage * k; };
  auto x_at = [](int k) { return kStage * (k - 1) + kInput; };  // x_k, k >= 1
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kState, kState), B(kState, kInput);
  A.topLeftCorner(kTheta, kTheta).setIdentity();
  B << T * Eigen::MatrixXd::Identity(kTheta, kInput), Eigen::MatrixXd::Identity(kInput, kInput);

  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  for (int k = 0; k < N; ++k) {
    K.block(u_at(k), u_at(k), kInput, kInput) = lq.R[k];
    rhs.segment(u_at(k), kInput) = -lq.r[k];
    if (k == 0) {
      rhs.segment(u_at(0), kInput) -= lq.S[0] * lq.x0;
    } else {
      K.block(x_at(k), x_at(k), kState, kState) = lq.Q[k];
      K.block(u_at(k), x_at(k), kInput, kState) = lq.S[k];
      K.block(x_at(k), u_at(k), kState, kInput) = lq.S[k].transpose();
      rhs.segment(x_at(k), kState) = -lq.q[k];
    }
    // x_k+1 - A x_k - B u_k = 0 (A x_0 on the right at k = 0), with multiplier rows n + 14 k.
    const int row = n + kState * k;
    K.block(row, x_at(k + 1), kState, kState) = Eigen::MatrixXd::Identity(kState, kState);
    K.block(row, u_at(k), kState, kInput) = -B;
    if (k == 0)
      rhs.segment(row, kState) = A * lq.x0;
    else
      K.block(row, x_at(k), kState, kState) = -A;
  }
  K.block(x_at(N), x_at(N), kState, kState) = lq.Q[N];
  rhs.segment(x_at(N), kState) = -lq.q[N];
  K.topRightCorner(n, m) = K.bottomLeftCorner(m, n).transpose();  // [H C'; C 0] [z; lambda] = [-g; b]
  const Eigen::VectorXd z = K.partialPivLu().solve(rhs);
  Eigen::VectorXd inputs(kInput * N);
  for (int k = 0; k < N; ++k) inputs.segment(kInput * k, kInput) = z.segment(u_at(k), kInput);
  return inputs;
}

}  // namespace holotrack::bench
