#include "holotrack/number_text.hpp"

#include <sstream>

namespace holotrack {

std::string format_number(double value, int significant_digits) {
  std::ostringstream text;
  text.precision(significant_digits);
  text << value;
  return text.str();
}

}  // namespace holotrack
