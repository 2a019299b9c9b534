#include "evolution/report/report_json.h"

#include <cmath>

#include "evolution/store/individual.h"

namespace rv::evo {

namespace {

using nlohmann::json;

json opt(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(); }

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json());
  return a;
}

json series(const std::vector<Series>& all) {
  json a = json::array();
  for (const Series& s : all) a.push_back({{"name", s.name}, {"values", numbers(s.values)}});
  return a;
}

json row_json(const FitnessRow& r) {
  return {{"best", opt(r.best)}, {"mean", opt(r.mean)}, {"best_so_far", opt(r.best_so_far)},
          {"cumulative_steps", r.cumulative_steps}};
}

json generation_json(const GenerationReport& g) {
  json islands = json::object();
  for (const auto& [island, row] : g.islands) islands[std::to_string(island)] = row_json(row);
  return {{"generation", g.generation}, {"phase", g.phase}, {"overall", row_json(g.overall)},
          {"islands", islands}, {"trained", g.trained}, {"failed", g.failed}, {"invalid", g.invalid},
          {"llm_proposals", g.rates.proposals}, {"first_try", g.rates.first_try}, {"after_repair", g.rates.after_repair}};
}

json individual_json(const ReportIndividual& r) {
  const Individual& i = r.ind;
  json diffs = json::array(), videos = json::array(), judgements = json::array();
  for (const ParentDiff& d : r.diffs) diffs.push_back({{"parent", d.parent}, {"text", d.text}});
  for (const ReportVideo& v : r.videos) videos.push_back({{"path", v.path}, {"exists", v.exists}});
  for (const Judgement& j : r.judgements) {
    judgements.push_back({{"round", j.round}, {"opponent", j.opponent}, {"result", j.result}, {"evaluator", j.evaluator}});
  }
  return {{"id", i.id}, {"generation", i.generation}, {"slot", i.slot}, {"island", i.island}, {"operator", i.op},
          {"parents", i.parents}, {"status", status_name(i.status)}, {"fitness", opt(i.fitness)},
          {"raw_fitness", opt(i.raw_fitness)}, {"selected", i.selected ? json(*i.selected) : json()},
          {"program", i.program}, {"diagnostics", i.diagnostics}, {"note", i.operator_note},
          {"feedback", i.feedback}, {"error", i.error}, {"steps", r.steps}, {"wall_seconds", r.wall_seconds},
          {"llm_calls", i.llm_calls}, {"llm_tokens", i.llm_tokens}, {"diffs", diffs},
          {"stats", {{"steps", numbers(r.stat_steps)}, {"series", series(r.stat_means)}}},
          {"curve", {{"steps", numbers(r.curve_steps)}, {"series", series(r.curve)}}}, {"videos", videos},
          {"judgements", judgements}, {"aspects", r.aspects}, {"seed_fitness", r.seed_fitness}, {"gaps", r.gaps}};
}

json overview_json(const ReportOverview& o) {
  return {{"run", o.run}, {"task", o.task}, {"strategy", o.strategy}, {"operator", o.op},
          {"feedback", o.feedback}, {"rating", o.rating}, {"generations", o.generations},
          {"individuals", o.individuals}, {"islands", o.islands}, {"seed", o.seed}, {"steps_per_training", o.steps_per_training},
          {"trainings", o.trainings}, {"evaluation_trainings", o.evaluation_trainings}, {"trained", o.trained}, {"failed", o.failed}, {"invalid", o.invalid},
          {"environment_steps", o.environment_steps}, {"wall_seconds", o.wall_seconds}, {"state", o.state},
          {"best", o.best ? json(*o.best) : json()}, {"best_fitness", opt(o.best_fitness)},
          {"best_raw_fitness", opt(o.best_raw_fitness)}, {"llm_calls", o.llm_calls}, {"llm_failed", o.llm_failed},
          {"llm_tokens", o.llm_tokens}, {"llm_cost", o.llm_cost}, {"llm_proposals", o.rates.proposals},
          {"first_try", o.rates.first_try}, {"after_repair", o.rates.after_repair}};
}

json ratings_json(const std::vector<RatingRound>& rounds) {
  json a = json::array();
  for (const RatingRound& r : rounds) {
    json rating = json::object(), interval = json::object();
    for (const auto& [id, v] : r.rating) rating[std::to_string(id)] = v;
    for (const auto& [id, v] : r.interval) interval[std::to_string(id)] = {v.first, v.second};
    a.push_back({{"round", r.round}, {"rating", rating}, {"interval", interval}});
  }
  return a;
}

}  // namespace

json to_json(const RunReport& r) {
  json gens = json::array(), inds = json::array();
  for (const GenerationReport& g : r.generations) gens.push_back(generation_json(g));
  for (const ReportIndividual& i : r.individuals) inds.push_back(individual_json(i));
  return {{"overview", overview_json(r.overview)}, {"generations", gens}, {"individuals", inds},
          {"ratings", ratings_json(r.ratings)}, {"gaps", r.gaps},
          {"final_evaluation", r.final_evaluation ? to_json(*r.final_evaluation) : json()}};
}

}  // namespace rv::evo
