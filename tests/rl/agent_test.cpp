// The algorithms on tiny problems: epsilon schedule, action bounds, learning
// starts, and checkpoint round trips that reproduce the same actions.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "rl/dqn.h"
#include "rl/sac.h"

namespace rv::rl {
namespace {

DqnConfig small_dqn() {
  DqnConfig c;
  c.trunk = 16;
  c.stream = 8;
  c.batch_size = 8;
  c.learning_starts = 20;
  c.train_every = 2;
  c.buffer_size = 100;
  return c;
}

TEST_CASE("DQN: epsilon decays geometrically to its floor; updates every train_every steps") {
  DqnConfig c = small_dqn();
  c.epsilon_decay = 0.1;
  c.epsilon_min = 0.5;
  Dqn dqn(3, 4, c, 1);
  Rng rng(1);
  std::vector<float> obs{0.1f, 0.2f, 0.3f};
  CHECK(dqn.epsilon() == 1.0);
  dqn.store(obs, 1, 1.0f, obs, false);
  dqn.train(0.0, rng);
  CHECK(dqn.epsilon() == doctest::Approx(0.9));
  dqn.train(0.0, rng);
  CHECK(dqn.epsilon() == doctest::Approx(0.81));
  for (int k = 0; k < 50; ++k) {
    dqn.store(obs, k % 4, 0.5f, obs, k % 7 == 0);
    dqn.train(0.5, rng);
  }
  CHECK(dqn.epsilon() == 0.5);
  CHECK(dqn.updates() == (52 - 20) / 2 + 1);  // steps 20, 22, ..., 52
  CHECK(dqn.last_stats().beta == doctest::Approx(0.4 + 0.6 * 0.5));
  for (int k = 0; k < 20; ++k) {
    int a = dqn.act(obs, true, rng);
    CHECK(a >= 0);
    CHECK(a < 4);
  }
}

TEST_CASE("SAC: random actions until learning starts, bounded actions after") {
  SacConfig c;
  c.hidden = {16, 16};
  c.batch_size = 8;
  c.learning_starts = 10;
  c.buffer_size = 100;
  Sac sac(2, {-3.0, 0.0}, {3.0, 1.0}, c, 2);
  Rng rng(2);
  std::vector<float> obs{0.5f, -0.5f};
  std::vector<double> a(2);
  for (int k = 0; k < 9; ++k) {
    sac.act(obs, a, false, true, rng);
    sac.store(obs, a, 1.0f, obs, false);
    CHECK_FALSE(sac.train(rng));
  }
  sac.store(obs, a, 1.0f, obs, false);
  CHECK(sac.train(rng));
  for (int k = 0; k < 50; ++k) {
    sac.act(obs, a, false, false, rng);
    CHECK(a[0] >= -3.0);
    CHECK(a[0] <= 3.0);
    CHECK(a[1] >= 0.0);
    CHECK(a[1] <= 1.0);
  }
  CHECK(std::isfinite(sac.last_stats().critic_loss));
}

TEST_CASE("checkpoints restore the networks, optimisers and replay") {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "rv_agent_ckpt";
  SacConfig c;
  c.hidden = {16};
  c.batch_size = 4;
  c.learning_starts = 4;
  c.buffer_size = 50;
  Sac a(2, {-1.0}, {1.0}, c, 3);
  Rng rng(3);
  std::vector<float> obs{0.2f, 0.1f};
  std::vector<double> act(1);
  for (int k = 0; k < 12; ++k) {
    a.act(obs, act, false, true, rng);
    a.store(obs, act, float(k), obs, false);
    a.train(rng);
  }
  a.save_checkpoint(dir.string());
  Sac b(2, {-1.0}, {1.0}, c, 99);  // other initial weights
  b.load_checkpoint(dir.string());
  CHECK(b.buffer_size() == a.buffer_size());
  std::vector<double> x(1), y(1);
  a.act(obs, x, true, false, rng);
  b.act(obs, y, true, false, rng);
  CHECK(x[0] == y[0]);
  Rng r1(5), r2(5);  // the next update moves both the same way
  a.train(r1);
  b.train(r2);
  a.act(obs, x, true, false, rng);
  b.act(obs, y, true, false, rng);
  CHECK(x[0] == y[0]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rv::rl
