#pragma once
// Environment plug-ins: a shared library that registers environments when the command line
// loads it (`gammarl --plugin libmyenv.so train ...`, or GAMMARL_PLUGINS=a.so:b.so), so a
// user's environment trains, evaluates, plays and sweeps without rebuilding gammarl.
//
// A plug-in is built against the installed headers and libgammarl_core (find_package(gammarl),
// target gammarl::core) and defines its entry point with GAMMARL_PLUGIN:
//
//   #include "gammarl/core/plugin.hpp"
//   GAMMARL_PLUGIN(registrar) {
//     registrar.add({"my-env", "what it is", [](const gammarl::Options& o) {
//       return std::make_unique<MyEnv>(o);
//     }});
//   }
//
// The environments it makes are gammarl::Env objects used by the host, so a plug-in must be
// built with the same gammarl headers (kPluginAbi and the sizes below are checked on load)
// and the same compiler's C++ library.
#include <cstddef>
#include <string>

#include "gammarl/core/env.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl {

// Raised whenever Env, Space, EnvSpec or Options change their layout or meaning.
inline constexpr int kPluginAbi = 1;

// What a plug-in is handed: add() registers into the host's registry (the host's code does
// the adding, so a plug-in needs none of the registry's).
class PluginRegistrar {
 public:
  using AddFunction = void (*)(void* host, EnvSpec* spec);
  PluginRegistrar(void* host, AddFunction add) : host_(host), add_(add) {}
  void add(EnvSpec spec) { add_(host_, &spec); }

 private:
  void* host_;
  AddFunction add_;
};

// The layout a plug-in was compiled with, compared with the host's on load.
struct PluginLayout {
  int abi = kPluginAbi;
  size_t env = sizeof(Env);
  size_t space = sizeof(Space);
  size_t spec = sizeof(EnvSpec);
  size_t options = sizeof(Options);
  size_t string = sizeof(std::string);
};

// Loads a plug-in and registers its environments in EnvRegistry::global(). Throws
// UsageError for a file that cannot be loaded, one without GAMMARL_PLUGIN's entry points,
// one built for another layout, or an environment name already registered. Loading the same
// path twice does nothing the second time. Plug-ins stay loaded until the process ends.
void load_plugin(const std::string& path);

}  // namespace gammarl

#define GAMMARL_PLUGIN(registrar)                                                          \
  extern "C" __attribute__((visibility("default"))) gammarl::PluginLayout                  \
  gammarl_plugin_layout() {                                                                \
    return {};                                                                             \
  }                                                                                        \
  extern "C" __attribute__((visibility("default"))) void gammarl_plugin_register(          \
      gammarl::PluginRegistrar& registrar)
