// Clipped double DQN with a dueling head and prioritized replay. The update
// (Impl::update) reads top to bottom: sample by priority, bootstrap target,
// weighted regression of both networks, new priorities, targets.
#include "rl/dqn.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "rl/dueling_net.h"
#include "rl/prioritized_replay.h"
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

  torch::nn::Linear trunk{nullptr}, value1{nullptr}, value2{nullptr}, adv1{nullptr}, adv2{nullptr};
};
TORCH_MODULE(Dueling);

// Raw pointers to a module's ten parameter arrays (registration order).
DuelingParams params_of(torch::nn::Module& net) {
  DuelingParams p{};
  std::vector<torch::Tensor> t = net.parameters();
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = t[k].data_ptr<float>();
  return p;
}

// Adam's moments for one network, as tensors shaped like its parameters
// (so a checkpoint is one torch::save file), and the step count.
struct AdamMoments {
  std::vector<torch::Tensor> m, v;
  long step = 0;

  explicit AdamMoments(torch::nn::Module& net) {
    for (const torch::Tensor& p : net.parameters()) {
      m.push_back(torch::zeros_like(p).detach());
      v.push_back(torch::zeros_like(p).detach());
    }
  }
  std::vector<torch::Tensor> to_tensors() const {
    std::vector<torch::Tensor> all = m;
    all.insert(all.end(), v.begin(), v.end());
    all.push_back(torch::tensor({static_cast<int64_t>(step)}));
    return all;
  }
  void from_tensors(const std::vector<torch::Tensor>& all) {
    if (all.size() != 2 * m.size() + 1) throw std::runtime_error("DQN checkpoint: optimiser state of the wrong shape");
    for (std::size_t k = 0; k < m.size(); ++k) {
      m[k].copy_(all[k]);
      v[k].copy_(all[m.size() + k]);
    }
    step = static_cast<long>(all.back().item<int64_t>());
  }
  void apply(const DuelingParams& p, const DuelingGrads& g, const AdamConfig& cfg) {
    ++step;
    for (std::size_t k = 0; k < g.size(); ++k) {
      std::size_t n = g[k].size();
      adam_step({p[k], n}, g[k], {m[k].data_ptr<float>(), n}, {v[k].data_ptr<float>(), n}, step, cfg);
    }
  }
};

void polyak(const DuelingParams& source, const DuelingParams& target, const DuelingShape& shape, float tau) {
  std::array<int, 10> n = shape.sizes();
  for (std::size_t k = 0; k < n.size(); ++k) {
    polyak_arrays({source[k], static_cast<std::size_t>(n[k])}, {target[k], static_cast<std::size_t>(n[k])}, tau);
  }
}

}  // namespace

struct Dqn::Impl {
  DqnConfig cfg;
  DuelingShape shape;
  Dueling a, b, a_target, b_target;  // the parameters' owners (torch::save)
  DuelingParams pa{}, pb{}, pa_target{}, pb_target{};
  AdamMoments a_adam, b_adam;
  AdamConfig adam;
  PrioritizedReplay replay;
  // One minibatch and the passes over it (allocated once).
  AlignedFloats obs, next_obs;
  std::vector<float> act, rew, done;
  std::vector<int> greedy, taken;  // A's greedy action at s'; the stored action
  std::vector<float> y, dq_a, dq_b, td_a, td_b;
  DuelingBatch next_pass, a_pass, b_pass;
  DuelingGrads grads;
  EigenMlp trunk;  // acting through network A, mapped without copying
  DenseLayerView value1{}, value2{}, adv1{}, adv2{};
  std::vector<float> q_out;  // acting: network A's Q-values, reused

  Impl(std::size_t obs_n, std::size_t n_actions, DqnConfig c)
      : cfg(std::move(c)),
        shape{static_cast<int>(obs_n), static_cast<int>(n_actions), cfg.trunk, cfg.stream},
        a(shape.obs, shape.actions, cfg.trunk, cfg.stream), b(shape.obs, shape.actions, cfg.trunk, cfg.stream),
        a_target(shape.obs, shape.actions, cfg.trunk, cfg.stream),
        b_target(shape.obs, shape.actions, cfg.trunk, cfg.stream), a_adam(*a), b_adam(*b),
        replay(cfg.buffer_size, obs_n, 1, cfg.per_alpha), next_pass(shape, static_cast<int>(cfg.batch_size)),
        a_pass(shape, static_cast<int>(cfg.batch_size)), b_pass(shape, static_cast<int>(cfg.batch_size)),
        grads(make_grads(shape)) {
    copy_parameters(*a, *a_target);
    copy_parameters(*b, *b_target);
    adam.lr = static_cast<float>(cfg.learning_rate);
    std::size_t n = cfg.batch_size;
    obs.resize(n * obs_n);
    next_obs.resize(n * obs_n);
    for (auto* v : {&act, &rew, &done, &y, &dq_a, &dq_b, &td_a, &td_b}) v->resize(n);
    greedy.resize(n);
    taken.resize(n);
    q_out.resize(n_actions);
    rebuild_views();
  }

  // After construction and after a checkpoint replaced the tensors.
  void rebuild_views() {
    pa = params_of(*a);
    pb = params_of(*b);
    pa_target = params_of(*a_target);
    pb_target = params_of(*b_target);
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

  // Clipped double Q target into `y`: A's greedy action at s', valued by the
  // smaller of the two targets.
  void bootstrap_targets(std::size_t n) {
    const auto k = static_cast<std::size_t>(shape.actions);
    std::span<const float> qa = next_pass.forward(pa, next_obs.data(), static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i) greedy[i] = greedy_action(qa.subspan(i * k, k));
    std::span<const float> qt = next_pass.forward(pa_target, next_obs.data(), static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i) y[i] = qt[i * k + static_cast<std::size_t>(greedy[i])];
    qt = next_pass.forward(pb_target, next_obs.data(), static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i) {
      float qb = qt[i * k + static_cast<std::size_t>(greedy[i])];
      y[i] = clipped_double_q(rew[i], done[i], static_cast<float>(cfg.gamma), y[i], qb);
    }
  }

  // Q(s, a) of one network on the batch, its TD errors against `y`, the
  // weighted Huber loss's gradient by Q into `dq`; returns the loss.
  double regress(DuelingBatch& pass, const DuelingParams& p, const std::vector<float>& w,
                 std::vector<float>& dq, std::vector<float>& td_out, double& q_sum) {
    const std::size_t n = w.size();
    const auto k = static_cast<std::size_t>(shape.actions);
    const auto delta = static_cast<float>(cfg.huber_delta);
    std::span<const float> q_all = pass.forward(p, obs.data(), static_cast<int>(n));
    double loss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      taken[i] = static_cast<int>(act[i]);
      float q_taken = q_all[i * k + static_cast<std::size_t>(taken[i])];
      float e = q_taken - y[i];
      q_sum += q_taken;
      td_out[i] = e;
      loss += w[i] * huber(e, delta);
      dq[i] = w[i] * huber_derivative(e, delta) / static_cast<float>(n);
    }
    return loss / static_cast<double>(n);
  }

  DqnStats update(double beta, Rng& rng, std::size_t count);
};

// 1. sample by priority; 2. clipped double Q target; 3. both networks
// regress on it, weighted by importance; 4. new priorities, the larger TD
// error of the two; 5. targets follow slowly.
DqnStats Dqn::Impl::update(double beta, Rng& rng, std::size_t count) {
  PrioritizedSample s = replay.sample(cfg.batch_size, beta, rng);
  replay.buffer().gather(s.indices, obs.data(), act.data(), rew.data(), next_obs.data(), done.data());
  const int n = static_cast<int>(s.indices.size());
  bootstrap_targets(s.indices.size());
  double q_sum = 0, ignored = 0;
  DqnStats st;
  st.loss = regress(a_pass, pa, s.weights, dq_a, td_a, q_sum);
  st.loss += regress(b_pass, pb, s.weights, dq_b, td_b, ignored);
  check_finite(st.loss, "DQN: the loss", count);
  a_pass.backward(pa, dq_a, taken, grads);
  a_adam.apply(pa, grads, adam);
  b_pass.backward(pb, dq_b, taken, grads);
  b_adam.apply(pb, grads, adam);
  double td_sum = 0;
  for (std::size_t i = 0; i < td_a.size(); ++i) {
    td_a[i] = std::max(std::abs(td_a[i]), std::abs(td_b[i]));
    td_sum += td_a[i];
  }
  replay.update(s.indices, td_a);
  polyak(pa, pa_target, shape, static_cast<float>(cfg.tau));
  polyak(pb, pb_target, shape, static_cast<float>(cfg.tau));
  st.q_mean = q_sum / n;
  st.td_mean = td_sum / n;
  st.beta = beta;
  return st;
}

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
  if (!deterministic && rng.uniform() < epsilon_) return static_cast<int>(rng.below(impl_->shape.actions));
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

std::size_t Dqn::refit(std::size_t updates, Rng& rng) {
  Impl& m = *impl_;
  if (buffer_size() < m.cfg.batch_size) return 0;
  for (std::size_t k = 0; k < updates; ++k) stats_ = m.update(m.cfg.per_beta_start, rng, ++updates_);
  stats_.epsilon = epsilon_;
  return updates;
}

void Dqn::inherit(std::size_t transitions) {
  if (transitions > 0) steps_ = std::max(steps_, impl_->cfg.learning_starts);
}

void Dqn::save_weights(const std::string& dir) const {
  const Impl& m = *impl_;
  std::filesystem::create_directories(dir);
  save_to_file(m.a, dir + "/a.pt");
  save_to_file(m.b, dir + "/b.pt");
  save_to_file(m.a_target, dir + "/a_target.pt");
  save_to_file(m.b_target, dir + "/b_target.pt");
}

void Dqn::load_weights(const std::string& dir) {
  Impl& m = *impl_;
  torch::load(m.a, dir + "/a.pt");
  torch::load(m.b, dir + "/b.pt");
  torch::load(m.a_target, dir + "/a_target.pt");
  torch::load(m.b_target, dir + "/b_target.pt");
  m.rebuild_views();
}

void Dqn::save_checkpoint(const std::string& dir) const {
  const Impl& m = *impl_;
  save_weights(dir);
  save_to_file(m.a_adam.to_tensors(), dir + "/a_opt.pt");
  save_to_file(m.b_adam.to_tensors(), dir + "/b_opt.pt");
  m.replay.save(dir + "/replay");
}

void Dqn::load_checkpoint(const std::string& dir) {
  Impl& m = *impl_;
  load_weights(dir);
  std::vector<torch::Tensor> a_state, b_state;  // torch::load appends to a vector
  torch::load(a_state, dir + "/a_opt.pt");
  m.a_adam.from_tensors(a_state);
  torch::load(b_state, dir + "/b_opt.pt");
  m.b_adam.from_tensors(b_state);
  m.replay.load(dir + "/replay");
}

}  // namespace rv::rl
