#pragma once
// Errors a user can fix: a bad option, an unknown name, a malformed file. The message names
// the field, the bad value and what is allowed; the CLI prints it on one line, exit code 2.
#include <stdexcept>
#include <string>

namespace gammarl {

class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& message) : std::invalid_argument(message) {}
};

// Training produced a non-finite number (a loss, a return, a measured advantage): the run
// stops before writing a checkpoint of the broken state; the CLI exits with code 3.
class DivergedError : public std::runtime_error {
 public:
  explicit DivergedError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace gammarl
