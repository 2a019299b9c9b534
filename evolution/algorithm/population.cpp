#include "evolution/algorithm/population.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace rv::evo {

bool Population::remove(int island, int64_t id) {
  auto& m = islands_.at(static_cast<std::size_t>(island));
  auto it = std::find_if(m.begin(), m.end(), [&](const Candidate& c) { return c.id == id; });
  if (it == m.end()) return false;
  m.erase(it);
  return true;
}

std::optional<double> Population::average(int island) const {
  const auto& m = members(island);
  if (m.empty()) return std::nullopt;
  double sum = 0;
  for (const Candidate& c : m) sum += c.fitness;
  return sum / static_cast<double>(m.size());
}

bool Population::contains(int island, int64_t id) const {
  const auto& m = members(island);
  return std::any_of(m.begin(), m.end(), [&](const Candidate& c) { return c.id == id; });
}

std::vector<Candidate> Population::everyone() const {
  std::vector<Candidate> out;
  std::set<int64_t> seen;
  for (const auto& island : islands_) {
    for (const Candidate& c : island) {
      if (seen.insert(c.id).second) out.push_back(c);
    }
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.id < b.id; });
  return out;
}

std::optional<Candidate> Population::best() const {
  std::optional<Candidate> best;
  for (const Candidate& c : everyone()) {
    if (!best || c.fitness > best->fitness) best = c;
  }
  return best;
}

namespace {

std::size_t pick_by_fitness(const std::vector<Candidate>& cands, double temperature, Rng& rng) {
  std::vector<double> f;
  for (const Candidate& c : cands) f.push_back(c.fitness);
  return weighted_pick(softmax_weights(f, temperature), rng);
}

// The weakest member (earliest joined, then smallest id, among equals).
std::size_t weakest(const std::vector<Candidate>& m) {
  std::size_t w = 0;
  for (std::size_t i = 1; i < m.size(); ++i) {
    const Candidate &a = m[i], &b = m[w];
    if (a.fitness < b.fitness || (a.fitness == b.fitness && (a.joined < b.joined ||
                                                             (a.joined == b.joined && a.id < b.id)))) {
      w = i;
    }
  }
  return w;
}

void enforce_capacity(Population& pop, int island, int capacity, std::vector<Change>& changes) {
  while (static_cast<int>(pop.members(island).size()) > capacity) {
    const Candidate c = pop.members(island)[weakest(pop.members(island))];
    pop.remove(island, c.id);
    changes.push_back({Change::Leave, island, c.id, "capacity"});
  }
}

}  // namespace

ReproductionPlan plan_reproduction(const Population& pop, double mutation_probability,
                                   double island_temperature, double parent_temperature, Rng& rng) {
  ReproductionPlan plan;
  plan.mutation = rng.uniform() < mutation_probability;
  std::vector<int> islands;
  std::vector<double> averages;
  for (int i = 0; i < pop.island_count(); ++i) {
    if (auto a = pop.average(i)) {
      islands.push_back(i);
      averages.push_back(*a);
    }
  }
  if (islands.empty()) throw std::logic_error("plan_reproduction: the population is empty");
  plan.island = islands[weighted_pick(softmax_weights(averages, island_temperature), rng)];
  std::vector<Candidate> local = pop.members(plan.island);
  std::size_t first = pick_by_fitness(local, parent_temperature, rng);
  plan.parents.push_back(local[first].id);
  if (plan.mutation) return plan;
  std::vector<Candidate> others;
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (i != first) others.push_back(local[i]);
  }
  if (others.empty()) {
    for (const Candidate& c : pop.everyone()) {
      if (c.id != plan.parents[0]) others.push_back(c);
    }
  }
  if (others.empty()) {
    plan.mutation = true;  // a population of one cannot cross over
    return plan;
  }
  plan.parents.push_back(others[pick_by_fitness(others, parent_temperature, rng)].id);
  return plan;
}

SelectionOutcome admit_children(Population& pop, const std::vector<Child>& children, int g,
                                int capacity) {
  SelectionOutcome out;
  for (const Child& c : children) {
    pop.add(c.island, {c.id, c.fitness, g});
    out.changes.push_back({Change::Join, c.island, c.id, "init"});
    enforce_capacity(pop, c.island, capacity, out.changes);
  }
  for (const Child& c : children) out.joined[c.id] = pop.contains(c.island, c.id);
  return out;
}

SelectionOutcome select_children(Population& pop, const std::vector<Child>& children, int g,
                                 int capacity) {
  SelectionOutcome out;
  for (const Child& c : children) {
    std::optional<double> avg = pop.average(c.island);
    bool join = !avg || c.fitness >= *avg;
    out.joined[c.id] = join;
    if (!join) continue;
    pop.add(c.island, {c.id, c.fitness, g});
    out.changes.push_back({Change::Join, c.island, c.id, "selected"});
    enforce_capacity(pop, c.island, capacity, out.changes);
    if (!pop.contains(c.island, c.id)) out.joined[c.id] = false;
  }
  return out;
}

std::vector<Change> migrate(Population& pop, int g, int migrants, int capacity) {
  int n = pop.island_count();
  std::vector<std::vector<Candidate>> outgoing(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    std::vector<Candidate> m = pop.members(i);
    std::stable_sort(m.begin(), m.end(), [](const Candidate& a, const Candidate& b) {
      return a.fitness > b.fitness || (a.fitness == b.fitness && a.id < b.id);
    });
    if (static_cast<int>(m.size()) > migrants) m.resize(static_cast<std::size_t>(migrants));
    outgoing[static_cast<std::size_t>(i)] = m;
  }
  std::vector<Change> changes;
  if (n < 2) return changes;
  for (int i = 0; i < n; ++i) {
    int target = (i + 1) % n;
    for (const Candidate& c : outgoing[static_cast<std::size_t>(i)]) {
      if (pop.contains(target, c.id)) continue;
      pop.add(target, {c.id, c.fitness, g});
      changes.push_back({Change::Join, target, c.id, "migrated"});
      enforce_capacity(pop, target, capacity, changes);
    }
  }
  return changes;
}

SelectionOutcome select_greedy(Population& pop, const std::vector<Child>& children, int g) {
  SelectionOutcome out;
  std::optional<Candidate> best = pop.best();
  std::optional<Child> winner;
  for (const Child& c : children) {
    out.joined[c.id] = false;
    bool beats_best = !best || c.fitness > best->fitness;
    bool beats_winner = !winner || c.fitness > winner->fitness;
    if (beats_best && beats_winner) winner = c;
  }
  if (!winner) return out;
  if (best) {
    pop.remove(0, best->id);
    out.changes.push_back({Change::Leave, 0, best->id, "replaced"});
  }
  pop.add(0, {winner->id, winner->fitness, g});
  out.joined[winner->id] = true;
  out.changes.push_back({Change::Join, 0, winner->id, "selected"});
  return out;
}

}  // namespace rv::evo
