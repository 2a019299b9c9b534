#include "rl/prioritized_replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rv::rl {

PrioritizedReplay::PrioritizedReplay(std::size_t capacity, std::size_t obs_dim, std::size_t act_dim,
                                     double alpha, double epsilon)
    : buffer_(capacity, obs_dim, act_dim), tree_(capacity), alpha_(alpha), epsilon_(epsilon) {}

void PrioritizedReplay::add(std::span<const float> obs, std::span<const float> action, float reward,
                            std::span<const float> next_obs, bool terminated) {
  buffer_.add(obs, action, reward, next_obs, terminated);
  tree_.set(next_, max_priority_);
  next_ = (next_ + 1) % buffer_.capacity();
}

PrioritizedSample PrioritizedReplay::sample(std::size_t batch, double beta, Rng& rng) const {
  if (buffer_.size() == 0) throw std::logic_error("sampling from an empty replay buffer");
  PrioritizedSample s;
  double total = tree_.total();
  double segment = total / static_cast<double>(batch);
  double n = static_cast<double>(buffer_.size());
  double max_weight = std::pow(n * tree_.min() / total, -beta);
  for (std::size_t k = 0; k < batch; ++k) {
    double mass = segment * (static_cast<double>(k) + rng.uniform());
    std::size_t i = tree_.find(mass);
    double p = tree_.get(i) / total;
    s.indices.push_back(i);
    s.weights.push_back(static_cast<float>(std::pow(n * p, -beta) / max_weight));
  }
  return s;
}

void PrioritizedReplay::update(std::span<const std::size_t> indices, std::span<const float> td_errors) {
  for (std::size_t k = 0; k < indices.size(); ++k) {
    double err = std::fabs(static_cast<double>(td_errors[k]));
    if (!std::isfinite(err)) throw std::runtime_error("a non-finite TD error reached the replay priorities");
    double p = std::pow(err + epsilon_, alpha_);
    max_priority_ = std::max(max_priority_, p);
    tree_.set(indices[k], p);
  }
}

void PrioritizedReplay::save(const std::string& prefix) const {
  buffer_.save(prefix + ".bin");
  std::vector<double> data{max_priority_, static_cast<double>(next_)};
  for (std::size_t i = 0; i < tree_.capacity(); ++i) data.push_back(tree_.get(i));
  std::FILE* f = std::fopen((prefix + ".prio").c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + prefix + ".prio");
  bool ok = std::fwrite(data.data(), sizeof(double), data.size(), f) == data.size();
  ok &= std::fclose(f) == 0;
  if (!ok) throw std::runtime_error("cannot write " + prefix + ".prio (disk full?)");
}

void PrioritizedReplay::load(const std::string& prefix) {
  buffer_.load(prefix + ".bin");
  std::vector<double> data(2 + tree_.capacity());
  std::FILE* f = std::fopen((prefix + ".prio").c_str(), "rb");
  if (!f) throw std::runtime_error("cannot read " + prefix + ".prio");
  bool ok = std::fread(data.data(), sizeof(double), data.size(), f) == data.size();
  std::fclose(f);
  if (!ok) throw std::runtime_error(prefix + ".prio is truncated");
  max_priority_ = data[0];
  next_ = static_cast<std::size_t>(data[1]) % buffer_.capacity();
  // Only filled slots get a priority: an unfilled slot must not count
  // towards the tree's minimum (it would make every weight zero).
  for (std::size_t i = 0; i < buffer_.size(); ++i) tree_.set(i, data[2 + i]);
}

}  // namespace rv::rl
