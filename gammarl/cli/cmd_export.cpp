// `gammarl export --run DIR --format header [--out FILE]`: a trained policy for programs that
// do not link gammarl (export/policy_export, docs/export.md).
#include <fmt/core.h>

#include <fstream>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/export/policy_export.hpp"

namespace gammarl::cli {
namespace {

struct ExportArgs {
  std::string run, format = "header", out, name = "gammarl_policy";
};

int run_export(const ExportArgs& args) {
  if (args.format == "onnx")
    throw UsageError("--format onnx is not implemented yet (issue 38); --format header is");
  const exporting::PolicyGraph graph = exporting::read_policy(args.run);
  const std::string out = args.out.empty() ? args.run + "/policy.hpp" : args.out;
  write_file_atomically(out, exporting::header_text(graph, args.name));
  fmt::print("export: {} ({} policy of {}, {} -> {}; from {})\n", out,
             graph.discrete ? "discrete" : "continuous", graph.env, graph.observation_size,
             graph.action_size, graph.source);
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& parent) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* app = parent.add_subcommand(
      "export", "A trained policy as a dependency-free C++ header (docs/export.md)");
  app->add_option("--run", args->run, "Run folder (its latest checkpoint)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("--format", args->format, "header (onnx: not yet)")
      ->check(CLI::IsMember({"header", "onnx"}))
      ->capture_default_str();
  app->add_option("--out", args->out, "Output file (default: RUN/policy.hpp)");
  app->add_option("--name", args->name, "C++ namespace of the header's contents")
      ->capture_default_str();
  return {app, [args] { return run_export(*args); }};
}

}  // namespace gammarl::cli
