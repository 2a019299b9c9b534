#include "evolution/operators/gp_mutation.h"

#include <fmt/format.h>

#include <cmath>

#include "compiler/support/text.h"
#include "evolution/operators/tree_edit.h"

namespace rv::evo {

using namespace syntax;

namespace {

const char* const kTransforms[] = {"exp", "sigmoid", "tanh", "softplus"};

// A place where a component is defined: its value, and the top-level
// statement that holds it (itself, or the `if` around it).
struct Site {
  std::string component;
  ExprPtr* value;
  std::size_t top;
};

void collect_sites(Block& b, std::size_t top, std::vector<Site>& out) {
  for (Stmt& s : b.statements) {
    if (auto* c = std::get_if<ComponentStmt>(&s.node)) out.push_back({c->name, &c->value, top});
    if (auto* i = std::get_if<IfStmt>(&s.node)) {
      for (Block& inner : i->blocks) collect_sites(inner, top, out);
      if (i->else_block) collect_sites(*i->else_block, top, out);
    }
  }
}

std::vector<Site> sites(Program& p) {
  std::vector<Site> out;
  for (std::size_t k = 0; k < p.body.statements.size(); ++k) {
    Stmt& s = p.body.statements[k];
    if (auto* c = std::get_if<ComponentStmt>(&s.node)) out.push_back({c->name, &c->value, k});
    if (auto* i = std::get_if<IfStmt>(&s.node)) {
      for (Block& b : i->blocks) collect_sites(b, k, out);
      if (i->else_block) collect_sites(*i->else_block, k, out);
    }
  }
  return out;
}

// Three significant digits: constants an LLM or a person would write.
double round3(double v) { return std::stod(fmt::format("{:.3g}", v)); }

// Float literals of an expression; with the top-level lets it reads whose
// value is a literal (temperatures, weights), as "name = literal".
struct ConstantRef {
  NumberLit* lit;
  std::string label;
};

void literals_of(Expr& e, const std::string& label, std::vector<ConstantRef>& out) {
  tree::walk(e, [&](Expr& x) {
    if (auto* n = std::get_if<NumberLit>(&x.node); n && !n->is_int) out.push_back({n, label});
  });
}

std::vector<ConstantRef> constants_for(Program& p, const Site& site) {
  std::vector<ConstantRef> out;
  literals_of(**site.value, "literal", out);
  std::set<std::string> reads = tree::names_read(**site.value);
  for (Stmt& s : p.body.statements) {
    auto* l = std::get_if<LetStmt>(&s.node);
    if (!l || !reads.contains(l->name)) continue;
    Expr* v = l->value.get();
    if (auto* u = std::get_if<Unary>(&v->node); u && u->op == UnaryOp::Neg) v = u->operand.get();
    if (auto* n = std::get_if<NumberLit>(&v->node); n && !n->is_int) out.push_back({n, l->name});
  }
  return out;
}

std::optional<MutationDone> perturb_constant(Program& p, const Site& site, Rng& rng, double sigma) {
  std::vector<ConstantRef> refs = constants_for(p, site);
  if (refs.empty()) return std::nullopt;
  ConstantRef r = refs[rng.below(refs.size())];
  double old = r.lit->value;
  double v = old == 0 ? round3(0.1 * std::exp(sigma * rng.normal())) : round3(old * std::exp(sigma * rng.normal()));
  if (v == old || !std::isfinite(v)) return std::nullopt;
  r.lit->value = v;
  r.lit->text = format_double(v);
  return MutationDone{"perturb-constant",
                      fmt::format("{}: {} {} -> {}", site.component, r.label, format_double(old), r.lit->text)};
}

std::optional<MutationDone> swap_transform(const Site& site, Rng& rng) {
  std::vector<Call*> calls;
  tree::walk(**site.value, [&](Expr& x) {
    auto* c = std::get_if<Call>(&x.node);
    if (!c || c->args.size() != 1) return;
    for (const char* t : kTransforms) {
      if (c->callee == t) calls.push_back(c);
    }
  });
  if (calls.empty()) return std::nullopt;
  Call* c = calls[rng.below(calls.size())];
  std::vector<std::string> others;
  for (const char* t : kTransforms) {
    if (c->callee != t) others.emplace_back(t);
  }
  std::string old = c->callee;
  c->callee = others[rng.below(others.size())];
  return MutationDone{"swap-transform", fmt::format("{}: {} -> {}", site.component, old, c->callee)};
}

// A new term over one input, scaled by a named temperature.
ExprPtr make_term(const SchemaVariable& v, const std::string& temp, Rng& rng) {
  using tree::binary, tree::call, tree::name;
  auto over_temp = [&](ExprPtr x) { return binary(BinaryOp::Div, std::move(x), name(temp)); };
  auto args = [](ExprPtr x) {
    std::vector<ExprPtr> a;
    a.push_back(std::move(x));
    return a;
  };
  if (v.type.is_bool()) {
    auto e = std::make_unique<Expr>();
    Conditional c;
    c.conditions.push_back(name(v.name));
    c.values.push_back(tree::number(-1.0));
    c.otherwise = tree::number(0.0);
    e->node = std::move(c);
    return e;
  }
  if (v.type.is_vector()) {
    switch (rng.below(3)) {
      case 0: return tree::negate(over_temp(call("std", args(name(v.name)))));
      case 1: return call("exp", args(tree::negate(over_temp(call("norm", args(name(v.name)))))));
      default: return tree::negate(over_temp(call("mean", args(call("abs", args(name(v.name)))))));
    }
  }
  switch (rng.below(4)) {
    case 0: return call("exp", args(tree::negate(over_temp(call("abs", args(name(v.name)))))));
    case 1: return tree::negate(over_temp(call("abs", args(name(v.name)))));
    case 2: return call("tanh", args(over_temp(name(v.name))));
    default: return tree::negate(over_temp(binary(BinaryOp::Pow, name(v.name), tree::number(2.0))));
  }
}

std::optional<MutationDone> add_term(Program& p, const Site& site, const Schema& schema, Rng& rng) {
  std::vector<const SchemaVariable*> vars;
  for (const SchemaVariable& v : schema.variables) vars.push_back(&v);
  for (const SchemaVariable& v : schema.slices) vars.push_back(&v);
  if (vars.empty()) return std::nullopt;
  const SchemaVariable& v = *vars[rng.below(vars.size())];
  std::set<std::string> taken = tree::all_names(p);
  if (taken.contains(v.name) && !std::any_of(p.params.begin(), p.params.end(),
                                             [&](const Param& q) { return q.name == v.name; })) {
    return std::nullopt;  // the program uses the input's name for something else
  }
  std::string temp = tree::fresh_name(fmt::format("{}_temp", v.name), taken);
  const double weights[] = {0.1, 0.25, 0.5, 1.0};
  double w = weights[rng.below(4)] * (rng.uniform() < 0.5 ? -1 : 1);
  ExprPtr term = tree::binary(BinaryOp::Mul, tree::number(w), make_term(v, temp, rng));
  *site.value = tree::binary(BinaryOp::Add, std::move(*site.value), std::move(term));
  auto& st = p.body.statements;
  st.insert(st.begin() + static_cast<std::ptrdiff_t>(site.top), tree::let_stmt(temp, tree::number(1.0)));
  tree::ensure_input(p, v);
  return MutationDone{"add-term", fmt::format("{}: + {} x a term over `{}` (temperature {})",
                                              site.component, format_double(w), v.name, temp)};
}

std::optional<MutationDone> drop_term(Program& p, const Site& site, Rng& rng) {
  Expr& e = **site.value;
  if (auto* b = std::get_if<Binary>(&e.node); b && (b->op == BinaryOp::Add || b->op == BinaryOp::Sub)) {
    bool keep_left = rng.uniform() < 0.5;
    ExprPtr kept = keep_left ? std::move(b->lhs)
                             : (b->op == BinaryOp::Sub ? tree::negate(std::move(b->rhs)) : std::move(b->rhs));
    *site.value = std::move(kept);
    tree::tidy(p);
    return MutationDone{"drop-term", fmt::format("{}: dropped the {} operand of its sum", site.component,
                                                 keep_left ? "right" : "left")};
  }
  std::vector<std::string> names = component_names(p);
  const Stmt& top = p.body.statements[site.top];
  if (names.size() < 2 || !top.as<ComponentStmt>()) return std::nullopt;
  p.body.statements.erase(p.body.statements.begin() + static_cast<std::ptrdiff_t>(site.top));
  ExprPtr zero = tree::number(0.0);
  tree::replace_reads(p, site.component, *zero);
  tree::tidy(p);
  return MutationDone{"drop-term", fmt::format("dropped the component {}", site.component)};
}

std::optional<MutationDone> rescale(const Site& site, Rng& rng) {
  const double factors[] = {0.25, 0.5, 2.0, 4.0};
  double f = round3(factors[rng.below(4)] * std::exp(0.1 * rng.normal()));
  *site.value = tree::binary(BinaryOp::Mul, tree::number(f), std::move(*site.value));
  return MutationDone{"rescale", fmt::format("{}: times {}", site.component, format_double(f))};
}

}  // namespace

std::vector<std::string> component_names(const Program& p) {
  std::vector<std::string> out;
  for (const Site& s : sites(const_cast<Program&>(p))) {
    if (std::find(out.begin(), out.end(), s.component) == out.end()) out.push_back(s.component);
  }
  return out;
}

std::optional<MutationDone> mutate_program(Program& p, const Schema& schema, Rng& rng, double sigma) {
  std::vector<Site> all = sites(p);
  if (all.empty()) return std::nullopt;
  Site site = all[rng.below(all.size())];
  switch (rng.below(10)) {
    case 0: case 1: case 2: return perturb_constant(p, site, rng, sigma);
    case 3: case 4: return swap_transform(site, rng);
    case 5: case 6: return add_term(p, site, schema, rng);
    case 7: case 8: return drop_term(p, site, rng);
    default: return rescale(site, rng);
  }
}

}  // namespace rv::evo
