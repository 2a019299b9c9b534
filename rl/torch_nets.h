// The LibTorch building blocks shared by rl/sac.cpp and rl/dqn.cpp (the only
// files that include this header: LibTorch headers cost ~30 s of compile
// time per translation unit).
#pragma once

#include <torch/torch.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "rl/eigen_mlp.h"

namespace rv::rl {

// Linear layers with ReLU between them (none after the last).
struct MlpImpl : torch::nn::Module {
  MlpImpl(int in, const std::vector<int>& hidden, int out) {
    int width = in;
    for (std::size_t k = 0; k < hidden.size(); ++k) {
      layers.push_back(register_module("fc" + std::to_string(k), torch::nn::Linear(width, hidden[k])));
      width = hidden[k];
    }
    layers.push_back(register_module("out", torch::nn::Linear(width, out)));
  }

  torch::Tensor forward(torch::Tensor x) {
    for (std::size_t k = 0; k + 1 < layers.size(); ++k) x = torch::relu(layers[k]->forward(x));
    return layers.back()->forward(x);
  }

  std::vector<torch::nn::Linear> layers;
};
TORCH_MODULE(Mlp);

// An Eigen view of a Linear layer's parameters (no copy).
inline DenseLayerView view_of(const torch::nn::Linear& l, bool relu) {
  return {l->weight.data_ptr<float>(), l->bias.data_ptr<float>(),
          static_cast<int>(l->weight.size(1)), static_cast<int>(l->weight.size(0)), relu};
}

// target <- tau * source + (1 - tau) * target, parameter by parameter.
inline void polyak(torch::nn::Module& source, torch::nn::Module& target, double tau) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> s = source.parameters(), t = target.parameters();
  for (std::size_t k = 0; k < s.size(); ++k) t[k].lerp_(s[k], tau);  // t + tau (s - t), one kernel
}

// target <- source, parameter by parameter (targets start equal).
inline void copy_parameters(torch::nn::Module& source, torch::nn::Module& target) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> s = source.parameters(), t = target.parameters();
  for (std::size_t k = 0; k < s.size(); ++k) t[k].copy_(s[k]);
}

// torch::save into a file, with write errors as exceptions. LibTorch's own
// file writer finishes the archive in a destructor and aborts the process
// when the disk is full; serialising into memory first and writing the
// bytes here turns that into an error the trainer reports.
template <class T>
void save_to_file(const T& value, const std::string& path) {
  std::ostringstream buffer;
  torch::save(value, buffer);
  const std::string bytes = buffer.str();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

inline void check_finite(double loss, const char* what, std::size_t update) {
  if (!std::isfinite(loss)) {
    throw std::runtime_error(std::string(what) + " is " + std::to_string(loss) + " at update " +
                             std::to_string(update) +
                             " (the reward or the networks diverged; the run's state is kept)");
  }
}

}  // namespace rv::rl
