// The one generator (compiler/support/random.h): its stream is fixed (a seed
// must give the same episodes, programs and decisions on every machine and
// in every later version, or stored runs stop being reproducible), its
// distributions are what they say, and its state round-trips.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

#include "compiler/support/random.h"

using rv::Rng;

TEST_CASE("random: the stream of a seed is fixed") {
  Rng r(42);
  CHECK(r.next() == 1546998764402558742ULL);
  CHECK(r.next() == 6990951692964543102ULL);
  CHECK(r.next() == 12544586762248559009ULL);
  Rng q(7);
  CHECK(q.uniform() == 0.7005764821796896);
  CHECK(q.normal() == -0.50013916856663487);
  CHECK(q.below(10) == 9);
  CHECK(Rng::derive(1, 2) == 11812867941337419652ULL);
  CHECK(Rng::derive(1, 2) != Rng::derive(1, 3));
  CHECK(Rng::derive(1, 2) != Rng::derive(2, 2));
}

TEST_CASE("random: below and between are uniform and in range") {
  Rng r(3);
  std::map<uint64_t, int> counts;
  int n = 60000;
  for (int k = 0; k < n; ++k) {
    uint64_t x = r.below(6);
    REQUIRE(x < 6);
    ++counts[x];
  }
  for (const auto& [x, c] : counts) CHECK(std::abs(c - n / 6) < 5 * std::sqrt(n / 6.0));  // 5 sigma
  CHECK(r.below(0) == 0);
  CHECK(r.below(1) == 0);
  // Near 2^64 a modulo would favour the low half by a factor of two.
  uint64_t big = (UINT64_MAX / 3) * 2;
  int low = 0;
  for (int k = 0; k < 20000; ++k) low += r.below(big) < big / 2;
  CHECK(std::abs(low - 10000) < 500);
  for (int k = 0; k < 1000; ++k) {
    int64_t v = r.between(-3, 3);
    REQUIRE(v >= -3);
    REQUIRE(v <= 3);
  }
  CHECK(r.between(5, 5) == 5);
  int negative = 0;  // the full range does not overflow: about half its draws are negative
  for (int k = 0; k < 1000; ++k) negative += r.between(INT64_MIN, INT64_MAX) < 0;
  CHECK(negative > 400);
  CHECK(negative < 600);
}

TEST_CASE("random: uniform, chance and normal have their moments") {
  Rng r(11);
  int n = 200000;
  double sum = 0, sq = 0, lo = 1, hi = 0, heads = 0;
  for (int k = 0; k < n; ++k) {
    double u = r.uniform();
    lo = std::min(lo, u), hi = std::max(hi, u), sum += u;
    heads += r.chance(0.25);
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(sum / n == doctest::Approx(0.5).epsilon(0.01));
  CHECK(heads / n == doctest::Approx(0.25).epsilon(0.02));
  sum = 0;
  for (int k = 0; k < n; ++k) {
    double z = r.normal(2.0, 3.0);
    sum += z, sq += z * z;
  }
  double mean = sum / n, var = sq / n - mean * mean;
  CHECK(mean == doctest::Approx(2.0).epsilon(0.01));
  CHECK(var == doctest::Approx(9.0).epsilon(0.02));
  double u = r.uniform(-2.0, -1.0);
  CHECK((u >= -2.0 && u < -1.0));
}

TEST_CASE("random: shuffle is a permutation and the state round-trips mid-pair") {
  Rng r(5);
  std::vector<int> v(50);
  std::iota(v.begin(), v.end(), 0);
  r.shuffle(v);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < 50; ++k) CHECK(sorted[k] == k);
  CHECK(v != sorted);
  r.normal();  // leaves the second value of a pair pending
  Rng::State saved = r.state();
  std::vector<double> first{r.normal(), r.uniform(), static_cast<double>(r.below(1000))};
  Rng other(999);
  other.set_state(saved);
  std::vector<double> again{other.normal(), other.uniform(), static_cast<double>(other.below(1000))};
  CHECK(first == again);
  Rng a(8), b(8);
  a.reseed(9);
  b = Rng(9);
  CHECK(a.next() == b.next());
}
