// From a recorded trajectory to pictures and videos: a player that redraws
// any record of any task (as its task.toml's render section says:
// scene_renderer.h), and `render_video`, which `revolvec render` calls.
// Videos play in real time: records are skipped so that the frame rate
// stays near 30 per second.
#pragma once

#include <memory>
#include <string>

#include "envs/core/trajectory.h"
#include "envs/render/frame.h"
#include "envs/render/scene_renderer.h"

namespace rv::envs::render {

class TrajectoryPlayer {
 public:
  // Throws std::invalid_argument for a task that cannot be found (the
  // trajectory names it) or a trajectory whose sizes do not fit it.
  TrajectoryPlayer(const Trajectory& t, int width, int height);
  std::size_t stride() const { return stride_; }
  double fps() const;
  void draw(std::size_t record, Frame& out);

 private:
  const Trajectory& t_;
  std::unique_ptr<Env> env_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::size_t stride_ = 1;
};

struct VideoOptions {
  int width = 320, height = 240;
};

struct VideoSummary {
  int frames = 0;
  double fps = 0;
  double render_seconds = 0;  // drawing only, without encoding
};

// Writes a .webm or .mp4 video, or with a .png path the last record's picture.
VideoSummary render_video(const Trajectory& t, const std::string& path, const VideoOptions& options);

}  // namespace rv::envs::render
