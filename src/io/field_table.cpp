// The field tables' shared pieces: ranges, unit spellings, number text (include/holotrack/io/field_table.hpp).
#include "holotrack/io/field_table.hpp"

#include <algorithm>
#include <charconv>
#include <numbers>

#include "holotrack/error.hpp"

namespace holotrack::io {

std::string format_field_number(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));  // 100000, not 1e+05
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
  if (ec != std::errc()) return std::to_string(x);
  std::string text(buffer, end);
  const std::size_t e = text.find('e');  // "1e-09" -> "1e-9", "1e+06" -> "1e6"
  if (e == std::string::npos) return text;
  std::string exponent = text.substr(e + 1);
  const bool negative = exponent[0] == '-';
  if (exponent[0] == '-' || exponent[0] == '+') exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

std::string Range::text() const {
  const bool low = std::isfinite(lo), high = std::isfinite(hi);
  if (low && high)
    return std::string("in ") + (lo_open ? "(" : "[") + format_field_number(lo) + ", " + format_field_number(hi) +
           (hi_open ? ")" : "]");
  if (low) return (lo_open ? "> " : ">= ") + format_field_number(lo);
  if (high) return (hi_open ? "< " : "<= ") + format_field_number(hi);
  return "";
}

std::optional<std::string> Range::problem(double x) const {
  if (contains(x)) return std::nullopt;
  return "expected " + expected + ", got " + format_field_number(x);
}

Range any_finite(std::string expected) { return Range{-HUGE_VAL, HUGE_VAL, false, false, std::move(expected)}; }
Range positive(std::string expected) { return Range{0.0, HUGE_VAL, true, false, std::move(expected)}; }
Range non_negative(std::string expected) { return Range{0.0, HUGE_VAL, false, false, std::move(expected)}; }
Range closed(double lo, double hi, std::string expected) { return Range{lo, hi, false, false, std::move(expected)}; }
Range open(double lo, double hi, std::string expected) { return Range{lo, hi, true, true, std::move(expected)}; }

std::vector<UnitSpelling> length_units() { return {{"_m", 1.0}, {"_mm", 1e-3}}; }
std::vector<UnitSpelling> angle_units() { return {{"_rad", 1.0}, {"_deg", std::numbers::pi / 180.0}}; }

void throw_field_problem(const std::string& source, const std::string& prefix, const std::string& key,
                         const std::string& message) {
  throw Error({source, 0, prefix.empty() ? key : prefix + "." + key}, message);
}

}  // namespace holotrack::io
