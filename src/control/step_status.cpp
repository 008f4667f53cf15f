#include "holotrack/control/step_status.hpp"

namespace holotrack::control {

const char* to_string(StepStatus status) {
  switch (status) {
    case StepStatus::Solved: return "solved";
    case StepStatus::Inaccurate: return "inaccurate";
    case StepStatus::Infeasible: return "infeasible";
    case StepStatus::MaxIterations: return "max_iterations";
    case StepStatus::TimeLimit: return "time_limit";
    case StepStatus::Fallback: return "fallback";
  }
  return "unknown";
}

}  // namespace holotrack::control
