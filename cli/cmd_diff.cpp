// `revolvec diff A.rv B.rv`: what a mutation or crossover changed.
// Exit code as diff(1): 0 identical, 1 different, 2 trouble (including a
// program that does not parse).
#include <iostream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/diff/program_diff.h"
#include "compiler/frontend.h"
#include "envs/schemas.h"

namespace rv::cli {

int run_diff(const DiffArgs& args) {
  FrontendOptions options;
  options.check = false;
  bool color_err = use_color(args.color, true);
  FrontendResult a = check_file(args.before, envs::builtin_schemas(), options);
  FrontendResult b = check_file(args.after, envs::builtin_schemas(), options);
  bool ok = true;
  for (auto* r : {&a, &b}) {
    if (!r->ok() || !r->syntax) {
      const std::string& name = r == &a ? args.before : args.after;
      std::cerr << render_text(r->diags.sorted(), r->source ? &*r->source : nullptr, name,
                               {color_err});
      ok = false;
    }
  }
  if (!ok) return 2;
  ProgramDiff d = diff_programs(*a.syntax, *b.syntax);
  DiffRenderOptions render{use_color(args.color, false), args.before, args.after};
  std::cout << (args.format == "json" ? render_diff_json(d, render) + "\n"
                                      : render_diff_text(d, render));
  return d.identical() ? 0 : 1;
}

}  // namespace rv::cli
