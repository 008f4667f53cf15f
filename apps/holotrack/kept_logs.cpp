#include "kept_logs.hpp"

#include <charconv>
#include <nlohmann/json.hpp>
#include <set>

#include "disk_space.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/summary.hpp"

namespace holotrack::cli {
namespace {

namespace fs = std::filesystem;

// The shortest text that reads back to v: distinct weights get distinct folders.
std::string exact_short(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string weights_name(const control::MethodSpec& m) {
  switch (m.kind) {
    case control::MethodKind::Sqp: return "alpha_" + exact_short(m.sqp.alpha);
    case control::MethodKind::Kc: return "k_b_" + exact_short(m.kc.k_b) + "_k_r_" + exact_short(m.kc.k_r);
    case control::MethodKind::Qp:
      return "alpha_b_" + exact_short(m.qp.alpha_b) + "_alpha_r_" + exact_short(m.qp.alpha_r);
  }
  return "run";
}

// A summary.json beside the log is small next to it: a generous bound per run.
constexpr std::int64_t kSummaryBytesAtMost = 64 * 1024;

}  // namespace

std::vector<std::string> kept_run_folders(std::span<const control::MethodSpec> jobs) {
  std::vector<std::string> folders;
  std::set<std::string> taken;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    std::string folder = "runs/" + jobs[j].label + "/" + weights_name(jobs[j]);
    if (!taken.insert(folder).second) {
      folder += "_" + std::to_string(j);
      taken.insert(folder);
    }
    folders.push_back(folder);
  }
  return folders;
}

void check_kept_logs_fit(const io::Scenario& s, std::span<const control::MethodSpec> jobs, const fs::path& dir) {
  for (const auto& job : jobs)
    if (job.label.empty() || job.label == "." || job.label == ".." ||
        job.label.find_first_of("/\\") != std::string::npos)
      throw Error({s.source, 0, "methods." + job.label},
                  "expected a method name usable as a directory name for --keep-logs (no '/', not '.' or '..'), got '" +
                      job.label + "'");
  std::int64_t needed = 0;
  // series.js holds a subset of the log's columns at 6 significant digits: never more than the log's bound.
  for (const auto& job : jobs) needed += 2 * log_csv_bytes_at_most(s, job) + kSummaryBytesAtMost;
  const std::int64_t available = free_bytes(dir.string());
  if (needed > available)
    throw Error({"", 0, "--keep-logs"}, "expected kept logs that fit the free space of " + dir.string() + ": " +
                                            std::to_string(jobs.size()) + " runs need up to " + std::to_string(needed) +
                                            " bytes (log.csv, summary.json and the page's series.js of each), the "
                                            "disk has " +
                                            std::to_string(available) + " bytes free");
}

void clear_kept_runs(const fs::path& dir, std::span<const control::MethodSpec> jobs, bool keep) {
  std::error_code ec;
  fs::remove(dir / "runs" / "index.json", ec);
  if (!keep) return;
  std::set<std::string> labels;
  for (const auto& job : jobs) labels.insert(job.label);
  for (const auto& label : labels) {
    fs::remove_all(dir / "runs" / label, ec);
    if (ec) throw Error({(dir / "runs" / label).string(), 0, ""}, "cannot remove the kept runs: " + ec.message());
  }
}

bool kept_run_exists(const fs::path& dir, const std::string& folder) {
  std::error_code ec;
  return fs::is_regular_file(dir / folder / "summary.json", ec) && fs::is_regular_file(dir / folder / "log.csv", ec);
}

void write_kept_run(const io::Scenario& s, const fs::path& dir, const std::string& folder,
                    const analysis::SweepResult& result, const sim::Log& log) {
  const fs::path at = dir / folder;
  std::error_code ec;
  fs::create_directories(at, ec);
  if (ec) throw Error({at.string(), 0, ""}, "cannot create the directory: " + ec.message());
  io::write_log_csv(log, (at / "log.csv").string());
  const io::SummaryEntry entry{result.method, log.period_s, log.controller, "log.csv", result.metrics, log.partial};
  io::write_summary((at / "summary.json").string(), s, std::span(&entry, 1));
}

void write_kept_index(const fs::path& dir, std::span<const std::string> folders_by_row) {
  const nlohmann::ordered_json index{{"runs", folders_by_row}};
  io::write_file_atomically((dir / "runs" / "index.json").string(), index.dump(1) + "\n");
}

}  // namespace holotrack::cli
