// Reading a task folder (envs/core/task_spec.h) into a TaskSpec, with
// every problem a diagnostic that names the file and the line: a missing
// file (RV5001), task.toml that is not TOML (RV5002), an unknown key (with
// "did you mean"), a wrong type or a value out of range (RV5003), a name
// used twice (RV5004), a task.toml that contradicts itself or its schema
// (RV5005). The schema's own problems are its RV4001/RV4002.
//
// This stage reads and parses; whether the expressions check and the
// simulator accepts the model is for task_programs.h and the simulator
// (mjcf_env.h check_mjcf_task).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/support/config_table.h"
#include "envs/core/task_spec.h"

namespace rv::envs {

// Where a task's files come from: a folder on disk, or the embedded files
// of a built-in task. `read` returns nullopt for a file that is not there;
// `shown` is the folder's name in diagnostics ("envs/door", "/home/me/arm").
struct TaskFiles {
  std::string folder;  // absolute path on disk ("" for a built-in)
  std::string shown;
  std::function<std::optional<std::string>(const std::string& file)> read;
};

TaskFiles folder_files(const std::string& dir);

// The task in `files`; a variant (task.variant_of) starts from `base`,
// which `find_base` returns for a name (nullptr: no such built-in task).
// nullopt when there were errors (all of them in `diags`).
std::optional<TaskSpec> load_task(const TaskFiles& files, Diagnostics& diags,
                                  const std::function<const TaskSpec*(const std::string&)>& find_base);

// Where the value at `path` ("mujoco.variables.torso_z") starts in a task's
// task.toml, as a span for a diagnostic (invalid when it is not there).
SourceSpan value_span(const TaskSpec& spec, const std::string& path);

// The key table of task.toml (for `revolvec task new` and docs/tasks.md).
const config::Table<TaskSpec>& task_file_table();

}  // namespace rv::envs
