// The paper's rewards, as translated in examples/paper/, against values the
// printed Python computes on the same inputs (tests/data/paper_rewards.json,
// made by tests/python/paper_rewards.py with Debian's numpy): same total and
// same components, by name, with both engines. Python and numpy round a few
// operations differently (numpy's own exp, BLAS dot in norm), so values are
// compared to a relative 1e-13; NaN and infinities must match exactly.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"
#include "tests/unit/runtime_test_support.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

double value_of(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    return s == "nan" ? std::nan("") : s == "inf" ? INFINITY : -INFINITY;
  }
  return v.get<double>();
}

// Slot array from named inputs; arrays shorter than the variable are padded with 0.
std::vector<double> slots_of(const Schema& schema, const nlohmann::json& inputs) {
  std::vector<double> slots(schema.slot_count, 0.0);
  for (const auto& [name, v] : inputs.items()) {
    const SchemaVariable* var = schema.find(name);
    REQUIRE_MESSAGE(var, name);
    if (v.is_array()) {
      REQUIRE(v.size() <= var->type.width());
      for (std::size_t i = 0; i < v.size(); ++i) slots[var->slot + i] = value_of(v[i]);
    } else {
      slots[var->slot] = value_of(v);
    }
  }
  return slots;
}

bool close(double got, double want, double& worst) {
  if (std::isnan(want) || std::isinf(want)) return same_value(got, want);
  double err = std::fabs(got - want) / std::max(1.0, std::fabs(want));
  worst = std::max(worst, err);
  return err <= 1e-13;
}

TEST_CASE("the paper's rewards match the printed Python on recorded inputs") {
  nlohmann::json data = nlohmann::json::parse(read_file(golden_dir().parent_path() / "data" / "paper_rewards.json"));
  int rewards = 0;
  double worst = 0;
  for (const auto& [name, cases] : data["rewards"].items()) {
    FrontendResult r = check_file((source_dir() / "examples" / "paper" / (name + ".rv")).string(),
                                  envs::builtin_schemas());
    REQUIRE_MESSAGE(r.ok(), name);
    const checked::Program& p = *r.checked;
    const Schema& schema = *envs::builtin_schemas().find(p.env);
    Interpreter interp(p);
    CompiledReward o0 = compile_reward(p, {OptLevel::O0});
    CompiledReward o2 = compile_reward(p, {OptLevel::O2});
    for (const nlohmann::json& c : cases) {
      std::vector<double> slots = slots_of(schema, c["inputs"]);
      std::vector<double> a(interp.output_count()), b(a.size()), d(a.size());
      interp.evaluate(slots, a);
      o0.evaluate(slots.data(), b.data());
      o2.evaluate(slots.data(), d.data());
      INFO(name << " inputs " << c["inputs"].dump());
      CHECK(close(a[0], value_of(c["total"]), worst));
      REQUIRE(c["components"].size() == p.components.size());
      for (std::size_t k = 0; k < p.components.size(); ++k) {
        const std::string& comp = p.components[k].name;
        REQUIRE_MESSAGE(c["components"].contains(comp), comp);
        CHECK_MESSAGE(close(a[1 + k], value_of(c["components"][comp]), worst), comp);
      }
      for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(same_value(a[k], b[k]));
        CHECK(same_value(a[k], d[k]));
      }
    }
    ++rewards;
  }
  CHECK(rewards == 10);
  MESSAGE("largest relative difference from Python: " << worst);
}

}  // namespace
}  // namespace rv::test
