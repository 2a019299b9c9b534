// `revolvec task new NAME [--mujoco MODEL.xml] [--dir DIR]` writes a task
// folder to start from (docs/tasks.md): with a model, a MuJoCo task whose
// task.toml lists the model's joints, bodies, sites, sensors and actuators
// as commented candidate variables, so a user edits rather than types;
// without, a task for an external trainer. `revolvec task check DIR` runs
// every check of a task folder and prints its diagnostics; `revolvec task
// --help-config` lists the keys of task.toml. Exit codes: 0 ok, 1 problems
// found, 2 usage or I/O errors.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "envs/mujoco/model.h"
#include "envs/registry.h"
#include "envs/task/task_file.h"

namespace rv::cli {

namespace {

namespace fs = std::filesystem;

std::string name_of(const mjModel& m, mjtObj type, int id) {
  const char* n = mj_id2name(&m, type, id);
  return n ? n : "";
}

// Commented candidate variables, one per named object of the model.
std::string candidates(const mjModel& m) {
  std::string out = "# Candidates from the model (uncomment, rename, and declare each in schema.toml):\n";
  auto each = [&](mjtObj type, int count, const char* what, auto source) {
    for (int i = 0; i < count; ++i) {
      std::string n = name_of(m, type, i);
      if (!n.empty()) out += fmt::format("# {}_{} = \"{}\"   # {}\n", n, what, source(n), what);
    }
  };
  each(mjOBJ_JOINT, m.njnt, "angle", [](const std::string& n) { return "qpos:" + n; });
  each(mjOBJ_JOINT, m.njnt, "speed", [](const std::string& n) { return "qvel:" + n; });
  each(mjOBJ_BODY, m.nbody, "position", [](const std::string& n) { return "body_pos:" + n; });
  each(mjOBJ_BODY, m.nbody, "velocity", [](const std::string& n) { return "body_linvel:" + n; });
  each(mjOBJ_SITE, m.nsite, "position", [](const std::string& n) { return "site_pos:" + n; });
  each(mjOBJ_SENSOR, m.nsensor, "reading", [](const std::string& n) { return "sensor:" + n; });
  each(mjOBJ_ACTUATOR, m.nu, "force", [](const std::string& n) { return "actuator_force:" + n; });
  return out;
}

std::string mujoco_task_toml(const std::string& name, const std::string& model_file, const mjModel& m) {
  return fmt::format(R"TOML(# The task `{name}`: edit the texts, the fitness and the variables (docs/tasks.md).

[task]
name = "{name}"
title = "{name}"
description = """
Say here what the agent must do, in a few sentences: the prompts and the \
feedback page show it."""

[episode]
max_steps = 1000
terminate_when = ""        # a bool expression over the variables, e.g. "height < 0.3"
success_when = ""          # e.g. "episode_step >= 1000"

[actions]
kind = "box"
size = {nu}
low = -1.0
high = 1.0
description = "{nu} actuator commands in [-1, 1], scaled into each actuator's control range"

[observation]
description = "the joint positions and velocities"
variables = ["joint_positions", "joint_velocities"]

[fitness]
sentence = "the mean over the episode of the per-step value below (edit both)"
value = "-sum(joint_velocities ** 2)"
over = "mean"

[simulator]
kind = "mujoco"

[mujoco]
model = "{model}"
frame_skip = 2
action_to_ctrl = "{to_ctrl}"
qpos_noise = 0.01
qvel_noise = 0.01

[mujoco.variables]
joint_positions = "qpos"
joint_velocities = "qvel"
action = "action"
{candidates}
[render]
kind = "mujoco"
camera = {{ distance = 3.0, azimuth = 90.0, elevation = -20.0 }}
)TOML",
                     fmt::arg("name", name), fmt::arg("nu", m.nu), fmt::arg("model", model_file),
                     fmt::arg("to_ctrl", m.nu > 0 && m.actuator_ctrllimited[0] ? "scale" : "direct"),
                     fmt::arg("candidates", candidates(m)));
}

std::string mujoco_schema(const std::string& name, const mjModel& m) {
  return fmt::format(R"TOML(# The variables reward programs of `{name}` read (docs/tasks.md); task.toml says where each comes from.

[environment]
name = "{name}"

[[variable]]
name = "joint_positions"
type = "float[{nq}]"
description = "the model's qpos"

[[variable]]
name = "joint_velocities"
type = "float[{nv}]"
description = "the model's qvel"

[[variable]]
name = "action"
type = "float[{nu}]"
description = "the actuator commands this step, in [-1, 1]"
)TOML",
                     fmt::arg("name", name), fmt::arg("nq", m.nq), fmt::arg("nv", m.nv), fmt::arg("nu", m.nu));
}

std::string external_task_toml(const std::string& name) {
  return fmt::format(R"TOML(# The task `{name}`, trained by your own trainer (training.command; docs/tasks.md).

[task]
name = "{name}"
title = "{name}"
description = """
Say here what the agent must do, in a few sentences."""

[episode]
max_steps = 1000

[actions]
kind = "box"
size = 1
low = -1.0
high = 1.0
description = "what an action means"

[observation]
description = "what the policy observes"

[fitness]
sentence = "how your trainer scores a policy (it writes the fitness into result.json)"
value = "0.0"

[simulator]
kind = "external"
)TOML", fmt::arg("name", name));
}

const char* kExternalSchema = R"TOML(# The variables reward programs of this task read; your trainer fills them.

[environment]
name = "{name}"

[[variable]]
name = "progress"
type = "float"
description = "replace with the quantities your simulator gives a reward"
)TOML";

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

int run_task_new(const std::string& name, const std::optional<std::string>& mujoco, const std::string& dir) {
  fs::path folder = fs::path(dir) / name;
  try {
    if (fs::exists(folder)) throw std::runtime_error(folder.string() + " exists already");
    envs::mj::ModelPtr model;
    if (mujoco) model = envs::mj::load_file(*mujoco);  // MuJoCo's message when it refuses the model
    fs::create_directories(folder);
    std::string program = fmt::format("# A first reward for {0}: edit it, or let `revolvec evolve` improve it.\n"
                                      "reward first_{0} for {0}({1}) {{\n    component {2}\n}}\n",
                                      name, mujoco ? "joint_velocities: float[" + std::to_string(model->nv) + "]"
                                                   : "progress: float",
                                      mujoco ? "calm = -sum(joint_velocities ** 2)" : "forward = progress");
    write(folder / "expert.rv", program);
    if (mujoco) {
      std::string file = fs::path(*mujoco).filename().string();
      fs::copy_file(*mujoco, folder / file);
      write(folder / "task.toml", mujoco_task_toml(name, file, *model));
      write(folder / "schema.toml", mujoco_schema(name, *model));
    } else {
      write(folder / "task.toml", external_task_toml(name));
      write(folder / "schema.toml", fmt::format(fmt::runtime(kExternalSchema), fmt::arg("name", name)));
    }
  } catch (const std::exception& e) {
    std::cerr << "revolvec task new: " << e.what() << "\n";
    return 2;
  }
  std::cout << fmt::format("wrote {}: edit task.toml, schema.toml and expert.rv, then `revolvec task check {}`\n",
                           folder.string(), folder.string());
  return 0;
}

void print_task_keys() { std::cout << envs::task_file_table().help(envs::TaskSpec{}); }

int run_task_check(const std::string& dir, bool color) {
  if (!fs::is_directory(dir)) {
    std::cerr << fmt::format("revolvec task check: {} is not a folder\n", dir);
    return 2;
  }
  Diagnostics diags;
  bool ok = envs::check_task_folder(dir, diags);
  std::cerr << envs::render_task_diagnostics(diags, dir, color);
  if (!ok) {
    std::cerr << fmt::format("{}: {} error(s)\n", dir, diags.error_count());
    return 1;
  }
  std::shared_ptr<const envs::Task> t = envs::load_task(dir);
  std::cout << fmt::format("{}: ok (task {}: {} variables, {} aspects, simulator {})\n", dir, t->name(),
                           t->spec().schema->variables.size(), t->spec().aspects.size(), t->spec().simulator.kind);
  return 0;
}

}  // namespace rv::cli
