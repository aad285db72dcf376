#include "gammarl/core/build_info.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "gammarl/core/toml_parse.hpp"
#include "gammarl/dist/collective.hpp"

#ifndef GAMMARL_VERSION
#error "GAMMARL_VERSION must be the project's version"
#endif
#ifndef GAMMARL_BUILD_TYPE
#error "GAMMARL_BUILD_TYPE must be CMake's build type"
#endif
#ifndef GAMMARL_LIBTORCH_VERSION
#error "GAMMARL_LIBTORCH_VERSION must be the version of the LibTorch found"
#endif

namespace gammarl {
namespace {

// An OpenBLAS function: from the process when it has loaded a BLAS (LibTorch's), else from
// libblas.so.3 opened here (the library LibTorch would load; kept loaded, it is small).
void* openblas_symbol(const char* name) {
  if (void* symbol = dlsym(RTLD_DEFAULT, name)) return symbol;
  static void* const blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_LOCAL);
  return blas ? dlsym(blas, name) : nullptr;
}

// "OpenBLAS 0.3.21 DYNAMIC_ARCH NO_AFFINITY Haswell MAX_THREADS=64": its version and build.
std::string openblas_config() {
  using Config = char* (*)();
  const auto config = reinterpret_cast<Config>(openblas_symbol("openblas_get_config"));
  const char* text = config ? config() : nullptr;
  return text ? text : "not loaded (another BLAS)";
}

std::string mujoco_version() {
  const int v = mj_version();  // e.g. 222 for 2.2.2
  return fmt::format("{}.{}.{}", v / 100, v / 10 % 10, v % 10);
}

}  // namespace

std::string openblas_kernel() {
  using CoreName = char* (*)();
  const auto core_name = reinterpret_cast<CoreName>(openblas_symbol("openblas_get_corename"));
  const char* name = core_name ? core_name() : nullptr;
  return name ? name : "";
}

std::vector<std::pair<std::string, std::string>> build_info() {
  const std::string kernel = openblas_kernel();
  return {
      {"version", GAMMARL_VERSION},
      {"git", git_describe()},
      {"libtorch", GAMMARL_LIBTORCH_VERSION},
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

}  // namespace gammarl
