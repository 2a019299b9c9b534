// The run summaries shared by `runs` and `report` (run_summary.h).
#include "evolution/store/run_summary.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

namespace rv::evo {

bool beats_best(const Individual& candidate, const std::optional<double>& best_fitness) {
  return candidate.status == Status::Rated && candidate.fitness && (!best_fitness || *candidate.fitness > *best_fitness);
}

void CompileRates::add(const Individual& individual) {
  duplicates += individual.duplicates;
  if (!individual.compiled_first_try) return;
  ++proposals;
  first_try += *individual.compiled_first_try;
  after_repair += individual.status != Status::Invalid;
}

std::vector<double> seed_fitness(const RunDb& db, const Individual& individual) {
  if (individual.result.empty()) return {};
  nlohmann::json own = nlohmann::json::parse(individual.result, nullptr, false);
  if (!own.is_object() || !own.contains("fitness") || !own["fitness"].is_number()) return {};
  std::vector<double> out{own["fitness"].get<double>()};
  for (const Evaluation& e : db.evaluations_of(individual.id, EvalPurpose::Seed)) {
    if (e.status == EvalStatus::Trained && e.fitness) out.push_back(*e.fitness);
  }
  return out;
}

std::optional<FinalEvaluation> final_evaluation(const RunDb& db) {
  std::map<int64_t, FinalScore> by_id;
  bool complete = true;
  for (const Evaluation& e : db.evaluations()) {
    if (e.purpose != EvalPurpose::Final) continue;
    FinalScore& s = by_id[e.individual];
    s.individual = e.individual;
    ++s.planned;
    if (e.status == EvalStatus::Trained && e.fitness) s.values.push_back(*e.fitness);
    s.failed += e.status == EvalStatus::Failed;
    complete = complete && (e.status == EvalStatus::Trained || e.status == EvalStatus::Failed);
  }
  if (by_id.empty()) return std::nullopt;
  FinalEvaluation f;
  f.complete = complete;
  for (auto& [id, s] : by_id) {
    std::optional<Individual> ind = db.find(id);
    if (ind) s.in_run = ind->fitness, s.in_run_raw = ind->raw_fitness;
    s.fresh = bootstrap_mean(s.values, kIntervalLevel, static_cast<uint64_t>(id));
    f.scores.push_back(std::move(s));
  }
  std::stable_sort(f.scores.begin(), f.scores.end(), [](const FinalScore& a, const FinalScore& b) {
    if (a.values.empty() != b.values.empty()) return b.values.empty();
    return !a.values.empty() && a.fresh.mean > b.fresh.mean;
  });
  if (!f.scores.front().values.empty()) f.best = f.scores.front().individual;
  return f;
}

std::optional<Individual> in_run_best(const RunDb& db) {
  std::optional<Individual> best;
  for (Individual& i : db.all()) {
    if (beats_best(i, best ? best->fitness : std::nullopt)) best = std::move(i);
  }
  return best;
}

std::optional<Individual> run_best(const RunDb& db) {
  std::optional<FinalEvaluation> f = final_evaluation(db);
  if (f && f->complete && f->best != 0) return db.find(f->best);
  return in_run_best(db);
}

nlohmann::json to_json(const FinalEvaluation& f) {
  using nlohmann::json;
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(); };
  json rows = json::array();
  for (const FinalScore& s : f.scores) {
    bool any = !s.values.empty();
    rows.push_back({{"id", s.individual}, {"in_run_fitness", opt(s.in_run)}, {"in_run_raw_fitness", opt(s.in_run_raw)},
                    {"fitness", s.values}, {"mean", any ? json(s.fresh.mean) : json()},
                    {"lo", any ? json(s.fresh.lo) : json()}, {"hi", any ? json(s.fresh.hi) : json()},
                    {"planned", s.planned}, {"failed", s.failed}});
  }
  return {{"complete", f.complete}, {"best", f.best ? json(f.best) : json()}, {"level", kIntervalLevel}, {"individuals", rows}};
}

CompileRates& CompileRates::operator+=(const CompileRates& other) {
  proposals += other.proposals;
  first_try += other.first_try;
  after_repair += other.after_repair;
  duplicates += other.duplicates;
  return *this;
}

}  // namespace rv::evo
