// Encodes frames into a video a browser plays, by piping raw RGB frames into
// Debian's ffmpeg: WebM/VP9 (realtime settings) for .webm, MP4/H.264 for
// .mp4. The ffmpeg process is started directly (no shell), so any path works.
#pragma once

#include <sys/types.h>

#include <string>

#include "envs/render/frame.h"

namespace rv::envs::render {

class VideoWriter {
 public:
  // Throws std::invalid_argument for another extension or odd sizes (the
  // 4:2:0 formats need even ones), std::runtime_error when ffmpeg cannot start.
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void add(const Frame& frame);
  // Waits for ffmpeg; throws std::runtime_error when it failed.
  void close();
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_;
  int fd_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
};

}  // namespace rv::envs::render
