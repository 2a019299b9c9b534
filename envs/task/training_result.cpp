#include "envs/task/training_result.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rv::envs {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  return path.is_absolute() ? p : (fs::path(dir) / path).string();
}

ResultCheck failure(std::string message) { return {std::nullopt, std::move(message)}; }

std::string type_error(const char* name, const char* want) {
  return fmt::format("result.json: `{}` must be {}", name, want);
}

std::vector<std::string> paths(const json& j, const char* key, const std::string& dir) {
  std::vector<std::string> out;
  for (const json& t : j.value(key, json::array())) out.push_back(resolve(dir, t.get<std::string>()));
  return out;
}

// The optional fields; throws json::exception on a wrong type.
void read_optional(const json& j, const std::string& dir, TrainingResult& r) {
  if (j.contains("evaluation") && j["evaluation"].contains("fitness")) {
    r.episode_fitness = j["evaluation"]["fitness"].get<std::vector<double>>();
  }
  if (j.contains("component_stats") && !j["component_stats"].is_null()) {
    if (!j["component_stats"].is_object()) throw std::invalid_argument(type_error("component_stats", "an object"));
    r.component_stats = j["component_stats"].dump();
  }
  if (j.contains("aspects") && j["aspects"].is_object()) {
    for (const auto& [label, v] : j["aspects"].items()) {
      if (v.is_number()) r.aspects[label] = v.get<double>();
    }
  }
  if (j.contains("nonfinite")) r.nonfinite_replacements = j["nonfinite"].value("replacements", int64_t{0});
  r.steps_per_second = j.value("steps_per_second", 0.0);
  r.wall_seconds = j.value("wall_seconds", 0.0);
  r.trajectories = paths(j, "trajectories", dir);
  r.videos = paths(j, "videos", dir);
  r.policy = resolve(dir, j.value("policy", ""));
  r.curve = resolve(dir, j.value("curve", ""));
}

// A WebM file starts with the EBML header's magic number.
std::string video_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fmt::format("result.json lists the video {}, which does not exist", path);
  std::array<unsigned char, 4> magic{};
  in.read(reinterpret_cast<char*>(magic.data()), 4);
  if (in.gcount() != 4 || magic != std::array<unsigned char, 4>{0x1A, 0x45, 0xDF, 0xA3}) {
    return fmt::format("{} is not a video: a WebM file starts with the EBML header 1A 45 DF A3", path);
  }
  return "";
}

}  // namespace

json to_json(const TrainingResult& r) {
  json j = r.details.is_object() ? r.details : json::object();
  j["version"] = kTrainingResultVersion;
  j["status"] = r.status;
  if (!r.error.empty()) j["error"] = r.error;
  j["task"] = r.task;
  j["env"] = r.task;  // what readers before task folders look for
  j["steps"] = r.steps;
  j["seed"] = r.seed;
  if (r.status == "ok") j["fitness"] = std::isfinite(r.fitness) ? json(r.fitness) : json();
  if (!r.episode_fitness.empty()) j["evaluation"]["fitness"] = r.episode_fitness;
  if (!r.component_stats.empty()) j["component_stats"] = json::parse(r.component_stats);
  if (!r.aspects.empty()) j["aspects"] = r.aspects;
  j["nonfinite"]["replacements"] = r.nonfinite_replacements;
  j["steps_per_second"] = r.steps_per_second;
  j["wall_seconds"] = r.wall_seconds;
  if (!r.trajectories.empty()) j["trajectories"] = r.trajectories;
  if (!r.videos.empty()) j["videos"] = r.videos;
  if (!r.policy.empty()) j["policy"] = r.policy;
  if (!r.curve.empty()) j["curve"] = r.curve;
  return j;
}

void write_training_result(const std::string& dir, const TrainingResult& r) {
  fs::path path = fs::path(dir) / "result.json", tmp = fs::path(dir) / "result.json.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << to_json(r).dump(2) << "\n";
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write {} (disk full?)", tmp.string()));
  }
  fs::rename(tmp, path);
}

namespace {

// `shown` names the file in the messages about its syntax.
ResultCheck parse_as(const std::string& text, const std::string& dir, const std::string& shown) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return failure(fmt::format("{} is not valid JSON: {}", shown, e.what()));
  }
  if (!j.is_object()) return failure(shown + " is not a JSON object");
  TrainingResult r;
  if (j.contains("version")) {
    if (!j["version"].is_number_integer() || j["version"].get<int64_t>() < 1) {
      return failure(type_error("version", "a positive integer"));
    }
    if (j["version"].get<int64_t>() > kTrainingResultVersion) {
      return failure(fmt::format("result.json is format version {}; this revolvec reads version {} and older "
                                 "(update revolvec, or write version {})",
                                 j["version"].get<int64_t>(), kTrainingResultVersion, kTrainingResultVersion));
    }
    r.version = static_cast<int>(j["version"].get<int64_t>());
  }
  r.status = j.value("status", "");
  r.error = j.contains("error") && j["error"].is_string() ? j["error"].get<std::string>() : "";
  if (r.status != "ok") {
    return failure(fmt::format("result.json says status `{}`{}", r.status.empty() ? "(none)" : r.status,
                               r.error.empty() ? "" : ": " + r.error));
  }
  try {
    if (!j.contains("fitness") || !j["fitness"].is_number()) return failure(type_error("fitness", "a finite number"));
    r.fitness = j["fitness"].get<double>();
    if (!std::isfinite(r.fitness)) return failure("result.json: the fitness is not finite");
    r.task = j.contains("task") ? j.value("task", "") : j.value("env", "");
    r.steps = j.value("steps", int64_t{-1});
    r.seed = j.value("seed", uint64_t{0});
    read_optional(j, dir, r);
  } catch (const std::exception& e) {
    std::string what = e.what();
    return failure(what.rfind("result.json", 0) == 0 ? what : "result.json: a field has the wrong type: " + what);
  }
  r.details = std::move(j);
  r.text = text;
  return {std::move(r), ""};
}

}  // namespace

ResultCheck parse_training_result(const std::string& text, const std::string& dir) {
  return parse_as(text, dir, "result.json");
}

ResultCheck read_training_result(const std::string& dir, const std::string& task, int64_t steps, uint64_t seed) {
  fs::path path = fs::path(dir) / "result.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) return failure(fmt::format("no result file {}", path.string()));
  std::ostringstream buf;
  buf << in.rdbuf();
  ResultCheck check = parse_as(buf.str(), dir, path.string());
  if (!check.result) return check;
  const TrainingResult& r = *check.result;
  if (r.task != task) return failure(fmt::format("result.json is for task `{}`, expected `{}`", r.task, task));
  if (r.steps != steps || r.seed != seed) {
    return failure(fmt::format("result.json has steps {} and seed {}, expected {} and {}", r.steps, r.seed, steps, seed));
  }
  for (const std::string& v : r.videos) {
    if (std::string problem = video_problem(v); !problem.empty()) return failure(problem);
  }
  return check;
}

}  // namespace rv::envs
