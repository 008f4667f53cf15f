#pragma once
// The outputs of a robustness study (docs/study.md): DIR/runs.csv (a JSON header line, the CSV header, one row per
// run in run order) and DIR/summary.csv (one row per grid point), assembled from the chunk files
// DIR/chunks/chunk_<k>.csv whoever computed them, so the bytes do not depend on where or in what order chunks ran.
#include <array>
#include <string>
#include <vector>

#include "holotrack/analysis/study.hpp"
#include "holotrack/analysis/study_statistics.hpp"

namespace holotrack::io {

// The metrics of runs.csv that the summary reduces, in the order of their runs.csv columns (from the first metric).
inline constexpr std::array<const char*, 8> kStudyMetrics{"W_b",
                                                          "W_r",
                                                          "max_error_mm",
                                                          "max_error_without_offset_mm",
                                                          "max_vc_error",
                                                          "max_velocity_ratio",
                                                          "rms_command_change_radps",
                                                          "max_drift"};

struct PointSummary {
  std::size_t point = 0;
  std::string variant;
  double alpha = 0.0;
  std::array<analysis::SampleStats, kStudyMetrics.size()> stats;
  double p_feasible_strict = 0.0, p_feasible_thesis = 0.0;
  bool pareto = false;     // the point's mean (W_b, W_r) is non-dominated among the points' means
  double stability = 0.0;  // share of bootstrap resamples in which it is
};

// "# {...}\n": the study as JSON (file name, scenario as written, method, grid, seeds, distributions, fingerprint).
std::string study_json_header(const analysis::Study& study);

// The summary of the rows of runs.csv (without its header lines). Throws holotrack::Error for a malformed row.
std::vector<PointSummary> summarize_study(const analysis::Study& study, const std::string& rows);
std::string summary_csv(const std::vector<PointSummary>& summary);

// Indices of the chunks DIR/chunks holds complete for this study.
std::vector<bool> completed_chunks(const analysis::Study& study, const std::string& dir);
// Writes chunk k's text to DIR/chunks/chunk_<k>.csv atomically.
void write_chunk(const std::string& dir, std::size_t chunk, const std::string& text);
// Every chunk complete: writes DIR/runs.csv and DIR/summary.csv atomically and returns the summary. Throws
// holotrack::Error naming the first missing chunk otherwise.
std::vector<PointSummary> assemble_study(const analysis::Study& study, const std::string& dir);

}  // namespace holotrack::io
