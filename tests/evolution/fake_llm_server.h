// A fake OpenAI-compatible chat-completions server for the tests
// (cpp-httplib on 127.0.0.1, a port chosen by the system). It answers
// POST /v1/chat/completions from a script, one step per request (or from a
// function of the request, for a model that reads its prompt), and keeps
// every request body so tests can read what the operator sent. Replies can
// take the shapes of real servers (tests/data/llm/*.json), carry headers
// (Retry-After), come late, or stop halfway through the body.
#pragma once

#include <httplib.h>

#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace rv::evo::test {

struct ScriptStep {
  int status = 200;
  std::string content;            // the assistant message (status 200)
  std::string finish_reason = "stop";
  std::string raw;                // a raw body instead of a completion ("" = none)
  nlohmann::json shape;           // a completion body to fill in (<CONTENT>, <FINISH>); null: the default one
  std::vector<std::pair<std::string, std::string>> headers;
  int delay_ms = 0;               // wait before answering (a reply that never comes)
  int cut_after = -1;             // send only this many bytes of the body, then close the connection
};

ScriptStep reply(std::string content, std::string finish_reason = "stop");
ScriptStep http_error(int status);
ScriptStep never(int delay_ms = 5000);

// tests/data/llm/NAME.json
nlohmann::json load_fixture(const std::string& name);
// A completion in a server's recorded shape (`which`: "completion" or a
// variant such as "completion_without_usage").
ScriptStep fixture_reply(const nlohmann::json& fixture, std::string content, std::string finish_reason = "stop",
                         const std::string& which = "completion");
// One of a server's recorded error bodies (`errors.KEY`) with `status`.
ScriptStep fixture_error(const nlohmann::json& fixture, const std::string& key, int status);

class FakeLlmServer {
 public:
  using Responder = std::function<ScriptStep(const std::string& request_body)>;
  explicit FakeLlmServer(std::vector<ScriptStep> script);
  explicit FakeLlmServer(Responder responder);
  ~FakeLlmServer();
  std::string base_url() const;
  std::vector<std::string> requests();  // bodies, in order
  std::size_t remaining();
  int max_in_flight() const { return max_in_flight_; }  // requests being answered at once, at most

 private:
  void start();
  ScriptStep next(const std::string& body);

  httplib::Server server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mutex_;
  std::deque<ScriptStep> script_;
  Responder responder_;
  std::vector<std::string> requests_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> in_flight_{0}, max_in_flight_{0};
};

}  // namespace rv::evo::test
