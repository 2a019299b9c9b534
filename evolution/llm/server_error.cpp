#include "evolution/llm/server_error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace rv::evo {

namespace {

using nlohmann::json;

std::string text_of(const json& j, const char* key) {
  if (!j.contains(key)) return "";
  const json& v = j[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  return "";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// `word` in `text` with no identifier character on either side.
bool contains_word(const std::string& text, const std::string& word) {
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    bool left = at == 0 || !is_word_char(text[at - 1]);
    bool right = at + word.size() >= text.size() || !is_word_char(text[at + word.size()]);
    if (left && right) return true;
  }
  return false;
}

std::string squeeze(std::string s, std::size_t limit) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (s.size() > limit) s = s.substr(0, limit) + "...";
  return s;
}

}  // namespace

ServerError parse_server_error(int status, const std::string& body) {
  ServerError e;
  e.status = status;
  json j = json::parse(body, nullptr, false);
  const json* err = nullptr;
  if (!j.is_discarded() && j.is_object()) {
    if (j.contains("error") && j["error"].is_object()) err = &j["error"];
    else if (j.contains("message")) err = &j;  // vLLM's flat form
    else if (j.contains("error") && j["error"].is_string()) e.message = j["error"].get<std::string>();
    else if (j.contains("detail")) e.message = j["detail"].is_string() ? j["detail"].get<std::string>() : j["detail"].dump();
  }
  if (err) {
    e.message = text_of(*err, "message");
    e.type = text_of(*err, "type");
    e.code = text_of(*err, "code");
    e.param = text_of(*err, "param");
  }
  if (e.message.empty()) e.message = squeeze(body, 300);
  e.message = squeeze(e.message, 600);
  return e;
}

std::optional<std::string> refused_parameter(const ServerError& e, const std::vector<std::string>& sent) {
  if (e.status != 400 && e.status != 422) return std::nullopt;
  if (!e.param.empty() && std::find(sent.begin(), sent.end(), e.param) != sent.end()) return e.param;
  std::string m = lower(e.message);
  static const char* markers[] = {"unsupported", "not supported", "unrecognized", "unrecognised", "unknown",
                                  "not permitted", "does not support", "not allowed", "invalid", "extra inputs",
                                  "unexpected"};
  bool refusal = std::any_of(std::begin(markers), std::end(markers),
                             [&](const char* k) { return m.find(k) != std::string::npos; });
  if (!refusal) return std::nullopt;
  // The parameter named first in the message: "Use 'max_completion_tokens'
  // instead" names two, and the refused one comes first.
  std::optional<std::string> best;
  std::size_t best_at = std::string::npos;
  for (const std::string& p : sent) {
    if (!contains_word(m, lower(p))) continue;
    std::size_t at = m.find(lower(p));
    if (at < best_at) best = p, best_at = at;
  }
  return best;
}

bool wants_max_completion_tokens(const ServerError& e) {
  return lower(e.message).find("max_completion_tokens") != std::string::npos;
}

std::string status_hint(int status, const std::string& key_env) {
  std::string key = key_env.empty() ? "llm.api_key_env (no key is sent)" : fmt::format("${}", key_env);
  switch (status) {
    case 401: return fmt::format("the endpoint does not accept the key: check {}", key);
    case 403: return fmt::format("the key may not use this model or endpoint: check {} and llm.model", key);
    case 404: return "the model or the URL is wrong: check llm.model and llm.base_url (it should end where "
                     "/chat/completions follows, e.g. http://localhost:8000/v1)";
    case 400: return "the endpoint refused the request's shape: see docs/evolution.md, \"Using a real endpoint\"";
    case 413: return "the request is too large for the endpoint";
    case 429: return "the endpoint limits the request rate or your quota is spent";
    default: return status >= 500 ? "the endpoint had an internal error; it may pass" : "";
  }
}

}  // namespace rv::evo
