// Kept apart from the loop so that code driving its own controllers does not need the method factory.
#include "holotrack/control/method.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {

ControllerFactory default_controller_factory() {
  return [](const task::TrackingProblem& problem, const control::MethodSpec& method) {
    return control::make_controller(problem, method);
  };
}

}  // namespace holotrack::sim
