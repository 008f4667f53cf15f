#pragma once
// Scenario texts written to a private temporary folder (tests/support/cli_process.hpp), and where their lines
// are (for the io tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_process.hpp"
#include "support/models.hpp"
#include "support/thesis_scenario.hpp"

namespace holotrack::test {

inline std::string thesis_urdf() { return model_path("baxter/baxter_right_arm_thesis.urdf"); }

// A valid scenario: Table 4.2 start, eq 4.9, the thesis' elbow constraint, one KC and one SQP block.
inline std::string base_scenario() {
  return thesis_4_5_scenario_head("base", "40", true, "a test scenario") +
         "methods:\n"
         "  - name: kc\n"
         "    type: kc\n"
         "    k_b: 5\n"
         "  - name: sqp\n"
         "    type: sqp\n"
         "    alpha: 0.9\n";
}

// A folder of its own under the system's temporary folder, removed with its files at the end of the test.
using TempFolder = TempDirectory;

// 1-based number of the first line of text containing needle (0, and a test failure, when none does).
inline int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number)
    if (line.find(needle) != std::string::npos) return number;
  ADD_FAILURE() << "no line contains '" << needle << "'";
  return 0;
}

// text with its single occurrence of from replaced (a test failure when it does not occur exactly once).
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur exactly once";
    return text;
  }
  return text.replace(at, from.size(), to);
}

}  // namespace holotrack::test
