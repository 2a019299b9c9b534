// SAC's bootstrap target as a free function, so the algorithm uses it and
// the tests check it on hand-computed values, and the dueling aggregation
// (the LibTorch reference the tests check DQN's Eigen pass against; DQN's
// own target and loss are in rl/dueling_net.h). LibTorch header: included
// by sac.cpp and tests/rl only.
#pragma once

#include <torch/torch.h>

namespace rv::rl {

// SAC's soft Bellman target: r + gamma (1 - done) (min(Q1', Q2') - alpha log pi(a'|s')).
inline torch::Tensor sac_soft_target(const torch::Tensor& reward, const torch::Tensor& done, double gamma,
                                     const torch::Tensor& q1_next, const torch::Tensor& q2_next,
                                     const torch::Tensor& alpha, const torch::Tensor& log_prob_next) {
  return reward + (1.0 - done) * gamma * (torch::min(q1_next, q2_next) - alpha * log_prob_next);
}

// Dueling aggregation: Q = V + A - mean(A).
inline torch::Tensor dueling(const torch::Tensor& value, const torch::Tensor& advantage) {
  return value + advantage - advantage.mean(1, true);
}

}  // namespace rv::rl
