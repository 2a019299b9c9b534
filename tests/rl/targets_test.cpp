// Targets and networks against hand-computed values: SAC's soft target,
// DQN's clipped double Q and Huber loss (rl/dueling_net.h), dueling,
// Polyak averaging, and the Eigen acting
// path equal to LibTorch's forward pass.
#include <doctest/doctest.h>

#include "rl/dueling_net.h"
#include "rl/targets.h"
#include "rl/torch_nets.h"

// LibTorch's logging headers define their own CHECK; use doctest's.
#undef CHECK
#define CHECK DOCTEST_CHECK

namespace rv::rl {
namespace {

torch::Tensor col(std::vector<float> v) {
  return torch::tensor(v).reshape({static_cast<int64_t>(v.size()), 1});
}

TEST_CASE("SAC soft target: r + gamma (1 - d) (min(Q1', Q2') - alpha log pi)") {
  torch::Tensor t = sac_soft_target(col({1.0f, 2.0f}), col({0.0f, 1.0f}), 0.9, col({3.0f, 5.0f}),
                                    col({4.0f, 1.0f}), torch::tensor({0.5f}), col({-2.0f, 7.0f}));
  // row 0: 1 + 0.9 * (min(3, 4) - 0.5 * -2) = 1 + 0.9 * 4 = 4.6; row 1 is terminal: 2
  CHECK(t[0][0].item<float>() == doctest::Approx(4.6));
  CHECK(t[1][0].item<float>() == doctest::Approx(2.0));
}

TEST_CASE("clipped double Q target uses the online greedy action and the smaller target") {
  std::vector<float> online0 = {1.0f, 5.0f, 2.0f}, online1 = {9.0f, 0.0f, 0.0f};
  std::vector<float> qa0 = {10.0f, 3.0f, 20.0f}, qa1 = {1.0f, 50.0f, 50.0f};
  std::vector<float> qb0 = {10.0f, 4.0f, 20.0f}, qb1 = {-2.0f, 50.0f, 50.0f};
  int g0 = greedy_action(online0), g1 = greedy_action(online1);
  CHECK(g0 == 1);
  CHECK(g1 == 0);
  CHECK(greedy_action(std::vector<float>{2.0f, 2.0f}) == 0);  // the first of equals
  // row 0: greedy 1 -> min(3, 4) = 3 -> 1 + 0.99 * 3; row 1: greedy 0 -> min(1, -2) = -2
  CHECK(clipped_double_q(1.0f, 0.0f, 0.99f, qa0[g0], qb0[g0]) == doctest::Approx(1.0 + 0.99 * 3.0));
  CHECK(clipped_double_q(0.5f, 0.0f, 0.99f, qa1[g1], qb1[g1]) == doctest::Approx(0.5 - 0.99 * 2.0));
  CHECK(clipped_double_q(0.5f, 1.0f, 0.99f, qa1[g1], qb1[g1]) == doctest::Approx(0.5));  // terminal
}

TEST_CASE("Huber, dueling, Polyak") {
  CHECK(huber(0.5f, 1.0f) == doctest::Approx(0.125));
  CHECK(huber(-2.0f, 1.0f) == doctest::Approx(1.5));
  CHECK(huber(3.0f, 1.0f) == doctest::Approx(2.5));
  CHECK(huber_derivative(0.5f, 1.0f) == doctest::Approx(0.5));
  CHECK(huber_derivative(-2.0f, 1.0f) == doctest::Approx(-1.0));
  CHECK(huber_derivative(3.0f, 1.0f) == doctest::Approx(1.0));
  torch::Tensor q = dueling(torch::tensor({{1.0f}}), torch::tensor({{1.0f, 2.0f, 6.0f}}));
  CHECK(q[0][0].item<float>() == doctest::Approx(-1.0));  // 1 + 1 - mean(1, 2, 6)
  CHECK(q[0][2].item<float>() == doctest::Approx(4.0));
  torch::manual_seed(0);
  Mlp src(2, std::vector<int>{3}, 1), dst(2, std::vector<int>{3}, 1);
  copy_parameters(*src, *dst);
  torch::NoGradGuard no_grad;
  src->layers[0]->weight.add_(1.0);
  float before = dst->layers[0]->weight[0][0].item<float>();
  polyak(*src, *dst, 0.25);
  CHECK(dst->layers[0]->weight[0][0].item<float>() == doctest::Approx(before + 0.25));
}

TEST_CASE("the Eigen acting path computes LibTorch's forward pass") {
  torch::manual_seed(3);
  Mlp net(7, std::vector<int>{16, 8}, 4);
  std::vector<DenseLayerView> layers;
  for (std::size_t k = 0; k < net->layers.size(); ++k) {
    layers.push_back(view_of(net->layers[k], k + 1 < net->layers.size()));
  }
  EigenMlp fast(layers);
  torch::NoGradGuard no_grad;
  for (int trial = 0; trial < 20; ++trial) {
    torch::Tensor x = torch::randn({1, 7});
    torch::Tensor want = net->forward(x);
    std::vector<float> in(x.data_ptr<float>(), x.data_ptr<float>() + 7);
    std::span<const float> got = fast.forward(in);
    for (int k = 0; k < 4; ++k) CHECK(got[k] == doctest::Approx(want[0][k].item<float>()).epsilon(1e-5));
  }
  // The view follows in-place updates of the parameters (no copy to refresh).
  net->layers[2]->bias.add_(10.0);
  std::vector<float> zero(7, 0.0f);
  float a = fast.forward(zero)[0];
  float b = net->forward(torch::zeros({1, 7}))[0][0].item<float>();
  CHECK(a == doctest::Approx(b));
}

}  // namespace
}  // namespace rv::rl
