#include "holotrack/io/sweep_journal.hpp"

#include <cinttypes>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "holotrack/error.hpp"

namespace holotrack::io {
namespace {

constexpr const char* kMagic = "holotrack-sweep-journal";

// Every field of Metrics, in one fixed order, as doubles (the ints are exact in a double).
std::vector<double*> fields(analysis::Metrics& m, double& rows, double& guard, double& iterations,
                            std::array<double, control::step_status_count>& statuses) {
  std::vector<double*> f{&rows, &m.duration_s};
  for (Eigen::Vector3d* v : {&m.ise, &m.iae, &m.itae, &m.itse, &m.l2, &m.max_abs_error_axis_m})
    for (int a = 0; a < 3; ++a) f.push_back(&(*v)[a]);
  f.insert(f.end(), {&m.max_abs_error_m,
                     &m.max_error_norm_m,
                     &m.max_abs_error_without_offset_m,
                     &m.W_b,
                     &m.W_r,
                     &m.vc.max_abs,
                     &m.vc.rms,
                     &m.vc_end.max_abs,
                     &m.vc_end.rms,
                     &m.vc_plant.max_abs,
                     &m.vc_plant.rms,
                     &m.min_joint_margin_rad,
                     &m.max_velocity_ratio,
                     &m.max_abs_command_radps,
                     &m.rms_command_change_radps,
                     &m.solve_us.median_us,
                     &m.solve_us.p99_us,
                     &m.solve_us.max_us,
                     &guard,
                     &iterations});
  for (double& s : statuses) f.push_back(&s);
  return f;
}

std::string header(std::uint64_t fingerprint) {
  char buffer[80];
  std::snprintf(buffer, sizeof buffer, "%s 2 %016" PRIx64 "\n", kMagic, fingerprint);
  return buffer;
}

// One entry line; false when it is incomplete or malformed (a line cut short by an interruption).
bool parse_line(const std::string& line, std::size_t& job, JournalEntry& entry) {
  std::istringstream in(line);
  long long index = -1;
  int rejection = -1;  // analysis::Rejection; 0: feasible
  if (!(in >> index >> rejection) || index < 0 || rejection < 0 ||
      rejection > static_cast<int>(analysis::Rejection::Constraint))
    return false;
  double rows = 0, guard = 0, iterations = 0;
  std::array<double, control::step_status_count> statuses{};
  for (double* f : fields(entry.metrics, rows, guard, iterations, statuses)) {
    std::string word;
    if (!(in >> word)) return false;
    char* end = nullptr;
    *f = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size()) return false;
  }
  std::string extra;
  if (in >> extra) return false;
  entry.metrics.rows = static_cast<int>(rows);
  entry.metrics.guard_clipped_steps = static_cast<int>(guard);
  entry.metrics.iterations_max = static_cast<int>(iterations);
  for (std::size_t s = 0; s < statuses.size(); ++s) entry.metrics.status_counts[s] = static_cast<int>(statuses[s]);
  entry.rejection = static_cast<analysis::Rejection>(rejection);
  job = static_cast<std::size_t>(index);
  return true;
}

}  // namespace

std::uint64_t sweep_fingerprint(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

SweepJournal::SweepJournal(std::string path, std::uint64_t fingerprint, bool resume, std::size_t job_count)
    : path_(std::move(path)) {
  namespace fs = std::filesystem;
  const std::string expected = header(fingerprint);
  if (resume) {
    std::ifstream in(path_);
    std::string first;
    if (in && std::getline(in, first)) {
      if (first + "\n" != expected)
        throw Error({path_, 1, ""},
                    "this journal belongs to another sweep (scenario, overrides, grid or feasibility "
                    "rule changed): remove it, or run without --resume");
      std::string line;
      while (std::getline(in, line)) {
        std::size_t job = 0;
        JournalEntry entry;
        if (in.eof() && !line.empty()) break;  // no newline: the write of this line was interrupted
        if (parse_line(line, job, entry) && job < job_count) finished_[job] = entry;
      }
    }
  }
  std::error_code ec;
  const fs::path target(path_);
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // Rewritten whole (header and the entries kept), then appended to.
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw Error({path_, 0, ""}, "cannot open the sweep journal for writing");
  std::fputs(expected.c_str(), file_);
  for (const auto& [job, entry] : finished_) {
    analysis::SweepResult r;
    r.metrics = entry.metrics;
    r.rejection = entry.rejection;
    append(job, r);
  }
  std::fflush(file_);
}

SweepJournal::~SweepJournal() {
  if (file_) std::fclose(file_);
}

void SweepJournal::append(std::size_t job, const analysis::SweepResult& result) {
  analysis::Metrics m = result.metrics;
  double rows = m.rows, guard = m.guard_clipped_steps, iterations = m.iterations_max;
  std::array<double, control::step_status_count> statuses{};
  for (std::size_t s = 0; s < statuses.size(); ++s) statuses[s] = m.status_counts[s];
  std::string line = std::to_string(job) + " " + std::to_string(static_cast<int>(result.rejection));
  char buffer[40];
  for (const double* f : fields(m, rows, guard, iterations, statuses)) {
    std::snprintf(buffer, sizeof buffer, " %.17g", *f);
    line += buffer;
  }
  line += '\n';
  std::lock_guard lock(mutex_);
  if (!file_) return;
  std::fputs(line.c_str(), file_);
  std::fflush(file_);
}

void SweepJournal::remove() {
  std::lock_guard lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace holotrack::io
