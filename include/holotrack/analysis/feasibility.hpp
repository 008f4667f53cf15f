#pragma once
// Which runs of a sweep count: the Pareto set (eqs 3.72-3.74) is computed over the feasible runs only. Two named
// rules (`holotrack sweep --feasible strict|thesis`, docs/results.md):
//  * strict (the default): no step ended Infeasible or Fallback, max_k max_axis |e + d| <= max_abs_error_m over the
//    whole run (the error without the plant's accuracy offset d, which no method can act on; |e| itself on the ideal
//    plant) and, when bounded, max |v_c - v_d| at the level the method enforces (the algorithm level for KC and QP,
//    the end of the period for SQP);
//  * thesis: how the thesis judged its runs. It kept all 101 weights of 4.5 ("this set has 101 solution") and 41 of
//    4.6 ("not all solutions reach feasible values for trajectory error or velocity in the constraint"), reading
//    errors "most time between -5 mm and 5 mm, except for the trajectory end" and v_c that "reaches the objective ...
//    except from the beginning until about 5 seconds". So step statuses are not judged (the thesis had none), and
//    |e + d| and the arm's own constraint velocity |v_c,plant - v_d| are judged only inside the window
//    [t_0 + window_start_s, t_N - window_end_s].
#include <limits>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::analysis {

enum class FeasibilityKind { Strict, Thesis };
const char* to_string(FeasibilityKind kind);  // "strict", "thesis"

// The first test of the rule a run fails (None: feasible), in the order the rule applies them.
enum class Rejection { None, Steps, Error, Constraint };
const char* to_string(Rejection rejection);  // "", "steps", "error", "constraint"

struct FeasibilityRule {
  FeasibilityKind kind = FeasibilityKind::Strict;
  double max_abs_error_m = 0.005;                                     // on |e + d|: the Baxter's +-5 mm (thesis 4.2)
  double max_abs_vc_error = std::numeric_limits<double>::infinity();  // m/s (rad/s rotation rows): none
  double window_start_s = 5.0;                                        // thesis rule: the start-up left out
  double window_end_s = 1.0;                                          // thesis rule: the trajectory's end left out
};

// The maxima the thesis rule reads, over the log's rows with t_0 + start_s <= t <= t_N - end_s (0 for no row).
struct WindowMaxima {
  double error_without_offset_m = 0.0;  // max over the rows and axes of |e + d|
  double vc_plant_error = 0.0;          // max over the rows and constraint rows of |v_c,plant - v_d|
  int rows = 0;                         // rows in the window
};
WindowMaxima window_maxima(const sim::Log& log, double start_s, double end_s);

// The constraint error a method is judged on by the strict rule: vc_end for SQP, vc for KC and QP.
const ConstraintError& enforced_constraint_error(const Metrics& metrics, control::MethodKind kind);

// The rule's verdict on a run (NaN errors are rejected). `window` is only read by the thesis rule.
Rejection judge(const Metrics& metrics, const WindowMaxima& window, control::MethodKind kind,
                const FeasibilityRule& rule);

}  // namespace holotrack::analysis
