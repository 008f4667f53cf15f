// The holotrack command line: each subcommand registers itself (commands.hpp); this file only wires them.
#include <CLI/CLI.hpp>

#include "cli_error.hpp"
#include "commands.hpp"
#include "holotrack/version.hpp"
#include "interrupt.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Real-time trajectory tracking of redundant robot arms under holonomic constraints.", "holotrack"};
  app.set_version_flag("--version", std::string("holotrack ") + holotrack::version());  // the file VERSION
  app.require_subcommand(1);

  holotrack::cli::add_kin_command(app);
  holotrack::cli::add_run_command(app);
  holotrack::cli::add_sweep_command(app);
  holotrack::cli::add_report_command(app);
  holotrack::cli::add_map_command(app);
  holotrack::cli::add_study_command(app);
  holotrack::cli::add_view_command(app);
  holotrack::cli::add_schema_command(app);

  holotrack::cli::install_interrupt_handlers();
  return holotrack::cli::run(app, argc, argv);
}
