#include "sweep_resume.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/sweep_journal.hpp"
#include "holotrack/sim/run.hpp"
#include "interrupt.hpp"
#include "kept_logs.hpp"

namespace holotrack::cli {
namespace {

std::string exact(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Everything the results depend on: the scenario file, the overrides, every job's method and weights, the rule.
std::string fingerprint_text(const SweepRequest& request, std::span<const control::MethodSpec> jobs,
                             const analysis::FeasibilityRule& rule) {
  std::ostringstream text;
  std::ifstream in(request.scenario_path, std::ios::binary);
  text << in.rdbuf() << "\n--\n";
  for (const auto& [key, value] : request.overrides) text << key << "=" << value << "\n";
  for (const auto& j : jobs) {
    text << j.label << " " << control::to_string(j.kind) << " " << exact(j.sqp.alpha) << " " << exact(j.kc.k_b) << " "
         << exact(j.kc.k_r) << " " << exact(j.qp.alpha_b) << " " << exact(j.qp.alpha_r) << " "
         << (j.period_s ? exact(*j.period_s) : "-") << "\n";
  }
  text << analysis::to_string(rule.kind) << " " << exact(rule.max_abs_error_m) << " " << exact(rule.max_abs_vc_error)
       << " " << exact(rule.window_start_s) << " " << exact(rule.window_end_s) << "\n";
  if (request.keep_logs) text << "keep-logs\n";  // only then: a sweep without it keeps its old fingerprint
  return text.str();
}

}  // namespace

SweepOutcome run_resumable_sweep(const io::Scenario& scenario, std::span<const control::MethodSpec> jobs, int threads,
                                 const analysis::FeasibilityRule& rule, const analysis::SweepProgress& progress,
                                 const SweepRequest& request) {
  const std::vector<std::string> folders = kept_run_folders(jobs);
  if (request.keep_logs) check_kept_logs_fit(scenario, jobs, request.dir);
  if (!request.resume) clear_kept_runs(request.dir, jobs, request.keep_logs);
  io::SweepJournal journal((request.dir / "sweep.journal").string(),
                           io::sweep_fingerprint(fingerprint_text(request, jobs, rule)), request.resume, jobs.size());
  std::vector<bool> done(jobs.size(), false);
  std::vector<analysis::SweepResult> all(jobs.size());
  for (const auto& [job, entry] : journal.finished()) {
    if (request.keep_logs && !kept_run_exists(request.dir, folders[job])) continue;  // run again for its log
    all[job].method = jobs[job];
    all[job].metrics = entry.metrics;
    all[job].rejection = entry.rejection;
    done[job] = true;
  }
  SweepOutcome outcome;
  outcome.total = jobs.size();
  for (std::size_t j = 0; j < jobs.size(); ++j) outcome.resumed += done[j] ? 1 : 0;

  std::vector<control::MethodSpec> remaining;
  std::vector<std::size_t> remaining_index;
  for (std::size_t j = 0; j < jobs.size(); ++j)
    if (!done[j]) {
      remaining.push_back(jobs[j]);
      remaining_index.push_back(j);
    }
  std::mutex mutex;
  analysis::SweepLogDone keep;
  if (request.keep_logs)
    keep = [&](std::size_t k, const analysis::SweepResult& r, const sim::Log& log) {
      write_kept_run(scenario, request.dir, folders[remaining_index[k]], r, log);
    };
  const auto ran = analysis::run_sweep(
      scenario, remaining, threads, rule, sim::default_controller_factory(), progress, interrupt_flag(),
      [&](std::size_t k, const analysis::SweepResult& r) {
        journal.append(remaining_index[k], r);
        std::lock_guard lock(mutex);
        done[remaining_index[k]] = true;
      },
      keep);
  for (std::size_t k = 0; k < remaining.size(); ++k)
    if (done[remaining_index[k]]) all[remaining_index[k]] = ran[k];
  std::vector<std::string> kept;
  for (std::size_t j = 0; j < jobs.size(); ++j)
    if (done[j]) {
      outcome.results.push_back(all[j]);
      outcome.job_of_result.push_back(j);
      kept.push_back(folders[j]);
    }
  outcome.partial = outcome.results.size() < jobs.size();

  const nlohmann::ordered_json status{{"partial", outcome.partial},
                                      {"runs_done", outcome.results.size()},
                                      {"runs_total", outcome.total},
                                      {"runs_resumed", outcome.resumed},
                                      {"journal", outcome.partial ? journal.path() : ""}};
  if (request.keep_logs) write_kept_index(request.dir, kept);
  io::write_file_atomically((request.dir / "sweep_status.json").string(), status.dump(2) + "\n");
  if (!outcome.partial) journal.remove();
  return outcome;
}

}  // namespace holotrack::cli
