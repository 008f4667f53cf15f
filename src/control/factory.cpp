#include <memory>

#include "holotrack/control/kinematic_control.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/qp_control.hpp"
#include "holotrack/error.hpp"
#include "holotrack/control/sqp_control.hpp"

namespace holotrack::control {

std::unique_ptr<Controller> make_controller(const task::TrackingProblem& problem, const MethodSpec& method) {
  switch (method.kind) {
    case MethodKind::Kc: return std::make_unique<KinematicControl>(problem, method.kc);
    case MethodKind::Qp: return std::make_unique<QpControl>(problem, method.qp);
    case MethodKind::Sqp: return make_sqp_controller(problem, method.sqp);  // every horizon N, every objective
  }
  throw Error({"", 0, "methods." + method.label}, "unknown method kind");
}

}  // namespace holotrack::control
