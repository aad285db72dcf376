#pragma once
// The subcommands of `gammarl`. Each adds itself to the parent app and returns the function
// that runs it once the command line is parsed.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <functional>
#include <string>

#include "gammarl/cli/command_list.hpp"

namespace gammarl::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// A seed: a whole number in [0, 2^64). CLI11 alone would wrap -1 to 18446744073709551615.
inline CLI::Validator seed_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end)
          return "seed '" + text + "' is invalid: expected a whole number from 0 to 2^64 - 1";
        return "";
      },
      "SEED");
}

Command add_envs_command(CLI::App& parent);
Command add_play_command(CLI::App& parent);
Command add_train_command(CLI::App& parent);
Command add_eval_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_report_command(CLI::App& parent);
Command add_pbt_command(CLI::App& parent);
Command add_export_command(CLI::App& parent);

}  // namespace gammarl::cli
