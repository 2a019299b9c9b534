// The hand-written DQN update path (rl/dueling_net.h) against LibTorch:
// the dueling network's forward pass and its parameter gradients against
// autograd, Adam against torch::optim::Adam, Polyak against lerp.
#include <doctest/doctest.h>

#include "rl/dueling_net.h"
#include "rl/targets.h"

// LibTorch's logging headers define their own CHECK; use doctest's.
#undef CHECK
#define CHECK DOCTEST_CHECK

namespace rv::rl {
namespace {

// The same architecture as rl/dqn.cpp's module, built from plain layers.
struct Reference {
  torch::nn::Linear trunk, value1, value2, adv1, adv2;
  explicit Reference(const DuelingShape& s)
      : trunk(s.obs, s.trunk), value1(s.trunk, s.stream), value2(s.stream, 1), adv1(s.trunk, s.stream),
        adv2(s.stream, s.actions) {}
  std::vector<torch::Tensor> parameters() {
    return {trunk->weight, trunk->bias, value1->weight, value1->bias, value2->weight,
            value2->bias,  adv1->weight, adv1->bias,     adv2->weight,   adv2->bias};
  }
  DuelingParams pointers() {
    DuelingParams p{};
    std::vector<torch::Tensor> t = parameters();
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = t[k].data_ptr<float>();
    return p;
  }
  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor h = torch::relu(trunk->forward(x));
    return dueling(value2->forward(torch::relu(value1->forward(h))),
                   adv2->forward(torch::relu(adv1->forward(h))));
  }
};

void check_close(const float* got, const torch::Tensor& want, double tolerance) {
  torch::Tensor w = want.contiguous().flatten();
  double scale = w.abs().max().item<double>() + 1e-12;
  for (int64_t k = 0; k < w.numel(); ++k) {
    CHECK(std::abs(got[k] - w[k].item<float>()) <= tolerance * scale);
  }
}

TEST_CASE("dueling network: forward pass and gradients equal LibTorch's autograd") {
  torch::manual_seed(11);
  DuelingShape shape{7, 5, 16, 8};
  Reference net(shape);
  const int n = 6;
  torch::Tensor x = torch::randn({n, shape.obs});
  std::vector<int> action = {0, 4, 2, 2, 1, 3};
  std::vector<float> dq = {0.5f, -1.0f, 0.25f, 2.0f, -0.75f, 1.5f};
  // Reference: d/dtheta of sum_i dq_i Q(x_i, a_i).
  torch::Tensor q = net.forward(x);
  torch::Tensor index = torch::tensor(std::vector<int64_t>(action.begin(), action.end())).reshape({n, 1});
  (q.gather(1, index).flatten() * torch::tensor(dq)).sum().backward();

  DuelingBatch pass(shape, 8);
  std::span<const float> got_q = pass.forward(net.pointers(), x.data_ptr<float>(), n);
  check_close(got_q.data(), q.detach(), 1e-5);
  DuelingGrads grads = make_grads(shape);
  pass.backward(net.pointers(), dq, action, grads);
  std::vector<torch::Tensor> params = net.parameters();
  for (std::size_t k = 0; k < params.size(); ++k) {
    CAPTURE(k);
    REQUIRE(grads[k].size() == static_cast<std::size_t>(params[k].numel()));
    check_close(grads[k].data(), params[k].grad(), 1e-5);
  }
}

TEST_CASE("dueling network: a ReLU unit that is off passes no gradient") {
  DuelingShape shape{2, 3, 2, 2};
  Reference net(shape);
  {
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : net.parameters()) p.fill_(0.5);
    net.trunk->bias.fill_(-100.0);  // the trunk is off for small inputs
  }
  std::vector<float> x = {1.0f, -1.0f};
  DuelingBatch pass(shape, 1);
  pass.forward(net.pointers(), x.data(), 1);
  DuelingGrads grads = make_grads(shape);
  std::vector<float> dq = {1.0f};
  std::vector<int> action = {1};
  pass.backward(net.pointers(), dq, action, grads);
  for (float g : grads[0]) CHECK(g == 0.0f);  // trunk weights
  CHECK(grads[5][0] == 1.0f);                 // value bias: dV = dq
}

TEST_CASE("Adam over flat arrays takes torch::optim::Adam's steps") {
  torch::manual_seed(5);
  torch::Tensor p = torch::randn({37}).requires_grad_(true);
  std::vector<float> mine(p.data_ptr<float>(), p.data_ptr<float>() + 37), m(37, 0.0f), v(37, 0.0f);
  torch::optim::Adam opt({p}, torch::optim::AdamOptions(1e-2));
  AdamConfig cfg;
  cfg.lr = 1e-2f;
  for (long step = 1; step <= 5; ++step) {
    torch::Tensor g = torch::randn({37});
    p.mutable_grad() = g.clone();
    opt.step();
    adam_step(mine, {g.data_ptr<float>(), 37}, m, v, step, cfg);
    check_close(mine.data(), p.detach(), 1e-6);
  }
}

TEST_CASE("Polyak over flat arrays: t + tau (s - t)") {
  std::vector<float> s = {1.0f, 2.0f, -4.0f}, t = {0.0f, 2.0f, 4.0f};
  polyak_arrays(s, t, 0.25f);
  CHECK(t[0] == doctest::Approx(0.25));
  CHECK(t[1] == doctest::Approx(2.0));
  CHECK(t[2] == doctest::Approx(2.0));
}

}  // namespace
}  // namespace rv::rl
