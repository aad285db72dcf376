#include "gammarl/experiments/sweep_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "gammarl/core/error.hpp"
#include "gammarl/core/toml_parse.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

const char* kStrategies =
    "fixed-G (0 < G < 1, e.g. fixed-0.99), progressive, adaptive, adaptive-shared, bandit, meta, pbt, "
    "frozen-control (with adaptive), or a name defined in a [strategy.NAME] table";
const char* kSeedSyntax =
    "expected seeds >= 0 and ranges LOW-HIGH (LOW <= HIGH) separated by commas, e.g. 1-10, "
    "1,3,5 or 1-4,8";

std::vector<std::string> string_list(const toml::table& table, const std::string& key,
                                     const std::string& where, bool required) {
  const toml::node* node = table.get(key);
  if (!node) {
    if (required) throw UsageError(fmt::format("{}: missing field '{}'", where, key));
    return {};
  }
  const toml::array* array = node->as_array();
  if (!array) throw UsageError(fmt::format("{}: '{}' must be a list of strings", where, key));
  std::vector<std::string> values;
  for (const auto& item : *array) {
    const auto v = item.value_exact<std::string>();
    if (!v) throw UsageError(fmt::format("{}: '{}' must be a list of strings", where, key));
    values.push_back(*v);
  }
  return values;
}

std::string required_string(const toml::table& table, const std::string& key,
                            const std::string& where) {
  const toml::node* node = table.get(key);
  if (!node) throw UsageError(fmt::format("{}: missing field '{}'", where, key));
  const auto v = node->value_exact<std::string>();
  if (!v || v->empty())
    throw UsageError(fmt::format("{}: '{}' must be a non-empty string", where, key));
  return *v;
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// A whole-string unsigned integer (no sign, no spaces), or nothing.
std::optional<uint64_t> whole_number(std::string_view text) {
  uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return {};
  return value;
}

// Frozen-control runs train at the gamma of the same seed's adaptive run: without adaptive in
// the sweep there is no gamma to take.
void check_frozen_control(const SweepSpec& spec, const std::string& where) {
  bool frozen_control = false, adaptive = false;
  for (const Strategy& s : spec.strategies) {
    frozen_control = frozen_control || s.gamma_from_adaptive;
    adaptive = adaptive || s.name == "adaptive";
  }
  if (frozen_control && !adaptive)
    throw UsageError(fmt::format(
        "{}: strategies: '{}' needs 'adaptive' in the same list (each seed's frozen-control run "
        "trains at the gamma where that seed's adaptive run ended)",
        where, kFrozenControl));
}

bool is_builtin_strategy(const std::string& name) {
  try {
    parse_strategy(name);
    return true;
  } catch (const UsageError&) {
    return name.rfind("fixed-", 0) == 0;  // a malformed fixed-G is still not a free name
  }
}

// [strategy.NAME] tables: a strategy of the file's own, e.g. a variant of the adaptive rule
//   [strategy.adaptive-z2]
//   set = ["discount.kind=adaptive", "discount.critic=separate", "discount.min_z=2"]
// Its runs get those overrides (after the sweep's and the scale's) and live in NAME/seed<N>.
std::map<std::string, Strategy> custom_strategies(const toml::table& root,
                                                  const std::string& source) {
  std::map<std::string, Strategy> out;
  const toml::node* node = root.get("strategy");
  if (!node) return out;
  const toml::table* tables = node->as_table();
  if (!tables)
    throw UsageError(fmt::format("{}: 'strategy' must hold tables [strategy.NAME]", source));
  for (const auto& [key, value] : *tables) {
    const std::string name(key.str());
    const std::string where = fmt::format("{}: [strategy.{}]", source, name);
    const toml::table* table = value.as_table();
    if (!table) throw UsageError(fmt::format("{} must be a table", where));
    const bool valid_name =
        !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
                 c == '_';
        });
    if (!valid_name)
      throw UsageError(fmt::format(
          "{}: the name '{}' is invalid: expected lower-case letters, digits, '-', '.' and '_' "
          "(it names the runs' folder)",
          where, name));
    if (is_builtin_strategy(name))
      throw UsageError(fmt::format("{}: '{}' is a built-in strategy; give yours another name",
                                   where, name));
    for (const auto& [field, item] : *table)
      if (field.str() != "set")
        throw UsageError(fmt::format("{}: unknown field '{}'; known: set", where, field.str()));
    Strategy strategy{name, string_list(*table, "set", where, true)};
    for (const std::string& o : strategy.overrides)
      if (o.rfind("pbt.", 0) == 0) strategy.population = true;
    if (strategy.overrides.empty())
      throw UsageError(fmt::format("{}: set is empty: a strategy sets at least one field", where));
    out.emplace(name, std::move(strategy));
  }
  return out;
}

}  // namespace

Strategy parse_strategy(const std::string& name) {
  if (name == "progressive") return {name, {"discount.kind=progressive"}};
  if (name == "adaptive") return {name, {"discount.kind=adaptive", "discount.critic=separate"}};
  // The first implementation, kept as the ablation: gamma_hi valued by an extra head of the
  // agent's own critic, and no warm-up (docs/discount.md).
  if (name == "adaptive-shared")
    return {name, {"discount.kind=adaptive", "discount.critic=shared", "discount.warmup=0"}};
  // A sliding-window UCB bandit over gammas (discount/bandit.hpp), its defaults.
  if (name == "bandit") return {name, {"discount.kind=bandit"}};
  // The meta-gradient discount (discount/meta_gradient.hpp), its defaults.
  if (name == "meta") return {name, {"discount.kind=meta"}};
  // Population-based training of gamma (discount/population.hpp), its [pbt] defaults.
  if (name == "pbt") return {name, {"discount.kind=fixed"}, false, true};
  if (name == kFrozenControl) return {name, {"discount.kind=fixed"}, true};
  if (name.rfind("fixed-", 0) == 0) {
    const std::string number = name.substr(6);
    double gamma = 0;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), gamma);
    if (error == std::errc() && end == number.data() + number.size() && gamma > 0 && gamma < 1)
      return {name, {"discount.kind=fixed", "discount.gamma=" + number}};
  }
  throw UsageError(fmt::format("unknown strategy '{}': expected {}", name, kStrategies));
}

SweepSpec parse_sweep(const std::string& toml_text, const std::string& source) {
  const toml::table root = parse_toml(toml_text, source);
  for (const auto& [key, node] : root)
    if (key.str() != "sweep" && key.str() != "scale" && key.str() != "strategy")
      throw UsageError(fmt::format("{}: unknown section [{}]; known: sweep, scale, strategy",
                                   source, key.str()));
  const toml::table* sweep = root["sweep"].as_table();
  if (!sweep) throw UsageError(fmt::format("{}: missing section [sweep]", source));
  const std::string where = source + ": [sweep]";
  static const std::set<std::string> known = {"name",   "config", "strategies", "seeds",
                                              "metric", "curve",  "set"};
  for (const auto& [key, node] : *sweep)
    if (!known.contains(std::string(key.str())))
      throw UsageError(fmt::format("{}: unknown field '{}'; known: {}", where, key.str(),
                                   fmt::join(known, ", ")));

  SweepSpec spec;
  spec.source = source;
  spec.name = required_string(*sweep, "name", where);
  // The name is a folder (runs/paper-<scale>/<name> by default): one plain name, no path.
  const bool plain_name =
      spec.name.front() != '.' && std::all_of(spec.name.begin(), spec.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
      });
  if (!plain_name)
    throw UsageError(fmt::format(
        "{}: name = '{}' is invalid: expected letters, digits, '-', '.' and '_', not starting "
        "with '.' (it names the sweep's folder)",
        where, spec.name));
  spec.config = required_string(*sweep, "config", where);
  if (fs::path(spec.config).is_relative())
    spec.config = (fs::path(source).parent_path() / spec.config).lexically_normal().string();
  spec.metric = required_string(*sweep, "metric", where);
  if (const toml::node* curve = sweep->get("curve")) {
    const auto v = curve->value_exact<std::string>();
    if (!v || (*v != "per-episode" && *v != "ratio-last-10"))
      throw UsageError(
          fmt::format("{}: curve = {} is invalid: expected \"per-episode\" or "
                      "\"ratio-last-10\"",
                      where, v ? "\"" + *v + "\"" : "(not a string)"));
    spec.curve = *v;
  }
  const std::map<std::string, Strategy> custom = custom_strategies(root, source);
  std::set<std::string> seen;
  for (const auto& name : string_list(*sweep, "strategies", where, true)) {
    if (!seen.insert(name).second)
      throw UsageError(fmt::format("{}: strategy '{}' is listed twice", where, name));
    if (const auto it = custom.find(name); it != custom.end()) {
      spec.strategies.push_back(it->second);
      continue;
    }
    try {
      spec.strategies.push_back(parse_strategy(name));
    } catch (const UsageError& e) {
      throw UsageError(fmt::format("{}: strategies: {}", where, e.what()));
    }
  }
  for (const auto& [name, strategy] : custom)
    if (!seen.contains(name))
      throw UsageError(fmt::format(
          "{}: [strategy.{}] is defined but not in strategies: list it, or remove the table",
          source, name));
  if (spec.strategies.empty()) throw UsageError(fmt::format("{}: strategies is empty", where));
  // Two names for the same training (fixed-0.9 and fixed-0.90) would run it twice.
  for (size_t i = 0; i < spec.strategies.size(); ++i)
    for (size_t j = i + 1; j < spec.strategies.size(); ++j) {
      const Strategy &a = spec.strategies[i], &b = spec.strategies[j];
      const bool same_gamma = a.name.starts_with("fixed-") && b.name.starts_with("fixed-") &&
                              std::stod(a.name.substr(6)) == std::stod(b.name.substr(6));
      if (same_gamma || (a.overrides == b.overrides && a.gamma_from_adaptive == b.gamma_from_adaptive))
        throw UsageError(fmt::format(
            "{}: strategies '{}' and '{}' train the same runs: list one of them", where, a.name,
            b.name));
    }
  check_frozen_control(spec, where);
  const toml::node* seeds = sweep->get("seeds");
  if (!seeds) throw UsageError(fmt::format("{}: missing field 'seeds'", where));
  const toml::array* seed_array = seeds->as_array();
  if (!seed_array || seed_array->empty())
    throw UsageError(fmt::format("{}: seeds must be a non-empty list of integers >= 0", where));
  std::set<uint64_t> seen_seeds;
  for (const auto& item : *seed_array) {
    const auto v = item.value_exact<int64_t>();
    if (!v || *v < 0)
      throw UsageError(fmt::format("{}: seeds must be a non-empty list of integers >= 0", where));
    // Two runs of one seed would share a folder (as --seeds refuses too).
    if (!seen_seeds.insert(static_cast<uint64_t>(*v)).second)
      throw UsageError(fmt::format("{}: seeds: seed {} is listed twice", where, *v));
    spec.seeds.push_back(static_cast<uint64_t>(*v));
  }
  spec.overrides = string_list(*sweep, "set", where, false);
  if (const toml::table* scales = root["scale"].as_table()) {
    for (const auto& [key, node] : *scales) {
      const toml::table* scale = node.as_table();
      const std::string scale_where = fmt::format("{}: [scale.{}]", source, key.str());
      if (!scale) throw UsageError(fmt::format("{} must be a table", scale_where));
      for (const auto& [field, value] : *scale)
        if (field.str() != "set")
          throw UsageError(
              fmt::format("{}: unknown field '{}'; known: set", scale_where, field.str()));
      spec.scales[std::string(key.str())] = string_list(*scale, "set", scale_where, false);
    }
  }
  return spec;
}

std::vector<uint64_t> parse_seed_list(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return UsageError(fmt::format("--seeds '{}' is invalid: {}; {}", text, why, kSeedSyntax));
  };
  std::vector<uint64_t> seeds;
  std::set<uint64_t> seen;
  std::string item;
  for (std::stringstream items(text + ","); std::getline(items, item, ',');) {
    const std::string piece = trimmed(item);
    const auto dash = piece.find('-');
    const auto low = whole_number(std::string_view(piece).substr(0, dash));
    const auto high =
        dash == std::string::npos ? low : whole_number(std::string_view(piece).substr(dash + 1));
    if (!low || !high)
      throw bad(piece.empty() ? "an empty item"
                              : fmt::format("'{}' is not a seed or a range", piece));
    if (*low > *high) throw bad(fmt::format("the range '{}' runs backwards", piece));
    if (*high - *low >= kMaxSeeds || seeds.size() + (*high - *low) >= kMaxSeeds)
      throw bad(fmt::format("more than {} seeds", kMaxSeeds));
    for (uint64_t seed = *low;; ++seed) {
      if (!seen.insert(seed).second) throw bad(fmt::format("seed {} is listed twice", seed));
      seeds.push_back(seed);
      if (seed == *high) break;
    }
  }
  return seeds;
}

SweepSpec load_sweep(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("cannot read sweep file '{}'", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_sweep(text.str(), path);
}

std::vector<RunPlan> plan_runs(const SweepSpec& spec, const std::string& scale) {
  const auto it = spec.scales.find(scale);
  if (it == spec.scales.end()) {
    std::vector<std::string> names;
    for (const auto& [name, overrides] : spec.scales) names.push_back(name);
    throw UsageError(
        fmt::format("{}: no scale '{}'; the file defines: {}", spec.source, scale,
                    names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
  }
  // A frozen-control run can only start once its adaptive run has finished, so it comes after
  // adaptive in the plan: a sweep with one job then never waits, and one with more waits least.
  std::vector<const Strategy*> order, waiting;
  for (const Strategy& strategy : spec.strategies)
    (strategy.gamma_from_adaptive ? waiting : order).push_back(&strategy);
  const auto adaptive = std::find_if(order.begin(), order.end(),
                                     [](const Strategy* s) { return s->name == "adaptive"; });
  // (parse_sweep refuses frozen-control without adaptive; a spec built by hand gets it last)
  order.insert(adaptive == order.end() ? order.end() : adaptive + 1, waiting.begin(),
               waiting.end());
  std::vector<RunPlan> runs;
  for (const Strategy* strategy_ptr : order)
    for (uint64_t seed : spec.seeds) {
      const Strategy& strategy = *strategy_ptr;
      RunPlan run;
      run.strategy = strategy.name;
      run.seed = seed;
      run.dir = fmt::format("{}/seed{}", strategy.name, seed);
      run.overrides = spec.overrides;
      run.overrides.insert(run.overrides.end(), it->second.begin(), it->second.end());
      run.overrides.insert(run.overrides.end(), strategy.overrides.begin(),
                           strategy.overrides.end());
      run.overrides.push_back(fmt::format("run.seed={}", seed));
      if (strategy.gamma_from_adaptive) run.gamma_from = fmt::format("adaptive/seed{}", seed);
      run.population = strategy.population;
      runs.push_back(std::move(run));
    }
  return runs;
}

}  // namespace gammarl::experiments
