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
};

std::string summary_json(const Scenario& scenario, std::span<const SummaryEntry> entries);
// Atomic (write_file_atomically).
void write_summary(const std::string& path, const Scenario& scenario, std::span<const SummaryEntry> entries);

// The version written into the outputs.
const char* holotrack_version();

}  // namespace holotrack::io
