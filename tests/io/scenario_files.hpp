#pragma once
// Scenario texts written to a private temporary folder, and where their lines are (for the io tests).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/models.hpp"

namespace holotrack::test {

inline std::string thesis_urdf() { return model_path("baxter/baxter_right_arm_thesis.urdf"); }

// A valid scenario: Table 4.2 start, eq 4.9, the thesis' elbow constraint, one KC and one SQP block.
inline std::string base_scenario() {
  return "name: base\n"
         "description: a test scenario\n"
         "model:\n"
         "  urdf: " + thesis_urdf() + "\n"
         "  base_link: base\n"
         "  tip_link: thesis_end_effector\n"
         "start:\n"
         "  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]\n"
         "task:\n"
         "  period_s: 0.05\n"
         "  duration_s: 40\n"
         "  position_only: true\n"
         "  trajectory:\n"
         "    type: thesis_4_9\n"
         "  constraints:\n"
         "    - name: elbow_plane\n"
         "      link: right_lower_elbow\n"
         "      offset_m: [0.05, 0, 0]\n"
         "      rows: [[1, 0, 0, 0, 0, 0]]\n"
         "methods:\n"
         "  - name: kc\n"
         "    type: kc\n"
         "    k_b: 5\n"
         "  - name: sqp\n"
         "    type: sqp\n"
         "    alpha: 0.9\n";
}

// A folder of its own under the system's temporary folder, removed with its files at the end of the test.
class TempFolder {
 public:
  TempFolder() {
    static int count = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("holotrack_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(++count));
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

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
