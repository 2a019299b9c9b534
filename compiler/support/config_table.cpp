#include "compiler/support/config_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "compiler/support/text.h"

namespace rv::config {

namespace {

ConfigProblem problem_at(const toml::node& n, std::string message) {
  ConfigProblem p;
  const toml::source_region& r = n.source();
  if (r.begin) {
    p.file = r.path ? *r.path : std::string("config");
    p.line = static_cast<int>(r.begin.line);
    p.column = static_cast<int>(r.begin.column);
  }
  p.message = std::move(message);
  return p;
}

std::string toml_type(const toml::node& n) {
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

// TOML to JSON; dates and times have no JSON form and are reported.
Value to_value(const toml::node& n, std::string& problem) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* b = n.as_boolean()) return b->get();
  if (const auto* a = n.as_array()) {
    Value out = Value::array();
    for (const toml::node& e : *a) out.push_back(to_value(e, problem));
    return out;
  }
  if (const auto* t = n.as_table()) {
    Value out = Value::object();
    for (const auto& [k, v] : *t) out[std::string(k.str())] = to_value(v, problem);
    return out;
  }
  problem = "a date or time is not a value revolvec reads";
  return Value();
}

void insert_value(toml::table& t, const std::string& key, const Value& v);

toml::array to_array(const Value& v) {
  toml::array a;
  for (const Value& e : v) {
    if (e.is_string()) a.push_back(e.get<std::string>());
    else if (e.is_boolean()) a.push_back(e.get<bool>());
    else if (e.is_number_integer()) a.push_back(e.get<int64_t>());
    else if (e.is_number()) a.push_back(e.get<double>());
    else if (e.is_array()) a.push_back(to_array(e));
    else if (e.is_object()) {
      toml::table sub;
      for (const auto& [k, x] : e.items()) insert_value(sub, k, x);
      a.push_back(std::move(sub));
    }
  }
  return a;
}

void insert_value(toml::table& t, const std::string& key, const Value& v) {
  if (v.is_string()) t.insert_or_assign(key, v.get<std::string>());
  else if (v.is_boolean()) t.insert_or_assign(key, v.get<bool>());
  else if (v.is_number_integer()) t.insert_or_assign(key, v.get<int64_t>());
  else if (v.is_number()) t.insert_or_assign(key, v.get<double>());
  else if (v.is_array()) t.insert_or_assign(key, to_array(v));
  else if (v.is_object()) {
    toml::table sub;
    for (const auto& [k, x] : v.items()) insert_value(sub, k, x);
    t.insert_or_assign(key, std::move(sub));
  }
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  for (std::size_t dot; (dot = path.find('.', at)) != std::string::npos; at = dot + 1) {
    parts.push_back(path.substr(at, dot - at));
  }
  parts.push_back(path.substr(at));
  return parts;
}

// The table at `parts` (all but the last), created when missing; nullptr
// when something that is not a table is in the way.
toml::table* table_at(toml::table& root, const std::vector<std::string>& parts) {
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!t->contains(parts[i])) t->insert(parts[i], toml::table{});
    t = (*t)[parts[i]].as_table();
    if (!t) return nullptr;
  }
  return t;
}

bool is_section(const std::vector<KeySpec>& keys, const std::string& path) {
  return std::any_of(keys.begin(), keys.end(),
                     [&](const KeySpec& k) { return k.name.size() > path.size() && k.name.rfind(path + ".", 0) == 0; });
}

const KeySpec* find_key(const std::vector<KeySpec>& keys, const std::string& path) {
  for (const KeySpec& k : keys) {
    if (k.name == path) return &k;
  }
  return nullptr;
}

// The names directly inside `prefix` ("" for the top level): keys and sections.
std::vector<std::string> names_in(const std::vector<KeySpec>& keys, const std::string& prefix, bool sections) {
  std::vector<std::string> out;
  for (const KeySpec& k : keys) {
    if (k.hidden || k.name.rfind(prefix, 0) != 0) continue;
    std::string rest = k.name.substr(prefix.size());
    std::size_t dot = rest.find('.');
    if ((dot != std::string::npos) != sections) continue;
    std::string name = rest.substr(0, dot);
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

// Keys elsewhere whose own name is `name` ("generations" -> run.generations).
std::vector<std::string> same_name_elsewhere(const std::vector<KeySpec>& keys, const std::string& name) {
  std::vector<std::string> out;
  for (const KeySpec& k : keys) {
    std::size_t dot = k.name.rfind('.');
    if (!k.hidden && dot != std::string::npos && k.name.substr(dot + 1) == name) out.push_back(k.name);
  }
  return out;
}

ConfigProblem unknown_key(const std::vector<KeySpec>& keys, const std::string& prefix, const std::string& shown,
                          const std::string& name, const toml::node& n) {
  std::vector<std::string> sections = names_in(keys, prefix, true), leaves = names_in(keys, prefix, false);
  std::string path = shown + name;
  std::vector<std::string> all = leaves;
  all.insert(all.end(), sections.begin(), sections.end());
  std::vector<std::string> near = nearest_names(name, all, 2);
  for (std::string& s : near) s = shown + s;
  if (near.empty()) near = same_name_elsewhere(keys, name);
  std::string hint = near.empty() ? "" : fmt::format("did you mean {}? ", quoted_list(near));
  if (shown.empty() && leaves.empty()) {
    return problem_at(n, fmt::format("unknown {} `{}` ({}known tables: {})", n.is_table() ? "table" : "key", path,
                                     hint, fmt::join(sections, ", ")));
  }
  return problem_at(n, fmt::format("unknown key `{}` ({}known keys{}: {})", path, hint,
                                   shown.empty() ? "" : fmt::format(" in [{}]", shown.substr(0, shown.size() - 1)),
                                   fmt::join(all, ", ")));
}

void walk(const std::vector<KeySpec>& keys, void* root, const toml::table& t, const std::string& prefix,
          const std::string& shown, std::vector<ConfigProblem>& errors);

// [[name]]: every element is a table read with the key's item keys.
void walk_records(const KeySpec& key, void* root, const toml::node& node, const std::string& shown,
                  std::vector<ConfigProblem>& errors) {
  const toml::array* a = node.as_array();
  if (!a || !a->is_array_of_tables()) {
    errors.push_back(problem_at(node, fmt::format("`{}` must be an array of tables ([[{}]])", shown + key.name, key.name)));
    return;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    void* item = key.append(root, k);
    walk(*key.item_keys, item, *(*a)[k].as_table(), "", fmt::format("{}{}[{}].", shown, key.name, k), errors);
  }
}

void walk(const std::vector<KeySpec>& keys, void* root, const toml::table& t, const std::string& prefix,
          const std::string& shown, std::vector<ConfigProblem>& errors) {
  for (const auto& [k, node] : t) {
    std::string name(k.str()), path = prefix + name;
    if (const KeySpec* key = find_key(keys, path)) {
      if (key->item_keys) {
        walk_records(*key, root, node, shown + prefix, errors);
        continue;
      }
      std::string problem;
      Value v = to_value(node, problem);
      if (problem.empty()) problem = key->set(root, v);
      if (!problem.empty()) errors.push_back(problem_at(node, fmt::format("`{}` {}", shown + path, problem)));
    } else if (is_section(keys, path)) {
      if (const toml::table* sub = node.as_table()) walk(keys, root, *sub, path + ".", shown, errors);
      else errors.push_back(problem_at(node, fmt::format("`{}` must be a table ([{}]), got {}", shown + path, path,
                                                          toml_type(node))));
    } else {
      errors.push_back(unknown_key(keys, prefix, shown + prefix, name, node));
    }
  }
}

void apply_override(toml::table& root, const std::string& item) {
  std::size_t eq = item.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(fmt::format("--set `{}`: expected key=value, e.g. training.steps=5000", item));
  }
  std::string path = item.substr(0, eq), value = item.substr(eq + 1);
  std::vector<std::string> parts = split_path(path);
  for (const std::string& p : parts) {
    if (p.empty()) throw ConfigError(fmt::format("--set `{}`: `{}` is not a key", item, path));
  }
  toml::table* t = table_at(root, parts);
  if (!t) throw ConfigError(fmt::format("--set `{}`: a part of `{}` is not a table", item, path));
  try {
    toml::table parsed = toml::parse("v = " + value);
    t->insert_or_assign(parts.back(), *parsed.get("v"));
  } catch (const toml::parse_error&) {
    t->insert_or_assign(parts.back(), value);  // a bare word: a string
  }
}

std::string format_bound(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == std::floor(x) && std::fabs(x) < 9.2e18) return fmt::format("{}", static_cast<int64_t>(x));
  return fmt::format("{}", x);
}

}  // namespace

std::string type_name(const Value& v) {
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer()) return "an integer";
  if (v.is_number()) return "a float";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "a table";
  return "nothing";
}

std::string value_text(const Value& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_number()) return format_double(v.get<double>());
  if (v.is_array()) {
    std::string out;
    for (const Value& e : v) out += (out.empty() ? "" : ", ") + value_text(e);
    return "[" + out + "]";
  }
  if (v.is_null()) return "(unset)";
  return v.dump();
}

std::string ConfigProblem::where() const {
  if (line == 0) return file.empty() ? "(from --set)" : file;
  return fmt::format("{}:{}:{}", file, line, column);
}

namespace {

std::string joined(const std::vector<ConfigProblem>& problems) {
  std::vector<std::string> lines;
  for (const ConfigProblem& p : problems) lines.push_back(p.where() + ": " + p.message);
  return fmt::format("{}", fmt::join(lines, "\n"));
}

}  // namespace

ConfigError::ConfigError(std::vector<ConfigProblem> problems)
    : std::runtime_error(joined(problems)), problems_(std::move(problems)) {}

namespace detail {

Value object_value(const std::vector<KeySpec>& keys, const void* item) {
  Value out = Value::object();
  for (const KeySpec& k : keys) {
    Value v = k.get(item);
    if (!v.is_null() && !k.hidden) out[k.name] = v;
  }
  return out;
}

std::string range_text(double lo, double hi) {
  bool open_top = hi >= 9.2e18, open_bottom = lo <= -9.2e18;
  if (open_top && open_bottom) return "(any)";
  if (open_top) return fmt::format(">= {}", format_bound(lo));
  return fmt::format("[{}, {}]", format_bound(lo), format_bound(hi));
}

std::string range_prefix(double lo, double hi) {
  std::string r = range_text(lo, hi);
  return r[0] == '[' ? "in " + r : r;
}

std::string check_number(const Value& v, double lo, double hi, bool integer) {
  if (integer && !v.is_number_integer()) return "must be an integer, got " + type_name(v);
  if (!integer && !v.is_number()) return "must be a number, got " + type_name(v);
  double x = v.get<double>();
  if (std::isnan(x) || x < lo || x > hi) {
    std::string range = range_text(lo, hi);
    return fmt::format("must be {}{}, got {}", range[0] == '[' ? "in " : "", range,
                       integer ? std::to_string(v.get<int64_t>()) : fmt::format("{}", x));
  }
  return "";
}

void read_document(const std::vector<KeySpec>& keys, void* root, const std::string& text, const std::string& name,
                   const std::vector<std::string>& overrides) {
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const toml::source_region& r = e.source();
    throw ConfigError({ConfigProblem{name, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column),
                                     fmt::format("not valid TOML: {}", e.description())}});
  }
  for (const std::string& o : overrides) apply_override(doc, o);
  std::vector<ConfigProblem> errors;
  walk(keys, root, doc, "", "", errors);
  if (!errors.empty()) throw ConfigError(std::move(errors));
}

void set_assignment(const std::vector<KeySpec>& keys, void* root, const std::string& assignment) {
  read_document(keys, root, "", "--set", {assignment});
}

std::string to_toml(const std::vector<KeySpec>& keys, const void* root, const std::string& header) {
  toml::table doc;
  for (const KeySpec& k : keys) {
    if (k.hidden) continue;
    Value v = k.get(root);
    if (v.is_null()) continue;
    std::vector<std::string> parts = split_path(k.name);
    if (toml::table* t = table_at(doc, parts)) insert_value(*t, parts.back(), v);
  }
  std::ostringstream out;
  out << header << toml::toml_formatter(doc) << "\n";
  return out.str();
}

std::string describe(const std::vector<KeySpec>& keys, const void* root, const std::vector<std::string>& skip) {
  std::map<std::string, std::string> lines;
  for (const KeySpec& k : keys) {
    if (k.hidden || std::find(skip.begin(), skip.end(), k.name) != skip.end()) continue;
    lines[k.name] = value_text(k.get(root));
  }
  std::string out;
  for (const auto& [name, value] : lines) out += name + " = " + value + "\n";
  return out;
}

// A key's default as help and the docs show it: "required" for a
// non-empty string without one, "unset" for an optional left out.
std::string default_text(const KeySpec& k, const Value& d) {
  if (d.is_null()) return "unset";
  if (d.is_string() && d.get<std::string>().empty()) return k.kind.rfind("a non-empty", 0) == 0 ? "required" : "\"\"";
  if (d.is_number_float()) return fmt::format("{}", d.get<double>());
  if (d.is_array() && !d.empty() && d[0].is_string()) return d.dump();
  return value_text(d);
}

std::string help(const std::vector<KeySpec>& keys, const void* defaults) {
  std::string out;
  for (const KeySpec& k : keys) {
    if (k.hidden) continue;
    std::string d = default_text(k, k.get(defaults));
    out += fmt::format("{}\n    {}; {}\n    {}\n", k.name, k.kind, d == "required" ? d : "default " + d, k.meaning);
  }
  return out;
}

std::string markdown(const std::vector<KeySpec>& keys, const void* defaults) {
  std::string out = "| key | value | default | meaning |\n|---|---|---|---|\n";
  for (const KeySpec& k : keys) {
    if (k.hidden) continue;
    std::string cell;
    for (char c : default_text(k, k.get(defaults))) cell += c == '|' ? std::string("\\|") : std::string(1, c);
    out += fmt::format("| `{}` | {} | `{}` | {} |\n", k.name, k.kind, cell, k.meaning);
  }
  return out;
}

}  // namespace detail

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("cannot read the configuration file {}", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace rv::config
