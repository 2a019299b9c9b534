// Replay: the sum tree, prioritized sampling probabilities and
// importance-sampling weights (hand-computed), and buffer checkpoints.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "rl/prioritized_replay.h"
#include "rl/replay_buffer.h"
#include "rl/sum_tree.h"

namespace rv::rl {
namespace {

TEST_CASE("sum tree: totals, minimum, prefix search") {
  SumTree t(5);  // not a power of two
  t.set(0, 1.0);
  t.set(1, 2.0);
  t.set(2, 3.0);
  t.set(4, 4.0);
  CHECK(t.total() == 10.0);
  CHECK(t.min() == 1.0);
  CHECK(t.find(0.0) == 0);
  CHECK(t.find(0.999) == 0);
  CHECK(t.find(1.0) == 1);
  CHECK(t.find(2.999) == 1);
  CHECK(t.find(3.0) == 2);
  CHECK(t.find(5.999) == 2);
  CHECK(t.find(6.0) == 4);  // slot 3 has no mass
  CHECK(t.find(1e9) == 4);  // clamped
  t.set(0, 0.5);
  CHECK(t.total() == 9.5);
  CHECK(t.min() == 0.5);
  CHECK_THROWS(t.set(5, 1.0));
  CHECK_THROWS(t.set(1, -1.0));
  CHECK_THROWS(t.set(1, std::nan("")));
}

std::vector<float> v(std::initializer_list<float> x) { return x; }

TEST_CASE("prioritized replay: probabilities, stratified sampling, importance weights") {
  PrioritizedReplay per(4, 1, 1, /*alpha=*/0.5, /*epsilon=*/0.0);
  for (int i = 0; i < 4; ++i) per.add(v({float(i)}), v({0}), 0, v({0}), false);
  CHECK(per.probability(0) == doctest::Approx(0.25));  // new transitions: equal (max) priority
  std::vector<std::size_t> idx{0, 1, 2, 3};
  per.update(idx, v({1.0f, 4.0f, 9.0f, 16.0f}));  // p = |td|^0.5 = 1, 2, 3, 4
  CHECK(per.probability(0) == doctest::Approx(0.1));
  CHECK(per.probability(3) == doctest::Approx(0.4));
  CHECK(per.max_priority() == doctest::Approx(4.0));
  // beta = 1: w_i = (N P_i)^-1 / max_j (N P_j)^-1 = P_min / P_i.
  Rng rng(1);
  std::map<std::size_t, int> hits;
  for (int k = 0; k < 20000; ++k) {
    PrioritizedSample s = per.sample(4, 1.0, rng);
    for (std::size_t j = 0; j < 4; ++j) {
      ++hits[s.indices[j]];
      CHECK(s.weights[j] == doctest::Approx(0.1 / per.probability(s.indices[j])).epsilon(1e-5));
    }
  }
  CHECK(hits[3] / 80000.0 == doctest::Approx(0.4).epsilon(0.03));
  CHECK(hits[0] / 80000.0 == doctest::Approx(0.1).epsilon(0.05));
  // beta = 0.4: w = (P_i / P_min)^-0.4
  PrioritizedSample s = per.sample(4, 0.4, rng);
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(s.weights[j] == doctest::Approx(std::pow(per.probability(s.indices[j]) / 0.1, -0.4)).epsilon(1e-5));
  }
  CHECK_THROWS(per.update(idx, v({1.0f, std::nanf(""), 1.0f, 1.0f})));
}

TEST_CASE("replay buffers survive a checkpoint") {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "rv_replay_test";
  std::filesystem::create_directories(dir);
  PrioritizedReplay a(8, 2, 1, 0.6);
  for (int i = 0; i < 11; ++i) a.add(v({float(i), 1}), v({float(i % 3)}), float(i) / 2, v({0, float(i)}), i % 4 == 0);
  std::vector<std::size_t> idx{1, 2};
  a.update(idx, v({5.0f, 0.1f}));
  a.save((dir / "per").string());
  PrioritizedReplay b(8, 2, 1, 0.6);
  b.load((dir / "per").string());
  CHECK(b.buffer().size() == 8);
  for (std::size_t i = 0; i < 8; ++i) CHECK(b.probability(i) == a.probability(i));
  float o[2], act[1], r[1], n[2], d[1];
  std::vector<std::size_t> one{5};
  b.buffer().gather(one, o, act, r, n, d);
  CHECK(o[0] == 5.0f);
  CHECK(r[0] == 2.5f);
  ReplayBuffer wrong(8, 3, 1);
  CHECK_THROWS_WITH(wrong.load((dir / "per.bin").string()), doctest::Contains("another shape"));
  CHECK_THROWS(a.buffer().add(v({1}), v({0}), 0, v({0, 0}), false));  // wrong shape
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rv::rl
