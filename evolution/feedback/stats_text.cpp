#include "evolution/feedback/stats_text.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace rv::evo {

namespace {

using nlohmann::json;

std::string num(const json& v) {
  if (!v.is_number()) return "n/a";
  return fmt::format("{:.4g}", v.get<double>());
}

std::string output_line(const std::string& name, const json& o, int max_checkpoints) {
  const json& run = o.value("run", json::object());
  std::string line = fmt::format("- {}: per step min {}, mean {}, max {}", name, num(run.value("min", json())),
                                 num(run.value("mean", json())), num(run.value("max", json())));
  const json& cps = o.value("checkpoints", json::array());
  if (!cps.empty()) {
    std::vector<std::string> sums;
    std::size_t n = cps.size(), shown = std::min<std::size_t>(n, static_cast<std::size_t>(max_checkpoints));
    for (std::size_t k = 0; k < shown; ++k) {
      std::size_t i = shown == 1 ? n - 1 : k * (n - 1) / (shown - 1);
      sums.push_back(fmt::format("{} (ep. {})", num(cps[i].value("mean_episode_sum", json())),
                                 cps[i].value("episodes", 0)));
    }
    line += fmt::format("; mean episode sum at checkpoints: {}", fmt::join(sums, ", "));
  }
  if (run.value("min", json()).is_number() && run.value("max", json()).is_number()) {
    double lo = run["min"].get<double>(), hi = run["max"].get<double>();
    if (std::fabs(hi - lo) <= 1e-9 * std::max(1.0, std::fabs(hi))) {
      line += " -- nearly constant: training cannot optimise it as written";
    }
  }
  return line;
}

}  // namespace

std::string component_stats_text(const std::string& stats_json, int max_checkpoints) {
  if (stats_json.empty()) return "(no component statistics were recorded)";
  json j;
  try {
    j = json::parse(stats_json);
  } catch (const json::exception&) {
    return "(the component statistics could not be read)";
  }
  const json& outputs = j.value("outputs", json::object());
  std::vector<std::string> lines{fmt::format("Over {} training steps and {} episodes:", j.value("steps", 0),
                                             j.value("episodes", 0))};
  if (outputs.contains("total")) lines.push_back(output_line("total", outputs["total"], max_checkpoints));
  for (const auto& [name, o] : outputs.items()) {
    if (name != "total") lines.push_back(output_line(name, o, max_checkpoints));
  }
  return fmt::format("{}", fmt::join(lines, "\n"));
}

std::string auto_feedback_text(double fitness, const std::string& fitness_definition,
                               const std::string& stats_json) {
  return fmt::format("Fitness {:.4g} (the task's fitness function: {}).\nReward components during training:\n{}",
                     fitness, fitness_definition, component_stats_text(stats_json));
}

}  // namespace rv::evo
