#pragma once
// What a result can be traced to: gammarl's version and commit, and the versions of what
// decides the numbers (LibTorch, MuJoCo, OpenBLAS and the kernel it picked on this CPU, MPI,
// the compiler, the build type). `gammarl --version` prints it; every run's summary.toml
// records it in its [build] table.
//
// Nothing here loads LibTorch (its version is the one built against), so `gammarl --version`
// starts in milliseconds; OpenBLAS is asked through libblas.so.3, the interface LibTorch
// loads, even where this process has not loaded it yet.
#include <string>
#include <utility>
#include <vector>

namespace gammarl {

// `git describe --always --dirty --tags` of the source tree at build time (cmake/GitDescribe.cmake).
const char* git_describe();

// (name, value) pairs in a fixed order: version, git, libtorch, mujoco, openblas,
// openblas_kernel, mpi, compiler, build_type.
std::vector<std::pair<std::string, std::string>> build_info();

// For --version: "gammarl 0.1.0 (git ...)" and one line per item.
std::string build_info_text();

// The [build] table of summary.toml.
std::string build_info_toml();

// OpenBLAS's name for the kernel set it runs ("Haswell", "SkylakeX", ...; OPENBLAS_CORETYPE
// overrides its own choice), or "" when libblas.so.3 is not OpenBLAS.
std::string openblas_kernel();

}  // namespace gammarl
