#pragma once
// The scalars of a scenario's `task:` section, in one struct: its field table (task/task_fields.hpp) reads, checks
// and documents them; the tracking problem takes period_s, position_only and constraint_feedback_per_s, the run
// its duration_s. Free of YAML and of the field table, so the C++17 ROS node can include it.
#include <optional>

namespace holotrack::task {

struct TaskSettings {
  double period_s = 0.05;     // T, the sampling period (a method may set its own)
  double duration_s = 10.0;   // the length of a run
  bool position_only = true;  // S of eq 4.1 on the tip task and the indexes
  // k_c (1/s) of the constraint feedback D V_c = v_d + k_c (drift), docs/methods.md; unset: the default
  // default_feedback_fraction / T; 0 switches it off.
  std::optional<double> constraint_feedback_per_s;
  static constexpr double default_feedback_fraction = 0.2;  // k_c T: the drift decays by 20 % per period
};

}  // namespace holotrack::task
