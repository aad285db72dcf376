// `gammarl`, the executable: a few kilobytes that install the Ctrl-C / SIGTERM handler and
// then load the command line itself (libgammarl_cli.so, beside the executable), which brings
// LibTorch, MuJoCo, OpenBLAS and MPI. Mapping those ~70 libraries and LibTorch's own start-up
// take about half a second; a process linked to them directly dies of a signal in that time
// (exit -15 rather than 130). Here a signal is kept and handed to the command line, which
// honours it as it would any stop (a training checkpoints and exits 130).
//
// Nothing else lives here: the command line is cli/main.cpp's gammarl_cli_main. A copy of
// the executable elsewhere needs libgammarl_cli.so beside it (or GAMMARL_CLI_LIBRARY naming it).
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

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

std::string library_path() {
  if (const char* path = std::getenv("GAMMARL_CLI_LIBRARY"); path != nullptr && *path != '\0')
    return path;
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = n > 0 ? std::string(exe, static_cast<size_t>(n)) : std::string(".");
  dir = dir.substr(0, dir.find_last_of('/') + 1);
  return dir + "libgammarl_cli.so";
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

  const std::string path = library_path();
  // RTLD_GLOBAL: Open MPI's plugins, loaded later, look for libmpi's symbols globally.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) {
    std::fprintf(stderr, "gammarl: failed: cannot load the command line: %s\n", dlerror());
    return 1;
  }
  using Entry = int (*)(int, char**, volatile sig_atomic_t*);
  const auto entry = reinterpret_cast<Entry>(dlsym(library, "gammarl_cli_main"));
  if (entry == nullptr) {
    std::fprintf(stderr, "gammarl: failed: '%s' has no gammarl_cli_main: %s\n", path.c_str(),
                 dlerror());
    return 1;
  }
  std::set_terminate(previous);
  return entry(argc, argv, &g_stop_signal);
}
