#include "evolution/run/evolution_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <exception>
#include <nlohmann/json.hpp>
#include <thread>

#include "envs/registry.h"
#include "evolution/algorithm/population.h"
#include "evolution/algorithm/sampling.h"
#include "envs/task/training_result.h"
#include "evolution/store/run_summary.h"

namespace rv::evo {

namespace fs = std::filesystem;

namespace {

// The last lines of a training log, to keep a failure's own words.
std::string log_tail(const std::string& path, std::size_t lines = 6) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  if (all.empty()) return "";
  std::size_t from = all.size() > lines ? all.size() - lines : 0;
  std::string out;
  for (std::size_t i = from; i < all.size(); ++i) out += "\n    " + all[i].substr(0, 300);
  return out;
}

bool is_eureka(const RunConfig& c) { return c.run.strategy == Strategy::Eureka; }

}  // namespace

std::string training_failure(const JobEnd& end, const std::string& dir, const std::string& task, int64_t steps,
                             uint64_t seed) {
  envs::ResultCheck check = envs::read_training_result(dir, envs::load_task(task)->name(), steps, seed);
  std::string error;
  if (end.kind == EndKind::Exited && end.exit_code == 0) {
    error = "the training exited 0 but " + check.error;
  } else {
    error = fmt::format("the training {}", end.message);
    if (!check.result && check.error.rfind("result.json says", 0) == 0) error += "; " + check.error;
  }
  return error + log_tail((fs::path(dir) / "train.log").string());
}

uint64_t training_seed(uint64_t run_seed, int generation, int slot) { return replica_seed(run_seed, generation, slot, 0); }

uint64_t replica_seed(uint64_t run_seed, int generation, int slot, int replica) {
  return stream(run_seed, generation, slot, replica, Purpose::TrainSeed).next() >> 33;
}

uint64_t final_seed(uint64_t run_seed, int generation, int slot, int replica) {
  return stream(run_seed, generation, slot, replica, Purpose::FinalSeed).next() >> 33;
}

EvolutionLoop::EvolutionLoop(const RunConfig& config, RunDir& dir, RunDb& db, Operator& op,
                             Executor& executor, FeedbackProvider& feedback, LoopHooks hooks)
    : c_(config), dir_(dir), db_(db), op_(op), exec_(executor), feedback_(feedback),
      hooks_(std::move(hooks)) {
  op_.set_interrupt(hooks_.stop);
}

LoopEnd EvolutionLoop::run() {
  recover();
  remove_unused_experience();
  LoopEnd end = evolve();
  if (end != LoopEnd::Finished && end != LoopEnd::ThresholdReached) return end;
  if (!reevaluate()) return LoopEnd::Stopped;
  write_best();
  return end;
}

LoopEnd EvolutionLoop::evolve() {
  for (int g = 0; g < c_.run.generations; ++g) {
    current_ = g;
    if (db_.phase(g) == Phase::Done) {
      if (threshold_reached()) return write_best(), LoopEnd::ThresholdReached;
      continue;
    }
    phase_ = "proposing";
    db_.set_phase(g, Phase::Proposing);
    report();
    if (!propose(g)) return halt_reason_.value_or(LoopEnd::Stopped);
    phase_ = "training";
    db_.set_phase(g, Phase::Training);
    if (!train(g)) return LoopEnd::Stopped;
    phase_ = "rating";
    db_.set_phase(g, Phase::Rating);
    if (!rate(g)) return LoopEnd::Stopped;
    phase_ = "selecting";
    select(g);
    write_best();
    phase_ = "done";
    report();
    if (threshold_reached()) return LoopEnd::ThresholdReached;
  }
  write_best();  // also when a resumed run found every generation done
  return LoopEnd::Finished;
}

void EvolutionLoop::recover() {
  for (Individual& ind : db_.all()) {
    if (ind.status != Status::Training) continue;
    TrainingJob job;
    job.individual = ind.id;
    job.out_dir = ind.train_dir;
    job.log_path = (fs::path(ind.train_dir) / "train.log").string();
    if (exec_.reattach(job, ind.executor_handle)) {
      db_.log(ind.generation, ind.id, "reattached",
              fmt::format("training attempt {} is still known to the {} executor ({})", ind.training_attempts,
                          exec_.name(), ind.executor_handle.empty() ? "found by its directory" : ind.executor_handle));
      continue;
    }
    ind.status = Status::Proposed;
    db_.update(ind);
    db_.log(ind.generation, ind.id, "resume",
            fmt::format("training attempt {} was in flight when the loop stopped: trained again",
                        ind.training_attempts));
  }
  recover_evaluations();
}

Population population_before(RunDb& db, const RunConfig& c, int g) {
  Population pop(is_eureka(c) ? 1 : c.run.islands);
  for (const Member& m : db.members_before(g)) {
    std::optional<Individual> ind = db.find(m.individual);
    if (ind && ind->fitness) pop.add(m.island, {m.individual, *ind->fitness, m.joined});
  }
  return pop;
}

ParentInfo EvolutionLoop::parent_info(int64_t id) const {
  Individual p = *db_.find(id);
  envs::ResultCheck r = envs::parse_training_result(p.result, p.train_dir);
  return {p.id, p.program, p.fitness.value_or(0), p.feedback, r.result ? r.result->component_stats : ""};
}

OperatorRequest EvolutionLoop::request_for(int g, int slot, int attempt, int& island) {
  OperatorRequest r;
  r.generation = g;
  r.slot = slot;
  r.attempt = attempt;
  r.seed = stream(c_.run.seed, g, slot, attempt, Purpose::Operator).next();
  Population pop = population_before(db_, c_, g);
  if (g == 0 || pop.everyone().empty()) {  // an empty population starts over
    r.kind = OperationKind::Init;
    Rng rng = stream(c_.run.seed, g, slot, attempt, Purpose::Init);
    island = is_eureka(c_) ? 0 : static_cast<int>(rng.below(static_cast<uint64_t>(c_.run.islands)));
    return r;
  }
  if (is_eureka(c_)) {
    r.kind = OperationKind::Reflection;
    r.parents.push_back(parent_info(pop.best()->id));
    island = 0;
    return r;
  }
  double pm = c_.run.strategy == Strategy::MutationOnly    ? 1.0
              : c_.run.strategy == Strategy::CrossoverOnly ? 0.0
                                                           : c_.run.mutation_probability;
  Rng rng = stream(c_.run.seed, g, slot, attempt, Purpose::Plan);
  ReproductionPlan plan = plan_reproduction(pop, pm, c_.run.island_temperature, c_.run.parent_temperature, rng);
  r.kind = plan.mutation ? OperationKind::Mutation : OperationKind::Crossover;
  for (int64_t id : plan.parents) r.parents.push_back(parent_info(id));
  island = plan.island;
  return r;
}

void EvolutionLoop::known_programs(ProgramIndex& known) const {
  for (const Individual& i : db_.all()) {
    if (i.status == Status::Invalid || i.program.empty()) continue;
    if (std::optional<std::string> key = program_key_of(i.program)) known.add(*key, i.id);
  }
}

bool EvolutionLoop::propose(int g) {
  std::vector<std::pair<int, int>> todo;  // slot, attempts made
  std::vector<Individual> existing = db_.generation(g);
  for (int slot = 0; slot < c_.run.individuals; ++slot) {
    int attempts = 0;
    bool filled = false;
    for (const Individual& i : existing) {
      if (i.slot != slot) continue;
      ++attempts;
      filled = filled || i.status != Status::Invalid;
    }
    if (!filled && attempts < c_.run.proposal_attempts) todo.emplace_back(slot, attempts);
  }
  ProgramIndex known;
  known_programs(known);
  std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, op_.concurrency())), todo.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (std::size_t k; !halt_ && (k = next++) < todo.size();) {
        if (!fill_slot(g, todo[k].first, todo[k].second, known)) halt_ = true;
      }
    } catch (...) {
      std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      halt_ = true;
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < workers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return !halt_;
}

bool EvolutionLoop::fill_slot(int g, int slot, int first_attempt, ProgramIndex& known) {
  for (int a = first_attempt; a < c_.run.proposal_attempts; ++a) {
    if (stopping() || halt_) return false;
    int island = 0;
    OperatorRequest r = request_for(g, slot, a, island);
    r.known = &known;
    Proposal p = op_.propose(r);
    if (stopping() && !p.ok) return false;  // an interrupted request is not the program's fault: nothing recorded
    if (!p.ok && (p.budget_exhausted || p.endpoint_failed)) {
      std::lock_guard lock(report_mutex_);
      if (!halt_reason_) {
        halt_reason_ = p.endpoint_failed ? LoopEnd::EndpointFailed : LoopEnd::BudgetExhausted;
        stop_message_ = p.diagnostics;
        db_.log(g, 0, p.endpoint_failed ? "llm-failed" : "budget", p.diagnostics);
      }
      return false;
    }
    Individual ind = store_proposal(g, slot, a, island, r, p);
    if (p.ok) known.add(p.key, ind.id);
    report();
    if (p.ok) return true;
  }
  return true;
}

Individual EvolutionLoop::store_proposal(int g, int slot, int a, int island, const OperatorRequest& r,
                                         const Proposal& p) {
  Individual ind;
  ind.generation = g;
  ind.slot = slot;
  ind.attempt = a;
  ind.island = island;
  ind.op = p.op;
  for (const ParentInfo& pi : r.parents) ind.parents.push_back(pi.id);
  if (p.ok) ind.warm_from = usable_parents(ind);
  ind.status = p.ok ? Status::Proposed : Status::Invalid;
  ind.program = p.program;
  ind.diagnostics = p.diagnostics;
  ind.operator_note = p.note;
  ind.llm_calls = p.llm_calls;
  ind.llm_tokens = p.llm_tokens;
  ind.llm_cost = p.llm_cost;
  ind.compiled_first_try = p.compiled_first_try;
  ind.repair_rounds = p.repair_rounds;
  ind.duplicates = p.duplicates;
  db_.db().transaction([&] {
    ind.id = db_.insert(ind);
    db_.log(g, ind.id, p.ok ? "proposed" : "invalid",
            fmt::format("slot {} attempt {}: {} {}", slot, a, p.op, p.ok ? p.note : p.diagnostics));
  });
  if (p.ok) write_file_atomic(dir_.program_path(ind.id), ind.program);
  if (p.llm_calls > 0) write_transcript(ind);
  return ind;
}

void EvolutionLoop::write_transcript(const Individual& ind) {
  nlohmann::json calls = nlohmann::json::array();
  for (const LlmCallRecord& c : db_.llm_calls(ind.generation, ind.slot, ind.attempt)) {
    calls.push_back({{"purpose", c.purpose}, {"request", nlohmann::json::parse(c.request, nullptr, false)},
                     {"response", c.response}, {"http_status", c.http_status}, {"prompt_tokens", c.prompt_tokens},
                     {"completion_tokens", c.completion_tokens}, {"latency_ms", c.latency_ms}, {"retry", c.attempt},
                     {"error", c.error}});
  }
  write_file_atomic((fs::path(dir_.individual_dir(ind.id)) / "llm.json").string(), calls.dump(2) + "\n");
}

TrainingJob training_job(const RunConfig& c, const RunDir& dir, const std::string& revolvec,
                         const Individual& ind, int attempt, std::vector<std::string> warm) {
  std::string out = dir.training_dir(ind.id, attempt);
  CommandValues v{revolvec, dir.program_path(ind.id), envs::load_task(c.run.task)->reference(), out,
                  training_steps(c, ind), ind.id, training_seed(c.run.seed, ind.generation, ind.slot),
                  c.training.threads, std::move(warm)};
  return {ind.id, render_command(c.training.command, v), out, (fs::path(out) / "train.log").string(),
          c.training.timeout_seconds};
}

TrainingJob EvolutionLoop::job_for(Individual& ind) {
  int attempt = ind.training_attempts + 1;
  TrainingJob job = training_job(c_, dir_, hooks_.revolvec_path, ind, attempt, warm_arguments(ind, true));
  const std::string& out = job.out_dir;
  std::error_code ec;
  fs::remove_all(out, ec);
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", out, ec.message()));
  write_file_atomic(dir_.program_path(ind.id), ind.program);
  ind.status = Status::Training;
  ind.training_attempts = attempt;
  ind.train_dir = out;
  db_.update(ind);
  db_.log(ind.generation, ind.id, "training", fmt::format("attempt {}: {}", attempt, fmt::join(job.argv, " ")));
  return job;
}

bool EvolutionLoop::train(int g) {
  add_seed_rows(g);
  std::vector<TrainingJob> jobs;
  std::vector<Individual> inds;
  std::vector<int64_t> ids;
  for (Individual& ind : db_.generation(g)) {
    ids.push_back(ind.id);
    if (ind.status != Status::Proposed) continue;
    jobs.push_back(job_for(ind));
    inds.push_back(ind);
  }
  std::vector<std::string> handles = exec_.submit(jobs);
  for (std::size_t k = 0; k < inds.size() && k < handles.size(); ++k) {
    if (handles[k].empty()) continue;
    inds[k].executor_handle = handles[k];
    db_.update(inds[k]);
  }
  submit_pending(pending_of(ids, EvalPurpose::Seed));
  if (!drain()) return false;
  average_seeds(g);
  return true;
}

bool EvolutionLoop::drain() {
  while (exec_.active() > 0) {
    if (stopping()) {
      exec_.cancel_all();
      return false;
    }
    for (const JobEnd& end : exec_.poll(std::chrono::milliseconds(250))) {
      if (end.evaluation != 0) finish_evaluation(end);
      else finish_training(end);
    }
    report();
  }
  return true;
}

void EvolutionLoop::finish_training(const JobEnd& end) {
  Individual ind = *db_.find(end.individual);
  uint64_t seed = training_seed(c_.run.seed, ind.generation, ind.slot);
  if (end.kind == EndKind::Exited && end.exit_code == 0) {
    envs::ResultCheck check =
        envs::read_training_result(ind.train_dir, envs::load_task(c_.run.task)->name(), training_steps(c_, ind), seed);
    if (check.result) {
      ind.status = Status::Trained;
      ind.result = check.result->text;
      ind.raw_fitness = check.result->fitness;
      ind.error.clear();
      db_.db().transaction([&] {
        db_.update(ind);
        db_.log(ind.generation, ind.id, "trained", fmt::format("fitness {:.4g} in {:.1f} s", *ind.raw_fitness, end.wall_seconds));
      });
      return;
    }
  }
  std::string error = training_failure(end, ind.train_dir, c_.run.task, training_steps(c_, ind), seed);
  ++ind.training_failures;
  ind.error = error;
  if (ind.training_failures <= c_.training.retries) {
    db_.log(ind.generation, ind.id, "retry", error);
    TrainingJob job = job_for(ind);
    std::vector<std::string> h = exec_.submit(std::span<const TrainingJob>(&job, 1));
    if (!h.empty() && !h[0].empty()) {
      ind.executor_handle = h[0];
      db_.update(ind);
    }
    return;
  }
  ind.status = Status::Failed;
  db_.db().transaction([&] {
    db_.update(ind);
    db_.log(ind.generation, ind.id, "failed", error);
  });
}

bool EvolutionLoop::rate(int g) {
  while (!feedback_.rate(db_, g)) {
    report();
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(c_.feedback.poll_seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (stopping()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return true;
}

void EvolutionLoop::select(int g) {
  db_.db().transaction([&] {
    Population pop = population_before(db_, c_, g);
    std::vector<Child> children;
    std::vector<Individual> gen = db_.generation(g);
    for (const Individual& i : gen) {
      if (i.status == Status::Rated && i.fitness) children.push_back({i.id, i.island, *i.fitness});
    }
    SelectionOutcome out = is_eureka(c_) ? select_greedy(pop, children, g)
                           : g == 0      ? admit_children(pop, children, g, c_.run.island_capacity)
                                         : select_children(pop, children, g, c_.run.island_capacity);
    if (!is_eureka(c_) && c_.run.migration_interval > 0 && g > 0 && g % c_.run.migration_interval == 0) {
      for (Change& ch : migrate(pop, g, c_.run.migrants, c_.run.island_capacity)) out.changes.push_back(ch);
    }
    for (const Change& ch : out.changes) {
      if (ch.kind == Change::Join) db_.add_member(ch.island, ch.id, g, ch.reason);
      else db_.remove_member(ch.island, ch.id, g);
      db_.log(g, ch.id, ch.kind == Change::Join ? "joined" : "left", fmt::format("island {} ({})", ch.island, ch.reason));
    }
    double best = -HUGE_VAL, sum = 0;
    int failed = 0;
    for (Individual& i : gen) {
      i.selected = out.joined.contains(i.id) && out.joined[i.id];
      db_.update(i);
      failed += i.status == Status::Failed;
      if (i.fitness && i.status == Status::Rated) best = std::max(best, *i.fitness), sum += *i.fitness;
    }
    int n = static_cast<int>(children.size());
    db_.set_phase(g, Phase::Done);
    db_.set_generation_summary(g, n ? best : 0.0, n ? sum / n : 0.0, n, failed);
  });
  remove_unused_experience();
}

bool EvolutionLoop::threshold_reached() const {
  if (!std::isfinite(c_.run.fitness_threshold)) return false;
  for (const Individual& i : db_.all()) {
    if (i.status == Status::Rated && i.fitness && *i.fitness >= c_.run.fitness_threshold) return true;
  }
  return false;
}

// RUN/best.rv: the fittest individual; once the final re-evaluation is
// complete, the one with the best mean over fresh seeds, with both numbers.
void EvolutionLoop::write_best() {
  std::optional<Individual> best;
  for (Individual& i : db_.all()) {
    if (beats_best(i, best ? best->fitness : std::nullopt)) best = std::move(i);
  }
  if (!best) return;
  std::string header = fmt::format("# best of run {}: individual {} (generation {}), fitness {:.6g}\n", dir_.root(),
                                   best->id, best->generation, *best->fitness);
  std::optional<FinalEvaluation> final = final_evaluation(db_);
  if (final && final->complete && final->best != 0) {
    const FinalScore& s = final->scores.front();
    best = db_.find(final->best);
    header = fmt::format(
        "# best of run {}: individual {} (generation {}), re-evaluated fitness {:.6g} "
        "[{:g}% interval {:.6g} to {:.6g}] over {} fresh seeds; in-run fitness {:.6g}\n",
        dir_.root(), best->id, best->generation, s.fresh.mean, kIntervalLevel * 100, s.fresh.lo, s.fresh.hi, s.fresh.n,
        s.in_run.value_or(NAN));
  }
  write_file_atomic(dir_.best_path(), header + best->program);
}

Progress EvolutionLoop::progress() const {
  Progress p;
  p.generation = current_;
  p.generations = c_.run.generations;
  p.phase = phase_;
  for (const Individual& i : db_.generation(current_)) {
    switch (i.status) {
      case Status::Proposed: ++p.proposed; break;
      case Status::Invalid: ++p.invalid; break;
      case Status::Training: ++p.training; break;
      case Status::Trained: case Status::Rated: ++p.trained; break;
      case Status::Failed: ++p.failed; break;
    }
  }
  p.queued = static_cast<int>(exec_.active() - exec_.running());
  p.training -= std::min(p.training, p.queued);
  std::map<int, Progress::Island> islands;
  for (const Member& m : db_.current_members()) {
    std::optional<Individual> ind = db_.find(m.individual);
    if (!ind || !ind->fitness) continue;
    Progress::Island& is = islands[m.island];
    is.island = m.island;
    is.best = is.members ? std::max(is.best, *ind->fitness) : *ind->fitness;
    is.mean = (is.mean * is.members + *ind->fitness) / (is.members + 1);
    ++is.members;
    if (!p.best || *ind->fitness > *p.best) p.best = *ind->fitness, p.best_id = ind->id;
  }
  for (auto& [k, v] : islands) p.islands.push_back(v);
  std::vector<LlmUsage> usage = db_.llm_usage();
  LlmUsage total = total_usage(usage);
  p.llm_calls = total.calls;
  p.llm_tokens = total.prompt_tokens + total.completion_tokens;
  p.llm_estimated_tokens = total.estimated_tokens;
  p.llm_cost = total.cost;
  for (const LlmUsage& u : usage) {
    if (u.generation == current_) p.generation_llm_cost = u.cost;
  }
  p.last_call_cost = db_.last_llm_call_cost();
  p.priced = c_.llm.price_per_million_input > 0 || c_.llm.price_per_million_output > 0;
  p.waiting = feedback_.waiting_for();
  return p;
}

void EvolutionLoop::report() {
  std::lock_guard lock(report_mutex_);
  if (hooks_.progress) hooks_.progress(progress());
}

}  // namespace rv::evo
