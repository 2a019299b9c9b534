#include "evolution/llm/llm_ping.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "evolution/llm/llm_operator.h"

namespace rv::evo {

namespace {

using nlohmann::json;

std::string sent_parameters(const RequestShape& shape) {
  json body = request_body(shape, json::array(), shape.max_tokens);
  std::vector<std::string> parts;
  for (const auto& [k, v] : body.items()) {
    if (k != "model" && k != "messages" && k != "stream") parts.push_back(fmt::format("{}={}", k, v.dump()));
  }
  return parts.empty() ? "no optional parameters" : fmt::format("{}", fmt::join(parts, ", "));
}

std::string attempt_line(const ChatAttempt& a) {
  std::string what = a.http_status ? fmt::format("HTTP {}", a.http_status) : "no HTTP answer";
  std::string line = fmt::format("  attempt {}: {} in {:.0f} ms", a.retry + 1, what, a.latency_ms);
  if (!a.finish_reason.empty()) line += ", finish_reason " + a.finish_reason;
  if (!a.error.empty()) line += ": " + a.error;
  if (!a.adaptation.empty()) line += fmt::format("\n    the endpoint refused a parameter: {}; asked again", a.adaptation);
  return line;
}

}  // namespace

std::string server_kind(const std::string& completion) {
  json j = json::parse(completion, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "an OpenAI-compatible server";
  if (j.contains("timings")) return "llama.cpp's server (it reports `timings`)";
  if (j.value("system_fingerprint", json()).is_string() && j["system_fingerprint"] == "fp_ollama") {
    return "Ollama (its fingerprint is fp_ollama)";
  }
  bool stop_reason = j.contains("choices") && j["choices"].is_array() && !j["choices"].empty() &&
                     j["choices"][0].is_object() && j["choices"][0].contains("stop_reason");
  if (j.contains("prompt_logprobs") || stop_reason) return "vLLM (it reports `stop_reason` and `prompt_logprobs`)";
  if (j.contains("service_tier")) return "an OpenAI-style hosted API (it reports `service_tier`)";
  return "an OpenAI-compatible server";
}

PingReport ping_endpoint(const LlmSection& options, const std::string& api_key) {
  ChatClient client(options, api_key);
  RequestShape shape = client.shape();
  std::vector<std::string> lines{fmt::format("llm ping: POST {}", client.url()),
                                 fmt::format("  model {} (family {}); sends {}", shape.model, shape.family,
                                             sent_parameters(shape))};
  for (const std::string& n : shape.notes) lines.push_back("  (" + n + ")");
  std::vector<ChatAttempt> attempts;
  AttemptHooks hooks{[](int64_t, int64_t) { return std::optional<std::string>(); },
                     [&](const ChatAttempt& a) { attempts.push_back(a); }};
  ChatReply r = client.complete({{"user", "Reply with the single word: ready"}}, shape.max_tokens, hooks);
  for (const ChatAttempt& a : attempts) lines.push_back(attempt_line(a));
  PingReport report;
  if (r.ok) {
    const ChatAttempt& a = attempts.back();
    lines.push_back(fmt::format("  reply: {}", json(r.content.substr(0, 200)).dump()));
    lines.push_back(a.estimated ? fmt::format("  tokens: about {} prompt + {} completion (estimated: the server sent "
                                              "no usage, so costs and token caps count estimates)",
                                              a.prompt_tokens, a.completion_tokens)
                                : fmt::format("  tokens: {} prompt + {} completion (from the server's usage)",
                                              a.prompt_tokens, a.completion_tokens));
    lines.push_back("  server: looks like " + server_kind(a.response));
    if (r.finish_reason == "length") {
      lines.push_back("  note: the reply was cut off at the token limit; reasoning models may need a larger "
                      "llm.max_tokens");
    }
    if (!client.shape().dropped.empty() || client.shape().token_field_adapted) {
      lines.push_back(fmt::format("  note: set the request to what worked: {}", sent_parameters(client.shape())));
    }
    lines.push_back("ok: this endpoint and configuration work");
    report.ok = true;
  } else if (std::optional<EndpointFailure> f = client.fatal()) {
    lines.push_back("failed: " + endpoint_failure_text(*f));
  } else {
    lines.push_back(fmt::format("failed after {} attempt(s): {}", r.attempts, r.error));
    if (r.failure == ChatFailure::Http) lines.push_back("  (" + status_hint(r.server.status, options.api_key_env) + ")");
  }
  report.text = fmt::format("{}\n", fmt::join(lines, "\n"));
  return report;
}

}  // namespace rv::evo
