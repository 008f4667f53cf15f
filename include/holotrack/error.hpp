#pragma once
// One exception type for every user-facing input error (files, keys, values).
// Control steps never throw; only loading and validation do.
#include <stdexcept>
#include <string>

namespace holotrack {

struct ErrorLocation {
  std::string file;  // path of the offending file, empty when not from a file
  int line = 0;      // 1-based line, 0 when unknown
  std::string key;   // dotted key or element name, empty when not applicable
};

class Error : public std::runtime_error {
 public:
  Error(ErrorLocation where, const std::string& message);
  const ErrorLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  ErrorLocation where_;
  std::string message_;
};

// "file:line: key: message" with the empty parts left out.
std::string format_error(const ErrorLocation& where, const std::string& message);

}  // namespace holotrack
