#include "evolution/feedback/stats_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace rv::evo {

namespace {

using nlohmann::json;

std::string num(const json& v) {
  if (!v.is_number()) return "n/a";
  return fmt::format("{:.4g}", v.get<double>());
}

double real(const json& v, double fallback = 0) { return v.is_number() ? v.get<double>() : fallback; }

// The checkpoints to show: evenly spaced, first and last included.
std::vector<std::size_t> shown_checkpoints(std::size_t n, int max_shown) {
  std::vector<std::size_t> out;
  std::size_t shown = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, max_shown)));
  for (std::size_t k = 0; k < shown; ++k) out.push_back(shown == 1 ? n - 1 : k * (n - 1) / (shown - 1));
  return out;
}

std::string row(const std::string& label, const std::vector<std::string>& cells) {
  std::string line = fmt::format("    {:<20}", label);
  for (const std::string& c : cells) line += fmt::format(" {:>9}", c);
  return line;
}

double movement(const json& o) {
  const json& run = o.value("run", json::object());
  double size = std::max(std::fabs(real(run.value("min", json()))), std::fabs(real(run.value("max", json()))));
  if (size == 0) return 0;
  const json& cps = o.value("checkpoints", json::array());
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  if (cps.size() >= 2) {
    for (const json& c : cps) {
      double m = real(c.value("step", json::object()).value("mean", json()), NAN);
      if (std::isfinite(m)) lo = std::min(lo, m), hi = std::max(hi, m);
    }
  } else {
    lo = real(run.value("min", json())), hi = real(run.value("max", json()));
  }
  return hi >= lo ? (hi - lo) / size : 0;
}

std::string percent(const json& share) {
  return share.is_number() ? fmt::format("{:.1f}%", 100 * share.get<double>()) : "n/a";
}

std::vector<std::string> output_lines(const std::string& name, const json& o, const std::vector<std::size_t>& which,
                                      double still) {
  const json& run = o.value("run", json::object());
  std::vector<std::string> lines{fmt::format("- {}: per step over the run min {}, mean {}, max {}", name,
                                             num(run.value("min", json())), num(run.value("mean", json())),
                                             num(run.value("max", json())))};
  const json& cps = o.value("checkpoints", json::array());
  if (!cps.empty()) {
    std::vector<std::string> eps, lo, mean, hi, sum;
    for (std::size_t i : which) {
      const json& c = cps[i];
      const json& step = c.value("step", json::object());
      eps.push_back(std::to_string(c.value("episodes", 0)));
      lo.push_back(num(step.value("min", json())));
      mean.push_back(num(step.value("mean", json())));
      hi.push_back(num(step.value("max", json())));
      sum.push_back(num(c.value("mean_episode_sum", json())));
    }
    for (auto& [label, cells] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"after episode", eps}, {"step min", lo}, {"step mean", mean}, {"step max", hi},
             {"episode sum (mean)", sum}}) {
      lines.push_back(row(label, cells));
    }
  }
  double share = movement(o);
  if (name == "success") {  // the program's success output, 1.0 or 0.0 per step
    lines.push_back(fmt::format("    -> success: true on {} of the steps over the run", percent(run.value("mean", json()))));
  } else if (name != "total" && share <= still) {
    lines.push_back(fmt::format("    -> hardly moves: it changes by {:.1f}% of its size over training (threshold "
                                "{:.0f}%), so training cannot optimise it as written",
                                100 * share, 100 * still));
  }
  return lines;
}

std::string episode_lengths(const json& outputs, const std::vector<std::size_t>& which) {
  if (!outputs.contains("total")) return "";
  const json& cps = outputs["total"].value("checkpoints", json::array());
  std::vector<std::string> cells;
  for (std::size_t i : which) {
    double episodes = real(cps[i].value("episodes", json())), steps = real(cps[i].value("steps", json()));
    double prev_e = i ? real(cps[i - 1].value("episodes", json())) : 0, prev_s = i ? real(cps[i - 1].value("steps", json())) : 0;
    cells.push_back(episodes > prev_e ? fmt::format("{:.0f}", (steps - prev_s) / (episodes - prev_e)) : "n/a");
  }
  return cells.empty() ? "" : row("episode length", cells).substr(4);
}

}  // namespace

double movement_share(const std::string& stats_json, const std::string& output) {
  json j = json::parse(stats_json, nullptr, false);
  if (j.is_discarded()) return 0;
  const json& outputs = j.value("outputs", json::object());
  return outputs.contains(output) ? movement(outputs[output]) : 0;
}

std::string component_stats_text(const std::string& stats_json, const StatsTextOptions& options) {
  if (stats_json.empty()) return "(no component statistics were recorded)";
  json j = json::parse(stats_json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "(the component statistics could not be read)";
  const json& outputs = j.value("outputs", json::object());
  std::size_t n = 0;
  for (const auto& [name, o] : outputs.items()) n = std::max(n, o.value("checkpoints", json::array()).size());
  std::vector<std::size_t> which = n ? shown_checkpoints(n, options.max_checkpoints) : std::vector<std::size_t>{};
  std::vector<std::string> lines{fmt::format("Over {} training steps and {} episodes{}:", j.value("steps", 0),
                                             j.value("episodes", 0),
                                             n ? fmt::format(" ({} of {} checkpoints shown)", which.size(), n) : "")};
  if (std::string e = episode_lengths(outputs, which); !e.empty()) lines.push_back(e);
  std::vector<std::string> names;
  if (outputs.contains("total")) names.push_back("total");
  for (const auto& [name, o] : outputs.items()) {
    if (name != "total") names.push_back(name);
  }
  for (const std::string& name : names) {
    for (std::string& l : output_lines(name, outputs[name], which, options.still_threshold)) lines.push_back(std::move(l));
  }
  return fmt::format("{}", fmt::join(lines, "\n"));
}

std::string auto_feedback_text(double fitness, const std::string& fitness_definition, const std::string& stats_json,
                               const StatsTextOptions& options) {
  std::string definition = fitness_definition.empty() ? "" : fmt::format(" (the task's fitness function: {})", fitness_definition);
  return fmt::format("Fitness {:.4g}{}.\nReward components during training:\n{}", fitness, definition,
                     component_stats_text(stats_json, options));
}

}  // namespace rv::evo
