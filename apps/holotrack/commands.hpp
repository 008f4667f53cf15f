#pragma once
// Each subcommand of the holotrack CLI registers itself on the app; main.cpp only wires them.
#include <CLI/CLI.hpp>

namespace holotrack::cli {

void add_kin_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_schema_command(CLI::App& app);

}  // namespace holotrack::cli
