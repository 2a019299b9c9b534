#include "rl/eigen_mlp.h"

#include <Eigen/Core>
#include <stdexcept>

namespace rv::rl {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void dense(const DenseLayerView& l, const float* in, std::vector<float>& result) {
  result.resize(static_cast<std::size_t>(l.out));
  Eigen::Map<const RowMatrix> w(l.weight, l.out, l.in);
  Eigen::Map<const Eigen::VectorXf> b(l.bias, l.out);
  Eigen::Map<const Eigen::VectorXf> x(in, l.in);
  Eigen::Map<Eigen::VectorXf> out(result.data(), l.out);
  out.noalias() = w * x;
  out += b;
  if (l.relu) out = out.cwiseMax(0.0f);
}

}  // namespace

EigenMlp::EigenMlp(std::vector<DenseLayerView> layers) : layers_(std::move(layers)) {
  for (const DenseLayerView& l : layers_) activations_.emplace_back(static_cast<std::size_t>(l.out));
  extra_.resize(4);
}

std::span<const float> EigenMlp::forward(std::span<const float> input) {
  if (layers_.empty() || input.size() != static_cast<std::size_t>(layers_[0].in)) {
    throw std::invalid_argument("EigenMlp::forward: input of the wrong size");
  }
  const float* x = input.data();
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    dense(layers_[k], x, activations_[k]);
    x = activations_[k].data();
  }
  return layer_output(layers_.size() - 1);
}

std::span<const float> EigenMlp::layer_output(std::size_t k) const {
  return activations_[k];
}

std::span<const float> EigenMlp::apply(const DenseLayerView& layer, std::span<const float> input,
                                       std::size_t slot) {
  if (input.size() != static_cast<std::size_t>(layer.in)) {
    throw std::invalid_argument("EigenMlp::apply: input of the wrong size");
  }
  std::vector<float>& out = extra_.at(slot);
  dense(layer, input.data(), out);
  return out;
}

}  // namespace rv::rl
