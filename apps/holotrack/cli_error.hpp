#pragma once
// How a holotrack command ends: results on stdout; problems as one line "holotrack: ..." on stderr and an
// exit code (docs/scenario.md, "The command line"). Subcommand callbacks only throw; run() turns what they throw into
// the line and code.
#include <CLI/CLI.hpp>
#include <string>

namespace holotrack::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternalError = 1,  // a bug or an exhausted resource: anything but the two below
  kExitUserError = 2,      // holotrack::Error (scenario, URDF, CSV, option values) or a command-line error
};

// Parses argv and runs the chosen subcommand. --help and --version print and return 0; a command-line error or
// holotrack::Error prints "holotrack: <file>:<line>: <key>: <message>" (empty parts left out) and returns 2; any
// other exception prints "holotrack: internal error: <what>" and returns 1. A callback that wants another code
// (e.g. a run that failed its checks) throws CLI::RuntimeError(code), which prints nothing.
int run(CLI::App& app, int argc, char** argv) noexcept;

// "holotrack: warning: <text>" on stderr, as one line.
void warn(const std::string& text);

// The text with its line breaks replaced by "; ", so that it prints as one line.
std::string one_line(const std::string& text);

}  // namespace holotrack::cli
