#pragma once
// The field table of each method's settings struct (control/settings.hpp): key, member, rule, unit spellings and
// meaning of every setting, once (src/control/settings.cpp). Each struct's validate(), the scenario reader,
// summary.json's `settings` and docs/scenario.md's schema tables (holotrack schema) iterate these.
#include "holotrack/control/settings.hpp"
#include "holotrack/io/field_table.hpp"

namespace holotrack::control {

const io::FieldTable<KcSettings>& kc_fields();
const io::FieldTable<QpSettings>& qp_fields();
const io::FieldTable<SqpSettings>& sqp_fields();  // `objective` is a Custom field: sqp_objective_fields()
const io::FieldTable<SqpObjectiveWeights>& sqp_objective_fields();  // the weights, failed_joints, avoidance_point

}  // namespace holotrack::control
