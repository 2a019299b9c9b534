#include "envs/mujoco/mjcf_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "compiler/support/random.h"
#include "envs/task/task_file.h"

namespace rv::envs {

namespace {

int action_size(const TaskSpec& s, const mjModel& m) { return s.actions.size ? s.actions.size : m.nu; }

Space box_of(const TaskSpec& s, const mjModel& m) {
  return stated_action_space(s, static_cast<std::size_t>(action_size(s, m)));
}

// The slot ranges of the observation's variables (all variables when none are named).
std::vector<std::pair<std::size_t, std::size_t>> observation_ranges(const TaskSpec& s) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (s.observation.variables.empty()) return {{0, s.schema->slot_count}};
  for (const std::string& n : s.observation.variables) {
    const SchemaVariable* v = s.schema->find(n);
    if (!v) throw std::invalid_argument(fmt::format("observation.variables names `{}`, which the schema lacks", n));
    out.emplace_back(v->slot, v->type.width());
  }
  return out;
}

std::size_t observed_slots(const TaskSpec& s) {
  std::size_t n = 0;
  for (const auto& [slot, count] : observation_ranges(s)) n += count;
  return n;
}

mj::VariableFiller make_filler(const TaskSpec& s, const mjModel& m) {
  std::vector<mj::VariableFiller::Problem> problems;
  mj::VariableFiller f(m, s, problems);
  if (!problems.empty()) {
    throw std::invalid_argument(fmt::format("mujoco.variables.{} {}", problems[0].variable, problems[0].message));
  }
  return f;
}

void check_model_fit(const TaskSpec& spec, const mjModel& m, Diagnostics& diags) {
  std::string toml = spec.shown + "/task.toml";
  if (spec.actions.kind != "box") {
    diags.error("RV5007", value_span(spec, "actions.kind"), "a mujoco task's actions are a box (one value per actuator)")
        .set_file(toml);
  } else if (action_size(spec, m) != m.nu) {
    diags.error("RV5007", value_span(spec, "actions.size"),
                fmt::format("actions.size is {}, and the model has {} actuators: one action per actuator",
                            action_size(spec, m), m.nu))
        .set_file(toml);
  }
  if (spec.mujoco.action_to_ctrl == "scale") {
    for (int a = 0; a < m.nu; ++a) {
      if (m.actuator_ctrllimited[a]) continue;
      diags.error("RV5007", value_span(spec, "mujoco.action_to_ctrl"),
                  fmt::format("action_to_ctrl = \"scale\" needs every actuator's ctrlrange; `{}` has none",
                              mj_id2name(&m, mjOBJ_ACTUATOR, a) ? mj_id2name(&m, mjOBJ_ACTUATOR, a) : "?"))
          .set_file(toml);
      break;
    }
  }
  if (!spec.mujoco.keyframe.empty() && mj_name2id(&m, mjOBJ_KEY, spec.mujoco.keyframe.c_str()) < 0) {
    diags.error("RV5006", value_span(spec, "mujoco.keyframe"),
                fmt::format("the model has no keyframe `{}`", spec.mujoco.keyframe))
        .set_file(toml);
  }
  double dt = m.opt.timestep * spec.mujoco.frame_skip;
  if (spec.episode.control_seconds > 0 && std::fabs(dt - spec.episode.control_seconds) > 1e-9) {
    diags.error("RV5005", value_span(spec, "episode.control_seconds"),
                fmt::format("episode.control_seconds is {}, and the model's timestep {} times frame_skip {} is {}",
                            spec.episode.control_seconds, m.opt.timestep, spec.mujoco.frame_skip, dt))
        .set_file(toml);
  }
}

void check_observation(const TaskSpec& spec, Diagnostics& diags) {
  for (const std::string& n : spec.observation.variables) {
    if (spec.schema->find(n)) continue;
    diags.error("RV5006", value_span(spec, "observation.variables"),
                fmt::format("observation.variables names `{}`, which schema.toml does not declare", n))
        .set_file(spec.shown + "/task.toml");
  }
}

}  // namespace

bool check_mjcf_task(const TaskSpec& spec, Diagnostics& diags) {
  std::size_t before = diags.error_count();
  const mjModel* m = nullptr;
  try {
    m = &mj::shared_model(spec);
  } catch (const std::exception& e) {
    diags.error("RV5008", value_span(spec, "mujoco.model"), e.what()).set_file(spec.shown + "/task.toml");
    return false;
  }
  std::vector<mj::VariableFiller::Problem> problems;
  mj::VariableFiller filler(*m, spec, problems);
  for (const mj::VariableFiller::Problem& p : problems) {
    SourceSpan at = value_span(spec, "mujoco.variables." + p.variable);
    diags.error(p.size ? "RV5009" : "RV5006", at, fmt::format("`{}`: {}", p.variable, p.message))
        .set_file(spec.shown + "/task.toml");
  }
  check_model_fit(spec, *m, diags);
  check_observation(spec, diags);
  return diags.error_count() == before;
}

std::unique_ptr<Env> make_mjcf_env(std::shared_ptr<const TaskSpec> spec, const TaskPrograms& programs) {
  return std::make_unique<MjcfEnv>(std::move(spec), programs);
}

MjcfEnv::MjcfEnv(std::shared_ptr<const TaskSpec> spec, const TaskPrograms& programs)
    : MujocoEnv(spec, nullptr, box_of(*spec, mj::shared_model(*spec)), observed_slots(*spec),
                spec->schema->slot_count),
      filler_(make_filler(*spec, model())),
      terminate_(programs.terminate),
      env_reward_(programs.env_reward),
      expert_(programs.expert),
      observation_ranges_(observation_ranges(*spec)),
      applied_(action_space().n, 0.0),
      ctrl_(static_cast<std::size_t>(model().nu), 0.0),
      slots_(spec->schema->slot_count + 2, 0.0) {
  std::size_t outputs = 1;
  for (const auto& p : {terminate_, env_reward_, expert_}) outputs = std::max(outputs, p ? p->output_count() : 0);
  out_.resize(outputs);
}

void MjcfEnv::do_reset(uint64_t seed) {
  const TaskSpec& s = spec();
  Rng rng(seed);
  reset_data();
  const mjModel& m = model();
  mjData& d = data();
  if (!s.mujoco.keyframe.empty()) mj_resetDataKeyframe(&m, &d, mj_name2id(&m, mjOBJ_KEY, s.mujoco.keyframe.c_str()));
  if (s.mujoco.qpos_noise > 0) {
    for (int i = 0; i < m.nq; ++i) d.qpos[i] += rng.uniform(-s.mujoco.qpos_noise, s.mujoco.qpos_noise);
  }
  if (s.mujoco.qvel_noise > 0) {
    for (int i = 0; i < m.nv; ++i) d.qvel[i] += rng.uniform(-s.mujoco.qvel_noise, s.mujoco.qvel_noise);
  }
  mj_forward(&m, &d);
  std::fill(applied_.begin(), applied_.end(), 0.0);
  double zero[3] = {0, 0, 0};
  fill(applied_, zero);
}

StepResult MjcfEnv::do_step(std::span<const double> action) {
  const TaskSpec& s = spec();
  const Space& box = action_space();
  const mjModel& m = model();
  for (std::size_t i = 0; i < applied_.size(); ++i) {
    applied_[i] = s.mujoco.clip_actions ? std::clamp(action[i], box.low[i], box.high[i]) : action[i];
    double lo = m.actuator_ctrlrange[2 * i], hi = m.actuator_ctrlrange[2 * i + 1];
    ctrl_[i] = s.mujoco.action_to_ctrl == "scale" ? 0.5 * (lo + hi) + applied_[i] * 0.5 * (hi - lo) : applied_[i];
  }
  double before[3] = {0, 0, 0}, after[3] = {0, 0, 0}, velocity[3] = {0, 0, 0};
  if (filler_.reads_mass_centre()) mj::mass_centre(m, data(), before);
  simulate(ctrl_);
  if (filler_.reads_cfrc_ext()) mj_rnePostConstraint(&m, &data());  // else cfrc_ext stays zero
  if (filler_.reads_mass_centre()) {
    mj::mass_centre(m, data(), after);
    for (int k = 0; k < 3; ++k) velocity[k] = (after[k] - before[k]) / control_dt();
  }
  fill(applied_, velocity);
  env_reward_->evaluate(variables_.data(), out_.data());
  reward_ = out_[0];
  StepResult r;
  r.terminated = terminated();
  r.truncated = !r.terminated && episode_step() >= s.episode.max_steps;
  return r;
}

void MjcfEnv::fill(std::span<const double> action, const double mass_centre_velocity[3]) {
  filler_.fill(model(), data(), action, mass_centre_velocity, variables_);
  std::size_t at = 0;
  for (const auto& [slot, count] : observation_ranges_) {
    std::copy(variables_.begin() + static_cast<std::ptrdiff_t>(slot),
              variables_.begin() + static_cast<std::ptrdiff_t>(slot + count), observation_.begin() + static_cast<std::ptrdiff_t>(at));
    at += count;
  }
}

// Not finite (the simulation blew up), or the task's terminate_when.
bool MjcfEnv::terminated() {
  if (!std::all_of(variables_.begin(), variables_.end(), [](double v) { return std::isfinite(v); })) return true;
  if (!terminate_) return false;
  std::copy(variables_.begin(), variables_.end(), slots_.begin());
  slots_[variables_.size()] = episode_step();
  slots_[variables_.size() + 1] = episode_step() * control_dt();
  terminate_->evaluate(slots_.data(), out_.data());
  return out_[0] != 0.0;
}

double MjcfEnv::expert_reward() const {
  std::vector<double> out(expert_->output_count());
  expert_->evaluate(variables_.data(), out.data());
  return out[0];
}

}  // namespace rv::envs
