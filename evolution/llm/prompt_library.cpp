#include "evolution/llm/prompt_library.h"

#include <fmt/format.h>

#include <span>
#include <stdexcept>

#include "compiler/builtins/builtins.h"
#include "compiler/support/embedded_file.h"
#include "envs/registry.h"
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

std::string variables_text(const std::string& task) {
  const Schema* s = &*envs::load_task(task)->spec().schema;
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

std::string system_prompt(const std::string& task, FeedbackMode mode, const PromptsSection& prompts) {
  std::shared_ptr<const envs::Task> t = envs::load_task(task);
  const envs::TaskInfo& info = t->info();
  std::string fitness =
      mode != FeedbackMode::Auto       ? "Trained policies are judged by people who watch videos of them."
      : prompts.show_fitness_definition ? fmt::format("Trained policies are scored by this fitness function: {}.", info.fitness)
                                        : "Each trained policy gets a fitness score that reflects how well it performs "
                                          "the task (higher is better).";
  return render_template(prompt_text("system"),
                         {{"title", info.title}, {"description", info.description},
                          {"max_steps", std::to_string(info.max_episode_steps)}, {"actions", info.actions},
                          {"observation", info.observation}, {"fitness_note", fitness}, {"env", t->name()},
                          {"reference_card", builtins_reference_card()}, {"variables", variables_text(task)}});
}

namespace {

StatsTextOptions stats_options(const PromptsSection& p) { return {p.max_checkpoints, p.still_threshold}; }

// What one parent's training showed: its score, the judges' remarks (human
// and simulated feedback) and its component statistics.
std::string report(const ParentInfo& p, FeedbackMode mode, const PromptsSection& prompts) {
  std::string out = mode == FeedbackMode::Auto ? fmt::format("Fitness: {:.4g}\n\n", p.fitness)
                                               : fmt::format("Rating: {:.4g}\n\n", p.fitness);
  if (mode != FeedbackMode::Auto && !p.feedback.empty()) out += fmt::format("What the judges said: {}\n\n", p.feedback);
  return out + fmt::format("Component values during training:\n{}\n", component_stats_text(p.component_stats,
                                                                                                stats_options(prompts)));
}

std::string parents_text(const std::vector<ParentInfo>& parents, FeedbackMode mode, const PromptsSection& prompts) {
  std::string out;
  int k = 1;
  for (const ParentInfo& p : parents) {
    out += fmt::format("## Reward program {}\n\n```rv\n{}```\n\n{}\n", k++, p.program, report(p, mode, prompts));
  }
  return out;
}

}  // namespace

std::string operation_prompt(const OperatorRequest& r, FeedbackMode mode, const PromptsSection& prompts) {
  std::string variant = mode == FeedbackMode::Auto ? "_auto" : "_human";
  switch (r.kind) {
    case OperationKind::Init: return render_template(prompt_text("init"), {});
    case OperationKind::Mutation:
      return render_template(prompt_text("mutation" + variant), {{"parents", parents_text(r.parents, mode, prompts)}});
    case OperationKind::Crossover:
      return render_template(prompt_text("crossover" + variant), {{"parents", parents_text(r.parents, mode, prompts)}});
    case OperationKind::Reflection:
      if (r.parents.empty()) throw std::invalid_argument("a reflection needs the best program");
      return render_template(prompt_text("reflection" + variant), {{"reflection", report(r.parents[0], mode, prompts)}});
  }
  return "";
}

std::vector<ChatMessage> conversation(const std::string& env, const OperatorRequest& r, FeedbackMode mode,
                                   const PromptsSection& prompts) {
  std::vector<ChatMessage> turns{{"system", system_prompt(env, mode, prompts)}};
  if (r.kind == OperationKind::Reflection) {
    OperatorRequest init = r;
    init.kind = OperationKind::Init;
    turns.push_back({"user", operation_prompt(init, mode, prompts)});
    turns.push_back({"assistant", fmt::format("```rv\n{}```", r.parents.at(0).program)});
  }
  turns.push_back({"user", operation_prompt(r, mode, prompts)});
  return turns;
}

std::string repair_prompt(const std::string& problem) {
  return render_template(prompt_text("repair"), {{"problem", problem}});
}

}  // namespace rv::evo
