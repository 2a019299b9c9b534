#include "compiler/diff/program_diff.h"

#include <dtl/dtl.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "compiler/syntax/printer.h"

namespace rv {

const char* change_name(ChangeKind kind) {
  switch (kind) {
    case ChangeKind::Added: return "added";
    case ChangeKind::Removed: return "removed";
    case ChangeKind::Changed: return "changed";
    case ChangeKind::Affected: return "affected";
    case ChangeKind::Unchanged: return "unchanged";
  }
  return "?";
}

bool ProgramDiff::identical() const {
  return lines.empty() && !env_changed;
}

namespace {

using namespace syntax;

enum class DefKind { Let, Component, Total, Success };

struct Definition {
  DefKind kind;
  std::string text;             // the value, as a canonical expression
  std::set<std::string> reads;  // names it reads (including if conditions)
  bool literal = false;
};

// Names an expression reads.
void collect_names(const Expr& e, std::set<std::string>& out) {
  if (const auto* n = e.as<Name>()) out.insert(n->name);
  auto all = [&](const std::vector<ExprPtr>& list) {
    for (const ExprPtr& x : list) collect_names(*x, out);
  };
  auto one = [&](const ExprPtr& x) {
    if (x) collect_names(*x, out);
  };
  std::visit(
      [&](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, Unary>) one(node.operand);
        if constexpr (std::is_same_v<T, Binary>) { one(node.lhs); one(node.rhs); }
        if constexpr (std::is_same_v<T, Compare>) all(node.operands);
        if constexpr (std::is_same_v<T, Call>) {
          all(node.args);
          for (const Keyword& k : node.keywords) one(k.value);
        }
        if constexpr (std::is_same_v<T, Range>) { one(node.lo); one(node.hi); one(node.step); }
        if constexpr (std::is_same_v<T, MatrixSubscript>) { one(node.base); one(node.row); one(node.col); }
        if constexpr (std::is_same_v<T, Index>) { one(node.base); one(node.index); }
        if constexpr (std::is_same_v<T, Slice>) { one(node.base); one(node.lo); one(node.hi); one(node.step); }
        if constexpr (std::is_same_v<T, Conditional>) {
          all(node.conditions);
          all(node.values);
          one(node.otherwise);
        }
        if constexpr (std::is_same_v<T, VectorLit>) all(node.elements);
      },
      e.node);
}

bool is_literal(const Expr& e) {
  if (e.as<NumberLit>() || e.as<BoolLit>()) return true;
  const auto* u = e.as<Unary>();
  return u && u->op != UnaryOp::Not && is_literal(*u->operand);
}

using Definitions = std::map<std::string, Definition>;

Definition from_expr(DefKind kind, const Expr& e) {
  Definition d{kind, print_expr(e), {}, is_literal(e)};
  collect_names(e, d.reads);
  return d;
}

void collect_block(const Block& b, Definitions& defs, std::vector<std::string>& order);

// Definitions made by an `if`, each as one conditional expression.
void collect_if(const IfStmt& s, Definitions& defs, std::vector<std::string>& order) {
  std::vector<Definitions> branches;
  std::vector<std::string> names;
  auto add_branch = [&](const Block& b) {
    Definitions d;
    collect_block(b, d, names);
    branches.push_back(std::move(d));
  };
  for (const Block& b : s.blocks) add_branch(b);
  if (s.else_block) add_branch(*s.else_block);
  for (const std::string& name : names) {
    if (defs.count(name)) continue;
    Definition merged{DefKind::Let, "", {}, false};
    std::string text;
    for (std::size_t k = 0; k < branches.size(); ++k) {
      auto it = branches[k].find(name);
      std::string value = it == branches[k].end() ? "<undefined>" : it->second.text;
      if (it != branches[k].end()) {
        merged.kind = it->second.kind;
        merged.reads.insert(it->second.reads.begin(), it->second.reads.end());
      }
      if (k < s.conditions.size()) {
        text += (k == 0 ? "if " : " elif ") + print_expr(*s.conditions[k]) + " then " + value;
        collect_names(*s.conditions[k], merged.reads);
      } else {
        text += " else " + value;
      }
    }
    if (!s.else_block) text += " else <undefined>";
    merged.text = text;
    defs[name] = std::move(merged);
    order.push_back(name);
  }
}

void collect_block(const Block& b, Definitions& defs, std::vector<std::string>& order) {
  for (const Stmt& s : b.statements) {
    std::string name;
    if (const auto* l = s.as<LetStmt>()) {
      name = l->name;
      defs[name] = from_expr(DefKind::Let, *l->value);
    } else if (const auto* c = s.as<ComponentStmt>()) {
      name = c->name;
      defs[name] = from_expr(DefKind::Component, *c->value);
    } else if (const auto* t = s.as<TotalStmt>()) {
      name = "total";
      defs[name] = from_expr(DefKind::Total, *t->value);
    } else if (const auto* u = s.as<SuccessStmt>()) {
      name = "success";
      defs[name] = from_expr(DefKind::Success, *u->value);
    } else if (const auto* i = s.as<IfStmt>()) {
      collect_if(*i, defs, order);
      continue;
    }
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  }
}

struct Side {
  Definitions defs;
  std::vector<std::string> order;
};

Side collect(const Program& p) {
  Side s;
  collect_block(p.body, s.defs, s.order);
  return s;
}

// The changed lets that `name` reads, directly or through other lets.
std::vector<std::string> changed_reads(const std::string& name, const Definitions& defs,
                                       const std::set<std::string>& changed) {
  std::set<std::string> seen, hits;
  std::vector<std::string> stack{name};
  while (!stack.empty()) {
    std::string cur = stack.back();
    stack.pop_back();
    auto it = defs.find(cur);
    if (it == defs.end()) continue;
    for (const std::string& r : it->second.reads) {
      if (!seen.insert(r).second) continue;
      if (changed.count(r)) hits.insert(r);
      stack.push_back(r);
    }
  }
  return {hits.begin(), hits.end()};
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<DiffLine> line_diff(const Program& before, const Program& after) {
  std::vector<std::string> a = split_lines(print_program(before));
  std::vector<std::string> b = split_lines(print_program(after));
  dtl::Diff<std::string> d(a, b);
  d.compose();
  d.composeUnifiedHunks();
  std::vector<DiffLine> out;
  for (const auto& hunk : d.getUniHunks()) {
    out.push_back({'@', fmt::format("@@ -{},{} +{},{} @@", hunk.a, hunk.b, hunk.c, hunk.d)});
    for (const auto& e : hunk.common[0]) out.push_back({' ', e.first});
    for (const auto& e : hunk.change) {
      char mark = e.second.type == dtl::SES_ADD ? '+' : e.second.type == dtl::SES_DELETE ? '-' : ' ';
      out.push_back({mark, e.first});
    }
    for (const auto& e : hunk.common[1]) out.push_back({' ', e.first});
  }
  return out;
}

std::string total_text(const Side& s) {
  auto it = s.defs.find("total");
  return it == s.defs.end() ? "sum of the components" : it->second.text;
}

void diff_inputs(const Program& a, const Program& b, ProgramDiff& out) {
  auto type_of = [](const Param& p) { return p.type.base + (p.type.length ? "[" + *p.type.length + "]" : ""); };
  for (const Param& p : a.params) {
    auto it = std::find_if(b.params.begin(), b.params.end(), [&](const Param& q) { return q.name == p.name; });
    if (it == b.params.end()) out.inputs.push_back({p.name, ChangeKind::Removed, type_of(p), ""});
    else if (type_of(*it) != type_of(p)) out.inputs.push_back({p.name, ChangeKind::Changed, type_of(p), type_of(*it)});
  }
  for (const Param& q : b.params) {
    auto it = std::find_if(a.params.begin(), a.params.end(), [&](const Param& p) { return p.name == q.name; });
    if (it == a.params.end()) out.inputs.push_back({q.name, ChangeKind::Added, "", type_of(q)});
  }
}

// The names a side defines with `kind`, in source order.
std::vector<std::string> names_of(const Side& s, DefKind kind) {
  std::vector<std::string> v;
  for (const std::string& n : s.order) {
    if (s.defs.at(n).kind == kind) v.push_back(n);
  }
  return v;
}

// Added, changed and removed lets; returns their names.
std::set<std::string> diff_lets(const Side& a, const Side& b, ProgramDiff& out) {
  std::set<std::string> changed;
  for (const std::string& n : names_of(b, DefKind::Let)) {
    auto it = a.defs.find(n);
    const Definition& nd = b.defs.at(n);
    if (it == a.defs.end() || it->second.kind != DefKind::Let) {
      out.lets.push_back({n, ChangeKind::Added, "", nd.text, nd.literal});
      changed.insert(n);
    } else if (it->second.text != nd.text) {
      out.lets.push_back({n, ChangeKind::Changed, it->second.text, nd.text, nd.literal && it->second.literal});
      changed.insert(n);
    }
  }
  for (const std::string& n : names_of(a, DefKind::Let)) {
    auto it = b.defs.find(n);
    if (it == b.defs.end() || it->second.kind != DefKind::Let) {
      out.lets.push_back({n, ChangeKind::Removed, a.defs.at(n).text, "", a.defs.at(n).literal});
      changed.insert(n);
    }
  }
  return changed;
}

// Every component of `after` (added, changed, affected through a changed
// let, or unchanged), then those only `before` has.
void diff_components(const Side& a, const Side& b, const std::set<std::string>& changed_lets, ProgramDiff& out) {
  for (const std::string& n : names_of(b, DefKind::Component)) {
    auto it = a.defs.find(n);
    ComponentChange c{n, ChangeKind::Unchanged, "", b.defs.at(n).text, {}};
    if (it == a.defs.end() || it->second.kind != DefKind::Component) {
      c.kind = ChangeKind::Added;
    } else {
      c.old_text = it->second.text;
      if (c.old_text != c.new_text) {
        c.kind = ChangeKind::Changed;
      } else if (auto via = changed_reads(n, b.defs, changed_lets); !via.empty()) {
        c.kind = ChangeKind::Affected;
        c.via = via;
      }
    }
    out.components.push_back(std::move(c));
  }
  for (const std::string& n : names_of(a, DefKind::Component)) {
    auto it = b.defs.find(n);
    if (it == b.defs.end() || it->second.kind != DefKind::Component) {
      out.components.push_back({n, ChangeKind::Removed, a.defs.at(n).text, "", {}});
    }
  }
}

}  // namespace

ProgramDiff diff_programs(const Program& before, const Program& after) {
  ProgramDiff out;
  Side a = collect(before), b = collect(after);
  out.env_changed = before.env != after.env;
  out.old_env = before.env;
  out.new_env = after.env;
  diff_inputs(before, after, out);
  diff_components(a, b, diff_lets(a, b, out), out);
  out.old_total = total_text(a);
  out.new_total = total_text(b);
  if (out.old_total != out.new_total) out.total = ChangeKind::Changed;
  out.lines = line_diff(before, after);
  return out;
}

// ------------------------------------------------------------------ rendering

namespace {

struct Colors {
  const char* del = "";
  const char* add = "";
  const char* hunk = "";
  const char* head = "";
  const char* dim = "";
  const char* reset = "";
};

Colors colors(bool on) {
  if (!on) return {};
  return {"\x1b[31m", "\x1b[32m", "\x1b[36m", "\x1b[1m", "\x1b[2m", "\x1b[0m"};
}

void render_components(const ProgramDiff& d, const Colors& c, std::string& out) {
  out += fmt::format("{}components{}\n", c.head, c.reset);
  for (const ComponentChange& ch : d.components) {
    switch (ch.kind) {
      case ChangeKind::Added:
        out += fmt::format("  {}+ {}{} = {}\n", c.add, ch.name, c.reset, ch.new_text);
        break;
      case ChangeKind::Removed:
        out += fmt::format("  {}- {}{} = {}\n", c.del, ch.name, c.reset, ch.old_text);
        break;
      case ChangeKind::Changed:
        out += fmt::format("  ~ {} (changed)\n      {}- {}{}\n      {}+ {}{}\n", ch.name, c.del,
                           ch.old_text, c.reset, c.add, ch.new_text, c.reset);
        break;
      case ChangeKind::Affected: {
        std::string via;
        for (const std::string& v : ch.via) via += (via.empty() ? "`" : ", `") + v + "`";
        out += fmt::format("  * {} (same text, reads changed {})\n", ch.name, via);
        break;
      }
      case ChangeKind::Unchanged:
        out += fmt::format("  {}  {} (unchanged){}\n", c.dim, ch.name, c.reset);
        break;
    }
  }
}

void render_lets(const ProgramDiff& d, const Colors& c, std::string& out) {
  for (bool constants : {true, false}) {
    std::string section;
    for (const LetChange& l : d.lets) {
      if (l.constant != constants) continue;
      if (l.kind == ChangeKind::Added) {
        section += fmt::format("  {}+ {}{} = {}\n", c.add, l.name, c.reset, l.new_text);
      } else if (l.kind == ChangeKind::Removed) {
        section += fmt::format("  {}- {}{} = {}\n", c.del, l.name, c.reset, l.old_text);
      } else {
        section += fmt::format("  ~ {}: {}{}{} -> {}{}{}\n", l.name, c.del, l.old_text, c.reset,
                               c.add, l.new_text, c.reset);
      }
    }
    if (!section.empty()) {
      out += fmt::format("{}{}{}\n{}", c.head, constants ? "constants" : "lets", c.reset, section);
    }
  }
}

}  // namespace

std::string render_diff_text(const ProgramDiff& d, const DiffRenderOptions& options) {
  Colors c = colors(options.color);
  std::string out = fmt::format("{}--- {}{}\n{}+++ {}{}\n", c.del, options.old_label, c.reset,
                                c.add, options.new_label, c.reset);
  if (d.identical()) return out + "no changes (the canonical forms are identical)\n";
  if (d.env_changed) out += fmt::format("environment: {} -> {}\n", d.old_env, d.new_env);
  render_components(d, c, out);
  render_lets(d, c, out);
  if (d.total == ChangeKind::Changed) {
    out += fmt::format("{}total{}\n      {}- {}{}\n      {}+ {}{}\n", c.head, c.reset, c.del,
                       d.old_total, c.reset, c.add, d.new_total, c.reset);
  }
  if (!d.inputs.empty()) {
    out += fmt::format("{}inputs{}\n", c.head, c.reset);
    for (const InputChange& i : d.inputs) {
      if (i.kind == ChangeKind::Added) out += fmt::format("  {}+ {}: {}{}\n", c.add, i.name, i.new_type, c.reset);
      else if (i.kind == ChangeKind::Removed) out += fmt::format("  {}- {}: {}{}\n", c.del, i.name, i.old_type, c.reset);
      else out += fmt::format("  ~ {}: {} -> {}\n", i.name, i.old_type, i.new_type);
    }
  }
  out += "\n";
  for (const DiffLine& l : d.lines) {
    const char* col = l.mark == '@' ? c.hunk : l.mark == '-' ? c.del : l.mark == '+' ? c.add : "";
    if (l.mark == '@') out += fmt::format("{}{}{}\n", col, l.text, c.reset);
    else out += fmt::format("{}{}{}{}\n", col, l.mark, l.text, *col ? c.reset : "");
  }
  return out;
}

std::string render_diff_json(const ProgramDiff& d, const DiffRenderOptions& options) {
  nlohmann::json comps = nlohmann::json::array();
  for (const ComponentChange& c : d.components) {
    nlohmann::json j{{"name", c.name}, {"change", change_name(c.kind)}};
    if (c.kind != ChangeKind::Added) j["old"] = c.old_text;
    if (c.kind != ChangeKind::Removed) j["new"] = c.new_text;
    if (!c.via.empty()) j["via"] = c.via;
    comps.push_back(std::move(j));
  }
  nlohmann::json lets = nlohmann::json::array();
  for (const LetChange& l : d.lets) {
    nlohmann::json j{{"name", l.name}, {"change", change_name(l.kind)}, {"constant", l.constant}};
    if (l.kind != ChangeKind::Added) j["old"] = l.old_text;
    if (l.kind != ChangeKind::Removed) j["new"] = l.new_text;
    lets.push_back(std::move(j));
  }
  nlohmann::json inputs = nlohmann::json::array();
  for (const InputChange& i : d.inputs) {
    inputs.push_back({{"name", i.name}, {"change", change_name(i.kind)}, {"old", i.old_type}, {"new", i.new_type}});
  }
  std::string unified;
  for (const DiffLine& l : d.lines) unified += (l.mark == '@' ? "" : std::string(1, l.mark)) + l.text + "\n";
  nlohmann::json doc{{"old", options.old_label},
                     {"new", options.new_label},
                     {"identical", d.identical()},
                     {"components", comps},
                     {"lets", lets},
                     {"inputs", inputs},
                     {"total", {{"change", change_name(d.total)}, {"old", d.old_total}, {"new", d.new_total}}},
                     {"unified", unified}};
  if (d.env_changed) doc["environment"] = {{"old", d.old_env}, {"new", d.new_env}};
  return doc.dump(2);
}

}  // namespace rv
