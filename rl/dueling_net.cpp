#include "rl/dueling_net.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rv::rl {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMap = Eigen::Map<const RowMatrix>;
using Map = Eigen::Map<RowMatrix>;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;

// Slots of a layer's weight and bias in DuelingParams.
enum Layer { trunk = 0, value1 = 2, value2 = 4, adv1 = 6, adv2 = 8 };

// out = in W^T + b (optionally ReLU), W being [out x in] row-major.
template <class In, class Out>
void dense(const DuelingParams& w, Layer l, int in, int out, const In& x, Out&& y, bool relu) {
  ConstMap weight(w[l], out, in);
  Eigen::Map<const RowVector> bias(w[l + 1], out);
  y.noalias() = x * weight.transpose();
  y.rowwise() += bias;
  if (relu) y = y.cwiseMax(0.0f);
}

// Weight and bias gradients of a layer from the gradient at its output.
template <class Dy, class X>
void layer_grads(Layer l, int in, int out, const Dy& dy, const X& x, DuelingGrads& g) {
  Map(g[l].data(), out, in).noalias() = dy.transpose() * x;
  Eigen::Map<RowVector>(g[l + 1].data(), out) = dy.colwise().sum();
}

}  // namespace

std::array<int, 10> DuelingShape::sizes() const {
  return {trunk * obs, trunk, stream * trunk, stream, stream, 1, stream * trunk, stream, actions * stream, actions};
}

DuelingGrads make_grads(const DuelingShape& shape) {
  DuelingGrads g;
  std::array<int, 10> n = shape.sizes();
  for (std::size_t k = 0; k < g.size(); ++k) g[k].assign(static_cast<std::size_t>(n[k]), 0.0f);
  return g;
}

struct DuelingBatch::Buffers {
  RowMatrix h, hv, v, ha, adv, q;        // forward activations
  RowMatrix dadv, dha, dhv, dh;          // backward
  Eigen::VectorXf dv;
};

DuelingBatch::DuelingBatch(DuelingShape shape, int max_rows) : shape_(shape) {
  Buffers b;
  b.h.resize(max_rows, shape.trunk);
  b.hv.resize(max_rows, shape.stream);
  b.v.resize(max_rows, 1);
  b.ha.resize(max_rows, shape.stream);
  b.adv.resize(max_rows, shape.actions);
  b.q.resize(max_rows, shape.actions);
  b.dadv.resize(max_rows, shape.actions);
  b.dha.resize(max_rows, shape.stream);
  b.dhv.resize(max_rows, shape.stream);
  b.dh.resize(max_rows, shape.trunk);
  b.dv.resize(max_rows);
  buffers_.push_back(std::move(b));
}

DuelingBatch::~DuelingBatch() = default;
DuelingBatch::DuelingBatch(DuelingBatch&&) noexcept = default;
DuelingBatch& DuelingBatch::operator=(DuelingBatch&&) noexcept = default;

std::span<const float> DuelingBatch::forward(const DuelingParams& w, const float* x, int n) {
  Buffers& b = buffers_[0];
  if (n > b.h.rows()) throw std::invalid_argument("DuelingBatch::forward: more rows than the batch holds");
  const DuelingShape& s = shape_;
  rows_ = n;
  x_ = x;
  ConstMap input(x, n, s.obs);
  dense(w, trunk, s.obs, s.trunk, input, b.h.topRows(n), true);
  dense(w, value1, s.trunk, s.stream, b.h.topRows(n), b.hv.topRows(n), true);
  dense(w, value2, s.stream, 1, b.hv.topRows(n), b.v.topRows(n), false);
  dense(w, adv1, s.trunk, s.stream, b.h.topRows(n), b.ha.topRows(n), true);
  dense(w, adv2, s.stream, s.actions, b.ha.topRows(n), b.adv.topRows(n), false);
  for (int i = 0; i < n; ++i) {
    float mean = b.adv.row(i).mean();
    b.q.row(i) = (b.adv.row(i).array() + (b.v(i, 0) - mean)).matrix();
  }
  return {b.q.data(), static_cast<std::size_t>(n) * static_cast<std::size_t>(s.actions)};
}

void DuelingBatch::backward(const DuelingParams& w, std::span<const float> dq, std::span<const int> action,
                            DuelingGrads& g) {
  Buffers& b = buffers_[0];
  const DuelingShape& s = shape_;
  const int n = rows_;
  if (dq.size() != static_cast<std::size_t>(n) || action.size() != dq.size()) {
    throw std::invalid_argument("DuelingBatch::backward: one gradient and one action per row");
  }
  // Q_ik = V_i + A_ik - mean_j A_ij, and only Q(x_i, a_i) carries dq_i:
  // dV_i = dq_i, dA_ik = dq_i ([k = a_i] - 1 / actions).
  auto dadv = b.dadv.topRows(n);
  for (int i = 0; i < n; ++i) {
    dadv.row(i).setConstant(-dq[static_cast<std::size_t>(i)] / static_cast<float>(s.actions));
    dadv(i, action[static_cast<std::size_t>(i)]) += dq[static_cast<std::size_t>(i)];
    b.dv(i) = dq[static_cast<std::size_t>(i)];
  }
  auto dv = b.dv.head(n);
  auto h = b.h.topRows(n), ha = b.ha.topRows(n), hv = b.hv.topRows(n);
  layer_grads(adv2, s.stream, s.actions, dadv, ha, g);
  auto dha = b.dha.topRows(n);
  dha.noalias() = dadv * ConstMap(w[adv2], s.actions, s.stream);
  dha = dha.cwiseProduct((ha.array() > 0.0f).cast<float>().matrix());
  layer_grads(adv1, s.trunk, s.stream, dha, h, g);
  Map(g[value2].data(), 1, s.stream).noalias() = dv.transpose() * hv;
  g[value2 + 1][0] = dv.sum();
  auto dhv = b.dhv.topRows(n);
  dhv.noalias() = dv * ConstMap(w[value2], 1, s.stream);
  dhv = dhv.cwiseProduct((hv.array() > 0.0f).cast<float>().matrix());
  layer_grads(value1, s.trunk, s.stream, dhv, h, g);
  auto dh = b.dh.topRows(n);
  dh.noalias() = dha * ConstMap(w[adv1], s.stream, s.trunk);
  dh.noalias() += dhv * ConstMap(w[value1], s.stream, s.trunk);
  dh = dh.cwiseProduct((h.array() > 0.0f).cast<float>().matrix());
  layer_grads(trunk, s.obs, s.trunk, dh, ConstMap(x_, n, s.obs), g);
}

int greedy_action(std::span<const float> q) {
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

float clipped_double_q(float reward, float done, float gamma, float qa_next, float qb_next) {
  return reward + gamma * (1.0f - done) * std::min(qa_next, qb_next);
}

float huber(float e, float delta) {
  float mag = std::abs(e);
  return mag < delta ? 0.5f * e * e : delta * (mag - 0.5f * delta);
}

float huber_derivative(float e, float delta) { return std::abs(e) < delta ? e : std::copysign(delta, e); }

// Eigen arrays so the loops vectorise (a scalar std::sqrt keeps GCC from
// vectorising: it may set errno).
void adam_step(std::span<float> param, std::span<const float> grad, std::span<float> m, std::span<float> v,
               long step, const AdamConfig& cfg) {
  const auto n = static_cast<Eigen::Index>(param.size());
  Eigen::Map<Eigen::ArrayXf> p(param.data(), n), mm(m.data(), n), vv(v.data(), n);
  Eigen::Map<const Eigen::ArrayXf> g(grad.data(), n);
  const float bc1 = 1.0f - std::pow(cfg.beta1, static_cast<float>(step));
  const float bc2_sqrt = std::sqrt(1.0f - std::pow(cfg.beta2, static_cast<float>(step)));
  mm = cfg.beta1 * mm + (1.0f - cfg.beta1) * g;
  vv = cfg.beta2 * vv + (1.0f - cfg.beta2) * g.square();
  p -= (cfg.lr / bc1) * mm / (vv.sqrt() / bc2_sqrt + cfg.eps);
}

void polyak_arrays(std::span<const float> source, std::span<float> target, float tau) {
  const auto n = static_cast<Eigen::Index>(target.size());
  Eigen::Map<Eigen::ArrayXf> t(target.data(), n);
  t += tau * (Eigen::Map<const Eigen::ArrayXf>(source.data(), n) - t);
}

}  // namespace rv::rl
