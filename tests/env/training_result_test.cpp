// The result contract (envs/task/training_result.h): what the writer puts
// in result.json is what the reader gets back, and what the reader refuses.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "envs/task/training_result.h"

namespace rv::envs {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rv_result_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TrainingResult sample() {
  TrainingResult r;
  r.task = "cart", r.steps = 1600, r.seed = 7, r.fitness = 0.75;
  r.episode_fitness = {0.5, 1.0};
  r.component_stats = R"({"episodes":2,"outputs":{},"steps":200})";
  r.aspects = {{"stays on the goal", 0.25}};
  r.nonfinite_replacements = 3;
  r.trajectories = {"eval_0.traj"};
  r.policy = "policy.pt";
  r.details = {{"algorithm", "random search"}};
  return r;
}

TEST_CASE("training result: the reader gets back what the writer wrote") {
  fs::path d = fresh("roundtrip");
  write_training_result(d.string(), sample());
  CHECK_FALSE(fs::exists(d / "result.json.tmp"));
  ResultCheck c = read_training_result(d.string(), "cart", 1600, 7);
  REQUIRE_MESSAGE(c.result, c.error);
  const TrainingResult& r = *c.result;
  CHECK(r.fitness == 0.75);
  CHECK(r.episode_fitness == std::vector<double>{0.5, 1.0});
  CHECK(r.component_stats == R"({"episodes":2,"outputs":{},"steps":200})");
  CHECK(r.aspects.at("stays on the goal") == 0.25);
  CHECK(r.nonfinite_replacements == 3);
  CHECK(r.trajectories == std::vector<std::string>{(d / "eval_0.traj").string()});
  CHECK(r.policy == (d / "policy.pt").string());
  CHECK(r.details["algorithm"] == "random search");
  CHECK(r.details["env"] == "cart");  // what older readers look for
  CHECK(r.details["version"] == kTrainingResultVersion);
  CHECK(r.version == kTrainingResultVersion);
}

TEST_CASE("training result: a file without a version is version 1; a newer one is refused") {
  nlohmann::json j = to_json(sample());
  j.erase("version");
  ResultCheck old = parse_training_result(j.dump(), "/tmp");
  REQUIRE_MESSAGE(old.result, old.error);
  CHECK(old.result->version == 1);
  j["version"] = kTrainingResultVersion + 1;
  ResultCheck newer = parse_training_result(j.dump(), "/tmp");
  CHECK_FALSE(newer.result);
  CHECK(newer.error.find("this revolvec reads version 1 and older") != std::string::npos);
  j["version"] = 0;
  CHECK(parse_training_result(j.dump(), "/tmp").error.find("`version` must be a positive integer") != std::string::npos);
}

TEST_CASE("training result: a NaN fitness, another task, a failure and a fake video are refused") {
  fs::path d = fresh("refused");
  TrainingResult r = sample();
  r.fitness = std::nan("");
  write_training_result(d.string(), r);
  CHECK(read_training_result(d.string(), "cart", 1600, 7).error.find("`fitness` must be a finite number") !=
        std::string::npos);
  write_training_result(d.string(), sample());
  CHECK(read_training_result(d.string(), "reacher", 1600, 7).error ==
        "result.json is for task `cart`, expected `reacher`");
  r = sample();
  r.status = "failed", r.error = "the simulator crashed";
  write_training_result(d.string(), r);
  CHECK(read_training_result(d.string(), "cart", 1600, 7).error ==
        "result.json says status `failed`: the simulator crashed");
  r = sample();
  r.videos = {"video_0.webm"};
  write_training_result(d.string(), r);
  CHECK(read_training_result(d.string(), "cart", 1600, 7).error.find("which does not exist") != std::string::npos);
  std::ofstream(d / "video_0.webm") << "GIF89a";
  CHECK(read_training_result(d.string(), "cart", 1600, 7).error.find("is not a video") != std::string::npos);
  std::ofstream(d / "video_0.webm", std::ios::binary) << "\x1a\x45\xdf\xa3 and the rest";
  CHECK(read_training_result(d.string(), "cart", 1600, 7).result.has_value());
}

}  // namespace
}  // namespace rv::envs
