// The chat client against the fake server and the recorded shapes of real
// servers: retries and Retry-After, timeouts, garbage, a connection closed
// mid-reply, missing usage, the request shape per model family and its
// adaptation to a refused parameter, the caps checked before every attempt,
// and the endpoint failing fast on a wrong key, model or host.
#include <doctest/doctest.h>

#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>

#include "evolution/llm/chat_client.h"
#include "evolution/llm/request_shape.h"
#include "evolution/llm/server_error.h"
#include "fake_llm_server.h"
#include "support.h"

using namespace rv::evo;
using namespace rv::evo::test;
using nlohmann::json;

namespace {

LlmSection fast_llm(const std::string& url, const std::string& model = "fake") {
  LlmSection l = fake_llm(url);
  l.model = model;
  l.timeout_seconds = 2;
  return l;
}

// Hooks that let every attempt through and keep it.
struct Recorded {
  std::vector<ChatAttempt> attempts;
  AttemptHooks hooks() {
    return {[](int64_t, int64_t) { return std::optional<std::string>(); },
            [this](const ChatAttempt& a) { attempts.push_back(a); }};
  }
};

const std::vector<ChatMessage> kHello{{"user", "hi"}};

json sent(const std::string& request) { return json::parse(request); }

}  // namespace

TEST_CASE("chat client: 429 and 500 are retried with backoff; every attempt is recorded") {
  FakeLlmServer server({http_error(429), http_error(500), reply("hello")});
  ChatClient client(fast_llm(server.base_url()), "secret");
  Recorded seen;
  ChatReply r = client.complete(kHello, 64, seen.hooks());
  CHECK(r.ok);
  CHECK(r.content == "hello");
  CHECK(r.finish_reason == "stop");
  CHECK(r.attempts == 3);
  REQUIRE(seen.attempts.size() == 3);
  CHECK(seen.attempts[0].http_status == 429);
  CHECK(seen.attempts[1].http_status == 500);
  CHECK(seen.attempts[2].http_status == 200);
  CHECK(seen.attempts[2].prompt_tokens == 100);
  CHECK(seen.attempts[2].completion_tokens == 20);
  CHECK(!seen.attempts[2].estimated);
  CHECK(seen.attempts[2].retry == 2);
  CHECK(sent(seen.attempts[0].request)["model"] == "fake");
  CHECK(sent(seen.attempts[0].request)["stream"] == false);
  CHECK(!client.fatal());
}

TEST_CASE("chat client: a reply that never comes times out; a 400 is not retried; garbage is reported") {
  ScriptStep garbage_body;
  garbage_body.raw = "not json at all";
  FakeLlmServer server({never(3000), http_error(400), garbage_body});
  LlmSection o = fast_llm(server.base_url());
  o.timeout_seconds = 0.3;
  o.retries = 0;
  Recorded seen;
  ChatClient client(o, "");
  ChatReply slow = client.complete(kHello, 64, seen.hooks());
  CHECK(!slow.ok);
  CHECK(slow.failure == ChatFailure::Network);
  CHECK(slow.error.find("Timeout") != std::string::npos);
  CHECK(seen.attempts.back().http_status == 0);
  CHECK(seen.attempts.back().estimated);  // the prompt was sent and may have been billed
  o.retries = 3;
  ChatClient again(o, "");
  ChatReply bad = again.complete(kHello, 64, seen.hooks());
  CHECK(!bad.ok);
  CHECK(bad.attempts == 1);
  CHECK(bad.failure == ChatFailure::Http);
  CHECK(bad.server.status == 400);
  CHECK(bad.server.message == "scripted");
  ChatReply garbage = again.complete(kHello, 64, seen.hooks());
  CHECK(!garbage.ok);
  CHECK(garbage.failure == ChatFailure::Malformed);
  CHECK(garbage.error == "the reply is not JSON");
}

TEST_CASE("chat client: a connection closed mid-reply is retried, and the cut attempt is recorded") {
  ScriptStep cut = reply("a long reply that never arrives whole");
  cut.cut_after = 40;
  FakeLlmServer server({cut, reply("whole")});
  ChatClient client(fast_llm(server.base_url()), "");
  Recorded seen;
  ChatReply r = client.complete(kHello, 64, seen.hooks());
  CHECK(r.ok);
  CHECK(r.content == "whole");
  REQUIRE(seen.attempts.size() == 2);
  CHECK(seen.attempts[0].http_status == 0);
  CHECK_MESSAGE(seen.attempts[0].error.find("closed before the whole reply arrived") != std::string::npos, seen.attempts[0].error);
}

TEST_CASE("chat client: Retry-After in seconds and as an HTTP date") {
  std::time_t now = 1765900000;
  CHECK(retry_after_seconds("7", now) == 7.0);
  CHECK(retry_after_seconds(" 1.5\r\n", now) == 1.5);
  char date[64];
  std::time_t later = now + 30;
  std::strftime(date, sizeof date, "%a, %d %b %Y %H:%M:%S GMT", std::gmtime(&later));
  CHECK(retry_after_seconds(date, now) == 30.0);
  CHECK(retry_after_seconds("Wed, 21 Oct 2015 07:28:00 GMT", now) == 0.0);  // in the past: at once
  CHECK(!retry_after_seconds("soon", now));
  // Served: the date form makes the client wait about a second, not its
  // own 10 ms backoff.
  std::time_t t = std::time(nullptr) + 2;
  std::strftime(date, sizeof date, "%a, %d %b %Y %H:%M:%S GMT", std::gmtime(&t));
  ScriptStep limited = http_error(429);
  limited.headers = {{"Retry-After", date}};
  FakeLlmServer server({limited, reply("ok")});
  LlmSection o = fast_llm(server.base_url());
  o.backoff_max_seconds = 5;
  ChatClient client(o, "");
  Recorded seen;
  auto start = std::chrono::steady_clock::now();
  ChatReply r = client.complete(kHello, 64, seen.hooks());
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(r.ok);
  CHECK(waited >= 0.9);
  CHECK(waited < 4.5);
}

TEST_CASE("chat client: the recorded shapes of OpenAI, vLLM, llama.cpp and Ollama") {
  for (const char* name : {"openai", "vllm", "llamacpp", "ollama"}) {
    CAPTURE(name);
    json f = load_fixture(name);
    FakeLlmServer server({fixture_reply(f, "```rv\nreward r for loop() {}\n```", "stop"),
                          fixture_reply(f, "cut off mid-", "length")});
    ChatClient client(fast_llm(server.base_url()), "");
    Recorded seen;
    ChatReply r = client.complete(kHello, 64, seen.hooks());
    REQUIRE(r.ok);
    CHECK(r.content.find("reward r for loop") != std::string::npos);
    CHECK(r.finish_reason == "stop");
    CHECK(!seen.attempts[0].estimated);
    CHECK(seen.attempts[0].prompt_tokens == f["completion"]["usage"]["prompt_tokens"].get<int64_t>());
    ChatReply cut = client.complete(kHello, 64, seen.hooks());
    CHECK(cut.finish_reason == "length");
  }
  json ollama = load_fixture("ollama");
  FakeLlmServer server({fixture_reply(ollama, "hello there", "stop", "completion_without_usage")});
  ChatClient client(fast_llm(server.base_url()), "");
  Recorded seen;
  std::vector<ChatMessage> messages{{"system", std::string(400, 'x')}, {"user", "hi"}};
  ChatReply r = client.complete(messages, 64, seen.hooks());
  REQUIRE(r.ok);
  CHECK(seen.attempts[0].estimated);
  CHECK(seen.attempts[0].prompt_tokens == 100 + 4 + 1 + 4);  // four characters a token, four per message
  CHECK(seen.attempts[0].completion_tokens == 3);
}

TEST_CASE("error bodies: the message, and the parameter a refusal names") {
  json openai = load_fixture("openai"), vllm = load_fixture("vllm"), llamacpp = load_fixture("llamacpp"),
       ollama = load_fixture("ollama");
  ServerError key = parse_server_error(401, openai["errors"]["401"].dump());
  CHECK(key.message.find("Incorrect API key") != std::string::npos);
  CHECK(key.code == "invalid_api_key");
  ServerError max = parse_server_error(400, openai["errors"]["400_max_tokens"].dump());
  CHECK(refused_parameter(max, {"temperature", "max_tokens"}) == "max_tokens");
  CHECK(wants_max_completion_tokens(max));
  ServerError temp = parse_server_error(400, openai["errors"]["400_temperature"].dump());
  CHECK(refused_parameter(temp, {"temperature", "max_completion_tokens"}) == "temperature");
  ServerError context = parse_server_error(400, openai["errors"]["400_context"].dump());
  CHECK(!refused_parameter(context, {"temperature", "max_tokens"}));
  ServerError flat = parse_server_error(404, vllm["errors"]["404"].dump());
  CHECK(flat.message == "The model `gpt-4` does not exist.");
  ServerError extra = parse_server_error(400, vllm["errors"]["400_parameter"].dump());
  CHECK(refused_parameter(extra, {"temperature", "max_tokens", "reasoning_effort"}) == "reasoning_effort");
  CHECK(!refused_parameter(parse_server_error(400, vllm["errors"]["400_context"].dump()), {"temperature", "max_tokens"}));
  CHECK(parse_server_error(503, llamacpp["errors"]["503"].dump()).message == "Loading model");
  CHECK(parse_server_error(404, ollama["errors"]["404"].dump()).message.find("not found, try pulling") !=
        std::string::npos);
  CHECK(parse_server_error(502, "<html><body>Bad gateway</body></html>").message.find("Bad gateway") !=
        std::string::npos);
}

TEST_CASE("request shapes: parameters are sent only when set, with each family's defaults") {
  LlmSection o;
  o.model = "o3-mini";
  RequestShape reasoning = resolve_shape(o);
  CHECK(reasoning.family == "openai-reasoning");
  json body = request_body(reasoning, json::array(), 100);
  CHECK(body["max_completion_tokens"] == 100);
  CHECK(!body.contains("max_tokens"));
  CHECK(!body.contains("temperature"));
  CHECK(!body.contains("top_p"));
  CHECK(!body.contains("seed"));
  CHECK(!body.contains("reasoning_effort"));
  for (const char* m : {"gpt-5", "gpt-5-mini", "openai/o4-mini", "o1"}) CHECK(model_family(m) == "openai-reasoning");
  for (const char* m : {"gpt-4", "gpt-4o", "gpt-4.1-mini"}) CHECK(model_family(m) == "openai-chat");
  for (const char* m : {"qwen2.5-coder:14b", "Qwen/Qwen2.5-Coder-32B-Instruct", "llama-3.1-8b", "omni"}) {
    CHECK(model_family(m) == "other");
  }
  o.model = "qwen2.5-coder:14b";
  o.top_p = 0.9;
  o.seed = 4;
  o.reasoning_effort = "low";
  o.extra = {{"top_k", 20}, {"temperature", 0.2}};
  json local = request_body(resolve_shape(o), json::array(), 50);
  CHECK(local["max_tokens"] == 50);
  CHECK(local["top_p"] == 0.9);
  CHECK(local["seed"] == 4);
  CHECK(local["reasoning_effort"] == "low");
  CHECK(local["top_k"] == 20);
  CHECK(local["temperature"] == 0.2);  // extra fields come last and win
  o.token_limit_field = "max_completion_tokens";
  CHECK(request_body(resolve_shape(o), json::array(), 50).contains("max_completion_tokens"));
}

TEST_CASE("chat client: a refused parameter is left out once, kept for the run, and reported") {
  json openai = load_fixture("openai");
  FakeLlmServer server({fixture_error(openai, "400_max_tokens", 400), fixture_error(openai, "400_temperature", 400),
                        reply("first"), reply("second")});
  LlmSection o = fast_llm(server.base_url(), "gpt-4o");
  o.temperature = 0.7;
  ChatClient client(o, "");
  std::vector<std::string> changes;
  client.on_adapt = [&](const std::string& change, const RequestShape&) { changes.push_back(change); };
  Recorded seen;
  ChatReply r = client.complete(kHello, 64, seen.hooks());
  REQUIRE(r.ok);
  CHECK(r.content == "first");
  REQUIRE(seen.attempts.size() == 3);
  CHECK(seen.attempts[0].adaptation.find("max_completion_tokens") != std::string::npos);
  CHECK(seen.attempts[1].adaptation == "left out `temperature`");
  json third = sent(seen.attempts[2].request);
  CHECK(third.contains("max_completion_tokens"));
  CHECK(!third.contains("max_tokens"));
  CHECK(!third.contains("temperature"));
  REQUIRE(changes.size() == 2);
  ChatReply next = client.complete(kHello, 64, seen.hooks());  // the next request starts adapted
  CHECK(next.ok);
  CHECK(!sent(seen.attempts.back().request).contains("temperature"));
  RequestShape restored = resolve_shape(o);
  apply_adaptations(restored, adaptations_json(client.shape()));
  CHECK(!request_body(restored, json::array(), 1).contains("temperature"));
  CHECK(request_body(restored, json::array(), 1).contains("max_completion_tokens"));
}

TEST_CASE("chat client: the caps are asked before every attempt, retries included") {
  FakeLlmServer server({http_error(500), http_error(500), reply("never reached")});
  ChatClient client(fast_llm(server.base_url()), "");
  int allowed = 2;
  std::vector<ChatAttempt> seen;
  AttemptHooks hooks{[&](int64_t prompt, int64_t room) -> std::optional<std::string> {
                       CHECK(prompt > 0);
                       CHECK(room == 64);
                       if (allowed-- > 0) return std::nullopt;
                       return std::string("the cap");
                     },
                     [&](const ChatAttempt& a) { seen.push_back(a); }};
  ChatReply r = client.complete(kHello, 64, hooks);
  CHECK(!r.ok);
  CHECK(r.failure == ChatFailure::Budget);
  CHECK(r.error == "the cap");
  CHECK(seen.size() == 2);
  CHECK(server.requests().size() == 2);
}

TEST_CASE("chat client: a wrong key, model or host fails the endpoint at once; a repeated error after a few") {
  json openai = load_fixture("openai");
  for (const auto& [key, status] : std::vector<std::pair<std::string, int>>{{"401", 401}, {"403", 403}, {"404", 404}}) {
    CAPTURE(key);
    FakeLlmServer server({fixture_error(openai, key, status), reply("unused")});
    LlmSection o = fast_llm(server.base_url());
    o.api_key_env = "MY_KEY";
    ChatClient client(o, "sk-wrong");
    Recorded seen;
    ChatReply r = client.complete(kHello, 64, seen.hooks());
    CHECK(!r.ok);
    REQUIRE(client.fatal());
    CHECK(client.fatal()->status == status);
    CHECK(client.fatal()->message == parse_server_error(status, openai["errors"][key].dump()).message);
    CHECK(client.fatal()->url == server.base_url() + "/chat/completions");
    CHECK(client.fatal()->hint.find(status == 404 ? "llm.model" : "$MY_KEY") != std::string::npos);
    ChatReply later = client.complete(kHello, 64, seen.hooks());
    CHECK(later.failure == ChatFailure::Stopped);
    CHECK(seen.attempts.size() == 1);  // nothing more was sent
  }
  json vllm = load_fixture("vllm");
  FakeLlmServer repeated({fixture_error(vllm, "400_context", 400), reply("a success resets the count"),
                          fixture_error(vllm, "400_context", 400), fixture_error(vllm, "400_context", 400),
                          fixture_error(vllm, "400_context", 400)});
  ChatClient client(fast_llm(repeated.base_url()), "");
  Recorded seen;
  for (int k = 0; k < 4; ++k) {
    client.complete(kHello, 64, seen.hooks());
    CHECK(!client.fatal());
  }
  client.complete(kHello, 64, seen.hooks());
  REQUIRE(client.fatal());
  CHECK(client.fatal()->hint.find("3 requests in a row") != std::string::npos);
  LlmSection nowhere = fast_llm("http://127.0.0.1:9/v1");  // the discard port: nothing listens
  nowhere.retries = 1;
  ChatClient gone(nowhere, "");
  ChatReply r = gone.complete(kHello, 64, seen.hooks());
  CHECK(r.failure == ChatFailure::Unreachable);
  CHECK(r.attempts == 2);
  REQUIRE(gone.fatal());
  CHECK(gone.fatal()->status == 0);
  CHECK(gone.fatal()->hint.find("llm.base_url") != std::string::npos);
}
