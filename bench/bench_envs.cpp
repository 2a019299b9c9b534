// Environment benchmarks (docs/environments.md): steps per second on one
// thread for every environment, the wrapper's overhead over the raw
// mj_step calls for the MuJoCo tasks, rendering speed at 320x240, and what
// the baseline policies (random, zero, scripted) score on each task's
// fitness. Prints Markdown tables; bench/run_envs.sh runs it.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "compiler/support/random.h"
#include "envs/baseline_policy.h"
#include "envs/core/trajectory.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/registry.h"
#include "envs/render/trajectory_video.h"
#include "envs/task/fitness_meter.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace rv::envs;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Random actions, made before timing so the policy costs nothing.
std::vector<std::vector<double>> random_actions(const Env& env, int count) {
  Policy p = make_baseline_policy("random", env, 99);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < count; ++i) out.push_back(p({}));
  return out;
}

// Steps per second of env.step() with random actions, resets included;
// the best of `repeats` runs of `steps` steps (the machine is shared).
// `ends` gets the step indices after which the first run reset.
double env_rate(Env& env, int steps, int repeats, std::vector<int>* ends = nullptr) {
  auto actions = random_actions(env, 997);
  double best = 0;
  uint64_t seed = 0;
  for (int r = 0; r < repeats; ++r) {
    env.reset(seed++);
    auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) {
      if (env.step(actions[i % actions.size()]).done()) {
        env.reset(seed++);
        if (ends && r == 0) ends->push_back(i);
      }
    }
    best = std::max(best, steps / seconds_since(t0));
  }
  return best;
}

// The same work without the wrapper: ctrl as the task maps actions
// (mujoco.action_to_ctrl), frame_skip mj_step calls, and a reset wherever
// the wrapper's episodes ended (`ends`), so no task is special-cased.
double raw_rate(const mj::MujocoEnv& env, int steps, int repeats, const std::vector<int>& ends) {
  const mjModel& m = env.model();
  mj::DataPtr d(mj_makeData(&m));
  auto actions = random_actions(env, 997);
  bool scale = env.spec().mujoco.action_to_ctrl == "scale";
  double best = 0;
  for (int r = 0; r < repeats; ++r) {
    mj_resetData(&m, d.get());
    auto t0 = Clock::now();
    std::size_t next_end = 0;
    for (int i = 0; i < steps; ++i) {
      const std::vector<double>& a = actions[i % actions.size()];
      for (int k = 0; k < m.nu; ++k) {
        double lo = m.actuator_ctrlrange[2 * k], hi = m.actuator_ctrlrange[2 * k + 1];
        d->ctrl[k] = scale ? 0.5 * (lo + hi) + a[k] * 0.5 * (hi - lo) : a[k];
      }
      for (int k = 0; k < env.frame_skip(); ++k) mj_step(&m, d.get());
      if (next_end < ends.size() && ends[next_end] == i) mj_resetData(&m, d.get()), ++next_end;
    }
    best = std::max(best, steps / seconds_since(t0));
  }
  return best;
}

// Microseconds to create one more instance and reset it (the model is compiled once per process).
double creation_us(const Task& e) {
  e.make_env()->reset(0);  // compiles and caches the model
  auto t0 = Clock::now();
  for (int i = 0; i < 20; ++i) e.make_env()->reset(static_cast<uint64_t>(i));
  return seconds_since(t0) / 20 * 1e6;
}

// Steps per second replaying a scripted policy's long episode (driving: more
// cars in sensor range than random driving, which crashes within seconds).
double replay_rate(const std::string& name, int repeats) {
  std::unique_ptr<Env> env = make_env(name);
  Trajectory t = record_episode(*env, 8, make_baseline_policy("scripted", *env, 8));
  double best = 0;
  for (int r = 0; r < repeats; ++r) {
    env->reset(t.seed);
    auto t0 = Clock::now();
    for (std::size_t i = 1; i < t.records(); ++i) env->step(t.action(i));
    best = std::max(best, static_cast<double>(t.steps()) / seconds_since(t0));
  }
  return best;
}

void step_table(int scale) {
  std::puts("| environment | steps/s (1 thread) | raw mj_step x frame_skip, steps/s | wrapper overhead | new instance + reset |");
  std::puts("|---|---:|---:|---:|---:|");
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    double create = creation_us(e);
    std::unique_ptr<Env> env = e.make_env();
    bool mujoco = dynamic_cast<mj::MujocoEnv*>(env.get()) != nullptr;
    int steps = (mujoco ? 4000 : 400000) / scale;
    std::vector<int> ends;
    double rate = env_rate(*env, steps, 3, &ends);
    if (!mujoco) {
      std::printf("| %s | %.0f | - | - | %.0f us |\n", e.name().c_str(), rate, create);
      if (e.has_scripted_policy()) {
        std::printf("| %s, scripted episode replayed | %.0f | - | - | - |\n", e.name().c_str(),
                    replay_rate(e.name(), 5));
      }
      continue;
    }
    double raw = raw_rate(static_cast<mj::MujocoEnv&>(*env), steps, 3, ends);
    std::printf("| %s | %.0f | %.0f | %+.1f%% | %.0f us |\n", e.name().c_str(), rate, raw,
                100.0 * (raw / rate - 1.0), create);
  }
}

void render_table(int scale) {
  std::puts("| environment | frames/s drawn at 320x240 |");
  std::puts("|---|---:|");
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    std::unique_ptr<Env> env = e.make_env();
    Trajectory t = record_episode(*env, 1, make_baseline_policy("zero", *env, 1), 100);
    render::TrajectoryPlayer player(t, 320, 240);
    render::Frame frame;
    player.draw(0, frame);  // warm-up
    int frames = 200 / scale;
    auto t0 = Clock::now();
    for (int i = 0; i < frames; ++i) player.draw(static_cast<std::size_t>(i) % t.records(), frame);
    std::printf("| %s | %.0f |\n", e.name().c_str(), frames / seconds_since(t0));
  }
}

void baseline_table(int scale) {
  std::puts("| environment | policy | episodes | mean fitness | min | max | mean steps |");
  std::puts("|---|---|---:|---:|---:|---:|---:|");
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    for (const char* kind : {"random", "zero", "scripted"}) {
      std::unique_ptr<Env> env = e.make_env();
      Policy policy;
      try {
        policy = make_baseline_policy(kind, *env, 7);
      } catch (const std::invalid_argument&) {
        continue;
      }
      int episodes = std::max(2, (e.small() || e.spec().mujoco.model.empty() ? 40 : 10) / scale);
      std::vector<double> scores;
      double steps = 0;
      std::unique_ptr<FitnessMeter> meter = std::make_unique<FitnessMeter>(e.spec(), e.programs());
      for (int k = 0; k < episodes; ++k) {
        env->reset(1000 + static_cast<uint64_t>(k));
        meter->begin_episode();
        StepResult r;
        while (!r.done()) {
          r = env->step(policy(env->observation()));
          meter->observe(*env, r);
        }
        scores.push_back(meter->episode_fitness());
        steps += env->episode_step();
      }
      auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
      std::printf("| %s | %s | %d | %.3f | %.3f | %.3f | %.0f |\n", e.name().c_str(), kind,
                  episodes, mean_fitness(scores), *lo, *hi, steps / episodes);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  int scale = argc > 1 ? std::max(1, std::atoi(argv[1])) : 1;  // divide the work (quick runs)
  std::puts("## Steps per second\n");
  step_table(scale);
  std::puts("\n## Rendering\n");
  render_table(scale);
  std::puts("\n## Baseline policies on the fitness\n");
  baseline_table(scale);
  return 0;
}
