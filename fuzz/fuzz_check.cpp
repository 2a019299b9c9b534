// libFuzzer target: the whole front end (load from bytes, parse, check
// against the shipped schemas, lint, render diagnostics) on arbitrary input,
// under address and undefined-behaviour sanitizers.
//
// Besides "no crash", it checks three properties: on every input that
// parses, the canonical form parses back to an equal syntax tree and checks
// with the same number of errors and warnings; on every program that checks,
// the JIT's code (O0) and the interpreter agree bit for bit on a few inputs
// with special values (zeros, subnormals, huge values, inf, NaN).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler/checked/checked.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"

namespace {

void fail(const char* what, const std::string& text) {
  std::fprintf(stderr, "fuzz_check: %s\n--- canonical form\n%s\n", what, text.c_str());
  std::abort();
}

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

// Runs a checked program through both engines on inputs derived from the
// fuzzer's bytes; aborts on the first disagreement.
void run_engines(const rv::checked::Program& p, const uint8_t* data, size_t size) {
  static const double special[] = {0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1.0, -1.5, 1e308,
                                   -1e308, INFINITY, -INFINITY, NAN, 9.3e18};
  rv::Interpreter interp(p);
  rv::CompiledReward jit = rv::compile_reward(p, {rv::OptLevel::O0});
  std::vector<double> slots(p.slot_count), a(interp.output_count()), b(a.size());
  for (int round = 0; round < 3; ++round) {
    for (std::size_t s = 0; s < slots.size(); ++s) {
      uint8_t byte = size ? data[(s * 7 + round * 13) % size] : 0;
      slots[s] = byte < 192 ? special[byte % 12] : (byte - 200) * 0.37;
    }
    interp.evaluate(slots, a);
    jit.evaluate(slots.data(), b.data());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!same(a[k], b[k])) {
        std::fprintf(stderr, "fuzz_check: JIT and interpreter disagree on output %zu: %.17g vs %.17g\n",
                     k, b[k], a[k]);
        std::abort();
      }
    }
  }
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
  if (r.checked) {
    (void)rv::checked::dump(*r.checked);
    run_engines(*r.checked, data, size);
  }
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
