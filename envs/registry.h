// The environments revolvec ships, in one explicit table (no static
// registration): name, factory, task text for the prompts and the feedback
// page, and the expert reward program. Trainers create one instance per
// worker with make_env; the CLI lists and describes them.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "envs/core/aspects.h"
#include "envs/core/env.h"

namespace rv::envs {

struct EnvEntry {
  std::string_view name;
  std::unique_ptr<Env> (*make)();
  // Filled from the schema plus the entry's aspects and fitness sentence.
  TaskInfo task;
  std::string_view expert_program;  // text of envs/<name>/expert.rv
  bool small = false;               // a fast environment for tests, demos and quick presets
  // How each aspect of task.aspects is measured (envs/core/aspects.h) by
  // the components of envs/<name>/aspects.rv.
  std::vector<AspectMeasure> aspect_measures;
  std::string_view aspects_program;
};

// Every environment, the paper's three first.
std::span<const EnvEntry> env_registry();
const EnvEntry* find_env(std::string_view name);
// A new, independent instance; throws std::invalid_argument naming the known
// environments when `name` is not one of them.
std::unique_ptr<Env> make_env(std::string_view name);
// "driving, humanoid, door, loop, pendulum"
std::string env_names();

}  // namespace rv::envs
