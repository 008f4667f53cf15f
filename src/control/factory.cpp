#include <memory>

#include "holotrack/control/horizon_control.hpp"
#include "holotrack/control/kinematic_control.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/qp_control.hpp"
#include "holotrack/error.hpp"
#if __has_include("holotrack/control/sqp_control.hpp")
#include "holotrack/control/sqp_control.hpp"
#define HOLOTRACK_HAS_SQP 1
#endif

namespace holotrack::control {

std::unique_ptr<Controller> make_controller(const task::TrackingProblem& problem, const MethodSpec& method) {
  switch (method.kind) {
    case MethodKind::Kc: return std::make_unique<KinematicControl>(problem, method.kc);
    case MethodKind::Qp: return std::make_unique<QpControl>(problem, method.qp);
    case MethodKind::Sqp:
      // A horizon, or an objective other than eq 3.83's: the receding-horizon SQP (N = 1 is the one-step program).
      if (method.sqp.horizon > 1 || !method.sqp.objective.is_thesis()) return make_horizon_controller(problem, method.sqp);
#ifdef HOLOTRACK_HAS_SQP
      return make_sqp_controller(problem, method.sqp);
#else
      throw Error({"", 0, "methods." + method.label}, "sqp not built");
#endif
  }
  throw Error({"", 0, "methods." + method.label}, "unknown method kind");
}

}  // namespace holotrack::control
