// Rendering: a frame of every environment shows a scene (pixel statistics,
// not a blank or single-colour picture), and a short video is encoded.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

#include "envs/baseline_policy.h"
#include "envs/registry.h"
#include "envs/render/trajectory_video.h"
#include "envs/render/video_writer.h"

namespace rv::envs::render {
namespace {

std::filesystem::path out_dir() {
  const char* keep = std::getenv("REVOLVEC_KEEP_FRAMES");  // a folder to keep the PNGs in
  std::filesystem::path dir = keep ? keep : std::filesystem::temp_directory_path() / "rv_render_test";
  std::filesystem::create_directories(dir);
  return dir;
}

TEST_CASE("a rendered frame of every environment shows the scene") {
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    CAPTURE(e.name());
    std::unique_ptr<Env> env = e.make_env();
    Trajectory t = record_episode(*env, 2, make_baseline_policy("random", *env, 2), 12);
    TrajectoryPlayer player(t, 320, 240);
    Frame frame;
    player.draw(t.records() - 1, frame);
    REQUIRE(frame.width == 320);
    REQUIRE(frame.rgb.size() == 320 * 240 * 3);
    FrameStats s = frame_stats(frame);
    CAPTURE(s.mean);
    CAPTURE(s.stddev);
    CAPTURE(s.distinct_colours);
    CAPTURE(s.dominant_share);
    CHECK(s.mean > 20);             // not black
    CHECK(s.mean < 235);            // not white
    CHECK(s.stddev > 8);            // not flat
    CHECK(s.distinct_colours > 12);  // shading, several objects
    CHECK(s.dominant_share < 0.8);  // the background does not fill the picture
    write_png(frame, (out_dir() / (e.name() + ".png")).string());
  }
}

TEST_CASE("the humanoid's chase camera keeps it in the picture as it moves") {
  std::unique_ptr<Env> env = make_env("humanoid");
  Trajectory t = record_episode(*env, 4, make_baseline_policy("zero", *env, 0), 20);
  TrajectoryPlayer player(t, 160, 120);
  Frame first, last;
  player.draw(0, first);
  player.draw(t.records() - 1, last);
  CHECK(frame_stats(first).distinct_colours > 12);
  CHECK(first.rgb != last.rgb);  // it fell a little: the picture changed
}

TEST_CASE("a short video is encoded; bad output paths are rejected") {
  std::unique_ptr<Env> env = make_env("loop");
  Trajectory t = record_episode(*env, 1, make_baseline_policy("scripted", *env, 0), 20);
  std::string path = (out_dir() / "loop.webm").string();
  VideoSummary s = render_video(t, path, {160, 120});
  CHECK(s.frames == 21);
  CHECK(s.fps == doctest::Approx(10.0));
  CHECK(std::filesystem::file_size(path) > 1000);
  CHECK_THROWS_AS(render_video(t, (out_dir() / "loop.avi").string(), {160, 120}), std::invalid_argument);
  CHECK_THROWS_AS(VideoWriter((out_dir() / "odd.mp4").string(), 161, 120, 10), std::invalid_argument);
}

}  // namespace
}  // namespace rv::envs::render
