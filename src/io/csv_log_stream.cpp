#include "holotrack/io/csv_log_stream.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"

namespace holotrack::io {
namespace {

std::string errno_text() { return std::strerror(errno); }

}  // namespace

CsvLogStream::CsvLogStream(std::string path, std::size_t chunk_bytes)
    : path_(std::move(path)), temporary_(path_ + ".tmp"), chunk_bytes_(std::max<std::size_t>(chunk_bytes, 1)) {}

CsvLogStream::~CsvLogStream() { discard(); }

void CsvLogStream::discard() noexcept {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void CsvLogStream::begin(const sim::LogHeader& header) {
  namespace fs = std::filesystem;
  discard();
  header_ = header;
  const fs::path target(path_);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error({path_, 0, ""}, "cannot create the directory: " + ec.message());
  }
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw Error({temporary_, 0, ""}, "cannot open for writing: " + errno_text());
  std::setvbuf(file_, nullptr, _IONBF, 0);  // the chunk is the buffer: each write_chunk reaches the file
  written_ = 0;
  buffer_.clear();
  buffer_.reserve(chunk_bytes_ + static_cast<std::size_t>(max_log_csv_row_bytes(header)));
  append_log_csv_header(buffer_, header_);
}

void CsvLogStream::record(const sim::LogRow& row) {
  if (!file_) throw Error({temporary_, 0, ""}, "expected begin() before the first row");
  append_log_csv_row(buffer_, header_, row);
  if (buffer_.size() >= chunk_bytes_) write_chunk();
}

void CsvLogStream::write_chunk() {
  if (buffer_.empty()) return;
  errno = 0;
  const std::size_t done = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
  if (done != buffer_.size()) {
    const std::string reason = errno != 0 ? errno_text() : "short write";
    discard();
    throw Error(
        {temporary_, 0, ""},
        "write failed after " + std::to_string(written_ + static_cast<std::int64_t>(done)) + " bytes: " + reason);
  }
  written_ += static_cast<std::int64_t>(done);
  buffer_.clear();
}

void CsvLogStream::end(int, bool) {
  if (!file_) throw Error({temporary_, 0, ""}, "expected begin() before end()");
  write_chunk();
  errno = 0;
  const bool flushed = std::fflush(file_) == 0;
  const std::string reason = errno_text();
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (!flushed || !closed) {
    std::filesystem::remove(temporary_, ec);
    throw Error({temporary_, 0, ""}, "write failed: " + reason);
  }
  std::filesystem::rename(temporary_, path_, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    throw Error({path_, 0, ""}, "cannot rename " + temporary_ + " over it: " + ec.message());
  }
}

FileSamples::FileSamples(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "w+b");
  if (!file_) throw Error({path_, 0, ""}, "cannot open for writing: " + errno_text());
  buffer_.reserve(std::size_t{1} << 16);
}

FileSamples::~FileSamples() {
  if (file_) std::fclose(file_);
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

void FileSamples::flush() const {
  if (buffer_.empty()) return;
  if (std::fseek(file_, 0, SEEK_END) != 0 ||
      std::fwrite(buffer_.data(), sizeof(double), buffer_.size(), file_) != buffer_.size())
    throw Error({path_, 0, ""}, "write failed: " + errno_text());
  buffer_.clear();
}

void FileSamples::add(double value) {
  buffer_.push_back(value);
  if (buffer_.size() == buffer_.capacity()) flush();
  ++count_;
}

void FileSamples::for_each(const std::function<void(double)>& visit) const {
  flush();
  if (std::fseek(file_, 0, SEEK_SET) != 0) throw Error({path_, 0, ""}, "cannot read back: " + errno_text());
  std::vector<double> chunk(std::size_t{1} << 16);
  std::int64_t left = count_;
  while (left > 0) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::int64_t>(left, static_cast<std::int64_t>(chunk.size())));
    if (std::fread(chunk.data(), sizeof(double), want, file_) != want)
      throw Error({path_, 0, ""}, "cannot read back " + std::to_string(count_) + " samples");
    for (std::size_t i = 0; i < want; ++i) visit(chunk[i]);
    left -= static_cast<std::int64_t>(want);
  }
}

std::int64_t log_csv_header_bytes(const sim::LogHeader& header) {
  std::string text;
  append_log_csv_header(text, header);
  return static_cast<std::int64_t>(text.size());
}

std::int64_t max_log_csv_row_bytes(const sim::LogHeader& header) {
  // %.17g is at most 24 characters ("-1.2345678901234567e-308"); an int at most 11; each cell a separator.
  constexpr std::int64_t kNumber = 24 + 1, kInt = 11 + 1;
  std::size_t status = 0;
  for (int s = 0; s < control::step_status_count; ++s)
    status = std::max(status, std::strlen(control::to_string(static_cast<control::StepStatus>(s))));
  const auto columns = static_cast<std::int64_t>(log_csv_header(header).size());
  const std::int64_t ints = 2;  // iterations, guard_clipped
  return (columns - 1 - ints) * kNumber + ints * kInt + static_cast<std::int64_t>(status) + 1 + 1;  // + '\n'
}

}  // namespace holotrack::io
