// The expert reward programs (envs/<name>/expert.rv), checked by the front
// end, compiled by the JIT and evaluated on the variables of recorded steps,
// equal the C++ expert reward of each environment (and the interpreter gives
// the same bits); where the environment's own reward is the expert reward
// (all but the humanoid, whose own reward is v4's), that too. The programs
// are also the files `revolvec check` sees.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "envs/baseline_policy.h"
#include "envs/core/trajectory.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"

namespace rv::envs {
namespace {

TEST_CASE("expert.rv evaluated on recorded steps equals the C++ expert reward") {
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    CAPTURE(e.name());
    FrontendResult checked = check_text(e.name() + "/expert.rv", e.expert_program(),
                                        builtin_schemas());
    REQUIRE_MESSAGE(checked.ok(), render_text(checked.diags.sorted(), &*checked.source, e.name()));
    const checked::Program& program = *checked.checked;
    CHECK(program.env == e.name());
    CompiledReward jit = compile_reward(program);
    Interpreter interp(program);
    std::vector<double> out(jit.output_count()), ref(jit.output_count());
    std::unique_ptr<Env> env = e.make_env();
    bool scripted = e.has_scripted_policy();
    Policy policy = make_baseline_policy(scripted ? "scripted" : "random", *env, 5);
    Trajectory t = record_episode(*env, 5, policy, 200);
    std::unique_ptr<Env> replay = e.make_env();
    replay->reset(t.seed);
    int compared = 0;
    double lo = 1e300, hi = -1e300;
    for (std::size_t r = 1; r < t.records(); ++r) {
      replay->step(t.action(r));
      std::span<const double> vars = t.variables_at(r);
      jit.evaluate(vars.data(), out.data());
      interp.evaluate(vars, ref);
      CHECK(std::memcmp(out.data(), ref.data(), out.size() * sizeof(double)) == 0);
      double program_value = out[0];
      double cpp = replay->expert_reward();
      CHECK(program_value == doctest::Approx(cpp).epsilon(1e-12));
      // the environment's own reward is env_reward.rv where the folder has one, else the expert reward
      std::vector<double> own(e.programs().env_reward->output_count());
      e.programs().env_reward->evaluate(vars.data(), own.data());
      CHECK(t.rewards[r] == doctest::Approx(own[0]).epsilon(1e-12));
      lo = std::min(lo, cpp), hi = std::max(hi, cpp);
      ++compared;
    }
    CHECK(compared >= 10);
    if (program.components.size() > 1) CHECK(hi > lo);  // the steps exercise the reward, not one constant
  }
}

}  // namespace
}  // namespace rv::envs
