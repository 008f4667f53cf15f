#pragma once
// The keys of task.remote_centre as a field table (holotrack/io/field_table.hpp): every entry is a point, a link
// or a name the scenario's task section reads itself, so the table drives the key check and docs/scenario.md's
// table (holotrack schema); the rules are task::shaft_problem and task::remote_centre_problem (problem_rules.hpp).
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/remote_centre.hpp"

namespace holotrack::task {

const io::FieldTable<RemoteCentre>& remote_centre_fields();

}  // namespace holotrack::task
