// An environment's declaration of the variables a reward program may read.
//
// One TOML file per environment (envs/<name>/schema.toml) is the single
// source for the checker (names and types), the environment implementation
// (which must fill exactly these variables, in this order) and the LLM
// prompt (names, units, descriptions). Base variables occupy consecutive f64
// slots in declaration order (bool and int are stored as f64 too); named
// slices are views into a base vector and occupy no slots of their own.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/source/source_file.h"
#include "compiler/types/type.h"

namespace rv {

struct SchemaVariable {
  std::string name;
  Type type;
  std::string unit;         // "m/s", "rad", "" when dimensionless
  std::string description;  // one line
  uint32_t slot = 0;        // first f64 slot in the environment's variable array
  // For a named slice: the base variable and the first element within it.
  std::optional<std::string> slice_of;
  uint32_t slice_start = 0;
};

struct Schema {
  std::string name;         // the environment name programs write after `for`
  std::string title;        // a short human title
  std::string description;  // what the task is, in a few sentences
  std::vector<SchemaVariable> variables;  // base variables, in slot order
  std::vector<SchemaVariable> slices;     // named views into base vectors
  uint32_t slot_count = 0;

  // A base variable or a slice by name (nullptr when not declared).
  const SchemaVariable* find(std::string_view name) const;
  // Every name a program may take as input, base variables first.
  std::vector<std::string> names() const;
};

// Parses and validates a schema. `file` names the text in diagnostics
// (RV4001 for TOML syntax, RV4002 for structure); nullopt on any error.
std::optional<Schema> parse_schema(const SourceFile& file, Diagnostics& diags);

// The schemas a check can resolve by environment name.
class SchemaLibrary {
 public:
  void add(Schema schema);
  const Schema* find(std::string_view env) const;
  std::vector<std::string> names() const;
  const std::vector<Schema>& all() const { return schemas_; }

 private:
  std::vector<Schema> schemas_;
};

}  // namespace rv
