#pragma once
// Ctrl-C (SIGINT) and SIGTERM as a request to stop. Long commands (train, sweep) poll
// stop_requested() and end cleanly: a checkpoint, then exit code 130. The command line's
// executable catches signals from its first instruction, while LibTorch loads
// (cli/launcher.cpp), and hands what it caught to request_stop(), so a signal that arrives
// while the process starts is honoured like any other, not fatal.
namespace gammarl {

// SIGINT and SIGTERM set the request from now on (the handler is async-signal-safe).
void install_stop_handler();
bool stop_requested();
void request_stop();
void clear_stop_request();

// For one scope (a training, a sweep): the handler installed, the previous ones restored at
// the end. A request already pending is kept where the handler was installed before (the
// command line's early one); otherwise the scope starts with none (a library caller's second
// training is not stopped by a signal its first one took).
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

// For commands that do not checkpoint (envs, play, eval, report): a signal ends the process
// at once with exit code 130 and "gammarl: interrupted"; one that came while it started
// ends it now (returns true: the caller exits with 130).
bool exit_at_once_on_stop();

}  // namespace gammarl
