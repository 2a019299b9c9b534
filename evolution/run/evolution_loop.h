// Algorithm 1 of the paper as a resumable state machine over the run
// database. Each generation goes through four phases, each of which can be
// interrupted at any point and redone from what the database holds:
//   proposing  the operator fills the generation's K slots (initialisation
//              for generation 0, else mutation or crossover per the
//              strategy, or Eureka's reflection on the best); a slot whose
//              program never checks (or repeats one the run has: the
//              ProgramIndex) is retried up to `proposal_attempts` times,
//              each attempt recorded; slots are filled
//              `Operator::concurrency()` at a time;
//   training   every proposed individual is trained through the executor;
//              results are read and validated, failures recorded (and
//              retried up to `training.retries`);
//   rating     the feedback provider turns results (or human judgements)
//              into fitness and feedback;
//   selecting  selection, eviction and migration in one transaction, which
//              also marks the generation done.
// With training.seeds_per_individual = S > 1 an individual is trained S
// times on derived seeds (its own training and S - 1 evaluation rows) and
// its automatic fitness is the mean. After the last generation the fittest
// run.final_top_k are trained again on run.final_evaluation_seeds fresh
// seeds, and the run's best is named by that mean (run_summary.h).
// Every random choice comes from a stream keyed by its place (sampling.h),
// so a resumed run continues exactly as an uninterrupted one would.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "evolution/execute/executor.h"
#include "evolution/feedback/feedback_provider.h"
#include "evolution/operators/operator.h"
#include "evolution/run/config.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

// A snapshot for the live view.
struct Progress {
  int generation = 0, generations = 0;
  std::string phase;
  int proposed = 0, invalid = 0, training = 0, queued = 0, trained = 0, failed = 0;
  struct Island {
    int island = 0, members = 0;
    double best = 0, mean = 0;
  };
  std::vector<Island> islands;
  std::optional<double> best;
  int64_t best_id = 0;
  int64_t llm_calls = 0, llm_tokens = 0, llm_estimated_tokens = 0;
  double llm_cost = 0, generation_llm_cost = 0, last_call_cost = 0;
  bool priced = false;  // llm.price_per_million_* are set, so costs mean something
  std::string waiting;  // e.g. the open feedback round
};

struct LoopHooks {
  std::string revolvec_path;  // what {revolvec} in the training command becomes
  std::function<void(const Progress&)> progress;  // called on every change (and every few seconds)
  const std::atomic<bool>* stop = nullptr;        // set by a signal handler: stop cleanly
};

enum class LoopEnd { Finished, ThresholdReached, Stopped, BudgetExhausted, EndpointFailed };

class EvolutionLoop {
 public:
  EvolutionLoop(const RunConfig& config, RunDir& dir, RunDb& db, Operator& op, Executor& executor,
                FeedbackProvider& feedback, LoopHooks hooks);
  LoopEnd run();
  Progress progress() const;
  // Why the loop stopped early (the cap, or the endpoint's failure).
  const std::string& stop_message() const { return stop_message_; }

 private:
  void recover();
  bool propose(int g);   // false: stopped (signal, an LLM cap, the endpoint failed)
  bool fill_slot(int g, int slot, int first_attempt, ProgramIndex& known);
  Individual store_proposal(int g, int slot, int attempt, int island, const OperatorRequest& r, const Proposal& p);
  void known_programs(ProgramIndex& known) const;  // every program of the run that is not invalid
  LoopEnd evolve();      // the generations
  bool train(int g);     // false: stopped
  bool rate(int g);      // false: stopped
  void select(int g);
  bool threshold_reached() const;
  void write_best();

  OperatorRequest request_for(int g, int slot, int attempt, int& island);
  ParentInfo parent_info(int64_t id) const;
  TrainingJob job_for(Individual& ind);
  void write_transcript(const Individual& ind);
  void finish_training(const JobEnd& end);
  bool drain();          // polls the executor until every job ended; false: stopped
  // Trainings beyond an individual's own (loop_evaluations.cpp).
  void add_seed_rows(int g);
  void submit_pending(const std::vector<Evaluation>& rows);
  TrainingJob start_evaluation(Evaluation& e);
  void finish_evaluation(const JobEnd& end);
  void recover_evaluations();
  void average_seeds(int g);
  bool reevaluate();     // false: stopped
  std::vector<Evaluation> pending_of(const std::vector<int64_t>& individuals, EvalPurpose purpose) const;
  std::vector<int64_t> usable_parents(const Individual& child) const;  // loop_warm_start.cpp
  std::vector<std::string> warm_arguments(const Individual& ind, bool keep) const;
  void remove_unused_experience();
  bool stopping() const { return hooks_.stop && hooks_.stop->load(); }
  void report();

  const RunConfig& c_;
  RunDir& dir_;
  RunDb& db_;
  Operator& op_;
  Executor& exec_;
  FeedbackProvider& feedback_;
  LoopHooks hooks_;
  int current_ = 0;
  std::string phase_ = "starting";
  std::mutex report_mutex_;           // proposals report from several threads
  std::atomic<bool> halt_{false};     // a proposal asked the loop to stop
  std::optional<LoopEnd> halt_reason_;
  std::string stop_message_;
};

// The training seed of an individual (the same on every retry and resume).
uint64_t training_seed(uint64_t run_seed, int generation, int slot);

// Why a training in `dir` did not count: how it ended, what its result
// file says, and the last lines of its log.
std::string training_failure(const JobEnd& end, const std::string& dir, const std::string& task, int64_t steps,
                             uint64_t seed);

// The seed of an individual's replica r: r = 0 is its own training's
// (training_seed), r > 0 its further fitness seeds.
uint64_t replica_seed(uint64_t run_seed, int generation, int slot, int replica);
// The r-th fresh seed of an individual's final re-evaluation (a stream
// apart from every training seed of the run).
uint64_t final_seed(uint64_t run_seed, int generation, int slot, int replica);

// Whether children start from their parents' experience (training.warm_start).
bool warm_starting(const RunConfig& config);
// The environment steps of `ind`'s trainings: training.steps, or the warm
// start's when it starts from parents. The final re-evaluation's are
// always training.steps.
int64_t training_steps(const RunConfig& config, const Individual& ind);

// What "{warm_start}" in training.command becomes: with keep, the trainer
// keeps its experience for children; with parents' training directories,
// it starts from theirs. Nothing when training.warm_start is "none".
std::vector<std::string> warm_arguments(const RunConfig& config, const std::vector<std::string>& parent_dirs, bool keep);

// The training of an evaluation row's current attempt (its dir). `warm`:
// what "{warm_start}" becomes (EvolutionLoop::warm_arguments).
TrainingJob evaluation_job(const RunConfig& config, const RunDir& dir, const std::string& revolvec,
                           const Individual& ind, const Evaluation& e, std::vector<std::string> warm = {});

// The training of `ind`'s attempt `attempt` (1-based): the rendered
// command, its directory and log. Creates nothing.
TrainingJob training_job(const RunConfig& config, const RunDir& dir, const std::string& revolvec,
                         const Individual& ind, int attempt, std::vector<std::string> warm = {});

}  // namespace rv::evo
