// `gammarl play ENV`: play episodes with a scripted agent, watch them, record and replay.
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/env_checker.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/envs/manipulator/reach_env.hpp"
#include "gammarl/envs/tetris/heuristic.hpp"
#include "gammarl/envs/tetris/recording.hpp"
#include "gammarl/envs/tetris/render.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"
#include "gammarl/train/policy.hpp"

namespace gammarl::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

struct PlayArgs {
  std::string env = "tetris";
  std::string agent = "heuristic";
  uint64_t seed = 0;
  int64_t episodes = 1;
  bool render = false;
  double fps = 30.0;
  bool no_color = false;
  std::vector<std::string> set;
  std::string record;
  std::string replay;
  std::string run;          // a trained agent's run directory
  std::string export_path;  // reach tasks: joint and end-effector trajectory as JSON
  bool greedy = true;  // eval, play and Policy.act share one default: deterministic
};

class Screen {
 public:
  Screen(bool enabled, double fps, bool color)
      : enabled_(enabled),
        tty_(isatty(STDOUT_FILENO)),
        color_(color && tty_),
        frame_(fps > 0 ? 1.0 / fps : 0.0) {}
  bool color() const { return color_; }
  // Redraws in place on a terminal; elsewhere prints the frames one after another.
  void show(const std::string& frame) {
    if (!enabled_) return;
    fmt::print("{}{}", tty_ ? "\x1b[H\x1b[J" : "", frame);
    std::fflush(stdout);
    if (frame_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(frame_));
  }

 private:
  bool enabled_, tty_, color_;
  double frame_;
};

int replay_game(const PlayArgs& args) {
  const tetris::Recording recording = tetris::load_recording(args.replay);
  Screen screen(true, args.render ? args.fps : 0.0, !args.no_color);
  tetris::replay_recording(recording, args.replay, [&](const tetris::TetrisEnv& env) {
    screen.show(tetris::render_game(env.game(), {screen.color()}));
  });
  fmt::print("replay of '{}' (agent {}, seed {}): {} pieces, {} lines cleared\n", args.replay,
             recording.agent, recording.seed, recording.pieces_placed, recording.lines_cleared);
  fmt::print("matches the recording{}\n",
             recording.step_hashes.empty() && !recording.actions.empty()
                 ? " (a version 1 recording: its totals; it has no step hashes)"
                 : ", step by step");
  return 0;
}

int play(const PlayArgs& args) {
  if (!args.replay.empty()) return replay_game(args);
  Options options;
  std::unique_ptr<train::TrainedPolicy> policy;
  if (!args.run.empty()) {
    policy = std::make_unique<train::TrainedPolicy>(args.run, args.seed);
    if (policy->config().env != args.env)
      throw UsageError(fmt::format("run '{}' was trained on '{}', not '{}'", args.run,
                                   policy->config().env, args.env));
    options =
        policy->config().env_options;  // the rules it was trained on, unless --set changes them
  }
  for (const auto& text : args.set) parse_option(text, options);
  std::unique_ptr<Env> env = make_env(args.env, options);
  const std::string agent = policy ? "trained" : args.agent;
  auto* tetris_env = dynamic_cast<tetris::TetrisEnv*>(env.get());
  if (agent == "heuristic" && !tetris_env)
    throw UsageError(
        fmt::format("agent 'heuristic' plays only tetris, not '{}'; use --agent random", args.env));
  if (!args.record.empty() && !tetris_env)
    throw UsageError(fmt::format("--record is for tetris, not '{}'", args.env));
  // Tetris draws as text; other environments with a picture (the reach tasks) as an image in
  // the terminal (24-bit colour half blocks, core/image).
  const bool picture = args.render && !tetris_env;
  if (picture && env->render_rgb().width == 0)
    throw UsageError(fmt::format("--render draws tetris, reach-episodic and reach-continuing; "
                                 "'{}' has no picture",
                                 args.env));
  auto* reach_env = dynamic_cast<manipulator::ReachEnv*>(env.get());
  if (!args.export_path.empty() && !reach_env)
    throw UsageError(
        fmt::format("--export writes manipulator trajectories: use it with reach-episodic or "
                    "reach-continuing, not '{}'",
                    args.env));
  nlohmann::json exported = {{"env", args.env},
                             {"agent", policy ? "trained:" + args.run : agent},
                             {"greedy", args.greedy},
                             {"episodes", nlohmann::json::array()}};
  // One point of the trajectory: joints (rad), end effector and goal (m).
  auto point = [&](int64_t t, double reward) {
    const auto ee = reach_env->end_effector();
    return nlohmann::json{{"t", t},
                          {"q", reach_env->configuration()},
                          {"end_effector", {ee[0], ee[1], ee[2]}},
                          {"goal", reach_env->goal()},
                          {"reward", reward}};
  };
  if (!args.record.empty() && args.episodes != 1)
    throw UsageError(
        fmt::format("--record saves one game: use --episodes 1 (got {})", args.episodes));

  std::signal(SIGINT, on_interrupt);
  Screen screen(args.render, args.fps, !args.no_color);
  std::vector<float> obs(static_cast<size_t>(env->observation_space().size()));
  std::vector<float> action_values(static_cast<size_t>(env->action_space().size()));
  std::vector<double> metrics(env->metric_names().size());
  Rng agent_rng(args.seed ^ 0x5eedULL);
  tetris::Recording recording;
  double total_lines = 0.0, total_return = 0.0;
  int64_t finished = 0;
  for (int64_t episode = 0; episode < args.episodes && !g_interrupted; ++episode) {
    const uint64_t seed =
        args.seed + static_cast<uint64_t>(episode);  // each game replayable on its own
    env->reset(seed, obs);
    recording = {tetris_env ? tetris_env->rules().to_options() : Options{},
                 seed,
                 policy ? "trained:" + args.run : agent,
                 {},
                 0,
                 0,
                 {},
                 true};
    auto show_picture = [&](const StepResult* r) {
      if (!picture) return;
      std::string header = fmt::format("episode {}   step {}", episode + 1, env->episode_steps());
      if (r) header += fmt::format("   reward {:.3f}   return {:.3f}", r->reward, env->episode_return());
      screen.show(header + "\n" + terminal_text(env->render_rgb()));
    };
    if (tetris_env) screen.show(tetris::render_game(tetris_env->game(), {screen.color()}));
    show_picture(nullptr);
    nlohmann::json trajectory = nlohmann::json::array();
    if (reach_env && !args.export_path.empty()) trajectory.push_back(point(0, 0.0));
    StepResult result;
    while (!env->episode_over() && !g_interrupted) {
      Action action;
      if (policy) {
        action = policy->act(obs, args.greedy);
      } else if (agent == "heuristic") {
        action = Action::discrete(
            tetris::heuristic_action(tetris_env->game().board(), tetris_env->game().current()));
      } else {
        action = random_action(env->action_space(), agent_rng, action_values);
      }
      result = env->step(action, obs);
      if (tetris_env)
        recording.step_hashes.push_back(tetris::step_hash(tetris_env->game(), result.reward,
                                                          result.terminated, result.truncated));
      if (reach_env && !args.export_path.empty())
        trajectory.push_back(point(env->episode_steps(), result.reward));
      if (tetris_env) {
        recording.actions.push_back(static_cast<int>(action.index));
        screen.show(tetris::render_game(tetris_env->game(), {screen.color()}));
      }
      show_picture(&result);
    }
    const char* ending = result.terminated  ? (tetris_env ? "game over" : "terminated")
                         : result.truncated ? "cap reached"
                                            : "interrupted";
    if (tetris_env) {
      recording.ended = env->episode_over();
      env->write_metrics(metrics);
      recording.lines_cleared = static_cast<int64_t>(metrics[0]);
      recording.pieces_placed = static_cast<int64_t>(metrics[1]);
      fmt::print("game {} (seed {}): {} lines cleared, {} pieces, return {:.1f} ({})\n",
                 episode + 1, seed, recording.lines_cleared, recording.pieces_placed,
                 env->episode_return(), ending);
      total_lines += metrics[0];
    } else {
      env->write_metrics(metrics);
      std::string extra;
      for (size_t m = 0; m < metrics.size(); ++m)
        extra += fmt::format(", {} {}", env->metric_names()[m], metrics[m]);
      fmt::print("episode {} (seed {}): return {:.2f}, {} steps{} ({})\n", episode + 1, seed,
                 env->episode_return(), env->episode_steps(), extra, ending);
    }
    if (reach_env && !args.export_path.empty()) {
      nlohmann::json metric_values;
      for (size_t m = 0; m < metrics.size(); ++m)
        metric_values[env->metric_names()[m]] = metrics[m];
      exported["episodes"].push_back({{"seed", seed},
                                      {"return", env->episode_return()},
                                      {"steps", env->episode_steps()},
                                      {"ending", ending},
                                      {"metrics", metric_values},
                                      {"trajectory", trajectory}});
    }
    total_return += env->episode_return();
    ++finished;
  }
  if (!args.record.empty()) {
    tetris::save_recording(recording, args.record);
    fmt::print("recorded to {} (replay: gammarl play tetris --replay {})\n", args.record,
               args.record);
  }
  if (!args.export_path.empty()) {
    std::ofstream out(args.export_path);
    out << exported.dump(1) << "\n";
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", args.export_path));
    fmt::print("trajectories of {} episode(s) written to {}\n", finished, args.export_path);
  }
  if (finished > 1) {
    if (tetris_env)
      fmt::print("mean lines cleared over {} games: {:.1f}\n", finished, total_lines / finished);
    fmt::print("mean return over {} episodes: {:.2f}\n", finished, total_return / finished);
  }
  return g_interrupted ? exit_code::interrupted : exit_code::ok;
}

}  // namespace

Command add_play_command(CLI::App& parent) {
  auto args = std::make_shared<PlayArgs>();
  CLI::App* app = parent.add_subcommand("play", summary_of("play"));
  app->add_option("env", args->env, "Environment name (see `gammarl envs`)")->capture_default_str();
  app->add_option("--agent", args->agent, "Who plays")
      ->check(CLI::IsMember({"heuristic", "random"}))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the first episode (episode k uses seed + k)")
      ->check(seed_number())
      ->capture_default_str();
  app->add_option("--episodes", args->episodes, "Episodes to play")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40))
      ->capture_default_str();
  app->add_flag("--render", args->render,
                "Draw every step: the board (tetris), side and top views of the arm (reach-*)");
  app->add_option("--fps", args->fps,
                  "Frames per second with --render or --replay (0: as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app->add_flag("--no-color", args->no_color, "Plain text boards");
  app->add_option("--set", args->set,
                  "Environment option key=value (repeatable), e.g. --set max_pieces=500");
  app->add_option("--record", args->record,
                  "Save the game (rules, seed, actions) to this TOML file");
  app->add_option("--run", args->run,
                  "Play the trained agent of this run directory (instead of --agent)")
      ->check(CLI::ExistingDirectory)
      ->excludes("--agent");
  app->add_flag("--greedy,!--stochastic", args->greedy,
                "With --run: --greedy (the default) takes the most likely action, "
                "--stochastic samples");
  app->add_option("--export", args->export_path,
                  "Reach tasks: write each episode's joint, end-effector and goal trajectory "
                  "to this JSON file");
  app->add_option("--replay", args->replay,
                  "Replay a recorded game, printing each board, and check its totals")
      ->check(CLI::ExistingFile)
      ->excludes("--record");
  return {app, [args] { return play(*args); }};
}

}  // namespace gammarl::cli
