// The dueling Q-network's minibatch forward and backward pass, written out
// by hand with Eigen, and Adam over flat parameter arrays. The driving agent
// updates on 32 transitions at a time; at that size LibTorch spends more
// time dispatching its ~400 small operations per update (forward, autograd,
// two Adam steps, Polyak) than multiplying matrices, so the DQN update runs
// here instead, on the very memory of the LibTorch modules (which stay the
// parameters' owner: checkpoints and the saved policy are torch::save files
// as before). tests/rl/dueling_test.cpp checks gradients and Adam steps
// against LibTorch's autograd and optimiser.
#pragma once

#include <array>
#include <cstddef>
#include <new>
#include <span>
#include <vector>

namespace rv::rl {

// Eigen's vectorised sums peel off leading elements up to an alignment
// boundary, so their rounding depends on where an array starts. Every array
// these passes read or write (LibTorch's parameters are 64-byte aligned
// too) starts on a 64-byte boundary, so a seed gives the same training in
// any process and at any heap state.
template <class T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U>
  explicit Aligned64(const Aligned64<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{64}); }
  bool operator==(const Aligned64&) const { return true; }
};
using AlignedFloats = std::vector<float, Aligned64<float>>;

struct DuelingShape {
  int obs = 0, actions = 0, trunk = 0, stream = 0;
  // Element counts of the ten parameter arrays, in the order of
  // DuelingParams.
  std::array<int, 10> sizes() const;
};

// One network's parameters in torch::nn::Linear's layout (weight row-major
// [out x in], then bias [out]), in registration order: trunk, value1,
// value2, adv1, adv2, each weight then bias.
using DuelingParams = std::array<float*, 10>;
// Gradients of the same ten arrays.
using DuelingGrads = std::array<AlignedFloats, 10>;

DuelingGrads make_grads(const DuelingShape& shape);

// Activations of one forward pass over up to `max_rows` observations, kept
// for the backward pass. Q = V + A - mean(A) over a shared ReLU trunk; both
// streams have one hidden ReLU layer.
class DuelingBatch {
 public:
  DuelingBatch(DuelingShape shape, int max_rows);
  ~DuelingBatch();
  DuelingBatch(DuelingBatch&&) noexcept;
  DuelingBatch& operator=(DuelingBatch&&) noexcept;

  // Q-values of the `n` row-major observations at `x` (64-byte aligned,
  // kept by pointer until backward): row-major [n x actions], valid until the next call.
  std::span<const float> forward(const DuelingParams& w, const float* x, int n);
  // Gradient of sum_i dq[i] * Q(x_i, action[i]) over the rows of the last
  // forward, written into `grads` (overwritten, not accumulated).
  void backward(const DuelingParams& w, std::span<const float> dq, std::span<const int> action,
                DuelingGrads& grads);

 private:
  struct Buffers;
  DuelingShape shape_;
  int rows_ = 0;
  const float* x_ = nullptr;
  std::vector<Buffers> buffers_;  // one element; keeps Eigen out of this header
};

struct AdamConfig {
  float lr = 2.5e-4f, beta1 = 0.9f, beta2 = 0.999f, eps = 1e-8f;  // LibTorch's defaults but lr
};

// One Adam step with bias correction, as torch::optim::Adam computes it:
// m <- b1 m + (1 - b1) g, v <- b2 v + (1 - b2) g^2,
// p <- p - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps).
// `step` is t after this step (1 for the first).
void adam_step(std::span<float> param, std::span<const float> grad, std::span<float> m, std::span<float> v,
               long step, const AdamConfig& cfg);

// The scalar pieces of the DQN update, free functions so the tests check
// them on hand-computed values.
// Index of the largest value (the first of equals): the greedy action.
int greedy_action(std::span<const float> q);
// Clipped double Q target: r + gamma (1 - done) min(QA'(s', a*), QB'(s', a*)).
float clipped_double_q(float reward, float done, float gamma, float qa_next, float qb_next);
// Huber loss of a TD error e (e^2 / 2 within delta, linear beyond) and its
// derivative by e.
float huber(float e, float delta);
float huber_derivative(float e, float delta);

// target <- target + tau (source - target), element by element.
void polyak_arrays(std::span<const float> source, std::span<float> target, float tau);

}  // namespace rv::rl
