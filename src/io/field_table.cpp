// The field tables' shared pieces: ranges, unit spellings, number text (include/holotrack/io/field_table.hpp).
#include "holotrack/io/field_table.hpp"

#include <charconv>
#include <numbers>

#include "holotrack/error.hpp"

namespace holotrack::io {

std::string format_field_number(double x) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(x);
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
