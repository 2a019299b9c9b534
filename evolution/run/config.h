// The configuration of an evolution run, read from a TOML file.
//
// One struct per TOML table, one field per key, each with its default (the
// paper's settings where the paper has one). The keys are declared once, in
// run_config_table() (config.cpp), with the project's one configuration
// mechanism (compiler/support/config_table.h): `load_config` rejects unknown
// keys, wrong types and out-of-range values with the file position and the
// nearest valid keys, `--set key=value` overrides get the same checks, and
// the resolved configuration written into the run directory (which
// `--resume` reads back) comes from the same table.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/support/config_table.h"

namespace rv::evo {

using ConfigError = config::ConfigError;

enum class Strategy { Revolve, Eureka, MutationOnly, CrossoverOnly };
enum class OperatorKind { Offline, Llm };
enum class FeedbackMode { Auto, Simulated, Human };
enum class RatingMethod { Elo, BradleyTerry };

const char* strategy_name(Strategy s);
const char* operator_name(OperatorKind k);
const char* feedback_name(FeedbackMode m);
const char* rating_name(RatingMethod m);

struct RunSection {
  std::string name = "run";             // run name; the run directory is <directory>/<name>
  std::string directory = "runs";       // where run directories are created
  std::string task = "loop";            // a built-in task's name or a task folder's path (docs/tasks.md)
  Strategy strategy = Strategy::Revolve;
  uint64_t seed = 0;                    // seeds every random choice of the loop
  int generations = 7;                  // N, counting the initialisation as generation 0
  int individuals = 16;                 // K, trainings per generation
  int islands = 13;                     // I
  double mutation_probability = 0.5;    // p_m (revolve; the ablations force 1 or 0)
  int island_capacity = 8;              // members an island keeps; the weakest leaves beyond it
  int migration_interval = 2;           // M: migrate after every M-th generation (0: never)
  int migrants = 1;                     // individuals each island sends per migration
  double island_temperature = 0.5;      // softmax temperature over normalised island averages
  double parent_temperature = 0.5;      // softmax temperature over normalised member fitness
  double fitness_threshold = std::numeric_limits<double>::infinity();  // stop once reached
  int proposal_attempts = 3;            // operator calls per slot before the slot is given up
  int final_top_k = 3;                  // after the last generation, the fittest this many are re-evaluated (0: none)
  int final_evaluation_seeds = 5;       // fresh training seeds each of them is re-evaluated on
};

struct OfflineSection {
  double random_init_fraction = 0.25;   // share of initial programs from the random generator
  double constant_sigma = 0.5;          // log-normal spread of constant perturbations
};

// The LLM endpoint and what each request carries (docs/evolution.md, "Using
// a real endpoint"). Request parameters are sent only when set; an unset one
// takes the default of the model's family (evolution/llm/request_shape.h)
// or is left out.
struct LlmSection {
  std::string base_url = "https://api.openai.com/v1";  // OpenAI-compatible endpoint
  std::string model;                    // required with operator.kind = "llm"
  std::string api_key_env = "OPENAI_API_KEY";  // environment variable holding the key ("" none)
  std::optional<double> temperature;    // unset: the family's default (none for reasoning models)
  std::optional<double> top_p;
  std::optional<int64_t> seed;
  std::optional<int64_t> max_tokens;    // room for one reply; unset: the family's default
  std::optional<std::string> token_limit_field;  // max_tokens | max_completion_tokens (unset: by family)
  std::optional<std::string> reasoning_effort;   // minimal | low | medium | high (unset: not sent)
  nlohmann::json extra = nlohmann::json::object();  // more request fields, passed through as they are
  int64_t max_tokens_cap = 32768;       // a reply cut off by the token limit gets twice the room next time, up to this
  int concurrency = 1;                  // proposals of a generation requested at once
  double timeout_seconds = 120;         // whole request
  double connect_timeout_seconds = 10;
  int retries = 4;                      // extra attempts on 429, 5xx and network errors
  double backoff_seconds = 1.0;         // first retry delay; doubles, with jitter
  double backoff_max_seconds = 30;
  int fail_fast_after = 3;              // the same error on this many requests in a row stops the run
  int max_calls = 1000;                 // HTTP attempts per run: retries, repairs and pings included
  int64_t max_total_tokens = 5000000;   // prompt + completion tokens per run
  double price_per_million_input = 0;   // money per million prompt tokens (for the cost shown and capped)
  double price_per_million_output = 0;  // money per million completion tokens
  double max_cost = std::numeric_limits<double>::infinity();  // cap on the run's LLM cost
  int repair_rounds = 2;                // R: requests after a reply whose program is rejected
};

// What the prompts show the LLM beyond the task and the parents.
struct PromptsSection {
  bool show_fitness_definition = false; // auto feedback: state the fitness formula (the paper's prompts do not)
  double still_threshold = 0.05;        // a component "hardly moves" when its spread is below this share of its size
  int max_checkpoints = 8;              // component statistics: checkpoints shown per component
};

struct TrainingSection {
  std::vector<std::string> command = {"{revolvec}", "train", "{program}", "--task", "{task}",
                                      "--steps", "{steps}", "--seed", "{seed}", "--out", "{out}",
                                      "--threads", "{threads}", "{warm_start}"};
  int64_t steps = 100000;               // environment steps per training
  int slots = 1;                        // trainings at once (local executor)
  int threads = 1;                      // threads per training
  double timeout_seconds = 86400;       // a training running longer is killed and failed
  int retries = 0;                      // re-runs of a failed training before the individual fails
  int seeds_per_individual = 1;         // trainings per individual on derived seeds; fitness is their mean
  std::string warm_start = "none";      // none | replay | replay+weights: children start from their parents' experience
  int64_t warm_start_steps = 0;         // a warm-started child's environment steps (0: half of training.steps)
  int64_t warm_start_refit_updates = 1000;  // replay+weights: value updates on the relabelled replay before any policy update
  int64_t replay_keep_bytes = 256 << 20;    // the most of its newest transitions each individual keeps for children
};

// Where trainings run: "local" (child processes of the loop, at most
// training.slots at once) or "slurm" (one job array per generation on a
// Slurm cluster; docs/evolution.md, Executors). The other keys are sbatch's.
struct ExecutorSection {
  std::string kind = "local";           // local | slurm
  std::string partition;                // sbatch --partition ("": the cluster's default)
  std::string account;                  // --account ("": the user's default)
  std::string time_limit;               // --time in Slurm's format ("": training.timeout_seconds, in minutes)
  int cpus_per_task = 0;                // --cpus-per-task (0: training.threads)
  std::string memory_per_task;          // --mem, e.g. "4G" ("": the cluster's default)
  std::vector<std::string> sbatch_options;  // more sbatch options, e.g. ["--qos=long", "--gres=gpu:1"]
  int resubmissions = 2;                // a task the cluster lost (node failure, vanished) is resubmitted this often
  double poll_seconds = 10;             // how often squeue is asked
  bool probe = true;                    // at start, a tiny job checks a node can write the run directory
  double probe_timeout_seconds = 300;   // how long the loop waits for the probe before going on without it
};

struct FeedbackSection {
  FeedbackMode mode = FeedbackMode::Auto;
  double noise = 0.1;                   // simulated: Bradley-Terry scale on the automatic fitness
  double tie_weight = 0.5;              // simulated: Davidson's tie parameter (0: no ties)
  double aspect_noise = 0.1;            // simulated: logistic scale of an aspect tick around a score of 0.5
  int comparisons = 4;                  // per new individual (simulated: drawn; human: the pair
                                        // schedule's Q, at least this many judgements each)
  RatingMethod rating = RatingMethod::Elo;  // simulated, human: "elo" or "bradley-terry"
  double poll_seconds = 2;              // human: how often the loop looks for a closed round
  bool render_videos = true;            // human: render each trajectory to a .webm for the page
};

struct RunConfig {
  RunSection run;
  OfflineSection offline;
  OperatorKind op = OperatorKind::Offline;  // [operator] kind
  LlmSection llm;
  PromptsSection prompts;
  TrainingSection training;
  ExecutorSection executor;
  FeedbackSection feedback;
};

// Reads `path` and applies `overrides` ("section.key=value"; the value is
// TOML, or a bare string). Throws ConfigError with every problem found.
RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides = {});
RunConfig parse_config(const std::string& text, const std::string& name,
                       const std::vector<std::string>& overrides = {});

// The environment steps of a warm-started child's training.
int64_t warm_start_steps(const RunConfig& config);

// The configuration as TOML text that parse_config reads back unchanged.
std::string config_to_toml(const RunConfig& config);

// The one table of every key (docs/evolution.md lists them all; a test
// holds the docs to it).
const config::Table<RunConfig>& run_config_table();

}  // namespace rv::evo
