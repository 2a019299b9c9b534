// The LLM client and operator against the fake server: retries on 429 and
// 500 with backoff, a reply that never comes (timeout), the repair loop on
// unknown variables, type errors and replies without a code block, a
// program that never checks, the call cap, what is stored per call, and
// that every prompt renders.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "envs/registry.h"
#include "evolution/llm/chat_client.h"
#include "evolution/llm/llm_operator.h"
#include "evolution/llm/prompt_library.h"
#include "evolution/llm/reply_program.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;

namespace {

const char* kGood =
    "Here is the reward.\n```rv\nreward keep_up for pendulum(pole_angle: float) {\n"
    "    let angle_temp = 0.1\n    component upright = exp(-abs(pole_angle) / angle_temp)\n}\n```\n";
const char* kUnknownVariable =
    "```rv\nreward r for pendulum(pole_angel: float) {\n    component upright = -abs(pole_angel)\n}\n```";
const char* kTypeError =
    "```rv\nreward r for pendulum(pole_angle: float) {\n    component upright = -abs(pole_angle) + true\n}\n```";
const char* kNoBlock = "I would reward the pole for staying upright, for example with exp(-|angle|).";

LlmSection fast_llm(const std::string& url) {
  LlmSection l;
  l.base_url = url;
  l.model = "fake";
  l.api_key_env = "";
  l.timeout_seconds = 2;
  l.retries = 3;
  l.backoff_seconds = 0.01;
  l.backoff_max_seconds = 0.05;
  return l;
}

struct OperatorFixture {
  std::string dir = temp_dir("llm_operator");
  RunConfig config;
  RunDb db = RunDb::create(dir + "/run.db", "");
  explicit OperatorFixture(const std::string& url) {
    config.run.env = "pendulum";
    config.op = OperatorKind::Llm;
    config.llm = fast_llm(url);
  }
};

std::string last_user_message(const std::string& request) {
  nlohmann::json j = nlohmann::json::parse(request);
  return j["messages"].back()["content"].get<std::string>();
}

}  // namespace

TEST_CASE("chat client: 429 and 500 are retried with backoff; every attempt is recorded") {
  FakeLlmServer server({http_error(429), http_error(500), reply("hello")});
  std::vector<ChatAttempt> seen;
  ChatClient client(fast_llm(server.base_url()), "secret", [&](const ChatAttempt& a) { seen.push_back(a); });
  ChatReply r = client.complete({{"user", "hi"}});
  CHECK(r.ok);
  CHECK(r.content == "hello");
  CHECK(r.attempts == 3);
  REQUIRE(seen.size() == 3);
  CHECK(seen[0].http_status == 429);
  CHECK(seen[1].http_status == 500);
  CHECK(seen[2].http_status == 200);
  CHECK(seen[2].prompt_tokens == 100);
  CHECK(seen[2].completion_tokens == 20);
  CHECK(seen[2].retry == 2);
  CHECK(seen[0].request.find("\"model\":\"fake\"") != std::string::npos);
}

TEST_CASE("chat client: a reply that never comes times out; 400 is not retried; garbage is reported") {
  FakeLlmServer server({never(3000), http_error(400), {200, "", "not json at all", 0}});
  LlmSection o = fast_llm(server.base_url());
  o.timeout_seconds = 0.3;
  o.retries = 0;
  std::vector<ChatAttempt> seen;
  ChatClient client(o, "", [&](const ChatAttempt& a) { seen.push_back(a); });
  ChatReply slow = client.complete({{"user", "hi"}});
  CHECK(!slow.ok);
  CHECK(slow.error.find("Timeout") != std::string::npos);
  CHECK(seen.back().http_status == 0);
  o.retries = 3;
  ChatClient again(o, "", [&](const ChatAttempt& a) { seen.push_back(a); });
  ChatReply bad = again.complete({{"user", "hi"}});
  CHECK(!bad.ok);
  CHECK(bad.attempts == 1);
  CHECK(bad.error.find("HTTP 400") != std::string::npos);
  ChatReply garbage = again.complete({{"user", "hi"}});
  CHECK(!garbage.ok);
  CHECK(garbage.error == "the reply is not JSON");
}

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
}

TEST_CASE("prompts: every prompt renders for every environment and feedback mode") {
  std::string program(rv::envs::find_env("loop")->expert_program);
  for (const rv::envs::EnvEntry& e : rv::envs::env_registry()) {
    for (FeedbackMode m : {FeedbackMode::Auto, FeedbackMode::Human}) {
      std::string sys = system_prompt(std::string(e.name), m);
      CHECK(sys.find("{{") == std::string::npos);
      CHECK(sys.find("`sum(v)`") == std::string::npos);  // the card is plain text
      CHECK(sys.find(std::string(e.task.title)) != std::string::npos);
      for (OperationKind k : {OperationKind::Init, OperationKind::Mutation, OperationKind::Crossover}) {
        OperatorRequest r{k, 1, 0, 0, {{1, program, 0.8, "Needs improvement: smooth steering.", ""},
                                       {2, program, 0.5, "", ""}}, 1};
        std::string u = operation_prompt(r, m);
        CHECK(u.find("{{") == std::string::npos);
        if (k != OperationKind::Init) CHECK(u.find("reward expert_loop for loop(") != std::string::npos);
      }
    }
  }
  CHECK(system_prompt("loop", FeedbackMode::Auto).find("Eq. 2") != std::string::npos);
  CHECK(system_prompt("loop", FeedbackMode::Human).find("Eq. 2") == std::string::npos);
  CHECK(variables_text("pendulum").find("`pole_angle: float` (rad) [part of `observation`, from element 1]") !=
        std::string::npos);
  CHECK_THROWS_WITH(render_template("{{nope}}", {}), doctest::Contains("{{nope}}"));
  CHECK(extract_program("text\n```python\nx\n```\n```rv\nreward a for loop() {}\n```") == "reward a for loop() {}\n");
  CHECK(judge_reply("```rv\nreward a for driving(speed: float) {\n component c = speed\n}\n```", "loop").problem.find(
            "written for `driving`") != std::string::npos);
}
