// The project's one random-number generator and its distributions.
//
// Everything random in revolvec draws from this class: the simulators'
// episode starts, the learners' exploration and replay sampling, the
// evolution loop's decisions, the program generator and the tests' inputs.
// The distributions are written out here rather than taken from <random>,
// whose distributions differ between standard libraries, so a seed gives the
// same numbers on every compiler. The whole state is six 64-bit words, so a
// checkpoint can store it and a resumed run continues the same stream.
//
// The generator is xoshiro256** (Blackman and Vigna), seeded through
// SplitMix64. Header-only, so the learners' core library, which links nothing
// of the compiler, can use it too.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

namespace rv {

class Rng {
  __extension__ typedef unsigned __int128 Wide;  // GCC and Clang; -Wpedantic would object

 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    for (uint64_t& s : s_) s = splitmix(seed);
    has_spare_ = false;
    spare_ = 0;
  }

  // A seed for the `stream`-th independent use of `seed` (a training's k-th
  // evaluation seed, a decision's stream): a hash, so nearby inputs give
  // unrelated outputs.
  static uint64_t derive(uint64_t seed, uint64_t stream) {
    uint64_t x = seed ^ (stream + 0x9E3779B97F4A7C15ULL + (seed << 6) + (seed >> 2));
    return splitmix(x);
  }

  uint64_t next() {
    uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1), with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n), without modulo bias (Lemire's multiply and
  // reject). n == 0 gives 0.
  uint64_t below(uint64_t n) {
    if (n == 0) return 0;
    Wide m = static_cast<Wide>(next()) * n;
    uint64_t low = static_cast<uint64_t>(m);
    if (low < n) {
      uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<Wide>(next()) * n;
        low = static_cast<uint64_t>(m);
      }
    }
    return static_cast<uint64_t>(m >> 64);
  }

  // Uniform integer in [lo, hi], both included (lo <= hi).
  int64_t between(int64_t lo, int64_t hi) {
    uint64_t span = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);
    uint64_t k = span == UINT64_MAX ? next() : below(span + 1);
    return static_cast<int64_t>(static_cast<uint64_t>(lo) + k);
  }

  // True with probability p.
  bool chance(double p) { return uniform() < p; }

  // Standard normal, by Marsaglia's polar method (the second value of each
  // pair is kept for the next call and is part of the state).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = uniform(-1.0, 1.0);
      v = uniform(-1.0, 1.0);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }

  // Fisher-Yates, drawing with below().
  template <class Range>
  void shuffle(Range& items) {
    for (std::size_t k = items.size(); k > 1; --k) {
      using std::swap;
      swap(items[k - 1], items[below(k)]);
    }
  }

  // The whole state, for checkpoints.
  struct State {
    uint64_t s[4];
    double spare;
    bool has_spare;
  };
  State state() const { return {{s_[0], s_[1], s_[2], s_[3]}, spare_, has_spare_}; }
  void set_state(const State& st) {
    for (int i = 0; i < 4; ++i) s_[i] = st.s[i];
    spare_ = st.spare;
    has_spare_ = st.has_spare;
  }

 private:
  static uint64_t splitmix(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace rv
