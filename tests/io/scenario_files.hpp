#pragma once
// Scenario texts written to a private temporary folder (tests/support/cli_process.hpp), and where their lines
// are (for the io tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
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

// text loaded from a temporary folder.
inline io::Scenario load_text(const std::string& text) {
  TempFolder dir;
  return io::load_scenario(dir.write("scenario.yaml", text));
}

// Loading text (written to a temporary folder, with extra_files beside it) throws one holotrack::Error naming that
// file, the line of the first line holding needle and the dotted key, with part in its message.
inline void expect_load_error(const std::string& text, const std::string& key, const std::string& needle,
                              const std::string& part,
                              const std::vector<std::pair<std::string, std::string>>& extra_files = {}) {
  SCOPED_TRACE(key);
  TempFolder dir;
  for (const auto& [name, content] : extra_files) dir.write(name, content);
  const std::string path = dir.write("scenario.yaml", text);
  try {
    io::load_scenario(path);
    ADD_FAILURE() << "loaded without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path) << e.what();
    EXPECT_EQ(e.where().line, line_of(text, needle)) << e.what();
    EXPECT_EQ(e.where().key, key) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
  }
}

// Loading the scenario file at path with overrides throws a holotrack::Error whose text names key and holds words.
inline void expect_override_error(const std::string& path,
                                  const std::vector<std::pair<std::string, std::string>>& overrides,
                                  const std::string& key, const std::string& words) {
  try {
    io::load_scenario(path, overrides);
    ADD_FAILURE() << "expected an error at " << key;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace holotrack::test
