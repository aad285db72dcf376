#pragma once
// Which command-line library a command line needs (cli/launcher.cpp): the lite one
// (cli/lite_main.cpp: --help, --version, `envs`; no LibTorch, so it starts in milliseconds)
// or the whole program (cli/main.cpp). Header-only and free of dependencies: the launcher
// links nothing.
#include <string_view>

#include "gammarl/cli/command_list.hpp"

namespace gammarl::cli {

// The command a command line names: its first argument that is neither an option nor
// --plugin's value ("" if none: --help, --version, or a missing command).
inline std::string_view command_named(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--plugin") {
      ++i;
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    return a;
  }
  return "";
}

// True when the lite library answers this command line exactly as the whole program would.
// An unknown command goes to the whole program, whose parser names it.
inline bool runs_without_libtorch(int argc, char** argv) {
  const std::string_view name = command_named(argc, argv);
  if (name.empty()) return true;
  for (const CommandInfo& c : kCommands)
    if (c.name == name) return c.lite;
  return false;
}

}  // namespace gammarl::cli
