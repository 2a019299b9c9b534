// Soft Actor-Critic. The update (Sac::train) reads top to bottom like the
// algorithm: temperature, critics, actor, targets.
#include "rl/sac.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "rl/targets.h"
#include "rl/torch_nets.h"

namespace rv::rl {

namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;

// The tanh-squashed Gaussian policy: a trunk, then heads for the mean and
// the log standard deviation of the pre-squash action.
struct ActorImpl : torch::nn::Module {
  ActorImpl(int obs, const std::vector<int>& hidden, int act) {
    int width = obs;
    for (std::size_t k = 0; k < hidden.size(); ++k) {
      trunk.push_back(register_module("fc" + std::to_string(k), torch::nn::Linear(width, hidden[k])));
      width = hidden[k];
    }
    mean = register_module("mean", torch::nn::Linear(width, act));
    log_std = register_module("log_std", torch::nn::Linear(width, act));
  }

  std::vector<torch::nn::Linear> trunk;
  torch::nn::Linear mean{nullptr}, log_std{nullptr};
};
TORCH_MODULE(Actor);

}  // namespace

struct Sac::Impl {
  SacConfig cfg;
  int obs_dim, act_dim;
  std::vector<double> scale, bias;  // squashed [-1, 1] -> environment units
  Actor actor;
  Mlp q1, q2, q1_target, q2_target;
  torch::Tensor log_alpha;
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt, alpha_opt;
  ReplayBuffer buffer;
  torch::Tensor obs, act, rew, next_obs, done, noise, next_noise;  // batch tensors, reused
  EigenMlp trunk;  // acting: the actor's trunk and heads, mapped without copying
  DenseLayerView mean_head{}, log_std_head{};
  std::vector<std::size_t> indices;

  Impl(std::size_t obs_n, std::vector<double> low, std::vector<double> high, SacConfig c)
      : cfg(std::move(c)), obs_dim(static_cast<int>(obs_n)), act_dim(static_cast<int>(low.size())),
        actor(obs_dim, cfg.hidden, act_dim), q1(obs_dim + act_dim, cfg.hidden, 1),
        q2(obs_dim + act_dim, cfg.hidden, 1), q1_target(obs_dim + act_dim, cfg.hidden, 1),
        q2_target(obs_dim + act_dim, cfg.hidden, 1),
        buffer(cfg.buffer_size, obs_n, low.size()) {
    for (std::size_t k = 0; k < low.size(); ++k) {
      scale.push_back((high[k] - low[k]) / 2.0);
      bias.push_back((high[k] + low[k]) / 2.0);
    }
    if (cfg.target_entropy == 0.0) cfg.target_entropy = -static_cast<double>(act_dim);
    copy_parameters(*q1, *q1_target);
    copy_parameters(*q2, *q2_target);
    log_alpha = torch::full({1}, std::log(cfg.initial_alpha), torch::requires_grad());
    auto adam = torch::optim::AdamOptions(cfg.learning_rate);
    actor_opt = std::make_unique<torch::optim::Adam>(actor->parameters(), adam);
    std::vector<torch::Tensor> critic_params = q1->parameters();
    for (const torch::Tensor& p : q2->parameters()) critic_params.push_back(p);
    critic_opt = std::make_unique<torch::optim::Adam>(critic_params, adam);
    alpha_opt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha}, adam);
    auto b = static_cast<int64_t>(cfg.batch_size);
    obs = torch::empty({b, obs_dim});
    next_obs = torch::empty({b, obs_dim});
    act = torch::empty({b, act_dim});
    rew = torch::empty({b, 1});
    done = torch::empty({b, 1});
    noise = torch::empty({b, act_dim});
    next_noise = torch::empty({b, act_dim});
    rebuild_views();
  }

  void rebuild_views() {
    std::vector<DenseLayerView> layers;
    for (const torch::nn::Linear& l : actor->trunk) layers.push_back(view_of(l, true));
    trunk = EigenMlp(std::move(layers));
    mean_head = view_of(actor->mean, false);
    log_std_head = view_of(actor->log_std, false);
  }

  // Squashed action and its log probability, from standard normal `eps`.
  std::pair<torch::Tensor, torch::Tensor> sample(const torch::Tensor& x, const torch::Tensor& eps) {
    torch::Tensor h = x;
    for (torch::nn::Linear& l : actor->trunk) h = torch::relu(l->forward(h));
    torch::Tensor mu = actor->mean->forward(h);
    torch::Tensor log_std = actor->log_std->forward(h).clamp(cfg.log_std_min, cfg.log_std_max);
    torch::Tensor u = mu + log_std.exp() * eps;
    torch::Tensor a = torch::tanh(u);
    torch::Tensor log_prob = (-0.5 * eps.pow(2) - log_std - kLogSqrt2Pi).sum(1, true) -
                             torch::log(1.0 - a.pow(2) + 1e-6).sum(1, true);
    return {a, log_prob};
  }

  torch::Tensor min_q(Mlp& a, Mlp& b, const torch::Tensor& x, const torch::Tensor& action) {
    torch::Tensor input = torch::cat({x, action}, 1);
    return torch::min(a->forward(input), b->forward(input));
  }

  void fill_noise(torch::Tensor& t, Rng& rng) {
    float* p = t.data_ptr<float>();
    for (int64_t k = 0; k < t.numel(); ++k) p[k] = static_cast<float>(rng.normal());
  }

  void sample_batch(Rng& rng) {
    indices.resize(cfg.batch_size);
    for (std::size_t& i : indices) i = rng.below(buffer.size());
    buffer.gather(indices, obs.data_ptr<float>(), act.data_ptr<float>(), rew.data_ptr<float>(),
                  next_obs.data_ptr<float>(), done.data_ptr<float>());
    fill_noise(noise, rng);
    fill_noise(next_noise, rng);
  }

  static void step(torch::optim::Adam& opt, const torch::Tensor& loss) {
    opt.zero_grad();
    loss.backward();
    opt.step();
  }

  // `actor`: false re-fits the critics alone (a warm start's new reward),
  // leaving the actor and the temperature as they are.
  SacStats update(Rng& rng, std::size_t count, bool actor = true) {
    sample_batch(rng);
    SacStats s;
    // 1. Temperature: move the policy's entropy towards the target.
    auto [a_pi, log_pi] = sample(obs, noise);
    torch::Tensor alpha = log_alpha.detach().exp();
    if (cfg.auto_alpha && actor) {
      torch::Tensor alpha_loss = -(log_alpha * (log_pi + cfg.target_entropy).detach()).mean();
      step(*alpha_opt, alpha_loss);
      s.alpha_loss = alpha_loss.item<double>();
    }
    // 2. Critics: regress both on the soft Bellman target of the clipped pair.
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      auto [a_next, log_next] = sample(next_obs, next_noise);
      torch::Tensor input_next = torch::cat({next_obs, a_next}, 1);
      target = sac_soft_target(rew, done, cfg.gamma, q1_target->forward(input_next),
                               q2_target->forward(input_next), alpha, log_next);
    }
    torch::Tensor input = torch::cat({obs, act}, 1);
    torch::Tensor q1_now = q1->forward(input), q2_now = q2->forward(input);
    torch::Tensor critic_loss = 0.5 * (torch::mse_loss(q1_now, target) + torch::mse_loss(q2_now, target));
    s.critic_loss = critic_loss.item<double>();
    check_finite(s.critic_loss, "SAC: the critic loss", count);
    step(*critic_opt, critic_loss);
    if (!actor) {
      polyak(*q1, *q1_target, cfg.tau);
      polyak(*q2, *q2_target, cfg.tau);
      s.alpha = alpha.item<double>();
      s.q_mean = q1_now.mean().item<double>();
      return s;
    }
    // 3. Actor: maximise the clipped value minus the entropy cost.
    torch::Tensor actor_loss = (alpha * log_pi - min_q(q1, q2, obs, a_pi)).mean();
    s.actor_loss = actor_loss.item<double>();
    check_finite(s.actor_loss, "SAC: the actor loss", count);
    step(*actor_opt, actor_loss);
    // 4. Targets follow the critics slowly.
    polyak(*q1, *q1_target, cfg.tau);
    polyak(*q2, *q2_target, cfg.tau);
    s.alpha = alpha.item<double>();
    s.q_mean = q1_now.mean().item<double>();
    s.entropy = -log_pi.mean().item<double>();
    return s;
  }
};

Sac::Sac(std::size_t obs_dim, std::vector<double> low, std::vector<double> high, SacConfig config,
         uint64_t seed) {
  if (low.size() != high.size() || low.empty()) throw std::invalid_argument("SAC needs Box action bounds");
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(obs_dim, std::move(low), std::move(high), std::move(config));
}

Sac::~Sac() = default;

std::size_t Sac::buffer_size() const { return impl_->buffer.size(); }

void Sac::act(std::span<const float> obs, std::span<double> action, bool deterministic, bool explore,
              Rng& rng) {
  Impl& m = *impl_;
  if (explore && m.buffer.size() < m.cfg.learning_starts) {
    for (int k = 0; k < m.act_dim; ++k) action[k] = m.bias[k] + m.scale[k] * rng.uniform(-1.0, 1.0);
    return;
  }
  std::span<const float> h = m.trunk.forward(obs);
  std::span<const float> mu = m.trunk.apply(m.mean_head, h, 0);
  std::span<const float> log_std = m.trunk.apply(m.log_std_head, h, 1);
  for (int k = 0; k < m.act_dim; ++k) {
    double u = mu[k];
    if (!deterministic) {
      double ls = std::clamp(static_cast<double>(log_std[k]), m.cfg.log_std_min, m.cfg.log_std_max);
      u += std::exp(ls) * rng.normal();
    }
    action[k] = m.bias[k] + m.scale[k] * std::tanh(u);
  }
}

void Sac::store(std::span<const float> obs, std::span<const double> action, float reward,
                std::span<const float> next_obs, bool terminated) {
  Impl& m = *impl_;
  float squashed[64];
  std::vector<float> big;
  float* a = squashed;
  if (action.size() > 64) {
    big.resize(action.size());
    a = big.data();
  }
  for (std::size_t k = 0; k < action.size(); ++k) {
    a[k] = static_cast<float>(std::clamp((action[k] - m.bias[k]) / m.scale[k], -1.0, 1.0));
  }
  m.buffer.add(obs, {a, action.size()}, reward, next_obs, terminated);
}

bool Sac::train(Rng& rng) {
  Impl& m = *impl_;
  if (m.buffer.size() < std::max<std::size_t>(m.cfg.learning_starts, m.cfg.batch_size)) return false;
  for (std::size_t k = 0; k < m.cfg.gradient_steps; ++k) stats_ = m.update(rng, ++updates_);
  return true;
}

void Sac::save_policy(const std::string& path) const { save_to_file(impl_->actor, path); }

std::size_t Sac::refit_critics(std::size_t updates, Rng& rng) {
  Impl& m = *impl_;
  if (m.buffer.size() < m.cfg.batch_size) return 0;
  for (std::size_t k = 0; k < updates; ++k) stats_ = m.update(rng, ++updates_, false);
  return updates;
}

void Sac::save_weights(const std::string& dir) const {
  const Impl& m = *impl_;
  std::filesystem::create_directories(dir);
  save_to_file(m.actor, dir + "/actor.pt");
  save_to_file(m.q1, dir + "/q1.pt");
  save_to_file(m.q2, dir + "/q2.pt");
  save_to_file(m.q1_target, dir + "/q1_target.pt");
  save_to_file(m.q2_target, dir + "/q2_target.pt");
  save_to_file(m.log_alpha, dir + "/log_alpha.pt");
}

void Sac::load_weights(const std::string& dir) {
  Impl& m = *impl_;
  torch::load(m.actor, dir + "/actor.pt");
  torch::load(m.q1, dir + "/q1.pt");
  torch::load(m.q2, dir + "/q2.pt");
  torch::load(m.q1_target, dir + "/q1_target.pt");
  torch::load(m.q2_target, dir + "/q2_target.pt");
  torch::Tensor alpha;
  torch::load(alpha, dir + "/log_alpha.pt");
  {
    torch::NoGradGuard no_grad;
    m.log_alpha.copy_(alpha);
  }
  m.rebuild_views();
}

void Sac::save_checkpoint(const std::string& dir) const {
  const Impl& m = *impl_;
  save_weights(dir);
  save_to_file(*m.actor_opt, dir + "/actor_opt.pt");
  save_to_file(*m.critic_opt, dir + "/critic_opt.pt");
  save_to_file(*m.alpha_opt, dir + "/alpha_opt.pt");
  m.buffer.save(dir + "/replay.bin");
}

void Sac::load_checkpoint(const std::string& dir) {
  Impl& m = *impl_;
  load_weights(dir);
  torch::load(*m.actor_opt, dir + "/actor_opt.pt");
  torch::load(*m.critic_opt, dir + "/critic_opt.pt");
  torch::load(*m.alpha_opt, dir + "/alpha_opt.pt");
  m.buffer.load(dir + "/replay.bin");
}

void set_torch_threads(int threads) {
  torch::set_num_threads(std::max(1, threads));
}

double measure_matmul_gflops() {
  torch::NoGradGuard no_grad;
  torch::Tensor a = torch::ones({256, 393}), b = torch::ones({393, 256});
  torch::Tensor c = torch::mm(a, b);  // warm up
  auto t0 = std::chrono::steady_clock::now();
  const int reps = 20;
  for (int k = 0; k < reps; ++k) c = torch::mm(a, b);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 2.0 * 256 * 393 * 256 * reps / s / 1e9;
}

}  // namespace rv::rl
