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

// Adam's state by parameter position, not by LibTorch's key (the parameter's heap address,
// which makes two identical runs write different optimizer files): the same run writes the
// same bytes. The learning rate is not saved: the learners set it before every step.
inline void save_adam(torch::optim::Adam& optimizer, torch::serialize::OutputArchive& archive) {
  int64_t index = 0;
  for (auto& group : optimizer.param_groups())
    for (auto& p : group.params()) {
      const auto it = optimizer.state().find(c10::guts::to_string(p.unsafeGetTensorImpl()));
      const bool has = it != optimizer.state().end();
      archive.write(fmt::format("has{}", index), torch::tensor(static_cast<int64_t>(has)));
      if (has) {
        const auto& s = static_cast<const torch::optim::AdamParamState&>(*it->second);
        archive.write(fmt::format("step{}", index), torch::tensor(s.step()));
        archive.write(fmt::format("exp_avg{}", index), s.exp_avg());
        archive.write(fmt::format("exp_avg_sq{}", index), s.exp_avg_sq());
        if (s.max_exp_avg_sq().defined())
          archive.write(fmt::format("max_exp_avg_sq{}", index), s.max_exp_avg_sq());
      }
      ++index;
    }
  archive.write("parameters", torch::tensor(index));
}

inline void load_adam(torch::optim::Adam& optimizer, torch::serialize::InputArchive& archive) {
  torch::Tensor count;
  archive.read("parameters", count);
  int64_t index = 0;
  for (auto& group : optimizer.param_groups())
    for (auto& p : group.params()) {
      torch::Tensor has;
      archive.read(fmt::format("has{}", index), has);
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      optimizer.state().erase(key);
      if (has.item<int64_t>() != 0) {
        auto s = std::make_unique<torch::optim::AdamParamState>();
        torch::Tensor step, exp_avg, exp_avg_sq, max_exp_avg_sq;
        archive.read(fmt::format("step{}", index), step);
        archive.read(fmt::format("exp_avg{}", index), exp_avg);
        archive.read(fmt::format("exp_avg_sq{}", index), exp_avg_sq);
        if (archive.try_read(fmt::format("max_exp_avg_sq{}", index), max_exp_avg_sq))
          s->max_exp_avg_sq(max_exp_avg_sq);
        s->step(step.item<int64_t>());
        s->exp_avg(exp_avg);
        s->exp_avg_sq(exp_avg_sq);
        optimizer.state()[key] = std::move(s);
      }
      ++index;
    }
  if (count.item<int64_t>() != index)
    throw std::runtime_error(fmt::format(
        "the optimizer state has {} parameters, the network {}", count.item<int64_t>(), index));
}

inline void save_adam(torch::optim::Adam& optimizer, const std::string& path) {
  torch::serialize::OutputArchive archive;
  save_adam(optimizer, archive);
  save_archive(path, [&](std::ostream& out) { archive.save_to(out); });
}

inline void load_adam(torch::optim::Adam& optimizer, const std::string& path) {
  load_archive(path, [&](std::istream& in) {
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    torch::Tensor count;
    if (archive.try_read("parameters", count)) {
      load_adam(optimizer, archive);
    } else {  // written before gammarl kept Adam's state by position: LibTorch's own format
      in.clear();
      in.seekg(0);
      torch::load(optimizer, in);
    }
  });
}

}  // namespace gammarl::nn
