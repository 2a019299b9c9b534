// The LLM operator against the fake server: the repair loop on unknown
// variables, type errors and replies without a program; a program that
// never checks; a reply cut off at the token limit (told so, and given more
// room); a reply that echoes its parent; mislabelled fences; a program the
// run already has; the caps, counted per HTTP attempt, and cost; what is
// stored per call; Eureka's reflection conversation; and the prompts.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "envs/registry.h"
#include "evolution/feedback/stats_text.h"
#include "evolution/llm/llm_operator.h"
#include "evolution/llm/prompt_library.h"
#include "evolution/llm/reply_program.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;
using nlohmann::json;

namespace {

const char* kGoodProgram =
    "reward keep_up for pendulum(pole_angle: float) {\n"
    "    let angle_temp = 0.1\n    component upright = exp(-abs(pole_angle) / angle_temp)\n}\n";
const std::string kGood = std::string("Here is the reward.\n```rv\n") + kGoodProgram + "```\n";
const char* kOtherProgram =
    "reward centre for pendulum(cart_position: float) {\n    component centred = -abs(cart_position)\n}\n";
const char* kUnknownVariable =
    "```rv\nreward r for pendulum(pole_angel: float) {\n    component upright = -abs(pole_angel)\n}\n```";
const char* kTypeError =
    "```rv\nreward r for pendulum(pole_angle: float) {\n    component upright = -abs(pole_angle) + true\n}\n```";
const char* kNoBlock = "I would reward the pole for staying upright, for example with exp(-|angle|).";

struct OperatorFixture {
  std::string dir = temp_dir("llm_operator");
  RunConfig config;
  RunDb db = RunDb::create(dir + "/run.db", "");
  explicit OperatorFixture(const std::string& url) {
    config.run.task = "pendulum";
    config.op = OperatorKind::Llm;
    config.llm = fake_llm(url);
  }
};

json request_json(const std::string& request) { return json::parse(request); }

std::string last_user_message(const std::string& request) {
  return request_json(request)["messages"].back()["content"].get<std::string>();
}

OperatorRequest mutation_of(const std::string& parent, int slot = 0) {
  return {OperationKind::Mutation, 1, slot, 0, {{1, parent, 0.5, "", ""}}, 1};
}

}  // namespace

TEST_CASE("llm operator: the repair loop fixes unknown variables, type errors and missing code blocks") {
  FakeLlmServer server({reply(kUnknownVariable), reply(kGood), reply(kTypeError), reply(kGood), reply(kNoBlock),
                        reply(kGood), reply(kGood)});
  OperatorFixture f(server.base_url());
  LlmOperator op(f.config, f.db, "");
  for (int slot = 0; slot < 3; ++slot) {
    Proposal p = op.propose({OperationKind::Init, 0, slot, 0, {}, 1});
    REQUIRE_MESSAGE(p.ok, p.diagnostics);
    CHECK(p.compiled_first_try == false);
    CHECK(p.repair_rounds == 1);
    CHECK(p.llm_calls == 2);
    CHECK(p.program.find("reward keep_up for pendulum") != std::string::npos);
    CHECK(!p.key.empty());
  }
  std::vector<std::string> req = server.requests();
  REQUIRE(req.size() == 6);
  CHECK(last_user_message(req[1]).find("RV1002") != std::string::npos);
  CHECK(last_user_message(req[1]).find("pole_angle") != std::string::npos);  // the suggestion
  CHECK(last_user_message(req[3]).find("RV2001") != std::string::npos);
  CHECK(last_user_message(req[5]).find("no program") != std::string::npos);
  Proposal first = op.propose({OperationKind::Init, 0, 3, 0, {}, 1});
  CHECK(first.compiled_first_try == true);
  std::vector<LlmCallRecord> calls = f.db.llm_calls(0, 0, 0);
  REQUIRE(calls.size() == 2);
  CHECK(calls[0].purpose == "init");
  CHECK(calls[1].purpose == "repair 1");
  CHECK(calls[1].response.find("keep_up") != std::string::npos);
  CHECK(calls[1].finish_reason == "stop");
  CHECK(calls[1].latency_ms > 0);
  CHECK(f.db.llm_token_count() == 7 * 120);
}

TEST_CASE("llm operator: a program that never checks fails with its diagnostics; the call cap stops the run") {
  FakeLlmServer server({reply(kTypeError), reply(kTypeError), reply(kTypeError), reply(kGood)});
  OperatorFixture f(server.base_url());
  f.config.llm.max_calls = 4;
  LlmOperator op(f.config, f.db, "");
  Proposal p = op.propose({OperationKind::Init, 0, 0, 0, {}, 1});
  CHECK(!p.ok);
  CHECK(p.repair_rounds == 2);
  CHECK(p.diagnostics.find("RV2001") != std::string::npos);
  Proposal q = op.propose({OperationKind::Init, 0, 0, 1, {}, 1});
  CHECK(q.ok);
  Proposal r = op.propose({OperationKind::Init, 0, 1, 0, {}, 1});
  CHECK(!r.ok);
  CHECK(r.budget_exhausted);
  CHECK(r.diagnostics.find("llm.max_calls is 4") != std::string::npos);
  CHECK(server.requests().size() == 4);
}

TEST_CASE("llm operator: retries count against the call cap exactly") {
  FakeLlmServer server({http_error(500), http_error(500), http_error(500), reply(kGood)});
  OperatorFixture f(server.base_url());
  f.config.llm.max_calls = 3;
  LlmOperator op(f.config, f.db, "");
  Proposal p = op.propose({OperationKind::Init, 0, 0, 0, {}, 1});
  CHECK(p.budget_exhausted);
  CHECK(server.requests().size() == 3);
  CHECK(f.db.llm_call_count() == 3);
  CHECK(p.llm_calls == 3);
}

TEST_CASE("llm operator: a reply cut off at the token limit is told so and the next request gets more room") {
  std::string cut = "Let me explain at length first. ```rv\nreward keep_up for pendulum(pole_angle: float) {\n    let";
  FakeLlmServer server({reply(cut, "length"), reply("", "length"), reply(kGood)});
  OperatorFixture f(server.base_url());
  f.config.llm.max_tokens = 1000;
  f.config.llm.max_tokens_cap = 3000;
  f.config.llm.repair_rounds = 2;
  LlmOperator op(f.config, f.db, "");
  Proposal p = op.propose({OperationKind::Init, 0, 0, 0, {}, 1});
  REQUIRE_MESSAGE(p.ok, p.diagnostics);
  std::vector<std::string> req = server.requests();
  REQUIRE(req.size() == 3);
  CHECK(request_json(req[0])["max_tokens"] == 1000);
  CHECK(request_json(req[1])["max_tokens"] == 2000);
  CHECK(request_json(req[2])["max_tokens"] == 3000);  // doubled, up to the cap
  CHECK(last_user_message(req[1]).find("cut off at the token limit (1000 tokens)") != std::string::npos);
  CHECK(last_user_message(req[1]).find("no program") == std::string::npos);
  CHECK(f.db.llm_calls(0, 0, 0)[0].finish_reason == "length");
}

TEST_CASE("llm operator: a reply that quotes its parent yields the new program; only the parent is a copy") {
  std::string quoting = std::string("Your program was:\n```rv\n") + kOtherProgram + "```\nI change one component:\n```rv\n" +
                        "reward centre for pendulum(cart_position: float) {\n    component centred = -(cart_position ** 2)\n}\n```\n";
  std::string echo = std::string("Here it is again:\n```rv\n# unchanged\n") + kOtherProgram + "```";
  FakeLlmServer server({reply(quoting), reply(echo), reply(kGood)});
  OperatorFixture f(server.base_url());
  LlmOperator op(f.config, f.db, "");
  Proposal p = op.propose(mutation_of(kOtherProgram));
  REQUIRE(p.ok);
  CHECK(p.program.find("cart_position ** 2") != std::string::npos);
  CHECK(p.compiled_first_try == true);
  Proposal q = op.propose(mutation_of(kOtherProgram, 1));
  REQUIRE(q.ok);
  CHECK(q.repair_rounds == 1);
  CHECK(last_user_message(server.requests()[2]).find("a copy of a program you were given") != std::string::npos);
}

TEST_CASE("llm operator: fences labelled python or rust, or not at all, are read when they hold a program") {
  for (const char* tag : {"python", "rust", ""}) {
    CAPTURE(tag);
    std::string mislabelled = std::string("```") + tag + "\n" + kGoodProgram + "```\n";
    CHECK(candidate_programs(mislabelled).size() == 1);
  }
  CHECK(candidate_programs("```python\ndef compute_reward(x):\n    return x\n```").empty());
  ReplyContext rc{"pendulum", {}, "stop", 100};
  CHECK(judge_reply(std::string("```python\n") + kGoodProgram + "```", rc).ok());
  ReplyVerdict wrong = judge_reply("```rv\nreward a for driving(speed: float) {\n component c = speed\n}\n```", rc);
  CHECK(wrong.problem.find("written for `driving`") != std::string::npos);
  // The last program that checks is the answer.
  std::string two = std::string("```rv\n") + kOtherProgram + "```\nor better:\n```rv\n" + kGoodProgram + "```";
  CHECK(judge_reply(two, rc).program.find("keep_up") != std::string::npos);
}

TEST_CASE("llm operator: a program the run already has is asked for again, and counted") {
  FakeLlmServer server({reply(kGood), reply(std::string("```rv\n") + kOtherProgram + "```")});
  OperatorFixture f(server.base_url());
  Individual earlier;
  earlier.program = kGoodProgram;
  earlier.status = Status::Rated;
  earlier.fitness = 0.75;
  earlier.generation = 0;
  earlier.id = f.db.insert(earlier);
  ProgramIndex known;
  known.add(*program_key_of(kGoodProgram), earlier.id);
  LlmOperator op(f.config, f.db, "");
  OperatorRequest r{OperationKind::Init, 1, 0, 0, {}, 1};
  r.known = &known;
  Proposal p = op.propose(r);
  REQUIRE(p.ok);
  CHECK(p.duplicates == 1);
  CHECK(p.program.find("reward centre") != std::string::npos);
  std::string repair = last_user_message(server.requests()[1]);
  CHECK(repair.find("the same as individual 1 of this run (generation 0, rated, fitness 0.75)") != std::string::npos);
  CHECK(known.find(p.key) == 0);  // claimed for this proposal until the loop stores it
}

TEST_CASE("llm operator: cost per call from the prices, and the cost cap counts the worst case") {
  FakeLlmServer server({reply(kGood), reply(kGood)});
  OperatorFixture f(server.base_url());
  f.config.llm.price_per_million_input = 2.0;
  f.config.llm.price_per_million_output = 8.0;
  f.config.llm.max_tokens = 1000;
  LlmOperator op(f.config, f.db, "");
  Proposal p = op.propose({OperationKind::Init, 0, 0, 0, {}, 1});
  REQUIRE(p.ok);
  double one = (100 * 2.0 + 20 * 8.0) / 1e6;
  CHECK(p.llm_cost == doctest::Approx(one));
  CHECK(f.db.llm_calls(0, 0, 0)[0].cost == doctest::Approx(one));
  CHECK(total_usage(f.db.llm_usage()).cost == doctest::Approx(one));
  // A second request may take its whole room (1000 completion tokens, 0.008): over a cap of 0.005 it is not sent.
  f.config.llm.max_cost = 0.005;
  LlmOperator capped(f.config, f.db, "");
  Proposal q = capped.propose({OperationKind::Init, 0, 1, 0, {}, 1});
  CHECK(q.budget_exhausted);
  CHECK(q.diagnostics.find("llm.max_cost") != std::string::npos);
  CHECK(server.requests().size() == 1);
}

TEST_CASE("eureka: the reflection is a conversation on the best program, asking for a whole new one") {
  std::string stats = R"({"steps": 1000, "episodes": 4, "outputs": {"total": {"run": {"min": 0, "mean": 0.5, "max": 1},
      "checkpoints": [{"episodes": 2, "steps": 500, "mean_episode_sum": 100, "step": {"min": 0, "mean": 0.5, "max": 1}}]}}})";
  OperatorRequest r{OperationKind::Reflection, 2, 0, 0, {{5, kGoodProgram, 0.62, "", stats}}, 1};
  std::vector<ChatMessage> turns = conversation("pendulum", r, FeedbackMode::Auto);
  REQUIRE(turns.size() == 4);
  CHECK(turns[0].role == "system");
  CHECK(turns[1].role == "user");
  CHECK(turns[1].content == operation_prompt({OperationKind::Init, 2, 0, 0, {}, 1}, FeedbackMode::Auto));
  CHECK(turns[2].role == "assistant");
  CHECK(turns[2].content.find("reward keep_up") != std::string::npos);
  CHECK(turns[3].content.find("Fitness: 0.62") != std::string::npos);
  CHECK(turns[3].content.find("the whole new program") != std::string::npos);
  CHECK(turns[3].content.find("changing one component") == std::string::npos);
  std::vector<ChatMessage> mutation = conversation("pendulum", mutation_of(kGoodProgram), FeedbackMode::Auto);
  REQUIRE(mutation.size() == 2);
  CHECK(mutation[1].content.find("by changing one component only") != std::string::npos);
  std::string human = operation_prompt({OperationKind::Reflection, 2, 0, 0, {{5, kGoodProgram, 1530, "Needs "
                                        "improvement: smooth steering.", stats}}, 1}, FeedbackMode::Human);
  CHECK(human.find("Rating: 1530") != std::string::npos);
  CHECK(human.find("smooth steering") != std::string::npos);
}

TEST_CASE("prompts: every prompt renders for every environment, feedback mode and operation") {
  std::string program = rv::envs::find_builtin("loop")->expert_program();
  for (const auto& task : rv::envs::builtin_tasks()) {
    const rv::envs::Task& e = *task;
    for (FeedbackMode m : {FeedbackMode::Auto, FeedbackMode::Human}) {
      std::string sys = system_prompt(e.name(), m);
      CHECK(sys.find("{{") == std::string::npos);
      CHECK(sys.find("`sum(v)`") == std::string::npos);  // the card is plain text
      CHECK(sys.find(e.info().title) != std::string::npos);
      for (OperationKind k : {OperationKind::Init, OperationKind::Mutation, OperationKind::Crossover,
                              OperationKind::Reflection}) {
        OperatorRequest r{k, 1, 0, 0, {{1, program, 0.8, "Needs improvement: smooth steering.", ""},
                                       {2, program, 0.5, "", ""}}, 1};
        std::string u = operation_prompt(r, m);
        CHECK(u.find("{{") == std::string::npos);
        if (k == OperationKind::Mutation || k == OperationKind::Crossover) {
          CHECK(u.find("reward expert_loop for loop(") != std::string::npos);
        }
      }
    }
  }
  CHECK(variables_text("pendulum").find("`pole_angle: float` (rad) [part of `observation`, from element 1]") !=
        std::string::npos);
  CHECK_THROWS_WITH(render_template("{{nope}}", {}), doctest::Contains("{{nope}}"));
}

TEST_CASE("prompts: the fitness formula is stated only when asked, as the paper's prompts do not") {
  PromptsSection shown;
  shown.show_fitness_definition = true;
  CHECK(system_prompt("loop", FeedbackMode::Auto).find("Eq. 2") == std::string::npos);
  CHECK(system_prompt("loop", FeedbackMode::Auto).find("fitness score that reflects") != std::string::npos);
  CHECK(system_prompt("loop", FeedbackMode::Auto, shown).find("Eq. 2") != std::string::npos);
  CHECK(system_prompt("loop", FeedbackMode::Human, shown).find("Eq. 2") == std::string::npos);
  CHECK(auto_feedback_text(0.5, "", "").find("fitness function") == std::string::npos);
  CHECK(auto_feedback_text(0.5, "Eq. 2: ...", "").find("Eq. 2") != std::string::npos);
}

TEST_CASE("component statistics: a table per checkpoint, and the hardly-moves flag at its threshold") {
  auto checkpoint = [](int episodes, int steps, double lo, double mean, double hi) {
    return json{{"episodes", episodes}, {"steps", steps}, {"mean_episode_sum", mean * 100},
                {"step", {{"min", lo}, {"mean", mean}, {"max", hi}, {"count", 100}}}};
  };
  json moving = {{"run", {{"min", 0.0}, {"mean", 0.5}, {"max", 1.0}}},
                 {"checkpoints", {checkpoint(10, 1000, 0, 0.2, 0.9), checkpoint(20, 3000, 0, 0.6, 1.0)}}};
  json still = {{"run", {{"min", 0.9}, {"mean", 0.95}, {"max", 1.0}}},
                {"checkpoints", {checkpoint(10, 1000, 0.9, 0.95, 1.0), checkpoint(20, 3000, 0.9, 0.97, 1.0)}}};
  json stats = {{"steps", 3000}, {"episodes", 20}, {"outputs", {{"total", moving}, {"speed", moving}, {"alive", still}}}};
  std::string text = component_stats_text(stats.dump(), {8, 0.05});
  CHECK(text.find("episode length") != std::string::npos);
  CHECK(text.find("      100       200") != std::string::npos);  // 1000 steps / 10 episodes, then 2000 / 10
  CHECK(text.find("step mean") != std::string::npos);
  CHECK(text.find("- alive:") != std::string::npos);
  CHECK(movement_share(stats.dump(), "alive") == doctest::Approx(0.02));
  CHECK(movement_share(stats.dump(), "speed") == doctest::Approx(0.4));
  std::size_t alive = text.find("- alive:"), flag = text.find("hardly moves");
  CHECK(flag > alive);
  CHECK(text.find("changes by 2.0% of its size over training (threshold 5%)") != std::string::npos);
  CHECK(text.find("hardly moves", flag + 1) == std::string::npos);  // speed moves
  CHECK(component_stats_text(stats.dump(), {8, 0.01}).find("hardly moves") == std::string::npos);
}

TEST_CASE("component statistics: a success output is given as the share of steps it held") {
  json rare = {{"run", {{"min", 0.0}, {"mean", 0.125}, {"max", 1.0}}}, {"checkpoints", json::array()}};
  json total = {{"run", {{"min", -1.0}, {"mean", 0.0}, {"max", 1.0}}}, {"checkpoints", json::array()}};
  json stats = {{"steps", 800}, {"episodes", 4}, {"outputs", {{"total", total}, {"success", rare}}}};
  std::string text = component_stats_text(stats.dump(), {8, 0.05});
  CHECK(text.find("- success:") != std::string::npos);
  CHECK(text.find("-> success: true on 12.5% of the steps over the run") != std::string::npos);
  CHECK(text.find("hardly moves") == std::string::npos);
}
