// `revolvec fmt FILE...`: print (or rewrite, or check) the canonical form.
// A file with syntax errors is never rewritten; rewriting goes through a
// temporary file and a rename, so a full disk or a crash leaves the
// original intact.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"

namespace rv::cli {

namespace {

bool write_atomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".revolvec-fmt.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

}  // namespace

int run_fmt(const FmtArgs& args) {
  bool color = use_color(args.color, true);
  FrontendOptions options;
  options.check = false;
  int status = 0;
  for (const std::string& file : args.files) {
    FrontendResult r = check_file(file, envs::builtin_schemas(), options);
    if (!r.ok() || !r.syntax) {
      std::cerr << render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, file, {color});
      status = std::max(status, r.io_error ? 2 : 1);
      continue;
    }
    std::string canonical = syntax::print_program(*r.syntax);
    bool same = canonical == r.source->text();
    if (args.check) {
      if (!same) {
        std::cout << file << ": not in canonical form\n";
        status = std::max(status, 1);
      }
    } else if (args.write) {
      if (!same && !write_atomically(file, canonical)) {
        std::cerr << file << ": error: cannot write the file; it is unchanged\n";
        status = 2;
      }
    } else {
      std::cout << canonical;
    }
  }
  return status;
}

}  // namespace rv::cli
