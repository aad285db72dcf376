// gammarl's Python extension `gammarl._gammarl` (pybind11): the environments, the vector env,
// the discount schedules, GAE, training runs and trained policies. The pure-Python layer in
// python/gammarl/ gives them Gymnasium's API (docs/python.md); this file only converts.
//
// Errors keep gammarl's one-line messages: a UsageError (a bad name, option or value)
// becomes ValueError, any other failure RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/gae.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/core/fields.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/envs/tetris/render.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"
#include "gammarl/train/policy.hpp"
#include "gammarl/train/resources.hpp"
#include "gammarl/train/run_config.hpp"
#include "gammarl/train/trainer.hpp"
#include "python_env.hpp"

namespace py = pybind11;
using namespace gammarl;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

py::dict space_dict(const Space& s) {
  py::dict d;
  d["kind"] = s.is_discrete() ? "discrete" : "box";
  d["shape"] = s.shape();
  if (s.is_discrete()) {
    d["n"] = s.n();
  } else {
    d["low"] = std::vector<float>(s.low().begin(), s.low().end());
    d["high"] = std::vector<float>(s.high().begin(), s.high().end());
  }
  return d;
}

// A copy of `values` as an array of `shape` (the caller's to keep).
py::array_t<float> array_of(std::span<const float> values, std::vector<int64_t> shape) {
  py::array_t<float> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

std::vector<int64_t> with_batch(int64_t n, const std::vector<int64_t>& shape) {
  std::vector<int64_t> out{n};
  out.insert(out.end(), shape.begin(), shape.end());
  return out;
}

py::object goal_dict(const std::optional<GoalSpec>& g) {
  if (!g) return py::none();
  py::dict d;
  d["dim"] = g->dim;
  d["achieved"] = g->achieved;
  d["desired"] = g->desired;
  d["difference"] = g->difference;
  d["tolerance"] = g->tolerance;
  return d;
}

// A space from the Python layer's description ({"kind": "discrete", "n": N} or {"kind":
// "box", "shape": [...], "low": [...], "high": [...]}, flat bounds).
Space space_of(const py::dict& d) {
  const auto kind = d["kind"].cast<std::string>();
  if (kind == "discrete") return Space::discrete(d["n"].cast<int64_t>());
  return Space::box(d["shape"].cast<std::vector<int64_t>>(), d["low"].cast<std::vector<float>>(),
                    d["high"].cast<std::vector<float>>());
}

class PyEnv {
 public:
  PyEnv(const std::string& name, const Options& options)
      : env_(make_env(name, options)), name_(name) {
    obs_.assign(static_cast<size_t>(env_->observation_space().size()), 0.0f);
    const Space& a = env_->action_space();
    action_.assign(static_cast<size_t>(a.is_discrete() ? 1 : a.size()), 0.0f);
    metrics_.assign(env_->metric_names().size(), 0.0);
  }
  py::array_t<float> reset(std::optional<uint64_t> seed) {
    env_->reset(seed, obs_);
    if (seed) goal_rng_.reseed(*seed ^ 0x60a1ULL);
    return observation();
  }
  py::tuple step_discrete(int64_t action) {
    if (!env_->action_space().contains(action))
      throw UsageError(fmt::format("action {} is not in {}", action,
                                   env_->action_space().to_string()));
    return result(env_->step(Action::discrete(action), obs_));
  }
  py::tuple step_continuous(const FloatArray& action) {
    const Space& a = env_->action_space();
    if (action.size() != a.size())
      throw UsageError(fmt::format("action has {} values, {} expects {}", action.size(),
                                   a.to_string(), a.size()));
    std::copy_n(action.data(), a.size(), action_.begin());
    return result(env_->step(Action::continuous(action_), obs_));
  }
  std::vector<double> metrics() {
    env_->write_metrics(metrics_);
    return metrics_;
  }
  // Gymnasium's "rgb_array": (height, width, 3) uint8; None where the environment has none.
  py::object render_rgb() const {
    const Image image = env_->render_rgb();
    if (image.width == 0) return py::none();
    py::array_t<uint8_t> out({image.height, image.width, 3});
    std::copy(image.pixels.begin(), image.pixels.end(), out.mutable_data());
    return out;
  }
  std::string render() const {
    const auto* tetris = dynamic_cast<const tetris::TetrisEnv*>(env_.get());
    if (!tetris)
      throw UsageError(fmt::format("{} has no text rendering (tetris has)", name_));
    return tetris::render_game(tetris->game(), tetris::RenderStyle{false, true});
  }
  // The reward (and success, termination) of one transition for a goal; a success reward
  // drawn from several is drawn from this object's own stream (reseeded by reset(seed)).
  py::tuple compute_reward(const FloatArray& before, const FloatArray& achieved,
                           const FloatArray& desired, bool failure) {
    const auto spec = env_->goal_spec();
    if (!spec) throw UsageError(fmt::format("{} is not goal-conditioned", name_));
    for (const FloatArray* a : {&before, &achieved, &desired})
      if (a->size() != spec->dim)
        throw UsageError(fmt::format("a goal of {} has {} values, not {}", name_, a->size(),
                                     spec->dim));
    const GoalReward r = spec->compute_reward(
        std::span(before.data(), static_cast<size_t>(spec->dim)),
        std::span(achieved.data(), static_cast<size_t>(spec->dim)),
        std::span(desired.data(), static_cast<size_t>(spec->dim)), failure, goal_rng_);
    return py::make_tuple(r.reward, r.success, r.terminated);
  }
  const Env& env() const { return *env_; }

 private:
  py::array_t<float> observation() const {
    return array_of(obs_, env_->observation_space().shape());
  }
  py::tuple result(const StepResult& r) {
    return py::make_tuple(observation(), r.reward, r.terminated, r.truncated, r.failure);
  }
  std::unique_ptr<Env> env_;
  std::string name_;
  std::vector<float> obs_, action_;
  std::vector<double> metrics_;
  Rng goal_rng_{0x60a1ULL};
};

// The factory of a VectorEnv of num_envs `name` environments on `threads` threads, once
// they are checked as the command line checks a run (train/resources): the thread count,
// and num_envs against the memory available, sized by what one environment takes (building
// it also reports a bad name or option). So a size the machine cannot hold is refused
// before a second environment is built.
VectorEnv::Factory checked_factory(const std::string& name, const Options& options,
                                   int64_t num_envs, int64_t threads) {
  train::check_threads("threads", threads);
  const int64_t resident_before = train::resident_bytes();
  int64_t per_env = 0;
  {
    const auto probe = make_env(name, options);
    per_env = train::env_bytes_since(resident_before);
  }
  train::check_env_memory("num_envs", num_envs, per_env, name);
  return [name, options](int64_t) { return make_env(name, options); };
}

class PyVectorEnv {
 public:
  PyVectorEnv(const std::string& name, const Options& options, int64_t num_envs, int64_t threads)
      : envs_(checked_factory(name, options, num_envs, threads), num_envs,
              static_cast<int>(threads)) {}
  py::array_t<float> reset(uint64_t seed) {
    envs_.reset(seed);
    return observations();
  }
  py::tuple step(py::array actions) {
    // The GIL is released while the environments step: a second Python thread must not step
    // the same VectorEnv meanwhile.
    std::unique_lock<std::mutex> lock(stepping_, std::try_to_lock);
    if (!lock.owns_lock())
      throw std::runtime_error("VectorEnv.step: another thread is stepping this VectorEnv");
    const Space& a = envs_.action_space();
    const int64_t n = envs_.num_envs();
    if (a.is_discrete()) {
      const auto idx = py::array_t<int64_t, py::array::c_style | py::array::forcecast>(actions);
      if (idx.size() != n)
        throw UsageError(fmt::format("{} actions for {} environments", idx.size(), n));
      for (int64_t i = 0; i < n; ++i)
        if (!a.contains(idx.data()[i]))
          throw UsageError(fmt::format("action {} of environment {} is not in {}",
                                       idx.data()[i], i, a.to_string()));
      {
        py::gil_scoped_release release;
        envs_.step(std::span<const int64_t>(idx.data(), static_cast<size_t>(n)));
      }
    } else {
      const FloatArray values(actions);
      if (values.size() != n * a.size())
        throw UsageError(fmt::format("{} action values for {} environments x {}", values.size(),
                                     n, a.size()));
      py::gil_scoped_release release;
      envs_.step(std::span<const float>(values.data(), static_cast<size_t>(values.size())));
    }
    py::array_t<float> rewards(n);
    py::array_t<bool> terminated(n), truncated(n), failures(n);
    for (int64_t i = 0; i < n; ++i) {
      rewards.mutable_data()[i] = envs_.rewards()[i];
      terminated.mutable_data()[i] = envs_.terminated()[i] != 0;
      truncated.mutable_data()[i] = envs_.truncated()[i] != 0;
      failures.mutable_data()[i] = envs_.failures()[i] != 0;
    }
    py::list episodes;
    for (const EpisodeRecord& e : envs_.finished_episodes()) {
      py::dict d;
      d["env"] = e.env_index;
      d["return"] = e.episode_return;
      d["length"] = e.length;
      d["terminated"] = e.terminated;
      for (size_t k = 0; k < e.metrics.size(); ++k) d[py::str(envs_.metric_names()[k])] = e.metrics[k];
      episodes.append(d);
    }
    const std::vector<int64_t> shape = with_batch(n, envs_.observation_space().shape());
    return py::make_tuple(observations(), rewards, terminated, truncated, failures,
                          array_of(envs_.final_observations(), shape), episodes);
  }
  const VectorEnv& envs() const { return envs_; }

 private:
  py::array_t<float> observations() const {
    return array_of(envs_.observations(), with_batch(envs_.num_envs(), envs_.observation_space().shape()));
  }
  VectorEnv envs_;
  std::mutex stepping_;
};

// A keyword's value as T, or a UsageError naming the field and what it needs.
template <typename T>
T keyword_value(const std::string& key, const py::handle& value, const char* expected) {
  const bool is_bool = py::isinstance<py::bool_>(value);
  if constexpr (std::is_same_v<T, bool>) {
    if (is_bool) return value.cast<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!is_bool && py::isinstance<py::int_>(value)) return value.cast<T>();
  } else {
    if (!is_bool && (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)))
      return value.cast<T>();
  }
  throw UsageError(fmt::format("discount.{} = {} is invalid: expected {}", key,
                               py::repr(value).cast<std::string>(), expected));
}

// The keywords of gammarl.discount.make(), read through the one list of [discount] fields
// (discount::visit_fields): a field added there is a keyword here too.
class KeywordReader final : public FieldVisitor {
 public:
  explicit KeywordReader(const py::dict& kw) : kw_(kw) {}
  void section(const std::string&, const std::string&) override {}
  void field(const std::string& k, int64_t& v, const std::string&, const Allowed&) override {
    read(k, v, "an integer");
  }
  void field(const std::string& k, uint64_t& v, const std::string&, const Allowed&) override {
    read(k, v, "an integer");
  }
  void field(const std::string& k, double& v, const std::string&, const Allowed&) override {
    read(k, v, "a number");
  }
  void field(const std::string& k, bool& v, const std::string&, const Allowed&) override {
    read(k, v, "True or False");
  }
  void field(const std::string& k, std::string& v, const std::string&, const Allowed&) override {
    read(k, v, "a string");
  }
  void field(const std::string& k, std::vector<int64_t>&, const std::string&,
             const Allowed&) override {
    if (kw_.contains(k)) throw UsageError(fmt::format("discount.{}: lists are not keywords", k));
  }
  // A keyword that names no field.
  void check_unknown(const std::vector<std::string>& known) const {
    for (const auto& [key, item] : kw_) {
      const std::string k = py::str(key);
      if (std::find(known.begin(), known.end(), k) == known.end())
        throw UsageError(fmt::format("discount.make: unknown field '{}'; known: {}", k,
                                     fmt::join(known, ", ")));
    }
  }

 private:
  template <typename T>
  void read(const std::string& key, T& value, const char* expected) {
    if (kw_.contains(key)) value = keyword_value<T>(key, kw_[py::str(key)], expected);
  }
  const py::dict& kw_;
};

discount::DiscountConfig discount_config(const py::dict& kw) {
  discount::DiscountConfig c, names_of = c;
  FieldNames names;
  discount::visit_fields(names_of, names);
  KeywordReader reader(kw);
  reader.check_unknown(names.names());
  discount::visit_fields(c, reader);
  return c;
}

py::dict summary_dict(const train::TrainSummary& s) {
  py::dict d;
  d["updates"] = s.updates;
  d["env_steps"] = s.env_steps;
  d["episodes"] = s.episodes;
  d["finished"] = s.finished;
  d["schedule"] = s.schedule;
  d["gamma"] = s.gamma;
  d["frozen"] = s.frozen;
  d["frozen_at_update"] = s.frozen_at_update;
  return d;
}

}  // namespace

PYBIND11_MODULE(_gammarl, m) {
  m.doc() = "gammarl's C++ core; use the gammarl package (docs/python.md)";
  static py::exception<UsageError> usage(m, "UsageError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const UsageError& e) {
      usage(e.what());
    }
  });

  m.def("env_names", [] { return EnvRegistry::global().names(); });
  m.def("env_description", [](const std::string& name) {
    const auto spec = EnvRegistry::global().find(name);
    return spec ? spec->description : std::string();
  });

  py::class_<PyEnv>(m, "Env")
      .def(py::init<const std::string&, const Options&>())
      .def("reset", &PyEnv::reset, py::arg("seed") = py::none())
      .def("step_discrete", &PyEnv::step_discrete)
      .def("step_continuous", &PyEnv::step_continuous)
      .def("metrics", &PyEnv::metrics)
      .def("render", &PyEnv::render)
      .def("render_rgb", &PyEnv::render_rgb)
      .def("compute_reward", &PyEnv::compute_reward)
      .def_property_readonly("observation_space", [](const PyEnv& e) { return space_dict(e.env().observation_space()); })
      .def_property_readonly("action_space", [](const PyEnv& e) { return space_dict(e.env().action_space()); })
      .def_property_readonly("metric_names", [](const PyEnv& e) { return e.env().metric_names(); })
      .def_property_readonly("max_episode_steps", [](const PyEnv& e) { return e.env().max_episode_steps(); })
      .def_property_readonly("episode_return", [](const PyEnv& e) { return e.env().episode_return(); })
      .def_property_readonly("episode_steps", [](const PyEnv& e) { return e.env().episode_steps(); })
      .def_property_readonly("goal", [](const PyEnv& e) { return goal_dict(e.env().goal_spec()); });

  py::class_<PyVectorEnv>(m, "VectorEnv")
      .def(py::init<const std::string&, const Options&, int64_t, int64_t>())
      .def("reset", &PyVectorEnv::reset)
      .def("step", &PyVectorEnv::step)
      .def_property_readonly("num_envs", [](const PyVectorEnv& v) { return v.envs().num_envs(); })
      .def_property_readonly("observation_space", [](const PyVectorEnv& v) { return space_dict(v.envs().observation_space()); })
      .def_property_readonly("action_space", [](const PyVectorEnv& v) { return space_dict(v.envs().action_space()); })
      .def_property_readonly("metric_names", [](const PyVectorEnv& v) { return v.envs().metric_names(); });

  // The Python name stays Schedule (docs/python.md); the C++ object is a discount::Controller.
  // gammas: the agent critic's value heads; probe_gammas: the probe critics' discounts.
  using discount::Controller;
  py::class_<Controller>(m, "Schedule")
      .def(py::init([](const py::dict& kw) { return discount::make_controller(discount_config(kw)); }))
      .def_property_readonly("kind", &Controller::kind)
      .def_property_readonly("gamma", &Controller::gamma)
      .def_property_readonly("measured", &Controller::measured)
      .def_property_readonly("gammas", [](const Controller& c) {
        return c.critics() == discount::Critics::agent_heads ? c.measured()
                                                              : std::vector<double>{c.gamma()};
      })
      .def_property_readonly("probe_gammas", [](const Controller& c) {
        return c.critics() == discount::Critics::probes ? c.measured() : std::vector<double>{};
      })
      .def_property_readonly("frozen", &Controller::frozen)
      .def_property_readonly("learning_rate_scale", &Controller::learning_rate_scale)
      .def("log_values", [](const Controller& s) {
        py::dict d;
        for (const auto& [k, v] : s.log_values()) d[py::str(k)] = v;
        return d;
      })
      .def("observe", [](Controller& s, int64_t env_steps, double lo, double hi, double td,
                         std::optional<FloatArray> samples_lo, std::optional<FloatArray> samples_hi) {
             std::vector<double> gammas = s.measured();
             if (gammas.empty()) gammas = {s.gamma(), s.gamma()};
             discount::Measurement u = discount::Measurement::of(env_steps, gammas, {lo, hi}, td);
             if (samples_lo && samples_hi) {
               if (samples_lo->size() != samples_hi->size())
                 throw UsageError("observe: the per-sample advantages differ in length");
               u.moments.add(std::span(samples_lo->data(), static_cast<size_t>(samples_lo->size())),
                             std::span(samples_hi->data(), static_cast<size_t>(samples_hi->size())));
             }
             s.observe(u);
           })
      .def("state", &Controller::state)
      .def("load_state", [](Controller& s, const std::map<std::string, double>& state) {
        for (const auto& [key, value] : s.state())
          if (!state.contains(key))
            throw UsageError(fmt::format("load_state: the state has no '{}' (the {} schedule's "
                                         "state has {} keys: take it from state())",
                                         key, s.kind(), s.state().size()));
        s.load_state(state);
      });

  m.def("compute_gae", [](const FloatArray& rewards, const FloatArray& values,
                          const FloatArray& next_values,
                          const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& terminated,
                          const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& ended,
                          double gamma, double lam) {
    if (rewards.ndim() != 2) throw UsageError("compute_gae: rewards must be (T, N)");
    const int64_t T = rewards.shape(0), N = rewards.shape(1), B = T * N;
    for (const py::array* a : {static_cast<const py::array*>(&values), static_cast<const py::array*>(&next_values),
                               static_cast<const py::array*>(&terminated), static_cast<const py::array*>(&ended)})
      if (a->ndim() != 2 || a->shape(0) != T || a->shape(1) != N)
        throw UsageError(fmt::format("compute_gae: values, next_values, terminated and ended must "
                                     "be ({}, {}) like rewards", T, N));
    py::array_t<float> advantages({T, N}), returns({T, N});
    auto span_f = [&](const FloatArray& a) { return std::span<const float>(a.data(), static_cast<size_t>(B)); };
    auto span_u = [&](const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& a) {
      return std::span<const uint8_t>(a.data(), static_cast<size_t>(B));
    };
    const ppo::GaeInput in{T, N, span_f(rewards), span_f(values), span_f(next_values), span_u(terminated), span_u(ended)};
    const double td = ppo::compute_gae(in, gamma, lam,
                                       std::span<float>(advantages.mutable_data(), static_cast<size_t>(B)),
                                       std::span<float>(returns.mutable_data(), static_cast<size_t>(B)));
    return py::make_tuple(advantages, returns, td);
  });

  // config: a file, or "" for every default (a run whose environment comes from Python
  // can be configured by overrides alone).
  m.def("train", [](const std::string& config, const std::vector<std::string>& overrides,
                    const std::string& out, bool resume, bool progress,
                    int64_t stop_after_updates) {
    train::TrainOptions options;
    options.run_dir = out;
    options.progress = progress;
    options.stop_after_updates = stop_after_updates;
    train::TrainSummary summary;
    if (resume) {
      py::gil_scoped_release release;
      summary = train::resume(out, options);
    } else {
      const train::RunConfig c = config.empty()
                                     ? train::parse_run_config("", "the defaults", overrides, "override")
                                     : train::load_run_config(config, overrides, "override");
      py::gil_scoped_release release;
      summary = train::train(c, options);
    }
    return summary_dict(summary);
  });

  m.def("register_python_env", [](const std::string& name, const std::string& description,
                                  py::object factory, const py::dict& observation_space,
                                  const py::dict& action_space, int64_t max_episode_steps) {
    python::PythonEnvSpec spec;
    spec.name = name;
    spec.description = description;
    spec.factory = std::move(factory);
    spec.observation_space = space_of(observation_space);
    spec.action_space = space_of(action_space);
    spec.max_episode_steps = max_episode_steps;
    python::register_python_env(std::move(spec));
  });

  // gammarl's generator (core/rng.hpp: xoshiro256** seeded by splitmix64), for environments
  // written in Python that must draw what the C++ ones draw.
  py::class_<Rng>(m, "Rng")
      .def(py::init<uint64_t>(), py::arg("seed") = 0)
      .def("reseed", &Rng::reseed)
      .def("next_u64", &Rng::next_u64)
      .def("uniform", py::overload_cast<>(&Rng::uniform))
      .def("uniform", py::overload_cast<double, double>(&Rng::uniform), py::arg("low"), py::arg("high"))
      .def("uniform_int", &Rng::uniform_int)
      .def("normal", &Rng::normal)
      // pickle and copy.deepcopy keep the stream (a spare normal is dropped, as in checkpoints).
      .def(py::pickle(
          [](const Rng& r) {
            const auto& s = r.state();
            return py::make_tuple(s[0], s[1], s[2], s[3]);
          },
          [](const py::tuple& t) {
            Rng r(0);
            r.set_state({t[0].cast<uint64_t>(), t[1].cast<uint64_t>(), t[2].cast<uint64_t>(),
                         t[3].cast<uint64_t>()});
            return r;
          }));

  py::class_<train::TrainedPolicy>(m, "TrainedPolicy")
      .def(py::init<const std::string&, uint64_t>(), py::arg("run_dir"), py::arg("seed") = 0)
      .def_property_readonly("checkpoint", &train::TrainedPolicy::checkpoint)
      .def_property_readonly("observation_size", &train::TrainedPolicy::observation_size)
      .def_property_readonly("discrete", &train::TrainedPolicy::discrete)
      .def_property_readonly("action_size", &train::TrainedPolicy::action_size)
      .def_property_readonly("gamma", &train::TrainedPolicy::gamma)
      // count observations (flattened, count x observation_size): (actions, values,
      // log_probs), the last two None unless asked for.
      .def("act_batch", [](train::TrainedPolicy& p, const FloatArray& obs, int64_t count,
                           bool greedy, bool details) {
        py::array_t<int64_t> discrete(p.discrete() ? count : 0);
        py::array_t<float> continuous(std::vector<int64_t>{p.discrete() ? 0 : count, p.action_size()});
        py::array_t<float> values(details ? count : 0), log_probs(details ? count : 0);
        p.act(std::span(obs.data(), static_cast<size_t>(obs.size())), count, greedy,
              std::span(discrete.mutable_data(), static_cast<size_t>(discrete.size())),
              std::span(continuous.mutable_data(), static_cast<size_t>(continuous.size())),
              std::span(values.mutable_data(), static_cast<size_t>(values.size())),
              std::span(log_probs.mutable_data(), static_cast<size_t>(log_probs.size())));
        py::object actions = p.discrete() ? py::object(discrete) : py::object(continuous);
        if (!details) return py::make_tuple(actions, py::none(), py::none());
        return py::make_tuple(actions, values, log_probs);
      });
}
