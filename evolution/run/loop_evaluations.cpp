// The loop's trainings beyond an individual's own (evaluation.h): further
// fitness seeds during a generation, and the final re-evaluation after the
// last. Each row is trained through the executor like any training, in a
// fresh directory per attempt, retried `training.retries` times, and found
// again (reattached, or read from its directory) by a resumed loop.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "envs/registry.h"
#include "envs/task/training_result.h"
#include "evolution/run/evolution_loop.h"
#include "evolution/store/run_summary.h"

namespace rv::evo {

namespace fs = std::filesystem;

namespace {

// A further seed trains as its individual does (warm or cold); the final
// re-evaluation always cold, for training.steps.
int64_t evaluation_steps(const RunConfig& c, const Individual& ind, const Evaluation& e) {
  return e.purpose == EvalPurpose::Final ? c.training.steps : training_steps(c, ind);
}

}  // namespace

TrainingJob evaluation_job(const RunConfig& c, const RunDir& dir, const std::string& revolvec, const Individual& ind,
                           const Evaluation& e, std::vector<std::string> warm) {
  CommandValues v{revolvec, dir.program_path(ind.id), envs::load_task(c.run.task)->reference(), e.dir,
                  evaluation_steps(c, ind, e), ind.id, e.seed, c.training.threads, std::move(warm)};
  return {ind.id, render_command(c.training.command, v), e.dir, (fs::path(e.dir) / "train.log").string(),
          c.training.timeout_seconds, e.id};
}

namespace {

Evaluation new_row(int64_t individual, EvalPurpose purpose, int replica, uint64_t seed) {
  Evaluation e;
  e.individual = individual;
  e.purpose = purpose;
  e.replica = replica;
  e.seed = seed;
  return e;
}

}  // namespace

void EvolutionLoop::add_seed_rows(int g) {
  if (c_.training.seeds_per_individual <= 1) return;
  for (const Individual& ind : db_.generation(g)) {
    if (ind.status == Status::Invalid || ind.status == Status::Failed) continue;
    for (int r = 1; r < c_.training.seeds_per_individual; ++r) {
      db_.add_evaluation(new_row(ind.id, EvalPurpose::Seed, r, replica_seed(c_.run.seed, ind.generation, ind.slot, r)));
    }
  }
}

std::vector<Evaluation> EvolutionLoop::pending_of(const std::vector<int64_t>& individuals, EvalPurpose purpose) const {
  std::vector<Evaluation> out;
  for (int64_t id : individuals) {
    for (Evaluation& e : db_.evaluations_of(id, purpose)) {
      if (e.status == EvalStatus::Pending) out.push_back(std::move(e));
    }
  }
  return out;
}

TrainingJob EvolutionLoop::start_evaluation(Evaluation& e) {
  Individual ind = *db_.find(e.individual);
  ++e.attempts;
  e.dir = dir_.evaluation_dir(ind.id, eval_purpose_name(e.purpose), e.replica, e.attempts);
  std::error_code ec;
  fs::remove_all(e.dir, ec);
  fs::create_directories(e.dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", e.dir, ec.message()));
  std::vector<std::string> warm = e.purpose == EvalPurpose::Seed ? warm_arguments(ind, false) : std::vector<std::string>{};
  TrainingJob job = evaluation_job(c_, dir_, hooks_.revolvec_path, ind, e, std::move(warm));
  e.status = EvalStatus::Training;
  e.handle.clear();
  db_.update_evaluation(e);
  db_.log(ind.generation, ind.id, eval_purpose_name(e.purpose),
          fmt::format("{} {} attempt {} (seed {}): {}", eval_purpose_name(e.purpose), e.replica, e.attempts, e.seed,
                      fmt::join(job.argv, " ")));
  return job;
}

void EvolutionLoop::submit_pending(const std::vector<Evaluation>& rows) {
  if (rows.empty()) return;
  std::vector<Evaluation> started = rows;
  std::vector<TrainingJob> jobs;
  for (Evaluation& e : started) jobs.push_back(start_evaluation(e));
  std::vector<std::string> handles = exec_.submit(jobs);
  for (std::size_t k = 0; k < started.size() && k < handles.size(); ++k) {
    if (handles[k].empty()) continue;
    started[k].handle = handles[k];
    db_.update_evaluation(started[k]);
  }
}

void EvolutionLoop::finish_evaluation(const JobEnd& end) {
  std::optional<Evaluation> found = db_.find_evaluation(end.evaluation);
  if (!found || found->status != EvalStatus::Training) return;  // a stale job of an earlier attempt
  Evaluation e = *found;
  Individual ind = *db_.find(e.individual);
  envs::ResultCheck check =
      envs::read_training_result(e.dir, envs::load_task(c_.run.task)->name(), evaluation_steps(c_, ind, e), e.seed);
  if (end.kind == EndKind::Exited && end.exit_code == 0 && check.result) {
    e.status = EvalStatus::Trained;
    e.fitness = check.result->fitness;
    e.error.clear();
    db_.update_evaluation(e);
    db_.log(ind.generation, ind.id, "trained",
            fmt::format("{} {} (seed {}): fitness {:.4g} in {:.1f} s", eval_purpose_name(e.purpose), e.replica,
                        e.seed, *e.fitness, end.wall_seconds));
    return;
  }
  e.error = training_failure(end, e.dir, c_.run.task, evaluation_steps(c_, ind, e), e.seed);
  ++e.failures;
  bool retry = e.failures <= c_.training.retries;
  e.status = retry ? EvalStatus::Pending : EvalStatus::Failed;
  db_.update_evaluation(e);
  db_.log(ind.generation, ind.id, retry ? "retry" : "failed",
          fmt::format("{} {} (seed {}): {}", eval_purpose_name(e.purpose), e.replica, e.seed, e.error));
  if (retry) submit_pending({e});
}

// A row that was training when the loop stopped: the executor may still
// know it; else its directory may hold a finished result; else it is
// trained again.
void EvolutionLoop::recover_evaluations() {
  std::string task = envs::load_task(c_.run.task)->name();
  for (Evaluation& e : db_.evaluations()) {
    if (e.status != EvalStatus::Training) continue;
    Individual ind = *db_.find(e.individual);
    if (exec_.reattach(evaluation_job(c_, dir_, hooks_.revolvec_path, ind, e), e.handle)) continue;
    envs::ResultCheck check = envs::read_training_result(e.dir, task, evaluation_steps(c_, ind, e), e.seed);
    if (check.result) {
      e.status = EvalStatus::Trained;
      e.fitness = check.result->fitness;
    } else {
      e.status = EvalStatus::Pending;
    }
    db_.update_evaluation(e);
    db_.log(ind.generation, ind.id, "resume",
            fmt::format("{} {} attempt {} was in flight when the loop stopped: {}", eval_purpose_name(e.purpose),
                        e.replica, e.attempts, check.result ? "its result was complete" : "trained again"));
  }
}

// The automatic fitness of an individual trained on several seeds is the
// mean over the seeds that trained (its own training first). Recomputed
// from the results each time, so a resumed loop arrives at the same value.
void EvolutionLoop::average_seeds(int g) {
  if (c_.training.seeds_per_individual <= 1) return;
  for (Individual& ind : db_.generation(g)) {
    if (ind.status != Status::Trained) continue;
    std::vector<double> values = seed_fitness(db_, ind);
    if (values.empty()) continue;
    MeanInterval m = bootstrap_mean(values, 0.9, 0, 0);  // mean and sd only: no resampling
    if (ind.raw_fitness && *ind.raw_fitness == m.mean) continue;
    ind.raw_fitness = m.mean;
    db_.db().transaction([&] {
      db_.update(ind);
      db_.log(g, ind.id, "seeds",
              fmt::format("fitness {:.4g} over {} of {} seeds (sd {:.3g}, range {:.4g} to {:.4g})", m.mean, m.n,
                          c_.training.seeds_per_individual, m.sd, *std::min_element(values.begin(), values.end()),
                          *std::max_element(values.begin(), values.end())));
    });
  }
}

// After the last generation: the fittest run.final_top_k rated individuals
// (by the fitness selection used), each trained on
// run.final_evaluation_seeds fresh seeds. The rows are added once; a
// resumed run trains only those not yet trained.
bool EvolutionLoop::reevaluate() {
  if (c_.run.final_top_k <= 0 || c_.run.final_evaluation_seeds <= 0) return true;
  std::vector<Individual> rated;
  for (Individual& i : db_.all()) {
    if (i.status == Status::Rated && i.fitness) rated.push_back(std::move(i));
  }
  std::stable_sort(rated.begin(), rated.end(),
                   [](const Individual& a, const Individual& b) { return *a.fitness > *b.fitness; });
  if (rated.size() > static_cast<std::size_t>(c_.run.final_top_k)) rated.resize(static_cast<std::size_t>(c_.run.final_top_k));
  phase_ = "re-evaluating";
  std::vector<int64_t> ids;
  for (const Individual& ind : rated) {
    ids.push_back(ind.id);
    for (int r = 0; r < c_.run.final_evaluation_seeds; ++r) {
      db_.add_evaluation(new_row(ind.id, EvalPurpose::Final, r, final_seed(c_.run.seed, ind.generation, ind.slot, r)));
    }
  }
  report();
  submit_pending(pending_of(ids, EvalPurpose::Final));
  if (!drain()) return false;
  phase_ = "done";
  report();
  return true;
}

}  // namespace rv::evo
