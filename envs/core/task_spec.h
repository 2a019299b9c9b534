// Everything about a task, as its folder states it (docs/tasks.md).
//
// A task is one folder: task.toml (this struct, table for table), the
// reward-visible variables (schema.toml), the starting reward (expert.rv),
// and optionally the aspects judges tick with their measures (aspects.rv),
// a per-step fitness program (fitness.rv), the environment's own reward
// (env_reward.rv), a scripted policy (policy.rv) and a MuJoCo model. The
// built-in tasks are such folders, compiled into the binary; a user's task
// is read from disk. The simulator is the C++ of a built-in task folder,
// revolvec's generic MuJoCo task (mujoco.* below: variables mapped to the
// model's quantities by name), or none at all (an external trainer).
//
// The fitness, the success and the termination are written in the reward
// language (expressions or a program over the task's variables and the
// episode variables episode_step, time, terminated and truncated), so a
// user's fitness gets the same diagnostics as a reward, and the paper's
// Eq. 2-4 need no C++ (envs/*/task.toml).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compiler/schema/schema.h"
#include "envs/core/aspects.h"

namespace rv::envs {

enum class AggregateOver { Mean, Sum, Final, Min, Max };
const char* aggregate_name(AggregateOver over);

struct TaskSection {
  std::string name;            // what programs write after `for`
  std::string title;           // a short human title
  std::string description;     // for the prompts and the feedback page
  std::string variant_of;      // a built-in task this one modifies ("" none)
  bool small = false;          // fast enough for tests, demos and quick presets
};

struct EpisodeSpec {
  int max_steps = 1000;        // truncated after this many steps
  double control_seconds = 0;  // simulated seconds per step (0: the simulator's, unstated)
  std::string terminate_when;  // a bool expression ending the episode early ("" never)
  std::string success_when;    // a bool expression: the episode succeeded when it holds at its last step
};

struct ActionSpec {
  std::string kind = "box";           // box | discrete
  int size = 0;                       // values (box) or choices (discrete); 0: the simulator's
  std::vector<double> low{-1.0}, high{1.0};  // box bounds: one value for all, or one per action
  std::vector<std::string> meanings;  // discrete: what each index does (optional)
  int neutral = 0;                    // discrete: the choice that does nothing (the "zero" baseline)
  std::string description;            // what an action means, for the prompts
};

struct ObservationSpec {
  std::string description;             // what the policy observes, for the prompts
  std::vector<std::string> variables;  // mujoco: the variables the policy observes, in order
};

struct FitnessSpec {
  std::string sentence;             // the fitness for people (and the prompts, when asked)
  std::string value;                // a float expression per step ("" when `program`)
  std::string program;              // file name of a program whose total is the per-step value
  AggregateOver over = AggregateOver::Mean;  // how the steps make the episode's fitness
  bool only_on_success = false;     // the episode's fitness is `otherwise` unless it succeeded
  double otherwise = 0;
  double divide_by = 1;             // the aggregate divided by this (a sum as a share of max_steps)
};

struct SimulatorSpec {
  std::string kind = "builtin";     // builtin (a task folder's C++) | mujoco | external
  nlohmann::json parameters = nlohmann::json::object();  // for the built-in code (the loop's map)
};

// The generic MuJoCo task: the model, how actions become ctrl, the reset,
// and where each variable comes from (`variables`: name -> a source or a
// list of sources, docs/tasks.md).
struct MujocoSpec {
  std::string model;                 // file name of the MJCF model
  int frame_skip = 1;
  std::string action_to_ctrl = "direct";  // direct (ctrl = action) | scale (into each actuator's ctrlrange)
  bool clip_actions = true;          // clip actions to the box first
  double qpos_noise = 0, qvel_noise = 0;  // uniform reset noise around the initial state
  std::string keyframe;              // start from this keyframe ("" the model's qpos0)
  nlohmann::json variables = nlohmann::json::object();
};

struct CameraSpec {
  std::string name;                // a camera of the model ("" : a free camera)
  std::string track_body;          // a body the free camera follows ("" : none)
  double distance = 4, azimuth = 90, elevation = -15;
  std::vector<int> geom_groups;    // geom groups drawn (empty: MuJoCo's default)
  bool show_sites = true;
};

struct RenderSpec {
  std::string kind = "mujoco";     // mujoco | none | a task's own renderer (driving)
  CameraSpec camera;
};

struct TaskSpec {
  TaskSection task;
  EpisodeSpec episode;
  ActionSpec actions;
  ObservationSpec observation;
  std::vector<AspectMeasure> aspects;
  FitnessSpec fitness;
  SimulatorSpec simulator;
  MujocoSpec mujoco;
  RenderSpec render;

  // The folder's other files, as text ("" when absent).
  std::string folder;              // absolute path; "" for a built-in task
  std::string shown;               // the folder's name in diagnostics ("envs/door", the path)
  std::string task_toml;           // task.toml's text, for the caret lines of its diagnostics
  std::string expert_program, aspects_program, fitness_program, env_reward_program, policy_program;
  std::string model_xml;           // the MuJoCo model's text
  std::optional<Schema> schema;

  const std::string& name() const { return task.name; }
};

}  // namespace rv::envs
