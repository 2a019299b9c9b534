// Elo and Bradley-Terry on cases computed by hand.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "compiler/support/random.h"
#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/elo.h"

using namespace rv::evo;
using rv::Rng;

namespace {
constexpr Outcome L = Outcome::LeftWins, R = Outcome::RightWins, T = Outcome::Tie;
}

TEST_CASE("elo: one win moves both ratings by K/2 from the start") {
  auto r = elo_ratings({{1, 2, L}});
  CHECK(r[1] == doctest::Approx(1516));
  CHECK(r[2] == doctest::Approx(1484));
}

TEST_CASE("elo: a second win earns less (expected score 1 / (1 + 10^(-32/400)) = 0.54592)") {
  auto r = elo_ratings({{1, 2, L}, {2, 1, R}});
  double expected = 1.0 / (1.0 + std::pow(10.0, -32.0 / 400.0));
  CHECK(expected == doctest::Approx(0.545922).epsilon(1e-6));
  CHECK(r[1] == doctest::Approx(1516 + 32 * (1 - expected)));  // 1530.53
  CHECK(r[1] == doctest::Approx(1530.53).epsilon(1e-5));
  CHECK(r[2] == doctest::Approx(1469.47).epsilon(1e-5));
}

TEST_CASE("elo: ties score one half") {
  auto equal = elo_ratings({{1, 2, T}});
  CHECK(equal[1] == 1500);
  CHECK(equal[2] == 1500);
  auto r = elo_ratings({{1, 2, L}, {1, 2, T}});  // the favourite loses 32 * (0.5 - 0.54592) = 1.469
  CHECK(r[1] == doctest::Approx(1516 - 1.4695).epsilon(1e-5));
  CHECK(r[2] == doctest::Approx(1484 + 1.4695).epsilon(1e-5));
}

TEST_CASE("elo: replayed in order across generations; the mean stays at 1500") {
  // Generation 0 = {1, 2}, generation 1 = {3}: 3 meets the re-rated 1.
  auto r = elo_ratings({{1, 2, L}, {3, 1, L}});
  double e3 = 1.0 / (1.0 + std::pow(10.0, (1516.0 - 1500.0) / 400.0));  // 0.47698
  CHECK(r[3] == doctest::Approx(1500 + 32 * (1 - e3)));
  CHECK(r[1] == doctest::Approx(1516 - 32 * (1 - e3)));
  CHECK(r[2] == doctest::Approx(1484));
  CHECK(r[1] + r[2] + r[3] == doctest::Approx(4500));
  auto other_order = elo_ratings({{3, 1, L}, {1, 2, L}});
  CHECK(other_order[3] != doctest::Approx(r[3]));  // Elo depends on the order; Bradley-Terry does not
}

TEST_CASE("bradley-terry: two wins to one without a prior (hand-computed)") {
  // theta_1 - theta_2 = ln 2, mean 0: ratings 1500 +- 200 log10(2) = 1500 +- 60.206.
  // Information (2/3) [[1,-1],[-1,1]]; its pseudo-inverse gives var(theta_1) = 3/8.
  BtOptions o;
  o.virtual_ties = 0;
  auto r = bradley_terry({{1, 2, L}, {2, 1, R}, {1, 2, R}}, {}, o);
  CHECK(r[1].rating == doctest::Approx(1560.206).epsilon(1e-6));
  CHECK(r[2].rating == doctest::Approx(1439.794).epsilon(1e-6));
  CHECK(r[1].std_error == doctest::Approx(std::sqrt(0.375) * bt_scale()).epsilon(1e-6));  // 106.4
  CHECK(r[1].lower == doctest::Approx(r[1].rating - 1.959964 * r[1].std_error).epsilon(1e-6));
  CHECK(r[1].upper == doctest::Approx(r[1].rating + 1.959964 * r[1].std_error).epsilon(1e-6));
}

TEST_CASE("bradley-terry: a tie counts as half a win for each side") {
  BtOptions o;
  o.virtual_ties = 0;
  auto with_ties = bradley_terry({{1, 2, L}, {1, 2, T}, {2, 1, T}}, {}, o);  // 2 points to 1 again
  CHECK(with_ties[1].rating == doctest::Approx(1560.206).epsilon(1e-6));
  auto cycle = bradley_terry({{1, 2, L}, {2, 3, L}, {3, 1, L}}, {}, o);
  for (int id : {1, 2, 3}) CHECK(cycle[id].rating == doctest::Approx(1500));
}

TEST_CASE("bradley-terry: order does not matter") {
  std::vector<Match> m{{1, 2, L}, {2, 3, L}, {3, 1, R}, {1, 4, T}, {4, 2, L}, {3, 4, R}, {2, 1, L}};
  auto a = bradley_terry(m);
  rv::Rng rng(3);
  rng.shuffle(m);
  auto b = bradley_terry(m);
  for (int id : {1, 2, 3, 4}) CHECK(a[id].rating == doctest::Approx(b[id].rating).epsilon(1e-9));
}

TEST_CASE("bradley-terry: an undefeated individual stays finite with the prior, and fails without it") {
  // With one virtual tie each against 1500, the winner of one match solves
  // 1.5 = s(2 theta) + s(theta) (s the logistic function): theta = 0.7564.
  auto r = bradley_terry({{1, 2, L}});
  double theta = (r[1].rating - 1500) / bt_scale();
  auto s = [](double x) { return 1 / (1 + std::exp(-x)); };
  CHECK(s(2 * theta) + s(theta) == doctest::Approx(1.5).epsilon(1e-9));
  CHECK(theta == doctest::Approx(0.7564).epsilon(1e-3));
  CHECK(r[2].rating == doctest::Approx(3000 - r[1].rating));
  CHECK(std::isfinite(r[1].upper));
  BtOptions o;
  o.virtual_ties = 0;
  CHECK_THROWS_WITH_AS(bradley_terry({{1, 2, L}, {1, 2, L}}, {}, o), doctest::Contains("no finite estimate"),
                       std::invalid_argument);
}

TEST_CASE("bradley-terry: an individual nobody compared keeps 1500; more comparisons narrow the interval") {
  auto r = bradley_terry({{1, 2, L}, {2, 1, L}}, {9});
  CHECK(r[9].rating == 1500);
  std::vector<Match> many;
  for (int k = 0; k < 20; ++k) many.push_back({1, 2, k % 2 ? L : R});
  auto m = bradley_terry(many);
  CHECK(m[1].upper - m[1].lower < r[1].upper - r[1].lower);
}
