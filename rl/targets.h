// The bootstrap targets and losses of SAC and DQN as free functions, so the
// algorithms use them and the tests check them on hand-computed values.
// LibTorch header: included by sac.cpp, dqn.cpp and tests/rl only.
#pragma once

#include <torch/torch.h>

namespace rv::rl {

// SAC's soft Bellman target: r + gamma (1 - done) (min(Q1', Q2') - alpha log pi(a'|s')).
inline torch::Tensor sac_soft_target(const torch::Tensor& reward, const torch::Tensor& done, double gamma,
                                     const torch::Tensor& q1_next, const torch::Tensor& q2_next,
                                     const torch::Tensor& alpha, const torch::Tensor& log_prob_next) {
  return reward + (1.0 - done) * gamma * (torch::min(q1_next, q2_next) - alpha * log_prob_next);
}

// Clipped double Q (discrete): the online network's greedy action at s',
// valued by the smaller of the two target networks:
// r + gamma (1 - done) min(QA'(s', a*), QB'(s', a*)), a* = argmax_a QA(s', a).
inline torch::Tensor clipped_double_q_target(const torch::Tensor& reward, const torch::Tensor& done,
                                             double gamma, const torch::Tensor& q_online_next,
                                             const torch::Tensor& qa_target_next,
                                             const torch::Tensor& qb_target_next) {
  torch::Tensor greedy = q_online_next.argmax(1, true);
  torch::Tensor qa = qa_target_next.gather(1, greedy), qb = qb_target_next.gather(1, greedy);
  return reward + (1.0 - done) * gamma * torch::min(qa, qb);
}

// Huber loss per element: x^2 / 2 within delta, linear beyond.
inline torch::Tensor huber(const torch::Tensor& x, double delta) {
  torch::Tensor a = x.abs();
  return torch::where(a < delta, 0.5 * x.pow(2), delta * (a - 0.5 * delta));
}

// Dueling aggregation: Q = V + A - mean(A).
inline torch::Tensor dueling(const torch::Tensor& value, const torch::Tensor& advantage) {
  return value + advantage - advantage.mean(1, true);
}

}  // namespace rv::rl
