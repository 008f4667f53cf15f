#pragma once
// Which method a scenario's method block runs, with its settings.
#include <memory>
#include <optional>
#include <string>

#include "holotrack/control/controller.hpp"
#include "holotrack/control/settings.hpp"

namespace holotrack::control {

enum class MethodKind { Kc, Qp, Sqp };
const char* to_string(MethodKind kind);

struct MethodSpec {
  std::string label;  // unique within the scenario, used in logs and reports
  MethodKind kind = MethodKind::Sqp;
  KcSettings kc;
  QpSettings qp;
  SqpSettings sqp;
  std::optional<double> period_s;  // T for this method, overriding the scenario's task.period_s
};

// Builds the controller (allocates every buffer); throws holotrack::Error when the method cannot
// handle the problem (e.g. KC with constraints at several links).
std::unique_ptr<Controller> make_controller(const task::TrackingProblem& problem, const MethodSpec& method);

}  // namespace holotrack::control
