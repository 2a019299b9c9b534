// An OpenAI-compatible chat-completions client over libcurl: POST
// {base_url}/chat/completions with the model, messages, temperature and
// max_tokens, the key (when there is one) as a bearer token. Works with
// hosted APIs and local servers (vLLM, llama.cpp's server, Ollama).
//
// Failures that may pass (HTTP 429, 5xx, timeouts and other network
// errors) are retried up to `retries` times after a delay drawn uniformly
// from [0, min(backoff_max, backoff * 2^k)] ("full jitter"), or after the
// server's Retry-After when it sends one. Other HTTP errors and replies
// that are not chat completions fail at once. Every attempt, good or bad,
// is handed to the `record` callback with its request, response, status,
// token counts and latency, so the run database keeps all of them.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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
  double latency_ms = 0;
  int retry = 0;                  // 0 for the first attempt
  std::string error;              // "" on success
};

struct ChatReply {
  bool ok = false;
  std::string content;  // the assistant's message
  std::string error;    // the last attempt's error when !ok
  int attempts = 0;
  int64_t tokens = 0;   // prompt + completion over all attempts
};

class ChatClient {
 public:
  using Recorder = std::function<void(const ChatAttempt&)>;
  // `api_key` may be empty (local servers).
  ChatClient(LlmSection options, std::string api_key, Recorder record);
  ChatReply complete(const std::vector<ChatMessage>& messages);

 private:
  ChatAttempt attempt_once(const std::string& body, double& retry_after);
  LlmSection o_;
  std::string key_;
  Recorder record_;
};

// The key from the environment variable the config names ("" when the
// name is empty). Throws when the variable is named but not set, unless
// the base URL is on this machine.
std::string api_key_from_env(const LlmSection& options);

}  // namespace rv::evo
