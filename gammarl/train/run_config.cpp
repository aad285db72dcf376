#include "gammarl/train/run_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/train/resources.hpp"

namespace gammarl::train {
namespace {

// One list of fields (each config struct's visit_fields, core/fields.hpp), visited by the
// reader, the writer and the validator, so they cannot disagree.
using Visitor = FieldVisitor;

void visit_run_fields(RunConfig& c, Visitor& v) {
  v.section("run", "the run as a whole");
  v.field("algo", c.algo,
          "learner: ppo or sac (the [ppo] + [network] or the [sac] section applies)",
          one_of({"ppo", "sac"}));
  v.field("env", c.env, "registered environment (see `gammarl envs`); its options go in [env]");
  v.field("seed", c.seed,
          "seeds the environments (seed + i), the network initialisation and the sampler");
  v.field("total_steps", c.total_steps,
          "environment steps to train for, over all parallel environments", positive_integer());
  v.field("env_threads", c.env_threads, "threads stepping the environments", positive_integer());
  v.field("torch_threads", c.torch_threads, "LibTorch intra-op threads", positive_integer());
  v.field("checkpoint_every", c.checkpoint_every,
          "updates between checkpoints (one is also written at the end)", positive_integer());
  v.field("keep_checkpoints", c.keep_checkpoints, "recent checkpoints kept on disk",
          positive_integer());
  v.field("stop_at_freeze", c.stop_at_freeze,
          "end the run (as finished) once the discount stops adapting: for studies of the rule");
}

void visit(RunConfig& c, Visitor& v) {
  visit_run_fields(c, v);
  if (c.algo == "sac") {
    sac::visit_fields(c.sac, v);
  } else {
    ppo::visit_fields(c.ppo, v);
    nn::visit_fields(c.network, v);
  }
  discount::visit_fields(c.discount, v);
  discount::visit_fields(c.pbt, v);
}

// Where a field's value came from: the --set that gave it, else the config file.
class Origins {
 public:
  Origins(std::string source, std::string overrides_label)
      : source_(std::move(source)), label_(std::move(overrides_label)) {}
  void set_by(const std::string& field, const std::string& override_text) {
    overrides_[field] = override_text;
  }
  std::string of(const std::string& field) const {
    const auto it = overrides_.find(field);
    return it == overrides_.end() ? source_ : fmt::format("{} '{}'", label_, it->second);
  }
  // A section that only overrides brought in ([foo] from --set foo.x=1).
  std::string of_section(const std::string& section) const {
    for (const auto& [field, text] : overrides_)
      if (field.starts_with(section + ".")) return fmt::format("{} '{}'", label_, text);
    return source_;
  }

 private:
  std::string source_, label_;
  std::map<std::string, std::string> overrides_;
};

class Reader final : public Visitor {
 public:
  Reader(const toml::table& root, const Origins& origins) : root_(root), origins_(origins) {}

  void section(const std::string& name, const std::string&) override {
    section_ = name;
    table_ = root_[name].as_table();
    if (!table_ && root_.contains(name)) fail(name, "must be a table");
    known_sections_.insert(name);
  }
  void field(const std::string& key, int64_t& value, const std::string&, const Allowed&) override {
    if (const auto* node = find(key)) {
      const auto v = node->value_exact<int64_t>();
      if (!v) fail(path(key), fmt::format("= {} is invalid: expected an integer", text(*node)));
      value = *v;
    }
  }
  void field(const std::string& key, uint64_t& value, const std::string&, const Allowed&) override {
    if (const auto* node = find(key)) {
      const auto v = node->value_exact<int64_t>();
      if (!v || *v < 0)
        fail(path(key), fmt::format("= {} is invalid: expected an integer >= 0", text(*node)));
      value = static_cast<uint64_t>(*v);
    }
  }
  void field(const std::string& key, double& value, const std::string&, const Allowed&) override {
    if (const auto* node = find(key)) {
      const auto v = node->value<double>();  // integers are accepted as numbers
      if (!v || node->is_boolean())
        fail(path(key), fmt::format("= {} is invalid: expected a number", text(*node)));
      if (!std::isfinite(*v))
        fail(path(key), fmt::format("= {} is invalid: expected a finite number", text(*node)));
      value = *v;
    }
  }
  void field(const std::string& key, bool& value, const std::string&, const Allowed&) override {
    if (const auto* node = find(key)) {
      const auto v = node->value_exact<bool>();
      if (!v) fail(path(key), fmt::format("= {} is invalid: expected true or false", text(*node)));
      value = *v;
    }
  }
  void field(const std::string& key, std::string& value, const std::string&, const Allowed&) override {
    if (const auto* node = find(key)) {
      const auto v = node->value_exact<std::string>();
      if (!v) fail(path(key), fmt::format("= {} is invalid: expected a string", text(*node)));
      value = *v;
    }
  }
  void field(const std::string& key, std::vector<int64_t>& value, const std::string&,
             const Allowed&) override {
    if (const auto* node = find(key)) {
      const toml::array* array = node->as_array();
      if (!array)
        fail(path(key), fmt::format("= {} is invalid: expected a list of integers", text(*node)));
      value.clear();
      for (const auto& item : *array) {
        const auto v = item.value_exact<int64_t>();
        if (!v)
          fail(path(key), fmt::format("= {} is invalid: expected a list of integers", text(*node)));
        value.push_back(*v);
      }
    }
  }

  void read_env_options(Options& options) {
    const toml::table* env = root_["env"].as_table();
    known_sections_.insert("env");
    if (!env) return;
    for (const auto& [key, node] : *env) {
      std::string value = text(node);
      if (const auto s = node.value_exact<std::string>()) value = *s;
      options[std::string(key.str())] = value;
    }
  }

  void check_unknown() const {
    for (const auto& [key, node] : root_) {
      const std::string name(key.str());
      if (!known_sections_.contains(name))
        throw UsageError(fmt::format("{}: unknown section [{}]; known: {}",
                                     origins_.of_section(name), name,
                                     fmt::join(known_sections_, ", ")));
      if (name == "env") continue;
      for (const auto& [field_key, value] : *node.as_table()) {
        const std::string full = name + "." + std::string(field_key.str());
        if (!known_fields_.contains(full))
          throw UsageError(fmt::format("{}: unknown field '{}'; [{}] has: {}", origins_.of(full),
                                       full, name, fmt::join(section_fields(name), ", ")));
      }
    }
  }

 private:
  const toml::node* find(const std::string& key) {
    known_fields_.insert(path(key));
    return table_ ? table_->get(key) : nullptr;
  }
  std::string path(const std::string& key) const { return section_ + "." + key; }
  static std::string text(const toml::node& node) {
    std::ostringstream out;
    node.visit([&](const auto& n) { out << n; });
    return out.str();
  }
  std::vector<std::string> section_fields(const std::string& name) const {
    std::vector<std::string> fields;
    for (const auto& f : known_fields_)
      if (f.rfind(name + ".", 0) == 0) fields.push_back(f.substr(name.size() + 1));
    return fields;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw UsageError(fmt::format("{}: {} {}", origins_.of(field), field, problem));
  }

  const toml::table& root_;
  const Origins& origins_;
  std::string section_;
  const toml::table* table_ = nullptr;
  std::set<std::string> known_sections_, known_fields_;
};

class Writer final : public Visitor {
 public:
  void section(const std::string& name, const std::string& doc) override {
    out_ << fmt::format("\n# {}\n[{}]\n", doc, name);
  }
  void field(const std::string& key, int64_t& value, const std::string& doc,
             const Allowed&) override {
    line(key, fmt::format("{}", value), doc);
  }
  void field(const std::string& key, uint64_t& value, const std::string& doc,
             const Allowed&) override {
    line(key, fmt::format("{}", value), doc);
  }
  void field(const std::string& key, double& value, const std::string& doc,
             const Allowed&) override {
    std::string text = fmt::format("{}", value);
    if (text.find_first_of(".en") == std::string::npos) text += ".0";  // keep it a TOML float
    line(key, text, doc);
  }
  void field(const std::string& key, bool& value, const std::string& doc,
             const Allowed&) override {
    line(key, value ? "true" : "false", doc);
  }
  void field(const std::string& key, std::string& value, const std::string& doc,
             const Allowed&) override {
    line(key, toml_string(value), doc);
  }
  void field(const std::string& key, std::vector<int64_t>& value, const std::string& doc,
             const Allowed&) override {
    line(key, fmt::format("[{}]", fmt::join(value, ", ")), doc);
  }
  std::string text(const Options& env) {
    std::string result =
        "# gammarl run configuration (resolved: every field, defaults included)\n" + out_.str();
    result += "\n# options of the environment (see docs/ for each environment)\n[env]\n";
    for (const auto& [key, value] : env) result += fmt::format("{} = {}\n", key, toml_string(value));
    return result;
  }

 private:
  void line(const std::string& key, const std::string& value, const std::string& doc) {
    out_ << fmt::format("{:<22} # {}\n", fmt::format("{} = {}", key, value), doc);
  }
  std::ostringstream out_;
};

// Applies "section.key=value" to the parsed table. Returns "section.key".
std::string apply_override(toml::table& root, const std::string& text) {
  // A newline would let one --set smuggle in a second assignment that is then ignored.
  for (const char ch : text)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      throw UsageError(fmt::format(
          "--set '{}' contains a control character (code {}): one section.key=value per --set",
          text, static_cast<int>(static_cast<unsigned char>(ch))));
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw UsageError(fmt::format("--set '{}' is not of the form section.key=value", text));
  const std::string section = text.substr(0, dot), key = text.substr(dot + 1, eq - dot - 1),
                    value = text.substr(eq + 1);
  if (section.empty() || key.empty())
    throw UsageError(fmt::format("--set '{}' is not of the form section.key=value", text));
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::table* table = root[section].as_table();
  if (!table) throw UsageError(fmt::format("--set '{}': [{}] is not a table", text, section));
  try {
    toml::table parsed = toml::parse("value = " + value);
    table->insert_or_assign(key, *parsed.get("value"));
  } catch (const toml::parse_error&) {
    table->insert_or_assign(key, value);  // a bare word: a string
  }
  return section + "." + key;
}

}  // namespace

void validate(const RunConfig& config) {
  check_fields<RunConfig>(config, visit_run_fields);
  // Before anything starts a thread: at::set_num_threads builds its pool at once, and 100000
  // threads take minutes to refuse (or never return).
  check_thread_counts(config);
  if (config.algo == "ppo") {
    ppo::validate(config.ppo);
    nn::validate(config.network);
  } else {
    sac::validate(config.sac);
  }
  discount::validate(config.discount);
  discount::validate(config.pbt);
  // The environment's name and options: building one checks both (and costs milliseconds).
  try {
    make_env(config.env, config.env_options);
  } catch (const FieldError& e) {  // an option: its field is env.KEY
    throw FieldError("env." + e.field(), e.what());
  } catch (const UsageError& e) {  // the name, or a file an option names
    throw FieldError("run.env", e.what());
  }
}

RunConfig parse_run_config(const std::string& toml_text, const std::string& source,
                           const std::vector<std::string>& overrides,
                           const std::string& overrides_label) {
  toml::table root = parse_toml(toml_text, source);
  Origins origins(source, overrides_label);
  for (const auto& text : overrides) origins.set_by(apply_override(root, text), text);
  RunConfig config;
  Reader reader(root, origins);
  visit(config, reader);
  reader.read_env_options(config.env_options);
  if (config.algo != "ppo" && config.algo != "sac")
    throw UsageError(fmt::format("{}: run.algo = '{}' is invalid: expected ppo or sac",
                                 origins.of("run.algo"), config.algo));
  for (const char* section : {"ppo", "network", "sac"}) {
    const bool for_sac = std::string(section) == "sac";
    if (root.contains(section) && for_sac != (config.algo == "sac"))
      throw UsageError(
          fmt::format("{}: section [{}] applies to run.algo = \"{}\", but run.algo = \"{}\"",
                      origins.of_section(section), section, for_sac ? "sac" : "ppo", config.algo));
  }
  reader.check_unknown();
  try {
    validate(config);
  } catch (const FieldError& e) {
    throw UsageError(fmt::format("{}: {}", origins.of(e.field()), e.what()));
  }
  return config;
}

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides,
                          const std::string& overrides_label) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("cannot read config '{}'", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_run_config(text.str(), path, overrides, overrides_label);
}

RunConfig load_run_folder_config(const std::string& run_dir) {
  const std::filesystem::path path = std::filesystem::path(run_dir) / "config.toml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw UsageError(fmt::format("'{}' is not a run folder (no config.toml)", run_dir));
  if (std::filesystem::file_size(path, ec) == 0)
    throw UsageError(fmt::format(
        "'{}' is empty: a run's config.toml is the resolved config written when it started; "
        "restore it (its checkpoints' state.bin hold a copy)",
        path.string()));
  return load_run_config(path.string());
}

std::string to_toml(const RunConfig& config) {
  RunConfig copy = config;
  Writer writer;
  visit(copy, writer);
  return writer.text(copy.env_options);
}

// The fields whose values differ between two resolved configs (to_toml's "key = value  #
// doc" lines under [section] headers), e.g. "sac.learning_rate: 0.001 -> 0.0003", and those
// the earlier one lacks. A field a newer gammarl added (it resolves to its default, which is
// what the older run trained with) is not a change; a line deleted from config.toml is (its
// field falls back to the default, which differs from what the run recorded).
std::vector<std::string> config_changes(const std::string& before, const std::string& after) {
  auto fields = [](const std::string& text) {
    std::map<std::string, std::string> out;
    std::istringstream lines(text);
    std::string line, section;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (line[0] == '[') {
        section = line.substr(1, line.find(']') - 1);
        continue;
      }
      const size_t eq = line.find(" = ");
      if (eq == std::string::npos) continue;
      std::string value = line.substr(eq + 3);
      // The doc comment: after the value's padding ("  # "), outside any string.
      if (const size_t doc = value.find(" # "); doc != std::string::npos && value[0] != '"')
        value = value.substr(0, doc);
      while (!value.empty() && value.back() == ' ') value.pop_back();
      out[section + "." + line.substr(0, eq)] = value;
    }
    return out;
  };
  const auto a = fields(before), b = fields(after);
  std::vector<std::string> changes;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end()) changes.push_back(fmt::format("{} removed", key));
    else if (it->second != value) changes.push_back(fmt::format("{}: {} -> {}", key, value, it->second));
  }
  return changes;
}

}  // namespace gammarl::train
