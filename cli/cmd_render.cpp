// Rollouts and videos: `rollout TASK -o TRAJ` records an episode of a
// baseline policy, `render TRAJ -o VIDEO` draws a recorded trajectory into
// a WebM/MP4 video (or a PNG of its last step), `replay TRAJ` checks that a
// trajectory re-simulates bit for bit.
#include <fmt/format.h>

#include <iostream>
#include <stdexcept>

#include "cli/commands.h"
#include "envs/baseline_policy.h"
#include "envs/core/trajectory.h"
#include "envs/registry.h"
#include "envs/task/fitness_meter.h"
#include "envs/render/trajectory_video.h"

namespace rv::cli {

int run_rollout(const RolloutArgs& args) {
  if (args.env.empty()) {
    std::cerr << "revolvec rollout: give a task (a built-in's name or a task folder)\n";
    return 2;
  }
  try {
    std::shared_ptr<const envs::Task> task = envs::load_task(args.env);
    std::unique_ptr<envs::Env> env = task->make_env();
    envs::Policy policy = envs::make_baseline_policy(args.policy, *task, *env, args.seed);
    envs::Trajectory t = envs::record_episode(*env, args.seed, policy, args.steps);
    envs::FitnessMeter meter(task->spec(), task->programs());
    double total = 0;
    for (std::size_t r = 1; r < t.records(); ++r) total += t.rewards[r];
    envs::save_trajectory(t, args.output);
    // the meter needs the environment after each step: replay into a fresh instance
    std::unique_ptr<envs::Env> check = task->make_env();
    check->reset(args.seed);
    for (std::size_t r = 1; r < t.records(); ++r) meter.observe(*check, check->step(t.action(r)));
    envs::StepResult last = t.result(t.records() - 1);
    std::cout << fmt::format("{}: {} steps ({}), return {:.3f}, fitness {:.4f} -> {}\n", args.env,
                             t.steps(), last.terminated ? "terminated" : last.truncated ? "truncated" : "stopped",
                             total, meter.episode_fitness(), args.output);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "revolvec rollout: " << e.what() << "\n";
    return 2;
  }
}

int run_render(const RenderArgs& args) {
  try {
    envs::Trajectory t = envs::load_trajectory(args.trajectory);
    if (args.task) t.task_folder = envs::load_task(*args.task)->spec().folder;  // a folder that moved
    envs::render::VideoSummary s = envs::render::render_video(t, args.output, {args.width, args.height});
    std::cout << fmt::format("{}: {} frames at {:.1f} fps ({}x{}, {:.0f} frames/s drawn) -> {}\n", t.env,
                             s.frames, s.fps, args.width, args.height,
                             s.render_seconds > 0 ? s.frames / s.render_seconds : 0.0, args.output);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "revolvec render: " << e.what() << "\n";
    return 2;
  }
}

int run_replay(const std::string& path) {
  try {
    envs::Trajectory t = envs::load_trajectory(path);
    std::unique_ptr<envs::Env> env = envs::make_env(t.task_reference());
    long mismatch = envs::replay_mismatch(t, *env);
    if (mismatch >= 0) {
      std::cout << fmt::format("{}: replay differs at record {} of {}\n", path, mismatch, t.records());
      return 1;
    }
    std::cout << fmt::format("{}: {} steps of {} replay bit for bit\n", path, t.steps(), t.env);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "revolvec replay: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
