#include "holotrack/error.hpp"

namespace holotrack {

std::string format_error(const ErrorLocation& where, const std::string& message) {
  std::string out;
  if (!where.file.empty()) {
    out.append(where.file);
    if (where.line > 0) out.append(":").append(std::to_string(where.line));
    out.append(": ");
  }
  if (!where.key.empty()) out.append(where.key).append(": ");
  out.append(message);
  return out;
}

Error::Error(ErrorLocation where, const std::string& message)
    : std::runtime_error(format_error(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace holotrack
