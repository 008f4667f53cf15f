#pragma once
// SIGINT/SIGTERM during `holotrack run` or `holotrack sweep` (docs/reliability.md): the handler only sets an
// atomic flag; the commands read it between steps (run) or between runs (sweep), write what they have, marked
// partial, and exit with 128 + the signal number (130 for SIGINT, 143 for SIGTERM). A second signal ends the
// process at once (the handler is reset after the first).
#include <atomic>

namespace holotrack::cli {

void install_interrupt_handlers();
const std::atomic<bool>* interrupt_flag();  // for sim::run and analysis::run_sweep
bool interrupted();
// After the partial outputs are written: when a signal arrived, prints "holotrack: interrupted by SIG...;
// partial results written" and throws CLI::RuntimeError(128 + signal).
void exit_if_interrupted();

}  // namespace holotrack::cli
