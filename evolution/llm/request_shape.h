// What a chat-completions request carries for a given model.
//
// Endpoints disagree on the request's shape: OpenAI's reasoning models (the
// o-series, GPT-5) take the token limit as `max_completion_tokens` and
// refuse a temperature; older chat models and the local servers (vLLM,
// llama.cpp, Ollama) take `max_tokens` and any temperature. So every
// parameter is sent only when the configuration sets it or the model's
// family has a default for it (the family table is in request_shape.cpp
// and docs/evolution.md), and an endpoint that still refuses a parameter
// (HTTP 400 naming it) gets the request again without it, once; that
// adaptation is kept for the rest of the run (and across resumes, through
// to_json/from_json) and reported.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evolution/llm/server_error.h"
#include "evolution/run/config.h"

namespace rv::evo {

struct RequestShape {
  std::string model;
  std::string family;                    // "openai-reasoning", "openai-chat" or "other"
  std::optional<double> temperature, top_p;
  std::optional<int64_t> seed;
  std::string token_field;               // max_tokens | max_completion_tokens | "" (the limit is not sent)
  int64_t max_tokens = 0;                // the room of a first request
  std::optional<std::string> reasoning_effort;
  nlohmann::json extra = nlohmann::json::object();  // passed through, last (it may override the others)
  std::vector<std::string> dropped;      // parameters the endpoint refused, left out from now on
  bool token_field_adapted = false;      // the endpoint asked for the other token field
  std::vector<std::string> notes;        // what the family's defaults decided, for `llm ping`
};

// The family of a model name ("o3-mini", "openai/gpt-5", "gpt-4o", ...).
std::string model_family(const std::string& model);

// The shape from the configuration and the model family's defaults.
RequestShape resolve_shape(const LlmSection& options);

// The parameters the shape sends that may be left out (every one but the
// model and the messages).
std::vector<std::string> optional_fields(const RequestShape& shape);

// The JSON body: model, messages, stream off, then each parameter that is
// set, with `max_tokens` as the room of this request.
nlohmann::json request_body(const RequestShape& shape, const nlohmann::json& messages, int64_t max_tokens);

// A refusal the shape can answer: the token limit moved to
// `max_completion_tokens` when the server asks for that, or the refused
// parameter left out. Returns what was changed, for the warning and the
// run's log; nullopt when the error is not about a parameter it sent.
std::optional<std::string> adapt_shape(RequestShape& shape, const ServerError& error);

// The adaptations (dropped parameters, the token field) as JSON, and back.
nlohmann::json adaptations_json(const RequestShape& shape);
void apply_adaptations(RequestShape& shape, const nlohmann::json& adaptations);

}  // namespace rv::evo
