#include "gammarl/core/plugin.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl {
namespace {

void add_to_global(void* /*host*/, EnvSpec* spec) { EnvRegistry::global().add(std::move(*spec)); }

std::string layout_text(const PluginLayout& l) {
  return fmt::format("ABI {} (sizes: Env {}, Space {}, EnvSpec {}, Options {}, string {})", l.abi,
                     l.env, l.space, l.spec, l.options, l.string);
}

}  // namespace

void load_plugin(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  std::error_code ec;
  const std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (loaded.count(key)) return;
  if (!std::filesystem::is_regular_file(path, ec))
    throw UsageError(fmt::format("plug-in '{}' does not exist (--plugin or GAMMARL_PLUGINS names "
                                 "a shared library built with GAMMARL_PLUGIN)",
                                 path));
  // A path without a slash would be searched for in the library path: name the file itself.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw UsageError(fmt::format("plug-in '{}' cannot be loaded: {}", path, dlerror()));
  using LayoutFunction = PluginLayout (*)();
  using RegisterFunction = void (*)(PluginRegistrar&);
  const auto layout = reinterpret_cast<LayoutFunction>(dlsym(handle, "gammarl_plugin_layout"));
  const auto entry = reinterpret_cast<RegisterFunction>(dlsym(handle, "gammarl_plugin_register"));
  if (!layout || !entry)
    throw UsageError(fmt::format(
        "'{}' is not a gammarl plug-in: it does not define gammarl_plugin_layout and "
        "gammarl_plugin_register (write its entry point with GAMMARL_PLUGIN, "
        "gammarl/core/plugin.hpp)",
        path));
  const PluginLayout theirs = layout(), ours{};
  if (theirs.abi != ours.abi || theirs.env != ours.env || theirs.space != ours.space ||
      theirs.spec != ours.spec || theirs.options != ours.options || theirs.string != ours.string)
    throw UsageError(fmt::format(
        "plug-in '{}' was built for {}, but this gammarl has {}: rebuild it against this "
        "gammarl's installed headers",
        path, layout_text(theirs), layout_text(ours)));
  PluginRegistrar registrar(nullptr, &add_to_global);
  try {
    entry(registrar);
  } catch (const std::invalid_argument& e) {  // a name taken, an empty factory
    throw UsageError(fmt::format("plug-in '{}': {}", path, e.what()));
  }
  loaded.insert(key);
}

}  // namespace gammarl
