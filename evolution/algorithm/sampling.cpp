#include "evolution/algorithm/sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rv::evo {

Rng stream(uint64_t run_seed, int generation, int slot, int attempt, Purpose purpose) {
  uint64_t h = Rng::derive(0x7265766f6c766563ULL, run_seed);
  h = Rng::derive(h, static_cast<uint64_t>(generation));
  h = Rng::derive(h, static_cast<uint64_t>(slot));
  h = Rng::derive(h, static_cast<uint64_t>(attempt));
  h = Rng::derive(h, static_cast<uint64_t>(purpose));
  return Rng(h);
}

std::vector<double> softmax_weights(std::span<const double> scores, double temperature) {
  if (scores.empty()) return {};
  auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
  double range = *hi - *lo;
  std::vector<double> w(scores.size());
  double total = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    double z = range > 0 && std::isfinite(range) ? (scores[i] - *lo) / range : 0.0;
    w[i] = std::exp(z / temperature - 1.0 / temperature);  // shifted: the largest is exp(0)
    total += w[i];
  }
  for (double& x : w) x /= total;
  return w;
}

std::size_t weighted_pick(std::span<const double> weights, Rng& rng) {
  if (weights.empty()) throw std::logic_error("weighted_pick: no candidates");
  double total = 0;
  for (double w : weights) total += w;
  double u = rng.uniform() * total;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (u < weights[i]) return i;
    u -= weights[i];
  }
  return weights.size() - 1;
}

}  // namespace rv::evo
