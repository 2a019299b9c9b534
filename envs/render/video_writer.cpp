#include "envs/render/video_writer.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace rv::envs::render {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::vector<std::string> ffmpeg_command(const std::string& path, int w, int h, double fps) {
  std::vector<std::string> cmd = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y",
                                  "-f", "rawvideo", "-pix_fmt", "rgb24",
                                  "-s", fmt::format("{}x{}", w, h), "-r", fmt::format("{}", fps),
                                  "-i", "-", "-pix_fmt", "yuv420p"};
  if (ends_with(path, ".webm")) {
    cmd.insert(cmd.end(), {"-c:v", "libvpx-vp9", "-deadline", "realtime", "-cpu-used", "8",
                           "-row-mt", "1", "-b:v", "0", "-crf", "36"});
  } else {
    cmd.insert(cmd.end(), {"-c:v", "libx264", "-preset", "veryfast", "-crf", "23",
                           "-movflags", "+faststart"});
  }
  cmd.push_back(path);
  return cmd;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (!ends_with(path, ".webm") && !ends_with(path, ".mp4")) {
    throw std::invalid_argument(fmt::format("{}: videos are .webm (VP9) or .mp4 (H.264)", path));
  }
  if (width % 2 || height % 2 || width <= 0 || height <= 0) {
    throw std::invalid_argument(fmt::format("video size {}x{}: width and height must be even", width, height));
  }
  std::vector<std::string> cmd = ffmpeg_command(path, width, height, fps);
  std::vector<char*> argv;
  for (std::string& a : cmd) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("cannot create a pipe to ffmpeg");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  int err = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[0]);
  if (err != 0) {
    ::close(pipe_fd[1]);
    throw std::runtime_error(fmt::format("cannot run ffmpeg ({}); install Debian's ffmpeg package", std::strerror(err)));
  }
  fd_ = pipe_fd[1];
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must not kill us; write() reports it
}

VideoWriter::~VideoWriter() {
  if (fd_ < 0) return;
  try {
    close();
  } catch (...) {
  }
}

void VideoWriter::add(const Frame& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument(fmt::format("frame is {}x{}, the video {}x{}", frame.width, frame.height, width_, height_));
  }
  const uint8_t* p = frame.rgb.data();
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(fmt::format("{}: ffmpeg stopped reading frames", path_));
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::close() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(fmt::format("{}: ffmpeg failed (status {})", path_, status));
  }
}

}  // namespace rv::envs::render
