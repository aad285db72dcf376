// `gammarl export --run DIR --format header|onnx [--out FILE]`: a trained policy for programs
// that do not link gammarl (export/, docs/export.md).
#include <fmt/core.h>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/export/header_export.hpp"
#include "gammarl/export/onnx_export.hpp"
#include "gammarl/export/policy_graph.hpp"

namespace gammarl::cli {
namespace {

struct ExportArgs {
  std::string run, format = "header", out, name = "gammarl_policy";
};

int run_export(const ExportArgs& args) {
  const exporting::PolicyGraph graph = exporting::read_policy(args.run);
  const bool onnx = args.format == "onnx";
  const std::string out = !args.out.empty() ? args.out
                          : onnx            ? args.run + "/policy.onnx"
                                            : args.run + "/policy.hpp";
  write_file_atomically(out, onnx ? exporting::onnx_model(graph)
                                  : exporting::header_text(graph, args.name));
  fmt::print("export: {} ({} {} policy of {}: {} -> {}; from {})\n", out, graph.algo,
             graph.discrete() ? "discrete" : "continuous", graph.env, graph.observation_space,
             graph.action_space, graph.source);
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& parent) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* app = parent.add_subcommand("export", summary_of("export"));
  app->add_option("--run", args->run, "Run folder (its latest checkpoint)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("--format", args->format, "header (C++17, no dependencies) or onnx (opset 13)")
      ->check(CLI::IsMember({"header", "onnx"}))
      ->capture_default_str();
  app->add_option("--out", args->out, "Output file (default: RUN/policy.hpp or RUN/policy.onnx)");
  app->add_option("--name", args->name, "header: the C++ namespace of its contents")
      ->capture_default_str();
  return {app, [args] { return run_export(*args); }};
}

}  // namespace gammarl::cli
