#include "frames_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/kinematics/forward.hpp"

namespace holotrack::cli {
namespace {

using nlohmann::json;

// 10 um: far below what a page can show, and it keeps the file small.
double rounded(double metres) { return std::round(metres * 1e5) / 1e5; }

void append_point(json& out, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a) out.push_back(rounded(p[a]));
}

// Rows 0, stride, 2 stride, ... and the last one of a log of `rows` rows.
std::vector<int> sampled_rows(int rows, int& stride) {
  stride = std::max(1, (rows + kMaxFrameSamples - 1) / kMaxFrameSamples);
  std::vector<int> samples;
  for (int k = 0; k < rows; k += stride) samples.push_back(k);
  if (rows > 0 && samples.back() != rows - 1) samples.push_back(rows - 1);
  return samples;
}

// frames.json from the sampled rows' times and true joint angles (theta.col(i) is row samples[i]).
void write_frames(const io::Scenario& scenario, const std::string& label, int stride, const std::vector<int>& samples,
                  const std::vector<double>& t_s, const Eigen::MatrixXd& theta, const std::string& path) {
  const task::TrackingProblem& problem = scenario.problem;
  const model::Robot& robot = *problem.robot;
  kinematics::Workspace ws(robot);
  const bool constrained = !problem.constraints.empty();
  json t = json::array(), joints = json::array(), tip = json::array(), constraint = json::array(),
       sampled = json::array();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    kinematics::compute_forward(robot, theta.col(static_cast<Eigen::Index>(i)), ws);
    json frame = json::array();
    for (int f = 0; f < ws.base_p_frame_m.cols(); ++f) append_point(frame, ws.base_p_frame_m.col(f));
    joints.push_back(std::move(frame));
    json p = json::array();
    append_point(p, kinematics::point_position_m(ws, problem.tip));
    tip.push_back(std::move(p));
    if (constrained) {
      json c = json::array();
      append_point(c, kinematics::point_position_m(ws, problem.constraints.front().point));
      constraint.push_back(std::move(c));
    }
    t.push_back(t_s[i]);
    sampled.push_back(samples[i]);
  }
  json doc{{"label", label},            {"frames", robot.dof() + 1}, {"stride", stride}, {"row", sampled},
           {"t_s", t},                  {"joints_m", joints},        {"tip_m", tip}};
  if (constrained) {
    doc["constraint_name"] = problem.constraints.front().name;
    doc["constraint_m"] = constraint;
  }
  io::write_file_atomically(path, doc.dump() + "\n");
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

void write_frames_json(const io::Scenario& scenario, const sim::Log& log, const std::string& path) {
  int stride = 1;
  const std::vector<int> samples = sampled_rows(log.rows(), stride);
  std::vector<double> t;
  Eigen::MatrixXd theta(log.dof(), static_cast<Eigen::Index>(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    t.push_back(log.t_s[samples[i]]);
    theta.col(static_cast<Eigen::Index>(i)) = log.theta_rad.col(samples[i]);
  }
  write_frames(scenario, log.label, stride, samples, t, theta, path);
}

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
  std::vector<std::size_t> columns;  // t, theta_1 .. theta_n
  for (int c = 0; c <= n; ++c) {
    const std::string name = c == 0 ? "t" : "theta_" + std::to_string(c);
    const auto found = std::find(header.begin(), header.end(), name);
    if (found == header.end()) throw Error({log_csv, 1, name}, "expected the column in the header");
    columns.push_back(static_cast<std::size_t>(found - header.begin()));
  }
  std::vector<double> t;
  Eigen::MatrixXd theta(n, static_cast<Eigen::Index>(samples.size()));
  std::size_t next = 0;
  for (int k = 0; next < samples.size() && std::getline(in, line); ++k) {
    if (k != samples[next]) continue;
    const std::vector<std::string_view> row = cells(line);
    for (int c = 0; c <= n; ++c) {
      const std::size_t col = columns[static_cast<std::size_t>(c)];
      double value = 0.0;
      const char* begin = col < row.size() ? row[col].data() : line.data();
      const char* end = col < row.size() ? begin + row[col].size() : begin;
      if (col >= row.size() || std::from_chars(begin, end, value).ec != std::errc())
        throw Error({log_csv, k + 2, std::string(header[col])}, "expected a number");
      if (c == 0) t.push_back(value);
      else theta(c - 1, static_cast<Eigen::Index>(next)) = value;
    }
    ++next;
  }
  write_frames(scenario, label, stride, samples, t, theta, path);
}

}  // namespace holotrack::cli
