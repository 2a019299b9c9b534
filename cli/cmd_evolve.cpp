// `revolvec evolve CONFIG.toml [--set key=value ...] [--run-dir DIR]` and
// `revolvec evolve --resume RUN [--set ...]`: creates or reopens a run
// directory, builds the operator, executor and feedback the configuration
// names, and runs the evolution loop with a live view. Exit codes: 0 the run
// finished (or reached its fitness threshold), 2 a configuration, usage or
// I/O error, 3 the LLM budget ran out (resume with a larger cap), 130
// interrupted (resume continues).
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "cli/evolve_commands.h"
#include "envs/registry.h"
#include "evolution/execute/executor.h"
#include "evolution/feedback/feedback_provider.h"
#include "evolution/llm/chat_client.h"
#include "evolution/operators/make_operator.h"
#include "evolution/run/config.h"
#include "evolution/run/evolution_loop.h"
#include "evolution/run/live_view.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"

namespace rv::cli {

namespace {

namespace fs = std::filesystem;
using namespace rv::evo;

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

std::string self_path() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("revolvec") : p.string();
}

// What must hold before a run directory is created: a known environment and,
// for the LLM operator, its key.
void validate(const RunConfig& c) {
  if (!envs::find_env(c.run.env)) {
    throw ConfigError(fmt::format("run.env `{}` is not an environment ({})", c.run.env, envs::env_names()));
  }
  if (c.op == OperatorKind::Llm) api_key_from_env(c.llm);
}

// Opens or creates the run; returns its configuration.
RunConfig prepare_run(const EvolveArgs& args, std::unique_ptr<RunDir>& dir, std::optional<RunDb>& db) {
  if (args.resume) {
    dir = std::make_unique<RunDir>(*args.resume);
    dir->lock();
    db.emplace(RunDb::open(dir->db_path()));
    RunConfig c = parse_config(db->meta("config"), dir->config_path(), args.set);
    if (!args.set.empty()) {
      db->db().transaction([&] {
        db->set_meta("config", config_to_toml(c));
        db->log(-1, 0, "config", fmt::format("resumed with --set {}", fmt::join(args.set, " ")));
      });
      write_file_atomic(dir->config_path(), config_to_toml(c));
    }
    return c;
  }
  RunConfig c = load_config(*args.config, args.set);
  validate(c);
  std::string root = args.run_dir ? *args.run_dir : (fs::path(c.run.directory) / c.run.name).string();
  dir = std::make_unique<RunDir>(root);
  if (fs::exists(dir->db_path())) {
    throw std::runtime_error(fmt::format("the run {} exists already: resume it with `revolvec evolve --resume {}` "
                                         "or choose another run.name or --run-dir", dir->root(), root));
  }
  fs::create_directories(dir->root());
  dir->lock();
  db.emplace(RunDb::create(dir->db_path(), config_to_toml(c)));
  write_file_atomic(dir->config_path(), config_to_toml(c));
  return c;
}

void print_summary(RunDb& db, const RunDir& dir, LoopEnd end) {
  const char* how = end == LoopEnd::Finished           ? "finished"
                    : end == LoopEnd::ThresholdReached ? "reached the fitness threshold"
                    : end == LoopEnd::Stopped          ? "interrupted (resume with --resume)"
                                                       : "stopped: the LLM call or token budget ran out";
  std::optional<Individual> best;
  for (Individual& i : db.all()) {
    if (i.status == Status::Rated && i.fitness && (!best || *i.fitness > *best->fitness)) best = std::move(i);
  }
  fmt::print("evolve: run {} {}\n", dir.root(), how);
  if (best) {
    fmt::print("evolve: best individual {} (generation {}, {}), fitness {:.6g}; program in {}\n", best->id,
               best->generation, best->op, *best->fitness, dir.best_path());
    if (!best->train_dir.empty()) fmt::print("evolve: its training: {}\n", best->train_dir);
  }
}

}  // namespace

int run_evolve(const EvolveArgs& args) {
  if (!args.resume && !args.config) {
    std::cerr << "revolvec evolve: give a configuration file, or --resume RUN\n";
    return 2;
  }
  std::unique_ptr<RunDir> dir;
  std::optional<RunDb> db;
  try {
    RunConfig c = prepare_run(args, dir, db);
    validate(c);
    std::unique_ptr<Operator> op = make_operator(c, *db);
    std::unique_ptr<Executor> exec = make_executor(c.training);
    std::unique_ptr<FeedbackProvider> feedback = make_feedback(c, dir->root());
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    LiveView view(stdout, !args.plain && isatty(STDOUT_FILENO), args.interval);
    LoopHooks hooks{self_path(), [&](const Progress& p) { view.update(p); }, &g_stop};
    fmt::print("evolve: run {} ({} on {}, {} operator, {} feedback, {} generations of {})\n", dir->root(),
               strategy_name(c.run.strategy), c.run.env, operator_name(c.op), feedback_name(c.feedback.mode),
               c.run.generations, c.run.individuals);
    std::fflush(stdout);
    EvolutionLoop loop(c, *dir, *db, *op, *exec, *feedback, hooks);
    LoopEnd end = loop.run();
    view.update(loop.progress(), true);
    view.finish();
    print_summary(*db, *dir, end);
    return end == LoopEnd::Stopped ? 130 : end == LoopEnd::BudgetExhausted ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "revolvec evolve: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
