#include "evolution/llm/chat_client.h"

#include <curl/curl.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <algorithm>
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
    if (auto s = retry_after_seconds(line.substr(12), std::time(nullptr))) *static_cast<double*>(out) = *s;
  }
  return size * n;
}

int abort_when_interrupted(void* flag, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
  return flag && static_cast<const std::atomic<bool>*>(flag)->load() ? 1 : 0;
}

void global_init() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

bool retryable_status(int status) { return status == 429 || status >= 500; }

// Network errors after which the host is not there at all (as opposed to
// a reply that was slow or cut off).
bool unreachable(CURLcode rc) {
  return rc == CURLE_COULDNT_RESOLVE_HOST || rc == CURLE_COULDNT_RESOLVE_PROXY || rc == CURLE_COULDNT_CONNECT ||
         rc == CURLE_SSL_CONNECT_ERROR || rc == CURLE_PEER_FAILED_VERIFICATION || rc == CURLE_UNSUPPORTED_PROTOCOL ||
         rc == CURLE_URL_MALFORMAT;
}

// curl's words, with what they mean for a chat request where they are terse.
std::string network_error_text(CURLcode rc) {
  switch (rc) {
    case CURLE_PARTIAL_FILE: return "the connection closed before the whole reply arrived (partial file)";
    case CURLE_GOT_NOTHING: return "the server closed the connection without a reply";
    case CURLE_RECV_ERROR: return "the connection broke while the reply arrived (receive error)";
    default: return curl_easy_strerror(rc);
  }
}

std::string message_text(const json& message) {
  const json& c = message.contains("content") ? message["content"] : json();
  if (c.is_string()) return c.get<std::string>();
  std::string out;
  if (c.is_array()) {  // content as parts: [{"type": "text", "text": ...}]
    for (const json& part : c) {
      if (part.is_object() && part.value("type", "") == "text") out += part.value("text", "");
    }
  }
  return out;
}

int64_t prompt_estimate(const std::vector<ChatMessage>& messages) {
  int64_t n = 0;
  for (const ChatMessage& m : messages) n += estimate_tokens(m.content) + 4;
  return n;
}

// Reads the assistant's message, the finish reason and the token counts of
// a 200 reply; sets `a.error` when it is not a chat completion.
void parse_completion(ChatAttempt& a, int64_t prompt_tokens, std::string& content) {
  json j = json::parse(a.response, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    a.error = "the reply is not JSON";
    return;
  }
  const json* choice = nullptr;
  if (j.contains("choices") && j["choices"].is_array() && !j["choices"].empty() && j["choices"][0].is_object()) {
    choice = &j["choices"][0];
  }
  if (!choice || !choice->contains("message") || !(*choice)["message"].is_object()) {
    a.error = "the reply has no choices[0].message";
    return;
  }
  content = message_text((*choice)["message"]);
  if (choice->contains("finish_reason") && (*choice)["finish_reason"].is_string()) {
    a.finish_reason = (*choice)["finish_reason"].get<std::string>();
  }
  const json& usage = j.contains("usage") && j["usage"].is_object() ? j["usage"] : json();
  if (usage.is_object() && usage.contains("prompt_tokens")) {
    a.prompt_tokens = usage.value("prompt_tokens", int64_t{0});
    a.completion_tokens = usage.value("completion_tokens", int64_t{0});
  } else {
    a.prompt_tokens = prompt_tokens;
    a.completion_tokens = estimate_tokens(content);
    a.estimated = true;
  }
}

}  // namespace

int64_t estimate_tokens(const std::string& text) { return static_cast<int64_t>((text.size() + 3) / 4); }

std::optional<double> retry_after_seconds(const std::string& value, std::time_t now) {
  std::size_t b = value.find_first_not_of(" \t"), e = value.find_last_not_of(" \t\r\n");
  if (b == std::string::npos) return std::nullopt;
  std::string v = value.substr(b, e - b + 1);
  char* end = nullptr;
  double seconds = std::strtod(v.c_str(), &end);
  if (end && *end == '\0' && std::isfinite(seconds) && seconds >= 0) return seconds;
  std::time_t at = curl_getdate(v.c_str(), nullptr);
  if (at < 0) return std::nullopt;
  return std::max(0.0, static_cast<double>(at - now));
}

ChatClient::ChatClient(LlmSection options, std::string api_key)
    : o_(std::move(options)), key_(std::move(api_key)), shape_(resolve_shape(o_)) {
  global_init();
  url_ = o_.base_url;
  while (!url_.empty() && url_.back() == '/') url_.pop_back();
  url_ += "/chat/completions";
}

ChatAttempt ChatClient::attempt_once(const std::string& body, double& retry_after, bool& gone) const {
  ChatAttempt a;
  a.request = body;
  CURL* curl = curl_easy_init();
  if (!curl) {
    a.error = "curl_easy_init failed";
    return a;
  }
  curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
  std::string auth = "Authorization: Bearer " + key_;
  if (!key_.empty()) headers = curl_slist_append(headers, auth.c_str());
  curl_easy_setopt(curl, CURLOPT_URL, url_.c_str());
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
  if (interrupt_) {
    curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
    curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, abort_when_interrupted);
    curl_easy_setopt(curl, CURLOPT_XFERINFODATA, const_cast<std::atomic<bool>*>(interrupt_));
  }
  auto start = std::chrono::steady_clock::now();
  CURLcode rc = curl_easy_perform(curl);
  a.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  long status = 0;
  curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &status);
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  if (rc != CURLE_OK) {
    gone = unreachable(rc);
    a.error = fmt::format("{}{} ({})", gone ? "cannot reach the endpoint: " : "", network_error_text(rc), url_);
    return a;
  }
  a.http_status = static_cast<int>(status);
  if (status != 200) {
    ServerError e = parse_server_error(a.http_status, a.response);
    a.error = fmt::format("HTTP {} from {}: {}", status, url_, e.message);
  }
  return a;
}

bool ChatClient::adapt(const RequestShape& sent, const ChatAttempt& a, std::string& change) {
  if (a.http_status != 400 && a.http_status != 422) return false;
  ServerError e = parse_server_error(a.http_status, a.response);
  std::optional<std::string> field = refused_parameter(e, optional_fields(sent));
  if (!field) return false;
  std::lock_guard lock(mutex_);
  std::vector<std::string> now = optional_fields(shape_);
  if (std::find(now.begin(), now.end(), *field) == now.end()) return true;  // another request adapted it already
  change = adapt_shape(shape_, e).value_or("");
  return !change.empty();
}

ChatReply ChatClient::complete(const std::vector<ChatMessage>& messages, int64_t max_tokens,
                               const AttemptHooks& hooks) {
  json msgs = json::array();
  for (const ChatMessage& m : messages) msgs.push_back({{"role", m.role}, {"content", m.content}});
  int64_t prompt = prompt_estimate(messages);
  ChatReply reply;
  Rng jitter(static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
  for (int retry = 0, adaptations = 0; retry <= o_.retries;) {
    if (std::optional<EndpointFailure> f = fatal()) {
      reply.failure = ChatFailure::Stopped;
      reply.error = "the endpoint failed for good: " + f->message;
      return reply;
    }
    if (interrupt_ && *interrupt_) {
      reply.failure = ChatFailure::Stopped;
      reply.error = "interrupted";
      return reply;
    }
    if (std::optional<std::string> why = hooks.reserve ? hooks.reserve(prompt, max_tokens) : std::nullopt) {
      reply.failure = ChatFailure::Budget;
      reply.error = *why;
      return reply;
    }
    RequestShape sent = shape();
    double retry_after = -1;
    bool gone = false;
    ChatAttempt a = attempt_once(request_body(sent, msgs, max_tokens).dump(), retry_after, gone);
    a.retry = reply.attempts++;
    if (a.error.empty()) parse_completion(a, prompt, reply.content);
    else if (a.http_status == 0 && !gone) a.prompt_tokens = prompt, a.estimated = true;  // sent; maybe billed
    bool again = adaptations < 4 && adapt(sent, a, a.adaptation);
    if (hooks.record) hooks.record(a);
    if (a.error.empty()) {
      reply.ok = true;
      reply.finish_reason = a.finish_reason;
      note_success();
      return reply;
    }
    reply.error = a.error;
    if (interrupt_ && *interrupt_) {
      reply.failure = ChatFailure::Stopped;
      return reply;
    }
    if (again) {
      ++adaptations;
      if (!a.adaptation.empty() && on_adapt) on_adapt(a.adaptation, shape());
      continue;
    }
    reply.failure = a.http_status == 200 ? ChatFailure::Malformed
                    : a.http_status > 0  ? ChatFailure::Http
                    : gone               ? ChatFailure::Unreachable
                                         : ChatFailure::Network;
    if (a.http_status > 0) reply.server = parse_server_error(a.http_status, a.response);
    bool transient = a.http_status == 0 || retryable_status(a.http_status);
    if (!transient || retry == o_.retries) break;
    double cap = std::min(o_.backoff_max_seconds, o_.backoff_seconds * std::pow(2.0, retry));
    double delay = retry_after >= 0 ? std::min(retry_after, o_.backoff_max_seconds) : jitter.uniform(0, cap);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ++retry;
  }
  note_failure(reply);
  return reply;
}

RequestShape ChatClient::shape() const {
  std::lock_guard lock(mutex_);
  return shape_;
}

void ChatClient::set_shape(RequestShape shape) {
  std::lock_guard lock(mutex_);
  shape_ = std::move(shape);
}

std::optional<EndpointFailure> ChatClient::fatal() const {
  std::lock_guard lock(mutex_);
  return fatal_;
}

void ChatClient::note_success() {
  std::lock_guard lock(mutex_);
  same_failures_ = 0;
  last_failure_.clear();
}

void ChatClient::note_failure(const ChatReply& r) {
  if (r.failure == ChatFailure::Budget || r.failure == ChatFailure::Stopped) return;
  std::lock_guard lock(mutex_);
  int status = r.failure == ChatFailure::Http ? r.server.status : 0;
  std::string signature = fmt::format("{}|{}", status, r.failure == ChatFailure::Http ? r.server.message : r.error);
  same_failures_ = signature == last_failure_ ? same_failures_ + 1 : 1;
  last_failure_ = signature;
  bool certain = r.failure == ChatFailure::Unreachable || status == 401 || status == 403 || status == 404;
  if (fatal_ || (!certain && same_failures_ < o_.fail_fast_after)) return;
  std::string message = r.failure == ChatFailure::Http ? r.server.message : r.error;
  std::string hint = status ? status_hint(status, o_.api_key_env)
                     : r.failure == ChatFailure::Unreachable
                         ? "check llm.base_url, and that the server is running and reachable from this machine"
                         : "";
  if (!certain) hint = fmt::format("the same error ended {} requests in a row (llm.fail_fast_after)", same_failures_) +
                       (hint.empty() ? "" : "; " + hint);
  fatal_ = EndpointFailure{url_, status, message, hint};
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
