#pragma once
// DIR/runs/ of `holotrack sweep --keep-logs` (docs/outputs.md): every sweep point's run kept as a small run
// directory, DIR/runs/<label>/<weights>/ (e.g. runs/sqp_a090/alpha_0.3/) with the log.csv and summary.json that
// `holotrack run` would write for that method and weight, and DIR/runs/index.json mapping the rows of sweep.csv
// to them (what the sweep page's click loads).
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "holotrack/analysis/sweep.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/log.hpp"

namespace holotrack::cli {

// Per job, its folder relative to DIR: runs/<label>/alpha_<a> (sqp), runs/<label>/k_b_<kb>_k_r_<kr> (kc),
// runs/<label>/alpha_b_<ab>_alpha_r_<ar> (qp), the weights in their shortest exact decimal text; a job whose
// weights repeat an earlier job's gets _<job index> appended (two jobs never share a folder).
std::vector<std::string> kept_run_folders(std::span<const control::MethodSpec> jobs);

// Throws holotrack::Error naming --keep-logs when the jobs' kept files (log.csv at the longest a row can print,
// the same again for the page's series.js, and summary.json) would not fit the free space of dir.
void check_kept_logs_fit(const io::Scenario& s, std::span<const control::MethodSpec> jobs,
                         const std::filesystem::path& dir);

// A fresh sweep: DIR/runs/index.json removed and, with keep, every folder DIR/runs/<label> of the jobs' labels
// (the kept runs of an earlier sweep there), so nothing of another sweep is read as this one's.
void clear_kept_runs(const std::filesystem::path& dir, std::span<const control::MethodSpec> jobs, bool keep);

// Whether a finished job's run is kept (its summary.json, written after its log.csv, is there).
bool kept_run_exists(const std::filesystem::path& dir, const std::string& folder);

// DIR/<folder>/log.csv, then DIR/<folder>/summary.json, each written atomically. Safe to call from several
// threads for different folders.
void write_kept_run(const io::Scenario& s, const std::filesystem::path& dir, const std::string& folder,
                    const analysis::SweepResult& result, const sim::Log& log);

// DIR/runs/index.json: {"runs": [folder of each sweep.csv row]}, written atomically.
void write_kept_index(const std::filesystem::path& dir, std::span<const std::string> folders_by_row);

}  // namespace holotrack::cli
