#include "evolution/operators/tree_edit.h"

#include <algorithm>
#include <cmath>

#include "compiler/support/text.h"

namespace rv::evo::tree {

using namespace syntax;

namespace {

template <class E, class F>
void children(E& e, F&& fn) {
  std::visit(
      [&](auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Unary>) {
          fn(n.operand);
        } else if constexpr (std::is_same_v<T, Binary>) {
          fn(n.lhs), fn(n.rhs);
        } else if constexpr (std::is_same_v<T, Compare>) {
          for (auto& o : n.operands) fn(o);
        } else if constexpr (std::is_same_v<T, Call>) {
          for (auto& a : n.args) fn(a);
        } else if constexpr (std::is_same_v<T, Index>) {
          fn(n.base), fn(n.index);
        } else if constexpr (std::is_same_v<T, Slice>) {
          fn(n.base), fn(n.lo), fn(n.hi);
        } else if constexpr (std::is_same_v<T, Conditional>) {
          for (auto& c : n.conditions) fn(c);
          for (auto& v : n.values) fn(v);
          fn(n.otherwise);
        } else if constexpr (std::is_same_v<T, VectorLit>) {
          for (auto& x : n.elements) fn(x);
        }
      },
      e.node);
}

void for_each_in_block(Block& b, const std::function<void(ExprPtr&)>& fn) {
  for (Stmt& s : b.statements) for_each_expr(s, fn);
}

void defined_in_block(const Block& b, std::set<std::string>& out) {
  for (const Stmt& s : b.statements) {
    for (const std::string& n : names_defined(s)) out.insert(n);
  }
}

}  // namespace

void walk(Expr& e, const std::function<void(Expr&)>& fn) {
  fn(e);
  children(e, [&](ExprPtr& c) {
    if (c) walk(*c, fn);
  });
}

void walk(const Expr& e, const std::function<void(const Expr&)>& fn) {
  fn(e);
  children(e, [&](const ExprPtr& c) {
    if (c) walk(static_cast<const Expr&>(*c), fn);
  });
}

void for_each_expr(Stmt& s, const std::function<void(ExprPtr&)>& fn) {
  if (auto* l = std::get_if<LetStmt>(&s.node)) fn(l->value);
  if (auto* c = std::get_if<ComponentStmt>(&s.node)) fn(c->value);
  if (auto* t = std::get_if<TotalStmt>(&s.node)) fn(t->value);
  if (auto* u = std::get_if<SuccessStmt>(&s.node)) fn(u->value);
  if (auto* i = std::get_if<IfStmt>(&s.node)) {
    for (ExprPtr& c : i->conditions) fn(c);
    for (Block& b : i->blocks) for_each_in_block(b, fn);
    if (i->else_block) for_each_in_block(*i->else_block, fn);
  }
}

void for_each_expr(Program& p, const std::function<void(ExprPtr&)>& fn) {
  for_each_in_block(p.body, fn);
}

std::set<std::string> names_read(const Expr& e) {
  std::set<std::string> out;
  walk(e, [&](const Expr& x) {
    if (const Name* n = x.as<Name>()) out.insert(n->name);
  });
  return out;
}

std::set<std::string> names_read(const Stmt& s) {
  std::set<std::string> out;
  for_each_expr(const_cast<Stmt&>(s), [&](ExprPtr& e) {
    if (e) out.merge(names_read(*e));
  });
  return out;
}

std::set<std::string> names_defined(const Stmt& s) {
  std::set<std::string> out;
  if (auto* l = s.as<LetStmt>()) out.insert(l->name);
  if (auto* c = s.as<ComponentStmt>()) out.insert(c->name);
  if (auto* i = s.as<IfStmt>()) {
    for (const Block& b : i->blocks) defined_in_block(b, out);
    if (i->else_block) defined_in_block(*i->else_block, out);
  }
  return out;
}

std::set<std::string> all_names(const Program& p) {
  std::set<std::string> out;
  for (const Param& q : p.params) out.insert(q.name);
  for (const Stmt& s : p.body.statements) out.merge(names_defined(s));
  return out;
}

void rename(Stmt& s, const std::map<std::string, std::string>& names) {
  auto fix = [&](std::string& n) {
    if (auto it = names.find(n); it != names.end()) n = it->second;
  };
  if (auto* l = std::get_if<LetStmt>(&s.node)) fix(l->name);
  if (auto* c = std::get_if<ComponentStmt>(&s.node)) fix(c->name);
  if (auto* i = std::get_if<IfStmt>(&s.node)) {
    for (Block& b : i->blocks) {
      for (Stmt& t : b.statements) rename(t, names);
    }
    if (i->else_block) {
      for (Stmt& t : i->else_block->statements) rename(t, names);
    }
    for (ExprPtr& c : i->conditions) {
      walk(*c, [&](Expr& x) {
        if (auto* n = std::get_if<Name>(&x.node)) fix(n->name);
      });
    }
    return;
  }
  for_each_expr(s, [&](ExprPtr& e) {
    walk(*e, [&](Expr& x) {
      if (auto* n = std::get_if<Name>(&x.node)) fix(n->name);
    });
  });
}

void replace_reads(Program& p, const std::string& target, const Expr& with) {
  std::function<void(ExprPtr&)> fix = [&](ExprPtr& e) {
    if (!e) return;
    if (const Name* n = e->as<Name>(); n && n->name == target) {
      e = clone(with);
      return;
    }
    children(*e, fix);
  };
  for_each_expr(p, fix);
}

std::string fresh_name(const std::string& base, const std::set<std::string>& taken) {
  if (!taken.contains(base) && !is_reserved_word(base)) return base;
  for (int k = 2;; ++k) {
    std::string n = base + "_" + std::to_string(k);
    if (!taken.contains(n)) return n;
  }
}

ExprPtr number(double v) {
  auto e = std::make_unique<Expr>();
  double a = std::fabs(v);
  e->node = NumberLit{format_double(a), false, a, 0};
  return v < 0 ? negate(std::move(e)) : std::move(e);
}

ExprPtr name(const std::string& n) {
  auto e = std::make_unique<Expr>();
  e->node = Name{n};
  return e;
}

ExprPtr call(const std::string& callee, std::vector<ExprPtr> args) {
  auto e = std::make_unique<Expr>();
  e->node = Call{callee, {}, std::move(args), {}};
  return e;
}

ExprPtr binary(BinaryOp op, ExprPtr a, ExprPtr b) {
  auto e = std::make_unique<Expr>();
  e->node = Binary{op, std::move(a), std::move(b)};
  return e;
}

ExprPtr negate(ExprPtr a) {
  auto e = std::make_unique<Expr>();
  e->node = Unary{UnaryOp::Neg, std::move(a)};
  return e;
}

Stmt let_stmt(const std::string& n, ExprPtr value) {
  Stmt s;
  s.node = LetStmt{n, {}, std::move(value), false};
  return s;
}

void ensure_input(Program& p, const SchemaVariable& v) {
  for (const Param& q : p.params) {
    if (q.name == v.name) return;
  }
  Param param;
  param.name = v.name;
  param.type = syntax::type_name(v.type);
  p.params.push_back(std::move(param));
}

void tidy(Program& p) {
  for (bool changed = true; changed;) {
    changed = false;
    std::set<std::string> read;
    for (const Stmt& s : p.body.statements) read.merge(names_read(s));
    auto& st = p.body.statements;
    auto unused_let = [&](const Stmt& s) {
      const LetStmt* l = s.as<LetStmt>();
      return l && !read.contains(l->name);
    };
    auto it = std::remove_if(st.begin(), st.end(), unused_let);
    if (it != st.end()) {
      st.erase(it, st.end());
      changed = true;
    }
  }
  std::set<std::string> read;
  for (const Stmt& s : p.body.statements) read.merge(names_read(s));
  std::erase_if(p.params, [&](const Param& q) { return !read.contains(q.name); });
}

}  // namespace rv::evo::tree
