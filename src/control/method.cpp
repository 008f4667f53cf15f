#include "holotrack/control/method.hpp"

namespace holotrack::control {

const char* to_string(MethodKind kind) {
  switch (kind) {
    case MethodKind::Kc: return "kc";
    case MethodKind::Qp: return "qp";
    case MethodKind::Sqp: return "sqp";
  }
  return "unknown";
}

}  // namespace holotrack::control
