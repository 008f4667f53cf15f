#pragma once
// The metrics of analysis/metrics.hpp over rows as they are made (MetricsSink, a sim::LogSink): running sums,
// extrema and counts in memory independent of the run's length, and the solve times in a SampleStore for the
// exact order statistics. compute_metrics(log) feeds its rows to a MetricsSink, so a streamed run and an
// in-memory one give the same bits. Sums are added in the order Eigen's sum() adds them (PacketOrderSum), so the
// figures are the ones the whole-array expressions (e.g. e.array().square().sum()) give.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/sim/log_sink.hpp"

namespace holotrack::analysis {

// x_0 + x_1 + ... in the order of Eigen's redux over a linear, aligned array (Redux.h, LinearVectorizedTraversal:
// two packet accumulators over blocks of 2P elements, one more packet, the lanes reduced, then the tail in order;
// P = the SIMD packet of doubles, 1 without vectorisation: then in order). value() == Eigen's sum() of the same
// sequence, bit for bit.
class PacketOrderSum {
 public:
  static constexpr int kPacket =
      Eigen::internal::packet_traits<double>::Vectorizable ? Eigen::internal::packet_traits<double>::size : 1;
  void add(double x) noexcept;
  double value() const noexcept;
  std::int64_t count() const noexcept { return count_; }

 private:
  std::array<double, 2 * kPacket> acc_{};      // packet_res0 then packet_res1, after the first full block
  std::array<double, 2 * kPacket> pending_{};  // the block being filled
  int pending_count_ = 0;
  std::int64_t count_ = 0;
};

// int f dt by the trapezoidal rule over samples fed in order (as trapezoid()).
class RunningTrapezoid {
 public:
  void add(double t_s, double f) noexcept;
  double value() const noexcept { return sum_; }

 private:
  double sum_ = 0.0, t_prev_ = 0.0, f_prev_ = 0.0;
  bool started_ = false;
};

// axis_integrals() over columns fed in order.
class RunningAxisIntegrals {
 public:
  void add(double t_s, const Eigen::Vector3d& error) noexcept;
  AxisIntegrals value() const noexcept;

 private:
  std::array<RunningTrapezoid, 3> ise_, iae_, itae_, itse_;
  std::array<PacketOrderSum, 3> squares_;
  Eigen::Vector3d max_abs_ = Eigen::Vector3d::Zero();
};

// Samples kept for a second look (the order statistics of the solve times): in memory, or where a caller keeps
// them (io::FileSamples, on disk beside the streamed log).
class SampleStore {
 public:
  virtual ~SampleStore() = default;
  virtual void add(double value) = 0;
  // Every sample in the order added; may be called several times (each call is one pass).
  virtual void for_each(const std::function<void(double)>& visit) const = 0;
  virtual std::int64_t size() const = 0;
};
class MemorySamples final : public SampleStore {
 public:
  void add(double value) override { values_.push_back(value); }
  void for_each(const std::function<void(double)>& visit) const override;
  std::int64_t size() const override { return static_cast<std::int64_t>(values_.size()); }

 private:
  std::vector<double> values_;
};

// solve_time_stats() of the samples by exact selection (four passes of 16-bit radix counting per rank), in memory
// independent of their number; equal to sorting them.
SolveTimeStats solve_time_stats(const SampleStore& samples);

// Metrics of the rows of one run (one begin, then the rows); metrics() after the last row. The solve times go to
// `solve_times` (MemorySamples when none is given), which must outlive the sink.
class MetricsSink final : public sim::LogSink {
 public:
  explicit MetricsSink(SampleStore* solve_times = nullptr);
  void begin(const sim::LogHeader& header) override;
  void record(const sim::LogRow& row) override;
  void end(int rows, bool partial) override;
  Metrics metrics() const;
  const sim::LogHeader& header() const { return header_; }  // the run's, from begin

 private:
  struct ErrorSums {
    double max_abs = 0.0;
    PacketOrderSum squares;
    ConstraintError value(std::int64_t count) const;
  };
  MemorySamples own_samples_;
  SampleStore* samples_;
  sim::LogHeader header_;
  int rows_ = 0;
  double t_first_s_ = 0.0, t_last_s_ = 0.0;
  RunningAxisIntegrals position_, orientation_;
  double max_error_norm_m_ = 0.0, max_abs_error_without_offset_m_ = 0.0;
  RunningTrapezoid w_b_, w_r_, angle_iae_;
  double max_angle_error_rad_ = 0.0;
  ErrorSums vc_, vc_end_, vc_plant_, drift_, rcm_, command_change_;
  double final_abs_drift_ = 0.0;
  double min_joint_margin_rad_ = 0.0, max_velocity_ratio_ = 0.0, max_abs_command_radps_ = 0.0;
  Eigen::VectorXd u_prev_;
  std::array<int, control::step_status_count> status_counts_{};
  int guard_clipped_steps_ = 0, iterations_max_ = 0;
  std::vector<double> min_distance_m_;
  int rows_below_required_ = 0;
};

}  // namespace holotrack::analysis
