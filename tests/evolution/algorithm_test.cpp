// Island sampling, parent sampling, selection, eviction, migration and the
// greedy (Eureka) rule on hand-built populations, and the island state the
// run database reconstructs before a generation.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "evolution/algorithm/interval.h"
#include "evolution/algorithm/population.h"
#include "evolution/store/run_db.h"
#include "support.h"

using namespace rv::evo;
using rv::Rng;

TEST_CASE("sampling: softmax over normalised scores, documented ratio, deterministic streams") {
  std::vector<double> w = softmax_weights(std::vector<double>{0.2, 0.6, 1.0}, 0.5);
  CHECK(w[2] / w[0] == doctest::Approx(std::exp(2.0)));
  CHECK(w[1] / w[0] == doctest::Approx(std::exp(1.0)));
  std::vector<double> elo = softmax_weights(std::vector<double>{1400, 1500, 1600}, 0.5);
  for (int i = 0; i < 3; ++i) CHECK(elo[static_cast<std::size_t>(i)] == doctest::Approx(w[static_cast<std::size_t>(i)]));
  std::vector<double> same = softmax_weights(std::vector<double>{3, 3, 3}, 0.5);
  CHECK(same[0] == doctest::Approx(1.0 / 3));
  Rng a = stream(5, 2, 3, 0, Purpose::Plan), b = stream(5, 2, 3, 0, Purpose::Plan), c = stream(5, 2, 4, 0, Purpose::Plan);
  uint64_t x = a.next();
  CHECK(x == b.next());
  CHECK(x != c.next());
}

TEST_CASE("reproduction: islands by average fitness, parents by fitness, crossover needs two") {
  Population pop(4);
  pop.add(0, {1, 0.9, 0});
  pop.add(0, {2, 0.8, 0});
  pop.add(1, {3, 0.1, 0});
  pop.add(2, {4, 0.5, 0});  // island 3 is empty: never sampled
  std::map<int, int> islands;
  std::map<int64_t, int> parents0;
  int crossovers = 0;
  for (int k = 0; k < 4000; ++k) {
    Rng rng = stream(1, 1, k, 0, Purpose::Plan);
    ReproductionPlan p = plan_reproduction(pop, 0.5, 0.5, 0.5, rng);
    ++islands[p.island];
    if (!p.mutation) {
      ++crossovers;
      REQUIRE(p.parents.size() == 2);
      CHECK(p.parents[0] != p.parents[1]);
    } else {
      REQUIRE(p.parents.size() == 1);
    }
    if (p.island == 0) ++parents0[p.parents[0]];
  }
  CHECK(islands[3] == 0);
  // averages 0.85, 0.1, 0.5 -> z = 1, 0, 0.533: weights e^2, 1, e^1.067
  double w0 = std::exp(2.0), w1 = 1.0, w2 = std::exp(2 * 0.4 / 0.75);
  CHECK(islands[0] / 4000.0 == doctest::Approx(w0 / (w0 + w1 + w2)).epsilon(0.06));
  CHECK(islands[1] / 4000.0 == doctest::Approx(w1 / (w0 + w1 + w2)).epsilon(0.15));
  CHECK(crossovers / 4000.0 == doctest::Approx(0.5).epsilon(0.06));
  // within island 0: fitness 0.9 vs 0.8 -> weights e^2 : 1
  CHECK(parents0[1] > 5 * parents0[2]);
  Population one(2);
  one.add(1, {9, 0.3, 0});
  Rng rng = stream(1, 1, 0, 0, Purpose::Plan);
  ReproductionPlan solo = plan_reproduction(one, 0.0, 0.5, 0.5, rng);
  CHECK(solo.mutation);  // a population of one mutates
  Population two(2);
  two.add(0, {1, 0.3, 0});
  two.add(1, {2, 0.6, 0});
  Rng r2 = stream(1, 1, 0, 0, Purpose::Plan);
  ReproductionPlan x = plan_reproduction(two, 0.0, 0.5, 0.5, r2);
  CHECK(!x.mutation);
  CHECK(x.parents.size() == 2);  // the second parent from another island
}

TEST_CASE("selection: a child joins when at least its island's average; full islands drop the weakest") {
  Population pop(2);
  pop.add(0, {1, 0.4, 0});
  pop.add(0, {2, 0.6, 0});  // average 0.5
  std::vector<Child> children{{10, 0, 0.5}, {11, 0, 0.45}, {12, 1, -3.0}, {13, 0, 0.9}};
  SelectionOutcome out = select_children(pop, children, 1, 3);
  CHECK(out.joined[10]);   // 0.5 >= 0.5
  CHECK(!out.joined[11]);  // 0.45 < 0.5 (the average is still 0.5)
  CHECK(out.joined[12]);   // an empty island takes anyone
  CHECK(out.joined[13]);   // joins; island 0 now holds four, the weakest (1, 0.4) leaves
  CHECK(!pop.contains(0, 1));
  CHECK(pop.members(0).size() == 3);
  bool left = false;
  for (const Change& c : out.changes) left |= c.kind == Change::Leave && c.id == 1 && c.reason == "capacity";
  CHECK(left);
}

TEST_CASE("migration: each island's best goes to the next one, around the ring") {
  Population pop(3);
  pop.add(0, {1, 0.9, 0});
  pop.add(0, {2, 0.1, 0});
  pop.add(1, {3, 0.5, 0});
  pop.add(2, {4, 0.7, 0});
  pop.add(2, {5, 0.2, 0});
  std::vector<Change> changes = migrate(pop, 2, 1, 2);
  CHECK(pop.contains(1, 1));  // best of island 0 -> island 1
  CHECK(pop.contains(2, 3));  // best of island 1 -> island 2 (before 1 arrived there)
  CHECK(pop.contains(0, 4));  // best of island 2 -> island 0
  CHECK(!pop.contains(2, 5));  // island 2 was full: its weakest left
  CHECK(!pop.contains(0, 2));
  CHECK(pop.contains(0, 1));  // migrants are copies
}

TEST_CASE("eureka: only the single best individual is kept") {
  Population pop(1);
  SelectionOutcome first = select_greedy(pop, {{1, 0, 0.3}, {2, 0, 0.7}, {3, 0, 0.5}}, 0);
  CHECK(pop.members(0).size() == 1);
  CHECK(pop.contains(0, 2));
  CHECK(first.joined[2]);
  CHECK(!first.joined[1]);
  SelectionOutcome worse = select_greedy(pop, {{4, 0, 0.6}}, 1);
  CHECK(pop.contains(0, 2));
  CHECK(!worse.joined[4]);
  select_greedy(pop, {{5, 0, 0.8}, {6, 0, 0.75}}, 2);
  CHECK(pop.members(0).size() == 1);
  CHECK(pop.contains(0, 5));
}

TEST_CASE("run database: membership before a generation, on a hand-built database") {
  std::string dir = rv::evo::test::temp_dir("db_members");
  RunDb db = RunDb::create(dir + "/run.db", "");
  std::vector<int64_t> ids;
  for (int k = 0; k < 3; ++k) {
    Individual i;
    i.generation = 0;
    i.slot = k;
    i.op = "init";
    i.status = Status::Rated;
    i.fitness = 0.1 * k;
    ids.push_back(db.insert(i));
  }
  db.add_member(0, ids[0], 0, "init");
  db.add_member(1, ids[1], 0, "init");
  db.add_member(0, ids[2], 1, "selected");
  db.remove_member(0, ids[0], 1);
  CHECK(db.members_before(1).size() == 2);  // generation 1 is selected against islands {0: a, 1: b}
  std::vector<Member> after = db.members_before(2);
  REQUIRE(after.size() == 2);
  CHECK(after[0].individual == ids[2]);
  CHECK(after[1].individual == ids[1]);
  CHECK_THROWS_WITH(RunDb::create(dir + "/run.db", ""), doctest::Contains("exists already"));
  std::optional<Individual> back = db.find(ids[1]);
  REQUIRE(back);
  CHECK(back->fitness == doctest::Approx(0.1));
  CHECK(back->status == Status::Rated);
}

TEST_CASE("interval: the bootstrap mean's interval brackets the mean, narrows with agreement, and is reproducible") {
  std::vector<double> values{0.23, 0.72, 0.41, 0.55, 0.38};
  MeanInterval m = bootstrap_mean(values, 0.9, 1);
  CHECK(m.n == 5);
  CHECK(m.mean == doctest::Approx(0.458));
  CHECK(m.sd == doctest::Approx(0.18539));
  CHECK(m.lo < m.mean);
  CHECK(m.mean < m.hi);
  CHECK(m.lo >= 0.23);  // never outside the values
  CHECK(m.hi <= 0.72);
  CHECK(m.hi - m.lo < 0.72 - 0.23);
  MeanInterval again = bootstrap_mean(values, 0.9, 1);
  CHECK(again.lo == m.lo);
  CHECK(again.hi == m.hi);
  MeanInterval wider = bootstrap_mean(values, 0.99, 1);
  CHECK(wider.hi - wider.lo > m.hi - m.lo);
  std::vector<double> close{0.50, 0.51, 0.49, 0.50, 0.50};
  MeanInterval tight = bootstrap_mean(close, 0.9, 1);
  CHECK(tight.hi - tight.lo < 0.02);
  MeanInterval one = bootstrap_mean(std::vector<double>{0.7}, 0.9, 1);
  CHECK((one.lo == 0.7 && one.hi == 0.7 && one.sd == 0));
  MeanInterval none = bootstrap_mean(std::vector<double>{}, 0.9, 1);
  CHECK(none.n == 0);
  CHECK(std::isnan(none.mean));
}
