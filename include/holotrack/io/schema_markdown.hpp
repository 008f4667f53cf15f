#pragma once
// docs/scenario.md's schema tables, generated from the field tables (holotrack/io/field_table.hpp):
// `holotrack schema --markdown` prints them, and a test checks that the docs hold exactly these.
#include <string>
#include <vector>

namespace holotrack::io {

// The names of the generated tables, in docs/scenario.md's order: task, the path forms, remote_centre, ..., sqp.
std::vector<std::string> schema_table_names();
// One table, "| key | unit | default | meaning |" and a row per field; throws std::out_of_range for another name.
std::string schema_table(const std::string& name);
// `markdown` with the text between each "<!-- schema:NAME -->" line and the next "<!-- /schema -->" line replaced
// by schema_table(NAME); the prose around is kept. Throws holotrack::Error for an unknown name or a missing end.
std::string with_schema_tables(const std::string& markdown, const std::string& source);

}  // namespace holotrack::io
