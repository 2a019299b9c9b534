#include "envs/render/trajectory_video.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "envs/registry.h"
#include "envs/render/video_writer.h"

namespace rv::envs::render {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

TrajectoryPlayer::TrajectoryPlayer(const Trajectory& t, int width, int height)
    : t_(t), env_(make_env(t.task_reference())) {
  env_->reset(t.seed);  // sizes the render state
  if (t.state_size != env_->state().size() || t.variable_count != env_->variable_count()) {
    throw std::invalid_argument(fmt::format("trajectory sizes do not fit environment `{}`", t.env));
  }
  renderer_ = SceneRenderer::make(*env_, width, height);
  stride_ = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / (30.0 * env_->step_seconds()))));
}

double TrajectoryPlayer::fps() const { return 1.0 / (env_->step_seconds() * static_cast<double>(stride_)); }

void TrajectoryPlayer::draw(std::size_t record, Frame& out) {
  if (record >= t_.records()) throw std::out_of_range(fmt::format("record {} of {}", record, t_.records()));
  std::vector<double> state = t_.state_at(record);
  env_->restore_for_render(t_.scene, state);
  renderer_->draw(*env_, static_cast<int>(record), out);
}

VideoSummary render_video(const Trajectory& t, const std::string& path, const VideoOptions& options) {
  if (t.records() == 0) throw std::invalid_argument("the trajectory has no records");
  TrajectoryPlayer player(t, options.width, options.height);
  VideoSummary summary;
  summary.fps = player.fps();
  Frame frame;
  using Clock = std::chrono::steady_clock;
  if (ends_with(path, ".png")) {
    auto start = Clock::now();
    player.draw(t.records() - 1, frame);
    summary.render_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    write_png(frame, path);
    summary.frames = 1;
    return summary;
  }
  VideoWriter video(path, options.width, options.height, summary.fps);
  for (std::size_t r = 0; r < t.records(); r += player.stride()) {
    auto start = Clock::now();
    player.draw(r, frame);
    summary.render_seconds += std::chrono::duration<double>(Clock::now() - start).count();
    video.add(frame);
  }
  video.close();
  summary.frames = video.frames();
  return summary;
}

}  // namespace rv::envs::render
