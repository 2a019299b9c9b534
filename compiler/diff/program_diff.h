// What a mutation or crossover changed between two reward programs.
//
// Two views, as in the paper's figure 2: a semantic summary by component
// (added, removed, changed with the old and new expression, or unchanged in
// text but affected through a `let` it reads that changed), the changed
// named constants and lets, the total and the inputs; and a unified line
// diff of the two canonical forms (computed with dtl), so formatting
// differences never show up as changes.
#pragma once

#include <string>
#include <vector>

#include "compiler/syntax/ast.h"

namespace rv {

enum class ChangeKind { Added, Removed, Changed, Affected, Unchanged };

const char* change_name(ChangeKind kind);

struct ComponentChange {
  std::string name;
  ChangeKind kind = ChangeKind::Unchanged;
  std::string old_text, new_text;  // the definition ("if c then a else b" for branches)
  std::vector<std::string> via;    // Affected: the changed lets it reads
};

struct LetChange {
  std::string name;
  ChangeKind kind = ChangeKind::Unchanged;  // Added, Removed or Changed only
  std::string old_text, new_text;
  bool constant = false;  // a literal on both sides that has one: a tuned constant
};

struct InputChange {
  std::string name;
  ChangeKind kind;  // Added, Removed, Changed (type)
  std::string old_type, new_type;
};

struct DiffLine {
  char mark;  // ' ', '-', '+' or '@' (hunk header)
  std::string text;
};

struct ProgramDiff {
  std::vector<ComponentChange> components;  // every component of either side, new order first
  std::vector<LetChange> lets;              // only lets that changed
  std::vector<InputChange> inputs;          // only inputs that changed
  ChangeKind total = ChangeKind::Unchanged;
  std::string old_total, new_total;
  bool env_changed = false;
  std::string old_env, new_env;
  std::vector<DiffLine> lines;  // unified diff of the canonical forms, 3 lines of context

  bool identical() const;
};

ProgramDiff diff_programs(const syntax::Program& before, const syntax::Program& after);

struct DiffRenderOptions {
  bool color = false;
  std::string old_label = "a.rv", new_label = "b.rv";
};

std::string render_diff_text(const ProgramDiff& diff, const DiffRenderOptions& options);
std::string render_diff_json(const ProgramDiff& diff, const DiffRenderOptions& options);

}  // namespace rv
