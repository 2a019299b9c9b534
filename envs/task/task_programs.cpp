#include "envs/task/task_programs.h"

#include <fmt/format.h>

#include <regex>
#include <set>

#include "compiler/frontend.h"
#include "envs/task/task_file.h"

namespace rv::envs {

Schema episode_schema(const Schema& task) {
  Schema s = task;
  struct Extra {
    const char* name;
    Type type;
    const char* unit;
    const char* description;
  };
  const Extra extras[] = {
      {"episode_step", Type::int_(), "", "steps taken in this episode (1 on the first step)"},
      {"time", Type::float_(), "s", "simulated seconds since the episode began"},
      {"terminated", Type::bool_(), "", "this step ended the episode early (the task's termination)"},
      {"truncated", Type::bool_(), "", "this step ended the episode at its step limit"},
  };
  for (const Extra& e : extras) {
    SchemaVariable v;
    v.name = e.name;
    v.type = e.type;
    v.unit = e.unit;
    v.description = e.description;
    v.slot = s.slot_count++;
    s.variables.push_back(std::move(v));
  }
  return s;
}

namespace {

// Where an inline expression's text begins in task.toml.
struct Place {
  uint32_t line = 0, column = 0;
};

std::optional<Place> value_place(const TaskSpec& spec, const std::string& path) {
  SourceSpan span = value_span(spec, path);
  if (!span.valid()) return std::nullopt;
  Place p{span.line, span.column};
  SourceFile file("task.toml", spec.task_toml);
  std::string_view line = file.line(p.line);
  std::size_t at = p.column - 1;
  bool multi = line.substr(at, 3) == "\"\"\"" || line.substr(at, 3) == "'''";
  if (multi && at + 3 >= line.size()) return Place{p.line + 1, 1};  // the text starts on the next line
  p.column += multi ? 3 : 1;
  return p;
}

// The schema variables an expression names (its other names are the checker's to report).
std::string header_inputs(const Schema& schema, const std::string& expr) {
  static const std::regex word("[A-Za-z_][A-Za-z0-9_]*");
  std::set<std::string> seen;
  std::vector<std::string> inputs;
  for (auto it = std::sregex_iterator(expr.begin(), expr.end(), word); it != std::sregex_iterator(); ++it) {
    std::string n = it->str();
    const SchemaVariable* v = schema.find(n);
    if (v && seen.insert(n).second) inputs.push_back(fmt::format("{}: {}", n, to_string(v->type)));
  }
  return fmt::format("{}", fmt::join(inputs, ", "));
}

// A diagnostic of the expression's program moved to the expression's place in task.toml.
Diagnostic moved(Diagnostic d, const std::optional<Place>& place, uint32_t first_column, const std::string& file) {
  d.file = file;
  if (!place || !d.span.valid() || d.span.line < 2) {
    d.span = {};
    return d;
  }
  auto line = [&](uint32_t l) { return place->line + (l - 2); };
  auto column = [&](uint32_t l, uint32_t c) { return l == 2 ? place->column + (c - first_column) : c; };
  d.span = {line(d.span.line), column(d.span.line, d.span.column), line(d.span.end_line),
            column(d.span.end_line, d.span.end_column)};
  return d;
}

// The schema programs are checked against: under the task's name, and for
// a variant also under its base's (the programs it inherits name the base).
SchemaLibrary library_of(const TaskSpec& spec, const Schema& schema) {
  SchemaLibrary lib;
  lib.add(schema);
  if (!spec.task.variant_of.empty()) {
    Schema as_base = schema;
    as_base.name = spec.task.variant_of;
    lib.add(std::move(as_base));
  }
  return lib;
}

std::shared_ptr<CompiledReward> compiled(const std::optional<checked::Program>& p) {
  return p ? std::make_shared<CompiledReward>(compile_reward(*p, {OptLevel::O2})) : nullptr;
}

// An expression of task.toml (at `path`) as the total of a small program;
// a condition is 1.0 when it holds, else 0.0.
std::optional<checked::Program> check_expression(const TaskSpec& spec, const Schema& schema, const std::string& path,
                                                 const std::string& expr, bool condition, Diagnostics& diags,
                                                 bool& ok) {
  std::string prefix = condition ? "if (" : "(", suffix = condition ? ") then 1.0 else 0.0" : ")";
  std::string indent = "    total = ";
  std::string text = fmt::format("reward {} for {}({}) {{\n{}{}{}{}\n}}\n", path.substr(path.rfind('.') + 1),
                                 spec.task.name, header_inputs(schema, expr), indent, prefix, expr, suffix);
  FrontendOptions o;
  o.lint = false;
  FrontendResult r = check_text(spec.shown + "/task.toml", text, library_of(spec, schema), o);
  std::optional<Place> place = value_place(spec, path);
  auto first_column = static_cast<uint32_t>(indent.size() + prefix.size() + 1);
  for (const Diagnostic& d : r.diags.sorted()) {
    Diagnostic m = moved(d, place, first_column, spec.shown + "/task.toml");
    m.notes.insert(m.notes.begin(), fmt::format("in `{}`", path));
    Diagnostic& added = m.severity == Severity::Error ? diags.error(m.code, m.span, m.message)
                                                      : diags.warning(m.code, m.span, m.message);
    added = m;
  }
  if (!r.ok()) {
    ok = false;
    return std::nullopt;
  }
  return std::move(r.checked);
}

// A program file of the folder, checked against `schema` under the task's name.
std::optional<FrontendResult> check_file_program(const TaskSpec& spec, const Schema& schema, const std::string& file,
                                                 const std::string& text, Diagnostics& diags) {
  FrontendOptions o;
  o.lint = false;
  std::string shown = spec.shown + "/" + file;
  FrontendResult r = check_text(shown, text, library_of(spec, schema), o);
  for (Diagnostic d : r.diags.sorted()) {
    d.file = shown;
    Diagnostic& added = d.severity == Severity::Error ? diags.error(d.code, d.span, d.message)
                                                      : diags.warning(d.code, d.span, d.message);
    added = d;
  }
  if (!r.ok()) return std::nullopt;
  if (r.checked->env != spec.task.name && r.checked->env != spec.task.variant_of) {
    diags.error("RV5005", {}, fmt::format("{} is written for `{}`, not `{}`", file, r.checked->env, spec.task.name))
        .set_file(shown);
    return std::nullopt;
  }
  return r;
}

bool has_component(const checked::Program& p, const std::string& name) {
  for (const checked::Component& c : p.components) {
    if (c.name == name) return true;
  }
  return false;
}

void check_aspects(const TaskSpec& spec, const FrontendResult& r, Diagnostics& diags, bool& ok) {
  for (std::size_t k = 0; k < spec.aspects.size(); ++k) {
    const AspectMeasure& a = spec.aspects[k];
    if (has_component(*r.checked, a.component)) continue;
    diags.error("RV5005", value_span(spec, fmt::format("aspects[{}].component", k)),
                fmt::format("the aspect \"{}\" is measured by `{}`, which aspects.rv does not define", a.label,
                            a.component))
        .set_file(spec.shown + "/task.toml");
    ok = false;
  }
}

void check_policy(const TaskSpec& spec, const FrontendResult& r, Diagnostics& diags, bool& ok) {
  std::size_t want = spec.actions.kind == "box" ? static_cast<std::size_t>(spec.actions.size) : 0;
  if (want == 0 || checked::term_count(*r.checked) == want) return;
  diags.error("RV5005", {}, fmt::format("policy.rv has {} components, and the task takes {} actions: one component "
                                        "per action, in order", checked::term_count(*r.checked), want))
      .set_file(spec.shown + "/policy.rv");
  ok = false;
}

// A program file when there is text for it: checked, then `fit` (the place's own rules).
template <class Fit>
std::optional<checked::Program> file_program(const TaskSpec& spec, const Schema& schema, const std::string& file,
                                             const std::string& text, Diagnostics& diags, bool& ok, Fit fit) {
  if (text.empty()) return std::nullopt;
  std::optional<FrontendResult> r = check_file_program(spec, schema, file, text, diags);
  if (!r) return ok = false, std::nullopt;
  bool fits = true;
  fit(*r, fits);
  if (!fits) return ok = false, std::nullopt;
  return std::move(r->checked);
}

}  // namespace

std::optional<CheckedTaskPrograms> check_task_programs(const TaskSpec& spec, Diagnostics& diags) {
  if (!spec.schema) return std::nullopt;
  Schema episode = episode_schema(*spec.schema);
  CheckedTaskPrograms p;
  bool ok = true;
  auto none = [](const FrontendResult&, bool&) {};
  const FitnessSpec& f = spec.fitness;
  auto success_source = [&](const FrontendResult& r, bool& fits) {
    if (!f.only_on_success || !spec.episode.success_when.empty() || checked::has_success_output(*r.checked)) return;
    diags.error("RV5005", value_span(spec, "fitness.only_on_success"),
                "fitness.only_on_success needs episode.success_when, or a `success = c` output in " + f.program)
        .set_file(spec.shown + "/task.toml");
    fits = false;
  };
  p.fitness = f.value.empty() ? file_program(spec, episode, f.program, spec.fitness_program, diags, ok, success_source)
                              : check_expression(spec, episode, "fitness.value", f.value, false, diags, ok);
  if (!spec.episode.success_when.empty()) {
    p.success = check_expression(spec, episode, "episode.success_when", spec.episode.success_when, true, diags, ok);
  }
  if (!spec.episode.terminate_when.empty()) {
    Schema without = episode;  // termination is decided before terminated and truncated exist
    without.variables.resize(without.variables.size() - 2);
    without.slot_count -= 2;
    p.terminate = check_expression(spec, without, "episode.terminate_when", spec.episode.terminate_when, true, diags, ok);
  }
  const Schema& task = *spec.schema;
  p.aspects = file_program(spec, task, "aspects.rv", spec.aspects_program, diags, ok,
                           [&](const FrontendResult& r, bool& fits) { check_aspects(spec, r, diags, fits); });
  p.expert = file_program(spec, task, "expert.rv", spec.expert_program, diags, ok, none);
  p.env_reward = file_program(spec, task, "env_reward.rv", spec.env_reward_program, diags, ok, none);
  p.policy = file_program(spec, task, "policy.rv", spec.policy_program, diags, ok,
                          [&](const FrontendResult& r, bool& fits) { check_policy(spec, r, diags, fits); });
  if (!ok) return std::nullopt;
  return p;
}

TaskPrograms compile_task_programs(const CheckedTaskPrograms& c) {
  TaskPrograms p;
  p.fitness = compiled(c.fitness);
  p.success = compiled(c.success);
  p.terminate = compiled(c.terminate);
  p.aspects = compiled(c.aspects);
  p.expert = compiled(c.expert);
  p.env_reward = c.env_reward ? compiled(c.env_reward) : p.expert;  // the expert reward unless env_reward.rv
  p.policy = compiled(c.policy);
  return p;
}

}  // namespace rv::envs
