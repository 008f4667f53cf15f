#pragma once
// The commands a plant has received and its command latency (thesis 2.3: the joints act on a command some time
// after the angles it was computed from were read). A latency L = k T + r T, 0 <= r < 1: the first r T of a period
// runs the command issued k + 1 periods ago, the rest the one issued k periods ago. Sized once for the scenario's
// latency and period; push() and split() never allocate.
#include <Eigen/Core>
#include <cmath>

namespace holotrack::sim {

class CommandDelay {
 public:
  CommandDelay() = default;
  CommandDelay(int dof, double latency_s, double period_s)
      : history_(Eigen::MatrixXd::Zero(dof, static_cast<int>(std::floor(latency_s / period_s + 1e-9)) + 2)),
        latency_s_(latency_s) {}

  void reset() noexcept {
    history_.setZero();
    head_ = 0;
  }
  // The command issued now; a drive ignores a NaN component (it keeps 0 rad/s there).
  void push(const Eigen::Ref<const Eigen::VectorXd>& u_radps) noexcept {
    head_ = (head_ + 1) % slots();
    for (Eigen::Index i = 0; i < u_radps.size(); ++i) history_(i, head_) = std::isfinite(u_radps[i]) ? u_radps[i] : 0.0;
  }

  struct Split {
    int older = 0, newer = 0;     // columns of the commands acting in this period
    double older_fraction = 0.0;  // r: the share of the period the older command acts, at its start
  };
  Split split(double period_s) const noexcept {
    const int n = slots();
    const double periods = latency_s_ / period_s;
    int k = static_cast<int>(std::floor(periods + 1e-9));
    double r = periods - k;
    if (r < 1e-9) r = 0.0;
    if (k > n - 2) {  // a shorter period than the ring was sized for: the delay is capped
      k = n - 2;
      r = 0.0;
    }
    return {((head_ - k - 1) % n + n) % n, ((head_ - k) % n + n) % n, r};
  }
  double command(Eigen::Index joint, int column) const noexcept { return history_(joint, column); }

 private:
  int slots() const noexcept { return static_cast<int>(history_.cols()); }
  Eigen::MatrixXd history_;  // one column per period, a ring; head_ is the newest
  int head_ = 0;
  double latency_s_ = 0.0;
};

}  // namespace holotrack::sim
