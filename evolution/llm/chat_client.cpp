#include "evolution/llm/chat_client.h"

#include <curl/curl.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "evolution/algorithm/sampling.h"

namespace rv::evo {

namespace {

using nlohmann::json;

size_t append_body(char* data, size_t size, size_t n, void* out) {
  static_cast<std::string*>(out)->append(data, size * n);
  return size * n;
}

size_t read_header(char* data, size_t size, size_t n, void* out) {
  std::string line(data, size * n);
  std::string lower = line;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower.rfind("retry-after:", 0) == 0) {
    *static_cast<double*>(out) = std::atof(line.c_str() + 12);
  }
  return size * n;
}

void global_init() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

bool retryable(const ChatAttempt& a) {
  return a.http_status == 0 || a.http_status == 429 || a.http_status >= 500;
}

// Reads the assistant's message and the token counts of a 200 reply.
void parse_completion(ChatAttempt& a, std::string& content) {
  json j = json::parse(a.response, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    a.error = "the reply is not JSON";
    return;
  }
  if (j.contains("usage") && j["usage"].is_object()) {
    a.prompt_tokens = j["usage"].value("prompt_tokens", int64_t{0});
    a.completion_tokens = j["usage"].value("completion_tokens", int64_t{0});
  }
  const json* msg = nullptr;
  if (j.contains("choices") && j["choices"].is_array() && !j["choices"].empty() &&
      j["choices"][0].is_object() && j["choices"][0].contains("message")) {
    msg = &j["choices"][0]["message"];
  }
  if (!msg || !msg->is_object() || !msg->contains("content") || !(*msg)["content"].is_string()) {
    a.error = "the reply has no choices[0].message.content";
    return;
  }
  content = (*msg)["content"].get<std::string>();
}

}  // namespace

ChatClient::ChatClient(LlmSection options, std::string api_key, Recorder record)
    : o_(std::move(options)), key_(std::move(api_key)), record_(std::move(record)) {
  global_init();
}

ChatAttempt ChatClient::attempt_once(const std::string& body, double& retry_after) {
  ChatAttempt a;
  a.request = body;
  CURL* curl = curl_easy_init();
  if (!curl) {
    a.error = "curl_easy_init failed";
    return a;
  }
  std::string url = o_.base_url;
  while (!url.empty() && url.back() == '/') url.pop_back();
  url += "/chat/completions";
  curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
  std::string auth = "Authorization: Bearer " + key_;
  if (!key_.empty()) headers = curl_slist_append(headers, auth.c_str());
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.c_str());
  curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(o_.timeout_seconds * 1000));
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(o_.connect_timeout_seconds * 1000));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, append_body);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &a.response);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, read_header);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &retry_after);
  auto start = std::chrono::steady_clock::now();
  CURLcode rc = curl_easy_perform(curl);
  a.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  long status = 0;
  curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &status);
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  if (rc != CURLE_OK) {
    a.error = fmt::format("{} ({})", curl_easy_strerror(rc), url);
    return a;
  }
  a.http_status = static_cast<int>(status);
  if (status != 200) a.error = fmt::format("HTTP {} from {}: {}", status, url, a.response.substr(0, 500));
  return a;
}

ChatReply ChatClient::complete(const std::vector<ChatMessage>& messages) {
  json msgs = json::array();
  for (const ChatMessage& m : messages) msgs.push_back({{"role", m.role}, {"content", m.content}});
  json request{{"model", o_.model}, {"messages", msgs}, {"max_tokens", o_.max_tokens.value_or(2048)}};
  if (o_.temperature) request["temperature"] = *o_.temperature;
  std::string body = request.dump();
  ChatReply reply;
  Rng jitter(static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
  for (int retry = 0; retry <= o_.retries; ++retry) {
    double retry_after = -1;
    ChatAttempt a = attempt_once(body, retry_after);
    a.retry = retry;
    if (a.error.empty()) parse_completion(a, reply.content);
    reply.attempts = retry + 1;
    reply.tokens += a.prompt_tokens + a.completion_tokens;
    if (record_) record_(a);
    if (a.error.empty()) {
      reply.ok = true;
      return reply;
    }
    reply.error = a.error;
    if (a.http_status == 200 || !retryable(a) || retry == o_.retries) break;
    double cap = std::min(o_.backoff_max_seconds, o_.backoff_seconds * std::pow(2.0, retry));
    double delay = retry_after >= 0 ? std::min(retry_after, o_.backoff_max_seconds) : jitter.uniform(0, cap);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  }
  return reply;
}

std::string api_key_from_env(const LlmSection& o) {
  if (o.api_key_env.empty()) return "";
  const char* key = std::getenv(o.api_key_env.c_str());
  if (key && *key) return key;
  bool local = o.base_url.find("://127.") != std::string::npos || o.base_url.find("://localhost") != std::string::npos ||
               o.base_url.find("://[::1]") != std::string::npos;
  if (local) return "";
  throw std::invalid_argument(fmt::format(
      "the LLM operator needs an API key in ${} for {} (set llm.api_key_env = \"\" for a server without keys)",
      o.api_key_env, o.base_url));
}

}  // namespace rv::evo
