#include "gammarl/core/stop_signal.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

#include "gammarl/core/error.hpp"

namespace gammarl {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_stop_signal(int) { g_stop.store(true); }

extern "C" void on_signal_exit(int) {
  constexpr char kMessage[] = "\ngammarl: interrupted\n";
  [[maybe_unused]] const auto written = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  _exit(exit_code::interrupted);
}

void (*install(int signal, void (*handler)(int)))(int) {
  struct sigaction action {}, previous {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a read or write interrupted by Ctrl-C carries on
  sigaction(signal, &action, &previous);
  return previous.sa_handler;
}

}  // namespace

void install_stop_handler() {
  install(SIGINT, on_stop_signal);
  install(SIGTERM, on_stop_signal);
}

bool stop_requested() { return g_stop.load(); }
void request_stop() { g_stop.store(true); }
void clear_stop_request() { g_stop.store(false); }

StopSignals::StopSignals() {
  previous_int_ = install(SIGINT, on_stop_signal);
  previous_term_ = install(SIGTERM, on_stop_signal);
  if (previous_int_ != on_stop_signal) clear_stop_request();
}

StopSignals::~StopSignals() {
  install(SIGINT, previous_int_);
  install(SIGTERM, previous_term_);
}

bool exit_at_once_on_stop() {
  install(SIGINT, on_signal_exit);
  install(SIGTERM, on_signal_exit);
  return stop_requested();
}

}  // namespace gammarl
