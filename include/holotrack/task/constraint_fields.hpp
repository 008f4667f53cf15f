#pragma once
// ConstraintVelocity's field table (holotrack/io/field_table.hpp): the keys of a constraint's `vd`, read by the
// scenario's task section and listed in docs/scenario.md's table (holotrack schema). offset and amplitude have one
// value per row of D, so the section reads them itself.
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/constraint.hpp"

namespace holotrack::task {

const io::FieldTable<ConstraintVelocity>& constraint_velocity_fields();

}  // namespace holotrack::task
