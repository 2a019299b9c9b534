#include "envs/registry.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "compiler/diagnostics/render.h"
#include "compiler/support/embedded_file.h"
#include "envs/mujoco/mjcf_env.h"
#include "envs/schemas.h"
#include "envs/task/task_file.h"

namespace rv::envs {

std::span<const EmbeddedFile> embedded_task_files();  // generated: "TASK/FILE" for every built-in folder's data

namespace {

namespace fs = std::filesystem;

TaskInfo info_of(const TaskSpec& s) {
  TaskInfo t;
  t.name = s.task.name;
  t.title = s.task.title;
  t.description = s.task.description;
  for (const AspectMeasure& a : s.aspects) t.aspects.push_back(a.label);
  t.fitness = s.fitness.sentence;
  t.actions = s.actions.description;
  t.observation = s.observation.description;
  t.max_episode_steps = s.episode.max_steps;
  return t;
}

const std::vector<TaskCode>& codes() {
  static const std::vector<TaskCode> all = builtin_task_codes();
  return all;
}

// The C++ that simulates a built-in-simulator task: its folder's, or for a
// variant its base's.
const TaskCode* code_for(const TaskSpec& s) {
  const std::string& folder = s.task.variant_of.empty() ? s.task.name : s.task.variant_of;
  for (const TaskCode& c : codes()) {
    if (c.name == folder) return &c;
  }
  return nullptr;
}

TaskFiles embedded_files(const std::string& task) {
  return {"", "envs/" + task, [task](const std::string& file) -> std::optional<std::string> {
            std::string key = task + "/" + file;
            for (const EmbeddedFile& f : embedded_task_files()) {
              if (f.name == key) return std::string(f.text);
            }
            return std::nullopt;
          }};
}

// Reads a task and checks its programs; the registry's own checks of the
// simulator follow. nullptr when there were errors.
std::shared_ptr<const Task> read_task(const TaskFiles& files, Diagnostics& diags,
                                      const std::function<const TaskSpec*(const std::string&)>& base) {
  std::optional<TaskSpec> spec = load_task(files, diags, base);
  if (!spec) return nullptr;
  std::optional<CheckedTaskPrograms> programs = check_task_programs(*spec, diags);
  if (!programs) return nullptr;
  const TaskCode* code = nullptr;
  if (spec->simulator.kind == "builtin") {
    code = code_for(*spec);
    if (!code) {
      diags.error("RV5005", {}, fmt::format("simulator.kind is builtin, but no built-in task folder `{}` has a simulator",
                                            spec->task.variant_of.empty() ? spec->task.name : spec->task.variant_of))
          .set_file(files.shown + "/task.toml")
          .help("a task of your own is kind = \"mujoco\" (an MJCF model) or kind = \"external\" (your trainer)");
      return nullptr;
    }
  }
  if (spec->simulator.kind == "mujoco" && !check_mjcf_task(*spec, diags)) return nullptr;
  return std::make_shared<const Task>(std::make_shared<const TaskSpec>(std::move(*spec)), std::move(*programs), code);
}

std::vector<std::string> builtin_names() {
  std::vector<std::string> names;
  for (const EmbeddedFile& f : embedded_task_files()) {
    std::string n(f.name);
    if (n.size() > 10 && n.compare(n.size() - 10, 10, "/task.toml") == 0) names.push_back(n.substr(0, n.size() - 10));
  }
  return names;
}

std::vector<std::shared_ptr<const Task>> load_builtins() {
  std::vector<std::shared_ptr<const Task>> all;
  auto base = [&all](const std::string& name) -> const TaskSpec* {
    for (const auto& t : all) {
      if (t->name() == name) return &t->spec();
    }
    return nullptr;
  };
  for (const std::string& name : builtin_names()) {
    Diagnostics diags;
    std::shared_ptr<const Task> t = read_task(embedded_files(name), diags, base);
    if (!t) {  // a shipped task that does not load is a build defect
      std::fprintf(stderr, "built-in task `%s` does not load:\n", name.c_str());
      for (const Diagnostic& d : diags.sorted()) std::fprintf(stderr, "  %s: %s\n", d.file.c_str(), d.message.c_str());
      std::abort();
    }
    all.push_back(std::move(t));
  }
  return all;
}

bool looks_like_path(const std::string& s) {
  std::error_code ec;
  return s.find('/') != std::string::npos || fs::is_directory(s, ec);
}

}  // namespace

Task::Task(std::shared_ptr<const TaskSpec> spec, CheckedTaskPrograms programs, const TaskCode* code)
    : spec_(std::move(spec)), checked_(std::move(programs)), code_(code), info_(info_of(*spec_)) {
  for (const Schema& s : builtin_schemas().all()) schemas_.add(s);
  schemas_.add(*spec_->schema);
}

const TaskPrograms& Task::programs() const {
  std::call_once(compiled_once_, [this] { programs_ = compile_task_programs(checked_); });
  return programs_;
}

std::unique_ptr<Env> Task::make_env() const {
  if (spec_->simulator.kind == "external") {
    throw std::logic_error(fmt::format("`{}` has no simulator in revolvec: it is trained by its own trainer "
                                       "(training.command, docs/tasks.md)", name()));
  }
  if (code_) return code_->make(spec_);
  return make_mjcf_env(spec_, programs());
}

std::span<const std::shared_ptr<const Task>> builtin_tasks() {
  static const std::vector<std::shared_ptr<const Task>> all = load_builtins();
  return all;
}

const Task* find_builtin(std::string_view name) {
  for (const auto& t : builtin_tasks()) {
    if (t->name() == name) return t.get();
  }
  return nullptr;
}

std::string builtin_task_names() {
  std::string out;
  for (const auto& t : builtin_tasks()) out += (out.empty() ? "" : ", ") + t->name();
  return out;
}

std::string render_task_diagnostics(const Diagnostics& diags, const std::string& dir, bool color) {
  TaskFiles files = dir.empty() ? TaskFiles{} : folder_files(dir);
  std::map<std::string, std::vector<Diagnostic>> by_file;
  for (const Diagnostic& d : diags.sorted()) by_file[d.file].push_back(d);
  std::string out;
  for (const auto& [file, list] : by_file) {
    std::optional<SourceFile> source;
    std::string prefix = files.shown + "/";
    if (!files.shown.empty() && file.rfind(prefix, 0) == 0) {
      if (std::optional<std::string> text = files.read(file.substr(prefix.size()))) source.emplace(file, *text);
    }
    out += render_text(list, source ? &*source : nullptr, file, {color});
  }
  return out;
}

namespace {

// A folder read, its programs checked, and its simulator made once and reset
// (it must accept the task: its model, its sizes); nullptr on any error.
std::shared_ptr<const Task> checked_folder_task(const std::string& dir, Diagnostics& diags) {
  auto base = [](const std::string& name) -> const TaskSpec* {
    const Task* t = find_builtin(name);
    return t ? &t->spec() : nullptr;
  };
  std::shared_ptr<const Task> t = read_task(folder_files(dir), diags, base);
  if (!t || !t->simulated()) return t;
  try {
    std::unique_ptr<Env> env = t->make_env();
    env->reset(0);
  } catch (const std::exception& e) {
    diags.error("RV5008", {}, e.what()).set_file(t->spec().shown + "/task.toml");
    return nullptr;
  }
  return diags.has_errors() ? nullptr : t;
}

}  // namespace

bool check_task_folder(const std::string& dir, Diagnostics& diags) { return checked_folder_task(dir, diags) != nullptr; }

std::shared_ptr<const Task> load_task(const std::string& name_or_dir) {
  if (!looks_like_path(name_or_dir)) {
    for (const auto& t : builtin_tasks()) {
      if (t->name() == name_or_dir) return t;
    }
    throw TaskError(fmt::format("`{}` is neither a built-in task ({}) nor a task folder", name_or_dir,
                                builtin_task_names()));
  }
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Task>> folders;
  std::string key = fs::absolute(name_or_dir).lexically_normal().string();
  while (key.size() > 1 && key.back() == '/') key.pop_back();
  std::lock_guard lock(mutex);
  if (auto it = folders.find(key); it != folders.end()) return it->second;
  Diagnostics diags;
  std::shared_ptr<const Task> t = checked_folder_task(name_or_dir, diags);
  if (!t) throw TaskError(render_task_diagnostics(diags, name_or_dir));
  folders[key] = t;
  return t;
}

std::unique_ptr<Env> make_env(const std::string& name_or_dir) { return load_task(name_or_dir)->make_env(); }

}  // namespace rv::envs
