#include "python_env.hpp"

#include <pybind11/numpy.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "gammarl/core/env.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"

namespace py = pybind11;

namespace gammarl::python {
namespace {

// A Python object that C++ may copy and drop on any thread: the reference is released with
// the GIL held (a py::object must not be destroyed without it). One still held when the
// interpreter has shut down (the global registry is destroyed at exit, after Python) is
// left alone: there is no GIL to take and nothing left to free.
using SharedObject = std::shared_ptr<py::object>;

SharedObject share(py::object object) {
  return SharedObject(new py::object(std::move(object)), [](py::object* o) {
    if (!Py_IsInitialized()) return;
    py::gil_scoped_acquire gil;
    delete o;
  });
}

// Runs `call` with the GIL; a Python exception becomes a C++ one naming the environment and
// the call (the trainer reports it, and Python's train() raises it as RuntimeError).
template <typename F>
auto with_gil(const std::string& name, const char* what, F&& call) {
  py::gil_scoped_acquire gil;
  try {
    return call();
  } catch (py::error_already_set& e) {
    throw std::runtime_error(fmt::format("environment '{}': {} raised {}", name, what, e.what()));
  }
}

class PythonEnv final : public Env {
 public:
  PythonEnv(const PythonEnvSpec& spec, py::object env)
      : Env(spec.observation_space, spec.action_space, spec.max_episode_steps),
        name_(spec.name),
        env_(share(std::move(env))) {}

 protected:
  void seed_impl(uint64_t seed) override { pending_seed_ = seed; }

  void reset_impl(std::span<float> observation) override {
    with_gil(name_, "reset()", [&] {
      py::object seed = pending_seed_ ? py::object(py::int_(*pending_seed_)) : py::none();
      pending_seed_.reset();
      py::object result = env_->attr("reset")(py::arg("seed") = seed);
      // Gymnasium returns (obs, info); an object returning the observation alone is accepted.
      py::object obs = result;
      if (py::isinstance<py::tuple>(result) && py::len(result) == 2)
        obs = result.cast<py::tuple>()[0];
      copy_observation(obs, observation, "reset()");
      return 0;
    });
  }

  StepResult step_impl(const Action& action, std::span<float> observation) override {
    return with_gil(name_, "step()", [&] {
      py::object a;
      if (action_space().is_discrete()) {
        a = py::int_(action.index);
      } else {
        py::array_t<float> values(static_cast<py::ssize_t>(action.values.size()));
        std::copy(action.values.begin(), action.values.end(), values.mutable_data());
        a = std::move(values);
      }
      py::object result = env_->attr("step")(a);
      if (!py::isinstance<py::tuple>(result) || py::len(result) != 5)
        throw UsageError(fmt::format(
            "environment '{}': step() must return (obs, reward, terminated, truncated, info) "
            "(Gymnasium's API), not {}",
            name_, py::repr(result).cast<std::string>()));
      const auto t = result.cast<py::tuple>();
      copy_observation(t[0], observation, "step()");
      StepResult r;
      r.reward = t[1].cast<double>();
      r.terminated = t[2].cast<bool>();
      r.truncated = t[3].cast<bool>();
      if (py::isinstance<py::dict>(t[4])) {
        const auto info = t[4].cast<py::dict>();
        if (info.contains("failure")) r.failure = info["failure"].cast<bool>();
      }
      return r;
    });
  }

  // The object's own state through pickle, so that a run resumes exactly. An object that
  // cannot be pickled still trains; its checkpoints say so, and resuming one is refused.
  void save_impl(StateWriter& out) const override {
    with_gil(name_, "pickling", [&] {
      try {
        const py::bytes data = py::module_::import("pickle").attr("dumps")(*env_);
        out.write(uint8_t{1});
        out.write_string(data.cast<std::string>());
      } catch (py::error_already_set& e) {
        if (!warned_) {
          std::fprintf(stderr,
                       "gammarl: environment '%s' cannot be pickled (%s): its checkpoints hold "
                       "no state of it, and resuming them will be refused\n",
                       name_.c_str(), e.what());
          warned_ = true;
        }
        out.write(uint8_t{0});
      }
      return 0;
    });
  }

  void load_impl(StateReader& in) override {
    if (in.read<uint8_t>() == 0)
      throw UsageError(fmt::format(
          "environment '{}' could not be pickled when this checkpoint was written, so it "
          "holds no state of it: the run cannot resume (make the environment picklable)",
          name_));
    const std::string data = in.read_string();
    with_gil(name_, "unpickling", [&] {
      *env_ = py::module_::import("pickle").attr("loads")(py::bytes(data));
      return 0;
    });
  }

 private:
  void copy_observation(py::handle obs, std::span<float> out, const char* what) const {
    const auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obs);
    if (!array)
      throw UsageError(fmt::format("environment '{}': {} gave an observation that is not an "
                                   "array of numbers: {}",
                                   name_, what, py::repr(obs).cast<std::string>()));
    if (static_cast<size_t>(array.size()) != out.size())
      throw UsageError(fmt::format("environment '{}': {} gave an observation of {} values; its "
                                   "observation_space {} has {}",
                                   name_, what, array.size(), observation_space().to_string(),
                                   out.size()));
    std::copy_n(array.data(), out.size(), out.begin());
  }

  std::string name_;
  SharedObject env_;
  std::optional<uint64_t> pending_seed_;
  mutable bool warned_ = false;
};

}  // namespace

void register_python_env(PythonEnvSpec spec) {
  auto shared = std::make_shared<PythonEnvSpec>(spec);
  auto factory = share(std::move(shared->factory));
  shared->factory = py::object();
  const std::string name = spec.name;
  EnvSpec entry{name, spec.description, [shared, factory](const Options& options) {
                  if (!options.empty())
                    throw UsageError(fmt::format(
                        "{}: unknown option '{}'; an environment from Python takes no options "
                        "(give its factory the arguments instead)",
                        shared->name, options.begin()->first));
                  py::object env = with_gil(shared->name, "its factory", [&] {
                    return py::object((*factory)());
                  });
                  auto made = std::make_unique<PythonEnv>(*shared, std::move(env));
                  return std::unique_ptr<Env>(std::move(made));
                }};
  py::gil_scoped_release release;  // the registry's lock is never waited on with the GIL held
  EnvRegistry::global().add_or_replace(std::move(entry));
}

}  // namespace gammarl::python
