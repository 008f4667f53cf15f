#include "frames_file.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <string_view>
#include <vector>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/sim/run.hpp"
#include "scene_json.hpp"

namespace holotrack::cli {
namespace {

// Rows 0, stride, 2 stride, ... and the last one of a log of `rows` rows.
std::vector<int> sampled_rows(int rows, int& stride) {
  stride = std::max(1, (rows + kMaxFrameSamples - 1) / kMaxFrameSamples);
  std::vector<int> samples;
  for (int k = 0; k < rows; k += stride) samples.push_back(k);
  if (rows > 0 && samples.back() != rows - 1) samples.push_back(rows - 1);
  return samples;
}

// The cells of one CSV line (holotrack writes no quoted numbers).
std::vector<std::string_view> cells(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos; start = comma + 1)
    out.push_back(line.substr(start, comma - start));
  out.push_back(line.substr(start));
  return out;
}

}  // namespace

void write_frames_json(const io::Scenario& scenario, const std::string& label, const std::string& log_csv,
                       const std::string& path) {
  const int n = scenario.problem.dof();
  auto open = [&] {
    std::ifstream in(log_csv, std::ios::binary);
    if (!in) throw Error({log_csv, 0, ""}, "cannot open for reading");
    return in;
  };
  std::ifstream in = open();
  std::string line;
  int rows = 0;
  if (!std::getline(in, line)) throw Error({log_csv, 1, ""}, "expected a header line, got an empty file");
  while (std::getline(in, line)) ++rows;
  int stride = 1;
  const std::vector<int> samples = sampled_rows(rows, stride);
  in = open();
  std::getline(in, line);
  const std::vector<std::string_view> header = cells(line);
  // t, theta_1 .. theta_n, then the logged tip p_e and the plant's offset d (the tip drawn is p_e - d).
  std::vector<std::string> names{"t"};
  for (int j = 1; j <= n; ++j) names.push_back("theta_" + std::to_string(j));
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("pe_") + axis);
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("d_") + axis);
  std::vector<std::size_t> columns;
  for (const auto& name : names) {
    const auto found = std::find(header.begin(), header.end(), name);
    if (found == header.end()) throw Error({log_csv, 1, name}, "expected the column in the header");
    columns.push_back(static_cast<std::size_t>(found - header.begin()));
  }
  // The chain drawn is the arm the plant moved (its link errors included), whose tip log.csv records.
  task::TrackingProblem arm_problem = scenario.problem;
  arm_problem.robot = sim::plant_arm(scenario.plant, scenario.problem.robot);
  SceneSampler sampler(arm_problem);
  std::vector<double> values(names.size());
  Eigen::VectorXd theta(n);
  std::size_t next = 0;
  for (int k = 0; next < samples.size() && std::getline(in, line); ++k) {
    if (k != samples[next]) continue;
    const std::vector<std::string_view> row = cells(line);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t col = columns[c];
      const char* begin = col < row.size() ? row[col].data() : line.data();
      const char* end = col < row.size() ? begin + row[col].size() : begin;
      if (col >= row.size() || std::from_chars(begin, end, values[c]).ec != std::errc())
        throw Error({log_csv, k + 2, std::string(header[col])}, "expected a number");
    }
    for (int j = 0; j < n; ++j) theta[j] = values[static_cast<std::size_t>(1 + j)];
    const std::size_t tip = static_cast<std::size_t>(1 + n);
    const Eigen::Vector3d pe(values[tip], values[tip + 1], values[tip + 2]);
    const Eigen::Vector3d d(values[tip + 3], values[tip + 4], values[tip + 5]);
    sampler.add(values[0], k, theta, pe - d);
    ++next;
  }
  io::write_file_atomically(path, sampler.document(label, stride).dump() + "\n");
}

}  // namespace holotrack::cli
