// `revolvec llm ping`: one tiny request to the configured endpoint, before
// a long run, and a report of what works: the URL and model, the parameters
// the request sent (after the model family's defaults), each HTTP attempt,
// the finish reason and the reply, whether the server reports token usage,
// what kind of server it looks like, and what to fix when it fails.
#pragma once

#include <string>
#include <vector>

#include "evolution/llm/chat_client.h"
#include "evolution/run/config.h"

namespace rv::evo {

struct PingReport {
  bool ok = false;
  std::string text;  // the report, several lines
};

PingReport ping_endpoint(const LlmSection& options, const std::string& api_key);

// "llama.cpp's server", "Ollama", "vLLM", "an OpenAI-style hosted API" or
// "an OpenAI-compatible server", from the fields of a completion.
std::string server_kind(const std::string& completion_json);

}  // namespace rv::evo
