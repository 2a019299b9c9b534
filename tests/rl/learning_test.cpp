// Learning tests that fail when an algorithm is broken: SAC balances the
// pendulum and DQN drives the loop within fixed step budgets for fixed
// seeds, while the same runs with learning disabled (learning rate 0) do
// not. Each takes one to two minutes on two cores.
//
// The pendulum's budget: the policy first learns to keep the pole up but
// lets the cart drift into the end of the rail (episodes of about 100
// steps); learning to hold the cart near the middle takes SAC 20-30
// thousand steps. With 64-wide layers (4x faster than 256) seeds 1, 2 and 3
// all reached fitness 1.0 by 40000 steps.
#include <doctest/doctest.h>

#include "rl/trainer.h"
#include "tests/rl/rl_test_support.h"

namespace rv::rl {
namespace {

TrainConfig sac_pendulum() {
  TrainConfig c;
  c.steps = 40000;
  c.seed = 1;
  c.eval_episodes = 3;
  c.record_episodes = 0;
  c.checkpoint_every = 0;
  c.log_every = 5000;
  c.sac.hidden = {64, 64};  // otherwise the paper's settings (batch 256, lr 3e-4, auto alpha)
  return c;
}

TrainConfig dqn_loop() {
  TrainConfig c;
  c.steps = 50000;
  c.seed = 1;
  c.eval_episodes = 3;
  c.record_episodes = 0;
  c.checkpoint_every = 0;
  c.log_every = 10000;
  return c;
}

TEST_CASE("learning: SAC balances the pendulum in 40000 steps") {
  test::Program p = test::program_from_file("envs/pendulum/expert.rv");
  TrainOutcome o = train(p.checked(), p.text, sac_pendulum(), test::scratch("learn_sac").string());
  REQUIRE_MESSAGE(o.ok, o.error);
  MESSAGE("SAC pendulum fitness: " << o.fitness);
  CHECK(o.fitness >= 0.9);
}

TEST_CASE("learning: SAC with a learning rate of 0 does not") {
  test::Program p = test::program_from_file("envs/pendulum/expert.rv");
  TrainConfig c = sac_pendulum();
  c.sac.learning_rate = 0.0;
  TrainOutcome o = train(p.checked(), p.text, c, test::scratch("learn_sac_broken").string());
  REQUIRE(o.ok);
  MESSAGE("SAC pendulum fitness without learning: " << o.fitness);
  CHECK(o.fitness < 0.3);
}

TEST_CASE("learning: DQN drives the loop in 50000 steps") {
  test::Program p = test::program_from_file("envs/loop/expert.rv");
  TrainOutcome o = train(p.checked(), p.text, dqn_loop(), test::scratch("learn_dqn").string());
  REQUIRE_MESSAGE(o.ok, o.error);
  MESSAGE("DQN loop fitness: " << o.fitness);
  // Seeds 1-4: 0.68, 0.82, 0.74, 0.81 (the LibTorch update this replaced:
  // 0.80, 0.82, 0.61, 0.79); 0.28 without learning.
  CHECK(o.fitness >= 0.55);
}

TEST_CASE("learning: DQN with a learning rate of 0 does not") {
  test::Program p = test::program_from_file("envs/loop/expert.rv");
  TrainConfig c = dqn_loop();
  c.dqn.learning_rate = 0.0;
  TrainOutcome o = train(p.checked(), p.text, c, test::scratch("learn_dqn_broken").string());
  REQUIRE(o.ok);
  MESSAGE("DQN loop fitness without learning: " << o.fitness);
  CHECK(o.fitness < 0.5);
}

}  // namespace
}  // namespace rv::rl
