#include "fake_llm_server.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rv::evo::test {

namespace {

using nlohmann::json;

json default_shape() {
  return {{"id", "fake"}, {"object", "chat.completion"},
          {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", "<CONTENT>"}}},
                        {"finish_reason", "<FINISH>"}}}},
          {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 20}, {"total_tokens", 120}}}};
}

// The shape with its placeholders replaced.
json fill(const json& shape, const std::string& content, const std::string& finish) {
  if (shape.is_string()) {
    if (shape == "<CONTENT>") return content;
    if (shape == "<FINISH>") return finish;
    return shape;
  }
  if (shape.is_array()) {
    json out = json::array();
    for (const json& e : shape) out.push_back(fill(e, content, finish));
    return out;
  }
  if (shape.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : shape.items()) out[k] = fill(v, content, finish);
    return out;
  }
  return shape;
}

std::string body_of(const ScriptStep& step) {
  if (!step.raw.empty()) return step.raw;
  return fill(step.shape.is_null() ? default_shape() : step.shape, step.content, step.finish_reason).dump();
}

}  // namespace

ScriptStep reply(std::string content, std::string finish_reason) {
  ScriptStep s;
  s.content = std::move(content);
  s.finish_reason = std::move(finish_reason);
  return s;
}

ScriptStep http_error(int status) {
  ScriptStep s;
  s.status = status;
  s.raw = "{\"error\": {\"message\": \"scripted\"}}";
  return s;
}

ScriptStep never(int delay_ms) {
  ScriptStep s = reply("too late");
  s.delay_ms = delay_ms;
  return s;
}

json load_fixture(const std::string& name) {
  std::ifstream in(std::filesystem::path(REVOLVEC_SOURCE_DIR) / "tests" / "data" / "llm" / (name + ".json"));
  std::ostringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

ScriptStep fixture_reply(const json& fixture, std::string content, std::string finish_reason, const std::string& which) {
  ScriptStep s = reply(std::move(content), std::move(finish_reason));
  s.shape = fixture.at(which);
  return s;
}

ScriptStep fixture_error(const json& fixture, const std::string& key, int status) {
  ScriptStep s;
  s.status = status;
  s.raw = fixture.at("errors").at(key).dump();
  return s;
}

FakeLlmServer::FakeLlmServer(std::vector<ScriptStep> script) : script_(script.begin(), script.end()) { start(); }

FakeLlmServer::FakeLlmServer(Responder responder) : responder_(std::move(responder)) { start(); }

ScriptStep FakeLlmServer::next(const std::string& body) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.push_back(body);
  if (responder_) return responder_(body);
  if (script_.empty()) return http_error(500);
  ScriptStep step = script_.front();
  script_.pop_front();
  return step;
}

void FakeLlmServer::start() {
  server_.Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
    int now = ++in_flight_;
    for (int seen = max_in_flight_; now > seen && !max_in_flight_.compare_exchange_weak(seen, now);) {
    }
    ScriptStep step = next(req.body);
    for (int waited = 0; waited < step.delay_ms && !stopping_; waited += 20) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    --in_flight_;
    res.status = step.status;
    for (const auto& [k, v] : step.headers) res.set_header(k, v);
    std::string body = body_of(step);
    if (step.cut_after < 0) {
      res.set_content(body, "application/json");
      return;
    }
    std::size_t cut = std::min(body.size(), static_cast<std::size_t>(step.cut_after));
    res.set_content_provider(body.size(), "application/json",
                             [body, cut](std::size_t, std::size_t, httplib::DataSink& sink) {
                               sink.write(body.data(), cut);
                               return false;  // the connection closes with the body unfinished
                             });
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
