#include "evolution/execute/training_result.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace rv::evo {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  return path.is_absolute() ? p : (fs::path(dir) / path).string();
}

ResultCheck failure(std::string message) { return {std::nullopt, std::move(message)}; }

std::string field_type_error(const char* name, const char* want) {
  return fmt::format("result.json: `{}` must be {}", name, want);
}

}  // namespace

ResultCheck read_training_result(const std::string& dir, const std::string& expected_env,
                                 int64_t expected_steps, uint64_t expected_seed) {
  fs::path path = fs::path(dir) / "result.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) return failure(fmt::format("no result file {}", path.string()));
  std::ostringstream buf;
  buf << in.rdbuf();
  json j;
  try {
    j = json::parse(buf.str());
  } catch (const json::exception& e) {
    return failure(fmt::format("{} is not valid JSON: {}", path.string(), e.what()));
  }
  if (!j.is_object()) return failure(fmt::format("{} is not a JSON object", path.string()));
  std::string status = j.value("status", "");
  if (status != "ok") {
    std::string err = j.contains("error") && j["error"].is_string() ? j["error"].get<std::string>() : "";
    return failure(fmt::format("result.json says status `{}`{}", status.empty() ? "(none)" : status,
                               err.empty() ? "" : ": " + err));
  }
  try {
    if (!j.contains("fitness") || !j["fitness"].is_number()) return failure(field_type_error("fitness", "a finite number"));
    TrainingResult r;
    r.fitness = j["fitness"].get<double>();
    if (!std::isfinite(r.fitness)) return failure("result.json: the fitness is not finite");
    if (j.value("env", "") != expected_env) {
      return failure(fmt::format("result.json is for env `{}`, expected `{}`", j.value("env", ""), expected_env));
    }
    if (j.value("steps", int64_t{-1}) != expected_steps || j.value("seed", uint64_t{0}) != expected_seed) {
      return failure(fmt::format("result.json has steps {} and seed {}, expected {} and {}",
                                 j.value("steps", int64_t{-1}), j.value("seed", uint64_t{0}),
                                 expected_steps, expected_seed));
    }
    if (j.contains("evaluation") && j["evaluation"].contains("fitness")) {
      r.episode_fitness = j["evaluation"]["fitness"].get<std::vector<double>>();
    }
    if (j.contains("component_stats") && !j["component_stats"].is_null()) {
      if (!j["component_stats"].is_object()) return failure(field_type_error("component_stats", "an object"));
      r.component_stats = j["component_stats"].dump();
    }
    if (j.contains("nonfinite")) r.nonfinite_replacements = j["nonfinite"].value("replacements", int64_t{0});
    r.steps_per_second = j.value("steps_per_second", 0.0);
    r.wall_seconds = j.value("wall_seconds", 0.0);
    for (const json& t : j.value("trajectories", json::array())) {
      r.trajectories.push_back(resolve(dir, t.get<std::string>()));
    }
    r.policy = resolve(dir, j.value("policy", ""));
    r.curve = resolve(dir, j.value("curve", ""));
    r.text = buf.str();
    return {std::move(r), ""};
  } catch (const json::exception& e) {
    return failure(fmt::format("{}: a field has the wrong type: {}", path.string(), e.what()));
  }
}

}  // namespace rv::evo
