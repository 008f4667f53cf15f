#include "support/stage_kkt.hpp"

#include <algorithm>
#include <Eigen/Cholesky>
#include <cmath>

namespace holotrack::bench {
namespace {

constexpr int kBlock = 7;

// Block (i, j) of D'BD, u = D v (u_k = v_k - v_k-1): B(i, j) - B(i+1, j) - B(i, j+1) + B(i+1, j+1), the blocks past
// the last stage left out.
InputMatrix block_in_sums(const Eigen::MatrixXd& B, int N, int i, int j) {
  const auto at = [&](int a, int b) { return B.block<kBlock, kBlock>(a * kBlock, b * kBlock); };
  InputMatrix out = at(i, j);
  if (i + 1 < N) out -= at(i + 1, j);
  if (j + 1 < N) out -= at(i, j + 1);
  if (i + 1 < N && j + 1 < N) out += at(i + 1, j + 1);
  return out;
}

}  // namespace

StageKkt::StageKkt(int stages) : N_(stages), stages_(std::size_t(stages)) {}

// Each row to the stage of the last block it reaches, as a_v'v_k-1 + a_p'u_k-1 + a_u'u_k.
bool StageKkt::assign_rows(const RowMatrix& W, const Eigen::VectorXd& w) {
  for (Stage& stage : stages_) {
    stage.rows = 0;
    stage.E.setZero();
    stage.D.setZero();
    stage.e.setZero();
  }
  const int n = N_ * kBlock;
  for (int r = 0; r < W.rows(); ++r) {
    const double* row = W.row(r).data();
    int last = n - 1;
    while (last >= 0 && row[last] == 0.0) --last;
    if (last < 0) return false;
    const int k = last / kBlock;
    Stage& stage = stages_[std::size_t(k)];
    if (stage.rows == kBlock) return false;
    const auto block = [&](int j) { return W.row(r).segment<kBlock>(j * kBlock); };
    const int c = stage.rows++;
    stage.row_index[c] = r;
    if (k >= 2) {
      const double scale = W.row(r).head((k + 1) * kBlock).cwiseAbs().maxCoeff();
      for (int j = 1; j + 1 < k; ++j)
        if (!((block(j) - block(0)).cwiseAbs().maxCoeff() <= 1e-12 * scale)) return false;
      stage.D.row(c).head<kBlock>() = block(0);
    }
    if (k >= 1) stage.D.row(c).tail<kBlock>() = block(k - 1) - stage.D.row(c).head<kBlock>();
    stage.E.row(c) = block(k);
    stage.e[c] = w[r];
  }
  return true;
}

// Stage k's part of 0.5 v'(D'BD)v, its blocks (k, k), (k, k-1), (k, k-2), in (x_k, u_k): v_k = v_k-1 + u_k and
// v_k-2 = v_k-1 - u_k-1.
void StageKkt::stage_costs(const Eigen::MatrixXd& B, const Eigen::VectorXd& g) {
  for (int k = 0; k < N_; ++k) {
    Stage& st = stages_[std::size_t(k)];
    const InputMatrix Bkk = block_in_sums(B, N_, k, k);
    const InputMatrix Bk1 = k >= 1 ? block_in_sums(B, N_, k, k - 1) : InputMatrix::Zero();
    const InputMatrix Bk2 = k >= 2 ? block_in_sums(B, N_, k, k - 2) : InputMatrix::Zero();
    st.Huu = Bkk;
    st.gu = g.segment<kBlock>(k * kBlock);
    st.Hux.leftCols<kBlock>() = Bkk + Bk1 + Bk2;
    st.Hux.rightCols<kBlock>() = -Bk2;
    st.Hxx.topLeftCorner<kBlock, kBlock>() = Bkk + Bk1 + Bk1.transpose() + Bk2 + Bk2.transpose();
    st.Hxx.topRightCorner<kBlock, kBlock>() = -Bk2;
    st.Hxx.bottomLeftCorner<kBlock, kBlock>() = -Bk2.transpose();
    st.Hxx.bottomRightCorner<kBlock, kBlock>().setZero();
  }
}

// From the last stage back: the cost-to-go V_k+1(x) = 0.5 x'Px + p'x folded into stage k through
// x_k+1 = A x_k + Bu u_k, A = [I 0; 0 0], Bu = [I; I] (block additions), then u_k from the stage's rows.
bool StageKkt::backward() {
  StateMatrix P = StateMatrix::Zero();
  StateVector p = StateVector::Zero();
  for (int k = N_ - 1; k >= 0; --k) {
    Stage& st = stages_[std::size_t(k)];
    const InputMatrix P11 = P.topLeftCorner<kBlock, kBlock>(), P12 = P.topRightCorner<kBlock, kBlock>();
    const InputMatrix P21 = P.bottomLeftCorner<kBlock, kBlock>(), P22 = P.bottomRightCorner<kBlock, kBlock>();
    CrossMatrix Hux = st.Hux;
    Hux.leftCols<kBlock>() += P11 + P21;
    const InputMatrix Huu = st.Huu + P11 + P12 + P21 + P22;
    const InputVector hu = st.gu + p.head<kBlock>() + p.tail<kBlock>();
    const Eigen::LLT<InputMatrix> huu_factor(Huu);
    if (huu_factor.info() != Eigen::Success) return false;
    const InputMatrix Hinv = huu_factor.solve(InputMatrix::Identity());
    const CrossMatrix Gx = Hinv * Hux;
    const InputVector gk = Hinv * hu;
    st.K = -Gx;
    st.kappa = -gk;
    st.L.setZero();
    st.l.setZero();
    const int c = st.rows;
    if (c > 0) {
      const InputMatrix GE = Hinv * st.E.transpose();  // columns past c zero
      InputMatrix S = st.E * GE;
      S.bottomRightCorner(kBlock - c, kBlock - c).setIdentity();
      const Eigen::LLT<InputMatrix> schur(S);
      const auto pivots = schur.matrixLLT().diagonal().head(c);
      if (schur.info() != Eigen::Success ||
          !(pivots.array().square().minCoeff() > 1e-12 * S.diagonal().head(c).maxCoeff()))
        return false;  // the stage's rows are dependent in u_k
      st.L = schur.solve(st.E * Gx - st.D);
      st.l = schur.solve(st.e + st.E * gk);
      st.K.noalias() += GE * st.L;
      st.kappa.noalias() += GE * st.l;
    }
    if (k == 0) break;  // x_0 = 0
    // V_k(x) = V at u = K x + kappa. Stationarity, Huu K + Hux = E'L and Huu kappa + hu = E'l, with E K = -D, turns
    // K'Huu K + K'Hux into -D'L and K'(Huu kappa + hu) into -D'l.
    P = st.Hxx;
    P.topLeftCorner<kBlock, kBlock>() += P11;
    P.noalias() += Hux.transpose() * st.K;
    P.noalias() -= st.D.transpose() * st.L;
    P = (0.5 * (P + P.transpose())).eval();
    const InputVector p_v = p.head<kBlock>();
    p.noalias() = Hux.transpose() * st.kappa;
    p.head<kBlock>() += p_v;
    p.noalias() -= st.D.transpose() * st.l;
  }
  return true;
}

bool StageKkt::solve(const Eigen::MatrixXd& B, const Eigen::VectorXd& g, const RowMatrix& W, const Eigen::VectorXd& w,
                     Eigen::VectorXd& d, Eigen::VectorXd& lambda) {
  if (!assign_rows(W, w)) return false;
  stage_costs(B, g);
  if (!backward()) return false;
  StateVector x = StateVector::Zero();
  for (int k = 0; k < N_; ++k) {
    const Stage& st = stages_[std::size_t(k)];
    const InputVector u = st.K * x + st.kappa;
    d.segment<kBlock>(k * kBlock) = u;
    const InputVector multipliers = st.L * x + st.l;
    for (int i = 0; i < st.rows; ++i) lambda[st.row_index[i]] = multipliers[i];
    x.head<kBlock>() += u;
    x.tail<kBlock>() = u;
  }
  return true;
}

double off_band_in_sums(const Eigen::MatrixXd& B) {
  const int N = int(B.rows()) / kBlock;
  double worst = 0.0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if (std::abs(i - j) > 2) worst = std::max(worst, block_in_sums(B, N, i, j).cwiseAbs().maxCoeff());
  return worst / B.cwiseAbs().maxCoeff();
}

}  // namespace holotrack::bench
