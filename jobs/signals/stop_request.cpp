#include "jobs/signals/stop_request.hpp"

#include <signal.h>
#include <string.h>

#include <atomic>
#include <csignal>

namespace mv::jobs {

namespace {

// Written by the handler, read by the job; a lock-free atomic is async-signal-safe.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal) { g_stop_signal.store(signal, std::memory_order_relaxed); }

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

}  // namespace

StopRequested::StopRequested(int signal)
    : signal_(signal),
      message_("stopped by " + signal_name(signal) +
               ": the archive keeps everything committed before it; rerun the same command to resume") {}

void install_stop_handlers() {
  struct sigaction action;
  memset(&action, 0, sizeof action);
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  // One request is polite; a second signal gets the default action (terminate).
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

bool stop_requested() noexcept { return g_stop_signal.load(std::memory_order_relaxed) != 0; }

void throw_if_stop_requested() {
  if (const int signal = g_stop_signal.load(std::memory_order_relaxed); signal != 0) throw StopRequested(signal);
}

void request_stop(int signal) noexcept { g_stop_signal.store(signal, std::memory_order_relaxed); }

void clear_stop_request() noexcept { g_stop_signal.store(0, std::memory_order_relaxed); }

}  // namespace mv::jobs
