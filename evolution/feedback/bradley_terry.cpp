#include "evolution/feedback/bradley_terry.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace rv::evo {

namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// The two-sided standard normal quantile for `confidence`, by bisection on erfc.
double normal_quantile(double confidence) {
  double target = 1.0 - confidence;  // P(|Z| > z)
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    double mid = (lo + hi) / 2;
    (std::erfc(mid / std::sqrt(2.0)) > target ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

struct Indexed {
  std::map<int64_t, int> index;
  std::vector<int64_t> ids;
  int of(int64_t id) {
    auto [it, added] = index.try_emplace(id, static_cast<int>(ids.size()));
    if (added) ids.push_back(id);
    return it->second;
  }
};

// Without a prior the estimate exists only when every individual can be
// reached from every other along "scored at least half a point against"
// edges (Zermelo's condition): otherwise some rating runs off to infinity.
void require_estimate_exists(const std::vector<std::pair<int, int>>& edges, int n) {
  for (int start = 0; start < n; ++start) {
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    std::vector<int> todo{start};
    seen[static_cast<std::size_t>(start)] = true;
    while (!todo.empty()) {
      int at = todo.back();
      todo.pop_back();
      for (auto [from, to] : edges) {
        if (from == at && !seen[static_cast<std::size_t>(to)]) {
          seen[static_cast<std::size_t>(to)] = true;
          todo.push_back(to);
        }
      }
    }
    for (bool s : seen) {
      if (!s) {
        throw std::invalid_argument(
            "Bradley-Terry without a prior has no finite estimate: some individual won or lost all its comparisons "
            "against the rest (or the comparisons fall apart into separate groups); use virtual_ties > 0");
      }
    }
  }
}

struct Fit {
  Eigen::VectorXd gradient;
  Eigen::MatrixXd information;  // the negative Hessian of the log-likelihood
};

Fit evaluate(const std::vector<Match>& matches, Indexed& ix, const Eigen::VectorXd& theta, double v) {
  auto n = static_cast<Eigen::Index>(ix.ids.size());
  Fit f{Eigen::VectorXd::Zero(n), Eigen::MatrixXd::Zero(n, n)};
  for (const Match& m : matches) {
    int a = ix.of(m.left), b = ix.of(m.right);
    double p = sigmoid(theta[a] - theta[b]);
    double r = left_score(m.outcome) - p, w = p * (1 - p);
    f.gradient[a] += r;
    f.gradient[b] -= r;
    f.information(a, a) += w;
    f.information(b, b) += w;
    f.information(a, b) -= w;
    f.information(b, a) -= w;
  }
  for (Eigen::Index i = 0; i < n; ++i) {  // v ties against a fixed reference at theta 0
    double p = sigmoid(theta[i]);
    f.gradient[i] += v * (0.5 - p);
    f.information(i, i) += v * p * (1 - p);
  }
  return f;
}

}  // namespace

double bt_scale() { return 400.0 / std::log(10.0); }

std::map<int64_t, BtRating> bradley_terry(const std::vector<Match>& matches, const std::vector<int64_t>& also,
                                          const BtOptions& o) {
  if (o.virtual_ties < 0) throw std::invalid_argument("virtual_ties must not be negative");
  if (!(o.confidence > 0 && o.confidence < 1)) throw std::invalid_argument("confidence must be in (0, 1)");
  Indexed ix;
  std::vector<std::pair<int, int>> edges;
  for (const Match& m : matches) {
    if (m.left == m.right) throw std::invalid_argument(fmt::format("individual {} compared with itself", m.left));
    int a = ix.of(m.left), b = ix.of(m.right);
    if (m.outcome != Outcome::RightWins) edges.emplace_back(a, b);
    if (m.outcome != Outcome::LeftWins) edges.emplace_back(b, a);
  }
  for (int64_t id : also) ix.of(id);
  int n = static_cast<int>(ix.ids.size());
  if (n == 0) return {};
  if (o.virtual_ties == 0) require_estimate_exists(edges, n);
  // Without a prior the likelihood is flat along (1, ..., 1): adding
  // 11^T / n to the information pins the mean of theta at 0, and
  // subtracting it again from the inverse gives the pseudo-inverse.
  Eigen::MatrixXd centre = o.virtual_ties == 0 ? Eigen::MatrixXd::Constant(n, n, 1.0 / n) : Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(n);
  for (int it = 0; it < o.max_iterations; ++it) {
    Fit f = evaluate(matches, ix, theta, o.virtual_ties);
    Eigen::VectorXd step = (f.information + centre).ldlt().solve(f.gradient);
    double largest = step.cwiseAbs().maxCoeff();
    if (largest > 2.0) step *= 2.0 / largest;  // damped: keeps early steps of lopsided records sane
    theta += step;
    if (largest < o.tolerance) break;
  }
  Fit f = evaluate(matches, ix, theta, o.virtual_ties);
  Eigen::MatrixXd covariance = (f.information + centre).inverse() - centre;
  double z = normal_quantile(o.confidence), s = bt_scale();
  std::map<int64_t, BtRating> out;
  for (int i = 0; i < n; ++i) {
    BtRating r;
    r.rating = 1500 + s * theta[i];
    r.std_error = s * std::sqrt(std::max(0.0, covariance(i, i)));
    r.lower = r.rating - z * r.std_error;
    r.upper = r.rating + z * r.std_error;
    out[ix.ids[static_cast<std::size_t>(i)]] = r;
  }
  return out;
}

}  // namespace rv::evo
