#include "evolution/report/compare_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace rv::evo {

namespace {

using nlohmann::json;

ComparedRun compared(const RunReport& r) {
  ComparedRun c;
  c.run = r.overview.run;
  c.method = method_name(r.overview);
  c.state = r.overview.state;
  c.seed = r.overview.seed;
  for (const GenerationReport& g : r.generations) {
    c.best_so_far.push_back(g.overall.best_so_far);
    c.cumulative_steps.push_back(g.overall.cumulative_steps);
  }
  c.final_best = r.overview.best_fitness;
  c.environment_steps = r.overview.environment_steps;
  return c;
}

// Appends the mean, lowest and highest of v (nothing when v is empty).
void push_summary(const std::vector<double>& v, std::vector<std::optional<double>>& mean,
                  std::vector<std::optional<double>>& low, std::vector<std::optional<double>>& high) {
  if (v.empty()) {
    mean.push_back(std::nullopt), low.push_back(std::nullopt), high.push_back(std::nullopt);
    return;
  }
  double sum = 0;
  for (double x : v) sum += x;
  mean.push_back(sum / static_cast<double>(v.size()));
  low.push_back(*std::min_element(v.begin(), v.end()));
  high.push_back(*std::max_element(v.begin(), v.end()));
}

// A run's best so far once it has trained `steps` environment steps: that
// of the last generation ended by then; none before its first generation
// ended or past the steps the run reached.
std::optional<double> best_at_steps(const ComparedRun& r, int64_t steps) {
  if (r.cumulative_steps.empty() || steps > r.cumulative_steps.back()) return std::nullopt;
  auto ended = std::upper_bound(r.cumulative_steps.begin(), r.cumulative_steps.end(), steps);
  if (ended == r.cumulative_steps.begin()) return std::nullopt;
  return r.best_so_far[static_cast<std::size_t>(ended - r.cumulative_steps.begin() - 1)];
}

std::vector<int64_t> steps_axis(const std::vector<ComparedRun>& runs) {
  std::set<int64_t> all;
  for (const ComparedRun& r : runs) all.insert(r.cumulative_steps.begin(), r.cumulative_steps.end());
  return {all.begin(), all.end()};
}

// Mean, lowest and highest best-so-far at each generation over the runs
// that reached it (a run that stopped early leaves the later ones), the
// same at each point of the steps axis, and the final best's spread.
void fill_band(const std::vector<ComparedRun>& runs, const std::vector<int64_t>& steps, MethodBand& m) {
  std::size_t length = 0;
  for (std::size_t k : m.runs) length = std::max(length, runs[k].best_so_far.size());
  for (std::size_t g = 0; g < length; ++g) {
    std::vector<double> v;
    for (std::size_t k : m.runs) {
      if (g < runs[k].best_so_far.size() && runs[k].best_so_far[g]) v.push_back(*runs[k].best_so_far[g]);
    }
    push_summary(v, m.mean, m.low, m.high);
  }
  for (int64_t s : steps) {
    std::vector<double> v;
    for (std::size_t k : m.runs) {
      if (std::optional<double> b = best_at_steps(runs[k], s)) v.push_back(*b);
    }
    push_summary(v, m.by_steps.mean, m.by_steps.low, m.by_steps.high);
  }
  std::vector<double> finals;
  for (std::size_t k : m.runs) {
    if (runs[k].final_best) finals.push_back(*runs[k].final_best);
  }
  if (finals.empty()) return;
  double mean = 0, sq = 0;
  for (double x : finals) mean += x / static_cast<double>(finals.size());
  for (double x : finals) sq += (x - mean) * (x - mean);
  m.final_mean = mean;
  m.final_sd = finals.size() > 1 ? std::sqrt(sq / static_cast<double>(finals.size() - 1)) : 0.0;
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(); }

json opts(const std::vector<std::optional<double>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(opt(x));
  return a;
}

}  // namespace

std::string method_name(const ReportOverview& o) { return fmt::format("{} · {} · {}", o.strategy, o.op, o.feedback); }

RunComparison compare_runs(const std::vector<RunReport>& reports) {
  RunComparison c;
  std::set<std::string> tasks;
  for (const RunReport& r : reports) {
    c.runs.push_back(compared(r));
    tasks.insert(r.overview.task);
    auto it = std::find_if(c.methods.begin(), c.methods.end(), [&](const MethodBand& m) {
      return m.method == c.runs.back().method;
    });
    if (it == c.methods.end()) {
      MethodBand fresh;
      fresh.method = c.runs.back().method;
      it = c.methods.insert(c.methods.end(), fresh);
    }
    it->runs.push_back(c.runs.size() - 1);
    if (r.overview.state == "running") c.gaps.push_back(fmt::format("{} is still running: its curve is a snapshot", r.overview.run));
  }
  c.steps = steps_axis(c.runs);
  for (MethodBand& m : c.methods) fill_band(c.runs, c.steps, m);
  if (tasks.size() > 1) {
    c.gaps.push_back(fmt::format("the runs are of {} different tasks: their fitness is not on one scale", tasks.size()));
  }
  return c;
}

json to_json(const RunComparison& c) {
  json runs = json::array(), methods = json::array();
  for (const ComparedRun& r : c.runs) {
    runs.push_back({{"run", r.run}, {"method", r.method}, {"state", r.state}, {"seed", r.seed},
                    {"best_so_far", opts(r.best_so_far)}, {"cumulative_steps", r.cumulative_steps},
                    {"final_best", opt(r.final_best)}, {"environment_steps", r.environment_steps}});
  }
  for (const MethodBand& m : c.methods) {
    methods.push_back({{"method", m.method}, {"runs", m.runs}, {"mean", opts(m.mean)}, {"low", opts(m.low)},
                       {"high", opts(m.high)},
                       {"by_steps", {{"mean", opts(m.by_steps.mean)}, {"low", opts(m.by_steps.low)},
                                     {"high", opts(m.by_steps.high)}}},
                       {"final_mean", opt(m.final_mean)}, {"final_sd", opt(m.final_sd)}});
  }
  return {{"runs", runs}, {"methods", methods}, {"steps", c.steps}, {"gaps", c.gaps}};
}

}  // namespace rv::evo
