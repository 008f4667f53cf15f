#include "disk_space.hpp"

#include <sys/statvfs.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log_stream.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::cli {
namespace {

// The shortest text that reads back to v (0.05, not 0.050000000000000003), for messages.
std::string short_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::int64_t free_bytes(const std::string& dir) {
  if (const char* injected = std::getenv("HOLOTRACK_TEST_FREE_BYTES")) return std::strtoll(injected, nullptr, 10);
  std::filesystem::path at = std::filesystem::absolute(dir);
  std::error_code ec;
  while (!std::filesystem::exists(at, ec) && at.has_parent_path() && at != at.parent_path()) at = at.parent_path();
  struct statvfs fs {};
  if (::statvfs(at.c_str(), &fs) != 0) throw Error({at.string(), 0, ""}, "cannot read the free space of the disk");
  return static_cast<std::int64_t>(fs.f_bavail) * static_cast<std::int64_t>(fs.f_frsize);
}

std::int64_t log_csv_bytes_at_most(const io::Scenario& s, const control::MethodSpec& method) {
  const task::TrackingProblem problem = s.problem_for(method);
  const std::int64_t rows = sim::row_count_wide(s.duration_s, problem.period_s);
  if (rows > std::numeric_limits<int>::max())
    throw Error({s.source, 0, "task.duration_s"},
                "expected at most " + std::to_string(std::numeric_limits<int>::max()) +
                    " log rows per method, got duration_s = " + short_text(s.duration_s) +
                    " s at T = " + short_text(problem.period_s) + " s: " + std::to_string(rows) + " rows for method '" +
                    method.label + "'");
  const sim::LogHeader header = sim::log_header(problem, s.duration_s);
  return io::log_csv_header_bytes(header) + rows * io::max_log_csv_row_bytes(header);
}

}  // namespace holotrack::cli
