#include "evolution/run/config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rv::evo {

const char* strategy_name(Strategy s) {
  switch (s) {
    case Strategy::Revolve: return "revolve";
    case Strategy::Eureka: return "eureka";
    case Strategy::MutationOnly: return "mutation-only";
    case Strategy::CrossoverOnly: return "crossover-only";
  }
  return "?";
}

const char* operator_name(OperatorKind k) { return k == OperatorKind::Offline ? "offline" : "llm"; }

const char* feedback_name(FeedbackMode m) {
  switch (m) {
    case FeedbackMode::Auto: return "auto";
    case FeedbackMode::Simulated: return "simulated";
    case FeedbackMode::Human: return "human";
  }
  return "?";
}

const char* rating_name(RatingMethod m) { return m == RatingMethod::Elo ? "elo" : "bradley-terry"; }

namespace {

using namespace rv::config;
using C = RunConfig;

#define FIELD RV_CONFIG_FIELD

// A key read under an old spelling and never written.
KeySpec hidden(KeySpec k) {
  k.hidden = true;
  return k;
}

const double kInf = HUGE_VAL;

std::vector<KeySpec> run_keys() {
  return {
      string<C>(FIELD(run.name), "run name; the run directory is <directory>/<name>"),
      string<C>(FIELD(run.directory), "where run directories are created"),
      string<C>(FIELD(run.task), "a built-in task's name (revolvec tasks) or a task folder's path"),
      hidden(string<C>("run.env", [](auto& c) -> auto& { return c.run.task; }, "")),  // its name before task folders
      choice<C>(FIELD(run.strategy),
                {{"revolve", Strategy::Revolve}, {"eureka", Strategy::Eureka},
                 {"mutation-only", Strategy::MutationOnly}, {"crossover-only", Strategy::CrossoverOnly}},
                "the search: REvolve, Eureka (a greedy loop of reflection on the best), or an ablation"),
      integer<C>(FIELD(run.seed), 0, INT64_MAX, "seeds every random choice of the loop"),
      integer<C>(FIELD(run.generations), 1, 10000, "N, counting the initialisation as generation 0"),
      integer<C>(FIELD(run.individuals), 1, 100000, "K, trainings per generation"),
      integer<C>(FIELD(run.islands), 1, 10000, "I, the sub-populations"),
      number<C>(FIELD(run.mutation_probability), 0, 1, "p_m (revolve; the ablations force 1 or 0)"),
      integer<C>(FIELD(run.island_capacity), 1, 1000000, "members an island keeps; the weakest leaves beyond it"),
      integer<C>(FIELD(run.migration_interval), 0, 10000, "M: migrate after every M-th generation (0: never)"),
      integer<C>(FIELD(run.migrants), 0, 1000, "individuals each island sends per migration"),
      number<C>(FIELD(run.island_temperature), 1e-6, 1e6, "softmax temperature over normalised island averages"),
      number<C>(FIELD(run.parent_temperature), 1e-6, 1e6, "softmax temperature over normalised member fitness"),
      number<C>(FIELD(run.fitness_threshold), -kInf, kInf, "stop once an individual reaches this fitness"),
      integer<C>(FIELD(run.proposal_attempts), 1, 100, "operator calls per slot before the slot is given up"),
      integer<C>(FIELD(run.final_top_k), 0, 1000, "the fittest this many are re-evaluated after the last generation"),
      integer<C>(FIELD(run.final_evaluation_seeds), 0, 1000, "fresh training seeds of each re-evaluation (0: none)"),
      choice<C>("operator.kind", [](auto& c) -> auto& { return c.op; },
                {{"offline", OperatorKind::Offline}, {"llm", OperatorKind::Llm}},
                "who writes the programs: the offline GP operator or an LLM"),
      number<C>(FIELD(offline.random_init_fraction), 0, 1, "share of initial programs from the random generator"),
      number<C>(FIELD(offline.constant_sigma), 0.001, 5, "log-normal spread of constant perturbations"),
  };
}

std::vector<KeySpec> llm_keys() {
  return {
      string<C>(FIELD(llm.base_url), "the OpenAI-compatible endpoint (its /chat/completions is called)"),
      string<C>(FIELD(llm.model), "the model name the endpoint knows (required with operator.kind = \"llm\")",
                may_be_empty()),
      string<C>(FIELD(llm.api_key_env), "environment variable holding the key (\"\": send none)", may_be_empty()),
      optional_number<C>(FIELD(llm.temperature), 0, 2, "sampling temperature (unset: the model family's default)"),
      optional_number<C>(FIELD(llm.top_p), 0, 1, "nucleus sampling"),
      optional_integer<C>(FIELD(llm.seed), 0, INT64_MAX, "the endpoint's sampling seed, where it has one"),
      optional_integer<C>(FIELD(llm.max_tokens), 1, 10000000, "room for one reply (unset: the family's default)"),
      optional_string<C>(FIELD(llm.token_limit_field), "the field the room is sent in (unset: by family)",
                         {"max_tokens", "max_completion_tokens"}),
      optional_string<C>(FIELD(llm.reasoning_effort), "reasoning models' effort", {"minimal", "low", "medium", "high"}),
      table<C>(FIELD(llm.extra), "more request fields, sent as they are (e.g. { top_k = 20 })"),
      integer<C>(FIELD(llm.max_tokens_cap), 1, 10000000, "a reply cut off by the token limit gets twice the room, up to this"),
      integer<C>(FIELD(llm.concurrency), 1, 256, "proposals of a generation requested at once"),
      number<C>(FIELD(llm.timeout_seconds), 0.01, 86400, "one request, whole"),
      number<C>(FIELD(llm.connect_timeout_seconds), 0.01, 3600, "connecting to the endpoint"),
      integer<C>(FIELD(llm.retries), 0, 100, "extra attempts on 429, 5xx and network errors"),
      number<C>(FIELD(llm.backoff_seconds), 0, 3600, "first retry delay; doubles, with jitter"),
      number<C>(FIELD(llm.backoff_max_seconds), 0, 86400, "longest retry delay (Retry-After included)"),
      integer<C>(FIELD(llm.fail_fast_after), 1, 1000, "the same error on this many requests in a row stops the run"),
      integer<C>(FIELD(llm.max_calls), 1, 100000000, "HTTP attempts per run (retries and repairs count)"),
      integer<C>(FIELD(llm.max_total_tokens), 1, INT64_MAX, "prompt + completion tokens per run"),
      number<C>(FIELD(llm.price_per_million_input), 0, 1e6, "money per million prompt tokens"),
      number<C>(FIELD(llm.price_per_million_output), 0, 1e6, "money per million completion tokens"),
      number<C>(FIELD(llm.max_cost), 0, kInf, "cap on the run's LLM cost, in the prices' money"),
      integer<C>(FIELD(llm.repair_rounds), 0, 20, "R: requests after a reply whose program is rejected"),
      boolean<C>(FIELD(prompts.show_fitness_definition), "auto feedback: state the fitness formula in the prompts"),
      number<C>(FIELD(prompts.still_threshold), 0, 1, "a component whose spread is below this share of its size hardly moves"),
      integer<C>(FIELD(prompts.max_checkpoints), 1, 100, "checkpoints of component statistics shown per component"),
  };
}

std::string sbatch_option_problem(const std::string& o) {
  if (o.empty() || o[0] != '-' || o.find_first_of("\n\r") != std::string::npos) {
    return fmt::format("has `{}`, which is not an sbatch option (write \"--qos=long\")", o);
  }
  return "";
}

std::vector<KeySpec> execution_keys() {
  static const std::regex time(R"(UNLIMITED|INFINITE|(\d+-)?\d+(:\d+){0,2})");
  static const std::regex memory(R"(\d+[KMGT]?)");
  KeySpec legacy = hidden(string<C>("training.executor", [](auto& c) -> auto& { return c.executor.kind; }, ""));
  return {
      strings<C>(FIELD(training.command), "the trainer command line, with {placeholders}"),
      integer<C>(FIELD(training.steps), 1, INT64_MAX, "environment steps per training"),
      integer<C>(FIELD(training.slots), 1, 4096, "trainings at once (local executor)"),
      integer<C>(FIELD(training.threads), 1, 4096, "threads per training"),
      number<C>(FIELD(training.timeout_seconds), 0.01, 1e9, "a training running longer is killed and failed"),
      integer<C>(FIELD(training.retries), 0, 100, "re-runs of a failed training before the individual fails"),
      integer<C>(FIELD(training.seeds_per_individual), 1, 1000, "trainings per individual on derived seeds (fitness: their mean)"),
      choice<C>(FIELD(training.warm_start),
                {{"none", std::string("none")}, {"replay", std::string("replay")},
                 {"replay+weights", std::string("replay+weights")}},
                "children start from their parents' relabelled replay (and networks), or cold"),
      integer<C>(FIELD(training.warm_start_steps), 0, INT64_MAX, "a warm-started child's environment steps (0: half of training.steps)"),
      integer<C>(FIELD(training.warm_start_refit_updates), 0, INT64_MAX,
                 "replay+weights: value updates on the relabelled replay before any policy update"),
      integer<C>(FIELD(training.replay_keep_bytes), 1, INT64_MAX,
                 "the most of its newest transitions each individual keeps for its children"),
      legacy,
      choice<C>(FIELD(executor.kind), {{"local", std::string("local")}, {"slurm", std::string("slurm")}},
                "where trainings run: child processes or Slurm job arrays"),
      string<C>(FIELD(executor.partition), "sbatch --partition (\"\": the cluster's default)", may_be_empty()),
      string<C>(FIELD(executor.account), "sbatch --account (\"\": your default)", may_be_empty()),
      string<C>(FIELD(executor.time_limit), "sbatch --time (\"\": training.timeout_seconds in minutes)",
                {true, time, "a Slurm time such as \"90\", \"4:00:00\" or \"1-12:00:00\"", true}),
      integer<C>(FIELD(executor.cpus_per_task), 0, 4096, "sbatch --cpus-per-task (0: training.threads)"),
      string<C>(FIELD(executor.memory_per_task), "sbatch --mem (\"\": the cluster's default)",
                {true, memory, "a Slurm size such as \"4G\" or \"500M\"", true}),
      strings<C>(FIELD(executor.sbatch_options), "more sbatch options, e.g. [\"--qos=long\"]", true,
                 sbatch_option_problem),
      integer<C>(FIELD(executor.resubmissions), 0, 100, "a task the cluster lost is resubmitted this often"),
      number<C>(FIELD(executor.poll_seconds), 0.01, 3600, "how often squeue is asked"),
      boolean<C>(FIELD(executor.probe), "at start, a tiny job checks a node can write the run directory"),
      number<C>(FIELD(executor.probe_timeout_seconds), 0, 86400, "how long the loop waits for the probe"),
  };
}

std::vector<KeySpec> feedback_keys() {
  return {
      choice<C>(FIELD(feedback.mode),
                {{"auto", FeedbackMode::Auto}, {"simulated", FeedbackMode::Simulated}, {"human", FeedbackMode::Human}},
                "where fitness and feedback come from"),
      number<C>(FIELD(feedback.noise), 1e-9, 1e9, "simulated: Bradley-Terry scale on the automatic fitness"),
      number<C>(FIELD(feedback.tie_weight), 0, 100, "simulated: Davidson's tie parameter (0: no ties)"),
      number<C>(FIELD(feedback.aspect_noise), 1e-6, 1e6, "simulated: logistic scale of an aspect tick around 0.5"),
      integer<C>(FIELD(feedback.comparisons), 1, 1000, "judgements per new individual"),
      choice<C>(FIELD(feedback.rating), {{"elo", RatingMethod::Elo}, {"bradley-terry", RatingMethod::BradleyTerry}},
                "simulated and human: how judgements become fitness"),
      number<C>(FIELD(feedback.poll_seconds), 0.01, 3600, "human: how often the loop looks for a closed round"),
      boolean<C>(FIELD(feedback.render_videos), "human: render each trajectory to a .webm for the page"),
  };
}

#undef FIELD

}  // namespace

const config::Table<RunConfig>& run_config_table() {
  static const config::Table<RunConfig> table = [] {
    std::vector<KeySpec> keys;
    for (auto part : {run_keys, llm_keys, execution_keys, feedback_keys}) {
      for (KeySpec& k : part()) keys.push_back(std::move(k));
    }
    return config::Table<RunConfig>(std::move(keys));
  }();
  return table;
}

namespace {

// What no single key's bounds can say.
void check_combinations(const RunConfig& c, const std::string& name) {
  const std::vector<std::string>& cmd = c.training.command;
  if (c.training.warm_start != "none" && std::find(cmd.begin(), cmd.end(), "{warm_start}") == cmd.end()) {
    throw ConfigError(fmt::format(
        "{}: training.warm_start = \"{}\" needs \"{{warm_start}}\" as an argument of training.command: that is where "
        "the loop puts the trainer's --warm-from and --set warm_start.* arguments (docs/evolution.md, "
        "\"Warm-started children\")",
        name, c.training.warm_start));
  }
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  RunConfig c;
  run_config_table().read(c, text, name, overrides);
  check_combinations(c, name);
  return c;
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  RunConfig c;
  run_config_table().read_file(c, path, overrides);
  check_combinations(c, path);
  return c;
}

int64_t warm_start_steps(const RunConfig& c) {
  return c.training.warm_start_steps > 0 ? c.training.warm_start_steps : std::max<int64_t>(1, c.training.steps / 2);
}

std::string config_to_toml(const RunConfig& c) {
  return run_config_table().to_toml(c, "# The resolved configuration of this run (revolvec evolve --resume reads it).\n");
}

}  // namespace rv::evo
