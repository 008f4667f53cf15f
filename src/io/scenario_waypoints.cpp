// Waypoints from a CSV file (task.trajectory.file): t_s and three position columns in m or mm.
#include <fstream>
#include <sstream>

#include "holotrack/io/scenario.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/task/problem_rules.hpp"

namespace holotrack::io {
namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  return s.substr(begin, s.find_last_not_of(" \t\r") - begin + 1);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<task::Waypoint> read_waypoints_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error({path, 0, ""}, "cannot read the waypoint file");
  std::vector<task::Waypoint> out;
  std::vector<int> lines;  // the file line of each waypoint
  std::vector<std::string> header;
  double to_si = 1.0;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const auto cells = fields(text);
    if (header.empty()) {
      header = cells;
      if (cells == std::vector<std::string>{"t_s", "x_m", "y_m", "z_m"}) {
        to_si = 1.0;
      } else if (cells == std::vector<std::string>{"t_s", "x_mm", "y_mm", "z_mm"}) {
        to_si = 1e-3;
      } else {
        throw Error({path, number, "header"},
                    "expected the header t_s,x_m,y_m,z_m (or t_s,x_mm,y_mm,z_mm), got '" + text + "'");
      }
      continue;
    }
    if (cells.size() != 4)
      throw Error({path, number, ""}, "expected 4 comma-separated values (" + header[0] + ", " + header[1] + ", " +
                                          header[2] + ", " + header[3] + "), got " + std::to_string(cells.size()));
    double v[4];
    for (std::size_t c = 0; c < 4; ++c) {
      const auto value = parse_expression(cells[c]);
      if (!value || !std::isfinite(*value))
        throw Error({path, number, header[c]}, "expected a finite number, got '" + cells[c] + "'");
      v[c] = *value;
    }
    out.push_back({v[0], to_si * Eigen::Vector3d(v[1], v[2], v[3])});
    lines.push_back(number);
  }
  if (header.empty()) throw Error({path, 0, "header"}, "expected the header t_s,x_m,y_m,z_m, got an empty file");
  if (const auto bad = task::waypoints_problem(out, "after the header"))
    throw Error({path, bad->row ? lines[*bad->row] : number, bad->row ? "t_s" : ""}, bad->message);
  return out;
}

}  // namespace holotrack::io
