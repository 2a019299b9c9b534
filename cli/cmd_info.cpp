// Reference commands: `explain CODE`, `envs [show NAME]`, `builtins`.
#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "compiler/builtins/builtins.h"
#include "compiler/diagnostics/codes.h"
#include "envs/registry.h"
#include "envs/schemas.h"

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

int run_envs_list() {
  for (const envs::EnvEntry& e : envs::env_registry()) {
    const Schema* s = envs::builtin_schemas().find(e.name);
    std::unique_ptr<envs::Env> env = e.make();
    std::cout << fmt::format("{:10} {:38} {:18} obs {:3}  {} variables{}\n", e.name, s->title,
                             env->action_space().describe(), env->observation_size(),
                             s->variables.size(), e.small ? "  (small)" : "");
  }
  return 0;
}

namespace {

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

}  // namespace

int run_envs_show(const std::string& name) {
  const Schema* s = envs::builtin_schemas().find(name);
  const envs::EnvEntry* e = envs::find_env(name);
  if (!s || !e) {
    std::cerr << "revolvec envs show: unknown environment `" << name << "` (known: "
              << envs::env_names() << ")\n";
    return 2;
  }
  std::unique_ptr<envs::Env> env = e->make();
  const envs::TaskInfo& t = e->task;
  std::cout << fmt::format("{}: {}\n\n{}\n\n", s->name, s->title, s->description);
  std::cout << fmt::format("action space:      {}\n  {}\n", env->action_space().describe(), t.actions);
  std::cout << fmt::format("observation space: Box({} values)\n  {}\n", env->observation_size(),
                           t.observation);
  std::cout << fmt::format("episode:           at most {} steps of {} s\n", t.max_episode_steps,
                           env->step_seconds());
  std::cout << fmt::format("fitness:           {}\n", t.fitness);
  std::string aspects;
  for (const std::string& a : t.aspects) aspects += (aspects.empty() ? "" : ", ") + a;
  std::cout << fmt::format("judged on:         {}\n\n", aspects);
  print_schema_variables(*s);
  std::cout << fmt::format("\nexpert reward (envs/{}/expert.rv):\n{}", name, e->expert_program);
  return 0;
}

int run_builtins(const std::string& format) {
  std::cout << (format == "markdown" ? builtins_markdown() : builtins_reference_card());
  return 0;
}

}  // namespace rv::cli
