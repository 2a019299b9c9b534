// A mean and its percentile-bootstrap interval: how fitness measured on a
// few seeds is reported (an individual's fitness seeds, its final
// re-evaluation, a method over run seeds in the study).
//
// With n values the interval is the central `level` share of the means of
// `resamples` resamples drawn with replacement, from a generator seeded by
// `seed`, so the same values give the same interval everywhere. With one
// value, all values equal, or resamples < 2 (mean and sd only) the interval
// is the mean; with none, everything is NaN. A bootstrap over five seeds is rough (it cannot be wider than the
// values' range); it is what the seeds support, and says so by its width.
#pragma once

#include <cstdint>
#include <span>

namespace rv::evo {

// The coverage of every interval revolvec reports (runs show, runs best,
// best.rv, the report page through the JSON's `level`, bench/study.py).
inline constexpr double kIntervalLevel = 0.9;

struct MeanInterval {
  double mean = 0, lo = 0, hi = 0;
  double sd = 0;  // sample standard deviation (0 for one value)
  int n = 0;
};

MeanInterval bootstrap_mean(std::span<const double> values, double level = kIntervalLevel, uint64_t seed = 0,
                            int resamples = 2000);

}  // namespace rv::evo
