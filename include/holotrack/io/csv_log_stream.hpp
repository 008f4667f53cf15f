#pragma once
// log.csv written as the run makes its rows (docs/outputs.md): a sim::LogSink that formats each row as
// write_log_csv does and writes the text in chunks of about chunk_bytes to <path>.tmp, renamed over <path> at
// end(). Memory stays one chunk whatever the run's length. When the run is stopped (SIGINT), end() still renames,
// so log.csv holds the rows done; when the sink is destroyed before end() (an error, an exception) the .tmp file
// is removed. A crash leaves at most <path>.tmp, never a half-written <path>.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "holotrack/analysis/running_metrics.hpp"
#include "holotrack/sim/log_sink.hpp"

namespace holotrack::io {

class CsvLogStream final : public sim::LogSink {
 public:
  static constexpr std::size_t kDefaultChunkBytes = std::size_t{1} << 20;
  explicit CsvLogStream(std::string path, std::size_t chunk_bytes = kDefaultChunkBytes);
  ~CsvLogStream() override;
  CsvLogStream(const CsvLogStream&) = delete;
  CsvLogStream& operator=(const CsvLogStream&) = delete;
  void begin(const sim::LogHeader& header) override;  // creates the directories, opens <path>.tmp
  void record(const sim::LogRow& row) override;       // throws holotrack::Error naming <path>.tmp on a failed write
  void end(int rows, bool partial) override;          // the last chunk, then the rename
  std::int64_t bytes_written() const { return written_; }

 private:
  void write_chunk();
  void discard() noexcept;

  std::string path_, temporary_;
  std::size_t chunk_bytes_;
  sim::LogHeader header_;
  std::string buffer_;
  std::FILE* file_ = nullptr;
  std::int64_t written_ = 0;
};

// Samples in a binary file (8 bytes each, native order) at `path`, removed with the object: the solve times of a
// streamed run, for analysis::solve_time_stats' passes. Buffers 64 Ki samples; I/O errors throw holotrack::Error.
class FileSamples final : public analysis::SampleStore {
 public:
  explicit FileSamples(std::string path);
  ~FileSamples() override;
  FileSamples(const FileSamples&) = delete;
  FileSamples& operator=(const FileSamples&) = delete;
  void add(double value) override;
  void for_each(const std::function<void(double)>& visit) const override;
  std::int64_t size() const override { return count_; }

 private:
  void flush() const;

  std::string path_;
  std::FILE* file_ = nullptr;
  mutable std::vector<double> buffer_;
  std::int64_t count_ = 0;
};

// The most bytes a log.csv row of this header can take: every number at its longest %.17g form (24 characters)
// and its separator, the longest status name; with bytes_for_header, what a run's log.csv can take at most.
std::int64_t max_log_csv_row_bytes(const sim::LogHeader& header);
std::int64_t log_csv_header_bytes(const sim::LogHeader& header);

}  // namespace holotrack::io
