#include "compiler/frontend.h"

#include "compiler/check/check.h"
#include "compiler/lint/lint.h"
#include "compiler/parse/parse.h"

namespace rv {

namespace {

CheckContext context_for(const syntax::Program& program, const SchemaLibrary& schemas,
                         const FrontendOptions& options) {
  CheckContext ctx;
  ctx.known_envs = schemas.names();
  if (options.schema_override) {
    ctx.schema = options.schema_override;
    ctx.schema_overridden = true;
  } else if (options.env_override) {
    ctx.schema = schemas.find(*options.env_override);
    ctx.schema_overridden = true;
  } else {
    ctx.schema = schemas.find(program.env);
  }
  return ctx;
}

void run_stages(FrontendResult& r, const SchemaLibrary& schemas, const FrontendOptions& options) {
  if (options.dump) options.dump(Stage::Tokens, dump_tokens(*r.source));
  r.syntax = parse_program(*r.source, r.diags);
  if (!r.syntax) return;
  if (options.dump) options.dump(Stage::Syntax, dump(*r.syntax));
  if (!options.check) return;
  // Error productions (Python assignment, `return`, ...) leave a whole
  // syntax tree, and a recovered parse what survived: check it too, so one
  // Python habit does not hide every other mistake.
  bool syntax_errors = r.diags.has_errors();
  CheckContext ctx = context_for(*r.syntax, schemas, options);
  ctx.after_syntax_errors = syntax_errors;
  ctx.unparsed_names = r.syntax->unparsed_names;
  if (options.env_override && !ctx.schema) {
    r.diags.error("RV1001", {}, "unknown environment `" + *options.env_override + "` (from --env)");
    r.io_error = true;
    return;
  }
  r.checked = check_program(*r.syntax, ctx, r.diags);
  if (!r.checked) return;
  if (options.dump) options.dump(Stage::Checked, dump(*r.checked));
  if (options.lint && !syntax_errors) lint_program(*r.checked, r.diags);
}

}  // namespace

FrontendResult check_file(const std::string& path, const SchemaLibrary& schemas,
                          const FrontendOptions& options) {
  FrontendResult r;
  r.source = load_source(path, r.diags, &r.io_error, options.limits);
  if (r.source) run_stages(r, schemas, options);
  return r;
}

FrontendResult check_text(std::string name, std::string text, const SchemaLibrary& schemas,
                          const FrontendOptions& options) {
  FrontendResult r;
  r.source = make_source(std::move(name), std::move(text), r.diags, options.limits);
  if (r.source) run_stages(r, schemas, options);
  return r;
}

}  // namespace rv
