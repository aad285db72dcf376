#pragma once
// Errors a user can fix: a bad option, an unknown name, a malformed file. The message names
// the field, the bad value and what is allowed; the CLI prints it on one line, exit code 2.
#include <stdexcept>
#include <string>
#include <utility>

namespace gammarl {

class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& message) : std::invalid_argument(message) {}
};

// A UsageError about one field of a config ("ppo.num_envs", or an environment option's key):
// whoever read the config prefixes where that value came from (the file, or the --set that
// gave it), which the validator that found the problem does not know.
class FieldError : public UsageError {
 public:
  FieldError(std::string field, const std::string& message)
      : UsageError(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Training produced a non-finite number (a loss, a return, a measured advantage): the run
// stops before writing a checkpoint of the broken state; the CLI exits with code 3.
class DivergedError : public std::runtime_error {
 public:
  explicit DivergedError(const std::string& message) : std::runtime_error(message) {}
};

// The command line's exit codes (docs/cli.md), one place for every command and the sweep
// runner that reads its trainings' codes.
namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int failure = 1;       // a runtime failure: a full disk, a damaged checkpoint
inline constexpr int usage = 2;         // a bad name, option, value or file
inline constexpr int diverged = 3;      // a non-finite loss or return
inline constexpr int interrupted = 130; // Ctrl-C or SIGTERM, after a clean stop
}  // namespace exit_code

}  // namespace gammarl
