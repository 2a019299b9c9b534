// One mechanism for every configuration revolvec reads (a training's
// settings, an evolution run's): a table of keys, each named once, with the
// field it sets, its type and bounds, and a one-line meaning.
//
// The same table reads TOML files and `--set key=value` overrides, writes
// the resolved configuration back as TOML, prints `key = value` lines and
// lists the keys for `--help-config` and the docs. A typo in a configuration
// otherwise costs a day of training before anyone notices, so unknown keys,
// wrong types and values out of range are errors that name the file
// position and the nearest valid keys; all of them are collected and
// reported together.
//
// Values travel between TOML and the fields as JSON (bool, integer, float,
// string, array, table), so a key may also hold a whole table that is
// passed through (an LLM request's extra fields).
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rv::config {

// One problem with a configuration: where (line and column 0 when the
// value came from --set or has no position) and what.
struct ConfigProblem {
  std::string file;
  int line = 0, column = 0;
  std::string message;
  std::string where() const;  // "file:line:col" or "(from --set)"
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
  explicit ConfigError(std::vector<ConfigProblem> problems);
  // Every problem found (one for an error that is not about a key).
  const std::vector<ConfigProblem>& problems() const { return problems_; }

 private:
  std::vector<ConfigProblem> problems_;
};

using Value = nlohmann::json;

// One key, type-erased: `set` returns "" or what is wrong with the value
// ("must be an integer, got a string"); `get` returns null for a key that
// is unset (an optional left empty), which is then not written.
struct KeySpec {
  std::string name;     // dotted path: "llm.max_tokens", or "steps" at the top level
  std::string kind;     // "an integer in [1, 1000000]", for --help-config
  std::string meaning;  // one line
  std::function<std::string(void* root, const Value& v)> set;
  std::function<Value(const void* root)> get;
  bool hidden = false;  // read (an old spelling) but never written or listed
  // An array of tables (`[[name]]`): each element is read with `item_keys`
  // into the object `append` adds to the field (and returns).
  std::shared_ptr<const std::vector<KeySpec>> item_keys;
  std::function<void*(void* root, std::size_t index)> append;
};

// The text of a file, or ConfigError naming it.
std::string read_text_file(const std::string& path);

// What kind of text a value is printed as by `describe`.
std::string value_text(const Value& v);
// "a string", "an integer", ... (for messages)
std::string type_name(const Value& v);

// The keys of one configuration type. `Root` is the struct the keys fill.
template <class Root>
class Table {
 public:
  explicit Table(std::vector<KeySpec> keys);

  // Reads a TOML document (the file's text; `name` for positions) and then
  // the `--set` overrides into `root`, starting from what `root` holds.
  // Throws ConfigError with every problem, one per line.
  void read(Root& root, const std::string& text, const std::string& name,
            const std::vector<std::string>& overrides = {}) const;
  void read_file(Root& root, const std::string& path, const std::vector<std::string>& overrides = {}) const;
  // One `key=value` (the value is TOML, or a bare word taken as a string).
  void set(Root& root, const std::string& assignment) const;
  // The configuration as TOML that `read` takes back unchanged.
  std::string to_toml(const Root& root, const std::string& header = "") const;
  // `key = value` lines in key order, without the keys in `skip`.
  std::string describe(const Root& root, const std::vector<std::string>& skip = {}) const;
  // Every key with its kind, default and meaning: as text, and as a
  // Markdown table for the docs.
  std::string help(const Root& defaults) const;
  std::string markdown(const Root& defaults) const;
  std::vector<std::string> names() const;
  const std::vector<KeySpec>& keys() const { return keys_; }

 private:
  std::vector<KeySpec> keys_;
};

// The untyped work behind Table<Root>.
namespace detail {
void read_document(const std::vector<KeySpec>& keys, void* root, const std::string& text,
                   const std::string& name, const std::vector<std::string>& overrides);
void set_assignment(const std::vector<KeySpec>& keys, void* root, const std::string& assignment);
std::string to_toml(const std::vector<KeySpec>& keys, const void* root, const std::string& header);
std::string describe(const std::vector<KeySpec>& keys, const void* root, const std::vector<std::string>& skip);
std::string help(const std::vector<KeySpec>& keys, const void* defaults);
std::string markdown(const std::vector<KeySpec>& keys, const void* defaults);
Value object_value(const std::vector<KeySpec>& keys, const void* item);
std::string range_text(double lo, double hi);
std::string range_prefix(double lo, double hi);  // "in [0, 1]" or ">= 1"
std::string check_number(const Value& v, double lo, double hi, bool integer);
}  // namespace detail

template <class Root>
Table<Root>::Table(std::vector<KeySpec> keys) : keys_(std::move(keys)) {}

template <class Root>
void Table<Root>::read(Root& root, const std::string& text, const std::string& name,
                       const std::vector<std::string>& overrides) const {
  detail::read_document(keys_, &root, text, name, overrides);
}

template <class Root>
void Table<Root>::read_file(Root& root, const std::string& path, const std::vector<std::string>& overrides) const {
  read(root, read_text_file(path), path, overrides);
}

template <class Root>
void Table<Root>::set(Root& root, const std::string& assignment) const {
  detail::set_assignment(keys_, &root, assignment);
}

template <class Root>
std::string Table<Root>::to_toml(const Root& root, const std::string& header) const {
  return detail::to_toml(keys_, &root, header);
}

template <class Root>
std::string Table<Root>::describe(const Root& root, const std::vector<std::string>& skip) const {
  return detail::describe(keys_, &root, skip);
}

template <class Root>
std::string Table<Root>::help(const Root& defaults) const {
  return detail::help(keys_, &defaults);
}

template <class Root>
std::string Table<Root>::markdown(const Root& defaults) const {
  return detail::markdown(keys_, &defaults);
}

template <class Root>
std::vector<std::string> Table<Root>::names() const {
  std::vector<std::string> out;
  for (const KeySpec& k : keys_) {
    if (!k.hidden) out.push_back(k.name);
  }
  return out;
}

// A key's name and its field, written once: RV_CONFIG_FIELD(llm.model) is
// the key "llm.model" and the field c.llm.model, for the builders below.
#define RV_CONFIG_FIELD(path) #path, [](auto& c) -> auto& { return c.path; }

// The type of the field a `field` accessor reaches.
template <class Root, class F>
using FieldT = std::decay_t<std::invoke_result_t<F, Root&>>;

// Builders. `field` is a generic lambda returning a reference to the field,
// for const and non-const roots alike: [](auto& c) -> auto& { return c.llm.model; }.
template <class Root, class F>
KeySpec key(std::string name, std::string kind, std::string meaning, F field,
            std::function<std::string(FieldT<Root, F>&, const Value&)> set,
            std::function<Value(const FieldT<Root, F>&)> get) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = std::move(kind);
  k.meaning = std::move(meaning);
  k.set = [field, set](void* r, const Value& v) { return set(field(*static_cast<Root*>(r)), v); };
  k.get = [field, get](const void* r) { return get(field(*static_cast<const Root*>(r))); };
  return k;
}

// An integer (any integral type) in [lo, hi].
template <class Root, class F>
KeySpec integer(std::string name, F field, int64_t lo, int64_t hi, std::string meaning) {
  using T = FieldT<Root, F>;
  return key<Root>(
      std::move(name), "an integer " + detail::range_prefix(static_cast<double>(lo), static_cast<double>(hi)),
      std::move(meaning), field,
      [lo, hi](T& out, const Value& v) {
        std::string why = detail::check_number(v, static_cast<double>(lo), static_cast<double>(hi), true);
        if (why.empty()) out = static_cast<T>(v.get<int64_t>());
        return why;
      },
      [](const T& x) { return Value(static_cast<int64_t>(x)); });
}

// A float in [lo, hi] (integers are taken as floats).
template <class Root, class F>
KeySpec number(std::string name, F field, double lo, double hi, std::string meaning) {
  return key<Root>(
      std::move(name), "a number " + detail::range_prefix(lo, hi), std::move(meaning), field,
      [lo, hi](double& out, const Value& v) {
        std::string why = detail::check_number(v, lo, hi, false);
        if (why.empty()) out = v.get<double>();
        return why;
      },
      [](const double& x) { return Value(x); });
}

// An optional float: absent means unset (and is not written back).
template <class Root, class F>
KeySpec optional_number(std::string name, F field, double lo, double hi, std::string meaning) {
  return key<Root>(
      std::move(name), "a number " + detail::range_prefix(lo, hi) + " (unset: not sent)", std::move(meaning), field,
      [lo, hi](std::optional<double>& out, const Value& v) {
        std::string why = detail::check_number(v, lo, hi, false);
        if (why.empty()) out = v.get<double>();
        return why;
      },
      [](const std::optional<double>& x) { return x ? Value(*x) : Value(); });
}

template <class Root, class F>
KeySpec optional_integer(std::string name, F field, int64_t lo, int64_t hi, std::string meaning) {
  return key<Root>(
      std::move(name),
      "an integer " + detail::range_prefix(static_cast<double>(lo), static_cast<double>(hi)) + " (unset: not sent)",
      std::move(meaning), field,
      [lo, hi](std::optional<int64_t>& out, const Value& v) {
        std::string why = detail::check_number(v, static_cast<double>(lo), static_cast<double>(hi), true);
        if (why.empty()) out = v.get<int64_t>();
        return why;
      },
      [](const std::optional<int64_t>& x) { return x ? Value(*x) : Value(); });
}

template <class Root, class F>
KeySpec boolean(std::string name, F field, std::string meaning) {
  return key<Root>(
      std::move(name), "true or false", std::move(meaning), field,
      [](bool& out, const Value& v) -> std::string {
        if (!v.is_boolean()) return "must be true or false, got " + type_name(v);
        out = v.get<bool>();
        return "";
      },
      [](const bool& x) { return Value(x); });
}

// A string; `pattern` (when given) must match it whole, `what` says what it
// should look like. With `integers_as_text`, a non-negative integer is taken
// as its decimal text (Slurm's minutes and megabytes).
struct StringRule {
  bool allow_empty = false;
  std::optional<std::regex> pattern;
  std::string what;
  bool integers_as_text = false;
};
inline StringRule may_be_empty() {
  StringRule r;
  r.allow_empty = true;
  return r;
}

template <class Root, class F>
KeySpec string(std::string name, F field, std::string meaning, StringRule rule = {}) {
  std::string kind = rule.what.empty() ? (rule.allow_empty ? "a string" : "a non-empty string") : rule.what;
  return key<Root>(
      std::move(name), kind, std::move(meaning), field,
      [rule](std::string& out, const Value& v) -> std::string {
        std::string s;
        if (rule.integers_as_text && v.is_number_integer() && v.get<int64_t>() >= 0) {
          s = std::to_string(v.get<int64_t>());
        } else if (!v.is_string()) {
          return "must be a string, got " + type_name(v);
        } else {
          s = v.get<std::string>();
        }
        if (s.empty() && !rule.allow_empty) return "must not be empty";
        if (!s.empty() && rule.pattern && !std::regex_match(s, *rule.pattern)) {
          return "must be " + rule.what + ", got `" + s + "`";
        }
        out = std::move(s);
        return "";
      },
      [](const std::string& x) { return Value(x); });
}

// An optional string: absent (or "") means unset.
template <class Root, class F>
KeySpec optional_string(std::string name, F field, std::string meaning, std::vector<std::string> choices = {}) {
  std::string kind = "a string (unset: not sent)";
  if (!choices.empty()) {
    kind = "one of";
    for (const std::string& c : choices) kind += (kind == "one of" ? " " : ", ") + c;
    kind += " (unset: not sent)";
  }
  return key<Root>(
      std::move(name), kind, std::move(meaning), field,
      [choices, kind](std::optional<std::string>& out, const Value& v) -> std::string {
        if (!v.is_string()) return "must be a string, got " + type_name(v);
        std::string s = v.get<std::string>();
        if (s.empty()) {
          out.reset();
          return "";
        }
        bool known = choices.empty();
        for (const std::string& c : choices) known = known || c == s;
        if (!known) return "must be " + kind.substr(0, kind.find(" (unset")) + ", got `" + s + "`";
        out = std::move(s);
        return "";
      },
      [](const std::optional<std::string>& x) { return x ? Value(*x) : Value(); });
}

// One of named values of an enum (or any copyable type).
template <class Root, class F, class E = FieldT<Root, F>>
KeySpec choice(std::string name, F field, std::vector<std::pair<std::string, E>> options, std::string meaning) {
  std::string kind = "one of ";
  for (std::size_t i = 0; i < options.size(); ++i) kind += (i ? ", " : "") + options[i].first;
  return key<Root>(
      std::move(name), kind, std::move(meaning), field,
      [options, kind](E& out, const Value& v) -> std::string {
        for (const auto& [n, value] : options) {
          if (v.is_string() && v.get<std::string>() == n) {
            out = value;
            return "";
          }
        }
        return "must be " + kind;
      },
      [options](const E& x) {
        for (const auto& [n, value] : options) {
          if (value == x) return Value(n);
        }
        return Value();
      });
}

// An array of strings; `each` (when set) checks every element.
template <class Root, class F>
KeySpec strings(std::string name, F field, std::string meaning, bool allow_empty = false,
                std::function<std::string(const std::string&)> each = {}) {
  return key<Root>(
      std::move(name), allow_empty ? "an array of strings" : "a non-empty array of strings", std::move(meaning),
      field,
      [allow_empty, each](std::vector<std::string>& out, const Value& v) -> std::string {
        bool ok = v.is_array() && (allow_empty || !v.empty());
        std::vector<std::string> items;
        for (const Value& e : v.is_array() ? v : Value::array()) {
          if (!e.is_string()) ok = false;
          else items.push_back(e.get<std::string>());
        }
        if (!ok) return allow_empty ? "must be an array of strings" : "must be a non-empty array of strings";
        for (const std::string& s : items) {
          if (std::string why = each ? each(s) : ""; !why.empty()) return why;
        }
        out = std::move(items);
        return "";
      },
      [](const std::vector<std::string>& x) { return Value(x); });
}

// A non-empty array of positive integers (layer widths).
template <class Root, class F>
KeySpec widths(std::string name, F field, std::string meaning) {
  return key<Root>(
      std::move(name), "an array of positive integers", std::move(meaning), field,
      [](std::vector<int>& out, const Value& v) -> std::string {
        std::vector<int> w;
        for (const Value& e : v.is_array() ? v : Value::array()) {
          if (!e.is_number_integer() || e.get<int64_t>() <= 0 || e.get<int64_t>() > 1 << 20) {
            return "must be a list of positive layer widths such as [256, 256]";
          }
          w.push_back(static_cast<int>(e.get<int64_t>()));
        }
        if (w.empty()) return "must be a list of positive layer widths such as [256, 256]";
        out = std::move(w);
        return "";
      },
      [](const std::vector<int>& x) { return Value(x); });
}

// A number, or an array of numbers (bounds per element, or one for all).
template <class Root, class F>
KeySpec numbers(std::string name, F field, std::string meaning) {
  return key<Root>(
      std::move(name), "a number or an array of numbers", std::move(meaning), field,
      [](std::vector<double>& out, const Value& v) -> std::string {
        std::vector<double> x;
        if (v.is_number()) x.push_back(v.get<double>());
        for (const Value& e : v.is_array() ? v : Value::array()) {
          if (!e.is_number()) return "must be a number or an array of numbers";
          x.push_back(e.get<double>());
        }
        if (x.empty()) return "must be a number or a non-empty array of numbers";
        out = std::move(x);
        return "";
      },
      [](const std::vector<double>& x) { return x.empty() ? Value() : x.size() == 1 ? Value(x[0]) : Value(x); });
}

// An array of integers in [lo, hi].
template <class Root, class F>
KeySpec integers(std::string name, F field, int64_t lo, int64_t hi, std::string meaning) {
  return key<Root>(
      std::move(name), "an array of integers " + detail::range_prefix(static_cast<double>(lo), static_cast<double>(hi)),
      std::move(meaning), field,
      [lo, hi](std::vector<int>& out, const Value& v) -> std::string {
        std::vector<int> x;
        for (const Value& e : v.is_array() ? v : Value::array()) {
          std::string why = detail::check_number(e, static_cast<double>(lo), static_cast<double>(hi), true);
          if (!why.empty()) return "has an element that " + why;
          x.push_back(static_cast<int>(e.get<int64_t>()));
        }
        if (!v.is_array()) return "must be an array of integers";
        out = std::move(x);
        return "";
      },
      [](const std::vector<int>& x) { return x.empty() ? Value() : Value(x); });
}

// A table passed through as JSON (an object); empty means unset.
template <class Root, class F>
KeySpec table(std::string name, F field, std::string meaning) {
  return key<Root>(
      std::move(name), "a table", std::move(meaning), field,
      [](Value& out, const Value& v) -> std::string {
        if (!v.is_object()) return "must be a table, got " + type_name(v);
        out = v;
        return "";
      },
      [](const Value& x) { return x.is_object() && !x.empty() ? x : Value(); });
}

// An array of tables, each read with `items`' keys into one element of a
// std::vector<Item> field (aspects of a task: [[aspects]] label = ...).
template <class Root, class Item, class F>
KeySpec records(std::string name, F field, const Table<Item>& items, std::string meaning) {
  auto item_keys = std::make_shared<const std::vector<KeySpec>>(items.keys());
  KeySpec k;
  k.name = std::move(name);
  k.kind = "an array of tables ([[" + k.name + "]])";
  k.meaning = std::move(meaning);
  k.set = [](void*, const Value&) { return std::string("must be an array of tables"); };
  k.get = [field, item_keys](const void* r) {
    Value out = Value::array();
    for (const Item& item : field(*static_cast<Root*>(const_cast<void*>(r)))) {
      out.push_back(detail::object_value(*item_keys, &item));
    }
    return out.empty() ? Value() : out;
  };
  k.item_keys = item_keys;
  k.append = [field](void* r, std::size_t index) -> void* {
    auto& list = field(*static_cast<Root*>(r));
    if (index == 0) list.clear();  // a document's [[name]] replaces what the root held
    return &list.emplace_back();
  };
  return k;
}

}  // namespace rv::config
