#include "evolution/report/individual_files.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "envs/task/training_result.h"
#include "evolution/run/run_dir.h"

namespace rv::evo {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double number_or_nan(const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

// Mean episode sum of each component at each checkpoint.
void read_stats(const std::string& text, ReportIndividual& out) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("outputs") || !j["outputs"].is_object()) {
    out.gaps.push_back("its component statistics do not parse");
    return;
  }
  bool first = true;
  for (const auto& [name, component] : j["outputs"].items()) {
    Series s{name, {}};
    for (const json& c : component.value("checkpoints", json::array())) {
      if (first) out.stat_steps.push_back(number_or_nan(c.value("steps", json())));
      s.values.push_back(number_or_nan(c.value("mean_episode_sum", json())));
    }
    first = false;
    out.stat_means.push_back(std::move(s));
  }
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

// A CSV with a header whose first column is the step; rows that do not
// parse as numbers are skipped.
void read_curve(const std::string& path, ReportIndividual& out) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    out.gaps.push_back(fmt::format("its training curve {} cannot be read", fs::path(path).filename().string()));
    return;
  }
  std::vector<std::string> header = split(line);
  for (std::size_t k = 1; k < header.size(); ++k) out.curve.push_back({header[k], {}});
  while (std::getline(in, line)) {
    std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) continue;
    try {
      std::vector<double> row;
      for (const std::string& c : cells) row.push_back(std::stod(c));
      out.curve_steps.push_back(row[0]);
      for (std::size_t k = 1; k < row.size(); ++k) out.curve[k - 1].values.push_back(row[k]);
    } catch (const std::exception&) {
    }
  }
}

std::string relative_to(const std::string& path, const std::string& run_dir) {
  std::error_code ec;
  fs::path rel = fs::relative(fs::absolute(path, ec), fs::absolute(run_dir, ec), ec);
  return ec || rel.empty() ? path : rel.generic_string();
}

void add_video(const std::string& path, const std::string& run_dir, ReportIndividual& out) {
  std::string rel = relative_to(path, run_dir);
  for (const ReportVideo& v : out.videos) {
    if (v.path == rel) return;
  }
  bool exists = fs::is_regular_file(path);
  out.videos.push_back({rel, exists});
  if (!exists) out.gaps.push_back(fmt::format("its video {} is not on disk", rel));
}

// Videos the human mode rendered (individuals/<id>/video_<k>.webm), in order.
void find_rendered_videos(const std::string& run_dir, ReportIndividual& out) {
  RunDir dir(run_dir);
  std::error_code ec;
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir.individual_dir(out.ind.id), ec)) {
    std::string name = e.path().filename().string();
    if (name.starts_with("video_") && name.ends_with(".webm")) found.push_back(e.path().string());
  }
  std::sort(found.begin(), found.end());
  for (const std::string& f : found) add_video(f, run_dir, out);
}

}  // namespace

void read_individual_files(const std::string& run_dir, ReportIndividual& out) {
  const Individual& i = out.ind;
  find_rendered_videos(run_dir, out);
  if (i.result.empty()) return;
  if (!i.train_dir.empty() && !fs::is_directory(i.train_dir)) {
    out.gaps.push_back(fmt::format("its training folder {} is missing", relative_to(i.train_dir, run_dir)));
  }
  envs::ResultCheck check = envs::parse_training_result(i.result, i.train_dir);
  if (!check.result) {
    out.gaps.push_back("its stored training result does not parse: " + check.error);
    return;
  }
  const envs::TrainingResult& r = *check.result;
  out.steps = r.steps;
  out.aspects = r.aspects;
  out.wall_seconds = r.wall_seconds;
  if (!r.component_stats.empty()) read_stats(r.component_stats, out);
  if (!r.curve.empty() && fs::is_directory(i.train_dir)) read_curve(r.curve, out);
  for (const std::string& v : r.videos) add_video(v, run_dir, out);
}

}  // namespace rv::evo
