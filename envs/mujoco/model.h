// Loading a task's MuJoCo model and owning MuJoCo's C objects. A built-in
// task's model is text embedded at build time, loaded through MuJoCo
// 2.2.2's virtual file system (whose API changes in later versions: it is
// wrapped here and nowhere else); a task folder's model is loaded from its
// file, so that the files it includes and its meshes are found beside it.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <string_view>

#include "envs/core/task_spec.h"

namespace rv::envs::mj {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles MJCF text; throws std::runtime_error with MuJoCo's message.
ModelPtr load_xml(std::string_view name, std::string_view xml);

// Compiles an MJCF file on disk; throws std::runtime_error with MuJoCo's message.
ModelPtr load_file(const std::string& path);

// The compiled model of a task (mujoco.model), compiled once per process
// and shared read-only by all its instances (mj_step never writes to the
// model). Throws std::runtime_error with MuJoCo's message.
const mjModel& shared_model(const TaskSpec& task);

// A private copy of the shared model, for environments that change model
// fields between episodes (the door moves its frame body).
ModelPtr copy_model(const mjModel& m);

}  // namespace rv::envs::mj
