#pragma once
// Child processes of the experiment drivers (a sweep's trainings, a population's members):
// started with their output appended to a log file, and told to stop (SIGTERM: a checkpoint,
// then exit) when the driver dies, even by kill -9 (cli/main.cpp reads kParentPidVariable and
// asks the kernel for PR_SET_PDEATHSIG).
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace gammarl::experiments {

// Starts args[0] with args, stdout and stderr appended to `log`. Throws naming the program
// when it cannot be started.
pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log);

// Runs args[0] (looked up in PATH) with args, its output to this process's, and waits: its
// exit code, or -1 when it could not start or died of a signal (the report's figures).
int run_and_wait(const std::vector<std::string>& args);

}  // namespace gammarl::experiments
