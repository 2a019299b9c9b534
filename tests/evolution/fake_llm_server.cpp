#include "fake_llm_server.h"

#include <chrono>
#include <nlohmann/json.hpp>

namespace rv::evo::test {

ScriptStep reply(std::string content) { return {200, std::move(content), "", 0}; }
ScriptStep http_error(int status) { return {status, "", "{\"error\": {\"message\": \"scripted\"}}", 0}; }
ScriptStep never(int delay_ms) { return {200, "too late", "", delay_ms}; }

FakeLlmServer::FakeLlmServer(std::vector<ScriptStep> script) : script_(script.begin(), script.end()) {
  server_.Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
    ScriptStep step;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back(req.body);
      if (script_.empty()) {
        step = http_error(500);
      } else {
        step = script_.front();
        script_.pop_front();
      }
    }
    for (int waited = 0; waited < step.delay_ms && !stopping_; waited += 20) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    res.status = step.status;
    if (!step.raw.empty()) {
      res.set_content(step.raw, "application/json");
      return;
    }
    nlohmann::json body{{"id", "fake"}, {"object", "chat.completion"},
                        {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", step.content}}},
                                      {"finish_reason", "stop"}}}},
                        {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 20}, {"total_tokens", 120}}}};
    res.set_content(body.dump(), "application/json");
  });
  port_ = server_.bind_to_any_port("127.0.0.1");
  thread_ = std::thread([this] { server_.listen_after_bind(); });
}

FakeLlmServer::~FakeLlmServer() {
  stopping_ = true;
  server_.stop();
  thread_.join();
}

std::string FakeLlmServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

std::vector<std::string> FakeLlmServer::requests() {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

std::size_t FakeLlmServer::remaining() {
  std::lock_guard<std::mutex> lock(mutex_);
  return script_.size();
}

}  // namespace rv::evo::test
