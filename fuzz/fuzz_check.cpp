// libFuzzer target: the whole front end (load from bytes, parse, check
// against the shipped schemas, lint, render diagnostics) on arbitrary input,
// under address and undefined-behaviour sanitizers.
//
// Besides "no crash", it checks two properties on every input that parses:
// the canonical form parses back to an equal syntax tree, and checking the
// canonical form gives the same number of errors and warnings.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"

namespace {

void fail(const char* what, const std::string& text) {
  std::fprintf(stderr, "fuzz_check: %s\n--- canonical form\n%s\n", what, text.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const rv::SchemaLibrary& schemas = rv::envs::builtin_schemas();
  std::string text(reinterpret_cast<const char*>(data), size);
  rv::FrontendResult r = rv::check_text("fuzz.rv", text, schemas);
  std::vector<rv::Diagnostic> diags = r.diags.sorted();
  const rv::SourceFile* source = r.source ? &*r.source : nullptr;
  (void)rv::render_text(diags, source, "fuzz.rv");
  (void)rv::render_json(diags, source, "fuzz.rv");
  if (r.checked) (void)rv::checked::dump(*r.checked);
  if (!r.syntax) return 0;
  (void)rv::syntax::dump(*r.syntax);

  std::string printed = rv::syntax::print_program(*r.syntax);
  rv::FrontendResult again = rv::check_text("fuzz.rv", printed, schemas);
  bool had_builder_errors = r.diags.has_errors() && !r.checked && again.syntax;
  if (!again.syntax) {
    // A tree with reported builder errors (malformed numbers, ...) may print
    // text that does not parse; a clean tree must always round-trip.
    if (!r.diags.has_errors()) fail("canonical form does not parse", printed);
    return 0;
  }
  if (!r.diags.has_errors() && !rv::syntax::equal(*r.syntax, *again.syntax)) {
    fail("parse(print(p)) != p", printed);
  }
  if (!r.diags.has_errors() && (again.diags.error_count() != r.diags.error_count() ||
                                again.diags.warning_count() != r.diags.warning_count())) {
    fail("the canonical form checks differently", printed);
  }
  (void)had_builder_errors;
  return 0;
}
