// TaskSettings' field table (include/holotrack/task/task_fields.hpp).
#include "holotrack/task/task_fields.hpp"

namespace holotrack::task {

const io::Range& period_range() {
  static const io::Range range = io::positive("a sampling period T > 0 s");
  return range;
}

namespace {

// k_c is optional: unset, it is 0.2 / T of the method that runs.
io::Field<TaskSettings> feedback_field() {
  return io::optional_number_field<TaskSettings>(
      "constraint_feedback_per_s", &TaskSettings::constraint_feedback_per_s, 0.0,
      io::non_negative("a constraint feedback gain k_c >= 0 1/s (0: off)"), "1/s",
      "0.2 / T (T of the method that runs)",
      "k_c of the constraint feedback `D V_c = v_d + k_c drift` (docs/methods.md); 0 switches it off (the thesis files "
      "set 0)");
}

}  // namespace

const io::FieldTable<TaskSettings>& task_fields() {
  using S = TaskSettings;
  static const io::FieldTable<S> table{
      io::required(io::number_field("period_s", &S::period_s, period_range(), "s",
                                    "the sampling period T (a method block may set its own)")),
      io::required(
          io::number_field("duration_s", &S::duration_s, io::positive("a duration > 0 s"), "s", "the length of a run")),
      io::flag_field<S>("position_only", &S::position_only,
                        "S of eq 4.1: track (and measure manipulability of) the tip position only; `false` uses all "
                        "6 rows"),
      io::custom_field<S>("trajectory", "mapping", "", "p_d(t), below"),
      io::custom_field<S>("orientation", "mapping", "`{type: hold}` when `position_only: false`",
                          "the desired tip orientation (full pose only), below"),
      io::custom_field<S>("constraints", "sequence", "none", "holonomic constraints, below"),
      feedback_field(),
      io::custom_field<S>("remote_centre", "mapping", "none", "a trocar the tool shaft must pass through, below"),
  };
  return table;
}

}  // namespace holotrack::task
