#pragma once
// An interruptible, resumable `holotrack sweep` (docs/reliability.md): analysis::run_sweep over the jobs the
// journal DIR/sweep.journal does not hold yet, each finished run appended to it; stopped between runs by
// SIGINT/SIGTERM (interrupt.hpp). DIR/sweep_status.json says whether the outputs are partial. With keep_logs every
// run's log is kept under DIR/runs/ (kept_logs.hpp) before its journal line: a resumed sweep has the logs of the
// runs it reads back (one whose log is gone is run again).
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/analysis/sweep.hpp"

namespace holotrack::cli {

struct SweepRequest {
  std::string scenario_path;                                   // its bytes enter the fingerprint
  std::vector<std::pair<std::string, std::string>> overrides;  // --set and --plant, as loaded
  std::filesystem::path dir;
  bool resume = false;
  bool keep_logs = false;  // enters the fingerprint: resume with the same setting
};

struct SweepOutcome {
  std::vector<analysis::SweepResult> results;  // the finished runs, in job order
  std::vector<std::size_t> job_of_result;      // each result's job index
  std::size_t total = 0;                       // jobs asked for
  std::size_t resumed = 0;                     // of the results, read back from the journal
  bool partial = false;                        // interrupted before every job finished
};

// Runs what is left; writes DIR/sweep_status.json (and with keep_logs DIR/runs/index.json); deletes the journal
// when the sweep is complete. With keep_logs, refuses before writing anything when the logs would not fit.
SweepOutcome run_resumable_sweep(const io::Scenario& scenario, std::span<const control::MethodSpec> jobs, int threads,
                                 const analysis::FeasibilityRule& rule, const analysis::SweepProgress& progress,
                                 const SweepRequest& request);

}  // namespace holotrack::cli
