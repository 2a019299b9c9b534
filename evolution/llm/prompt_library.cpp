#include "evolution/llm/prompt_library.h"

#include <fmt/format.h>

#include <span>
#include <stdexcept>

#include "compiler/builtins/builtins.h"
#include "compiler/support/embedded_file.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "evolution/feedback/stats_text.h"

namespace rv::evo {

std::span<const EmbeddedFile> embedded_prompts();  // generated from prompts/*.md

std::string render_template(const std::string& text, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    std::size_t open = text.find("{{", at);
    if (open == std::string::npos) break;
    std::size_t close = text.find("}}", open);
    if (close == std::string::npos) break;
    std::string key = text.substr(open + 2, close - open - 2);
    auto it = values.find(key);
    if (it == values.end()) throw std::invalid_argument(fmt::format("prompt placeholder {{{{{}}}}} has no value", key));
    out += text.substr(at, open - at) + it->second;
    at = close + 2;
  }
  return out + text.substr(at);
}

std::string prompt_text(const std::string& name) {
  for (const EmbeddedFile& f : embedded_prompts()) {
    if (f.name == name) return std::string(f.text);
  }
  throw std::invalid_argument(fmt::format("no prompt `{}`", name));
}

std::string variables_text(const std::string& env) {
  const Schema* s = envs::builtin_schemas().find(env);
  if (!s) throw std::invalid_argument(fmt::format("no schema for `{}`", env));
  std::string out;
  auto line = [&](const SchemaVariable& v, const std::string& extra) {
    out += fmt::format("- `{}: {}`{}{}: {}\n", v.name, to_string(v.type), v.unit.empty() ? "" : fmt::format(" ({})", v.unit),
                       extra, v.description);
  };
  for (const SchemaVariable& v : s->variables) line(v, "");
  for (const SchemaVariable& v : s->slices) {
    line(v, fmt::format(" [part of `{}`, from element {}]", *v.slice_of, v.slice_start));
  }
  return out;
}

std::string system_prompt(const std::string& env, FeedbackMode mode) {
  const envs::EnvEntry* e = envs::find_env(env);
  if (!e) throw std::invalid_argument(fmt::format("unknown environment `{}`", env));
  std::string fitness = mode == FeedbackMode::Auto
                            ? fmt::format("Trained policies are scored by this fitness function: {}.", e->task.fitness)
                            : "Trained policies are judged by people who watch videos of them.";
  return render_template(prompt_text("system"),
                         {{"title", e->task.title}, {"description", e->task.description},
                          {"max_steps", std::to_string(e->task.max_episode_steps)}, {"actions", e->task.actions},
                          {"observation", e->task.observation}, {"fitness_note", fitness}, {"env", env},
                          {"reference_card", builtins_reference_card()}, {"variables", variables_text(env)}});
}

namespace {

std::string parents_text(const std::vector<ParentInfo>& parents, FeedbackMode mode) {
  std::string out;
  int k = 1;
  for (const ParentInfo& p : parents) {
    const char* score = mode == FeedbackMode::Auto ? "fitness" : "rating";
    out += fmt::format("## Reward program {} ({} {:.4g})\n\n```rv\n{}```\n\n", k++, score, p.fitness, p.program);
    if (mode != FeedbackMode::Auto && !p.feedback.empty()) out += fmt::format("What the judges said: {}\n\n", p.feedback);
    out += fmt::format("Component values during training:\n{}\n\n", component_stats_text(p.component_stats));
  }
  return out;
}

}  // namespace

std::string operation_prompt(const OperatorRequest& r, FeedbackMode mode) {
  std::string variant = mode == FeedbackMode::Auto ? "_auto" : "_human";
  switch (r.kind) {
    case OperationKind::Init: return render_template(prompt_text("init"), {});
    case OperationKind::Mutation:
      return render_template(prompt_text("mutation" + variant), {{"parents", parents_text(r.parents, mode)}});
    case OperationKind::Crossover:
      return render_template(prompt_text("crossover" + variant), {{"parents", parents_text(r.parents, mode)}});
  }
  return "";
}

std::string repair_prompt(const std::string& problem) {
  return render_template(prompt_text("repair"), {{"problem", problem}});
}

}  // namespace rv::evo
