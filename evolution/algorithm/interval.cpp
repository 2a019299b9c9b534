#include "evolution/algorithm/interval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "compiler/support/random.h"

namespace rv::evo {

MeanInterval bootstrap_mean(std::span<const double> values, double level, uint64_t seed, int resamples) {
  MeanInterval r;
  r.n = static_cast<int>(values.size());
  if (values.empty()) {
    double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan, 0};
  }
  double sum = 0;
  for (double v : values) sum += v;
  r.mean = sum / r.n;
  double sq = 0;
  for (double v : values) sq += (v - r.mean) * (v - r.mean);
  r.sd = r.n > 1 ? std::sqrt(sq / (r.n - 1)) : 0.0;
  r.lo = r.hi = r.mean;
  if (r.n == 1 || r.sd == 0 || resamples < 2) return r;
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double s = 0;
    for (int k = 0; k < r.n; ++k) s += values[rng.below(values.size())];
    m = s / r.n;
  }
  std::sort(means.begin(), means.end());
  double tail = (1 - level) / 2;
  auto at = [&](double q) {
    std::size_t i = static_cast<std::size_t>(std::clamp(q * (resamples - 1), 0.0, resamples - 1.0) + 0.5);
    return means[i];
  };
  r.lo = at(tail);
  r.hi = at(1 - tail);
  return r;
}

}  // namespace rv::evo
