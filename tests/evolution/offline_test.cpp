// The offline operator: every child of many mutations and crossovers, on
// every environment, checks; children differ from their parents; the same
// seed gives the same child; every mutation kind occurs.
#include <doctest/doctest.h>

#include <map>
#include <set>

#include "compiler/frontend.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "evolution/operators/offline_operator.h"

using namespace rv::evo;

namespace {

bool checks(const std::string& text) {
  rv::FrontendOptions o;
  o.lint = false;
  return rv::check_text("t.rv", text, rv::envs::builtin_schemas(), o).ok();
}

}  // namespace

TEST_CASE("offline operator: initialisation, mutation and crossover always give programs that check") {
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    CAPTURE(e.name());
    OfflineOperator op(e.name(), {});
    std::vector<std::string> pool;
    for (int slot = 0; slot < 12; ++slot) {
      Proposal p = op.propose({OperationKind::Init, 0, slot, 0, {}, 1000u + static_cast<uint64_t>(slot)});
      REQUIRE_MESSAGE(p.ok, p.diagnostics);
      CHECK(checks(p.program));
      if (slot == 0) CHECK(p.op == "init:expert");
      pool.push_back(p.program);
    }
    std::map<std::string, int> kinds;
    for (int k = 0; k < 120; ++k) {
      const std::string& a = pool[static_cast<std::size_t>(k) % pool.size()];
      const std::string& b = pool[static_cast<std::size_t>(k * 7 + 3) % pool.size()];
      bool mutation = k % 2 == 0;
      OperatorRequest r{mutation ? OperationKind::Mutation : OperationKind::Crossover, 1, k, 0,
                        {{1, a, 0.5, "", ""}, {2, b, 0.4, "", ""}}, static_cast<uint64_t>(k) * 31 + 5};
      if (mutation) r.parents.resize(1);
      Proposal p = op.propose(r);
      REQUIRE_MESSAGE(p.ok, p.diagnostics);
      CHECK(checks(p.program));
      CHECK(p.program != a);
      ++kinds[p.op];
      if (k % 10 == 0) pool.push_back(p.program);
    }
    if (e.name() == "loop" || e.name() == "driving") {
      for (const char* kind : {"mutation:perturb-constant", "mutation:swap-transform", "mutation:add-term",
                               "mutation:drop-term", "mutation:rescale", "crossover"}) {
        CHECK_MESSAGE(kinds[kind] > 0, kind);
      }
    }
  }
}

TEST_CASE("offline operator: deterministic for a seed") {
  OfflineOperator op("pendulum", {});
  std::string expert = rv::envs::find_builtin("pendulum")->expert_program();
  OperatorRequest r{OperationKind::Mutation, 1, 0, 0, {{1, expert, 1.0, "", ""}}, 42};
  Proposal a = op.propose(r), b = op.propose(r);
  CHECK(a.program == b.program);
  CHECK(a.note == b.note);
  r.seed = 43;
  std::set<std::string> seen;
  for (uint64_t s = 0; s < 20; ++s) {
    r.seed = s;
    seen.insert(op.propose(r).program);
  }
  CHECK(seen.size() > 10);
}

TEST_CASE("offline operator: crossover takes components with the lets they read") {
  std::string a = "reward a for loop(speed: float, min_pos: float) {\n"
                  "    let t = 0.5\n"
                  "    component fast = exp(-abs(speed - 10.0) / t)\n"
                  "    component centre = -min_pos\n"
                  "}\n";
  std::string b = "reward b for loop(speed: float, distance: float) {\n"
                  "    let t = 2.0\n"
                  "    component gap = tanh(distance / t)\n"
                  "    component fast = -abs(speed - 9.0)\n"
                  "}\n";
  OfflineOperator op("loop", {});
  bool renamed = false, added = false;
  for (uint64_t s = 0; s < 40; ++s) {
    Proposal p = op.propose({OperationKind::Crossover, 1, 0, 0, {{1, a, 0.5, "", ""}, {2, b, 0.5, "", ""}}, s});
    REQUIRE(p.ok);
    CHECK(checks(p.program));
    if (p.program.find("gap = tanh(distance / t_b)") != std::string::npos) renamed = true;
    if (p.program.find("distance: float") != std::string::npos) added = true;
  }
  CHECK(renamed);  // b's `t` clashes with a's `t`
  CHECK(added);    // b's input came along
}
