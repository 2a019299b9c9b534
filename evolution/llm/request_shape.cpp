#include "evolution/llm/request_shape.h"

#include <fmt/format.h>

#include <algorithm>
#include <regex>

namespace rv::evo {

namespace {

using nlohmann::json;

// The families and what they get when the configuration leaves a
// parameter unset. Reasoning models spend part of the limit on hidden
// reasoning, so they get more room.
struct Family {
  const char* name;
  const char* pattern;  // on the model name without a provider prefix ("openai/")
  const char* token_field;
  int64_t max_tokens;
  std::optional<double> temperature;
};

const Family kFamilies[] = {
    {"openai-reasoning", R"((o[1-9]|gpt-5)([-.].*)?)", "max_completion_tokens", 16384, std::nullopt},
    {"openai-chat", R"((gpt-4|gpt-3\.5|chatgpt).*)", "max_tokens", 4096, 1.0},
    {"other", R"(.*)", "max_tokens", 4096, 1.0},
};

const Family& family_of(const std::string& model) {
  std::string bare = model.substr(model.rfind('/') == std::string::npos ? 0 : model.rfind('/') + 1);
  for (const Family& f : kFamilies) {
    if (std::regex_match(bare, std::regex(f.pattern, std::regex::icase))) return f;
  }
  return kFamilies[2];
}

bool dropped(const RequestShape& s, const std::string& field) {
  return std::find(s.dropped.begin(), s.dropped.end(), field) != s.dropped.end();
}

}  // namespace

std::string model_family(const std::string& model) { return family_of(model).name; }

RequestShape resolve_shape(const LlmSection& o) {
  const Family& f = family_of(o.model);
  RequestShape s;
  s.model = o.model;
  s.family = f.name;
  s.temperature = o.temperature ? o.temperature : f.temperature;
  if (!o.temperature && !f.temperature) {
    s.notes.push_back("temperature not sent: this family's models take only their default");
  }
  s.top_p = o.top_p;
  s.seed = o.seed;
  s.token_field = o.token_limit_field.value_or(f.token_field);
  s.max_tokens = o.max_tokens.value_or(f.max_tokens);
  if (!o.max_tokens) s.notes.push_back(fmt::format("room {} tokens: the {} default", s.max_tokens, f.name));
  s.reasoning_effort = o.reasoning_effort;
  s.extra = o.extra.is_object() ? o.extra : json::object();
  return s;
}

std::vector<std::string> optional_fields(const RequestShape& s) {
  std::vector<std::string> out;
  auto add = [&](bool present, const std::string& name) {
    if (present && !dropped(s, name)) out.push_back(name);
  };
  add(s.temperature.has_value(), "temperature");
  add(s.top_p.has_value(), "top_p");
  add(s.seed.has_value(), "seed");
  add(!s.token_field.empty(), s.token_field);
  add(s.reasoning_effort.has_value(), "reasoning_effort");
  for (const auto& [k, v] : s.extra.items()) add(true, k);
  return out;
}

json request_body(const RequestShape& s, const json& messages, int64_t max_tokens) {
  json body{{"model", s.model}, {"messages", messages}, {"stream", false}};
  auto put = [&](const std::string& name, const json& value) {
    if (!dropped(s, name)) body[name] = value;
  };
  if (s.temperature) put("temperature", *s.temperature);
  if (s.top_p) put("top_p", *s.top_p);
  if (s.seed) put("seed", *s.seed);
  if (!s.token_field.empty()) put(s.token_field, max_tokens);
  if (s.reasoning_effort) put("reasoning_effort", *s.reasoning_effort);
  for (const auto& [k, v] : s.extra.items()) put(k, v);
  return body;
}

std::optional<std::string> adapt_shape(RequestShape& s, const ServerError& e) {
  std::optional<std::string> field = refused_parameter(e, optional_fields(s));
  if (!field) return std::nullopt;
  if (*field == "max_tokens" && s.token_field == "max_tokens" && wants_max_completion_tokens(e)) {
    s.token_field = "max_completion_tokens";
    s.token_field_adapted = true;
    return std::string("sent the token limit as `max_completion_tokens` instead of `max_tokens`");
  }
  s.dropped.push_back(*field);
  return fmt::format("left out `{}`", *field);
}

json adaptations_json(const RequestShape& s) {
  json a{{"dropped", s.dropped}};
  if (s.token_field_adapted) a["token_field"] = s.token_field;
  return a;
}

void apply_adaptations(RequestShape& s, const json& a) {
  if (!a.is_object()) return;
  for (const json& d : a.value("dropped", json::array())) {
    if (d.is_string() && !dropped(s, d.get<std::string>())) s.dropped.push_back(d.get<std::string>());
  }
  if (a.contains("token_field") && a["token_field"].is_string()) {
    s.token_field = a["token_field"].get<std::string>();
    s.token_field_adapted = true;
  }
}

}  // namespace rv::evo
