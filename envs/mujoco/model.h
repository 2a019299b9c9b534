// Loading the MuJoCo models the environments carry in the binary
// (envs/<name>/<name>.xml, embedded at build time) and owning MuJoCo's C
// objects. The loader goes through MuJoCo 2.2.2's virtual file system, whose
// API changes in later versions: it is wrapped here and nowhere else.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string_view>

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

// The embedded model text of an environment ("humanoid", "door", "pendulum").
std::string_view embedded_model(std::string_view env);

// The compiled model of an environment, compiled once per process and shared
// read-only by all its instances (mj_step never writes to the model).
const mjModel& shared_model(std::string_view env);

// A private copy of the shared model, for environments that change model
// fields between episodes (the door moves its frame body).
ModelPtr copy_model(const mjModel& m);

}  // namespace rv::envs::mj
