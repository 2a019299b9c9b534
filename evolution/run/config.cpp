#include "evolution/run/config.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <utility>

namespace rv::evo {

const char* strategy_name(Strategy s) {
  switch (s) {
    case Strategy::Revolve: return "revolve";
    case Strategy::Eureka: return "eureka";
    case Strategy::MutationOnly: return "mutation-only";
    case Strategy::CrossoverOnly: return "crossover-only";
  }
  return "?";
}

const char* operator_name(OperatorKind k) { return k == OperatorKind::Offline ? "offline" : "llm"; }

const char* feedback_name(FeedbackMode m) {
  switch (m) {
    case FeedbackMode::Auto: return "auto";
    case FeedbackMode::Simulated: return "simulated";
    case FeedbackMode::Human: return "human";
  }
  return "?";
}

const char* rating_name(RatingMethod m) { return m == RatingMethod::Elo ? "elo" : "bradley-terry"; }

namespace {

std::string where(const toml::node& n) {
  const toml::source_region& r = n.source();
  if (!r.begin) return "(from --set)";
  return fmt::format("{}:{}:{}", r.path ? *r.path : std::string("config"), r.begin.line,
                     r.begin.column);
}

// Reads the keys of one table, records every problem, and reports the keys
// nobody asked for when finished.
class TableReader {
 public:
  TableReader(const toml::table* table, std::string section, std::vector<std::string>& errors)
      : table_(table), section_(std::move(section)), errors_(errors) {}

  void number(std::string_view key, double& out, double lo, double hi) {
    const toml::node* n = get(key);
    if (!n) return;
    if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
      if (std::isnan(*v) || *v < lo || *v > hi) {
        error(*n, key, fmt::format("must be in [{}, {}], got {}", lo, hi, *v));
      } else {
        out = *v;
      }
    } else {
      error(*n, key, fmt::format("must be a number, got {}", type_of(*n)));
    }
  }

  template <class Int>
  void integer(std::string_view key, Int& out, int64_t lo, int64_t hi) {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_integer()) return error(*n, key, fmt::format("must be an integer, got {}", type_of(*n)));
    int64_t v = *n->value<int64_t>();
    if (v < lo || v > hi) return error(*n, key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
    out = static_cast<Int>(v);
  }

  void boolean(std::string_view key, bool& out) {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_boolean()) return error(*n, key, fmt::format("must be true or false, got {}", type_of(*n)));
    out = *n->value<bool>();
  }

  void string(std::string_view key, std::string& out, bool allow_empty = false) {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_string()) return error(*n, key, fmt::format("must be a string, got {}", type_of(*n)));
    std::string v = *n->value<std::string>();
    if (v.empty() && !allow_empty) return error(*n, key, "must not be empty");
    out = std::move(v);
  }

  void strings(std::string_view key, std::vector<std::string>& out, bool allow_empty = false) {
    const toml::node* n = get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    std::vector<std::string> v;
    bool ok = a && (allow_empty || !a->empty());
    if (a) {
      for (const toml::node& e : *a) {
        if (!e.is_string()) ok = false;
        else v.push_back(*e.value<std::string>());
      }
    }
    if (!ok) return error(*n, key, allow_empty ? "must be an array of strings" : "must be a non-empty array of strings");
    out = std::move(v);
  }

  // A string that must match `pattern` (`what` says what it should look
  // like); a non-negative integer is taken as its decimal string (Slurm's
  // minutes, megabytes).
  void matching(std::string_view key, std::string& out, const std::regex& pattern, std::string_view what) {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    if (n && n->is_integer() && *n->value<int64_t>() >= 0) {
      get(key);
      out = std::to_string(*n->value<int64_t>());
      return;
    }
    string(key, out, true);
    if (n && n->is_string() && !out.empty() && !std::regex_match(out, pattern)) {
      error(*n, key, fmt::format("must be {}, got `{}`", what, out));
    }
  }

  template <class E>
  void choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> options) {
    const toml::node* n = get(key);
    if (!n) return;
    std::vector<std::string> names;
    for (const auto& [name, value] : options) {
      names.emplace_back(name);
      if (n->is_string() && *n->value<std::string>() == name) {
        out = value;
        return;
      }
    }
    error(*n, key, fmt::format("must be one of {}", fmt::join(names, ", ")));
  }

  void finish() {
    if (!table_) return;
    for (const auto& [key, node] : *table_) {
      if (!used_.contains(std::string(key.str()))) {
        errors_.push_back(fmt::format("{}: unknown key `{}.{}` (known keys: {})", where(node),
                                      section_, key.str(), fmt::join(used_all_, ", ")));
      }
    }
  }

 private:
  const toml::node* get(std::string_view key) {
    used_.insert(std::string(key));
    used_all_.emplace_back(key);
    return table_ ? table_->get(key) : nullptr;
  }
  static std::string type_of(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }
  void error(const toml::node& n, std::string_view key, const std::string& what) {
    errors_.push_back(fmt::format("{}: `{}.{}` {}", where(n), section_, key, what));
  }

  const toml::table* table_;
  std::string section_;
  std::vector<std::string>& errors_;
  std::set<std::string> used_;
  std::vector<std::string> used_all_;
};

void read_run(TableReader& r, RunSection& s) {
  r.string("name", s.name);
  r.string("directory", s.directory);
  r.string("env", s.env);
  r.choice("strategy", s.strategy,
           {{"revolve", Strategy::Revolve}, {"eureka", Strategy::Eureka},
            {"mutation-only", Strategy::MutationOnly}, {"crossover-only", Strategy::CrossoverOnly}});
  r.integer("seed", s.seed, 0, INT64_MAX);
  r.integer("generations", s.generations, 1, 10000);
  r.integer("individuals", s.individuals, 1, 100000);
  r.integer("islands", s.islands, 1, 10000);
  r.number("mutation_probability", s.mutation_probability, 0, 1);
  r.integer("island_capacity", s.island_capacity, 1, 1000000);
  r.integer("migration_interval", s.migration_interval, 0, 10000);
  r.integer("migrants", s.migrants, 0, 1000);
  r.number("island_temperature", s.island_temperature, 1e-6, 1e6);
  r.number("parent_temperature", s.parent_temperature, 1e-6, 1e6);
  r.number("fitness_threshold", s.fitness_threshold, -HUGE_VAL, HUGE_VAL);
  r.integer("proposal_attempts", s.proposal_attempts, 1, 100);
}

void read_llm(TableReader& r, LlmSection& s) {
  r.string("base_url", s.base_url);
  r.string("model", s.model);
  r.number("temperature", s.temperature, 0, 2);
  r.integer("max_tokens", s.max_tokens, 1, 1000000);
  r.string("api_key_env", s.api_key_env, true);
  r.number("timeout_seconds", s.timeout_seconds, 0.01, 86400);
  r.number("connect_timeout_seconds", s.connect_timeout_seconds, 0.01, 3600);
  r.integer("retries", s.retries, 0, 100);
  r.number("backoff_seconds", s.backoff_seconds, 0, 3600);
  r.number("backoff_max_seconds", s.backoff_max_seconds, 0, 86400);
  r.integer("max_calls", s.max_calls, 1, 100000000);
  r.integer("max_total_tokens", s.max_total_tokens, 1, INT64_MAX);
  r.integer("repair_rounds", s.repair_rounds, 0, 20);
}

void read_training(TableReader& r, TrainingSection& s, std::string& legacy_executor) {
  // `training.executor` named the executor before [executor] existed; run
  // directories made then still say it.
  r.choice("executor", legacy_executor, {{"local", std::string("local")}, {"slurm", std::string("slurm")}});
  r.strings("command", s.command);
  r.integer("steps", s.steps, 1, INT64_MAX);
  r.integer("slots", s.slots, 1, 4096);
  r.integer("threads", s.threads, 1, 4096);
  r.number("timeout_seconds", s.timeout_seconds, 0.01, 1e9);
  r.integer("retries", s.retries, 0, 100);
}

void read_executor(TableReader& r, ExecutorSection& s) {
  static const std::regex time(R"(UNLIMITED|INFINITE|(\d+-)?\d+(:\d+){0,2})");
  static const std::regex memory(R"(\d+[KMGT]?)");
  r.choice("kind", s.kind, {{"local", std::string("local")}, {"slurm", std::string("slurm")}});
  r.string("partition", s.partition, true);
  r.string("account", s.account, true);
  r.matching("time_limit", s.time_limit, time, "a Slurm time such as \"90\", \"4:00:00\" or \"1-12:00:00\"");
  r.integer("cpus_per_task", s.cpus_per_task, 0, 4096);
  r.matching("memory_per_task", s.memory_per_task, memory, "a Slurm size such as \"4G\" or \"500M\"");
  r.strings("sbatch_options", s.sbatch_options, true);
  r.integer("resubmissions", s.resubmissions, 0, 100);
  r.number("poll_seconds", s.poll_seconds, 0.01, 3600);
  r.boolean("probe", s.probe);
  r.number("probe_timeout_seconds", s.probe_timeout_seconds, 0, 86400);
}

std::vector<std::string> option_errors(const ExecutorSection& s) {
  std::vector<std::string> errors;
  for (const std::string& o : s.sbatch_options) {
    if (o.empty() || o[0] != '-' || o.find_first_of("\n\r") != std::string::npos) {
      errors.push_back(fmt::format("`executor.sbatch_options`: `{}` is not an sbatch option (write \"--qos=long\")", o));
    }
  }
  return errors;
}

void read_feedback(TableReader& r, FeedbackSection& s) {
  r.choice("mode", s.mode,
           {{"auto", FeedbackMode::Auto}, {"simulated", FeedbackMode::Simulated},
            {"human", FeedbackMode::Human}});
  r.number("noise", s.noise, 1e-9, 1e9);
  r.integer("comparisons", s.comparisons, 1, 1000);
  r.number("poll_seconds", s.poll_seconds, 0.01, 3600);
  r.boolean("render_videos", s.render_videos);
  r.choice("rating", s.rating, {{"elo", RatingMethod::Elo}, {"bradley-terry", RatingMethod::BradleyTerry}});
}

const toml::table* section(const toml::table& root, std::string_view name,
                           std::vector<std::string>& errors) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) {
    errors.push_back(fmt::format("{}: `{}` must be a table ([{}])", where(*n), name, name));
    return nullptr;
  }
  return n->as_table();
}

void apply_override(toml::table& root, const std::string& item) {
  std::size_t eq = item.find('=');
  std::size_t dot = item.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
      dot + 1 == eq) {
    throw ConfigError(fmt::format("--set `{}`: expected section.key=value, e.g. training.steps=5000", item));
  }
  std::string table = item.substr(0, dot), key = item.substr(dot + 1, eq - dot - 1);
  std::string value = item.substr(eq + 1);
  toml::node_view<toml::node> slot = root[table];
  if (!slot) root.insert(table, toml::table{});
  toml::table* t = root[table].as_table();
  if (!t) throw ConfigError(fmt::format("--set `{}`: `{}` is not a table", item, table));
  try {
    toml::table parsed = toml::parse("v = " + value);
    t->insert_or_assign(key, *parsed.get("v"));
  } catch (const toml::parse_error&) {
    t->insert_or_assign(key, value);  // a bare word: a string
  }
}

RunConfig read_config(const toml::table& root) {
  std::vector<std::string> errors;
  RunConfig c;
  for (const auto& [key, node] : root) {
    static const std::set<std::string, std::less<>> known{"run", "offline", "operator", "llm",
                                                          "training", "executor", "feedback"};
    if (!known.contains(key.str())) {
      errors.push_back(fmt::format("{}: unknown table `{}` (known: run, operator, offline, llm, "
                                   "training, executor, feedback)", where(node), key.str()));
    }
  }
  TableReader run(section(root, "run", errors), "run", errors);
  read_run(run, c.run);
  TableReader op(section(root, "operator", errors), "operator", errors);
  op.choice("kind", c.op, {{"offline", OperatorKind::Offline}, {"llm", OperatorKind::Llm}});
  TableReader offline(section(root, "offline", errors), "offline", errors);
  offline.number("random_init_fraction", c.offline.random_init_fraction, 0, 1);
  offline.number("constant_sigma", c.offline.constant_sigma, 0.001, 5);
  TableReader llm(section(root, "llm", errors), "llm", errors);
  read_llm(llm, c.llm);
  TableReader training(section(root, "training", errors), "training", errors);
  std::string legacy_executor;
  read_training(training, c.training, legacy_executor);
  if (!legacy_executor.empty()) c.executor.kind = legacy_executor;
  TableReader executor(section(root, "executor", errors), "executor", errors);
  read_executor(executor, c.executor);
  for (std::string& e : option_errors(c.executor)) errors.push_back(std::move(e));
  TableReader feedback(section(root, "feedback", errors), "feedback", errors);
  read_feedback(feedback, c.feedback);
  for (TableReader* r : {&run, &op, &offline, &llm, &training, &executor, &feedback}) r->finish();
  if (!errors.empty()) throw ConfigError(fmt::format("{}", fmt::join(errors, "\n")));
  return c;
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name,
                       const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const toml::source_region& r = e.source();
    throw ConfigError(fmt::format("{}:{}:{}: not valid TOML: {}", name, r.begin.line,
                                  r.begin.column, e.description()));
  }
  for (const std::string& o : overrides) apply_override(root, o);
  return read_config(root);
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("cannot read the run configuration {}", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path, overrides);
}

std::string config_to_toml(const RunConfig& c) {
  toml::table root;
  const RunSection& r = c.run;
  root.insert("run", toml::table{{"name", r.name}, {"directory", r.directory}, {"env", r.env},
                                 {"strategy", strategy_name(r.strategy)},
                                 {"seed", static_cast<int64_t>(r.seed)},
                                 {"generations", r.generations}, {"individuals", r.individuals},
                                 {"islands", r.islands}, {"mutation_probability", r.mutation_probability},
                                 {"island_capacity", r.island_capacity},
                                 {"migration_interval", r.migration_interval}, {"migrants", r.migrants},
                                 {"island_temperature", r.island_temperature},
                                 {"parent_temperature", r.parent_temperature},
                                 {"fitness_threshold", r.fitness_threshold},
                                 {"proposal_attempts", r.proposal_attempts}});
  root.insert("operator", toml::table{{"kind", operator_name(c.op)}});
  root.insert("offline", toml::table{{"random_init_fraction", c.offline.random_init_fraction},
                                     {"constant_sigma", c.offline.constant_sigma}});
  const LlmSection& l = c.llm;
  root.insert("llm", toml::table{{"base_url", l.base_url}, {"model", l.model},
                                 {"temperature", l.temperature}, {"max_tokens", l.max_tokens},
                                 {"api_key_env", l.api_key_env}, {"timeout_seconds", l.timeout_seconds},
                                 {"connect_timeout_seconds", l.connect_timeout_seconds},
                                 {"retries", l.retries}, {"backoff_seconds", l.backoff_seconds},
                                 {"backoff_max_seconds", l.backoff_max_seconds},
                                 {"max_calls", l.max_calls}, {"max_total_tokens", l.max_total_tokens},
                                 {"repair_rounds", l.repair_rounds}});
  const TrainingSection& t = c.training;
  toml::array command;
  for (const std::string& s : t.command) command.push_back(s);
  root.insert("training", toml::table{{"command", command},
                                      {"steps", t.steps}, {"slots", t.slots}, {"threads", t.threads},
                                      {"timeout_seconds", t.timeout_seconds}, {"retries", t.retries}});
  const ExecutorSection& e = c.executor;
  toml::array options;
  for (const std::string& o : e.sbatch_options) options.push_back(o);
  root.insert("executor", toml::table{{"kind", e.kind}, {"partition", e.partition}, {"account", e.account},
                                      {"time_limit", e.time_limit}, {"cpus_per_task", e.cpus_per_task},
                                      {"memory_per_task", e.memory_per_task}, {"sbatch_options", options},
                                      {"resubmissions", e.resubmissions}, {"poll_seconds", e.poll_seconds},
                                      {"probe", e.probe}, {"probe_timeout_seconds", e.probe_timeout_seconds}});
  const FeedbackSection& f = c.feedback;
  root.insert("feedback", toml::table{{"mode", feedback_name(f.mode)}, {"noise", f.noise},
                                      {"comparisons", f.comparisons}, {"poll_seconds", f.poll_seconds},
                                      {"render_videos", f.render_videos}, {"rating", rating_name(f.rating)}});
  std::ostringstream out;
  out << "# The resolved configuration of this run (revolvec evolve --resume reads it).\n"
      << toml::toml_formatter(root) << "\n";
  return out.str();
}

}  // namespace rv::evo
