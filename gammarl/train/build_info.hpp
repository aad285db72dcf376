#pragma once
// What a result can be traced to: gammarl's version and commit, and the versions of what
// decides the numbers (LibTorch, MuJoCo, OpenBLAS and the kernel it picked on this CPU, the
// compiler, the build type). `gammarl --version` prints it; every run's summary.toml
// records it in its [build] table.
#include <string>
#include <utility>
#include <vector>

namespace gammarl {

// `git describe --always --dirty --tags` of the source tree at build time (cmake/GitDescribe.cmake).
const char* git_describe();

namespace train {

// (name, value) pairs in a fixed order: version, git, libtorch, mujoco, openblas,
// openblas_kernel, compiler, build_type.
std::vector<std::pair<std::string, std::string>> build_info();

// For --version: "gammarl 0.1.0 (git ...)" and one line per item.
std::string build_info_text();

// The [build] table of summary.toml.
std::string build_info_toml();

}  // namespace train
}  // namespace gammarl
