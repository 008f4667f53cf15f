// Running sums in the order the whole-array expressions of the metrics add them (running_metrics.hpp).
#include <algorithm>
#include <cmath>

#include "holotrack/analysis/running_metrics.hpp"

namespace holotrack::analysis {
namespace {

constexpr int P = PacketOrderSum::kPacket;

// Eigen's predux: the lanes of a packet halved until two remain, then lane 0 + lane 1 (SSE2: a0 + a1; AVX:
// (a0 + a2) + (a1 + a3)).
double reduce_lanes(std::array<double, P> lanes) noexcept {
  for (int width = P; width > 2; width /= 2)
    for (int i = 0; i < width / 2; ++i) lanes[i] = lanes[i] + lanes[i + width / 2];
  return P == 1 ? lanes[0] : lanes[0] + lanes[1];
}

}  // namespace

void PacketOrderSum::add(double x) noexcept {
  ++count_;
  if constexpr (P == 1) {  // DefaultTraversal: in order
    acc_[0] = count_ == 1 ? x : acc_[0] + x;
    return;
  }
  pending_[pending_count_++] = x;
  if (pending_count_ < 2 * P) return;
  const bool first_block = count_ == 2 * P;
  for (int i = 0; i < 2 * P; ++i) acc_[i] = first_block ? pending_[i] : acc_[i] + pending_[i];
  pending_count_ = 0;
}

double PacketOrderSum::value() const noexcept {
  if (count_ == 0) return 0.0;
  if constexpr (P == 1) return acc_[0];
  const std::int64_t blocks = (count_ - pending_count_) / (2 * P);
  int tail = 0;  // first pending element added in order after the packet
  std::array<double, P> packet{};
  double sum = 0.0;
  if (blocks == 0 && pending_count_ < P) {  // fewer than one packet: in order
    sum = pending_[0];
    for (int i = 1; i < pending_count_; ++i) sum = sum + pending_[i];
    return sum;
  }
  if (blocks == 0) {
    for (int i = 0; i < P; ++i) packet[i] = pending_[i];
    tail = P;
  } else {
    for (int i = 0; i < P; ++i) packet[i] = acc_[i] + acc_[i + P];  // packet_res0 + packet_res1
    if (pending_count_ >= P) {
      for (int i = 0; i < P; ++i) packet[i] = packet[i] + pending_[i];
      tail = P;
    }
  }
  sum = reduce_lanes(packet);
  for (int i = tail; i < pending_count_; ++i) sum = sum + pending_[i];
  return sum;
}

void RunningTrapezoid::add(double t_s, double f) noexcept {
  if (started_) sum_ += 0.5 * (t_s - t_prev_) * (f_prev_ + f);
  started_ = true;
  t_prev_ = t_s;
  f_prev_ = f;
}

void RunningAxisIntegrals::add(double t_s, const Eigen::Vector3d& error) noexcept {
  for (int axis = 0; axis < 3; ++axis) {
    const double e = error[axis];
    const double e2 = e * e, abs_e = std::abs(e);
    ise_[axis].add(t_s, e2);            // eq 4.2
    iae_[axis].add(t_s, abs_e);         // eq 4.3
    itae_[axis].add(t_s, t_s * abs_e);  // eq 4.4
    itse_[axis].add(t_s, t_s * e2);     // eq 4.5 (with t)
    squares_[axis].add(e2);             // eq 4.6
    max_abs_[axis] = squares_[axis].count() == 1 ? abs_e : std::max(max_abs_[axis], abs_e);
  }
}

AxisIntegrals RunningAxisIntegrals::value() const noexcept {
  AxisIntegrals out;
  for (int axis = 0; axis < 3; ++axis) {
    out.ise[axis] = ise_[axis].value();
    out.iae[axis] = iae_[axis].value();
    out.itae[axis] = itae_[axis].value();
    out.itse[axis] = itse_[axis].value();
    out.l2[axis] = std::sqrt(squares_[axis].value());
    out.max_abs[axis] = max_abs_[axis];
  }
  return out;
}

}  // namespace holotrack::analysis
