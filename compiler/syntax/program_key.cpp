#include "compiler/syntax/program_key.h"

#include <algorithm>

#include "compiler/syntax/printer.h"

namespace rv::syntax {

namespace {

void strip(Comments& c) {
  c.leading.clear();
  c.trailing.reset();
  c.blank_line_before = false;
}

void strip(Block& b) {
  b.closing_comments.clear();
  for (Stmt& s : b.statements) {
    strip(s.comments);
    if (auto* i = std::get_if<IfStmt>(&s.node)) {
      for (Block& inner : i->blocks) strip(inner);
      if (i->else_block) strip(*i->else_block);
    }
  }
}

Program without_noise(Program p) {
  p.leading_comments.clear();
  p.trailing_comments.clear();
  p.name.assign(1, '_');  // (assigning "_" trips a false -Wrestrict in GCC 12)
  for (Param& param : p.params) strip(param.comments);
  std::stable_sort(p.params.begin(), p.params.end(),
                   [](const Param& a, const Param& b) { return a.name < b.name; });
  strip(p.body);
  return p;
}

}  // namespace

std::string program_key(Program program) { return print_program(without_noise(std::move(program))); }

}  // namespace rv::syntax
