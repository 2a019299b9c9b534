// Syntax tree to checked program: the pass that resolves names against the
// environment's schema and the program's definitions, types every
// expression, and lowers statement-level `if` to selects.
//
// Why it exists as a separate stage: it is where an LLM-written reward that
// parses but cannot run is rejected (unknown variables, wrong types, vectors
// of the wrong length, out-of-bounds constant indices), with messages that
// name the nearest valid alternative. Errors do not stop the pass: every
// statement is checked, so one run reports every independent mistake.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/diagnostic.h"
#include "compiler/schema/schema.h"
#include "compiler/syntax/ast.h"

namespace rv {

struct CheckContext {
  // The schema to check against; null when the program's environment is
  // unknown (RV1001 is reported and inputs are typed by their annotations).
  const Schema* schema = nullptr;
  // Environments that exist, for RV1001's suggestions.
  std::vector<std::string> known_envs;
  // True when the schema was chosen with --schema/--env rather than by name.
  bool schema_overridden = false;
  // The parser reported errors: the program is what survived them (some
  // statements may be missing), so "defines no reward" would only repeat
  // them, and the names of statements that did not parse are not unknown.
  bool after_syntax_errors = false;
  std::vector<std::string> unparsed_names;
};

// Components a program may define (the implicit total sums them in order).
inline constexpr std::size_t kMaxComponents = 256;

// nullopt when any error was reported.
std::optional<checked::Program> check_program(const syntax::Program& program,
                                              const CheckContext& context, Diagnostics& diags);

}  // namespace rv
