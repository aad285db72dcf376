#pragma once
// LibTorch archives through gammarl's checked file I/O (core/files): an archive is built in
// memory and then written atomically, so a full disk is an IoError naming the file (LibTorch
// writing to the file itself aborts the process from a destructor); a load that LibTorch
// rejects is one line naming the file instead of LibTorch's 20-line stack trace.
#include <fmt/format.h>
#include <torch/torch.h>

#include <sstream>
#include <string>

#include "gammarl/core/files.hpp"

namespace gammarl::nn {

// The first line of a LibTorch error, without its backtrace.
inline std::string torch_message(const c10::Error& e) {
  std::string m = e.what_without_backtrace();
  return m.substr(0, m.find('\n'));
}

// `save(std::ostream&)` writes the archive; the bytes then go to `path`.
template <class Save>
void save_archive(const std::string& path, Save&& save) {
  std::ostringstream bytes;
  try {
    save(bytes);
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path, torch_message(e)));
  }
  write_file_atomically(path, bytes.str());
}

template <class Load>
void load_archive(const std::string& path, Load&& load) {
  const auto data = read_file(path);
  std::istringstream bytes(std::string(data.begin(), data.end()));
  try {
    load(bytes);
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("cannot read '{}': {}", path, torch_message(e)));
  }
}

template <class T>
void save_torch(const T& value, const std::string& path) {
  save_archive(path, [&](std::ostream& out) { torch::save(value, out); });
}

template <class T>
void load_torch(T& value, const std::string& path) {
  load_archive(path, [&](std::istream& in) { torch::load(value, in); });
}

}  // namespace gammarl::nn
