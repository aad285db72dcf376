#include "gammarl/experiments/pbt.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <thread>

#include "gammarl/core/error.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/discount/population.hpp"
#include "gammarl/experiments/process.hpp"
#include "gammarl/experiments/report_runs.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/run_config.hpp"
#include "gammarl/train/trainer.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

struct Member {
  fs::path dir;
  double start_gamma = 0;
  int64_t update = 0;     // updates in its latest checkpoint
  int64_t episodes = 0;   // episodes finished by then
  bool finished = false;  // summary.toml written
};

void refresh(Member& m) {
  m.finished = fs::exists(m.dir / "summary.toml");
  const auto latest = train::latest_checkpoint(m.dir.string());
  if (!latest) return;
  const train::TrainerState s = train::read_trainer_state(*latest);
  m.update = s.update;
  m.episodes = s.episodes;
}

double member_gamma(const Member& m) {
  const auto latest = train::latest_checkpoint(m.dir.string());
  if (!latest) return m.start_gamma;
  const auto s = train::read_trainer_state(*latest).schedule;
  const auto it = s.find("gamma");
  return it == s.end() ? m.start_gamma : it->second;
}

// The returns of a run's episodes.csv, in order.
std::vector<double> episode_returns(const fs::path& run_dir) {
  const Csv csv = read_csv(run_dir / "episodes.csv");
  const int col = csv.column("return");
  if (col < 0) throw std::runtime_error(fmt::format("{}: no return column", csv.path.string()));
  return csv.numbers(col);
}

// Mean return of episodes [from, to); the last one before `to` when none ended in between.
double round_score(const std::vector<double>& returns, int64_t from, int64_t to) {
  to = std::min<int64_t>(to, static_cast<int64_t>(returns.size()));
  if (to <= 0) return -std::numeric_limits<double>::infinity();
  from = std::min(from, to - 1);
  double sum = 0;
  for (int64_t k = from; k < to; ++k) sum += returns[static_cast<size_t>(k)];
  return sum / static_cast<double>(to - from);
}

// pbt.csv: round,update,member,gamma,score,episodes,copied_from,gamma_next
struct Row {
  int64_t round, update, member;
  double gamma, score;
  int64_t episodes, copied_from;
  double gamma_next;
};

std::vector<Row> read_rows(const fs::path& path) {
  const Csv csv = read_csv(path);
  std::vector<Row> rows;
  for (const auto& c : csv.rows)
    rows.push_back({std::stoll(c[0]), std::stoll(c[1]), std::stoll(c[2]), std::stod(c[3]),
                    std::stod(c[4]), std::stoll(c[5]), std::stoll(c[6]), std::stod(c[7])});
  return rows;
}

void append_row(const fs::path& path, const Row& r) {
  std::ofstream(path, std::ios::app) << fmt::format("{},{},{},{},{},{},{},{}\n", r.round, r.update,
                                                    r.member, r.gamma, r.score, r.episodes,
                                                    r.copied_from, r.gamma_next);
}

// Replaces member's latest checkpoint with the same counters, environments and streams, the
// source's learner files and `gamma` as the fixed controller's state.
void exploit(const Member& member, const Member& source, double gamma, int64_t keep) {
  const std::string own = *train::latest_checkpoint(member.dir.string());
  const std::string theirs = *train::latest_checkpoint(source.dir.string());
  train::TrainerState state = train::read_trainer_state(own);
  state.schedule["gamma"] = gamma;
  train::write_checkpoint(
      member.dir.string(), state,
      [&](const std::string& tmp) {
        for (const auto& entry : fs::directory_iterator(theirs)) {
          const std::string name = entry.path().filename().string();
          if (!entry.is_regular_file() || name == "state.bin" || name == "manifest.txt" ||
              name == "replay.bin")
            continue;
          fs::copy_file(entry.path(), fs::path(tmp) / name);
        }
        if (fs::exists(fs::path(own) / "replay.bin"))  // its own experience stays
          fs::copy_file(fs::path(own) / "replay.bin", fs::path(tmp) / "replay.bin");
      },
      keep);
}

}  // namespace

PbtResult run_pbt(const PbtOptions& o) {
  if (o.jobs < 1) throw UsageError(fmt::format("--jobs = {} is invalid: expected at least 1", o.jobs));
  std::vector<std::string> overrides = o.overrides;
  for (const std::string& s : overrides)
    if (s.rfind("discount.kind=", 0) == 0 && s != "discount.kind=fixed" &&
        s != "discount.kind=\"fixed\"")
      throw UsageError(fmt::format(
          "--set {} cannot apply: population-based training trains its members at fixed gammas "
          "(the population is the controller); drop it",
          s));
  overrides.push_back("discount.kind=fixed");  // each member's gamma is fixed between exploits
  const train::RunConfig config = train::load_run_config(o.config, overrides);
  const discount::PopulationConfig& pop = config.pbt;
  discount::validate(pop);
  const fs::path out(o.out_dir);
  fs::create_directories(out / "members");
  const std::vector<double> gammas0 = discount::initial_gammas(pop);
  std::vector<Member> members;
  for (int64_t m = 0; m < pop.members; ++m)
    members.push_back({out / "members" / fmt::format("member{}", m), gammas0[static_cast<size_t>(m)]});
  const fs::path log = out / "pbt.csv";
  if (!fs::exists(log))
    std::ofstream(log) << "round,update,member,gamma,score,episodes,copied_from,gamma_next\n";
  std::vector<Row> rows = read_rows(log);
  PbtResult result;
  StopSignals signals;

  // Trains every member that is behind `target` updates up to it, `jobs` at a time.
  auto train_to = [&](int64_t target) {
    std::vector<size_t> todo;
    for (size_t m = 0; m < members.size(); ++m) {
      refresh(members[m]);
      if (!members[m].finished && members[m].update < target) todo.push_back(m);
    }
    if (o.jobs == 1) {  // in this process, one after the other: no process start per segment
      for (size_t m : todo) {
        if (stop_requested()) return;
        Member& member = members[m];
        train::TrainOptions t;
        t.run_dir = member.dir.string();
        t.progress = false;
        t.stop_after_updates = target - member.update;
        if (fs::exists(member.dir / "checkpoints" / "latest")) {
          t.resume = true;
          train::resume(t.run_dir, t);
        } else {
          if (fs::exists(member.dir)) fs::remove_all(member.dir);  // no checkpoint: start over
          std::vector<std::string> own = overrides;
          own.push_back(fmt::format("discount.gamma={}", member.start_gamma));
          train::train(train::load_run_config(o.config, own), t);
        }
        refresh(member);
      }
      return;
    }
    std::map<pid_t, size_t> running;
    size_t next = 0;
    bool signalled = false;
    while (next < todo.size() || !running.empty()) {
      while (!stop_requested() && next < todo.size() && static_cast<int>(running.size()) < o.jobs) {
        Member& m = members[todo[next++]];
        const bool resume = fs::exists(m.dir / "checkpoints" / "latest");
        std::vector<std::string> args = {o.executable, "train"};
        if (resume) {
          args.insert(args.end(), {"--resume", m.dir.string()});
        } else {
          if (fs::exists(m.dir)) fs::remove_all(m.dir);  // no checkpoint: start over
          args.insert(args.end(), {"--config", o.config});
          for (const auto& s : overrides) args.insert(args.end(), {"--set", s});
          args.insert(args.end(), {"--set", fmt::format("discount.gamma={}", m.start_gamma),
                                   "--out", m.dir.string()});
        }
        args.insert(args.end(), {"--quiet", "--stop-after-updates", std::to_string(target - m.update)});
        fs::create_directories(m.dir);
        running.emplace(spawn(args, m.dir / "train.log"), todo[next - 1]);
      }
      if (stop_requested() && !signalled) {  // pass the stop on; launch no more
        for (const auto& [pid, m] : running) kill(pid, SIGINT);
        signalled = true;
        next = todo.size();
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0 && running.contains(pid)) {
        Member& m = members[running.at(pid)];
        running.erase(pid);
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        refresh(m);
        // 130 is also how a training stopped by --stop-after-updates ends.
        if (code != exit_code::ok && code != exit_code::interrupted)
          throw std::runtime_error(fmt::format("pbt: member {} failed (exit {}): see {}",
                                               m.dir.filename().string(), code,
                                               (m.dir / "train.log").string()));
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  };

  // The burn-in: pbt.warmup updates, recorded as round -1 (no exploit), so that round 0's
  // scores count only the episodes after it.
  if (pop.warmup > 0) {
    train_to(pop.warmup);
    if (stop_requested()) {
      result.interrupted = true;
      return result;
    }
    const bool recorded =
        std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.round == -1; });
    if (!recorded) {
      for (size_t m = 0; m < members.size(); ++m) {
        refresh(members[m]);
        const double g = member_gamma(members[m]);
        const Row r{-1, members[m].update, static_cast<int64_t>(m), g,
                    round_score(episode_returns(members[m].dir), 0, members[m].episodes),
                    members[m].episodes, -1, g};
        append_row(log, r);
        rows.push_back(r);
      }
    }
  }
  // Rounds: after every pbt.interval updates, until the members have finished.
  for (int64_t round = 0;; ++round) {
    const int64_t target = pop.warmup + (round + 1) * pop.interval;
    train_to(target);
    if (stop_requested()) {
      result.interrupted = true;
      break;
    }
    for (Member& m : members) refresh(m);
    const bool finished = std::all_of(members.begin(), members.end(), [](const Member& m) { return m.finished; });
    const bool done_before = std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.round == round; });
    if (done_before) {
      result.rounds = round + 1;
      if (!finished) continue;
    }
    // Scores over the episodes each member finished since the last round's row.
    std::vector<double> scores, gammas;
    std::vector<int64_t> since(members.size(), 0);
    for (const Row& r : rows)
      if (r.round == round - 1) since[static_cast<size_t>(r.member)] = r.episodes;
    for (size_t m = 0; m < members.size(); ++m) {
      scores.push_back(round_score(episode_returns(members[m].dir), since[m], members[m].episodes));
      gammas.push_back(member_gamma(members[m]));
    }
    if (finished) {  // the end: the best last round is the population's result
      const auto best = std::max_element(scores.begin(), scores.end()) - scores.begin();
      if (!done_before)
        for (size_t m = 0; m < members.size(); ++m)
          append_row(log, {round, members[m].update, static_cast<int64_t>(m), gammas[m],
                           scores[m], members[m].episodes, -1, gammas[m]});
      const Member& b = members[static_cast<size_t>(best)];
      for (const char* f : {"config.toml", "episodes.csv", "updates.csv", "timing.csv"})
        fs::copy_file(b.dir / f, out / f, fs::copy_options::overwrite_existing);
      std::ofstream(out / "population.toml")
          << fmt::format("best_member = {}\nmembers = {}\nrounds = {}\n", best, members.size(), round);
      fs::copy_file(b.dir / "summary.toml", out / "summary.toml",
                    fs::copy_options::overwrite_existing);  // last: the mark of a finished run
      result.best_member = best;
      result.finished = true;
      result.rounds = round;
      break;
    }
    if (done_before) continue;
    Rng rng(config.seed * 0x9e3779b97f4a7c15ULL ^ static_cast<uint64_t>(round + 1) * 0xbf58476d1ce4e5b9ULL);
    const std::vector<discount::Exploit> exploits = discount::exploit_round(scores, gammas, pop, rng);
    std::vector<int64_t> copied(members.size(), -1);
    std::vector<double> next = gammas;
    for (const discount::Exploit& e : exploits) {
      exploit(members[static_cast<size_t>(e.member)], members[static_cast<size_t>(e.source)], e.gamma,
              config.keep_checkpoints);
      copied[static_cast<size_t>(e.member)] = e.source;
      next[static_cast<size_t>(e.member)] = e.gamma;
    }
    for (size_t m = 0; m < members.size(); ++m) {
      const Row r{round, target, static_cast<int64_t>(m), gammas[m], scores[m], members[m].episodes, copied[m], next[m]};
      append_row(log, r);
      rows.push_back(r);
    }
    result.exploits += static_cast<int64_t>(exploits.size());
    result.rounds = round + 1;
    if (o.progress) {
      std::string line = fmt::format("pbt: round {} (update {}):", round, target);
      for (size_t m = 0; m < members.size(); ++m)
        line += fmt::format(" {:.4g}@{:.4f}", scores[m], gammas[m]);
      for (const auto& e : exploits)
        line += fmt::format(" | member {} <- {} at gamma {:.4f}", e.member, e.source, e.gamma);
      fmt::print(stderr, "{}\n", line);
    }
  }
  return result;
}

}  // namespace gammarl::experiments
