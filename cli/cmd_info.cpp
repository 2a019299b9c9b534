// Reference commands: `explain CODE`, `tasks [DIR...]` and `tasks show
// NAME|DIR` (also spelled `envs`), `builtins`.
#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "compiler/builtins/builtins.h"
#include "compiler/diagnostics/codes.h"
#include "envs/registry.h"

namespace rv::cli {

int run_explain(const std::optional<std::string>& code) {
  if (!code) {
    for (const CodeInfo& c : all_codes()) {
      std::cout << fmt::format("{}  {:7}  {}\n", c.code,
                               c.severity == Severity::Error ? "error" : "warning", c.title);
    }
    return 0;
  }
  std::string wanted = *code;
  for (char& ch : wanted) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const CodeInfo* info = find_code(wanted);
  if (!info) {
    std::cerr << "revolvec explain: unknown code `" << *code
              << "` (run `revolvec explain` for the list)\n";
    return 2;
  }
  std::cout << fmt::format("{} ({}): {}\n\n{}\n", info->code,
                           info->severity == Severity::Error ? "error" : "warning", info->title,
                           info->explanation);
  return 0;
}

namespace {

std::string list_line(const envs::Task& t) {
  const Schema& s = *t.spec().schema;
  std::string space = "-", obs = "-";
  if (t.simulated()) {
    std::unique_ptr<envs::Env> env = t.make_env();
    space = env->action_space().describe();
    obs = std::to_string(env->observation_size());
  }
  std::string kind = t.spec().simulator.kind == "builtin" ? "" : " (" + t.spec().simulator.kind + ")";
  std::string variant = t.spec().task.variant_of.empty() ? "" : " (variant of " + t.spec().task.variant_of + ")";
  return fmt::format("{:10} {:38} {:18} obs {:>3}  {} variables{}{}{}\n", t.name(), t.info().title, space, obs,
                     s.variables.size(), t.small() ? "  (small)" : "", variant, kind);
}

void print_schema_variables(const Schema& s) {
  std::cout << fmt::format("variables ({} f64 slots):\n", s.slot_count);
  for (const SchemaVariable& v : s.variables) {
    std::cout << fmt::format("  {:24} {:11} {:10} slot {:3}  {}\n", v.name, to_string(v.type),
                             v.unit, v.slot, v.description);
  }
  if (!s.slices.empty()) std::cout << "named slices:\n";
  for (const SchemaVariable& v : s.slices) {
    std::string where = v.type.is_vector()
                            ? fmt::format("{}[{}:{}]", *v.slice_of, v.slice_start, v.slice_start + v.type.length)
                            : fmt::format("{}[{}]", *v.slice_of, v.slice_start);
    std::cout << fmt::format("  {:24} {:11} {:10} {:22} {}\n", v.name, to_string(v.type), v.unit,
                             where, v.description);
  }
}

void print_episode(const envs::Task& t) {
  const envs::TaskInfo& info = t.info();
  if (t.simulated()) {
    std::unique_ptr<envs::Env> env = t.make_env();
    std::cout << fmt::format("action space:      {}\n  {}\n", env->action_space().describe(), info.actions);
    std::cout << fmt::format("observation space: Box({} values)\n  {}\n", env->observation_size(), info.observation);
    std::cout << fmt::format("episode:           at most {} steps of {} s\n", info.max_episode_steps,
                             env->step_seconds());
  } else {
    std::cout << fmt::format("simulator:         none in revolvec (an external trainer: training.command)\n");
    std::cout << fmt::format("actions:           {}\nobservation:       {}\n", info.actions, info.observation);
    std::cout << fmt::format("episode:           at most {} steps\n", info.max_episode_steps);
  }
}

}  // namespace

int run_tasks_list(const std::vector<std::string>& folders) {
  try {
    for (const auto& t : envs::builtin_tasks()) std::cout << list_line(*t);
    for (const std::string& f : folders) std::cout << list_line(*envs::load_task(f));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "revolvec tasks: " << e.what() << "\n";
    return 2;
  }
}

int run_tasks_show(const std::string& name_or_dir) {
  std::shared_ptr<const envs::Task> t;
  try {
    t = envs::load_task(name_or_dir);
  } catch (const envs::TaskError& e) {
    std::cerr << "revolvec tasks show: " << e.what() << (std::string(e.what()).back() == '\n' ? "" : "\n");
    return 2;
  }
  const envs::TaskInfo& info = t->info();
  std::cout << fmt::format("{}: {}{}\n\n{}\n\n", t->name(), info.title,
                           t->builtin() ? "" : fmt::format(" ({})", t->spec().folder), info.description);
  print_episode(*t);
  std::cout << fmt::format("fitness:           {}\n", info.fitness);
  std::string aspects;
  for (const std::string& a : info.aspects) aspects += (aspects.empty() ? "" : ", ") + a;
  std::cout << fmt::format("judged on:         {}\n\n", aspects.empty() ? "(no aspects declared)" : aspects);
  print_schema_variables(*t->spec().schema);
  std::cout << fmt::format("\nexpert reward ({}/expert.rv):\n{}", t->spec().shown, t->expert_program());
  return 0;
}

int run_builtins(const std::string& format) {
  std::cout << (format == "markdown" ? builtins_markdown() : builtins_reference_card());
  return 0;
}

}  // namespace rv::cli
