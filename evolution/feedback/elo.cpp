#include "evolution/feedback/elo.h"

#include <cmath>

namespace rv::evo {

std::map<int64_t, double> elo_ratings(const std::vector<Match>& matches, double k, double start) {
  std::map<int64_t, double> r;
  for (const Match& m : matches) {
    double& a = r.try_emplace(m.left, start).first->second;
    double& b = r.try_emplace(m.right, start).first->second;
    double expected_a = 1.0 / (1.0 + std::pow(10.0, (b - a) / 400.0));
    double delta = k * (left_score(m.outcome) - expected_a);
    a += delta;
    b -= delta;
  }
  return r;
}

}  // namespace rv::evo
