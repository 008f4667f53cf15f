#pragma once
// The CSV outputs (docs/outputs.md is the schema): log.csv of a run, sweep.csv and pareto.csv of a sweep.
// Numbers are written with %.17g (they read back bit-identical). Files are written to <path>.tmp and renamed
// over <path>, so a reader never sees a half-written file. I/O failures throw holotrack::Error naming the file.
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "holotrack/analysis/sweep.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::io {

// t, pd_x.., pe_x.., pm_x.., e_x.., d_x.., vc_1..m, vc_end_1..m, vc_plant_1..m, vd_1..m, w_b, w_r, theta_1..n,
// theta_meas_1..n, u_1..n, status, iterations, solve_us, tracking_residual_m, constraint_residual,
// guard_clipped, min_joint_margin_rad.
std::vector<std::string> log_csv_header(const sim::Log& log);
std::vector<std::string> log_csv_header(const sim::LogHeader& header);
// The header line, and one row's line (what write_log_csv writes for it), appended to out.
void append_log_csv_header(std::string& out, const sim::LogHeader& header);
void append_log_csv_row(std::string& out, const sim::LogHeader& header, const sim::LogRow& row);
void write_log_csv(const sim::Log& log, std::ostream& out);
void write_log_csv(const sim::Log& log, const std::string& path);

// One row per run: label, kind, alpha, k_b, k_r, alpha_b, alpha_r (the weights of that kind, others empty),
// W_b, W_r, the error metrics, constraint errors, feasible, status counts.
std::vector<std::string> sweep_csv_header();
void write_sweep_csv(std::span<const analysis::SweepResult> results, std::ostream& out);
void write_sweep_csv(std::span<const analysis::SweepResult> results, const std::string& path);
// The rows `front` of results (the per-label Pareto sets), with a last column pareto_overall (0/1): whether
// the row is also non-dominated among the feasible runs of every label together.
void write_pareto_csv(std::span<const analysis::SweepResult> results, std::span<const std::size_t> front,
                      std::span<const std::size_t> overall, std::ostream& out);
void write_pareto_csv(std::span<const analysis::SweepResult> results, std::span<const std::size_t> front,
                      std::span<const std::size_t> overall, const std::string& path);

// Writes text to path.tmp, then renames it over path (creating the parent directories).
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace holotrack::io
