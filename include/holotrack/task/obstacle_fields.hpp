#pragma once
// ObstacleSet's field table (holotrack/io/field_table.hpp): its scalar settings, read and range-checked by the
// scenario's obstacles section at their nodes, checked by ObstacleSet::validate, and docs/scenario.md's table
// (holotrack schema). The shapes and bodies are lists, read by the section's own code.
#include <optional>
#include <string>

#include "holotrack/io/field_table.hpp"
#include "holotrack/task/obstacles.hpp"

namespace holotrack::task {

const io::FieldTable<ObstacleSet>& obstacle_fields();
// d_i > d_s (the damper's zone has a width): a rule over two fields, so it names neither alone; nullopt when met.
std::optional<std::string> influence_distance_problem(const ObstacleSet& set);

}  // namespace holotrack::task
