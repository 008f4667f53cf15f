#pragma once
// How much room the logs of `holotrack run` and `holotrack sweep --keep-logs` need, and what the disk has.
#include <cstdint>
#include <string>

#include "holotrack/control/method.hpp"
#include "holotrack/io/scenario.hpp"

namespace holotrack::cli {

// Free bytes where dir is (or would be created). HOLOTRACK_TEST_FREE_BYTES replaces the figure: for the tests of
// the refusals only (tests/cli/long_run_test.cpp, tests/cli/sweep_logs_test.cpp), not a setting.
std::int64_t free_bytes(const std::string& dir);

// The log.csv of one run of method (header plus every row at the longest a row can print); throws
// holotrack::Error naming task.duration_s when its row count does not fit an int.
std::int64_t log_csv_bytes_at_most(const io::Scenario& s, const control::MethodSpec& method);

}  // namespace holotrack::cli
