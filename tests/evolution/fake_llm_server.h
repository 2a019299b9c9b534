// A fake OpenAI-compatible chat-completions server for the tests
// (cpp-httplib on 127.0.0.1, a port chosen by the system). It answers
// POST /v1/chat/completions from a script, one step per request, and keeps
// every request body so tests can read what the operator sent.
#pragma once

#include <httplib.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rv::evo::test {

struct ScriptStep {
  int status = 200;
  std::string content;      // the assistant message (status 200)
  std::string raw;          // a raw body instead of a completion ("" = none)
  int delay_ms = 0;         // wait before answering (a reply that never comes)
};

ScriptStep reply(std::string content);
ScriptStep http_error(int status);
ScriptStep never(int delay_ms = 5000);

class FakeLlmServer {
 public:
  explicit FakeLlmServer(std::vector<ScriptStep> script);
  ~FakeLlmServer();
  std::string base_url() const;
  std::vector<std::string> requests();  // bodies, in order
  std::size_t remaining();

 private:
  httplib::Server server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mutex_;
  std::deque<ScriptStep> script_;
  std::vector<std::string> requests_;
  std::atomic<bool> stopping_{false};
};

}  // namespace rv::evo::test
