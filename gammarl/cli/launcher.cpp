// `gammarl`, the executable: a few kilobytes that install the Ctrl-C / SIGTERM handler and
// then load the command line itself (libgammarl_cli.so, beside the executable), which brings
// LibTorch, MuJoCo, OpenBLAS and MPI. Mapping those ~70 libraries and LibTorch's own start-up
// take about half a second; a process linked to them directly dies of a signal in that time
// (exit -15 rather than 130). Here a signal is kept and handed to the command line, which
// honours it as it would any stop (a training checkpoints and exits 130).
//
// --help, --version and `envs` need no LibTorch: for those (cli/route.hpp) it loads
// libgammarl_cli_lite.so instead, which starts in milliseconds.
//
// Nothing else lives here: the command line is cli/main.cpp's gammarl_cli_main (and
// cli/lite_main.cpp's gammarl_cli_lite_main). A copy of the executable elsewhere needs the
// libraries beside it (or GAMMARL_CLI_LIBRARY naming the whole program's, used for every
// command line).
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "gammarl/cli/route.hpp"

namespace {

volatile sig_atomic_t g_stop_signal = 0;
extern "C" void on_early_signal(int signal) { g_stop_signal = signal; }

// An exception out of a library's start-up while it loads (std::bad_alloc from LibTorch's
// operator registration under a tight ulimit -v) would otherwise abort with "terminate
// called ...": one line and exit code 1 instead.
[[noreturn]] void on_startup_exception() {
  const char* what = "an unknown error";
  try {
    if (const auto e = std::current_exception()) std::rethrow_exception(e);
  } catch (const std::bad_alloc&) {
    what = "out of memory while its libraries started (the address-space limit, ulimit -v, is "
           "too tight for LibTorch; raise it)";
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  std::fprintf(stderr, "gammarl: failed: %s\n", what);
  std::_Exit(1);
}

std::string beside_executable(const char* name) {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = n > 0 ? std::string(exe, static_cast<size_t>(n)) : std::string(".");
  dir = dir.substr(0, dir.find_last_of('/') + 1);
  return dir + name;
}

using Entry = int (*)(int, char**, volatile sig_atomic_t*);

// The library's entry point, or null with the reason printed (when `quiet`: not printed).
Entry load(const std::string& path, const char* entry_name, bool quiet) {
  // RTLD_GLOBAL: Open MPI's plugins, loaded later, look for libmpi's symbols globally.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) {
    if (!quiet) std::fprintf(stderr, "gammarl: failed: cannot load the command line: %s\n", dlerror());
    return nullptr;
  }
  const auto entry = reinterpret_cast<Entry>(dlsym(library, entry_name));
  if (entry == nullptr && !quiet)
    std::fprintf(stderr, "gammarl: failed: '%s' has no %s: %s\n", path.c_str(), entry_name,
                 dlerror());
  return entry;
}

}  // namespace

int main(int argc, char** argv) {
  struct sigaction action {};
  action.sa_handler = on_early_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  const std::terminate_handler previous = std::set_terminate(on_startup_exception);

  const char* forced = std::getenv("GAMMARL_CLI_LIBRARY");
  const bool whole_only = forced != nullptr && *forced != '\0';
  if (!whole_only && gammarl::cli::runs_without_libtorch(argc, argv)) {
    // A missing or older lite library is not an error: the whole program answers instead.
    if (const Entry lite = load(beside_executable("libgammarl_cli_lite.so"),
                                "gammarl_cli_lite_main", /*quiet=*/true)) {
      std::set_terminate(previous);
      const int code = lite(argc, argv, &g_stop_signal);
      if (code >= 0) return code;
      std::set_terminate(on_startup_exception);
    }
  }
  const Entry entry =
      load(whole_only ? std::string(forced) : beside_executable("libgammarl_cli.so"),
           "gammarl_cli_main", /*quiet=*/false);
  if (entry == nullptr) return 1;
  std::set_terminate(previous);
  return entry(argc, argv, &g_stop_signal);
}
