#pragma once
// Where the closed loop's rows go (sim::run): into a Log in memory (LogRecorder: library and Python users, the
// sweep, tests), streamed to log.csv (io::CsvLogStream, `holotrack run`), into running metrics
// (analysis::MetricsSink), or into several of them (LogSinks).
#include <vector>

#include "holotrack/sim/log.hpp"

namespace holotrack::sim {

class LogSink {
 public:
  virtual ~LogSink() = default;
  // Once, before the first row (may allocate and throw).
  virtual void begin(const LogHeader& header) = 0;
  // Rows 0, 1, ... in order, each complete. A sink that writes throws holotrack::Error when it cannot.
  virtual void record(const LogRow& row) = 0;
  // After the last row: how many were recorded and whether the run was stopped before its last row.
  virtual void end(int rows, bool partial) = 0;
};

// The whole run in memory, sized once at begin (the Log sim::run returns).
class LogRecorder final : public LogSink {
 public:
  void begin(const LogHeader& header) override;
  void record(const LogRow& row) override;
  void end(int rows, bool partial) override;
  Log& log() { return log_; }

 private:
  Log log_{0, 0, 0};
  int next_ = 0;
};

// Each row to every sink, in the order given (which must outlive it).
class LogSinks final : public LogSink {
 public:
  explicit LogSinks(std::vector<LogSink*> sinks) : sinks_(std::move(sinks)) {}
  void begin(const LogHeader& header) override;
  void record(const LogRow& row) override;
  void end(int rows, bool partial) override;

 private:
  std::vector<LogSink*> sinks_;
};

}  // namespace holotrack::sim
