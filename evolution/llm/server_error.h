// What an endpoint said when it refused a request, read from the error
// bodies of the servers people run: OpenAI's hosted API and the servers
// that copy its shape ({"error": {"message", "type", "param", "code"}}),
// vLLM's flat form ({"object": "error", "message", ...}), llama.cpp's
// ({"error": {"code": 400, "message", "type"}}) and Ollama's. Anything else
// keeps the start of the body as the message, so a proxy's HTML page still
// reaches the user.
//
// The classification decides what the LLM operator does next: retry
// (429, 5xx, the network), adapt the request (a 400 naming a parameter it
// sent), or stop the run (a key, model or URL that is wrong will be wrong on
// every call).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rv::evo {

struct ServerError {
  int status = 0;           // HTTP status (0: no response)
  std::string message;      // the server's own words
  std::string type, code;   // as the server names them ("" when absent)
  std::string param;        // the parameter it names, when it names one
};

ServerError parse_server_error(int status, const std::string& body);

// The parameter among `sent` that a 400 refuses ("Unsupported parameter:
// 'max_tokens'", "'temperature' does not support 0.7", "Unrecognized request
// argument supplied: top_k", a `param` field), or nullopt.
std::optional<std::string> refused_parameter(const ServerError& error, const std::vector<std::string>& sent);

// True when the server says to use `max_completion_tokens` instead.
bool wants_max_completion_tokens(const ServerError& error);

// A sentence on what usually causes this status at an LLM endpoint, and
// what to change ("" when there is nothing useful to say).
std::string status_hint(int status, const std::string& api_key_env);

}  // namespace rv::evo
