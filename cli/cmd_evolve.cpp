// `revolvec evolve CONFIG.toml [--set key=value ...] [--run-dir DIR] [--dry-run]`
// and `revolvec evolve --resume RUN [--set ...]`: creates or reopens a run
// directory, builds the operator, executor and feedback the configuration
// names, and runs the evolution loop with a live view. Exit codes: 0 the run
// finished (or reached its fitness threshold), 2 a configuration, usage or
// I/O error, 3 an LLM cap was reached (resume with a larger cap), 4 the LLM
// endpoint fails for good (a wrong key, model or URL; resume after the
// fix), 130 interrupted (resume continues).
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
  try {
    envs::load_task(c.run.task);
  } catch (const envs::TaskError& e) {
    throw ConfigError(fmt::format("run.task: {}", e.what()));
  }
  if (c.op != OperatorKind::Llm) return;
  if (c.llm.model.empty()) {
    throw ConfigError("llm.model is not set: name the model your endpoint serves (e.g. llm.model = \"gpt-4o\", "
                      "or the name vLLM, llama.cpp or Ollama lists)");
  }
  api_key_from_env(c.llm);
}

// Absolute: trainings may run elsewhere (a Slurm task starts in RUN/slurm).
std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

std::string run_root(const EvolveArgs& args, const RunConfig& c) {
  return absolute(args.run_dir ? *args.run_dir : (fs::path(c.run.directory) / c.run.name).string());
}

// Opens or creates the run; returns its configuration.
RunConfig prepare_run(const EvolveArgs& args, std::unique_ptr<RunDir>& dir, std::optional<RunDb>& db) {
  if (args.resume) {
    dir = std::make_unique<RunDir>(absolute(*args.resume));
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
  std::string root = run_root(args, c);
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
                    : end == LoopEnd::EndpointFailed   ? "stopped: the LLM endpoint fails (see above)"
                                                       : "stopped: an LLM cap was reached (see above)";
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

// The executor's own checks (the Slurm probe); a failure names the fix and
// how to go on with the run, which exists by now.
void prepare_executor(Executor& exec, const std::string& root) {
  try {
    if (std::string note = exec.prepare(); !note.empty()) fmt::print("{}\n", note);
    std::fflush(stdout);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}\n(the run is kept: after the fix, `revolvec evolve --resume {}`, with "
                                         "--set executor.KEY=VALUE if a setting must change)", e.what(), root));
  }
}

// --dry-run: the first generation's trainings as the executor would start
// them (individuals 1..K, each proposal assumed to check on its first try,
// each on its training.seeds_per_individual seeds), and the run's budget.
int dry_run(const EvolveArgs& args) {
  RunConfig c = load_config(*args.config, args.set);
  validate(c);
  RunDir dir(run_root(args, c));
  std::vector<TrainingJob> jobs;
  for (int slot = 0; slot < c.run.individuals; ++slot) {
    Individual ind;
    ind.id = slot + 1;
    ind.slot = slot;
    jobs.push_back(training_job(c, dir, self_path(), ind, 1, warm_arguments(c, {}, true)));
    for (int r = 1; r < c.training.seeds_per_individual; ++r) {
      Evaluation e;
      e.individual = ind.id;
      e.replica = r;
      e.seed = replica_seed(c.run.seed, 0, slot, r);
      e.dir = dir.evaluation_dir(ind.id, eval_purpose_name(EvalPurpose::Seed), r, 1);
      jobs.push_back(evaluation_job(c, dir, self_path(), ind, e));
    }
  }
  std::unique_ptr<Executor> exec = make_executor(c, dir.root(), self_path());
  fmt::print("# revolvec evolve --dry-run: generation 0 of run {} ({} executor); nothing was created or submitted\n{}",
             dir.root(), exec->name(), exec->dry_run(jobs));
  int64_t per_generation = int64_t{c.run.individuals} * c.training.seeds_per_individual;
  int64_t in_run = c.run.generations * per_generation;
  int64_t final = c.run.final_evaluation_seeds > 0 ? int64_t{c.run.final_top_k} * c.run.final_evaluation_seeds : 0;
  int64_t child_steps = warm_starting(c) ? warm_start_steps(c) : c.training.steps;
  int64_t steps = (per_generation + final) * c.training.steps + (in_run - per_generation) * child_steps;
  fmt::print("# the whole run, at most: {} generations x {} individuals x {} seed(s) = {} trainings, then {} x {} = {} "
             "for the final re-evaluation; {} environment steps{} (retries not counted)\n",
             c.run.generations, c.run.individuals, c.training.seeds_per_individual, in_run, c.run.final_top_k,
             c.run.final_evaluation_seeds, final, steps,
             warm_starting(c) ? fmt::format(", every child after generation 0 warm-started for {}", child_steps) : "");
  return 0;
}

}  // namespace

void print_run_keys() { std::cout << run_config_table().help(RunConfig{}); }

int run_evolve(const EvolveArgs& args) {
  if (!args.resume && !args.config) {
    std::cerr << "revolvec evolve: give a configuration file, or --resume RUN\n";
    return 2;
  }
  if (args.dry_run) {
    if (args.resume) {
      std::cerr << "revolvec evolve: --dry-run previews a new run: give its configuration file, not --resume\n";
      return 2;
    }
    try {
      return dry_run(args);
    } catch (const std::exception& e) {
      std::cerr << "revolvec evolve: " << e.what() << "\n";
      return 2;
    }
  }
  std::unique_ptr<RunDir> dir;
  std::optional<RunDb> db;
  try {
    RunConfig c = prepare_run(args, dir, db);
    validate(c);
    std::unique_ptr<Operator> op = make_operator(c, *db);
    std::unique_ptr<Executor> exec = make_executor(c, dir->root(), self_path());
    std::unique_ptr<FeedbackProvider> feedback = make_feedback(c, dir->root());
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    LiveView view(stdout, !args.plain && isatty(STDOUT_FILENO), args.interval);
    LoopHooks hooks{self_path(), [&](const Progress& p) { view.update(p); }, &g_stop};
    fmt::print("evolve: run {} ({} on {}, {} operator, {} feedback, {} generations of {})\n", dir->root(),
               strategy_name(c.run.strategy), c.run.task, operator_name(c.op), feedback_name(c.feedback.mode),
               c.run.generations, c.run.individuals);
    if (c.run.strategy == Strategy::Eureka && c.op == OperatorKind::Offline) {
      fmt::print("evolve: eureka with the offline operator mutates the best program (greedy); Eureka's whole-program "
                 "sampling with reflection needs the LLM operator\n");
    }
    std::fflush(stdout);
    prepare_executor(*exec, dir->root());
    EvolutionLoop loop(c, *dir, *db, *op, *exec, *feedback, hooks);
    LoopEnd end = loop.run();
    view.update(loop.progress(), true);
    view.finish();
    if (!loop.stop_message().empty()) {
      std::cerr << "revolvec evolve: " << loop.stop_message() << "\n"
                << fmt::format("revolvec evolve: the run is kept; after the fix, `revolvec evolve --resume {}`{}\n",
                               dir->root(), end == LoopEnd::BudgetExhausted ? " --set llm.KEY=VALUE with a larger cap" : "");
    }
    print_summary(*db, *dir, end);
    switch (end) {
      case LoopEnd::Stopped: return 130;
      case LoopEnd::BudgetExhausted: return 3;
      case LoopEnd::EndpointFailed: return 4;
      default: return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "revolvec evolve: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
