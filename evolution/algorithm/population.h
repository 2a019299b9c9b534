// The islands of a run at one moment, and the rules that change them:
// which island and parents reproduce, which children join, who leaves a
// full island, and migration. The rules work on plain data (ids, islands,
// fitness) so the tests can hand-build populations; the loop loads one from
// the run database, applies a rule and writes the changes back in one
// transaction.
//
// The rules (docs/evolution.md):
// - Island sampling: over the islands that have members, weighted by their
//   average fitness (sampling.h); parents within the island weighted by
//   their own fitness, two distinct ones for crossover. An island with one
//   member takes the second crossover parent from the whole population;
//   a population of one mutates instead.
// - Selection: children are considered in slot order; a child joins its
//   island when its fitness is at least the island's current average (an
//   empty island takes anyone). An island above its capacity drops its
//   weakest member (the earliest joined among equals).
// - Migration (ring): after every M-th generation, each island's best
//   `migrants` members (taken before anyone moves) are copied to the next
//   island, i -> (i + 1) mod I, unless already there; they join without the
//   average test, and the capacity rule applies.
// - Eureka: one island holding only the best individual so far.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "evolution/algorithm/sampling.h"

namespace rv::evo {

struct Candidate {
  int64_t id = 0;
  double fitness = 0;
  int joined = 0;  // generation it joined the island
};

class Population {
 public:
  explicit Population(int islands) : islands_(static_cast<std::size_t>(islands)) {}

  void add(int island, Candidate c) { islands_.at(static_cast<std::size_t>(island)).push_back(c); }
  // Removes the member; false when it was not there.
  bool remove(int island, int64_t id);

  int island_count() const { return static_cast<int>(islands_.size()); }
  const std::vector<Candidate>& members(int island) const { return islands_.at(static_cast<std::size_t>(island)); }
  std::optional<double> average(int island) const;  // nullopt for an empty island
  bool contains(int island, int64_t id) const;
  // Every distinct individual on any island, with its fitness.
  std::vector<Candidate> everyone() const;
  std::optional<Candidate> best() const;

 private:
  std::vector<std::vector<Candidate>> islands_;
};

struct ReproductionPlan {
  bool mutation = true;
  int island = 0;
  std::vector<int64_t> parents;  // one for mutation, two for crossover
};

// Draws operation, island and parents. `mutation_probability` is p_m.
ReproductionPlan plan_reproduction(const Population& pop, double mutation_probability,
                                   double island_temperature, double parent_temperature, Rng& rng);

struct Change {
  enum Kind { Join, Leave } kind;
  int island = 0;
  int64_t id = 0;
  std::string reason;  // "selected", "migrated", "capacity", "replaced"
};

struct SelectionOutcome {
  std::map<int64_t, bool> joined;  // per child
  std::vector<Change> changes;     // in the order they were applied
};

struct Child {
  int64_t id = 0;
  int island = 0;
  double fitness = 0;
};

// Initialisation: every child joins its island (the capacity rule applies).
SelectionOutcome admit_children(Population& pop, const std::vector<Child>& children, int g, int capacity);
// Applies selection for generation `g` to `pop` (children in slot order).
SelectionOutcome select_children(Population& pop, const std::vector<Child>& children, int g,
                                 int capacity);
// Ring migration after generation `g`; returns the changes applied to `pop`.
std::vector<Change> migrate(Population& pop, int g, int migrants, int capacity);
// Eureka: island 0 keeps only the single best of its member and the children.
SelectionOutcome select_greedy(Population& pop, const std::vector<Child>& children, int g);

}  // namespace rv::evo
