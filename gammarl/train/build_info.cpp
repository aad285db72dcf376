#include "gammarl/train/build_info.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <torch/version.h>

#include "gammarl/core/toml_parse.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/nn/blas.hpp"

#ifndef GAMMARL_VERSION
#error "GAMMARL_VERSION must be the project's version"
#endif
#ifndef GAMMARL_BUILD_TYPE
#error "GAMMARL_BUILD_TYPE must be CMake's build type"
#endif

namespace gammarl::train {
namespace {

// "OpenBLAS 0.3.21 DYNAMIC_ARCH NO_AFFINITY Haswell MAX_THREADS=64": its version and build.
std::string openblas_config() {
  using Config = char* (*)();
  const auto config = reinterpret_cast<Config>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  const char* text = config ? config() : nullptr;
  return text ? text : "not loaded (another BLAS)";
}

std::string mujoco_version() {
  const int v = mj_version();  // e.g. 222 for 2.2.2
  return fmt::format("{}.{}.{}", v / 100, v / 10 % 10, v % 10);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> build_info() {
  const std::string kernel = nn::openblas_kernel();
  return {
      {"version", GAMMARL_VERSION},
      {"git", git_describe()},
      {"libtorch", TORCH_VERSION},
      {"mujoco", mujoco_version()},
      {"openblas", openblas_config()},
      {"openblas_kernel", kernel.empty() ? "unknown" : kernel},
      {"mpi", dist::mpi_library()},
#ifdef __clang__
      {"compiler", fmt::format("clang {}", __clang_version__)},
#else
      {"compiler", fmt::format("g++ {}", __VERSION__)},
#endif
      {"build_type", GAMMARL_BUILD_TYPE},
  };
}

std::string build_info_text() {
  const auto items = build_info();
  std::string text = fmt::format("gammarl {} (git {})\n", items[0].second, items[1].second);
  for (size_t i = 2; i < items.size(); ++i)
    text += fmt::format("  {:<16} {}\n", items[i].first, items[i].second);
  return text;
}

std::string build_info_toml() {
  std::string text = "\n# the build that produced this run (gammarl --version)\n[build]\n";
  for (const auto& [name, value] : build_info())
    text += fmt::format("{} = {}\n", name, toml_string(value));
  return text;
}

}  // namespace gammarl::train
