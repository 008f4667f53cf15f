#pragma once
// A robustness study file (docs/study.md is the schema): the scenario, the method block, the grid (variants x alpha),
// the seeds and the plant parameter distributions. Loads the scenario of every variant.
#include <string>

#include "holotrack/analysis/study.hpp"

namespace holotrack::io {

// Throws holotrack::Error naming the file, line and key (the study's own, or the scenario's for its errors).
analysis::Study load_study(const std::string& path);

}  // namespace holotrack::io
