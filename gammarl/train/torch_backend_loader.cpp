// torch_backend(): the table linked in (gammarl::nn), or else loaded from libgammarl_torch.so
// beside the library this code is in (the command line's libgammarl_cli.so).
#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "gammarl/nn/runtime.hpp"
#include "gammarl/train/torch_backend.hpp"

// Weak: null unless the LibTorch half is linked into this program. gammarl::nn makes the
// linker take it from its archive (--undefined=gammarl_torch_backend).
extern "C" const gammarl::train::TorchBackend* gammarl_torch_backend() __attribute__((weak));

namespace gammarl::train {
namespace {

std::mutex mutex;
const TorchBackend* backend = nullptr;

// The folder of the shared object (or program) this function was linked into.
std::filesystem::path own_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_folder), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::error_code error;
  const auto path = std::filesystem::canonical(info.dli_fname, error);
  return error ? std::filesystem::path(info.dli_fname).parent_path() : path.parent_path();
}

const TorchBackend* load() {
  if (gammarl_torch_backend) return gammarl_torch_backend();
  // GAMMARL_TORCH_LIBRARY names another file (tests; an installation laid out differently).
  const char* named = std::getenv("GAMMARL_TORCH_LIBRARY");
  const std::string path = named != nullptr && *named != '\0'
                               ? std::string(named)
                               : (own_folder() / "libgammarl_torch.so").string();
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr)
    throw std::runtime_error(fmt::format(
        "PPO needs gammarl's LibTorch part, {}, which did not load: {} (reinstall gammarl, or "
        "link your program with gammarl::nn)",
        path, dlerror()));
  using Entry = const TorchBackend* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(library, "gammarl_torch_backend"));
  if (entry == nullptr)
    throw std::runtime_error(
        fmt::format("{} is not gammarl's LibTorch part: it has no gammarl_torch_backend", path));
  return entry();
}

}  // namespace

const TorchBackend& torch_backend() {
  std::lock_guard lock(mutex);
  if (backend == nullptr) {
    const TorchBackend* b = load();
    // LibTorch's pool takes the thread count the run configured, if it has been.
    nn::set_torch_threads_hook(b->set_threads);
    backend = b;
  }
  return *backend;
}

}  // namespace gammarl::train
