#pragma once
// The outcome of one control step, kept apart from API errors (which throw at configuration time).
namespace holotrack::control {

enum class StepStatus {
  Solved,         // converged, every equality met to tolerance
  Inaccurate,     // converged loosely: returned, equalities met only to a looser level
  Infeasible,     // the equalities cannot be met this period; the best feasible command was returned
  MaxIterations,  // iteration cap hit; best feasible iterate returned
  TimeLimit,      // wall-clock budget hit; best feasible iterate returned
  Fallback,       // the method failed (NaN input, solver error); a safe command was returned
};

const char* to_string(StepStatus status);
constexpr int step_status_count = 6;

}  // namespace holotrack::control
