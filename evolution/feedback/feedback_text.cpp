#include "evolution/feedback/feedback_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "evolution/llm/prompt_library.h"

namespace rv::evo {

namespace {

std::string times(int n) { return n == 1 ? "once" : fmt::format("{} times", n); }

std::string aspect_list(const std::map<std::string, int>& counts, int judged) {
  std::vector<std::pair<std::string, int>> items(counts.begin(), counts.end());
  std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::string> parts;
  for (const auto& [aspect, n] : items) parts.push_back(fmt::format("{} ({} of {} judgements)", aspect, n, judged));
  return parts.empty() ? "nothing ticked" : fmt::format("{}", fmt::join(parts, ", "));
}

}  // namespace

void AspectTally::add(double score, const std::vector<std::string>& good, const std::vector<std::string>& bad) {
  ++judged;
  if (score == 1.0) ++preferred;
  else if (score == 0.0) ++not_preferred;
  else ++tied;
  for (const std::string& a : good) ++satisfactory[a];
  for (const std::string& a : bad) ++needs_improvement[a];
}

std::string human_feedback_text(const AspectTally& t) {
  if (t.judged == 0) return "No human judgement yet.";
  std::string record = fmt::format("preferred {}, tied {}, not preferred {}", times(t.preferred), times(t.tied),
                                   times(t.not_preferred));
  std::string text = render_template(prompt_text("feedback_human"),
                                     {{"how_often", times(t.judged)}, {"record", record},
                                      {"satisfactory", aspect_list(t.satisfactory, t.judged)},
                                      {"needs_improvement", aspect_list(t.needs_improvement, t.judged)}});
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace rv::evo
