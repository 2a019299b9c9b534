#include "runtime/stats/component_stats.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rv {

void Summary::add(double x) {
  if (x < min) min = x;
  if (x > max) max = x;
  sum += x;
  ++count;
}

void Summary::merge(const Summary& o) {
  if (o.min < min) min = o.min;
  if (o.max > max) max = o.max;
  sum += o.sum;
  count += o.count;
}

ComponentStats::ComponentStats(std::vector<std::string> output_names, uint64_t checkpoint_every)
    : names_(std::move(output_names)), checkpoint_every_(checkpoint_every ? checkpoint_every : 1),
      run_(names_.size()), episode_(names_.size()), interval_(names_.size()),
      interval_episode_sums_(names_.size(), 0.0) {}

void ComponentStats::add_step(std::span<const double> outputs) {
  if (outputs.size() != names_.size()) {
    throw std::invalid_argument("ComponentStats::add_step: wrong number of outputs");
  }
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    run_[k].add(outputs[k]);
    episode_[k].add(outputs[k]);
    interval_[k].add(outputs[k]);
  }
  ++steps_;
}

void ComponentStats::end_episode() {
  if (episode_.empty() || episode_[0].count == 0) return;
  for (std::size_t k = 0; k < names_.size(); ++k) interval_episode_sums_[k] += episode_[k].sum;
  ++interval_episodes_;
  episodes_.push_back(episode_);
  episode_.assign(names_.size(), Summary{});
  if (interval_episodes_ >= checkpoint_every_) checkpoint();
}

void ComponentStats::checkpoint() {
  if (interval_[0].count == 0 && interval_episodes_ == 0) return;
  StatsCheckpoint c;
  c.episodes = episodes_.size();
  c.steps = steps_;
  c.step_values = interval_;
  for (std::size_t k = 0; k < names_.size(); ++k) {
    c.mean_episode_sum.push_back(interval_episodes_ ? interval_episode_sums_[k] /
                                                          static_cast<double>(interval_episodes_)
                                                    : 0.0);
  }
  checkpoints_.push_back(std::move(c));
  interval_.assign(names_.size(), Summary{});
  interval_episode_sums_.assign(names_.size(), 0.0);
  interval_episodes_ = 0;
}

namespace {

// JSON has no NaN or infinity: those become null.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json summary_json(const Summary& s) {
  return {{"min", number(s.min)}, {"mean", number(s.mean())}, {"max", number(s.max)}, {"count", s.count}};
}

}  // namespace

std::string ComponentStats::to_json() const {
  nlohmann::json outputs = nlohmann::json::object();
  for (std::size_t k = 0; k < names_.size(); ++k) {
    nlohmann::json sums = nlohmann::json::array();
    for (const auto& ep : episodes_) sums.push_back(number(ep[k].sum));
    nlohmann::json checkpoints = nlohmann::json::array();
    for (const StatsCheckpoint& c : checkpoints_) {
      checkpoints.push_back({{"episodes", c.episodes}, {"steps", c.steps},
                             {"mean_episode_sum", number(c.mean_episode_sum[k])},
                             {"step", summary_json(c.step_values[k])}});
    }
    outputs[names_[k]] = {{"run", summary_json(run_[k])}, {"episode_sums", sums},
                          {"checkpoints", checkpoints}};
  }
  return nlohmann::json{{"steps", steps_}, {"episodes", episodes_.size()}, {"outputs", outputs}}.dump();
}

namespace {

nlohmann::json summary_state(const Summary& s) { return {s.min, s.max, s.sum, s.count}; }

Summary summary_from(const nlohmann::json& j) {
  auto real = [](const nlohmann::json& v, double fallback) { return v.is_number() ? v.get<double>() : fallback; };
  Summary s;
  s.min = real(j.at(0), std::numeric_limits<double>::infinity());
  s.max = real(j.at(1), -std::numeric_limits<double>::infinity());
  s.sum = real(j.at(2), 0.0);
  s.count = j.at(3).get<uint64_t>();
  return s;
}

nlohmann::json summaries_state(const std::vector<Summary>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const Summary& s : v) a.push_back(summary_state(s));
  return a;
}

std::vector<Summary> summaries_from(const nlohmann::json& j) {
  std::vector<Summary> v;
  for (const nlohmann::json& e : j) v.push_back(summary_from(e));
  return v;
}

}  // namespace

// Infinities (empty summaries) become null in JSON and come back as the
// defaults above.
std::string ComponentStats::state_json() const {
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& ep : episodes_) episodes.push_back(summaries_state(ep));
  nlohmann::json checkpoints = nlohmann::json::array();
  for (const StatsCheckpoint& c : checkpoints_) {
    checkpoints.push_back({c.episodes, c.steps, summaries_state(c.step_values), c.mean_episode_sum});
  }
  return nlohmann::json{{"names", names_}, {"every", checkpoint_every_}, {"steps", steps_},
                        {"run", summaries_state(run_)}, {"episode", summaries_state(episode_)},
                        {"interval", summaries_state(interval_)},
                        {"interval_sums", interval_episode_sums_},
                        {"interval_episodes", interval_episodes_}, {"episodes", episodes},
                        {"checkpoints", checkpoints}}
      .dump();
}

ComponentStats ComponentStats::from_state_json(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  ComponentStats s(j.at("names").get<std::vector<std::string>>(), j.at("every").get<uint64_t>());
  s.steps_ = j.at("steps").get<uint64_t>();
  s.run_ = summaries_from(j.at("run"));
  s.episode_ = summaries_from(j.at("episode"));
  s.interval_ = summaries_from(j.at("interval"));
  s.interval_episode_sums_ = j.at("interval_sums").get<std::vector<double>>();
  s.interval_episodes_ = j.at("interval_episodes").get<uint64_t>();
  for (const nlohmann::json& ep : j.at("episodes")) s.episodes_.push_back(summaries_from(ep));
  for (const nlohmann::json& c : j.at("checkpoints")) {
    s.checkpoints_.push_back({c.at(0).get<uint64_t>(), c.at(1).get<uint64_t>(), summaries_from(c.at(2)),
                              c.at(3).get<std::vector<double>>()});
  }
  return s;
}

}  // namespace rv
