#include "interrupt.hpp"

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

namespace holotrack::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

extern "C" void on_signal(int signal) {
  g_signal = signal;
  g_stop.store(true, std::memory_order_relaxed);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal takes the default action: the process ends
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>* interrupt_flag() { return &g_stop; }

bool interrupted() { return g_stop.load(std::memory_order_relaxed); }

void exit_if_interrupted() {
  if (!interrupted()) return;
  const int signal = g_signal;
  std::cerr << "holotrack: interrupted by " << (signal == SIGTERM ? "SIGTERM" : "SIGINT")
            << "; partial results written\n";
  throw CLI::RuntimeError(128 + signal);
}

}  // namespace holotrack::cli
