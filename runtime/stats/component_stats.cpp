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

}  // namespace rv
