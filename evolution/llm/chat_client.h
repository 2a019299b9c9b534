// An OpenAI-compatible chat-completions client over libcurl, shared by every
// proposal of a run (they may run at once): POST {base_url}/chat/completions
// with the request shape's parameters (request_shape.h), the key (when there
// is one) as a bearer token. Works with hosted APIs and local servers (vLLM,
// llama.cpp's server, Ollama).
//
// Each request may take several HTTP attempts, and each one is asked for
// (`AttemptHooks::reserve`, the run's caps) and handed over when it ends
// (`record`, the run database), so a cap is never overshot by retries:
//   - 429, 5xx and network errors are retried up to `retries` times after a
//     delay drawn from [0, min(backoff_max, backoff * 2^k)], or after the
//     server's Retry-After (seconds or an HTTP date);
//   - a 400 naming a parameter the request sent gets the request again
//     without it (once per parameter), and the shape keeps that for the
//     rest of the run (`on_adapt` reports it);
//   - other errors fail the request at once.
// A reply's token counts come from its `usage`; without one they are
// estimated from the text (four characters a token) and marked as such.
//
// The client also decides when the endpoint is broken for good, so that a
// run stops before it wastes a generation: a 401, 403 or 404, a host that
// cannot be reached after the retries, or the same error ending
// `fail_fast_after` requests in a row. `fatal()` then says why, and every
// later request returns at once.
#pragma once

#include <atomic>
#include <cstdint>
#include <ctime>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "evolution/llm/request_shape.h"
#include "evolution/llm/server_error.h"
#include "evolution/run/config.h"

namespace rv::evo {

struct ChatMessage {
  std::string role;  // system | user | assistant
  std::string content;
};

struct ChatAttempt {
  std::string request, response;  // JSON sent, body received
  int http_status = 0;            // 0: no HTTP response (network error, timeout)
  int64_t prompt_tokens = 0, completion_tokens = 0;
  bool estimated = false;         // counted from the text: the server sent no usage
  std::string finish_reason;      // the reply's ("" without one)
  double latency_ms = 0;
  int retry = 0;                  // 0 for the first attempt of a request
  std::string error;              // "" on success
  std::string adaptation;         // what this refusal changed in the request shape ("" none)
};

enum class ChatFailure { None, Budget, Stopped, Network, Unreachable, Http, Malformed };

struct ChatReply {
  bool ok = false;
  std::string content;
  std::string finish_reason;  // "stop", "length" (cut off at the token limit), ...
  ChatFailure failure = ChatFailure::None;
  std::string error;          // the last attempt's error when !ok (the cap's reason for Budget)
  ServerError server;         // what the server said (Http)
  int attempts = 0;
};

// The run's side of each attempt: `reserve` returns why the caps refuse an
// attempt of `prompt_tokens` (estimated) with `room` for the reply, or
// nullopt to go ahead; `record` receives every attempt once it ended.
struct AttemptHooks {
  std::function<std::optional<std::string>(int64_t prompt_tokens, int64_t room)> reserve;
  std::function<void(const ChatAttempt&)> record;
};

// Why the endpoint will not work, for the message that stops the run.
struct EndpointFailure {
  std::string url;
  int status = 0;       // 0: no HTTP answer
  std::string message;  // the server's (or the network's) words
  std::string hint;     // what to check
};

class ChatClient {
 public:
  // `api_key` may be empty (local servers).
  ChatClient(LlmSection options, std::string api_key);

  ChatReply complete(const std::vector<ChatMessage>& messages, int64_t max_tokens, const AttemptHooks& hooks);

  std::optional<EndpointFailure> fatal() const;
  // When set, a request in flight is abandoned as soon as `*flag` turns
  // true (Ctrl-C should not wait for a slow model's reply).
  void set_interrupt(const std::atomic<bool>* flag) { interrupt_ = flag; }
  RequestShape shape() const;
  void set_shape(RequestShape shape);
  const std::string& url() const { return url_; }
  // Called (from any thread) when a refusal changed the request shape.
  std::function<void(const std::string& change, const RequestShape& shape)> on_adapt;

 private:
  ChatAttempt attempt_once(const std::string& body, double& retry_after, bool& unreachable) const;
  // The refusal's parameter left out of the shared shape (or already left
  // out by another request): true when the request should go again.
  bool adapt(const RequestShape& sent, const ChatAttempt& a, std::string& change);
  void note_success();
  void note_failure(const ChatReply& reply);

  LlmSection o_;
  std::string key_, url_;
  const std::atomic<bool>* interrupt_ = nullptr;
  mutable std::mutex mutex_;  // guards what follows
  RequestShape shape_;
  std::optional<EndpointFailure> fatal_;
  std::string last_failure_;
  int same_failures_ = 0;
};

// The key from the environment variable the config names ("" when the
// name is empty). Throws when the variable is named but not set, unless
// the base URL is on this machine.
std::string api_key_from_env(const LlmSection& options);

// A Retry-After header's value in seconds from `now`: delta-seconds or an
// HTTP date; nullopt when it is neither.
std::optional<double> retry_after_seconds(const std::string& value, std::time_t now);

// About four characters a token: the estimate for replies without usage.
int64_t estimate_tokens(const std::string& text);

}  // namespace rv::evo
