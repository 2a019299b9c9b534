// The tasks revolvec knows: the built-in task folders compiled into the
// binary (envs/<task>/, listed once in envs/CMakeLists.txt), and any task
// folder on disk, named by its path (docs/tasks.md). A Task is a folder's
// spec (envs/core/task_spec.h) with its programs checked and compiled, the
// texts the prompts and the feedback page show, and what simulates it: a
// built-in folder's C++ (reached through its TaskCode), the generic MuJoCo
// task, or nothing (an external trainer trains it).
#pragma once

#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/schema/schema.h"
#include "envs/core/env.h"
#include "envs/core/task_code.h"
#include "envs/core/task_spec.h"
#include "envs/task/task_programs.h"

namespace rv::envs {

// What the prompts and the feedback page say about a task.
struct TaskInfo {
  std::string name;         // the task's name, also its schema's
  std::string title;
  std::string description;
  std::vector<std::string> aspects;  // checkboxes a human judge ticks (satisfactory / needs work)
  std::string fitness;      // the fitness function, in one sentence
  std::string actions;      // what an action means
  std::string observation;  // the policy's observation, part by part
  int max_episode_steps = 0;
};

class Task {
 public:
  Task(std::shared_ptr<const TaskSpec> spec, CheckedTaskPrograms programs, const TaskCode* code);

  const TaskSpec& spec() const { return *spec_; }
  const std::shared_ptr<const TaskSpec>& spec_pointer() const { return spec_; }
  const std::string& name() const { return spec_->task.name; }
  const TaskInfo& info() const { return info_; }
  // The task's programs, JIT-compiled on the first call (thread-safe).
  const TaskPrograms& programs() const;
  bool builtin() const { return spec_->folder.empty(); }
  bool small() const { return spec_->task.small; }
  // What names the task on a command line: a built-in's name, a folder's path.
  std::string reference() const { return builtin() ? name() : spec_->folder; }
  // True unless the task is trained by an external trainer only.
  bool simulated() const { return spec_->simulator.kind != "external"; }
  // A new, independent simulator instance; throws std::logic_error for an
  // external task.
  std::unique_ptr<Env> make_env() const;
  // The built-in schemas and this task's, for checking programs written for it.
  const SchemaLibrary& schemas() const { return schemas_; }
  const std::string& expert_program() const { return spec_->expert_program; }
  // The C++ of the built-in folder that simulates the task (null for a
  // generic MuJoCo or an external task).
  const TaskCode* code() const { return code_; }
  // A scripted policy: its folder's C++ one, or policy.rv.
  bool has_scripted_policy() const { return (code_ && code_->scripted) || !spec_->policy_program.empty(); }

 private:
  std::shared_ptr<const TaskSpec> spec_;
  CheckedTaskPrograms checked_;
  mutable std::once_flag compiled_once_;
  mutable TaskPrograms programs_;
  const TaskCode* code_;
  TaskInfo info_;
  SchemaLibrary schemas_;
};

// A task folder's problems, rendered (file:line:col: error[RV5xxx]: ...).
class TaskError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every built-in task, in the order of envs/CMakeLists.txt.
std::span<const std::shared_ptr<const Task>> builtin_tasks();
const Task* find_builtin(std::string_view name);
// "driving, humanoid, door, loop, pendulum"
std::string builtin_task_names();

// A built-in task by name, or the task folder at a path (anything with a
// `/`, or a directory that exists). Folders are read once per process.
// Throws TaskError with every problem of the folder, or for a name that is
// neither.
std::shared_ptr<const Task> load_task(const std::string& name_or_dir);

// A new simulator of the task `name_or_dir` (load_task, then make_env).
std::unique_ptr<Env> make_env(const std::string& name_or_dir);

// Checks a task folder without keeping it: the diagnostics of every stage
// (reading, the programs, the simulator accepting its model); true when
// there were no errors.
bool check_task_folder(const std::string& dir, Diagnostics& diags);

// Renders diagnostics of a task folder's files, each with its source line.
std::string render_task_diagnostics(const Diagnostics& diags, const std::string& dir, bool color = false);

}  // namespace rv::envs
