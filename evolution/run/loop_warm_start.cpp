// The loop's side of the warm start (docs/evolution.md, "Warm-started
// children"): which parents a child starts from, the trainer arguments that
// say so, and removing what a parent kept once it has left every island.
//
// A child is warm when, at its proposal, some of its parents kept their
// experience (transitions.bin, and weights/ for replay+weights); those ids
// are stored with it, so its retries, its further seeds and a resumed loop
// all start it the same way and its result is read with the same number of
// steps. The final re-evaluation trains cold: it measures the program, not
// its ancestry.
#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "evolution/run/evolution_loop.h"

namespace rv::evo {

namespace fs = std::filesystem;

namespace {

constexpr const char* kKeptTransitions = "transitions.bin";  // rl/warm_start.h
constexpr const char* kKeptWeights = "weights";

bool with_weights(const RunConfig& c) { return c.training.warm_start == "replay+weights"; }

bool kept_experience(const RunConfig& c, const Individual& p) {
  if (p.train_dir.empty() || p.status != Status::Rated) return false;
  fs::path dir(p.train_dir);
  return fs::exists(dir / kKeptTransitions) && (!with_weights(c) || fs::exists(dir / kKeptWeights));
}

}  // namespace

bool warm_starting(const RunConfig& c) { return c.training.warm_start != "none"; }

int64_t training_steps(const RunConfig& c, const Individual& ind) {
  return ind.warm_from.empty() ? c.training.steps : warm_start_steps(c);
}

std::vector<int64_t> EvolutionLoop::usable_parents(const Individual& child) const {
  std::vector<int64_t> out;
  if (!warm_starting(c_)) return out;
  for (int64_t id : child.parents) {
    std::optional<Individual> p = db_.find(id);
    if (p && kept_experience(c_, *p) && std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  }
  return out;
}

std::vector<std::string> warm_arguments(const RunConfig& c, const std::vector<std::string>& parent_dirs, bool keep) {
  std::vector<std::string> a;
  if (!warm_starting(c)) return a;
  if (keep) {
    a.insert(a.end(), {"--set", fmt::format("warm_start.keep_bytes={}", c.training.replay_keep_bytes)});
    if (with_weights(c)) a.insert(a.end(), {"--set", "warm_start.keep_weights=true"});
  }
  if (parent_dirs.empty()) return a;
  a.insert(a.end(), {"--set", "warm_start.mode=" + c.training.warm_start});
  if (with_weights(c)) {
    a.insert(a.end(), {"--set", fmt::format("warm_start.refit_updates={}", c.training.warm_start_refit_updates)});
  }
  for (const std::string& d : parent_dirs) a.insert(a.end(), {"--warm-from", d});
  return a;
}

std::vector<std::string> EvolutionLoop::warm_arguments(const Individual& ind, bool keep) const {
  std::vector<std::string> dirs;
  for (int64_t id : ind.warm_from) {
    std::optional<Individual> p = db_.find(id);
    if (!p) throw std::runtime_error(fmt::format("individual {} starts from {}, which the run does not have", ind.id, id));
    dirs.push_back(fs::absolute(p->train_dir).lexically_normal().string());
  }
  return evo::warm_arguments(c_, dirs, keep);
}

// What an individual kept is removed once its generation has closed and it
// is on no island: it can be nobody's parent any more. Called after each
// selection and when a loop starts (a kill between the two is made good).
void EvolutionLoop::remove_unused_experience() {
  if (!warm_starting(c_)) return;
  std::set<int64_t> members;
  for (const Member& m : db_.current_members()) members.insert(m.individual);
  for (const Individual& i : db_.all()) {
    if (members.contains(i.id) || i.train_dir.empty() || db_.phase(i.generation) != Phase::Done) continue;
    fs::path dir(i.train_dir);
    std::error_code ec;
    bool had = fs::exists(dir / kKeptTransitions, ec) || fs::exists(dir / kKeptWeights, ec);
    if (!had) continue;
    fs::remove(dir / kKeptTransitions, ec);
    fs::remove_all(dir / kKeptWeights, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot remove what {} kept for children: {}", dir.string(), ec.message()));
    db_.log(i.generation, i.id, "released", "on no island: its kept transitions are removed");
  }
}

}  // namespace rv::evo
