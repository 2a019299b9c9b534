// Acting without LibTorch: a multilayer perceptron evaluated with Eigen
// directly on the weights LibTorch keeps for training (no copy: the layers
// map the parameter tensors' memory, which the optimiser updates in place).
// One forward pass on one observation costs a few microseconds instead of
// the tens LibTorch's dispatch takes, which matters because the trainer acts
// on every environment step.
#pragma once

#include <span>
#include <vector>

namespace rv::rl {

struct DenseLayerView {
  const float* weight;  // row-major [out x in], as torch::nn::Linear stores it
  const float* bias;    // [out]
  int in, out;
  bool relu;  // apply max(0, x) after this layer
};

class EigenMlp {
 public:
  EigenMlp() = default;
  explicit EigenMlp(std::vector<DenseLayerView> layers);

  // Runs the layers in order; returns the last layer's output (valid until
  // the next call).
  std::span<const float> forward(std::span<const float> input);
  // Output of layer `k` from the last forward (for heads that branch).
  std::span<const float> layer_output(std::size_t k) const;
  // A layer applied to an earlier layer's output (e.g. a second head).
  std::span<const float> apply(const DenseLayerView& layer, std::span<const float> input, std::size_t slot);

 private:
  // Plain vectors: Eigen types stay out of this header, so its users need
  // not be compiled with the same vectorisation flags as eigen_mlp.cpp.
  std::vector<DenseLayerView> layers_;
  std::vector<std::vector<float>> activations_;
  std::vector<std::vector<float>> extra_;
};

}  // namespace rv::rl
