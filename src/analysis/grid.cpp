#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "holotrack/analysis/sweep.hpp"
#include "holotrack/error.hpp"

namespace holotrack::analysis {
namespace {

double parse_number(const std::string& text, const std::string& option, const std::string& whole) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  while (last > first && last[-1] == ' ') --last;
  if (first < last && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || end != last || first == last || !std::isfinite(value))
    throw Error({"", 0, option}, "expected a number, a list v1,v2,... or a range a:step:b, got '" + whole + "'");
  return value;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return parts;
}

}  // namespace

std::vector<double> parse_grid(const std::string& text, const std::string& option) {
  if (text.find(':') != std::string::npos) {
    const auto parts = split(text, ':');
    if (parts.size() != 3) throw Error({"", 0, option}, "expected a range a:step:b, got '" + text + "'");
    const double a = parse_number(parts[0], option, text), step = parse_number(parts[1], option, text),
                 b = parse_number(parts[2], option, text);
    if (!(step > 0.0)) throw Error({"", 0, option}, "expected a step > 0 in a:step:b, got '" + text + "'");
    if (b < a) throw Error({"", 0, option}, "expected a <= b in a:step:b, got '" + text + "'");
    const double intervals = (b - a) / step;
    if (intervals > 1e6) throw Error({"", 0, option}, "expected at most 1e6 values, got '" + text + "'");
    const double rounded = std::round(intervals);
    std::vector<double> values;
    if (std::abs(intervals - rounded) <= 1e-9 * std::max(1.0, rounded)) {
      const int n = static_cast<int>(rounded);
      for (int i = 0; i <= n; ++i) values.push_back(i == n ? b : a + (b - a) * i / n);
    } else {
      const int n = static_cast<int>(std::floor(intervals));
      for (int i = 0; i <= n; ++i) values.push_back(a + step * i);
    }
    return values;
  }
  std::vector<double> values;
  for (const auto& part : split(text, ',')) values.push_back(parse_number(part, option, text));
  return values;
}

}  // namespace holotrack::analysis
