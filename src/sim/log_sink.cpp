#include "holotrack/sim/log_sink.hpp"

#include "holotrack/error.hpp"

namespace holotrack::sim {

void LogRecorder::begin(const LogHeader& header) {
  log_ = make_log(header);
  next_ = 0;
}

void LogRecorder::record(const LogRow& row) {
  if (next_ >= log_.rows())
    throw Error({"", 0, "log"}, "expected at most " + std::to_string(log_.rows()) + " rows, got one more");
  write_row(row, log_, next_++);
}

void LogRecorder::end(int rows, bool partial) {
  if (partial && rows < log_.rows()) keep_rows(log_, rows);
}

void LogSinks::begin(const LogHeader& header) {
  for (LogSink* sink : sinks_) sink->begin(header);
}

void LogSinks::record(const LogRow& row) {
  for (LogSink* sink : sinks_) sink->record(row);
}

void LogSinks::end(int rows, bool partial) {
  for (LogSink* sink : sinks_) sink->end(rows, partial);
}

}  // namespace holotrack::sim
