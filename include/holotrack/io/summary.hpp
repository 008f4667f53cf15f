#pragma once
// summary.json of `holotrack run` (docs/outputs.md is the schema): the scenario, the plant and, per method,
// its settings and the metrics of analysis::compute_metrics.
#include <span>
#include <string>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/io/scenario.hpp"

namespace holotrack::io {

struct SummaryEntry {
  control::MethodSpec method;
  double period_s = 0.0;
  std::string controller;  // Controller::name()
  std::string log_file;    // relative to the summary's directory, e.g. "sqp/log.csv"
  analysis::Metrics metrics;
  bool partial = false;  // the run was stopped before its last row (sim::Log::partial)
};

// `partial`: the command was interrupted (SIGINT/SIGTERM) and the summary holds what was done: methods not run
// are absent, a method stopped mid-run has "partial": true and the rows it did.
std::string summary_json(const Scenario& scenario, std::span<const SummaryEntry> entries, bool partial = false);
// Atomic (write_file_atomically).
void write_summary(const std::string& path, const Scenario& scenario, std::span<const SummaryEntry> entries,
                   bool partial = false);

}  // namespace holotrack::io
