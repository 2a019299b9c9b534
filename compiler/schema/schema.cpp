#include "compiler/schema/schema.h"

#include <cctype>
#include <set>
#include <toml++/toml.h>

#include "compiler/syntax/ast.h"

namespace rv {

const SchemaVariable* Schema::find(std::string_view wanted) const {
  for (const SchemaVariable& v : variables) {
    if (v.name == wanted) return &v;
  }
  for (const SchemaVariable& v : slices) {
    if (v.name == wanted) return &v;
  }
  return nullptr;
}

std::vector<std::string> Schema::names() const {
  std::vector<std::string> out;
  for (const SchemaVariable& v : variables) out.push_back(v.name);
  for (const SchemaVariable& v : slices) out.push_back(v.name);
  return out;
}

void SchemaLibrary::add(Schema schema) {
  for (Schema& s : schemas_) {
    if (s.name == schema.name) {
      s = std::move(schema);
      return;
    }
  }
  schemas_.push_back(std::move(schema));
}

const Schema* SchemaLibrary::find(std::string_view env) const {
  for (const Schema& s : schemas_) {
    if (s.name == env) return &s;
  }
  return nullptr;
}

std::vector<std::string> SchemaLibrary::names() const {
  std::vector<std::string> out;
  for (const Schema& s : schemas_) out.push_back(s.name);
  return out;
}

namespace {

SourceSpan span_of(const toml::node& node) {
  const toml::source_region& r = node.source();
  auto line = static_cast<uint32_t>(r.begin.line);
  auto col = static_cast<uint32_t>(r.begin.column);
  if (line == 0) return {};
  return SourceSpan{line, col, line, col + 1};
}

bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return !syntax::is_reserved_word(s);
}

class SchemaReader {
 public:
  SchemaReader(const SourceFile& file, Diagnostics& diags) : file_(file), diags_(diags) {}

  std::optional<Schema> read(const toml::table& root) {
    Schema schema;
    allow_keys(root, {"environment", "variable", "slice"}, "the schema");
    const toml::table* env = root["environment"].as_table();
    if (!env) {
      fail(root, "missing [environment] table with the environment's name");
      return std::nullopt;
    }
    allow_keys(*env, {"name", "title", "description"}, "[environment]");
    schema.name = required_string(*env, "name", "[environment]");
    schema.title = optional_string(*env, "title");
    schema.description = optional_string(*env, "description");
    if (!schema.name.empty() && !is_identifier(schema.name)) {
      fail(*env->get("name"), "environment name `" + schema.name + "` is not an identifier");
    }
    read_variables(root, schema);
    read_slices(root, schema);
    if (failed_) return std::nullopt;
    return schema;
  }

 private:
  const SourceFile& file_;
  Diagnostics& diags_;
  bool failed_ = false;
  std::set<std::string> names_;

  void fail(const toml::node& where, const std::string& message) {
    diags_.error("RV4002", span_of(where), message).set_file(file_.name());
    failed_ = true;
  }

  void allow_keys(const toml::table& t, std::initializer_list<std::string_view> keys,
                  const std::string& what) {
    for (auto&& [key, value] : t) {
      bool known = false;
      for (std::string_view k : keys) known |= key.str() == k;
      if (!known) fail(value, "unknown key `" + std::string(key.str()) + "` in " + what);
    }
  }

  std::string required_string(const toml::table& t, std::string_view key, const std::string& what) {
    const toml::node* n = t.get(key);
    if (!n) {
      fail(t, what + " needs a `" + std::string(key) + "` string");
      return "";
    }
    if (!n->is_string()) {
      fail(*n, "`" + std::string(key) + "` must be a string");
      return "";
    }
    return n->as_string()->get();
  }

  std::string optional_string(const toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n) return "";
    if (!n->is_string()) {
      fail(*n, "`" + std::string(key) + "` must be a string");
      return "";
    }
    return n->as_string()->get();
  }

  std::optional<int64_t> optional_int(const toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) {
      fail(*n, "`" + std::string(key) + "` must be an integer");
      return std::nullopt;
    }
    return n->as_integer()->get();
  }

  const toml::array* table_array(const toml::table& root, std::string_view key) {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      fail(*n, "`" + std::string(key) + "` must be written as [[" + std::string(key) + "]] tables");
      return nullptr;
    }
    return arr;
  }

  bool claim_name(const toml::table& t, const std::string& name) {
    if (name.empty()) return false;
    if (!is_identifier(name)) {
      fail(*t.get("name"), "`" + name + "` is not an identifier (or is a reserved word)");
      return false;
    }
    if (!names_.insert(name).second) {
      fail(*t.get("name"), "`" + name + "` is declared twice");
      return false;
    }
    return true;
  }

  void read_variables(const toml::table& root, Schema& schema) {
    const toml::array* vars = table_array(root, "variable");
    if (!vars || vars->empty()) {
      if (!failed_) fail(root, "the schema declares no [[variable]]");
      return;
    }
    for (const toml::node& node : *vars) {
      const toml::table& t = *node.as_table();
      allow_keys(t, {"name", "type", "unit", "description"}, "a [[variable]]");
      SchemaVariable v;
      v.name = required_string(t, "name", "a [[variable]]");
      std::string type = required_string(t, "type", "a [[variable]]");
      v.unit = optional_string(t, "unit");
      v.description = required_string(t, "description", "a [[variable]]");
      if (!claim_name(t, v.name) || type.empty()) continue;
      std::optional<Type> parsed = parse_type(type);
      if (!parsed) {
        fail(*t.get("type"), "`" + type + "` is not a type (float, int, bool or float[N])");
        continue;
      }
      v.type = *parsed;
      v.slot = schema.slot_count;
      schema.slot_count += v.type.width();
      schema.variables.push_back(std::move(v));
    }
  }

  void read_slices(const toml::table& root, Schema& schema) {
    const toml::array* slices = table_array(root, "slice");
    if (!slices) return;
    for (const toml::node& node : *slices) {
      const toml::table& t = *node.as_table();
      allow_keys(t, {"name", "of", "index", "start", "stop", "unit", "description"}, "a [[slice]]");
      SchemaVariable v;
      v.name = required_string(t, "name", "a [[slice]]");
      std::string of = required_string(t, "of", "a [[slice]]");
      v.unit = optional_string(t, "unit");
      v.description = required_string(t, "description", "a [[slice]]");
      if (!claim_name(t, v.name) || of.empty()) continue;
      const SchemaVariable* base = nullptr;
      for (const SchemaVariable& b : schema.variables) {
        if (b.name == of) base = &b;
      }
      if (!base || !base->type.is_vector()) {
        fail(*t.get("of"), "slice `" + v.name + "` must be `of` a float[N] variable declared above");
        continue;
      }
      if (slice_bounds(t, *base, v)) schema.slices.push_back(std::move(v));
    }
  }

  bool slice_bounds(const toml::table& t, const SchemaVariable& base, SchemaVariable& v) {
    std::optional<int64_t> index = optional_int(t, "index");
    std::optional<int64_t> start = optional_int(t, "start");
    std::optional<int64_t> stop = optional_int(t, "stop");
    const int64_t n = base.type.length;
    if (index && !start && !stop) {
      if (*index < 0 || *index >= n) {
        fail(*t.get("index"), "index " + std::to_string(*index) + " is outside " + base.name +
                                  " (0.." + std::to_string(n - 1) + ")");
        return false;
      }
      v.type = Type::float_();
      v.slice_start = static_cast<uint32_t>(*index);
    } else if (!index && start && stop) {
      if (*start < 0 || *stop > n || *start >= *stop) {
        fail(*t.get("start"), "slice [" + std::to_string(*start) + ", " + std::to_string(*stop) +
                                  ") is empty or outside " + base.name + " (length " +
                                  std::to_string(n) + ")");
        return false;
      }
      v.type = Type::vector(static_cast<uint32_t>(*stop - *start));
      v.slice_start = static_cast<uint32_t>(*start);
    } else {
      fail(t, "slice `" + v.name + "` needs either `index` or both `start` and `stop`");
      return false;
    }
    v.slice_of = base.name;
    v.slot = base.slot + v.slice_start;
    return true;
  }
};

}  // namespace

std::optional<Schema> parse_schema(const SourceFile& file, Diagnostics& diags) {
  toml::table root;
  try {
    root = toml::parse(file.text(), file.name());
  } catch (const toml::parse_error& e) {
    const toml::source_region& r = e.source();
    auto line = static_cast<uint32_t>(r.begin.line);
    auto col = static_cast<uint32_t>(r.begin.column);
    diags.error("RV4001", SourceSpan{line, col, line, col + 1}, std::string(e.description()))
        .set_file(file.name());
    return std::nullopt;
  }
  return SchemaReader(file, diags).read(root);
}

}  // namespace rv
