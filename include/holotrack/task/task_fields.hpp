#pragma once
// TaskSettings' field table (holotrack/io/field_table.hpp): the scalars of `task:` read and checked at their nodes
// by the scenario's task section, checked by TrackingProblem::first_problem, and docs/scenario.md's `task` table
// (holotrack schema). trajectory, orientation, constraints and remote_centre are Custom fields: mappings and lists
// read by the section's own code, listed here for the key check and the docs.
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/task_settings.hpp"

namespace holotrack::task {

const io::FieldTable<TaskSettings>& task_fields();
// T > 0 s: task.period_s's range, and a method block's own period_s.
const io::Range& period_range();

}  // namespace holotrack::task
