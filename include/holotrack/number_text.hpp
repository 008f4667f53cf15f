#pragma once
// A number as error and warning messages write it: `significant_digits` significant digits, no trailing zeros
// ("0.5", "1e-07", "3.14159").
#include <string>

namespace holotrack {

std::string format_number(double value, int significant_digits = 6);

}  // namespace holotrack
