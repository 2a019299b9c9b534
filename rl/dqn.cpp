// Clipped double DQN with a dueling head and prioritized replay. The update
// (Impl::update) reads top to bottom: sample by priority, bootstrap target,
// weighted regression of both networks, new priorities, targets.
#include "rl/dqn.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "rl/prioritized_replay.h"
#include "rl/targets.h"
#include "rl/torch_nets.h"

namespace rv::rl {

namespace {

// Q = V + A - mean(A) over a shared trunk.
struct DuelingImpl : torch::nn::Module {
  DuelingImpl(int obs, int actions, int trunk_width, int stream) {
    trunk = register_module("trunk", torch::nn::Linear(obs, trunk_width));
    value1 = register_module("value1", torch::nn::Linear(trunk_width, stream));
    value2 = register_module("value2", torch::nn::Linear(stream, 1));
    adv1 = register_module("adv1", torch::nn::Linear(trunk_width, stream));
    adv2 = register_module("adv2", torch::nn::Linear(stream, actions));
  }

  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor h = torch::relu(trunk->forward(x));
    torch::Tensor v = value2->forward(torch::relu(value1->forward(h)));
    torch::Tensor a = adv2->forward(torch::relu(adv1->forward(h)));
    return dueling(v, a);
  }

  torch::nn::Linear trunk{nullptr}, value1{nullptr}, value2{nullptr}, adv1{nullptr}, adv2{nullptr};
};
TORCH_MODULE(Dueling);

}  // namespace

struct Dqn::Impl {
  DqnConfig cfg;
  int obs_dim, actions;
  Dueling a, b, a_target, b_target;
  std::unique_ptr<torch::optim::Adam> a_opt, b_opt;
  PrioritizedReplay replay;
  torch::Tensor obs, act, rew, next_obs, done, weights;
  EigenMlp trunk;  // acting through network A, mapped without copying
  DenseLayerView value1{}, value2{}, adv1{}, adv2{};
  std::vector<float> td;
  std::vector<float> q_out;  // acting: network A's Q-values, reused

  Impl(std::size_t obs_n, std::size_t n_actions, DqnConfig c)
      : cfg(std::move(c)), obs_dim(static_cast<int>(obs_n)), actions(static_cast<int>(n_actions)),
        a(obs_dim, actions, cfg.trunk, cfg.stream), b(obs_dim, actions, cfg.trunk, cfg.stream),
        a_target(obs_dim, actions, cfg.trunk, cfg.stream), b_target(obs_dim, actions, cfg.trunk, cfg.stream),
        replay(cfg.buffer_size, obs_n, 1, cfg.per_alpha) {
    copy_parameters(*a, *a_target);
    copy_parameters(*b, *b_target);
    a_opt = std::make_unique<torch::optim::Adam>(a->parameters(), torch::optim::AdamOptions(cfg.learning_rate));
    b_opt = std::make_unique<torch::optim::Adam>(b->parameters(), torch::optim::AdamOptions(cfg.learning_rate));
    auto n = static_cast<int64_t>(cfg.batch_size);
    obs = torch::empty({n, obs_dim});
    next_obs = torch::empty({n, obs_dim});
    act = torch::empty({n, 1});
    rew = torch::empty({n, 1});
    done = torch::empty({n, 1});
    weights = torch::empty({n, 1});
    q_out.resize(static_cast<std::size_t>(actions));
    rebuild_views();
  }

  void rebuild_views() {
    trunk = EigenMlp({view_of(a->trunk, true)});
    value1 = view_of(a->value1, true);
    value2 = view_of(a->value2, false);
    adv1 = view_of(a->adv1, true);
    adv2 = view_of(a->adv2, false);
  }

  // Q-values of network A for one observation, with Eigen (valid until the
  // next call; no allocation).
  std::span<const float> q(std::span<const float> x) {
    std::span<const float> h = trunk.forward(x);
    float v = trunk.apply(value2, trunk.apply(value1, h, 0), 1)[0];
    std::span<const float> adv = trunk.apply(adv2, trunk.apply(adv1, h, 2), 3);
    float mean = 0;
    for (float z : adv) mean += z;
    mean /= static_cast<float>(adv.size());
    for (std::size_t k = 0; k < adv.size(); ++k) q_out[k] = v + adv[k] - mean;
    return q_out;
  }

  static void step(torch::optim::Adam& opt, const torch::Tensor& loss) {
    opt.zero_grad();
    loss.backward();
    opt.step();
  }

  DqnStats update(double beta, Rng& rng, std::size_t count) {
    // 1. Sample by priority.
    PrioritizedSample s = replay.sample(cfg.batch_size, beta, rng);
    replay.buffer().gather(s.indices, obs.data_ptr<float>(), act.data_ptr<float>(),
                           rew.data_ptr<float>(), next_obs.data_ptr<float>(), done.data_ptr<float>());
    std::copy(s.weights.begin(), s.weights.end(), weights.data_ptr<float>());
    torch::Tensor index = act.to(torch::kLong);
    // 2. Clipped double Q target: A's greedy action, valued by the smaller
    // target. A sees s and s' in one batch (half the dispatch overhead); only
    // its s half carries gradients.
    int64_t n = obs.size(0);
    torch::Tensor qa_both = a->forward(torch::cat({obs, next_obs}, 0));
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      y = clipped_double_q_target(rew, done, cfg.gamma, qa_both.slice(0, n).detach(),
                                  a_target->forward(next_obs), b_target->forward(next_obs));
    }
    // 3. Both networks regress on it, weighted by importance.
    torch::Tensor qa_now = qa_both.slice(0, 0, n).gather(1, index);
    torch::Tensor qb_now = b->forward(obs).gather(1, index);
    torch::Tensor td_a = qa_now - y, td_b = qb_now - y;
    torch::Tensor loss_a = (weights * huber(td_a, cfg.huber_delta)).mean();
    torch::Tensor loss_b = (weights * huber(td_b, cfg.huber_delta)).mean();
    DqnStats st;
    st.loss = loss_a.item<double>() + loss_b.item<double>();
    check_finite(st.loss, "DQN: the loss", count);
    step(*a_opt, loss_a);
    step(*b_opt, loss_b);
    // 4. New priorities: the larger TD error of the two networks.
    torch::Tensor err = torch::max(td_a.detach().abs(), td_b.detach().abs()).flatten().contiguous();
    td.assign(err.data_ptr<float>(), err.data_ptr<float>() + err.numel());
    replay.update(s.indices, td);
    // 5. Targets follow slowly.
    polyak(*a, *a_target, cfg.tau);
    polyak(*b, *b_target, cfg.tau);
    st.q_mean = qa_now.mean().item<double>();
    st.td_mean = err.mean().item<double>();
    st.beta = beta;
    return st;
  }
};

Dqn::Dqn(std::size_t obs_dim, std::size_t actions, DqnConfig config, uint64_t seed)
    : epsilon_(config.epsilon_start) {
  if (actions < 2) throw std::invalid_argument("DQN needs a Discrete action space of 2 or more actions");
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(obs_dim, actions, std::move(config));
}

Dqn::~Dqn() = default;

std::size_t Dqn::buffer_size() const { return impl_->replay.buffer().size(); }

std::vector<float> Dqn::q_values(std::span<const float> obs) {
  std::span<const float> q = impl_->q(obs);
  return {q.begin(), q.end()};
}

int Dqn::act(std::span<const float> obs, bool deterministic, Rng& rng) {
  if (!deterministic && rng.uniform() < epsilon_) return static_cast<int>(rng.below(impl_->actions));
  std::span<const float> q = impl_->q(obs);
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

void Dqn::store(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
                bool terminated) {
  float a = static_cast<float>(action);
  impl_->replay.add(obs, {&a, 1}, reward, next_obs, terminated);
}

bool Dqn::train(double progress, Rng& rng) {
  Impl& m = *impl_;
  ++steps_;
  epsilon_ = std::max(m.cfg.epsilon_min, epsilon_ * (1.0 - m.cfg.epsilon_decay));
  if (steps_ < m.cfg.learning_starts || buffer_size() < m.cfg.batch_size ||
      steps_ % m.cfg.train_every != 0) {
    return false;
  }
  double beta = m.cfg.per_beta_start + (1.0 - m.cfg.per_beta_start) * std::clamp(progress, 0.0, 1.0);
  stats_ = m.update(beta, rng, ++updates_);
  stats_.epsilon = epsilon_;
  return true;
}

void Dqn::save_policy(const std::string& path) const { save_to_file(impl_->a, path); }

void Dqn::save_checkpoint(const std::string& dir) const {
  const Impl& m = *impl_;
  std::filesystem::create_directories(dir);
  save_to_file(m.a, dir + "/a.pt");
  save_to_file(m.b, dir + "/b.pt");
  save_to_file(m.a_target, dir + "/a_target.pt");
  save_to_file(m.b_target, dir + "/b_target.pt");
  save_to_file(*m.a_opt, dir + "/a_opt.pt");
  save_to_file(*m.b_opt, dir + "/b_opt.pt");
  m.replay.save(dir + "/replay");
}

void Dqn::load_checkpoint(const std::string& dir) {
  Impl& m = *impl_;
  torch::load(m.a, dir + "/a.pt");
  torch::load(m.b, dir + "/b.pt");
  torch::load(m.a_target, dir + "/a_target.pt");
  torch::load(m.b_target, dir + "/b_target.pt");
  torch::load(*m.a_opt, dir + "/a_opt.pt");
  torch::load(*m.b_opt, dir + "/b_opt.pt");
  m.replay.load(dir + "/replay");
  m.rebuild_views();
}

}  // namespace rv::rl
