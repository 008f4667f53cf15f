// The holotrack command line: each subcommand registers itself (commands.hpp); this file only wires them.
#include <CLI/CLI.hpp>

#include "cli_error.hpp"
#include "commands.hpp"

#ifndef HOLOTRACK_VERSION
#define HOLOTRACK_VERSION "0.1.0"  // keep in step with project(VERSION) in CMakeLists.txt
#endif

int main(int argc, char** argv) {
  CLI::App app{"Real-time trajectory tracking of redundant robot arms under holonomic constraints.", "holotrack"};
  app.set_version_flag("--version", "holotrack " HOLOTRACK_VERSION);
  app.require_subcommand(1);

  holotrack::cli::add_kin_command(app);
  // ---- further subcommands: one call each, added here once their files exist ----
  // holotrack::cli::add_run_command(app);
  // holotrack::cli::add_sweep_command(app);
  // holotrack::cli::add_report_command(app);
  // ---------------------------------------------------------------------------------

  return holotrack::cli::run(app, argc, argv);
}
