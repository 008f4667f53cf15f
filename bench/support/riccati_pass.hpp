#pragma once
// The linear algebra of one interior-point iteration of a stagewise QP for the receding horizon, and nothing else
// (docs/performance.md, "A stagewise QP at these sizes"): one backward Riccati factorisation and one forward solve
// over the N stages of an LQ problem with the horizon's dimensions. The state of stage k is x_k = (theta_k, u_k-1)
// (14: the trust rows |u_k - u_k-1| <= epsilon and the smoothing term reach back one command), the input u_k (7),
// and the dynamics are the horizon's, theta_k+1 = theta_k + T u_k with u_k carried:
//   x_k+1 = A x_k + B u_k,   A = [I 0; 0 0],   B = [T I; I],
// whose identity blocks the recursion exploits (A'PA, B'PA and B'PB are block additions). It solves
//   min  sum_k<N (0.5 x_k' Q_k x_k + u_k' S_k x_k + 0.5 u_k' R_k u_k + q_k' x_k + r_k' u_k) + 0.5 x_N' Q_N x_N + q_N'
//   x_N
// from a given x_0. An interior-point QP would fold its barrier terms and the rows' curvature into Q, S, R at every
// iteration, so the time of this pass is a lower bound of one such iteration's time.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace holotrack::bench {

using StateMatrix = Eigen::Matrix<double, 14, 14>;
using InputMatrix = Eigen::Matrix<double, 7, 7>;
using CrossMatrix = Eigen::Matrix<double, 7, 14>;
using StateVector = Eigen::Matrix<double, 14, 1>;
using InputVector = Eigen::Matrix<double, 7, 1>;

struct StagewiseLq {
  double period_s = 0.05;
  StateVector x0 = StateVector::Zero();
  std::vector<StateMatrix> Q;  // N + 1: the last is the terminal weight
  std::vector<CrossMatrix> S;  // N
  std::vector<InputMatrix> R;  // N
  std::vector<StateVector> q;  // N + 1
  std::vector<InputVector> r;  // N
  int stages() const { return int(R.size()); }
};

// A random convex instance (every stage's [Q S'; S R] positive definite) with N stages.
StagewiseLq random_stagewise_lq(int stages, unsigned seed);

// Solves the problem: the inputs u_0..u_N-1 stacked (7 N). Allocates nothing after construction.
class RiccatiPass {
 public:
  explicit RiccatiPass(int stages);
  void solve(const StagewiseLq& lq, Eigen::Ref<Eigen::VectorXd> inputs);

 private:
  std::vector<Eigen::LLT<InputMatrix>> factor_;  // of R_k + B'P_k+1 B
  std::vector<CrossMatrix> gain_;                // K_k: u_k = K_k x_k + k_k
  std::vector<InputVector> feedforward_;         // k_k
};

// The same solution from the dense KKT system of the whole problem (inputs and states as variables, the dynamics as
// equalities; a pivoting LU): the independent check of RiccatiPass. O(N^3), for small N.
Eigen::VectorXd dense_kkt_inputs(const StagewiseLq& lq);

}  // namespace holotrack::bench
