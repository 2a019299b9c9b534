#include "rl/train_config.h"

#include <charconv>
#include <functional>
#include <map>
#include <toml++/toml.h>

#include "compiler/support/text.h"

namespace rv::rl {

namespace {

using Setter = std::function<void(TrainConfig&, const std::string&)>;

template <class T>
T parse_number(const std::string& key, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || p != end) throw ConfigError("`" + key + "`: `" + text + "` is not a valid number");
  return value;
}

bool parse_bool(const std::string& key, const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  throw ConfigError("`" + key + "`: expected true or false, got `" + text + "`");
}

std::vector<int> parse_widths(const std::string& key, std::string text) {
  std::vector<int> out;
  for (char& c : text) {
    if (c == '[' || c == ']' || c == ',') c = ' ';
  }
  std::size_t i = 0;
  while ((i = text.find_first_not_of(' ', i)) != std::string::npos) {
    std::size_t j = text.find(' ', i);
    out.push_back(parse_number<int>(key, text.substr(i, j - i)));
    if (out.back() <= 0) throw ConfigError("`" + key + "`: layer widths must be positive");
    i = j;
  }
  if (out.empty()) throw ConfigError("`" + key + "`: expected a list of layer widths such as [256, 256]");
  return out;
}

// One configuration key: how to set its field from text and how to print it.
struct Key {
  Setter set;
  std::function<std::string(const TrainConfig&)> get;
};

std::string widths_text(const std::vector<int>& w) {
  std::string s;
  for (int x : w) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return "[" + s + "]";
}

template <class T>
T parse_value(const char* key, const std::string& v) {
  if constexpr (std::is_same_v<T, bool>) return parse_bool(key, v);
  else if constexpr (std::is_same_v<T, std::vector<int>>) return parse_widths(key, v);
  else return parse_number<T>(key, v);
}

template <class T>
std::string value_text(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::vector<int>>) return widths_text(v);
  else if constexpr (std::is_floating_point_v<T>) return format_double(v);
  else return std::to_string(v);
}

template <class T>
Key number(T TrainConfig::*field, const char* key) {
  return {[field, key](TrainConfig& c, const std::string& v) { c.*field = parse_value<T>(key, v); },
          [field](const TrainConfig& c) { return value_text(c.*field); }};
}

template <class S, class T>
Key nested(S TrainConfig::*part, T S::*field, const char* key) {
  return {[part, field, key](TrainConfig& c, const std::string& v) { (c.*part).*field = parse_value<T>(key, v); },
          [part, field](const TrainConfig& c) { return value_text((c.*part).*field); }};
}

const std::map<std::string, Key>& table() {
  static const std::map<std::string, Key> t = {
      {"env", {[](TrainConfig& c, const std::string& v) { c.env = v; }, [](const TrainConfig& c) { return c.env; }}},
      {"steps", number(&TrainConfig::steps, "steps")},
      {"seed", number(&TrainConfig::seed, "seed")},
      {"threads", number(&TrainConfig::threads, "threads")},
      {"eval_episodes", number(&TrainConfig::eval_episodes, "eval_episodes")},
      {"record_episodes", number(&TrainConfig::record_episodes, "record_episodes")},
      {"checkpoint_every", number(&TrainConfig::checkpoint_every, "checkpoint_every")},
      {"log_every", number(&TrainConfig::log_every, "log_every")},
      {"stats_every", number(&TrainConfig::stats_every, "stats_every")},
      {"nonfinite.policy", {[](TrainConfig& c, const std::string& v) {
                              auto p = parse_nonfinite_policy(v);
                              if (!p) throw ConfigError("`nonfinite.policy`: expected error, bound or zero, got `" + v + "`");
                              c.nonfinite.policy = *p;
                            },
                            [](const TrainConfig& c) { return std::string(to_string(c.nonfinite.policy)); }}},
      {"nonfinite.bound", nested(&TrainConfig::nonfinite, &NonFiniteOptions::bound, "nonfinite.bound")},
      {"sac.learning_rate", nested(&TrainConfig::sac, &SacConfig::learning_rate, "sac.learning_rate")},
      {"sac.buffer_size", nested(&TrainConfig::sac, &SacConfig::buffer_size, "sac.buffer_size")},
      {"sac.batch_size", nested(&TrainConfig::sac, &SacConfig::batch_size, "sac.batch_size")},
      {"sac.gamma", nested(&TrainConfig::sac, &SacConfig::gamma, "sac.gamma")},
      {"sac.tau", nested(&TrainConfig::sac, &SacConfig::tau, "sac.tau")},
      {"sac.learning_starts", nested(&TrainConfig::sac, &SacConfig::learning_starts, "sac.learning_starts")},
      {"sac.gradient_steps", nested(&TrainConfig::sac, &SacConfig::gradient_steps, "sac.gradient_steps")},
      {"sac.hidden", nested(&TrainConfig::sac, &SacConfig::hidden, "sac.hidden")},
      {"sac.initial_alpha", nested(&TrainConfig::sac, &SacConfig::initial_alpha, "sac.initial_alpha")},
      {"sac.auto_alpha", nested(&TrainConfig::sac, &SacConfig::auto_alpha, "sac.auto_alpha")},
      {"sac.target_entropy", nested(&TrainConfig::sac, &SacConfig::target_entropy, "sac.target_entropy")},
      {"dqn.learning_rate", nested(&TrainConfig::dqn, &DqnConfig::learning_rate, "dqn.learning_rate")},
      {"dqn.gamma", nested(&TrainConfig::dqn, &DqnConfig::gamma, "dqn.gamma")},
      {"dqn.epsilon_start", nested(&TrainConfig::dqn, &DqnConfig::epsilon_start, "dqn.epsilon_start")},
      {"dqn.epsilon_min", nested(&TrainConfig::dqn, &DqnConfig::epsilon_min, "dqn.epsilon_min")},
      {"dqn.epsilon_decay", nested(&TrainConfig::dqn, &DqnConfig::epsilon_decay, "dqn.epsilon_decay")},
      {"dqn.batch_size", nested(&TrainConfig::dqn, &DqnConfig::batch_size, "dqn.batch_size")},
      {"dqn.tau", nested(&TrainConfig::dqn, &DqnConfig::tau, "dqn.tau")},
      {"dqn.buffer_size", nested(&TrainConfig::dqn, &DqnConfig::buffer_size, "dqn.buffer_size")},
      {"dqn.per_alpha", nested(&TrainConfig::dqn, &DqnConfig::per_alpha, "dqn.per_alpha")},
      {"dqn.per_beta_start", nested(&TrainConfig::dqn, &DqnConfig::per_beta_start, "dqn.per_beta_start")},
      {"dqn.train_every", nested(&TrainConfig::dqn, &DqnConfig::train_every, "dqn.train_every")},
      {"dqn.learning_starts", nested(&TrainConfig::dqn, &DqnConfig::learning_starts, "dqn.learning_starts")},
      {"dqn.trunk", nested(&TrainConfig::dqn, &DqnConfig::trunk, "dqn.trunk")},
      {"dqn.stream", nested(&TrainConfig::dqn, &DqnConfig::stream, "dqn.stream")},
      {"dqn.huber_delta", nested(&TrainConfig::dqn, &DqnConfig::huber_delta, "dqn.huber_delta")},
  };
  return t;
}

void apply(TrainConfig& c, const std::string& key, const std::string& value) {
  auto it = table().find(key);
  if (it == table().end()) {
    std::vector<std::string> near = nearest_names(key, config_keys());
    throw ConfigError("unknown configuration key `" + key + "`" +
                      (near.empty() ? "" : "; did you mean " + quoted_list(near) + "?"));
  }
  it->second.set(c, value);
}

std::string toml_value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return format_double(f->get());
  if (const auto* a = n.as_array()) {
    std::string out;
    for (const toml::node& e : *a) out += toml_value_text(e) + ",";
    return "[" + out + "]";
  }
  throw ConfigError("unsupported value type");
}

void walk(TrainConfig& c, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, v] : t) {
    std::string key = prefix + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      walk(c, *sub, key + ".");
    } else {
      apply(c, key, toml_value_text(v));
    }
  }
}

}  // namespace

void set_config_value(TrainConfig& config, const std::string& assignment) {
  std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw ConfigError("`--set " + assignment + "`: expected key=value");
  apply(config, assignment.substr(0, eq), assignment.substr(eq + 1));
}

void load_config_file(TrainConfig& config, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  try {
    walk(config, root, "");
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

std::string describe_config(const TrainConfig& c) {
  // Keys that change only how a run reports, not what it computes, stay out:
  // a run resumed with another logging interval is still the same run.
  std::string out;
  for (const auto& [key, k] : table()) {
    if (key == "log_every" || key == "checkpoint_every") continue;
    out += key + " = " + k.get(c) + "\n";
  }
  return out;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const auto& [k, v] : table()) keys.push_back(k);
  return keys;
}

}  // namespace rv::rl
