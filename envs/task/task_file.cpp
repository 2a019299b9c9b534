#include "envs/task/task_file.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace rv::envs {

const char* aggregate_name(AggregateOver over) {
  switch (over) {
    case AggregateOver::Mean: return "mean";
    case AggregateOver::Sum: return "sum";
    case AggregateOver::Final: return "final";
    case AggregateOver::Min: return "min";
    case AggregateOver::Max: return "max";
  }
  return "?";
}

namespace {

using namespace rv::config;
using T = TaskSpec;

#define FIELD RV_CONFIG_FIELD

const Table<AspectMeasure>& aspect_table() {
  static const Table<AspectMeasure> t({
      string<AspectMeasure>(FIELD(label), "what the judges read (\"lane keeping\")"),
      string<AspectMeasure>(FIELD(component), "the component of aspects.rv that scores it"),
      choice<AspectMeasure>(FIELD(over), {{"mean", AspectOver::Mean}, {"min", AspectOver::Min}, {"max", AspectOver::Max}},
                            "how an episode's steps make its score"),
  });
  return t;
}

std::vector<KeySpec> task_keys() {
  return {
      string<T>(FIELD(task.name), "the task's name: programs write `reward NAME for TASK(...)`"),
      string<T>(FIELD(task.title), "a short title"),
      string<T>(FIELD(task.description), "what the task is, for the prompts and the feedback page"),
      string<T>(FIELD(task.variant_of), "a built-in task this one modifies (its files and keys are the defaults)",
                may_be_empty()),
      boolean<T>(FIELD(task.small), "fast enough for tests, demos and quick presets"),
      integer<T>(FIELD(episode.max_steps), 1, 100000000, "an episode is truncated after this many steps"),
      number<T>(FIELD(episode.control_seconds), 0, 1e6, "simulated seconds per step (0: the simulator's)"),
      string<T>(FIELD(episode.terminate_when), "a bool expression that ends the episode early", may_be_empty()),
      string<T>(FIELD(episode.success_when), "a bool expression: success when it holds at the last step",
                may_be_empty()),
      choice<T>(FIELD(actions.kind), {{"box", std::string("box")}, {"discrete", std::string("discrete")}},
                "continuous values in bounds, or one of several choices"),
      integer<T>(FIELD(actions.size), 0, 1000000, "values (box) or choices (discrete); 0: the simulator's"),
      numbers<T>(FIELD(actions.low), "box: the lower bound (one for all, or one per value)"),
      numbers<T>(FIELD(actions.high), "box: the upper bound"),
      strings<T>(FIELD(actions.meanings), "discrete: what each choice does", true),
      integer<T>(FIELD(actions.neutral), 0, 1000000, "discrete: the choice that does nothing (the zero baseline)"),
      string<T>(FIELD(actions.description), "what an action means, for the prompts", may_be_empty()),
      string<T>(FIELD(observation.description), "what the policy observes, for the prompts", may_be_empty()),
      strings<T>(FIELD(observation.variables), "mujoco: the variables the policy observes, in order", true),
      records<T>(FIELD(aspects), aspect_table(), "the aspects judges tick, each measured by aspects.rv"),
      string<T>(FIELD(fitness.sentence), "the fitness in a sentence, for people and the prompts"),
      string<T>(FIELD(fitness.value), "the per-step value as a float expression", may_be_empty()),
      string<T>(FIELD(fitness.program), "or a program file whose total is the per-step value", may_be_empty()),
      choice<T>(FIELD(fitness.over),
                {{"mean", AggregateOver::Mean}, {"sum", AggregateOver::Sum}, {"final", AggregateOver::Final},
                 {"min", AggregateOver::Min}, {"max", AggregateOver::Max}},
                "how an episode's steps make its fitness"),
      boolean<T>(FIELD(fitness.only_on_success), "an episode that did not succeed gets `otherwise`"),
      number<T>(FIELD(fitness.otherwise), -1e300, 1e300, "the fitness of an episode that did not succeed"),
      number<T>(FIELD(fitness.divide_by), 1e-300, 1e300, "the aggregate is divided by this (a sum as a share)"),
      choice<T>(FIELD(simulator.kind),
                {{"builtin", std::string("builtin")}, {"mujoco", std::string("mujoco")},
                 {"external", std::string("external")}},
                "a built-in task's C++, the generic MuJoCo task, or none (an external trainer)"),
      table<T>(FIELD(simulator.parameters), "settings for a built-in simulator"),
  };
}

std::vector<KeySpec> mujoco_keys() {
  return {
      string<T>(FIELD(mujoco.model), "the MJCF model file", may_be_empty()),
      integer<T>(FIELD(mujoco.frame_skip), 1, 100000, "physics steps per control step"),
      choice<T>(FIELD(mujoco.action_to_ctrl), {{"direct", std::string("direct")}, {"scale", std::string("scale")}},
                "ctrl = action, or the action in [-1, 1] scaled into each actuator's ctrlrange"),
      boolean<T>(FIELD(mujoco.clip_actions), "clip actions to the box before they reach ctrl"),
      number<T>(FIELD(mujoco.qpos_noise), 0, 1e6, "uniform noise on the initial joint positions"),
      number<T>(FIELD(mujoco.qvel_noise), 0, 1e6, "uniform noise on the initial joint velocities"),
      string<T>(FIELD(mujoco.keyframe), "start from this keyframe of the model", may_be_empty()),
      table<T>(FIELD(mujoco.variables), "where each variable comes from: name = \"source\" or [sources]"),
      string<T>(FIELD(render.kind), "how videos are drawn: mujoco, none, or a task's own renderer"),
      string<T>(FIELD(render.camera.name), "a camera of the model (\"\": a free camera)", may_be_empty()),
      string<T>(FIELD(render.camera.track_body), "a body the free camera follows", may_be_empty()),
      number<T>(FIELD(render.camera.distance), 0, 1e6, "the free camera's distance"),
      number<T>(FIELD(render.camera.azimuth), -360, 360, "the free camera's azimuth (degrees)"),
      number<T>(FIELD(render.camera.elevation), -90, 90, "the free camera's elevation (degrees)"),
      integers<T>(FIELD(render.camera.geom_groups), 0, 5, "the geom groups drawn (empty: MuJoCo's default)"),
      boolean<T>(FIELD(render.camera.show_sites), "draw the model's sites"),
  };
}

#undef FIELD

std::string task_toml(const TaskFiles& f) { return f.shown + "/task.toml"; }

SourceSpan span_at(int line, int column) {
  auto l = static_cast<uint32_t>(line), c = static_cast<uint32_t>(column);
  return line ? SourceSpan{l, c, l, c + 1} : SourceSpan{};
}

// Reads task.toml into `spec`; its problems become RV5002/RV5003.
bool read_task_toml(const std::string& text, const std::string& shown, TaskSpec& spec, Diagnostics& diags) {
  try {
    task_file_table().read(spec, text, shown);
    return true;
  } catch (const ConfigError& e) {
    for (const ConfigProblem& p : e.problems()) {
      bool syntax = p.message.rfind("not valid TOML", 0) == 0;
      diags.error(syntax ? "RV5002" : "RV5003", span_at(p.line, p.column), p.message).set_file(shown);
    }
    return false;
  }
}

// The variant's base task, or a note that there is none.
const TaskSpec* variant_base(const std::string& text, const TaskFiles& f, Diagnostics& diags,
                             const std::function<const TaskSpec*(const std::string&)>& find_base) {
  TaskSpec probe;
  try {
    task_file_table().read(probe, text, task_toml(f));
  } catch (const ConfigError&) {
    return nullptr;  // the real read reports it
  }
  if (probe.task.variant_of.empty()) return nullptr;
  const TaskSpec* base = find_base ? find_base(probe.task.variant_of) : nullptr;
  if (!base) {
    diags.error("RV5005", {}, fmt::format("task.variant_of names `{}`, which is not a built-in task",
                                          probe.task.variant_of))
        .set_file(task_toml(f));
  }
  return base;
}

// A file of the folder, or the base's text; RV5001 when `required` and neither.
void read_file(const TaskFiles& f, const std::string& name, std::string& out, bool required, Diagnostics& diags) {
  if (std::optional<std::string> text = f.read(name)) {
    out = std::move(*text);
  } else if (required && out.empty()) {
    diags.error("RV5001", {}, fmt::format("the task folder has no {}", name))
        .set_file(f.shown + "/" + name)
        .help(fmt::format("a task folder holds task.toml, schema.toml and expert.rv (docs/tasks.md)"));
  }
}

void read_schema(const TaskFiles& f, TaskSpec& spec, Diagnostics& diags) {
  std::optional<std::string> text = f.read("schema.toml");
  if (!text) {
    if (!spec.schema) diags.error("RV5001", {}, "the task folder has no schema.toml").set_file(f.shown + "/schema.toml");
    return;
  }
  SourceFile file(f.shown + "/schema.toml", std::move(*text));
  spec.schema = parse_schema(file, diags);
}

void read_files(const TaskFiles& f, TaskSpec& spec, Diagnostics& diags) {
  read_schema(f, spec, diags);
  read_file(f, "expert.rv", spec.expert_program, true, diags);
  read_file(f, "aspects.rv", spec.aspects_program, !spec.aspects.empty(), diags);
  if (!spec.fitness.program.empty()) read_file(f, spec.fitness.program, spec.fitness_program, true, diags);
  read_file(f, "env_reward.rv", spec.env_reward_program, false, diags);
  read_file(f, "policy.rv", spec.policy_program, false, diags);
  if (!spec.mujoco.model.empty()) read_file(f, spec.mujoco.model, spec.model_xml, true, diags);
}

void check_names(const TaskSpec& spec, const std::string& shown, Diagnostics& diags) {
  std::set<std::string> labels, components;
  for (std::size_t k = 0; k < spec.aspects.size(); ++k) {
    const AspectMeasure& a = spec.aspects[k];
    std::string at = fmt::format("aspects[{}].", k);
    if (!labels.insert(a.label).second) {
      diags.error("RV5004", value_span(spec, at + "label"), fmt::format("the aspect \"{}\" is declared twice", a.label))
          .set_file(shown);
    }
    if (!components.insert(a.component).second) {
      diags.error("RV5004", value_span(spec, at + "component"),
                  fmt::format("two aspects are measured by the component `{}`", a.component))
          .set_file(shown);
    }
  }
  static const char* episode[] = {"episode_step", "time", "terminated", "truncated"};
  for (const char* e : episode) {
    if (spec.schema && spec.schema->find(e)) {
      diags.error("RV5004", {}, fmt::format("schema.toml declares `{}`, which is an episode variable of every task", e))
          .set_file(shown)
          .help("rename the variable: fitness, success and termination expressions see the episode's own");
    }
  }
}

void check_actions(const TaskSpec& spec, const std::string& shown, Diagnostics& diags) {
  const ActionSpec& a = spec.actions;
  auto fail = [&](const char* key, std::string m) {
    diags.error("RV5005", value_span(spec, key), std::move(m)).set_file(shown);
  };
  if (a.kind == "discrete") {
    if (!a.meanings.empty() && a.size != 0 && static_cast<std::size_t>(a.size) != a.meanings.size()) {
      fail("actions.meanings", fmt::format("actions.size is {} but actions.meanings names {}", a.size, a.meanings.size()));
    }
    return;
  }
  auto fits = [&](const std::vector<double>& v) {
    return !v.empty() && (v.size() == 1 || a.size == 0 || v.size() == std::size_t(a.size));
  };
  if (!fits(a.low) || !fits(a.high)) {
    fail(fits(a.low) ? "actions.high" : "actions.low",
         fmt::format("actions.low and actions.high must hold 1 or {} values", a.size));
    return;
  }
  for (std::size_t i = 0; i < std::max(a.low.size(), a.high.size()); ++i) {
    double lo = a.low[std::min(i, a.low.size() - 1)], hi = a.high[std::min(i, a.high.size() - 1)];
    if (!(lo < hi)) fail("actions.low", fmt::format("actions: low {} is not below high {} for action {}", lo, hi, i));
  }
}

void check_spec(const TaskSpec& spec, const std::string& shown, Diagnostics& diags) {
  auto fail = [&](const char* key, std::string m) -> Diagnostic& {
    return diags.error("RV5005", value_span(spec, key), std::move(m)).set_file(shown);
  };
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  if (!std::regex_match(spec.task.name, identifier)) {
    fail("task.name", fmt::format("task.name `{}` is not a name programs can write after `for`", spec.task.name));
  }
  if (spec.schema && spec.schema->name != spec.task.name) {
    fail("task.name", fmt::format("schema.toml is for `{}`, task.toml for `{}`", spec.schema->name, spec.task.name))
        .help("set [environment] name in schema.toml to the task's name");
  }
  if (spec.fitness.value.empty() == spec.fitness.program.empty()) {
    fail("fitness", "the fitness needs exactly one of fitness.value (an expression) and fitness.program (a file)");
  }
  if (spec.fitness.only_on_success && spec.episode.success_when.empty() && spec.fitness.program.empty()) {
    fail("fitness.only_on_success", "fitness.only_on_success needs episode.success_when, or a fitness.program "
                                    "with a `success = c` output");
  }
  if (spec.simulator.kind == "mujoco" && spec.mujoco.model.empty()) fail("simulator.kind", "a mujoco task needs mujoco.model");
  check_actions(spec, shown, diags);
  check_names(spec, shown, diags);
}

}  // namespace

const Table<TaskSpec>& task_file_table() {
  static const Table<TaskSpec> table = [] {
    std::vector<KeySpec> keys = task_keys();
    for (KeySpec& k : mujoco_keys()) keys.push_back(std::move(k));
    return Table<TaskSpec>(std::move(keys));
  }();
  return table;
}

SourceSpan value_span(const TaskSpec& spec, const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse(spec.task_toml);
  } catch (const toml::parse_error&) {
    return {};
  }
  toml::node_view<toml::node> node = doc.at_path(path);
  if (!node || !node.node()->source().begin) return {};
  const toml::source_position& b = node.node()->source().begin;
  return span_at(static_cast<int>(b.line), static_cast<int>(b.column));
}

TaskFiles folder_files(const std::string& dir) {
  namespace fs = std::filesystem;
  auto tidy = [](std::string p) {
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    return p.empty() ? std::string(".") : p;
  };
  std::string abs = tidy(fs::absolute(dir).lexically_normal().string());
  // Diagnostics name the folder as the user did (a relative path stays relative).
  std::string shown = tidy(fs::path(dir).lexically_normal().string());
  return {abs, shown, [abs](const std::string& file) -> std::optional<std::string> {
            fs::path p = fs::path(abs) / file;
            std::error_code ec;
            if (!fs::is_regular_file(p, ec)) return std::nullopt;
            std::ifstream in(p, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            return text.str();
          }};
}

std::optional<TaskSpec> load_task(const TaskFiles& files, Diagnostics& diags,
                                  const std::function<const TaskSpec*(const std::string&)>& find_base) {
  std::optional<std::string> text = files.read("task.toml");
  if (!text) {
    diags.error("RV5001", {}, fmt::format("{} holds no task.toml", files.shown.empty() ? "." : files.shown))
        .set_file(task_toml(files))
        .help("a task folder holds task.toml, schema.toml and expert.rv (docs/tasks.md); `revolvec task new` makes one");
    return std::nullopt;
  }
  std::size_t before = diags.error_count();
  const TaskSpec* base = variant_base(*text, files, diags, find_base);
  TaskSpec spec = base ? *base : TaskSpec{};
  if (read_task_toml(*text, task_toml(files), spec, diags)) {
    spec.folder = files.folder;
    spec.shown = files.shown;
    spec.task_toml = *text;
    read_files(files, spec, diags);
    check_spec(spec, task_toml(files), diags);
  }
  if (diags.error_count() > before) return std::nullopt;
  return spec;
}

}  // namespace rv::envs
